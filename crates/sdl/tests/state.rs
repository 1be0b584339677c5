//! What each statement does to the scene model: the CT, materials, lights,
//! camera, scene-wide state, textures, shadows, macros and meshes, checked
//! against scene-format.md's rules and OpenGL's matrices worked by hand.

use std::path::Path;
use std::sync::Arc;

use tiler_scene::{
    CameraMove, DrawMode, Light, Material, ProceduralKind, ProjectionSpec, Scene, ShadeModel,
    Shadows, SpecularModel, TextureFilter, TextureMode, TextureSource, TextureWrap, Vec2, Vec3,
    Vec4,
};
use tiler_sdl::parse_str;

fn read(source: &str) -> Scene {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes");
    parse_str(source, "t.sdl", &dir).unwrap_or_else(|e| panic!("{}", e.render()))
}

fn close(a: Vec4, b: Vec4) -> bool {
    (a - b).length() < 1e-6
}

#[test]
fn transformations_post_multiply_like_gl() {
    // glTranslate then glScale: the scale acts first on the shape
    let s = read("translate 1 0 0 scale 2 2 2 cube");
    let m = s.shapes[0].world_from_object;
    assert!(close(
        m * Vec4::new(1.0, 0.0, 0.0, 1.0),
        Vec4::new(3.0, 0.0, 0.0, 1.0)
    ));
    // glRotatef(90, 0, 0, 1) takes x to y; the axis need not be unit
    let s = read("rotate 90 0 0 5 cube");
    let m = s.shapes[0].world_from_object;
    assert!(close(m * Vec4::X, Vec4::Y));
    // rotate(120) about (1,1,1) permutes the axes x → y → z
    let s = read("rotate 120 1 1 1 cube");
    assert!(close(s.shapes[0].world_from_object * Vec4::X, Vec4::Y));
}

#[test]
fn a_zero_scale_factor_flattens_as_gl_scale_does() {
    // glScalef(1, 0, 1) is legal OpenGL: the shape is flattened onto y = 0
    let s = read("translate 0 2 0 scale 1 0 1 sphere");
    let m = s.shapes[0].world_from_object;
    assert!(close(
        m * Vec4::new(0.5, 0.7, -0.3, 1.0),
        Vec4::new(0.5, 2.0, -0.3, 1.0)
    ));
    assert_eq!(m.determinant(), 0.0);
    assert_eq!(read("scale 0 0 0 cube").shapes.len(), 1);
}

#[test]
fn push_pop_save_only_the_ct_and_identity_affine_resets_the_top() {
    let s = read(
        "push translate 1 2 3 diffuse 1 0 0 cube pop sphere translate 5 0 0 identityAffine cone",
    );
    assert_eq!(
        s.shapes[0].world_from_object.w_axis,
        Vec4::new(1.0, 2.0, 3.0, 1.0)
    );
    assert_eq!(s.shapes[1].world_from_object, tiler_scene::Mat4::IDENTITY);
    assert_eq!(s.shapes[1].material.front.diffuse, Vec3::X); // the material stays
    assert_eq!(s.shapes[2].world_from_object, tiler_scene::Mat4::IDENTITY);
}

