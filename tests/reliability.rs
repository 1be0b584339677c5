//! Issue 11's findings, each as the user meets it through the binary:
//! bounded time and memory for any scene (budgets), exit codes 0/1/2 (130
//! on a signal), outputs that never damage anything (devices, FIFOs, the
//! scene itself, a signal in the middle of a write).

use crate::common;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// A fresh, empty folder for one test.
fn scratch(name: &str) -> PathBuf {
    common::scratch("reliability", name)
}

fn tiler(dir: &Path, args: &[&str]) -> Output {
    common::run_tiler(dir, args)
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Runs and checks the exit code; gives stderr.
fn expect(dir: &Path, args: &[&str], code: i32) -> String {
    let out = tiler(dir, args);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(code), "{args:?}: {err}");
    err
}

fn is_char_device(path: &Path) -> bool {
    use std::os::unix::fs::FileTypeExt;
    fs::metadata(path).is_ok_and(|m| m.file_type().is_char_device())
}

const LIT_SPHERE: &str = "light 1 2 3 1 1 1 sphere\n";

#[test]
fn a_one_line_fan_out_ends_with_an_error_at_once() {
    let dir = scratch("fan-out");
    let mut line = String::from("def a0 { translate 0 0 0 } ");
    for i in 1..=60 {
        line += &format!("def a{i} {{ use a{} use a{} }} ", i - 1, i - 1);
    }
    line += "use a60";
    fs::write(dir.join("fan.sdl"), &line).unwrap();
    let start = Instant::now();
    let err = expect(&dir, &["render", "fan.sdl", "-o", "fan.png"], 1);
    assert!(
        start.elapsed() < Duration::from_secs(1),
        "{:?}",
        start.elapsed()
    );
    let col = line.rfind("use a60").unwrap() + 1;
    assert!(
        err.starts_with(&format!("fan.sdl:1:{col}: error: use a60")),
        "{err}"
    );
    assert!(!dir.join("fan.png").exists());
}

#[test]
fn huge_tessellations_shadow_maps_and_files_are_refused_before_the_work() {
    let dir = scratch("budgets");
    let cases: [(&str, &str); 3] = [
        ("tessellation 4096 2 light 1 2 3 1 1 1 teapot", "triangles"),
        (
            concat!(
                "shadows buffer shadowBufferSize 8192 light 1 2 3 1 1 1 light 1 2 3 1 1 1 ",
                "light 1 2 3 1 1 1 light 1 2 3 1 1 1 cube",
            ),
            "depth maps",
        ),
        (&"x".repeat(1_000_000), "(1000000 characters)"),
    ];
    for (source, want) in cases {
        fs::write(dir.join("s.sdl"), source).unwrap();
        let start = Instant::now();
        let err = expect(&dir, &["render", "s.sdl", "-o", "s.png"], 1);
        assert!(
            start.elapsed() < Duration::from_secs(1),
            "{:?}",
            start.elapsed()
        );
        assert!(err.contains(want), "{err}");
        assert!(err.len() < 2000, "{} bytes of message", err.len());
    }
    // a camera path with a huge word: a short message
    fs::write(dir.join("long.path"), "y".repeat(1_000_000)).unwrap();
    let err = expect(
        &dir,
        &["animate", "--path", "long.path", "-o", "f%d.png"],
        1,
    );
    assert!(err.contains("long.path:1:"), "{err}");
    assert!(err.contains("… (1000000 characters)`"), "{err}");
    assert!(err.len() < 2000, "{} bytes of message", err.len());
    // /dev/zero as the scene: read up to the budget, then refused
    let err = expect(&dir, &["render", "/dev/zero", "-o", "z.png"], 1);
    assert!(err.contains("a character device"), "{err}");
    let err = expect(&dir, &["render", &dir.to_string_lossy(), "-o", "z.png"], 1);
    assert!(err.contains("a directory"), "{err}");
}

