//! Closed-form texture checks through the whole pipeline (scenes built by
//! hand, no SDL): Blinn bump mapping of a linear height ramp, replace and
//! modulate of a uniform picture, the sharing of prepared pictures, and
//! `perspectiveCorrect F` on a triangle crossing the near plane.

use crate::common;

use std::sync::Arc;

use tiler_render::texture::SceneTextures;
use tiler_render::{render, RenderOptions};
use tiler_scene::shapes::{tessellate, GenericShape};
use tiler_scene::{
    BumpMap, CameraSpec, DVec3, Image, Light, Mat4, Material, MaterialPair, Mesh, ProjectionSpec,
    RayTraceFields, Scene, ShadeModel, Shape, TextureFilter, TextureMode, TextureSource,
    TextureWrap, Texturing, Vec2, Vec3,
};

const W: u32 = 40;
const H: u32 = 30;

/// A 10×10 square under an orthographic camera looking down −z: the view
/// (8 × 6 units) sees s, t ∈ [0.3, 0.7] × [0.35, 0.65].
fn square_scene(light_dir: Vec3, material: Material, texturing: Texturing) -> Scene {
    let mut scene = Scene::default();
    scene.settings.global_ambient = Vec3::ZERO;
    scene.settings.background = Vec3::ZERO;
    scene.camera = common::ortho_camera_over_xy();
    scene.lights = vec![Light::directional(light_dir, Vec3::ONE)];
    scene.shapes.push(Shape {
        name: "square".into(),
        origin: "test".into(),
        mesh: Arc::new(tessellate(GenericShape::Square, 1, 1)),
        world_from_object: Mat4::from_scale(Vec3::new(10.0, 10.0, 1.0)),
        material: MaterialPair {
            front: material,
            back: material,
        },
        texturing,
        ray_trace: RayTraceFields::default(),
        shadow_receiver: false,
        is_plane: false,
        parameters: Vec::new(),
    });
    scene
}

fn diffuse_only(kd: f32) -> Material {
    Material {
        ambient: Vec3::ZERO,
        diffuse: Vec3::splat(kd),
        specular: Vec3::ZERO,
        emission: Vec3::ZERO,
        shininess: 1.0,
    }
}

/// 256 × 4 gray ramp: texel i has value i, so g(s) = (256·s − ½)/255
/// between the first and last texel centers.
fn ramp() -> Arc<Image> {
    let mut texels = Vec::new();
    for _ in 0..4 {
        for i in 0..256u32 {
            texels.push([i as u8; 3]);
        }
    }
    Arc::new(Image {
        width: 256,
        height: 4,
        texels,
        name: "ramp".into(),
    })
}

fn uniform(c: [u8; 3]) -> Arc<Image> {
    Arc::new(Image {
        width: 4,
        height: 4,
        texels: vec![c; 16],
        name: "uniform".into(),
    })
}

fn pixels(scene: &Scene) -> Vec<[u8; 3]> {
    let pic = render(
        scene,
        RenderOptions {
            width: W,
            height: H,
            threads: 2,
        },
    )
    .unwrap();
    (0..H)
        .flat_map(|y| (0..W).map(move |x| (x, y)))
        .map(|(x, y)| pic.pixel(x, y))
        .collect()
}

fn assert_all(scene: &Scene, want: [i32; 3], what: &str) {
    for (i, p) in pixels(scene).iter().enumerate() {
        for c in 0..3 {
            assert!(
                (p[c] as i32 - want[c]).abs() <= 1,
                "{what}: pixel {i}: {p:?}, expected {want:?}"
            );
        }
    }
}

fn to8(c: f32) -> i32 {
    (c.clamp(0.0, 1.0) * 255.0).round() as i32
}

fn bumped(strength: f32) -> Texturing {
    Texturing {
        wrap: TextureWrap::Clamp,
        bump_map: Some(BumpMap {
            image: ramp(),
            strength,
        }),
        ..Texturing::default()
    }
}

/// texture_u = strength·(g(s + 1/256) − g(s − 1/256))·128 = strength·256/255,
/// texture_v = 0. The modelview scales the square by 10, so in eye space
/// p_u = (20, 0, 0), p_v = (0, 20, 0), and with m = z:
/// d = (m × p_v)·t_u = (−20·t_u, 0, 0). With 20·t_u = 1, m' = (−1, 0, 1)/√2.
const STRENGTH: f32 = 0.05 * 255.0 / 256.0;

