//! A bounded mutation loop over the fuzz targets of `fuzz/harness.rs`, on
//! the stable toolchain, so that CI fuzzes a little on every run: each
//! target's seeds (the repository's scenes, `tests/sdl-corpus/`, the
//! meshes, pictures and camera paths) are mutated — bytes flipped, words of
//! SDL inserted, ranges deleted, duplicated and spliced between seeds — with
//! a fixed random sequence, for `TILER_FUZZ_SECONDS` a target (default: a
//! second or two). Any panic or an input slower than 5 s fails the test
//! and leaves the input in `target/test-output/fuzz/`. docs/reliability.md
//! says how to run the libFuzzer targets for longer.

use crate::common;
#[path = "../fuzz/harness.rs"]
mod harness;

use std::fs;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// xorshift64*: a fixed sequence, the same on every run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Words worth inserting: every keyword, SDL structure, awkward numbers and
/// the names of files that exist.
fn dictionary() -> Vec<Vec<u8>> {
    let mut words: Vec<Vec<u8>> = tiler_sdl::statements::STATEMENTS
        .iter()
        .map(|s| s.keyword.as_bytes().to_vec())
        .collect();
    for w in [
        "{",
        "}",
        "def",
        "use",
        "!",
        "\n",
        " ",
        "0",
        "-1",
        "1e308",
        "1e-300",
        "4096",
        "8192",
        "nan",
        "inf",
        "2147483647",
        "-2147483649",
        "T",
        "F",
        "1.5",
        "assets/brick.png",
        "assets/rings8.bmp",
        "../../assets/cube.obj",
        "../../assets/Dodeca.3vn",
        "none",
        "image",
        "checker",
        "buffer",
        "f",
        "v",
        "vt",
        "vn",
        "/",
        "//",
        "-4",
        "P6",
        "#",
    ] {
        words.push(w.as_bytes().to_vec());
    }
    words
}

fn mutate(rng: &mut Rng, seeds: &[Vec<u8>], dict: &[Vec<u8>]) -> Vec<u8> {
    let mut data = seeds[rng.below(seeds.len())].clone();
    for _ in 0..1 + rng.below(8) {
        let len = data.len();
        let at = rng.below(len + 1);
        match rng.below(7) {
            0 if len > 0 => {
                let i = rng.below(len);
                data[i] ^= 1 << rng.below(8);
            }
            1 if len > 0 => {
                let i = rng.below(len);
                data[i] = rng.next() as u8;
            }
            2 | 3 => {
                let mut word = dict[rng.below(dict.len())].clone();
                word.insert(0, b' ');
                word.push(b' ');
                data.splice(at..at, word);
            }
            4 if len > 0 => {
                let end = (at + 1 + rng.below(64)).min(len);
                data.drain(at.min(end)..end);
            }
            5 if len > 0 => {
                let end = (at + 1 + rng.below(256)).min(len);
                let piece = data[at.min(end)..end].to_vec();
                let to = rng.below(data.len() + 1);
                data.splice(to..to, piece);
            }
            _ => {
                let other = &seeds[rng.below(seeds.len())];
                let from = rng.below(other.len() + 1);
                let end = (from + rng.below(512)).min(other.len());
                data.splice(at..at, other[from..end].iter().copied());
            }
        }
    }
    data.truncate(1 << 20);
    data
}

/// Files under `dir` (recursively) whose name ends in one of `exts`.
fn files(dir: &Path, exts: &[&str], out: &mut Vec<Vec<u8>>) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    let mut paths: Vec<PathBuf> = entries.map(|e| e.unwrap().path()).collect();
    paths.sort();
    for path in paths {
        if path.is_dir() {
            files(&path, exts, out);
        } else if exts.iter().any(|e| path.to_string_lossy().ends_with(e)) {
            out.push(fs::read(&path).unwrap());
        }
    }
}

fn seconds() -> f64 {
    std::env::var("TILER_FUZZ_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1.5)
}

/// Runs `target` on mutations of `seeds` for `seconds`; gives the count.
fn campaign(name: &str, seeds: &[Vec<u8>], seconds: f64, target: &dyn Fn(&[u8])) -> u64 {
    assert!(!seeds.is_empty(), "{name}: no seeds");
    let dict = dictionary();
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15 ^ name.len() as u64);
    let out = common::output_dir("fuzz");
    let start = Instant::now();
    let mut count = 0u64;
    // the seeds themselves first, then mutations
    let mut next = seeds.iter().cloned();
    while start.elapsed().as_secs_f64() < seconds {
        let input = next
            .next()
            .unwrap_or_else(|| mutate(&mut rng, seeds, &dict));
        let one = Instant::now();
        let result = catch_unwind(AssertUnwindSafe(|| target(&input)));
        let took = one.elapsed();
        count += 1;
        if result.is_err() || took > Duration::from_secs(5) {
            let file = out.join(format!("{name}-{count}.bin"));
            fs::write(&file, &input).unwrap();
            panic!(
                "{name}: input {count} {} ({took:?}); saved as {}",
                if result.is_err() {
                    "panicked"
                } else {
                    "was slow"
                },
                file.display()
            );
        }
    }
    eprintln!(
        "fuzz {name}: {count} inputs in {:.1} s",
        start.elapsed().as_secs_f64()
    );
    count
}

#[test]
fn mutated_inputs_never_panic() {
    let root = common::root();
    let scenes = root.join("tests/scenes");
    let assets = scenes.join("textures");
    let mut sdl = Vec::new();
    files(&scenes, &[".sdl", ".dat"], &mut sdl);
    files(
        &common::tests_dir().join("sdl-corpus"),
        &[".sdl", ".dat"],
        &mut sdl,
    );
    files(&root.join("examples"), &[".sdl"], &mut sdl);
    let (mut obj, mut vn, mut pictures, mut paths) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    files(&root.join("tests/assets"), &[".obj"], &mut obj);
    files(&root.join("tests/assets"), &[".3vn"], &mut vn);
    files(
        &assets.join("assets"),
        &[".png", ".bmp", ".ppm", ".jpg"],
        &mut pictures,
    );
    files(&root.join("examples"), &[".path"], &mut paths);
    let s = seconds();
    let mut total = 0;
    total += campaign("sdl", &sdl, s, &|d| harness::sdl(d, &assets));
    total += campaign("render", &sdl, s, &|d| harness::render(d, &assets));
    total += campaign("obj", &obj, s / 2.0, &harness::obj);
    total += campaign("3vn", &vn, s / 2.0, &harness::mesh3vn);
    total += campaign("picture", &pictures, s / 2.0, &harness::picture);
    total += campaign("camera_path", &paths, s / 2.0, &harness::camera_path);
    eprintln!("fuzz: {total} inputs in all");
    assert!(total > 100, "the loop ran");
}
