//! Helpers shared by the root integration tests: paths, PNG reading and
//! writing, picture comparison (PSNR, fraction of pixels off by more than 8)
//! and the diff heat map written on failure.
#![allow(dead_code)]

use std::fs;
use std::path::{Path, PathBuf};

use tiler_render::{Picture, Threads};

/// A fresh, empty folder `target/test-output/SET/NAME` for one test.
pub fn scratch(set: &str, name: &str) -> PathBuf {
    let dir = output_dir(set).join(name);
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs the built `tiler` binary in `dir` with `args`.
pub fn run_tiler(dir: &Path, args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_tiler"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("run tiler")
}

/// The repository root (the root crate's manifest folder).
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `tests/` in the repository.
pub fn tests_dir() -> PathBuf {
    root().join("tests")
}

/// The shared folder beside the repository (`../shared`), where the SDL
/// corpus copied into `tests/sdl-corpus/` comes from (optional).
pub fn shared_dir() -> PathBuf {
    root().join("..").join("shared")
}

/// Where failing tests leave pictures for inspection: `target/test-output/SUB`.
pub fn output_dir(sub: &str) -> PathBuf {
    let dir = root().join("target").join("test-output").join(sub);
    let _ = fs::create_dir_all(&dir);
    dir
}

/// One row of a scene set's `manifest.tsv` (scene, size, purpose).
#[derive(Clone, Debug)]
pub struct ManifestRow {
    pub scene: String,
    pub width: u32,
    pub height: u32,
    pub purpose: String,
}

impl ManifestRow {
    /// The scene's name without `.sdl`.
    pub fn name(&self) -> &str {
        self.scene.strip_suffix(".sdl").unwrap_or(&self.scene)
    }
}

/// Reads `tests/scenes/SET/manifest.tsv` (header line first).
pub fn manifest(set: &str) -> Vec<ManifestRow> {
    let path = tests_dir().join("scenes").join(set).join("manifest.tsv");
    let text =
        fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    text.lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|line| {
            let mut f = line.split('\t');
            let scene = f.next().unwrap_or_default().to_string();
            let size = f.next().unwrap_or_default();
            let purpose = f.next().unwrap_or_default().to_string();
            let (w, h) = size
                .split_once('x')
                .unwrap_or_else(|| panic!("bad size '{size}' in {}", path.display()));
            ManifestRow {
                scene,
                width: w.parse().expect("width"),
                height: h.parse().expect("height"),
                purpose,
            }
        })
        .collect()
}

/// Reads a PNG as 8-bit RGB (gray and alpha are converted; 16-bit is cut to 8).
pub fn read_png(path: &Path) -> Result<Picture, String> {
    let file = fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut decoder = png::Decoder::new(std::io::BufReader::new(file));
    decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = decoder
        .read_info()
        .map_err(|e| format!("{}: {e}", path.display()))?;
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| format!("{}: picture too large", path.display()))?;
    let mut buf = vec![0; size];
    let info = reader
        .next_frame(&mut buf)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    buf.truncate(info.buffer_size());
    let channels = info.color_type.samples();
    let rgb = match info.color_type {
        png::ColorType::Rgb => buf,
        png::ColorType::Rgba => buf
            .chunks_exact(4)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect(),
        png::ColorType::Grayscale | png::ColorType::GrayscaleAlpha => buf
            .chunks_exact(channels)
            .flat_map(|p| [p[0], p[0], p[0]])
            .collect(),
        png::ColorType::Indexed => return Err(format!("{}: palette not expanded", path.display())),
    };
    Ok(Picture {
        width: info.width,
        height: info.height,
        rgb,
    })
}

