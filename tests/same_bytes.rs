//! Same pictures, byte for byte: every scene under `tests/scenes/` (and the
//! built-in default scene) rendered at two sizes, one of them odd, on 1, 2
//! and 3 threads, under every SIMD variant this CPU has (`TILER_SIMD`,
//! `tiler_render::simd`), hashed and compared with `tests/hashes/scenes.tsv`.
//!
//! The same test renders every scene again through the scalar per-pixel
//! fragment programs (`simd::force_per_pixel`), and 40 random scenes of
//! every program's state both ways under every variant: the queued and
//! lane programs give the scalar path's bytes.
//!
//! The hashes guard refactorings and speed work that must not change a
//! picture; they were recorded before the renderer's core was reshaped, on
//! pictures that the Mesa tests (`tests/mesa_*.rs`) check against OpenGL.
//! A commit that changes pictures on purpose says so, re-checks the Mesa
//! fixtures and re-records the hashes deliberately with
//!
//!     TILER_BLESS_HASHES=1 cargo test --release --test same_bytes
//!
//! (and `git diff tests/hashes/scenes.tsv` shows which pictures changed).

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use tiler_render::{Renderer, Threads};

const SIZES: [(u32, u32); 2] = [(320, 240), (211, 157)];
const THREADS: [usize; 3] = [1, 2, 3];

/// FNV-1a, 64 bits, over the size and the RGB bytes.
fn fnv1a(width: u32, height: u32, rgb: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in width
        .to_le_bytes()
        .iter()
        .chain(height.to_le_bytes().iter())
        .chain(rgb)
    {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

fn scenes(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("read tests/scenes")
        .map(|e| e.expect("dir entry").path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            scenes(&p, out);
        } else if p.extension().is_some_and(|e| e == "sdl") {
            out.push(p);
        }
    }
}

fn hashes_path() -> PathBuf {
    common::tests_dir().join("hashes").join("scenes.tsv")
}

/// Renders `scene` at every size and thread count; the key is
/// `NAME\tWxH` and all thread counts must agree. One renderer per thread
/// count draws every size (as a window resize does), so the pictures also
/// show that a renderer's preparation does not depend on the size. The
/// renderer on 3 threads draws in waves of one assembly chunk (256 to
/// 4096 triangles) instead of 64, so every scene bigger than a chunk also shows
/// that the picture does not depend on where a frame's waves are cut.
fn hash_scene(name: &str, scene: &tiler_scene::Scene, got: &mut BTreeMap<String, String>) {
    let mut first: [Option<u64>; SIZES.len()] = [None; SIZES.len()];
    for threads in THREADS {
        let mut renderer = Renderer::new(scene, Threads::new(threads).expect("threads"));
        if threads == 3 {
            renderer.set_wave(1);
        }
        for (k, size) in SIZES.into_iter().enumerate() {
            let picture = renderer
                .render(&renderer.scene_camera(size), size)
                .expect("render");
            let h = fnv1a(picture.width, picture.height, &picture.rgb);
            match first[k] {
                None => first[k] = Some(h),
                Some(f) => assert_eq!(
                    f, h,
                    "{name} at {}x{}: {threads} threads differ from 1 thread",
                    size.0, size.1
                ),
            }
        }
    }
    for (k, (width, height)) in SIZES.into_iter().enumerate() {
        got.insert(
            format!("{name}\t{width}x{height}"),
            format!("{:016x}", first[k].expect("hashed")),
        );
    }
}

/// Every variant, and the scalar per-pixel fragment programs
/// (`simd::force_per_pixel`) against the queued and lane programs: the
/// lane paths give the bytes of the scalar path on every scene. One test,
/// so that the process-wide switches are set by one thread at a time.
#[test]
fn every_scene_renders_to_the_recorded_bytes_under_every_simd_variant() {
    let variants = tiler_render::simd::available();
    eprintln!("SIMD variants on this CPU: {variants:?}");
    for isa in variants {
        assert!(tiler_render::simd::force(isa));
        check_all_scenes(isa.name());
    }
    if std::env::var_os("TILER_BLESS_HASHES").is_some() {
        return;
    }
    tiler_render::simd::force_per_pixel(true);
    for isa in tiler_render::simd::available() {
        assert!(tiler_render::simd::force(isa));
        check_all_scenes(&format!("{} per pixel", isa.name()));
    }
    tiler_render::simd::force_per_pixel(false);
    random_scenes_render_alike_queued_and_per_pixel();
}

/// xorshift32: the random scenes' numbers.
struct Rng(u32);

impl Rng {
    fn next(&mut self) -> u32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 17;
        self.0 ^= self.0 << 5;
        self.0
    }
    /// In [lo, hi).
    fn f(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * (self.next() >> 8) as f32 / (1u32 << 24) as f32
    }
    /// True one time in `n`.
    fn one_in(&mut self, n: u32) -> bool {
        self.next().is_multiple_of(n)
    }
    fn pick<'a>(&mut self, words: &[&'a str]) -> &'a str {
        words[self.next() as usize % words.len()]
    }
    fn color(&mut self) -> String {
        format!(
            "{:.3} {:.3} {:.3}",
            self.f(0.0, 1.0),
            self.f(0.0, 1.0),
            self.f(0.0, 1.0)
        )
    }
}