#[test]
fn a_device_stays_a_device_and_a_fifo_a_fifo() {
    let dir = scratch("devices");
    fs::write(dir.join("s.sdl"), LIT_SPHERE).unwrap();
    // /dev/null under another name: a link, and (as root) a node of its own
    std::os::unix::fs::symlink("/dev/null", dir.join("null.png")).unwrap();
    expect(
        &dir,
        &["render", "s.sdl", "-o", "null.png", "--size", "8x8"],
        0,
    );
    assert!(is_char_device(&dir.join("null.png")));
    assert!(is_char_device(Path::new("/dev/null")));
    let node = dir.join("node.png");
    let made = Command::new("mknod")
        .arg(&node)
        .args(["c", "1", "3"])
        .stderr(Stdio::null())
        .status();
    if made.is_ok_and(|s| s.success()) {
        expect(
            &dir,
            &["render", "s.sdl", "-o", "node.png", "--size", "8x8"],
            0,
        );
        assert!(is_char_device(&node), "the device node was replaced");
    }
    // a device without an extension is written as PNG
    expect(
        &dir,
        &["render", "s.sdl", "-o", "/dev/null", "--size", "8x8"],
        0,
    );
    assert!(is_char_device(Path::new("/dev/null")));
    // a FIFO is written into, not replaced
    let fifo = dir.join("pipe.png");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || fs::read(fifo).unwrap())
    };
    expect(
        &dir,
        &["render", "s.sdl", "-o", "pipe.png", "--size", "8x8"],
        0,
    );
    let bytes = reader.join().unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    use std::os::unix::fs::FileTypeExt;
    assert!(fs::metadata(&fifo).unwrap().file_type().is_fifo());
    // `-o -`: standard output
    let out = tiler(&dir, &["render", "s.sdl", "-o", "-", "--size", "8x8"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(&out.stdout[..8], b"\x89PNG\r\n\x1a\n");
    for entry in fs::read_dir(&dir).unwrap() {
        let name = entry.unwrap().file_name();
        let known = ["s.sdl", "null.png", "node.png", "pipe.png"];
        assert!(known.iter().any(|k| name == *k), "{name:?} was written");
    }
}

#[test]
fn an_input_is_never_the_output() {
    let dir = scratch("inputs");
    // a scene file with a picture's name
    fs::write(dir.join("scene.png"), LIT_SPHERE).unwrap();
    let err = expect(&dir, &["render", "scene.png", "-o", "scene.png"], 2);
    assert!(err.contains("which this command reads"), "{err}");
    // the scene file by its default output name, in its own folder
    let err = expect(&dir, &["render", "scene.png"], 2);
    assert!(err.contains("which this command reads"), "{err}");
    assert_eq!(
        fs::read_to_string(dir.join("scene.png")).unwrap(),
        LIT_SPHERE
    );
    // a picture the scene reads, also under another name (a hard link)
    let pixel = b"P6\n1 1\n255\n\x10\x20\x30";
    fs::write(dir.join("tex.ppm"), pixel).unwrap();
    fs::hard_link(dir.join("tex.ppm"), dir.join("alias.ppm")).unwrap();
    let textured = "light 1 2 3 1 1 1 texture image tex.ppm cube\n";
    fs::write(dir.join("t.sdl"), textured).unwrap();
    for out in ["tex.ppm", "alias.ppm"] {
        let err = expect(&dir, &["render", "t.sdl", "-o", out, "--size", "8x8"], 2);
        assert!(err.contains("which this command reads"), "{err}");
        assert_eq!(fs::read(dir.join(out)).unwrap(), pixel);
    }
    let args = [
        "compare",
        "t.sdl",
        "--vary",
        "shading=flat,phong",
        "-o",
        "tex.ppm",
    ];
    expect(&dir, &args, 2);
    let args = ["animate", "t.sdl", "-o", "tex%d.ppm", "--frames", "0..0"];
    fs::write(dir.join("tex0.ppm"), pixel).unwrap();
    fs::write(dir.join("t.sdl"), textured.replace("tex.ppm", "tex0.ppm")).unwrap();
    expect(&dir, &args, 2);
    assert_eq!(fs::read(dir.join("tex0.ppm")).unwrap(), pixel);
    assert_eq!(fs::read(dir.join("tex.ppm")).unwrap(), pixel);
}

/// Starts a render whose write pauses halfway (the test hook of
/// `output::write_atomically`), waits for its temporary file, sends
/// `signal` and checks that it exits with 130 leaving nothing.
fn interrupt_while_writing(signal: &str) {
    let dir = scratch(&format!("signal-{signal}"));
    fs::write(dir.join("s.sdl"), LIT_SPHERE).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_tiler"))
        .current_dir(&dir)
        .args(["render", "s.sdl", "-o", "out.png", "--size", "64x64"])
        .env("TILER_TEST_SLOW_WRITE", "20000")
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let tmp = dir.join(format!(".out.png.{}.tmp", child.id()));
    let start = Instant::now();
    while !tmp.exists() {
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "no temporary file"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    let killed = Command::new("kill")
        .args([&format!("-{signal}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    assert!(
        start.elapsed() < Duration::from_secs(15),
        "the signal did not stop it"
    );
    assert_eq!(status.code(), Some(130), "{signal}");
    let names: Vec<_> = fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["s.sdl"], "{signal} left files behind");
}

#[test]
fn sigint_and_sigterm_leave_no_temporary_file() {
    interrupt_while_writing("INT");
    interrupt_while_writing("TERM");
}

#[test]
fn usage_errors_exit_2_everywhere() {
    let dir = scratch("usage");
    fs::write(dir.join("s.sdl"), LIT_SPHERE).unwrap();
    let many = vec!["flat"; 64].join(",");
    let vary = format!("shading={many}");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["render", "s.sdl", "-o", "out.jpg"], ".png or .ppm"),
        (vec!["animate", "s.sdl", "-o", "out.mp4"], "frame pattern"),
        (
            vec!["animate", "s.sdl", "-o", "a.gif", "--fps", "1e-300"],
            "frames per second",
        ),
        (vec!["probe", "s.sdl", "--pixel", "640,0"], "outside"),
        // the grid of 64 cells of 16384x1340 is refused, not a panic
        (
            vec!["compare", "s.sdl", "--vary", &vary, "--size", "16384x1340"],
            "grid",
        ),
        // a value that would inject braces into the scene
        (
            vec![
                "compare",
                "s.sdl",
                "--vary",
                "shading=sphere } def zz { cube",
            ],
            "SDL structure",
        ),
        (
            vec!["compare", "s.sdl", "--vary", "shading=flat 3"],
            "argument",
        ),
        (
            vec!["compare", "s.sdl", "--vary", "shading=sphere"],
            "argument",
        ),
        (
            vec!["compare", "s.sdl", "--vary", "spot.cutoff=1 2"],
            "one argument",
        ),
        (
            vec!["compare", "s.sdl", "--vary", "nosuch.cutoff=1"],
            "not a statement",
        ),
        (
            vec![
                "compare",
                "s.sdl",
                "--vary",
                "shading=flat",
                "-o",
                "grid.jpg",
            ],
            ".png or .ppm",
        ),
    ];
    for (args, want) in cases {
        let start = Instant::now();
        let err = expect(&dir, &args, 2);
        assert!(err.contains(want), "{args:?}: {err}");
        assert!(
            start.elapsed() < Duration::from_secs(5),
            "{args:?} did the work first"
        );
    }
    // what the gallery varies is still fine
    let gallery = "shadows=none,buffer shadowSoftness 2";
    expect(
        &dir,
        &["compare", "s.sdl", "--vary", gallery, "--size", "8x8"],
        0,
    );
    let names: Vec<_> = fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
}

#[test]
fn the_shadow_budget_counts_maps_as_the_renderer_makes_them() {
    // the reader counts six maps for a spotlight wider than this
    assert_eq!(tiler_render::shadow::buffer::MAX_SPOT_CUTOFF, 80.0);
}

#[test]
fn the_budgets_are_options() {
    let dir = scratch("options");
    fs::write(dir.join("s.sdl"), "light 1 2 3 1 1 1 cube\n").unwrap();
    expect(&dir, &["render", "s.sdl", "--size", "8x8"], 0);
    let err = expect(
        &dir,
        &["render", "s.sdl", "--size", "8x8", "--max-triangles", "11"],
        1,
    );
    assert!(
        err.contains("s.sdl:1:19: error: 'cube' makes 12 triangles"),
        "{err}"
    );
    expect(
        &dir,
        &["--max-triangles", "12", "render", "s.sdl", "--size", "8x8"],
        0,
    );
    let err = expect(&dir, &["render", "s.sdl", "--max-statements", "1"], 1);
    assert!(err.contains("more than 1 statements"), "{err}");
    let err = expect(&dir, &["render", "s.sdl", "--max-file-bytes", "10"], 1);
    assert!(err.contains("budget of 10 bytes"), "{err}");
}
