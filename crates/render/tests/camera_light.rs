//! Shadows of a light that moves with the camera (`cameraLight`): cast from
//! its world place for the frame's camera, under shadow buffers and
//! projected shadows.
//!
//! * At the eye (what `cameraLight r g b` is), a light hides its shadows
//!   behind the casters: the picture is the one without shadows (projected:
//!   the same bytes; buffers: but for a few floor pixels beside the casters'
//!   outlines, nearer to them than half a map texel), while the floor point
//!   the eye cannot see behind a caster is found in its shadow.
//! * Off the eye (eye coordinates, as `glLightfv` gives them), it casts the
//!   shadow of the same light fixed in the world at the equivalent place:
//!   the same bytes where the camera's axes are the world's, within a few
//!   pixels of a shadow's edge where they are not.
//! * Its maps and polygons follow the camera, and only it.

use crate::common;

use std::sync::Arc;

use tiler_render::shadow::{CameraShadows, SceneShadows};
use tiler_render::{csg::SceneCsg, Picture, Renderer, Threads};
use tiler_scene::shapes::GenericShape;
use tiler_scene::{
    Camera, CameraSpec, DVec3, Light, Mat4, Material, ProjectionSpec, Scene, ShadeModel, Shadows,
    Shape, Vec3, Vec4,
};

const W: u32 = 240;
const H: u32 = 180;

fn material(diffuse: Vec3) -> Material {
    Material {
        ambient: Vec3::splat(0.3),
        diffuse,
        specular: Vec3::splat(0.3),
        emission: Vec3::ZERO,
        shininess: 10.0,
    }
}

fn shape(kind: GenericShape, world_from_object: Mat4, diffuse: Vec3) -> Shape {
    common::shape(kind, (48, 24), world_from_object, material(diffuse))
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
            m.push_triangle(a, a + 1, a + n + 2);
            m.push_triangle(a, a + n + 2, a + n + 1);
        }
    }
    m
}

fn camera_spec(eye: DVec3, look: DVec3, up: DVec3) -> CameraSpec {
    CameraSpec {
        set: Some((eye, look, up)),
        moves: vec![],
        projection: ProjectionSpec::Perspective {
            view_angle: 50.0,
            near_far: Some((0.5, 40.0)),
        },
    }
}

/// From (4, −5, 6), looking at the origin, z up.
fn oblique() -> CameraSpec {
    camera_spec(DVec3::new(4.0, -5.0, 6.0), DVec3::ZERO, DVec3::Z)
}

/// From (0, 0, 10) straight down, y up: the eye's axes are the world's.
fn above() -> CameraSpec {
    camera_spec(DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO, DVec3::Y)
}

/// An 8×8 floor at z = 0 (the receiver), a unit cube resting on it at the
/// origin, a sphere of radius 0.5 floating at (2, 1.5, 1.5); lit by
/// `lights` alone (and a global ambient).
fn scene(lights: Vec<Light>, shading: ShadeModel, shadows: Shadows, camera: CameraSpec) -> Scene {
    let mut scene = Scene::default();
    scene.settings.global_ambient = Vec3::splat(0.2);
    scene.settings.shade_model = shading;
    scene.settings.shadows = shadows;
    scene.camera = camera;
    scene.lights = lights
        .into_iter()
        .map(|l| Light {
            ambient: Vec3::splat(0.1),
            ..l
        })
        .collect();
    let mut floor = shape(
        GenericShape::Square,
        Mat4::from_scale(Vec3::new(4.0, 4.0, 1.0)),
        Vec3::new(0.7, 0.7, 0.6),
    );
    floor.mesh = Arc::new(grid(16));
    floor.shadow_receiver = true;
    scene.shapes.push(floor);
    scene.shapes.push(shape(
        GenericShape::Cube,
        Mat4::from_translation(Vec3::new(0.0, 0.0, 0.5)) * Mat4::from_scale(Vec3::splat(0.5)),
        Vec3::new(0.8, 0.2, 0.2),
    ));
    scene.shapes.push(shape(
        GenericShape::Sphere,
        Mat4::from_translation(Vec3::new(2.0, 1.5, 1.5)) * Mat4::from_scale(Vec3::splat(0.5)),
        Vec3::new(0.2, 0.3, 0.9),
    ));
    scene
}

fn with_shadows(scene: &Scene, shadows: Shadows) -> Scene {
    let mut s = scene.clone();
    s.settings.shadows = shadows;
    s
}