#[test]
fn a_linear_height_ramp_tilts_every_normal_the_same_way() {
    let kd = 0.8;
    // Head-on light: lambert = m'·z = 1/√2 everywhere, whatever `shading` says.
    for shade in [ShadeModel::Flat, ShadeModel::Gouraud, ShadeModel::Phong] {
        let mut scene = square_scene(Vec3::Z, diffuse_only(kd), bumped(STRENGTH));
        scene.settings.shade_model = shade;
        let v = to8(kd / 2f32.sqrt());
        assert_all(&scene, [v; 3], &format!("head-on, {shade:?}"));
    }
    // Light from (−1, 0, 1): along m', lambert 1.
    let scene = square_scene(
        Vec3::new(-1.0, 0.0, 1.0),
        diffuse_only(kd),
        bumped(STRENGTH),
    );
    assert_all(&scene, [to8(kd); 3], "light along m'");
    // Light from (1, 0, 1): perpendicular to m', lambert 0.
    let scene = square_scene(Vec3::new(1.0, 0.0, 1.0), diffuse_only(kd), bumped(STRENGTH));
    assert_all(&scene, [0; 3], "light perpendicular to m'");
    // Strength 0: the flat square, lambert 1.
    let scene = square_scene(Vec3::Z, diffuse_only(kd), bumped(0.0));
    assert_all(&scene, [to8(kd); 3], "strength 0");
}

#[test]
fn replace_and_modulate_of_a_uniform_picture() {
    let tex = [64u8, 128, 255];
    let tc = Vec3::new(64.0, 128.0, 255.0) / 255.0;
    let material = Material {
        specular: Vec3::splat(0.25),
        shininess: 5.0,
        ..diffuse_only(0.6)
    };
    for mode in [TextureMode::Replace, TextureMode::Modulate] {
        for shade in [ShadeModel::Flat, ShadeModel::Gouraud, ShadeModel::Phong] {
            let texturing = Texturing {
                texture: Some(TextureSource::Image(uniform(tex))),
                mode,
                ..Texturing::default()
            };
            let mut scene = square_scene(Vec3::Z, material, texturing);
            scene.settings.shade_model = shade;
            // Head-on: lambert = 1, h = z so phong^f = 1. Replace: the
            // picture; modulate: picture·diffuse + specular (added after).
            let c = match mode {
                TextureMode::Replace => tc,
                TextureMode::Modulate => tc * 0.6 + Vec3::splat(0.25),
            };
            assert_all(
                &scene,
                [to8(c.x), to8(c.y), to8(c.z)],
                &format!("{mode:?}, {shade:?}"),
            );
        }
    }
}

#[test]
fn a_picture_is_prepared_once_for_all_its_shapes() {
    let image = ramp();
    let texturing = Texturing {
        texture: Some(TextureSource::Image(image.clone())),
        bump_map: Some(BumpMap {
            image: image.clone(),
            strength: 1.0,
        }),
        ..Texturing::default()
    };
    let mut scene = square_scene(Vec3::Z, diffuse_only(0.5), texturing);
    let shape = scene.shapes[0].clone();
    for _ in 0..5 {
        scene.shapes.push(shape.clone());
    }
    let textures = SceneTextures::new(&scene);
    assert_eq!(textures.distinct, 1);
    let first = textures.shapes[0].texture.as_ref().unwrap();
    for s in &textures.shapes {
        assert!(Arc::ptr_eq(first, s.texture.as_ref().unwrap()));
        assert!(Arc::ptr_eq(first, s.bump.as_ref().unwrap()));
    }
}

