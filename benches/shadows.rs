//! Shadow buffers: `tests/scenes/bench/shadow_3lights.sdl` at 640x480 — a
//! spotlight (one perspective depth map), a point light (six) and a
//! directional light (one orthographic map) over ~103k triangles, Phong.
//!
//! * `frame`: a frame with the maps already built, as `tiler bench` and
//!   `tiler view` draw every frame after the first (the maps depend only on
//!   the scene, not on the camera, so a `Renderer` builds them once);
//! * `maps+frame`: `Renderer::new` (the eight depth maps rendered, on the
//!   shared thread pool) and one frame — what `glref --frames` does every frame,
//!   which re-renders its maps each time.
//!
//! `cargo bench --features bench --bench shadows` (a few seconds per case; keep it short on
//! a shared machine). Sample counts are criterion's minimum.

use criterion::{criterion_group, criterion_main, Criterion};

mod common;
use common::{scene, threads};
use tiler_render::{Renderer, Threads};

fn shadows(c: &mut Criterion) {
    let mut group = common::group(c, "shadows");
    let name = "shadow_3lights.sdl";
    let scene = scene(name);
    for threads in [1, threads()] {
        let size = (640, 480);
        let pool = Threads::new(threads).expect("threads");
        let renderer = Renderer::new(&scene, pool.clone());
        assert_eq!(
            renderer.shadow_maps(),
            8,
            "spot 1 + point 6 + directional 1"
        );
        let camera = renderer.scene_camera(size);
        group.bench_function(format!("{name}/640x480/t{threads}/frame"), |b| {
            b.iter(|| renderer.render(&camera, size).expect("render"))
        });
        group.bench_function(format!("{name}/640x480/t{threads}/maps+frame"), |b| {
            b.iter(|| {
                let r = Renderer::new(&scene, pool.clone());
                r.render(&camera, size).expect("render")
            })
        });
    }
    group.finish();
}

criterion_group!(benches, shadows);
criterion_main!(benches);
