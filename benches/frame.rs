//! Whole frames, scene reading and tessellation excluded: a Gouraud scene
//! of ~1M triangles under 8 lights at 640x480 (`tests/scenes/bench/
//! gouraud_1m.sdl`; `glref --frames` renders the same file for the
//! comparison with Mesa) and a small scene where per-frame fixed costs show.
//!
//! `cargo bench --bench frame` (a few seconds per case; keep it short on a
//! shared machine). Sample counts are criterion's minimum.

use std::path::PathBuf;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use tiler_render::{RenderOptions, Renderer};

fn scene(name: &str) -> tiler_scene::Scene {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/scenes/bench")
        .join(name);
    tiler_sdl::load_file(&path).unwrap_or_else(|e| panic!("{}", e.render()))
}

fn threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

fn frames(c: &mut Criterion) {
    let mut group = c.benchmark_group("frame");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(4));
    for (name, threads) in [
        ("gouraud_1m.sdl", threads()),
        ("small.sdl", 1),
        ("small.sdl", threads()),
    ] {
        let scene = scene(name);
        let options = RenderOptions {
            width: 640,
            height: 480,
            threads,
        };
        let renderer = Renderer::new(&scene, options).expect("renderer");
        let camera = renderer.scene_camera();
        group.bench_function(format!("{name}/640x480/t{threads}"), |b| {
            b.iter(|| renderer.render(&camera).expect("render"))
        });
    }
    group.finish();
}

criterion_group!(benches, frames);
criterion_main!(benches);
