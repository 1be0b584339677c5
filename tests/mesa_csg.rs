//! The booleans against a geometry kernel: every scene of
//! `tests/scenes/csg/manifest.tsv` (intersection, difference, a nested
//! union, a nested boolean with Phong and a texture, a boolean casting a
//! shadow-buffer shadow) is rendered by tiler, which draws the boolean per
//! pixel, and compared with Mesa's picture of the same scene whose booleans
//! Manifold computed exactly from the same tessellated solids
//! (`tests/ref/csg/NAME.png`, made by `scripts/make-csg-refs.sh`: `tiler
//! export`, `scripts/csg_refs.py`, glref). The geometry is the same, so
//! the bar is the foundation's: PSNR ≥ 45 dB and at most 0.1 % of the
//! pixels off by more than 8. On failure the picture and a heat map are
//! written to `target/test-output/mesa_csg/`.

use crate::common;

#[test]
fn booleans_match_the_kernel_drawn_by_mesa() {
    let rows = common::manifest("csg");
    let names: Vec<&str> = rows.iter().map(|r| r.name()).collect();
    for want in ["intersection", "difference", "union", "nested", "shadow"] {
        assert!(names.contains(&want), "the csg manifest has no {want}");
    }
    common::check_set_against_mesa("csg", |_| {
        Some(common::Bar {
            min_psnr_db: 45.0,
            max_frac_gt8: 0.001,
        })
    });
}
