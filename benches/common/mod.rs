//! What the whole-frame benchmarks share: reading a scene of
//! `tests/scenes/bench/` (not timed) and the group settings that keep a run
//! short on a shared 2-core machine.

use std::path::PathBuf;
use std::time::Duration;

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion};

/// A scene of `tests/scenes/bench/`, read and tessellated (not every bench
/// reads one this way).
#[allow(dead_code)]
pub fn scene(name: &str) -> tiler_scene::Scene {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/scenes/bench")
        .join(name);
    tiler_sdl::load_file(&path).unwrap_or_else(|e| panic!("{}", e.render()))
}

/// The machine's threads.
pub fn threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// A benchmark group with criterion's minimum sample count and short times.
pub fn group<'a>(c: &'a mut Criterion, name: &str) -> BenchmarkGroup<'a, WallTime> {
    let mut group = c.benchmark_group(name);
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(4));
    group
}
