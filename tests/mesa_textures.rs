//! Textures against Mesa: every scene of `tests/scenes/textures/manifest.tsv`
//! (replace, modulate with a highlight, nearest/linear/mipmap on a plane to
//! the horizon, repeat and clamp, a photograph on a cube, sphere maps under
//! Gouraud and Phong, envMap with reflectivity 0.5, Hill's makePixmap /
//! texture n / parameters, procedural pictures, perspectiveCorrect T and F (F
//! also on a square the left plane cuts),
//! bump maps) is read with `tiler_sdl`, rendered with `tiler_render` on 2
//! threads and compared with the committed llvmpipe picture
//! `tests/ref/textures/NAME.png` (`scripts/make-refs.sh textures`).
//!
//! Pass: PSNR ≥ 45 dB and at most 0.1 % of the pixels off by more than 8.
//! Bump mapping differentiates the picture, so rounding differences are
//! amplified: Mesa's own two drivers differ there by 43.5 dB and 0.14 %
//! (`tests/ref/textures/noise.tsv`); its bound against llvmpipe is that
//! noise floor, 40 dB and 0.5 %, and against softpipe (float filtering) the
//! full bar (`bump_meets_the_full_bar_against_softpipe`). On failure the tiler picture and a heat map are written to
//! `target/test-output/mesa_textures/`.

use crate::common;

use tiler_render::Picture;

fn bar(name: &str) -> Option<common::Bar> {
    Some(if name.starts_with("bump") {
        common::Bar {
            min_psnr_db: 40.0,
            max_frac_gt8: 0.005,
        }
    } else {
        common::Bar {
            min_psnr_db: 45.0,
            max_frac_gt8: 0.001,
        }
    })
}

fn render(name: &str, width: u32, height: u32) -> Result<Picture, String> {
    common::render_scene("textures", name, width, height)
}

#[test]
fn textures_match_mesa() {
    let rows = common::manifest("textures");
    assert!(rows.len() >= 15, "the manifest lists {} scenes", rows.len());
    common::check_set_against_mesa("textures", bar);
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

/// Bump mapping against softpipe, Mesa's other driver, whose texture
/// filtering is in float (llvmpipe's bilinear weights have 8 bits, and the
/// central differences of a bump map amplify that): here the bump scene
/// meets the full bar, 45 dB and 0.1 %. `tests/ref/textures/softpipe/bump.png`
/// is `glref bump.sdl --size 256x192 --driver softpipe`.
#[test]
fn bump_meets_the_full_bar_against_softpipe() {
    let picture = render("bump.sdl", 256, 192).unwrap();
    let path = common::tests_dir().join("ref/textures/softpipe/bump.png");
    let softpipe = common::read_png(&path).unwrap();
    let d = common::compare(&picture, &softpipe).unwrap();
    assert!(
        d.psnr_db >= 45.0 && d.frac_gt8 <= 0.001,
        "bump vs softpipe: {:.2} dB, frac_gt8 {:.6}",
        d.psnr_db,
        d.frac_gt8
    );
}

/// `perspectiveCorrect F` on the `plane` (`plane_F.sdl`, not in the
/// manifest): its triangles reach points at infinity and pass behind the
/// eye, so the clipper cuts them by every plane, near included, and the new
/// corners must carry the whole triangle's screen-linear (s, t, q). Mesa
/// draws the rows above 130 (at 256×192) and leaves the rest black (its
/// `noperspective` clipping divides by w, which fails behind the eye): those
/// rows meet the full bar (the clip-space interpolation the clipper did
/// before gave 17.6 dB there). `tests/ref/textures/plane_F.png` is
/// `glref plane_F.sdl --size 256x192`.
#[test]
fn perspective_false_on_the_plane_meets_the_bar_where_mesa_draws() {
    let (w, h, rows) = (256u32, 192u32, 128u32);
    let picture = render("plane_F.sdl", w, h).unwrap();
    let path = common::tests_dir().join("ref/textures/plane_F.png");
    let mesa = common::read_png(&path).unwrap();
    // Mesa's broken part: black from row 130 down (should glref ever draw
    // it, this test is to compare the whole picture).
    let row_bytes = (w * 3) as usize;
    assert!(mesa.rgb[130 * row_bytes..].iter().all(|&c| c == 0));
    assert!(mesa.rgb[..rows as usize * row_bytes]
        .chunks_exact(3)
        .all(|p| p != [0, 0, 0]));
    let top = |p: &Picture| Picture {
        width: w,
        height: rows,
        rgb: p.rgb[..rows as usize * row_bytes].to_vec(),
    };
    let d = common::compare(&top(&picture), &top(&mesa)).unwrap();
    assert!(
        d.psnr_db >= 45.0 && d.frac_gt8 <= 0.001,
        "plane_F, rows 0..{rows}: {:.2} dB, frac_gt8 {:.6}",
        d.psnr_db,
        d.frac_gt8
    );
}
