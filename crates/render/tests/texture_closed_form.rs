//! Closed-form texture checks through the whole pipeline (scenes built by
//! hand, no SDL): Blinn bump mapping of a linear height ramp, replace and
//! modulate of a uniform picture, and the sharing of prepared pictures.

mod common;

use std::sync::Arc;

use tiler_render::texture::SceneTextures;
use tiler_render::{render, RenderOptions};
use tiler_scene::shapes::{tessellate, GenericShape};
use tiler_scene::{
    BumpMap, Image, Light, Mat4, Material, MaterialPair, RayTraceFields, Scene, ShadeModel, Shape,
    TextureMode, TextureSource, TextureWrap, Texturing, Vec3,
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