#[test]
fn materials_faces_and_defaults() {
    let s = read(
        "ambient .1 .2 .3 diffuse .4 .5 .6 specular .7 .8 .9 emissive 1 0 1 \
         specularExponent 200 cube\n\
         materialFace back diffuse 0 1 0 cube\n\
         materialFace front specular 0 0 1 cube\n\
         materialFace both reflectivity .5 transparency .25 speedOfLight 2 \
         specularFraction .5 surfaceRoughness 3 parameters 2 7 8 cube\n\
         defaultMaterials materialFace back emissive 1 1 1 cube",
    );
    let m = &s.shapes[0].material;
    assert_eq!(m.front, m.back);
    assert_eq!(m.front.ambient, Vec3::new(0.1, 0.2, 0.3));
    assert_eq!(m.front.diffuse, Vec3::new(0.4, 0.5, 0.6));
    assert_eq!(m.front.specular, Vec3::new(0.7, 0.8, 0.9));
    assert_eq!(m.front.emission, Vec3::new(1.0, 0.0, 1.0));
    assert_eq!(m.front.shininess, 200.0); // any f >= 0 is kept
    let m = &s.shapes[1].material;
    assert_eq!(
        (m.front.diffuse, m.back.diffuse),
        (Vec3::new(0.4, 0.5, 0.6), Vec3::Y)
    );
    let m = &s.shapes[2].material;
    assert_eq!(
        (m.front.specular, m.back.specular),
        (Vec3::Z, Vec3::new(0.7, 0.8, 0.9))
    );
    let r = &s.shapes[3].ray_trace;
    assert_eq!(
        (
            r.reflectivity,
            r.transparency,
            r.speed_of_light,
            r.specular_fraction,
            r.surface_roughness
        ),
        (0.5, 0.25, 2.0, 0.5, 3.0)
    );
    assert_eq!(s.shapes[3].parameters, vec![7.0, 8.0]);
    // defaultMaterials resets both faces, parameters and the ray-tracer fields; materialFace stays
    let last = &s.shapes[4];
    assert_eq!(last.material.front, Material::default());
    assert_eq!(last.material.back.emission, Vec3::ONE);
    assert_eq!(last.material.back.diffuse, Vec3::splat(0.8));
    assert!(last.parameters.is_empty());
    assert_eq!(last.ray_trace, tiler_scene::RayTraceFields::default());
}

#[test]
fn scene_wide_statements_last_wins_wherever_they_stand() {
    let s = read(
        "background 1 0 0 cube globalAmbient .2 .3 .4 localViewer T twoSided T shading phong\n\
         specularModel mirror drawMode wire cullBackFaces T background 0 1 0\n\
         maxRecursionDepth 6 minReflectivity .7 minTransparency .8\n\
         shadows projected shadowBufferSize 512 shadowBias .1 shadowSoftness 3 shading flat",
    );
    let g = &s.settings;
    assert_eq!(g.background, Vec3::Y);
    assert_eq!(g.global_ambient, Vec3::new(0.2, 0.3, 0.4));
    assert!(g.local_viewer && g.two_sided && g.cull_back_faces);
    assert_eq!(g.shade_model, ShadeModel::Flat);
    assert_eq!(g.specular_model, SpecularModel::Mirror);
    assert_eq!(g.draw_mode, DrawMode::Wire);
    assert_eq!(
        (
            g.max_recursion_depth,
            g.min_reflectivity,
            g.min_transparency
        ),
        (6, 0.7, 0.8)
    );
    assert_eq!(g.shadows, Shadows::Projected);
    assert_eq!(
        (g.shadow_buffer_size, g.shadow_bias, g.shadow_softness),
        (512, 0.1, 3)
    );
    let d = read("cube").settings;
    assert_eq!(d, tiler_scene::Settings::default());
}

#[test]
fn camera_statements_and_moves() {
    let s = read(
        "roll 5 camera 1 2 3 0 0 0 0 1 0 slide 1 0 0 pitch 10 yaw -20 roll 3 cameraShape 45 .1 100",
    );
    let c = &s.camera;
    assert_eq!(
        c.set,
        Some((
            tiler_scene::DVec3::new(1.0, 2.0, 3.0),
            tiler_scene::DVec3::ZERO,
            tiler_scene::DVec3::Y
        ))
    );
    assert_eq!(
        c.moves,
        vec![
            CameraMove::Slide(1.0, 0.0, 0.0),
            CameraMove::Pitch(10.0),
            CameraMove::Yaw(-20.0),
            CameraMove::Roll(3.0)
        ]
    );
    assert_eq!(
        c.projection,
        ProjectionSpec::Perspective {
            view_angle: 45.0,
            near_far: Some((0.1, 100.0))
        }
    );
    let s = read("cameraShape 45 .1 100 cameraOrtho -1 1 -2 2 .5 9 roll 7");
    assert_eq!(s.camera.set, None);
    assert_eq!(s.camera.moves, vec![CameraMove::Roll(7.0)]);
    assert_eq!(
        s.camera.projection,
        ProjectionSpec::Ortho {
            left: -1.0,
            right: 1.0,
            bottom: -2.0,
            top: 2.0,
            near: 0.5,
            far: 9.0
        }
    );
}