/// `perspectiveCorrect F` on one triangle lying on the floor y = −1 with a
/// corner behind the eye (z = +2; the eye at the origin looks down −z), so
/// that the near plane (and, before it, both side planes: that corner has
/// w < 0) cut it. OpenGL's `noperspective` s is the affine function of the
/// window position that takes the corners' s at their projections (the
/// corner behind the eye projects through the center, on the other side):
/// computed here in f64 from the corners alone. The picture is a 256-texel
/// ramp (texel i has gray i) under `replace`, `nearest`, `repeat`, so a
/// pixel reads ⌊256·frac s⌋. Every pixel whose 3×3 neighbourhood sees the
/// triangle in front of the near plane (a ray cast per pixel center) must
/// be within one texel of it. (Mesa cannot be the reference: both its
/// drivers leave a near-clipped `noperspective` triangle black.)
#[test]
fn screen_linear_texture_on_a_triangle_crossing_the_near_plane() {
    const W: u32 = 96;
    const H: u32 = 72;
    let (fovy, near, far) = (60.0f64, 0.5f64, 20.0f64);
    let corners = [
        (DVec3::new(-2.0, -1.0, -4.0), 0.1),
        (DVec3::new(0.0, -1.0, 2.0), 0.3),
        (DVec3::new(2.0, -1.0, -4.0), 0.9),
    ];
    let mut mesh = Mesh::default();
    for (p, s) in corners {
        mesh.push_vertex(p.as_vec3(), Vec3::Y, Vec2::new(s as f32, 0.5));
    }
    mesh.triangles.push([0, 1, 2]);
    let mut shape = Shape::new(
        "triangle",
        Arc::new(mesh),
        Mat4::IDENTITY,
        diffuse_only(1.0),
    );
    shape.texturing = Texturing {
        texture: Some(TextureSource::Image(ramp())),
        mode: TextureMode::Replace,
        filter: TextureFilter::Nearest,
        wrap: TextureWrap::Repeat,
        perspective_correct: false,
        ..Texturing::default()
    };
    let mut scene = Scene::default();
    scene.settings.background = Vec3::ZERO;
    scene.camera = CameraSpec {
        set: Some((DVec3::ZERO, DVec3::new(0.0, 0.0, -1.0), DVec3::Y)),
        moves: vec![],
        projection: ProjectionSpec::Perspective {
            view_angle: fovy,
            near_far: Some((near, far)),
        },
    };
    scene.shapes.push(shape);
    let pic = render(
        &scene,
        RenderOptions {
            width: W,
            height: H,
            threads: 2,
        },
    )
    .unwrap();

    // gluPerspective: ndc = (f/aspect·x, f·y) / −z.
    let (f, aspect) = (1.0 / (fovy.to_radians() / 2.0).tan(), W as f64 / H as f64);
    let ndc = |p: DVec3| (f / aspect * p.x / -p.z, f * p.y / -p.z);
    let q = corners.map(|(p, s)| (ndc(p), s));
    // s = α·x + β·y + γ through the three projected corners (Cramer).
    let [((x0, y0), s0), ((x1, y1), s1), ((x2, y2), s2)] = q;
    let det = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
    let alpha = ((s1 - s0) * (y2 - y0) - (s2 - s0) * (y1 - y0)) / det;
    let beta = ((x1 - x0) * (s2 - s0) - (x2 - x0) * (s1 - s0)) / det;
    let gamma = s0 - alpha * x0 - beta * y0;
    let pixel_ndc = |px: i64, py: i64| {
        (
            2.0 * (px as f64 + 0.5) / W as f64 - 1.0,
            1.0 - 2.0 * (py as f64 + 0.5) / H as f64,
        )
    };
    // Whether the pixel center's ray meets the triangle between the near
    // and far planes.
    let sees = |px: i64, py: i64| {
        let (x, y) = pixel_ndc(px, py);
        let dir = DVec3::new(x * aspect / f, y / f, -1.0);
        if dir.y >= 0.0 {
            return false;
        }
        let p = dir * (-1.0 / dir.y);
        if -p.z < near || -p.z > far {
            return false;
        }
        // Inside the triangle in (x, z): same side of each edge.
        let e = |a: DVec3, b: DVec3| (b.x - a.x) * (p.z - a.z) - (b.z - a.z) * (p.x - a.x);
        let d = [
            e(corners[0].0, corners[1].0),
            e(corners[1].0, corners[2].0),
            e(corners[2].0, corners[0].0),
        ];
        d.iter().all(|&d| d > 0.0) || d.iter().all(|&d| d < 0.0)
    };
    let (mut checked, mut off, mut worst, mut example) = (0, 0, 0, String::new());
    for py in 0..H as i64 {
        for px in 0..W as i64 {
            if !(-1..=1).all(|dy| (-1..=1).all(|dx| sees(px + dx, py + dy))) {
                continue;
            }
            let (x, y) = pixel_ndc(px, py);
            let s = alpha * x + beta * y + gamma;
            let want = ((s - s.floor()) * 256.0).floor() as i32;
            let got = pic.pixel(px as u32, py as u32);
            assert!(
                got[0] == got[1] && got[1] == got[2],
                "({px}, {py}): {got:?}"
            );
            // Circular distance: frac wraps 255 to 0.
            let d = (got[0] as i32 - want).rem_euclid(256);
            let d = d.min(256 - d);
            if d > worst {
                worst = d;
                example = format!("({px}, {py}): gray {}, s = {s:.5} gives {want}", got[0]);
            }
            off += (d > 1) as usize;
            checked += 1;
        }
    }
    assert!(
        off == 0,
        "{off} of {checked} pixels more than a texel from the screen-linear s; worst {example}"
    );
    // The triangle fills much of the lower half of the picture.
    assert!(
        checked > (W * H / 6) as usize,
        "only {checked} pixels checked (worst {worst})"
    );
}