/// A random scene of every fragment program's state: shade model, lights
/// of each kind (spot, attenuation), local viewer, two-sided lighting, the
/// specular model, textures (picture or procedural, each filter, wrap and
/// mode), env and bump maps, `perspectiveCorrect`, shadow buffers (hard
/// and soft), shapes seen from every side.
fn random_scene(seed: u32) -> String {
    let mut r = Rng(seed.wrapping_mul(2_654_435_761) | 1);
    let mut s = String::new();
    let eye = (r.f(-5.0, 5.0), r.f(-2.0, 5.0), r.f(3.0, 6.0));
    s += &format!(
        "camera {:.3} {:.3} {:.3}  0 0 0  0 1 0\n",
        eye.0, eye.1, eye.2
    );
    s += "cameraShape 45 1 30\n";
    s += &format!(
        "shading {}\n",
        r.pick(&["flat", "gouraud", "phong", "phong"])
    );
    s += &format!("localViewer {}\n", r.pick(&["T", "F"]));
    s += &format!("twoSided {}\n", r.pick(&["T", "F"]));
    s += &format!("specularModel {}\n", r.pick(&["blinn", "mirror"]));
    s += &format!("globalAmbient {}\n", r.color());
    if r.one_in(2) {
        s += "shadows buffer\nshadowBufferSize 128\nshadowBias 0.05\n";
        s += &format!("shadowSoftness {}\n", r.next() % 3);
    }
    for _ in 0..1 + r.next() % 3 {
        let p = (r.f(-4.0, 4.0), r.f(1.0, 6.0), r.f(-4.0, 4.0));
        if r.one_in(3) {
            s += &format!(
                "directionalLight {:.3} {:.3} {:.3} {}\n",
                p.0,
                p.1,
                p.2,
                r.color()
            );
        } else {
            s += &format!("light {:.3} {:.3} {:.3} {}\n", p.0, p.1, p.2, r.color());
            if r.one_in(2) {
                let e = r.f(0.0, 10.0);
                s += &format!(
                    "spot {:.3} -1 {:.3} {:.1} {e:.2}\n",
                    -p.0 * 0.2,
                    -p.2 * 0.2,
                    r.f(20.0, 80.0)
                );
            }
            if r.one_in(2) {
                s += &format!("attenuation 1 {:.3} {:.3}\n", r.f(0.0, 0.2), r.f(0.0, 0.05));
            }
            s += &format!("lightAmbient {}\n", r.color());
        }
    }
    let shapes = [
        "sphere", "cube", "teapot", "square", "cylinder", "torus", "cone",
    ];
    for _ in 0..2 + r.next() % 3 {
        s += &format!(
            "ambient {} diffuse {} specular {}\n",
            r.color(),
            r.color(),
            r.color()
        );
        s += &format!("specularExponent {:.1}\n", r.f(0.0, 60.0));
        s += &format!(
            "texture {}\n",
            r.pick(&[
                "none",
                "image assets/chelsea.png",
                "image assets/tiles.bmp",
                "checker 5 1 0.2 0.2 0.2 0.2 1",
                "fakesphere",
            ])
        );
        s += &format!(
            "textureFilter {}\n",
            r.pick(&["nearest", "linear", "mipmap"])
        );
        s += &format!("textureWrap {}\n", r.pick(&["repeat", "clamp"]));
        s += &format!(
            "textureMode {}\n",
            r.pick(&["modulate", "modulate", "replace"])
        );
        s += &format!("perspectiveCorrect {}\n", r.pick(&["T", "T", "F"]));
        s += r.pick(&[
            "envMap none\n",
            "envMap none\n",
            "envMap assets/envmap_sphere.png\n",
        ]);
        s += &format!("reflectivity {:.2}\n", r.f(0.0, 1.0));
        s += r.pick(&[
            "bumpMap none\n",
            "bumpMap none\n",
            "bumpMap assets/bumps.png 0.03\n",
        ]);
        s += &format!(
            "push translate {:.3} {:.3} {:.3} rotate {:.1} {:.2} {:.2} {:.2} scale {:.2} {:.2} {:.2} {} pop\n",
            r.f(-1.5, 1.5),
            r.f(-1.0, 1.0),
            r.f(-1.5, 1.5),
            r.f(0.0, 360.0),
            r.f(-1.0, 1.0),
            r.f(0.1, 1.0),
            r.f(-1.0, 1.0),
            r.f(0.3, 1.2),
            r.f(0.3, 1.2),
            r.f(0.3, 1.2),
            r.pick(&shapes),
        );
    }
    s += "texture none envMap none bumpMap none\n";
    s += "push translate 0 -1.2 0 rotate -90 1 0 0 scale 4 4 1 square pop\n";
    s
}