#[test]
fn lights_as_opengl_holds_them() {
    let s = read(
        "translate 9 9 9 light 1 2 3 .5 .6 .7 lightAmbient .1 .1 .1 attenuation 1 .5 .25\n\
         directionalLight 0 1 0 1 1 1 lightDiffuse 1 0 0 lightSpecular 0 1 0\n\
         cameraLight .3 .3 .3 spot 0 0 -1 20 8",
    );
    let l = &s.lights;
    assert_eq!(l.len(), 3);
    // the CT does not move lights
    assert_eq!(l[0].position, Vec4::new(1.0, 2.0, 3.0, 1.0));
    assert_eq!(
        (l[0].diffuse, l[0].specular),
        (Vec3::new(0.5, 0.6, 0.7), Vec3::new(0.5, 0.6, 0.7))
    );
    assert_eq!(l[0].ambient, Vec3::splat(0.1));
    assert_eq!(l[0].attenuation, [1.0, 0.5, 0.25]);
    assert_eq!(l[1].position, Vec4::new(0.0, 1.0, 0.0, 0.0));
    assert_eq!(
        (l[1].diffuse, l[1].specular, l[1].ambient),
        (Vec3::X, Vec3::Y, Vec3::ZERO)
    );
    assert!(l[2].moves_with_camera);
    assert_eq!(
        (l[2].spot_direction, l[2].spot_cutoff, l[2].spot_exponent),
        (Vec3::NEG_Z, 20.0, 8.0)
    );
    assert_eq!(
        read("light 0 0 0 1 1 1 spot 1 0 0 180 0").lights[0].spot_cutoff,
        180.0
    );
    assert_eq!(
        read("light 0 0 0 1 1 1").lights[0],
        Light::point(Vec3::ZERO, Vec3::ONE)
    );
}

#[test]
fn tessellation_is_current_state_for_the_shapes_after_it() {
    let s = read("sphere tessellation 8 4 sphere torus tessellation 3 2 cylinder");
    let count = |i: usize| s.shapes[i].mesh.triangle_count();
    // sphere: 2·slices·stacks cells' triangles minus the 2·slices degenerate pole ones
    assert_eq!(count(0), 2 * 32 * 16 - 2 * 32);
    assert_eq!(count(1), 2 * 8 * 4 - 2 * 8);
    assert_eq!(count(2), 2 * 8 * 4);
    // cylinder: wall 2·3·2, base 3, cap 3
    assert_eq!(count(3), 12 + 3 + 3);
    // identical shapes share one mesh
    let t = read("cube cube");
    assert!(Arc::ptr_eq(&t.shapes[0].mesh, &t.shapes[1].mesh));
}

#[test]
fn names_origins_and_the_plane() {
    let s = read("cube\n  plane taperedCylinder .5\nmesh quads.obj");
    let names: Vec<_> = s
        .shapes
        .iter()
        .map(|s| (s.name.as_str(), s.origin.as_str(), s.is_plane))
        .collect();
    assert_eq!(
        names,
        [
            ("cube", "t.sdl:1", false),
            ("plane", "t.sdl:2", true),
            ("taperedCylinder .5", "t.sdl:2", false),
            ("mesh quads.obj", "t.sdl:3", false)
        ]
    );
    assert_eq!(s.name, "t");
}

#[test]
fn macros_are_text_substitution_at_use_time() {
    // 'outer' uses 'inner', defined after 'outer' but before the use
    let s =
        read("def outer { use inner cube }\ndef inner { translate 1 0 0 }\nuse outer use outer");
    assert_eq!(s.shapes.len(), 2);
    assert_eq!(s.shapes[1].world_from_object.w_axis.x, 2.0);
    // a push in one macro and the pop in another need not balance
    let s = read("def a { push translate 0 1 0 } def b { pop } use a cube use b cube");
    assert_eq!(s.shapes[1].world_from_object.w_axis.y, 0.0);
    // names with '.', '_' and digits
    assert_eq!(
        read("def my.part_v2 { cube } use my.part_v2").shapes.len(),
        1
    );
}

