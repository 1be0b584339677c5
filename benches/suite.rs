//! The whole bench suite of `tests/scenes/bench/manifest.tsv`: one frame
//! of each scene at its manifest size, on 2 threads (the machine's CPUs
//! when fewer), scene reading and tessellation excluded. The generated
//! OBJ scene (`target/bench/obj_1m.sdl`) is benched when
//! `scripts/make-bench-mesh.py` has made it, and skipped otherwise.
//! `scripts/bench-vs-mesa.sh` runs the same scenes against Mesa's
//! llvmpipe; this is the same work inside criterion.
//!
//! `cargo bench --features bench --bench suite` (criterion's minimum samples; minutes in all).

use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, Criterion};

mod common;
use tiler_render::{Renderer, Threads};

fn suite(c: &mut Criterion) {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dir = root.join("tests/scenes/bench");
    let manifest = std::fs::read_to_string(dir.join("manifest.tsv")).expect("manifest");
    let threads = common::threads().min(2);
    let mut group = common::group(c, "suite");
    for line in manifest.lines().skip(1).filter(|l| !l.trim().is_empty()) {
        let f: Vec<&str> = line.split('\t').collect();
        let (name, size) = (f[0], f[1]);
        let path = if name.starts_with("target/") {
            root.join(name)
        } else {
            dir.join(name)
        };
        if !path.exists() {
            eprintln!(
                "suite: {} not made (scripts/make-bench-mesh.py): skipped",
                path.display()
            );
            continue;
        }
        let scene = tiler_sdl::load_file(&path).unwrap_or_else(|e| panic!("{}", e.render()));
        let (w, h) = size.split_once('x').expect("WxH");
        let wh = (w.parse().expect("width"), h.parse().expect("height"));
        let renderer = Renderer::new(&scene, Threads::new(threads).expect("threads"));
        let camera = renderer.scene_camera(wh);
        group.bench_function(format!("{name}/{size}/t{threads}"), |b| {
            b.iter(|| renderer.render(&camera, wh).expect("render"))
        });
    }
    group.finish();
}

criterion_group!(benches, suite);
criterion_main!(benches);
