//! The rough edges a newcomer meets, smoothed (issue 13): a scene from
//! standard input (`-`, relative names from the working directory), a
//! picture to standard output (`-o -`, `--format png|ppm`), one line of
//! success per command on standard error (none with `--quiet`), scene
//! errors printed once (no `tiler: error:` before the scene's own
//! `file:line:col: error:`), `render --set STATEMENT` and `--camera`, and
//! their errors named by the option.

use crate::common;

use std::io::Write;
use std::path::Path;
use std::process::{Command, Output, Stdio};

const TILER: &str = env!("CARGO_BIN_EXE_tiler");

fn tiler(dir: &Path, args: &[&str]) -> Output {
    common::run_tiler(dir, args)
}

/// Runs tiler in `dir` with `input` on its standard input.
fn tiler_with_input(dir: &Path, args: &[&str], input: &[u8]) -> Output {
    let mut child = Command::new(TILER)
        .current_dir(dir)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(input).unwrap();
    child.wait_with_output().unwrap()
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

const BOX: &str = "camera 4 4 4 0 0 0 0 1 0\nlight 3 5 4 1 1 1\nmesh cube.obj\n";

#[test]
fn a_scene_from_standard_input_resolves_names_from_here() {
    let dir = common::scratch("newcomer", "stdin");
    std::fs::copy(
        common::tests_dir().join("assets/cube.obj"),
        dir.join("cube.obj"),
    )
    .unwrap();
    std::fs::write(dir.join("box.sdl"), BOX).unwrap();
    let piped = tiler_with_input(&dir, &["render", "-", "--size", "40x30"], BOX.as_bytes());
    assert_eq!(piped.status.code(), Some(0), "{}", stderr(&piped));
    assert!(piped.stdout.is_empty());
    let line = stderr(&piped);
    assert!(line.starts_with("wrote stdin.png (40x30, "), "{line}");
    assert!(line.trim_end().ends_with(" ms)"), "{line}");
    let out = tiler(&dir, &["render", "box.sdl", "--size", "40x30", "-q"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(out.stderr.is_empty() && out.stdout.is_empty(), "--quiet");
    assert_eq!(
        std::fs::read(dir.join("stdin.png")).unwrap(),
        std::fs::read(dir.join("box.png")).unwrap()
    );
    // A broken scene on standard input is named <stdin>.
    let out = tiler_with_input(&dir, &["render", "-"], b"sphere\ncube 2\n");
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).starts_with("<stdin>:2:"), "{}", stderr(&out));
}

#[test]
fn a_picture_to_standard_output_in_either_format() {
    let dir = common::scratch("newcomer", "stdout");
    let png = tiler(&dir, &["render", "-o", "-", "--size", "20x10"]);
    assert_eq!(png.status.code(), Some(0), "{}", stderr(&png));
    assert_eq!(&png.stdout[..8], b"\x89PNG\r\n\x1a\n");
    assert!(stderr(&png).starts_with("wrote PNG to standard output (20x10, "));
    let ppm = tiler(
        &dir,
        &["render", "-o", "-", "--format", "ppm", "--size", "20x10"],
    );
    assert_eq!(ppm.status.code(), Some(0), "{}", stderr(&ppm));
    assert_eq!(&ppm.stdout[..13], b"P6\n20 10\n255\n");
    assert_eq!(ppm.stdout.len(), 13 + 20 * 10 * 3);
    // The same picture as a file.
    let file = tiler(&dir, &["render", "-o", "t.ppm", "--size", "20x10"]);
    assert_eq!(file.status.code(), Some(0));
    assert_eq!(std::fs::read(dir.join("t.ppm")).unwrap(), ppm.stdout);
    // --format must agree with a file's extension; exit 2, nothing written.
    let out = tiler(&dir, &["render", "-o", "t.png", "--format", "ppm"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--format ppm"), "{}", stderr(&out));
    assert!(!dir.join("t.png").exists());
    let out = tiler(&dir, &["render", "--format", "gif"]);
    assert_eq!(out.status.code(), Some(2));
    // /dev/stdout redirected to a file is written through, in any format.
    let file = dir.join("through.ppm");
    let link = |p: &str| std::fs::symlink_metadata(p).is_ok_and(|m| m.file_type().is_symlink());
    let was_link = link("/dev/stdout");
    let out = Command::new(TILER)
        .current_dir(&dir)
        .args([
            "render",
            "-o",
            "/dev/stdout",
            "--format",
            "ppm",
            "--size",
            "20x10",
        ])
        .stdout(std::fs::File::create(&file).unwrap())
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(std::fs::read(&file).unwrap(), ppm.stdout);
    assert_eq!(
        link("/dev/stdout"),
        was_link,
        "/dev/stdout is left as it was"
    );
    // compare writes to standard output too.
    std::fs::write(dir.join("s.sdl"), "light 4 4 4 1 1 1\nsphere\n").unwrap();
    let out = tiler(
        &dir,
        &[
            "compare",
            "s.sdl",
            "--vary",
            "shading=flat,phong",
            "--size",
            "16x8",
            "-o",
            "-",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(&out.stdout[..4], b"\x89PNG");
    assert!(stderr(&out).starts_with("wrote PNG to standard output (2 cells of 16x8, "));
}

#[test]
fn every_command_says_what_it_wrote_once() {
    let dir = common::scratch("newcomer", "lines");
    std::fs::write(dir.join("s.sdl"), "light 4 4 4 1 1 1\nsphere\n").unwrap();
    let runs: [&[&str]; 3] = [
        &["render", "s.sdl", "--size", "16x8", "-o", "sub/dir/r.png"],
        &[
            "compare",
            "s.sdl",
            "--vary",
            "shading=flat,phong",
            "--size",
            "16x8",
            "-o",
            "c.png",
        ],
        &[
            "animate",
            "s.sdl",
            "--size",
            "16x8",
            "--fps",
            "2",
            "--duration",
            "1",
            "-o",
            "a.gif",
        ],
    ];
    for args in runs {
        let out = tiler(&dir, args);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {}", stderr(&out));
        let err = stderr(&out);
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("wrote "), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "{args:?}");
        let mut quiet = args.to_vec();
        quiet.push("--quiet");
        let out = tiler(&dir, &quiet);
        assert_eq!(out.status.code(), Some(0));
        assert!(
            out.stderr.is_empty() && out.stdout.is_empty(),
            "{args:?} --quiet"
        );
    }
    assert!(dir.join("sub/dir/r.png").is_file(), "folders are created");
}

#[test]
fn a_scene_error_is_printed_once() {
    let dir = common::scratch("newcomer", "once");
    for args in [
        &["render", "nofile.sdl"][..],
        &["animate", "nofile.sdl", "-o", "a.gif"],
        &["probe", "nofile.sdl", "--pixel", "1,1"],
    ] {
        let out = tiler(&dir, args);
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        let err = stderr(&out);
        assert!(err.starts_with("nofile.sdl: error: "), "{args:?}: {err}");
        assert_eq!(err.matches("error").count(), 1, "{args:?}: {err}");
    }
}

#[test]
fn set_and_camera_change_the_scene_without_editing_it() {
    let dir = common::scratch("newcomer", "set");
    let scene = "camera 4 4 4 0 0 0 0 1 0\nlight 3 5 4 1 1 1\nshading gouraud\nsphere\n";
    std::fs::write(dir.join("s.sdl"), scene).unwrap();
    let edited = scene.replace("shading gouraud", "shading phong").replace(
        "camera 4 4 4 0 0 0 0 1 0",
        "camera 0 1 5 0 0 0 0 1 0\nbackground 1 1 0",
    );
    std::fs::write(dir.join("e.sdl"), edited).unwrap();
    let set = tiler(
        &dir,
        &[
            "render",
            "s.sdl",
            "--set",
            "shading phong",
            "--set",
            "background 1 1 0",
            "--camera",
            "0 1 5  0 0 0  0 1 0",
            "--size",
            "40x30",
            "-o",
            "set.png",
        ],
    );
    assert_eq!(set.status.code(), Some(0), "{}", stderr(&set));
    let out = tiler(&dir, &["render", "e.sdl", "--size", "40x30", "-o", "e.png"]);
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(
        std::fs::read(dir.join("set.png")).unwrap(),
        std::fs::read(dir.join("e.png")).unwrap()
    );
    // A camera may start with a minus sign.
    let out = tiler(
        &dir,
        &[
            "render",
            "s.sdl",
            "--camera",
            "-3 1 5 0 0 0 0 1 0",
            "-o",
            "m.png",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    // probe takes them too.
    let out = tiler(
        &dir,
        &[
            "probe",
            "s.sdl",
            "--camera",
            "0 1 5 0 0 0 0 1 0",
            "--pixel",
            "1,1",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    // An error in --set is named by the option, with its text and a caret.
    let out = tiler(&dir, &["render", "s.sdl", "--set", "shading phongg"]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(err.starts_with("--set:1:9: error: "), "{err}");
    assert!(err.contains("1 | shading phongg"), "{err}");
    assert!(err.contains("did you mean 'phong'?"), "{err}");
    let out = tiler(&dir, &["render", "--camera", "1 2 3"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("nine numbers"), "{}", stderr(&out));
    assert!(!dir.join("s.png").exists() && !dir.join("teapot.png").exists());
}