#[test]
fn booleans_make_trees_over_their_shapes() {
    let s = read("union cube push translate 2 0 0 difference sphere cone pop torus");
    let names: Vec<_> = s.shapes.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["cube", "sphere", "cone", "torus"]);
    assert_eq!(s.booleans.len(), 1);
    let name = |i: usize| s.shapes[i].name.clone();
    assert_eq!(
        s.booleans[0].to_text(&name),
        "union(cube, difference(sphere, cone))"
    );
    assert_eq!(
        s.booleans[0].polarities(),
        vec![(0, false), (1, false), (2, true)]
    );
    // the transform between the objects applies to the next one only by
    // the CT, as anywhere: the cone got translate 2 0 0 too
    assert_eq!(s.shapes[2].world_from_object, s.shapes[1].world_from_object);
    let two = read("intersection cube sphere difference cube cone");
    assert_eq!(two.booleans.len(), 2);
    assert_eq!(two.booleans[1].leaves(), vec![2, 3]);
}

#[test]
fn computed_mesh_normals_follow_the_scene_wide_shading() {
    // the cube of quads without normals: smooth shares the 8 vertices,
    // flat (even when stated after the mesh) splits them into 6 × 4
    let smooth = read("mesh quads.obj");
    let m = &smooth.shapes[0].mesh;
    assert_eq!((m.vertex_count(), m.triangle_count()), (8, 12));
    let s = 1.0 / 3f32.sqrt();
    assert!((m.normals[0] - Vec3::splat(-s)).length() < 1e-6);
    let flat = read("mesh quads.obj shading flat");
    let m = &flat.shapes[0].mesh;
    assert_eq!((m.vertex_count(), m.triangle_count()), (24, 12));
    // face 1 4 3 2 is z = -1, seen from outside
    assert_eq!(m.normals[0], Vec3::NEG_Z);
    // every face normal points out of the cube: the same way as its position
    for t in &m.triangles {
        let n = m.normals[t[2] as usize];
        let p = m.positions[t[2] as usize].truncate();
        assert!(n.dot(p) > 0.0);
    }
    // one file read twice is one mesh
    let both = read("mesh quads.obj mesh quads.obj");
    assert!(Arc::ptr_eq(&both.shapes[0].mesh, &both.shapes[1].mesh));
}

#[test]
fn mesh_files_are_found_next_to_the_scene_then_in_the_working_directory() {
    // cargo runs tests in the crate's folder
    let elsewhere = std::env::temp_dir();
    let s = parse_str("mesh tests/scenes/quads.obj", "x.sdl", &elsewhere).unwrap();
    assert_eq!(s.shapes[0].mesh.triangle_count(), 12);
}

