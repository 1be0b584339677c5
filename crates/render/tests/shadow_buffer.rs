//! Shadow buffers and projected shadows through the whole pipeline, on
//! scenes seen straight from above through an orthographic camera (20
//! pixels per unit, so world points map to known pixels): a cube resting on
//! a floor, lit obliquely. Expected values come from the same renderer with
//! the shadows off (a lit point keeps its color exactly) and with the
//! lights' diffuse and specular removed (a shadowed point keeps only the
//! ambient terms), and from the geometry of the shadow.

use crate::common;

use std::sync::Arc;

use tiler_render::{Picture, Renderer, Threads};
use tiler_scene::shapes::GenericShape;
use tiler_scene::{
    Camera, DVec3, Light, Mat4, Material, Projection, Scene, ShadeModel, Shadows, Shape, Vec3,
};

const W: u32 = 160;
const H: u32 = 120;

fn shape(kind: GenericShape, world_from_object: Mat4, material: Material) -> Shape {
    common::shape(kind, (48, 24), world_from_object, material)
}

fn material(diffuse: Vec3) -> Material {
    Material {
        ambient: Vec3::splat(0.3),
        diffuse,
        specular: Vec3::splat(0.3),
        emission: Vec3::ZERO,
        shininess: 10.0,
    }
}

/// A 8×8 floor at z = 0 (a square of 16×16 cells so that Gouraud follows
/// the light), a unit cube on it (footprint [−0.5, 0.5]², top at z = 1),
/// optionally a sphere of radius 0.5 floating at (2, 1.5, 1.5).
fn scene(light: Light, shading: ShadeModel, shadows: Shadows, sphere: bool) -> Scene {
    let mut scene = Scene::default();
    scene.settings.global_ambient = Vec3::splat(0.2);
    scene.settings.shade_model = shading;
    scene.settings.shadows = shadows;
    scene.camera = common::ortho_camera_over_xy();
    scene.lights = vec![Light {
        ambient: Vec3::splat(0.1),
        ..light
    }];
    let mut floor = shape(
        GenericShape::Square,
        Mat4::from_scale(Vec3::new(4.0, 4.0, 1.0)),
        material(Vec3::new(0.7, 0.7, 0.6)),
    );
    floor.mesh = Arc::new(grid(16));
    floor.shadow_receiver = true;
    scene.shapes.push(floor);
    scene.shapes.push(shape(
        GenericShape::Cube,
        Mat4::from_translation(Vec3::new(0.0, 0.0, 0.5)) * Mat4::from_scale(Vec3::splat(0.5)),
        material(Vec3::new(0.8, 0.2, 0.2)),
    ));
    if sphere {
        scene.shapes.push(shape(
            GenericShape::Sphere,
            Mat4::from_translation(Vec3::new(2.0, 1.5, 1.5)) * Mat4::from_scale(Vec3::splat(0.5)),
            material(Vec3::new(0.2, 0.3, 0.9)),
        ));
    }
    scene
}

/// An n×n grid over [−1, 1]² at z = 0, facing +z.
fn grid(n: u32) -> tiler_scene::Mesh {
    let mut m = tiler_scene::Mesh::default();
    for j in 0..=n {
        for i in 0..=n {
            let (s, t) = (i as f32 / n as f32, j as f32 / n as f32);
            m.push_vertex(
                Vec3::new(2.0 * s - 1.0, 2.0 * t - 1.0, 0.0),
                Vec3::Z,
                tiler_scene::Vec2::new(s, t),
            );
        }
    }
    for j in 0..n {
        for i in 0..n {
            let a = j * (n + 1) + i;
            m.triangles.push([a, a + 1, a + n + 2]);
            m.triangles.push([a, a + n + 2, a + n + 1]);
        }
    }
    m
}

fn render(scene: &Scene, threads: usize) -> Picture {
    let size = (W, H);
    let r = Renderer::new(scene, Threads::new(threads).unwrap());
    r.render(&r.scene_camera(size), size).unwrap()
}

/// The pixel whose center sees world point (x, y) from above.
fn px(x: f32, y: f32) -> (u32, u32) {
    (((x + 4.0) * 20.0) as u32, ((3.0 - y) * 20.0) as u32)
}

fn close(a: [u8; 3], b: [u8; 3]) -> bool {
    a.iter()
        .zip(b)
        .all(|(&p, q)| (p as i32 - q as i32).abs() <= 1)
}

/// Oblique lights from +x: the cube's shadow falls towards −x, from its
/// side x = −0.5 to x ≈ −1.5 (directional at 45°) or −2 (a point at (4, 0, 4)).
fn lights() -> Vec<(&'static str, Light)> {
    let spot = Light {
        spot_direction: Vec3::new(-1.0, 0.0, -1.0),
        spot_cutoff: 60.0,
        ..Light::point(Vec3::new(4.0, 0.0, 4.0), Vec3::splat(0.8))
    };
    vec![
        (
            "directional",
            Light::directional(Vec3::new(1.0, 0.0, 1.0), Vec3::splat(0.8)),
        ),
        ("spot", spot),
        (
            "point",
            Light::point(Vec3::new(4.0, 0.0, 4.0), Vec3::splat(0.8)),
        ),
    ]
}

