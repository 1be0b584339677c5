//! Shadows against Mesa: every scene of `tests/scenes/shadows/manifest.tsv`
//! (projected shadows from point, spot and directional lights on plain and
//! textured receivers; shadow buffers from spot, point and directional
//! lights under flat, Gouraud and Phong shading; shadow buffers on textured
//! shapes, `buffer_textured_*`: modulate under Gouraud, Phong, flat and
//! `perspectiveCorrect F`) is read with `tiler_sdl`,
//! rendered with `tiler_render` at the manifest's size on 2 threads and
//! compared with the committed llvmpipe picture `tests/ref/shadows/NAME.png`
//! (made by glref: `scripts/make-refs.sh shadows`).
//!
//! Pass: PSNR ≥ 45 dB and at most 0.1 % of the pixels off by more than 8
//! (the foundation's bar, which the textured ones meet too — above the
//! 40 dB / 0.5 % asked of them; the two Mesa drivers agree at 50–∞ dB on
//! these, `tests/ref/shadows/noise.tsv`, softpipe failing `buffer_flat` and
//! `buffer_textured_flat`). On
//! failure the picture and a heat map are written to
//! `target/test-output/mesa_shadows/`.

use crate::common;

use tiler_render::{Renderer, Threads};

const MIN_PSNR_DB: f64 = 45.0;
const MAX_FRAC_GT8: f64 = 0.001;

#[test]
fn shadows_match_mesa() {
    let rows = common::manifest("shadows");
    assert!(rows.len() >= 13, "the manifest lists {} scenes", rows.len());
    let textured = rows
        .iter()
        .filter(|r| r.name().starts_with("buffer_textured_"))
        .count();
    assert!(textured >= 4, "{textured} textured shadow-buffer scenes");
    common::check_set_against_mesa("shadows", |_| {
        Some(common::Bar {
            min_psnr_db: MIN_PSNR_DB,
            max_frac_gt8: MAX_FRAC_GT8,
        })
    });
}

/// The shadows are really there: each scene with its shadows turned off
/// differs from the reference (so the comparison above cannot pass on a
/// renderer that ignores `shadows`).
#[test]
fn shadow_scenes_need_their_shadows() {
    let scenes = common::tests_dir().join("scenes").join("shadows");
    let refs = common::tests_dir().join("ref").join("shadows");
    for row in common::manifest("shadows") {
        let mut scene = tiler_sdl::load_file(&scenes.join(&row.scene)).unwrap();
        scene.settings.shadows = tiler_scene::Shadows::None;
        let size = (row.width, row.height);
        let renderer = Renderer::new(&scene, Threads::new(2).unwrap());
        let picture = renderer.render(&renderer.scene_camera(size), size).unwrap();
        let reference = common::read_png(&refs.join(format!("{}.png", row.name()))).unwrap();
        let diff = common::compare(&picture, &reference).unwrap();
        assert!(
            diff.frac_gt8 > 0.01,
            "{}: without shadows only {:.4} of the pixels change",
            row.scene,
            diff.frac_gt8
        );
    }
}

/// Every listed scene has its reference picture, of the manifest's size.
#[test]
fn every_shadow_scene_has_a_reference() {
    let refs = common::tests_dir().join("ref").join("shadows");
    for row in common::manifest("shadows") {
        let path = refs.join(format!("{}.png", row.name()));
        let picture = common::read_png(&path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!((picture.width, picture.height), (row.width, row.height));
    }
}

/// Under `textureMode replace` the color is the texture's alone, so shadow
/// buffers do not show (as projected shadows): every shape of the textured
/// scenes given the floor's texture under `replace` draws the same picture
/// with and without `shadows buffer`, whatever the shading.
#[test]
fn shadow_buffers_do_not_show_under_replace() {
    let scenes = common::tests_dir().join("scenes").join("shadows");
    for name in ["buffer_textured_gouraud", "buffer_textured_phong"] {
        let mut scene = tiler_sdl::load_file(&scenes.join(format!("{name}.sdl"))).unwrap();
        let texture = scene
            .shapes
            .iter()
            .find_map(|s| s.texturing.texture.clone())
            .expect("a textured shape");
        for shape in &mut scene.shapes {
            shape.texturing.texture = Some(texture.clone());
            shape.texturing.mode = tiler_scene::TextureMode::Replace;
        }
        let render = |scene: &tiler_scene::Scene| {
            let size = (160, 120);
            let renderer = Renderer::new(scene, Threads::new(2).unwrap());
            renderer
                .render(&renderer.scene_camera(size), size)
                .unwrap()
                .rgb
        };
        let shadowed = render(&scene);
        scene.settings.shadows = tiler_scene::Shadows::None;
        assert!(
            shadowed == render(&scene),
            "{name}: shadows show under replace"
        );
    }
}