fn render(scene: &Scene, threads: usize) -> Picture {
    let r = Renderer::new(scene, Threads::new(threads).unwrap());
    r.render(&r.scene_camera((W, H)), (W, H)).unwrap()
}

/// The pixels where two pictures differ, and the largest difference.
fn diff(a: &Picture, b: &Picture) -> (Vec<(u32, u32)>, u8) {
    let mut at = Vec::new();
    let mut most = 0;
    for y in 0..a.height {
        for x in 0..a.width {
            let (p, q) = (a.pixel(x, y), b.pixel(x, y));
            let d = (0..3).map(|k| p[k].abs_diff(q[k])).max().unwrap();
            if d > 0 {
                at.push((x, y));
                most = most.max(d);
            }
        }
    }
    (at, most)
}

const SHADINGS: [ShadeModel; 3] = [ShadeModel::Flat, ShadeModel::Gouraud, ShadeModel::Phong];

/// `cameraLight`: what a student sees is the light at the eye hiding its
/// shadows behind the casters. Projected: the shadow polygons are the
/// casters' outlines seen from the eye, drawn only where the floor is the
/// visible surface: the same bytes. Buffers: every floor point the eye sees
/// the light sees too, except through the nearest texel of a map — a floor
/// pixel whose center lies within half a texel (seen from the light, that is
/// the eye) of a caster's outline may read the caster's depth. Measured on
/// this scene at 240×180: 1024² maps (the default) darken 2 (from above) and
/// 5 (oblique) pixels, 4096² maps 2 and 3, 256² maps 17 and 31; the bound
/// below is 1/20 of a percent of the picture (21 pixels), and every
/// such pixel is a floor pixel touching a caster in the picture (its 3×3
/// neighbourhood holds a caster pixel of the picture without the floor).
#[test]
fn a_light_at_the_eye_hides_its_shadows_behind_the_casters() {
    for camera in [oblique(), above()] {
        let light = Light::at_camera(Vec3::splat(0.8));
        // The casters alone, over the background: where they are.
        let mut casters = scene(vec![light], ShadeModel::Flat, Shadows::None, camera.clone());
        casters.shapes.remove(0);
        let bg = render(&casters, 1).pixel(0, 0);
        let casters = render(&casters, 1);
        let is_caster = |x: i64, y: i64| {
            x >= 0
                && y >= 0
                && x < W as i64
                && y < H as i64
                && casters.pixel(x as u32, y as u32) != bg
        };
        for shading in SHADINGS {
            let s = scene(vec![light], shading, Shadows::None, camera.clone());
            let plain = render(&s, 1);
            let projected = render(&with_shadows(&s, Shadows::Projected), 1);
            assert_eq!(plain, projected, "projected, {shading:?}");
            let buffer = render(&with_shadows(&s, Shadows::Buffer), 1);
            let (at, _) = diff(&plain, &buffer);
            assert!(
                at.len() <= (W * H / 2000) as usize,
                "{shading:?}: {} pixels differ",
                at.len()
            );
            for &(x, y) in &at {
                let (x, y) = (x as i64, y as i64);
                assert!(
                    !is_caster(x, y),
                    "{shading:?}: caster pixel {x},{y} changed"
                );
                let touches = (-1..=1).any(|dy| (-1..=1).any(|dx| is_caster(x + dx, y + dy)));
                assert!(
                    touches,
                    "{shading:?}: floor pixel {x},{y} far from a caster changed"
                );
                // Darker: the light's diffuse and specular removed.
                let (p, b) = (
                    plain.pixel(x as u32, y as u32),
                    buffer.pixel(x as u32, y as u32),
                );
                assert!(p.iter().zip(b).all(|(p, b)| *p >= b), "{p:?} {b:?}");
            }
        }
    }
}