/// Random scenes ([`random_scene`]) give the same bytes through the queued
/// and lane programs as through the scalar per-pixel ones, under every
/// variant.
fn random_scenes_render_alike_queued_and_per_pixel() {
    let dir = common::tests_dir().join("scenes").join("textures");
    let size = (97, 71);
    for seed in 0..40 {
        let text = random_scene(seed);
        let scene = tiler_sdl::parse_str(&text, "random.sdl", &dir)
            .unwrap_or_else(|e| panic!("seed {seed}: {}\n{text}", e.render()));
        let renderer = Renderer::new(&scene, Threads::new(2).expect("threads"));
        let camera = renderer.scene_camera(size);
        let mut first = None;
        for isa in tiler_render::simd::available() {
            assert!(tiler_render::simd::force(isa));
            for per_pixel in [false, true] {
                tiler_render::simd::force_per_pixel(per_pixel);
                let picture = renderer.render(&camera, size).expect("render");
                match &first {
                    None => first = Some(picture.rgb),
                    Some(f) => assert!(
                        *f == picture.rgb,
                        "seed {seed}: {} per pixel {per_pixel} differs:\n{text}",
                        isa.name()
                    ),
                }
            }
        }
        tiler_render::simd::force_per_pixel(false);
    }
}

fn check_all_scenes(variant: &str) {
    let root = common::tests_dir().join("scenes");
    let mut files = Vec::new();
    scenes(&root, &mut files);
    assert!(files.len() > 50, "only {} scenes found", files.len());
    let mut got = BTreeMap::new();
    let default = tiler_sdl::parse_str(
        include_str!("../src/default_scene.sdl"),
        "<default>",
        Path::new("."),
    )
    .expect("default scene");
    hash_scene("<default>", &default, &mut got);
    for path in &files {
        let name = path
            .strip_prefix(&root)
            .expect("under tests/scenes")
            .to_string_lossy()
            .replace('\\', "/");
        let scene = tiler_sdl::load_file(path).unwrap_or_else(|e| panic!("{}", e.render()));
        hash_scene(&name, &scene, &mut got);
    }
    let text: String = got.iter().map(|(k, v)| format!("{k}\t{v}\n")).collect();
    let path = hashes_path();
    if std::env::var_os("TILER_BLESS_HASHES").is_some() {
        std::fs::create_dir_all(path.parent().expect("parent")).expect("mkdir");
        std::fs::write(&path, format!("scene\tsize\tfnv1a64\n{text}")).expect("write hashes");
        return;
    }
    let recorded = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (record with TILER_BLESS_HASHES=1)", path.display()));
    let mut want = BTreeMap::new();
    for line in recorded.lines().skip(1) {
        let mut f = line.split('\t');
        let (Some(n), Some(s), Some(h)) = (f.next(), f.next(), f.next()) else {
            panic!("bad line in {}: {line}", path.display());
        };
        want.insert(format!("{n}\t{s}"), h.to_string());
    }
    let mut diffs = Vec::new();
    for (k, v) in &got {
        match want.get(k) {
            Some(w) if w == v => {}
            Some(w) => diffs.push(format!("{k}: recorded {w}, now {v}")),
            None => diffs.push(format!("{k}: not recorded (now {v})")),
        }
    }
    for k in want.keys().filter(|k| !got.contains_key(*k)) {
        diffs.push(format!("{k}: recorded but no longer rendered"));
    }
    assert!(
        diffs.is_empty(),
        "{variant}: {} of {} pictures changed:\n{}",
        diffs.len(),
        got.len(),
        diffs.join("\n")
    );
}