#[test]
fn textures_hill_form_and_extended_form() {
    let s = read(
        "makePixmap 1 neat.bmp texture 1 cube\n\
         texture -1 cube parameters 7 4 1 0 0 0 0 1 cube\n\
         texture -2 cube texture -3 cube texture -4 cube texture 0 cube\n\
         texture checker 16 1 1 1 0 0 0 cube texture fakesphere cube texture none cube\n\
         texture image cool.bmp cube",
    );
    let tex: Vec<_> = s
        .shapes
        .iter()
        .map(|s| s.texturing.texture.clone())
        .collect();
    match &tex[0] {
        Some(TextureSource::Image(im)) => {
            assert_eq!((im.width, im.height), (3, 2));
            // the BMP's first row is its bottom row: red at the lower left
            assert_eq!(im.texel(0, 0), [255, 0, 0]);
            assert_eq!(im.texel(1, 0), [0, 255, 0]);
            assert_eq!(im.texel(0, 1), [0, 0, 255]);
        }
        other => panic!("{other:?}"),
    }
    let checker = |n, c1, c2| {
        Some(TextureSource::Procedural(ProceduralKind::Checker {
            n,
            color1: c1,
            color2: c2,
        }))
    };
    assert_eq!(tex[1], checker(8, Vec3::ONE, Vec3::ZERO));
    assert_eq!(tex[2], checker(4, Vec3::X, Vec3::Z));
    assert_eq!(
        tex[3],
        Some(TextureSource::Procedural(ProceduralKind::FakeSphere))
    );
    assert_eq!(
        tex[4],
        Some(TextureSource::Procedural(ProceduralKind::Wood))
    );
    assert_eq!(
        tex[5],
        Some(TextureSource::Procedural(ProceduralKind::Marble))
    );
    assert_eq!(tex[6], None);
    assert_eq!(tex[7], checker(16, Vec3::ONE, Vec3::ZERO));
    assert_eq!(
        tex[8],
        Some(TextureSource::Procedural(ProceduralKind::FakeSphere))
    );
    assert_eq!(tex[9], None);
    assert!(matches!(&tex[10], Some(TextureSource::Image(im)) if im.width == 4));
    // the same picture file is read once
    let s = read("makePixmap 1 neat.bmp makePixmap 2 neat.bmp texture 1 cube texture 2 cube");
    match (
        &s.shapes[0].texturing.texture,
        &s.shapes[1].texturing.texture,
    ) {
        (Some(TextureSource::Image(a)), Some(TextureSource::Image(b))) => {
            assert!(Arc::ptr_eq(a, b))
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn texture_state_env_and_bump_maps() {
    let s = read(
        "textureMode replace textureFilter mipmap textureWrap clamp perspectiveCorrect F\n\
         envMap cool.bmp bumpMap neat.bmp 2.5 cube envMap none bumpMap none cube",
    );
    let t = &s.shapes[0].texturing;
    assert_eq!(
        (t.mode, t.filter, t.wrap, t.perspective_correct),
        (
            TextureMode::Replace,
            TextureFilter::Mipmap,
            TextureWrap::Clamp,
            false
        )
    );
    assert_eq!(t.env_map.as_ref().map(|i| i.width), Some(4));
    assert_eq!(
        t.bump_map.as_ref().map(|b| (b.image.width, b.strength)),
        Some((3, 2.5))
    );
    let t = &s.shapes[1].texturing;
    assert!(t.env_map.is_none() && t.bump_map.is_none());
}

#[test]
fn parameters_4_place_the_texture_on_a_textured_square() {
    let s = read(
        "texture -2 parameters 4 -1 -1 1 1 square parameters 4 0 0 1 2 square cube\n\
         texture 0 square",
    );
    let st = |i: usize| -> Vec<(Vec3, Vec2)> {
        let m = &s.shapes[i].mesh;
        m.positions
            .iter()
            .map(|p| p.truncate())
            .zip(m.texcoords.iter().copied())
            .collect()
    };
    // -1 -1 1 1 changes nothing: s = (x + 1)/2, t = (y + 1)/2
    for (p, tc) in st(0) {
        assert_eq!(tc, Vec2::new((p.x + 1.0) / 2.0, (p.y + 1.0) / 2.0));
    }
    // s = (x − 0)/1, t = (y − 0)/2
    for (p, tc) in st(1) {
        assert_eq!(tc, Vec2::new(p.x, p.y / 2.0));
    }
    // no texture: the square's own coordinates
    for (p, tc) in st(3) {
        assert_eq!(tc, Vec2::new((p.x + 1.0) / 2.0, (p.y + 1.0) / 2.0));
    }
    // a cube is untouched by parameters 4
    assert_eq!(*s.shapes[2].mesh, *read("cube").shapes[0].mesh);
}

#[test]
fn shadow_receiver_marks_only_the_next_shape() {
    let s = read("cube shadowReceiver square sphere");
    let r: Vec<_> = s.shapes.iter().map(|s| s.shadow_receiver).collect();
    assert_eq!(r, [false, true, false]);
}

#[test]
fn files_that_are_not_utf8_and_crlf_read() {
    let s = tiler_sdl::parse_bytes(b"! \x96 cp1252\r\ncube\r\nsphere", "t.sdl", Path::new("."))
        .unwrap();
    assert_eq!(s.shapes.len(), 2);
}
