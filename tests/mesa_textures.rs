//! Textures against Mesa: every scene of `tests/scenes/textures/manifest.tsv`
//! (replace, modulate with a highlight, nearest/linear/mipmap on a plane to
//! the horizon, repeat and clamp, a photograph on a cube, sphere maps under
//! Gouraud and Phong, envMap with reflectivity 0.5, Hill's makePixmap /
//! texture n / parameters, procedural pictures, perspectiveCorrect T and F,
//! bump maps) is read with `tiler_sdl`, rendered with `tiler_render` on 2
//! threads and compared with the committed llvmpipe picture
//! `tests/ref/textures/NAME.png` (`scripts/make-refs.sh textures`).
//!
//! Pass: PSNR ≥ 45 dB and at most 0.1 % of the pixels off by more than 8.
//! Bump mapping differentiates the picture, so rounding differences are
//! amplified: Mesa's own two drivers differ there by 43.5 dB and 0.14 %
//! (`tests/ref/textures/noise.tsv`); its bound is that noise floor, 40 dB
//! and 0.5 %. On failure the tiler picture and a heat map are written to
//! `target/test-output/mesa_textures/`.

mod common;

use tiler_render::{Picture, RenderOptions, Renderer};

fn limits(name: &str) -> (f64, f64) {
    if name.starts_with("bump") {
        (40.0, 0.005)
    } else {
        (45.0, 0.001)
    }
}

fn render(name: &str, width: u32, height: u32) -> Result<Picture, String> {
    let path = common::tests_dir().join("scenes/textures").join(name);
    let scene = tiler_sdl::load_file(&path).map_err(|e| e.render())?;
    let options = RenderOptions {
        width,
        height,
        threads: 2,
    };
    let renderer = Renderer::new(&scene, options).map_err(|e| e.to_string())?;
    renderer
        .render(&renderer.scene_camera())
        .map_err(|e| e.to_string())
}

#[test]
fn textures_match_mesa() {
    let rows = common::manifest("textures");
    assert!(rows.len() >= 15, "the manifest lists {} scenes", rows.len());
    let refs = common::tests_dir().join("ref").join("textures");
    let out = common::output_dir("mesa_textures");
    let mut failures = Vec::new();
    let mut report = Vec::new();
    for row in &rows {
        let name = row.name().to_string();
        let (min_psnr, max_frac) = limits(&name);
        let result = (|| -> Result<common::Diff, String> {
            let picture = render(&row.scene, row.width, row.height)?;
            let reference = common::read_png(&refs.join(format!("{name}.png")))?;
            let diff = common::compare(&picture, &reference)
                .ok_or_else(|| "size differs from the reference".to_string())?;
            if diff.psnr_db < min_psnr || diff.frac_gt8 > max_frac {
                let tiler_png = out.join(format!("{name}.tiler.png"));
                let heat_png = out.join(format!("{name}.heat.png"));
                common::write_png(&tiler_png, &picture);
                common::write_png(&heat_png, &common::heat_map(&picture, &reference));
                return Err(format!(
                    "PSNR {:.2} dB (≥ {min_psnr}), frac_gt8 {:.6} (≤ {max_frac}), max_abs {}; see {}",
                    diff.psnr_db,
                    diff.frac_gt8,
                    diff.max_abs,
                    heat_png.display()
                ));
            }
            Ok(diff)
        })();
        match result {
            Ok(d) => report.push(format!(
                "{name:24} {:>8.2} dB  frac_gt8 {:.6}  max_abs {:3}",
                d.psnr_db, d.frac_gt8, d.max_abs
            )),
            Err(msg) => {
                report.push(format!("{name:24} FAILED"));
                failures.push(format!("{name} ({}): {msg}", row.purpose));
            }
        }
    }
    eprintln!("{}", report.join("\n"));
    assert!(
        failures.is_empty(),
        "{} of {} texture scenes differ from Mesa:\n{}",
        failures.len(),
        rows.len(),
        failures.join("\n")
    );
}

/// `perspectiveCorrect F` shows the unit's distortion: far from T (which
/// matches Mesa above), and the same as Mesa's `noperspective`.
#[test]
fn perspective_false_differs_from_true_by_a_large_margin() {
    let t = render("perspective_T.sdl", 256, 192).unwrap();
    let f = render("perspective_F.sdl", 256, 192).unwrap();
    let d = common::compare(&t, &f).unwrap();
    assert!(
        d.psnr_db < 25.0 && d.frac_gt8 > 0.05,
        "T and F too close: {:.2} dB, frac_gt8 {:.4}",
        d.psnr_db,
        d.frac_gt8
    );
    let refs = common::tests_dir().join("ref/textures");
    let mesa_f = common::read_png(&refs.join("perspective_F.png")).unwrap();
    let mesa_t = common::read_png(&refs.join("perspective_T.png")).unwrap();
    assert!(common::compare(&f, &mesa_f).unwrap().psnr_db >= 45.0);
    assert!(common::compare(&t, &mesa_t).unwrap().psnr_db >= 45.0);
    // Mesa's own T and F differ as much.
    assert!(common::compare(&mesa_t, &mesa_f).unwrap().psnr_db < 25.0);
}
