//! Whole frames, scene reading and tessellation excluded: a Gouraud scene
//! of ~1M triangles under 8 lights at 640x480 (`tests/scenes/bench/
//! gouraud_1m.sdl`; `glref --frames` renders the same file for the
//! comparison with Mesa) and a small scene where per-frame fixed costs show.
//!
//! `cargo bench --features bench --bench frame` (a few seconds per case; keep it short on a
//! shared machine). Sample counts are criterion's minimum.

use criterion::{criterion_group, criterion_main, Criterion};

mod common;
use common::{scene, threads};
use tiler_render::{Renderer, Threads};

fn frames(c: &mut Criterion) {
    let mut group = common::group(c, "frame");
    for (name, threads) in [
        ("gouraud_1m.sdl", threads()),
        ("small.sdl", 1),
        ("small.sdl", threads()),
    ] {
        let scene = scene(name);
        let size = (640, 480);
        let renderer = Renderer::new(&scene, Threads::new(threads).expect("threads"));
        let camera = renderer.scene_camera(size);
        group.bench_function(format!("{name}/640x480/t{threads}"), |b| {
            b.iter(|| renderer.render(&camera, size).expect("render"))
        });
    }
    group.finish();
}

criterion_group!(benches, frames);
criterion_main!(benches);
