//! Closed-form checks of the lighting equation through the whole pipeline.

use crate::common;

use tiler_render::{render, RenderOptions};
use tiler_scene::shapes::GenericShape;
use tiler_scene::{Light, Mat4, Material, Scene, Shape, Vec3};

fn shape(kind: GenericShape, world_from_object: Mat4, material: Material) -> Shape {
    common::shape(kind, (32, 16), world_from_object, material)
}

fn ortho_scene(lights: Vec<Light>, material: Material, global_ambient: Vec3) -> Scene {
    let mut scene = Scene::default();
    scene.settings.global_ambient = global_ambient;
    scene.camera = common::ortho_camera_over_xy();
    scene.lights = lights;
    scene.shapes.push(shape(
        GenericShape::Square,
        Mat4::from_scale(Vec3::new(10.0, 10.0, 1.0)),
        material,
    ));
    scene
}

fn to8(c: f32) -> i32 {
    (c.clamp(0.0, 1.0) * 255.0).round() as i32
}

#[test]
fn head_on_directional_light_gives_the_closed_form_everywhere() {
    let light = Light {
        ambient: Vec3::new(0.05, 0.02, 0.01),
        ..Light::directional(Vec3::Z, Vec3::new(0.6, 0.5, 0.4))
    };
    let material = Material {
        ambient: Vec3::new(0.3, 0.2, 0.1),
        diffuse: Vec3::new(0.5, 0.6, 0.7),
        specular: Vec3::new(0.2, 0.1, 0.05),
        emission: Vec3::new(0.05, 0.1, 0.02),
        shininess: 17.0,
    };
    let g = Vec3::new(0.2, 0.3, 0.4);
    // lambert = 1; h = normalize(s + (0,0,1)) = (0,0,1), so phong^f = 1.
    let expected = material.emission
        + material.ambient * g
        + material.ambient * light.ambient
        + material.diffuse * light.diffuse
        + material.specular * light.specular;
    let scene = ortho_scene(vec![light], material, g);
    for shade in [
        tiler_scene::ShadeModel::Flat,
        tiler_scene::ShadeModel::Gouraud,
        tiler_scene::ShadeModel::Phong,
    ] {
        let mut scene = scene.clone();
        scene.settings.shade_model = shade;
        let pic = render(
            &scene,
            RenderOptions {
                width: 40,
                height: 30,
                threads: 2,
            },
        )
        .unwrap();
        let want = [to8(expected.x), to8(expected.y), to8(expected.z)];
        for y in 0..30 {
            for x in 0..40 {
                let p = pic.pixel(x, y);
                for c in 0..3 {
                    assert!(
                        (p[c] as i32 - want[c]).abs() <= 1,
                        "{shade:?} pixel {x},{y}: {p:?} vs {want:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn spotlight_cone_edge_falls_where_the_cutoff_says() {
    // A spotlight 5 above the square pointing straight down, cutoff 20°: the
    // lit disk has radius 5·tan 20° on the square.
    let mut light = Light::point(Vec3::new(0.0, 0.0, 5.0), Vec3::ONE);
    light.spot_direction = -Vec3::Z;
    light.spot_cutoff = 20.0;
    let material = Material {
        ambient: Vec3::ZERO,
        diffuse: Vec3::ONE,
        ..Material::default()
    };
    let mut scene = ortho_scene(vec![light], material, Vec3::ZERO);
    scene.settings.shade_model = tiler_scene::ShadeModel::Phong;
    scene.settings.background = Vec3::ZERO;
    let (w, h) = (320, 240); // 40 pixels per unit
    let pic = render(
        &scene,
        RenderOptions {
            width: w,
            height: h,
            threads: 1,
        },
    )
    .unwrap();
    let radius = 5.0 * 20f64.to_radians().tan();
    let mut checked = 0;
    for py in 0..h {
        for px in 0..w {
            let x = -4.0 + (px as f64 + 0.5) / 40.0;
            let y = 3.0 - (py as f64 + 0.5) / 40.0;
            let r = (x * x + y * y).sqrt();
            let lit = pic.pixel(px, py)[0] > 0;
            if r < radius - 0.03 {
                assert!(lit, "pixel {px},{py} at r = {r} should be lit");
                checked += 1;
            } else if r > radius + 0.03 {
                assert!(!lit, "pixel {px},{py} at r = {r} should be dark");
            }
        }
    }
    assert!(checked > 1000);
}