fn ambient_only(mut scene: Scene) -> Scene {
    for l in &mut scene.lights {
        l.diffuse = Vec3::ZERO;
        l.specular = Vec3::ZERO;
    }
    scene.settings.shadows = Shadows::None;
    scene
}

/// At the default bias: no acne (every floor point the light sees is
/// exactly as lit as without shadows), no light leaking where the cube
/// touches the floor (two pixels beside its base on the shadow side are in
/// shadow), the shadow where the geometry puts it — for each light kind,
/// under Gouraud and Phong, and for both methods.
#[test]
fn lit_floor_is_unchanged_and_the_shadow_touches_the_cube() {
    for method in [Shadows::Buffer, Shadows::Projected] {
        for shading in [ShadeModel::Gouraud, ShadeModel::Phong, ShadeModel::Flat] {
            for (name, light) in lights() {
                let s = scene(light, shading, method, true);
                let with = render(&s, 2);
                let mut off = s.clone();
                off.settings.shadows = Shadows::None;
                let lit = render(&off, 2);
                let dark = render(&ambient_only(s.clone()), 2);
                let what = format!("{method:?} {shading:?} {name}");
                // The lit floor: x > 0.6 beside the cube, and far from every shadow.
                let mut checked = 0;
                for y in [-2.6f32, -1.8, -1.0, -0.2, 0.3] {
                    for x in [0.6f32, 1.0, 1.7, 2.5, 3.2, 3.8] {
                        if (x - 2.0).abs() < 1.2 && (y - 1.5).abs() < 1.2 {
                            continue; // under the sphere
                        }
                        let (i, j) = px(x, y);
                        assert!(
                            close(with.pixel(i, j), lit.pixel(i, j)),
                            "{what}: acne at ({x}, {y}): {:?} vs lit {:?}",
                            with.pixel(i, j),
                            lit.pixel(i, j)
                        );
                        checked += 1;
                    }
                }
                assert!(checked > 20);
                // In the cube's shadow, from two pixels beside its base on
                // (nearer, the bias of 0.05 along the light's axis lets the
                // floor within ~0.035 of the wall pass for lit).
                for x in [-0.58f32, -0.6, -0.9, -1.3] {
                    for y in [-0.4f32, 0.0, 0.4] {
                        let (i, j) = px(x, y);
                        assert!(
                            close(with.pixel(i, j), dark.pixel(i, j)),
                            "{what}: light at ({x}, {y}) in the shadow: \
                             {:?} vs ambient {:?} (lit {:?})",
                            with.pixel(i, j),
                            dark.pixel(i, j),
                            lit.pixel(i, j)
                        );
                        assert_ne!(dark.pixel(i, j), lit.pixel(i, j));
                    }
                }
            }
        }
    }
}

/// The lit part of the floor under a directional light is one color (the
/// equation is the same at every point of a plane): no acne pattern.
#[test]
fn lit_floor_under_a_directional_light_is_uniform() {
    let light = Light::directional(Vec3::new(1.0, 0.0, 1.0), Vec3::splat(0.8));
    for shading in [ShadeModel::Gouraud, ShadeModel::Phong] {
        let s = scene(light, shading, Shadows::Buffer, true);
        let p = render(&s, 2);
        let (i0, j0) = px(1.0, -2.0);
        let c = p.pixel(i0, j0);
        for j in px(0.0, -0.8).1..H {
            for i in px(0.8, 0.0).0..W {
                assert!(
                    close(p.pixel(i, j), c),
                    "{shading:?}: pixel ({i}, {j}) {:?} differs from {:?}",
                    p.pixel(i, j),
                    c
                );
            }
        }
    }
}

/// The maps are rendered once per renderer, in `Renderer::new`, and reused
/// by frames through different cameras (which do differ).
#[test]
fn shadow_maps_are_built_once_for_many_cameras() {
    let (_, light) = lights().remove(2);
    let s = scene(light, ShadeModel::Phong, Shadows::Buffer, true);
    let size = (W, H);
    let r = Renderer::new(&s, Threads::new(2).unwrap());
    assert_eq!(r.shadow_map_builds(), 1);
    assert_eq!(r.shadow_maps(), 6, "a point light has six maps");
    let a = r.render(&r.scene_camera(size), size).unwrap();
    let other = Camera::looking_at(
        DVec3::new(5.0, -6.0, 6.0),
        DVec3::ZERO,
        DVec3::Z,
        Projection::Perspective {
            view_angle: 45.0,
            aspect: W as f64 / H as f64,
            near: 1.0,
            far: 30.0,
        },
    );
    let b = r.render(&other, size).unwrap();
    let c = r.render(&r.scene_camera(size), size).unwrap();
    assert_ne!(a, b);
    assert_eq!(a, c);
    assert_eq!(r.shadow_map_builds(), 1);
    // A scene without shadow buffers builds none.
    let none = scene(light, ShadeModel::Phong, Shadows::Projected, true);
    let r = Renderer::new(&none, Threads::new(1).unwrap());
    assert_eq!((r.shadow_map_builds(), r.shadow_maps()), (0, 0));
    assert!(r.shadow_triangles() > 0);
}