/// The shadow of the light at the eye is really computed: the floor point
/// the eye cannot see behind the floating sphere is in that light's shadow,
/// a floor point in the open is lit — and with no bias at all the maps
/// shadow much of what the eye sees (acne), which they could not if the
/// light had none.
#[test]
fn the_floor_behind_a_caster_is_in_the_shadow_of_the_light_at_the_eye() {
    let light = Light::at_camera(Vec3::splat(0.8));
    let s = scene(vec![light], ShadeModel::Phong, Shadows::Buffer, oblique());
    let camera: Camera = s.camera(W as f64 / H as f64);
    let csg = SceneCsg::new(&s);
    let fixed = SceneShadows::new(&s);
    assert!(fixed.camera_lights);
    let made = CameraShadows::new(&s, &fixed, &csg, CameraShadows::places(&s, &camera));
    assert_eq!(made.maps[0].as_ref().map(Vec::len), Some(6));
    let buffers = fixed.buffers.as_ref().unwrap();
    let eye_from_world = camera.eye_from_world();
    let frame = buffers.for_frame(Some(&made), eye_from_world.inverse());
    let eye = |p: DVec3| (eye_from_world * p.extend(1.0)).truncate().as_vec3();
    // From (4, −5, 6) through the sphere's center (2, 1.5, 1.5) to the floor.
    let (e, c) = (DVec3::new(4.0, -5.0, 6.0), DVec3::new(2.0, 1.5, 1.5));
    let behind = e + (c - e) * (e.z / (e.z - c.z));
    assert!(behind.z.abs() < 1e-12 && behind.x.abs() < 4.0 && behind.y.abs() < 4.0);
    assert_eq!(frame.visibility(0, eye(behind)), 0.0, "{behind}");
    assert_eq!(frame.visibility(0, eye(DVec3::new(-2.0, -2.0, 0.0))), 1.0);
    // The same light fixed in the world at the eye agrees.
    let world = Light {
        moves_with_camera: false,
        position: e.as_vec3().extend(1.0),
        ..light
    };
    let w = scene(vec![world], ShadeModel::Phong, Shadows::Buffer, oblique());
    let wf = SceneShadows::new(&w);
    assert!(!wf.camera_lights);
    let wframe = wf
        .buffers
        .as_ref()
        .unwrap()
        .for_frame(None, eye_from_world.inverse());
    assert_eq!(wframe.visibility(0, eye(behind)), 0.0);
    // No bias: acne over the lit surfaces.
    let mut acne = s.clone();
    acne.settings.shadow_bias = 0.0;
    let (at, _) = diff(
        &render(&with_shadows(&s, Shadows::None), 1),
        &render(&acne, 1),
    );
    assert!(at.len() > (W * H / 20) as usize, "{} pixels", at.len());
}

/// Eye-space offsets of the test's camera lights, and a spotlight's
/// direction (eye coordinates): they cast visible shadows on the floor.
fn offsets() -> Vec<Light> {
    let point = Light {
        moves_with_camera: true,
        position: Vec4::new(2.5, 1.5, -3.0, 1.0),
        ..Light::point(Vec3::ZERO, Vec3::splat(0.8))
    };
    let spot = Light {
        position: Vec4::new(-1.5, 2.0, -2.0, 1.0),
        spot_direction: Vec3::new(0.3, -0.5, -1.0),
        spot_cutoff: 50.0,
        spot_exponent: 2.0,
        ..point
    };
    vec![point, spot]
}

/// The same light fixed in the world: position and spot direction carried
/// through the camera's frame by hand (world = eye + x·u + y·v + z·n).
fn fixed_in_the_world(light: Light, camera: &Camera) -> Light {
    let p = light.position.truncate().as_dvec3();
    let d = light.spot_direction.as_dvec3();
    let (u, v, n) = (camera.u, camera.v, camera.n);
    Light {
        moves_with_camera: false,
        position: (camera.eye + u * p.x + v * p.y + n * p.z)
            .as_vec3()
            .extend(1.0),
        spot_direction: (u * d.x + v * d.y + n * d.z).as_vec3(),
        ..light
    }
}

/// A camera light off the eye casts the shadow of the same light fixed in
/// the world at the equivalent place — a shadow that shows (hundreds of
/// pixels). From straight above the eye's axes are the world's and the
/// places are exact: the same bytes. From the oblique camera the world
/// place is rounded to f32 for the fixed light (the camera light's is
/// kept in f64): the same but for a few pixels (measured: 0–2 of some 500
/// in shadow) on a shadow's edge.
#[test]
fn a_camera_light_off_the_eye_casts_the_shadow_of_that_light_fixed_in_the_world() {
    for (camera, tolerance) in [(above(), 0), (oblique(), 6)] {
        for method in [Shadows::Buffer, Shadows::Projected] {
            for shading in SHADINGS {
                for light in offsets() {
                    let s = scene(vec![light], shading, method, camera.clone());
                    let cam = s.camera(W as f64 / H as f64);
                    let w = scene(
                        vec![fixed_in_the_world(light, &cam)],
                        shading,
                        method,
                        camera.clone(),
                    );
                    let (moving, fixed) = (render(&s, 1), render(&w, 1));
                    let what = format!("{method:?} {shading:?} {:?}", light.position);
                    let (at, _) = diff(&moving, &fixed);
                    assert!(at.len() <= tolerance, "{what}: {} pixels differ", at.len());
                    let (shadow, _) = diff(&moving, &render(&with_shadows(&s, Shadows::None), 1));
                    assert!(
                        shadow.len() > 300,
                        "{what}: a shadow of {} pixels",
                        shadow.len()
                    );
                }
            }
        }
    }
}

