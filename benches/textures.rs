//! Textured whole frames, scene reading and picture preparation (decoding,
//! mipmap chains) excluded:
//!
//! * `textured_quad.sdl` at 1920x1080: a full-screen quad, a photograph
//!   sampled bilinearly (`textureFilter linear`), `textureMode modulate`,
//!   lit per pixel with a specular highlight — the cost per textured pixel;
//! * `mipmap_plane.sdl` at 640x480: a plane receding to the horizon under
//!   trilinear mipmapping — minified lookups.
//!
//! Both are in `tests/scenes/bench/`, and `glref --frames` renders the same
//! files for the comparison with Mesa (docs/benchmarks.md).
//!
//! `cargo bench --features bench --bench textures` (a few seconds per case; keep it short on
//! a shared machine). Sample counts are criterion's minimum.

use criterion::{criterion_group, criterion_main, Criterion};

mod common;
use common::{scene, threads};
use tiler_render::{Renderer, Threads};

fn textures(c: &mut Criterion) {
    let mut group = common::group(c, "textures");
    for (name, width, height) in [
        ("textured_quad.sdl", 1920, 1080),
        ("mipmap_plane.sdl", 640, 480),
    ] {
        let scene = scene(name);
        for threads in [1, threads()] {
            let size = (width, height);
            let renderer = Renderer::new(&scene, Threads::new(threads).expect("threads"));
            let camera = renderer.scene_camera(size);
            group.bench_function(format!("{name}/{width}x{height}/t{threads}"), |b| {
                b.iter(|| renderer.render(&camera, size).expect("render"))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, textures);
criterion_main!(benches);