/// The same picture for 1, 2 and 3 threads with shadows on.
#[test]
fn shadows_are_the_same_for_any_thread_count() {
    for method in [Shadows::Buffer, Shadows::Projected] {
        for shading in [ShadeModel::Gouraud, ShadeModel::Phong] {
            for (name, light) in lights() {
                let s = scene(light, shading, method, true);
                let one = render(&s, 1);
                assert_eq!(one, render(&s, 2), "{method:?} {shading:?} {name}");
                assert_eq!(one, render(&s, 3), "{method:?} {shading:?} {name}");
            }
        }
    }
}

/// `shadowSoftness k`: a penumbra between the lit and the shadowed colors
/// at the shadow's edge; the umbra and the lit floor as with hard shadows.
#[test]
fn softness_blurs_only_the_edge() {
    let light = Light::directional(Vec3::new(1.0, 0.0, 1.0), Vec3::splat(0.8));
    let mut s = scene(light, ShadeModel::Phong, Shadows::Buffer, false);
    s.settings.shadow_buffer_size = 256;
    let hard = render(&s, 2);
    s.settings.shadow_softness = 3;
    let soft = render(&s, 2);
    let lit = {
        let mut off = s.clone();
        off.settings.shadows = Shadows::None;
        render(&off, 2)
    };
    let dark = render(&ambient_only(s.clone()), 2);
    for (x, y) in [(-1.0f32, 0.0f32), (2.0, 2.0), (-3.0, -2.0)] {
        let (i, j) = px(x, y);
        assert_eq!(hard.pixel(i, j), soft.pixel(i, j), "({x}, {y})");
    }
    // The shadow's far edge (x ≈ −1.5): strictly between somewhere on it.
    let j = px(0.0, 0.0).1;
    let between = (px(-1.75, 0.0).0..px(-1.25, 0.0).0).any(|i| {
        let (c, l, d) = (soft.pixel(i, j)[0], lit.pixel(i, j)[0], dark.pixel(i, j)[0]);
        c > d + 2 && c + 2 < l
    });
    assert!(between, "no penumbra at the shadow's edge");
    assert_ne!(hard, soft);
}

/// Projected shadows are drawn only on receivers, where the receiver is
/// the visible surface: a non-receiver tile lying on the floor in the
/// shadow keeps its full lighting; overlapping shadows of two casters are
/// not darker than one.
#[test]
fn projected_shadows_only_on_visible_receivers_and_never_darker() {
    let light = Light::directional(Vec3::new(1.0, 0.0, 1.0), Vec3::splat(0.8));
    let mut s = scene(light, ShadeModel::Gouraud, Shadows::Projected, false);
    // A second cube floating above the first, [−0.4, 0]×[0, 0.4]×[1.3, 1.7]:
    // its shadow [−2.1, −1.3]×[0, 0.4] overlaps the first one's
    // [−1.5, −0.5]×[−0.5, 0.5].
    s.shapes.push(shape(
        GenericShape::Cube,
        Mat4::from_translation(Vec3::new(-0.2, 0.2, 1.5)) * Mat4::from_scale(Vec3::splat(0.2)),
        material(Vec3::new(0.2, 0.8, 0.2)),
    ));
    // A tile (not a receiver) on the floor inside the first cube's shadow.
    s.shapes.push(shape(
        GenericShape::Square,
        Mat4::from_translation(Vec3::new(-1.0, -0.3, 0.01)) * Mat4::from_scale(Vec3::splat(0.15)),
        material(Vec3::new(0.9, 0.9, 0.9)),
    ));
    let with = render(&s, 2);
    let mut off = s.clone();
    off.settings.shadows = Shadows::None;
    let lit = render(&off, 2);
    let dark = render(&ambient_only(s.clone()), 2);
    // The tile keeps its light.
    let (i, j) = px(-1.0, -0.3);
    assert_eq!(with.pixel(i, j), lit.pixel(i, j));
    assert_ne!(with.pixel(i, j), dark.pixel(i, j));
    // In one shadow, the other, or both: the plain ambient color.
    for (x, y) in [(-1.4, 0.2), (-1.8, 0.2), (-1.0, 0.1), (-0.7, -0.3)] {
        let (i, j) = px(x, y);
        assert_eq!(with.pixel(i, j), dark.pixel(i, j), "({x}, {y})");
        assert_ne!(lit.pixel(i, j), dark.pixel(i, j), "({x}, {y})");
    }
}