/// Writes a picture as an RGB8 PNG.
pub fn write_png(path: &Path, picture: &Picture) {
    let file = fs::File::create(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut encoder =
        png::Encoder::new(std::io::BufWriter::new(file), picture.width, picture.height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().expect("png header");
    writer.write_image_data(&picture.rgb).expect("png data");
}

/// How two pictures of the same size differ, over the RGB channels on the
/// 0–255 scale (the numbers of glref's `imgdiff`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Diff {
    /// 10·log10(255²/MSE); infinite when the pictures are equal.
    pub psnr_db: f64,
    /// The fraction of pixels whose largest channel difference exceeds 8.
    pub frac_gt8: f64,
    /// The largest channel difference.
    pub max_abs: u8,
}

/// Compares two pictures; None when their sizes differ.
pub fn compare(a: &Picture, b: &Picture) -> Option<Diff> {
    if a.width != b.width || a.height != b.height || a.rgb.len() != b.rgb.len() {
        return None;
    }
    let mut sq = 0u64;
    let mut over8 = 0usize;
    let mut max_abs = 0u8;
    for (pa, pb) in a.rgb.chunks_exact(3).zip(b.rgb.chunks_exact(3)) {
        let mut largest = 0u8;
        for (x, y) in pa.iter().zip(pb) {
            let d = x.abs_diff(*y);
            sq += d as u64 * d as u64;
            largest = largest.max(d);
        }
        if largest > 8 {
            over8 += 1;
        }
        max_abs = max_abs.max(largest);
    }
    let pixels = (a.rgb.len() / 3).max(1);
    let mse = sq as f64 / a.rgb.len().max(1) as f64;
    let psnr_db = if sq == 0 {
        f64::INFINITY
    } else {
        10.0 * (255.0f64 * 255.0 / mse).log10()
    };
    Some(Diff {
        psnr_db,
        frac_gt8: over8 as f64 / pixels as f64,
        max_abs,
    })
}

/// A map of each pixel's largest channel difference: equal pixels are `a`
/// as dim gray, others black → blue → red → yellow → white up to 64
/// (imgdiff's `--heat` scale).
pub fn heat_map(a: &Picture, b: &Picture) -> Picture {
    let mut rgb = Vec::with_capacity(a.rgb.len());
    for (pa, pb) in a.rgb.chunks_exact(3).zip(b.rgb.chunks_exact(3)) {
        let d = pa
            .iter()
            .zip(pb)
            .map(|(x, y)| x.abs_diff(*y))
            .max()
            .unwrap_or(0);
        if d == 0 {
            let gray = ((pa[0] as u32 + pa[1] as u32 + pa[2] as u32) / 3 / 4 + 16) as u8;
            rgb.extend_from_slice(&[gray, gray, gray]);
            continue;
        }
        let t = (d as f32 / 64.0).min(1.0);
        let stops: [(f32, [f32; 3]); 5] = [
            (0.0, [0.0, 0.0, 0.0]),
            (0.25, [0.0, 0.0, 255.0]),
            (0.5, [255.0, 0.0, 0.0]),
            (0.75, [255.0, 255.0, 0.0]),
            (1.0, [255.0, 255.0, 255.0]),
        ];
        let mut color = stops[4].1;
        for w in stops.windows(2) {
            let ((t0, c0), (t1, c1)) = (w[0], w[1]);
            if t <= t1 {
                let f = (t - t0) / (t1 - t0);
                color = [0, 1, 2].map(|i| c0[i] + (c1[i] - c0[i]) * f);
                break;
            }
        }
        // Even the smallest difference must show against the dim gray.
        let color = color.map(|c| c.max(40.0) as u8);
        rgb.extend_from_slice(&color);
    }
    Picture {
        width: a.width,
        height: a.height,
        rgb,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pic(rgb: Vec<u8>) -> Picture {
        Picture {
            width: (rgb.len() / 3) as u32,
            height: 1,
            rgb,
        }
    }

    #[test]
    fn psnr_by_hand() {
        let a = pic(vec![0, 0, 0, 10, 10, 10]);
        assert_eq!(compare(&a, &a).unwrap().psnr_db, f64::INFINITY);
        // One channel off by 255 of six: MSE = 255²/6, PSNR = 10·log10(6).
        let b = pic(vec![255, 0, 0, 10, 10, 10]);
        let d = compare(&a, &b).unwrap();
        assert!((d.psnr_db - 10.0 * 6f64.log10()).abs() < 1e-9);
        assert_eq!(d.frac_gt8, 0.5);
        assert_eq!(d.max_abs, 255);
        let c = pic(vec![8, 8, 8, 10, 10, 10]);
        assert_eq!(compare(&a, &c).unwrap().frac_gt8, 0.0);
        assert!(compare(&a, &pic(vec![0, 0, 0])).is_none());
    }
}

/// What a scene must reach against its Mesa reference; `None`: compared by
/// eye only (rendered and left in the output folder).
#[derive(Clone, Copy, Debug)]
pub struct Bar {
    pub min_psnr_db: f64,
    pub max_frac_gt8: f64,
}

/// Reads a scene of a set and renders it at `width`×`height` on 2 threads.
pub fn render_scene(set: &str, scene: &str, width: u32, height: u32) -> Result<Picture, String> {
    let path = tests_dir().join("scenes").join(set).join(scene);
    let scene = tiler_sdl::load_file(&path).map_err(|e| e.render())?;
    let options = tiler_render::RenderOptions {
        width,
        height,
        threads: 2,
    };
    let size = (options.width, options.height);
    let renderer = tiler_render::Renderer::new(
        &scene,
        Threads::new(options.threads).map_err(|e| e.to_string())?,
    );
    renderer
        .render(&renderer.scene_camera(size), size)
        .map_err(|e| e.to_string())
}

/// Renders every scene of `set`'s manifest and compares it with
/// `tests/ref/SET/NAME.png` under `bar(name)`; prints one line a scene and
/// panics listing the scenes that fall short (their picture and a heat map
/// of the difference are left in `target/test-output/mesa_SET/`).
pub fn check_set_against_mesa(set: &str, bar: impl Fn(&str) -> Option<Bar>) {
    let rows = manifest(set);
    let refs = tests_dir().join("ref").join(set);
    let out = output_dir(&format!("mesa_{set}"));
    let mut failures = Vec::new();
    let mut report = Vec::new();
    for row in &rows {
        let name = row.name().to_string();
        let limits = bar(&name);
        let result = (|| -> Result<Option<Diff>, String> {
            let picture = render_scene(set, &row.scene, row.width, row.height)?;
            let tiler_png = out.join(format!("{name}.tiler.png"));
            let Some(Bar {
                min_psnr_db,
                max_frac_gt8,
            }) = limits
            else {
                write_png(&tiler_png, &picture);
                return Ok(None);
            };
            let reference = read_png(&refs.join(format!("{name}.png")))?;
            let diff = compare(&picture, &reference).ok_or_else(|| {
                format!(
                    "size {}x{} but the reference is {}x{}",
                    picture.width, picture.height, reference.width, reference.height
                )
            })?;
            if diff.psnr_db < min_psnr_db || diff.frac_gt8 > max_frac_gt8 {
                let heat_png = out.join(format!("{name}.heat.png"));
                write_png(&tiler_png, &picture);
                write_png(&heat_png, &heat_map(&picture, &reference));
                return Err(format!(
                    "PSNR {:.2} dB (≥ {min_psnr_db}), frac_gt8 {:.6} (≤ {max_frac_gt8}), \
                     max_abs {}; see {} and {}",
                    diff.psnr_db,
                    diff.frac_gt8,
                    diff.max_abs,
                    tiler_png.display(),
                    heat_png.display()
                ));
            }
            Ok(Some(diff))
        })();
        match result {
            Ok(Some(d)) => report.push(format!(
                "{name:28} {:>8.2} dB  frac_gt8 {:.6}  max_abs {:3}",
                d.psnr_db, d.frac_gt8, d.max_abs
            )),
            Ok(None) => report.push(format!("{name:28} (rendered, compare by eye)")),
            Err(msg) => {
                report.push(format!("{name:28} FAILED"));
                failures.push(format!("{name} ({}): {msg}", row.purpose));
            }
        }
    }
    eprintln!("{}", report.join("\n"));
    assert!(
        failures.is_empty(),
        "{} of {} {set} scenes differ from Mesa:\n{}",
        failures.len(),
        rows.len(),
        failures.join("\n")
    );
}
