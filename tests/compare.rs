//! `tiler compare`: the grid's size is cols·w × rows·(h + caption), each
//! cell equals a separate `tiler render` of the scene with the statement
//! set, and every cell has its caption (wrapped where it is wider than the
//! cell). Errors name the `--vary` the user wrote. And the unit's figures in
//! docs/unit-figures/ are in step with the code (every one is re-rendered
//! here with the command docs/unit.md shows beside it and compared byte for
//! byte).

use std::path::{Path, PathBuf};
use std::process::Command;

const TILER: &str = env!("CARGO_BIN_EXE_tiler");

struct Png {
    width: u32,
    height: u32,
    rgb: Vec<u8>,
}

fn read_png(path: &Path) -> Png {
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())),
    ));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    Png {
        width: info.width,
        height: info.height,
        rgb: buf,
    }
}

/// The w×h block of `p` at (x, y).
fn crop(p: &Png, x: u32, y: u32, w: u32, h: u32) -> Vec<u8> {
    let mut out = Vec::new();
    for row in y..y + h {
        let s = ((row * p.width + x) * 3) as usize;
        out.extend_from_slice(&p.rgb[s..s + (w * 3) as usize]);
    }
    out
}

fn tiler(args: &[&str]) {
    let out = Command::new(TILER).args(args).output().unwrap();
    assert!(
        out.status.success(),
        "tiler {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("tiler-compare-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

const SCENE: &str = "! a lit sphere\n\
    camera 12 9 15  0 0 0  0 1 0\n\
    light 3 4 5 .8 .8 .8\n\
    background 1 1 1\n\
    ambient .2 .6 0 diffuse .8 .2 1 specular 1 1 1 specularExponent 20\n\
    scale 4 4 4 sphere\n";

#[test]
fn grid_is_the_separate_renders_with_captions() {
    let dir = temp_dir("grid");
    let scene = dir.join("s.sdl");
    std::fs::write(&scene, SCENE).unwrap();
    let grid = dir.join("grid.png");
    let (w, h) = (180u32, 40u32);
    tiler(&[
        "compare",
        scene.to_str().unwrap(),
        "--vary",
        "shading=flat,phong",
        "--vary",
        "tessellation=8x4,16x8,32x16",
        "-o",
        grid.to_str().unwrap(),
        "--size",
        "180x40",
        "--threads",
        "2",
    ]);
    let g = read_png(&grid);
    // Captions at scale 1 (cells narrower than 320), on two lines: the
    // longest, "shading=flat tessellation=16x8", is 30 characters and 29
    // fit in 180 pixels: 2 x 7 + 3 between the lines + 6 pixels.
    let cap = 23;
    assert_eq!((g.width, g.height), (3 * w, 2 * (h + cap)));
    let mut captions = Vec::new();
    for (r, shading) in ["flat", "phong"].iter().enumerate() {
        for (c, tess) in ["8 4", "16 8", "32 16"].iter().enumerate() {
            // The rule compare documents: current state first, scene-wide last.
            let text = format!("tessellation {tess} {SCENE}\nshading {shading}\n");
            let one = dir.join(format!("cell{r}{c}.sdl"));
            std::fs::write(&one, text).unwrap();
            let png = dir.join(format!("cell{r}{c}.png"));
            tiler(&[
                "render",
                one.to_str().unwrap(),
                "-o",
                png.to_str().unwrap(),
                "--size",
                "180x40",
                "--threads",
                "1",
            ]);
            let single = read_png(&png);
            let (x, y) = (c as u32 * w, r as u32 * (h + cap));
            assert!(
                crop(&g, x, y, w, h) == single.rgb,
                "cell ({r}, {c}) differs from its own render"
            );
            let band = crop(&g, x, y + h, w, cap);
            assert!(
                band.chunks(3).any(|p| p == [0, 0, 0]),
                "cell ({r}, {c}) has a caption"
            );
            assert!(band
                .chunks(3)
                .all(|p| p == [0, 0, 0] || p == [255, 255, 255]));
            captions.push(band);
        }
    }
    // Each caption is different (their texts are).
    for (i, a) in captions.iter().enumerate() {
        assert!(
            captions[i + 1..].iter().all(|b| b != a),
            "caption {i} repeats"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_vary_is_an_error() {
    let dir = temp_dir("bad");
    let scene = dir.join("s.sdl");
    std::fs::write(&scene, format!("tessellation 8 4 {SCENE}")).unwrap();
    let run = |vary: &str| {
        Command::new(TILER)
            .args(["compare", scene.to_str().unwrap(), "--vary", vary])
            .args(["-o", dir.join("x.png").to_str().unwrap(), "--size", "8x8"])
            .output()
            .unwrap()
    };
    // The scene sets tessellation itself: prepending it would be overridden.
    let out = run("tessellation=4x4,8x8");
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("sets 'tessellation' itself"));
    // A bad value is the SDL reader's error, naming the --vary and the
    // value, not a line of the edited text (a usage error).
    let out = run("shading=flat,shiny");
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--vary shading=shiny: "), "{err}");
    assert!(!err.contains("s.sdl:"), "{err}");
    assert!(!dir.join("x.png").exists(), "no picture on error");
    // A statement name that is neither a statement nor a macro: refused
    // before any work, with the nearest statement.
    let out = run("shadng=flat,phong");
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--vary shadng=flat,phong"), "{err}");
    assert!(err.contains("did you mean 'shading'?"), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    // Two --vary: the one whose value breaks the scene is named.
    let out = Command::new(TILER)
        .args(["compare", scene.to_str().unwrap()])
        .args([
            "--vary",
            "shading=flat,phong",
            "--vary",
            "drawMode=wire,solidd",
        ])
        .args(["-o", dir.join("x.png").to_str().unwrap(), "--size", "8x8"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--vary drawMode=solidd: "), "{err}");
    // The scene's own error is the scene's, with its place (exit 1).
    let broken = dir.join("broken.sdl");
    std::fs::write(&broken, "sphere\ncube 1\n").unwrap();
    let out = Command::new(TILER)
        .args([
            "compare",
            broken.to_str().unwrap(),
            "--vary",
            "shading=flat",
        ])
        .args(["-o", dir.join("x.png").to_str().unwrap(), "--size", "8x8"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("broken.sdl:2:"), "{err}");
    let out = run("shading");
    assert!(!out.status.success());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn unit_figures_are_in_step_with_the_code() {
    // Every command of scripts/unit-figures.sh (the ones docs/unit.md shows
    // beside its pictures), run again: each grid must be the committed one.
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let script = std::fs::read_to_string(root.join("scripts/unit-figures.sh")).unwrap();
    let dir = temp_dir("figures");
    let mut checked = 0;
    for line in script.lines().filter(|l| l.starts_with("$tiler compare ")) {
        let words: Vec<String> = line
            .split_whitespace()
            .skip(1)
            .map(|w| w.replace("$f/", "docs/unit-figures/"))
            .collect();
        let at = words
            .iter()
            .position(|w| w == "-o")
            .expect("an -o in each command");
        let figure = root.join(&words[at + 1]);
        let out = dir.join(figure.file_name().unwrap());
        let mut args: Vec<String> = words
            .iter()
            .map(|w| {
                if w.starts_with("docs/") {
                    root.join(w).to_string_lossy().into_owned()
                } else {
                    w.clone()
                }
            })
            .collect();
        args[at + 1] = out.to_string_lossy().into_owned();
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        tiler(&args);
        let want = std::fs::read(&figure).expect("the figure exists (scripts/unit-figures.sh)");
        let got = std::fs::read(&out).unwrap();
        assert!(
            want == got,
            "{} is out of date: run scripts/unit-figures.sh",
            figure.display()
        );
        checked += 1;
    }
    std::fs::remove_dir_all(&dir).ok();
    assert!(
        checked >= 8,
        "only {checked} figures found in scripts/unit-figures.sh"
    );
}