/// The maps (and polygons) of a camera light are made again only when the
/// camera puts the light elsewhere: not for the same camera, nor for a
/// resize; a frame after a move is the picture a new renderer draws
/// through that camera; the maps of the lights fixed in the world are made
/// once.
#[test]
fn camera_light_shadows_follow_the_camera_and_only_it() {
    let lights = vec![
        Light::at_camera(Vec3::splat(0.6)),
        Light::point(Vec3::new(4.0, 0.0, 4.0), Vec3::splat(0.4)),
    ];
    for method in [Shadows::Buffer, Shadows::Projected] {
        let s = scene(lights.clone(), ShadeModel::Gouraud, method, oblique());
        let r = Renderer::new(&s, Threads::new(2).unwrap());
        let buffers = usize::from(method == Shadows::Buffer);
        assert_eq!(
            (r.shadow_map_builds(), r.camera_shadow_builds()),
            (buffers, 0)
        );
        assert_eq!(r.shadow_maps(), 12 * buffers, "six maps each");
        let a = r.render(&r.scene_camera((W, H)), (W, H)).unwrap();
        assert_eq!(r.camera_shadow_builds(), 1);
        assert_eq!(r.render(&r.scene_camera((W, H)), (W, H)).unwrap(), a);
        // A resize changes the projection, not the light's place.
        let small = (W / 2 + 1, H / 2);
        r.render(&r.scene_camera(small), small).unwrap();
        assert_eq!(r.camera_shadow_builds(), 1);
        let mut other = r.scene_camera((W, H));
        other.slide(1.5, 0.5, 0.0);
        let b = r.render(&other, (W, H)).unwrap();
        assert_eq!(r.camera_shadow_builds(), 2);
        let fresh = Renderer::new(&s, Threads::new(1).unwrap());
        assert_eq!(fresh.render(&other, (W, H)).unwrap(), b, "{method:?}");
        assert_ne!(a, b);
        // Back to the first camera: made again (only the last is kept).
        assert_eq!(r.render(&r.scene_camera((W, H)), (W, H)).unwrap(), a);
        assert_eq!(r.camera_shadow_builds(), 3);
        assert_eq!(r.shadow_map_builds(), buffers);
    }
}

/// The same bytes for 1, 2 and 3 threads with camera lights.
#[test]
fn camera_light_shadows_are_the_same_for_any_thread_count() {
    for method in [Shadows::Buffer, Shadows::Projected] {
        for shading in SHADINGS {
            let mut lights = offsets();
            lights.push(Light::at_camera(Vec3::splat(0.3)));
            let s = scene(lights, shading, method, oblique());
            let one = render(&s, 1);
            assert_eq!(one, render(&s, 2), "{method:?} {shading:?}");
            assert_eq!(one, render(&s, 3), "{method:?} {shading:?}");
        }
    }
}

/// One renderer drawing frame after frame into one picture — the camera
/// flown, the size changed and back — gives each frame the bytes a new
/// renderer gives it: the buffers kept from frame to frame (vertices,
/// screen vertices, chunks, tiles) carry nothing over.
#[test]
fn frames_drawn_one_after_another_equal_frames_drawn_afresh() {
    for shading in [ShadeModel::Gouraud, ShadeModel::Phong] {
        let lights = vec![Light::point(Vec3::new(3.0, -2.0, 6.0), Vec3::ONE)];
        let scene = scene(lights, shading, Shadows::None, oblique());
        let kept = Renderer::new(&scene, Threads::new(2).unwrap());
        let mut picture = Picture::empty();
        let mut camera = kept.scene_camera((W, H));
        for (step, size) in [(W, H), (W + 37, H - 21), (W, H), (W / 3, H / 3)]
            .into_iter()
            .enumerate()
        {
            camera.slide(0.3, -0.2, 0.5 * step as f64);
            camera.yaw(7.0);
            kept.render_into(&camera, size, &mut picture).unwrap();
            let fresh = Renderer::new(&scene, Threads::new(2).unwrap());
            let want = fresh.render(&camera, size).unwrap();
            assert!(
                picture.rgb == want.rgb,
                "{shading:?}, frame {step} ({size:?}) differs from a new renderer's"
            );
        }
    }
}
