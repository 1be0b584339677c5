//! The command line as a user meets it: exit codes (0 success, 1 scene or
//! render error, 2 usage error), size errors, the default output name, PPM
//! output, and no partial picture after an error.

use crate::common;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Output;

/// A fresh, empty folder for one test.
fn scratch(name: &str) -> PathBuf {
    common::scratch("cli", name)
}

fn tiler(dir: &Path, args: &[&str]) -> Output {
    common::run_tiler(dir, args)
}

fn code(out: &Output) -> i32 {
    out.status.code().expect("exit code")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn files_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn default_scene_to_teapot_png() {
    let dir = scratch("default_scene");
    let out = tiler(&dir, &["render", "--size", "64x48"]);
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    assert_eq!(files_in(&dir), ["teapot.png"]);
    let picture = common::read_png(&dir.join("teapot.png")).unwrap();
    assert_eq!((picture.width, picture.height), (64, 48));
    // The teapot is there: not every pixel is the background.
    let first = &picture.rgb[..3];
    assert!(picture.rgb.chunks(3).any(|p| p != first));
}

#[test]
fn default_size_is_640x480() {
    let dir = scratch("default_size");
    let out = tiler(&dir, &["render", "-o", "t.png"]);
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let picture = common::read_png(&dir.join("t.png")).unwrap();
    assert_eq!((picture.width, picture.height), (640, 480));
}

#[test]
fn output_name_defaults_to_the_scene_stem() {
    let dir = scratch("stem");
    fs::write(dir.join("little.scene.sdl"), "light 1 2 3 1 1 1\nsphere\n").unwrap();
    let out = tiler(&dir, &["render", "little.scene.sdl", "--size", "32x24"]);
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    assert!(
        dir.join("little.scene.png").is_file(),
        "{:?}",
        files_in(&dir)
    );
}

#[test]
fn ppm_output_is_p6_and_matches_the_png() {
    let dir = scratch("ppm");
    for o in ["a.ppm", "a.png"] {
        let out = tiler(
            &dir,
            &["render", "--size", "40x30", "--threads", "2", "-o", o],
        );
        assert_eq!(code(&out), 0, "{}", stderr(&out));
    }
    let ppm = fs::read(dir.join("a.ppm")).unwrap();
    let header = b"P6\n40 30\n255\n";
    assert_eq!(&ppm[..header.len()], header);
    let png = common::read_png(&dir.join("a.png")).unwrap();
    assert_eq!(&ppm[header.len()..], &png.rgb[..]);
}

#[test]
fn usage_errors_exit_2() {
    let dir = scratch("usage");
    for args in [
        &["render", "--size", "0x10"][..],
        &["render", "--size", "10x0"],
        &["render", "--size", "16385x10"],
        &["render", "--size", "10x99999999999"],
        &["render", "--size", "big"],
        &["render", "--size", "10x"],
        &["render", "--size", "-5x5"],
        &["render", "--threads", "0"],
        &["render", "--threads", "many"],
        &["render", "-o", "picture.jpg"],
        &["render", "-o", "picture"],
        &["render", "--no-such-flag"],
        &["paint"],
        &[],
        &["bench"],
        &["bench", "x.sdl", "--frames", "0"],
    ] {
        let out = tiler(&dir, args);
        assert_eq!(code(&out), 2, "tiler {args:?}: {}", stderr(&out));
        assert!(
            !stderr(&out).trim().is_empty(),
            "tiler {args:?} said nothing"
        );
    }
    assert!(files_in(&dir).is_empty(), "{:?}", files_in(&dir));
}

#[test]
fn size_errors_say_what_is_wrong() {
    let dir = scratch("size_messages");
    let out = tiler(&dir, &["render", "--size", "0x10"]);
    let err = stderr(&out);
    assert!(
        err.contains("out of range") && err.contains("16384"),
        "{err}"
    );
    let out = tiler(&dir, &["render", "--size", "640*480"]);
    assert!(stderr(&out).contains("WIDTHxHEIGHT"), "{}", stderr(&out));
    let out = tiler(&dir, &["render", "-o", "x.bmp"]);
    assert!(stderr(&out).contains(".png or .ppm"), "{}", stderr(&out));
}

#[test]
fn help_and_version_exit_0() {
    let dir = scratch("help");
    for args in [
        &["--help"][..],
        &["render", "--help"],
        &["bench", "--help"],
        &["--version"],
    ] {
        let out = tiler(&dir, args);
        assert_eq!(code(&out), 0, "tiler {args:?}: {}", stderr(&out));
        assert!(!out.stdout.is_empty());
    }
    let out = tiler(&dir, &["--version"]);
    assert!(String::from_utf8_lossy(&out.stdout).contains(env!("CARGO_PKG_VERSION")));
}

#[test]
fn scene_errors_exit_1_with_place_and_caret_and_leave_no_file() {
    let dir = scratch("scene_error");
    fs::write(
        dir.join("bad.sdl"),
        "light 1 2 3 1 1 1\nsphere\nexponent 5\n",
    )
    .unwrap();
    // An older picture of the same name survives untouched.
    fs::write(dir.join("old.png"), b"old").unwrap();
    let out = tiler(&dir, &["render", "bad.sdl", "-o", "old.png"]);
    assert_eq!(code(&out), 1);
    let err = stderr(&out);
    assert!(err.contains("bad.sdl:3:1: error:"), "{err}");
    assert!(err.contains("specularExponent"), "{err}");
    assert!(err.contains("exponent 5") && err.contains('^'), "{err}");
    let out = tiler(&dir, &["render", "bad.sdl"]);
    assert_eq!(code(&out), 1);
    assert_eq!(fs::read(dir.join("old.png")).unwrap(), b"old");
    assert_eq!(files_in(&dir), ["bad.sdl", "old.png"]);
}

#[test]
fn missing_scene_file_exits_1() {
    let dir = scratch("missing");
    let out = tiler(&dir, &["render", "nowhere.sdl"]);
    assert_eq!(code(&out), 1, "{}", stderr(&out));
    assert!(stderr(&out).contains("nowhere.sdl"), "{}", stderr(&out));
    assert!(files_in(&dir).is_empty(), "{:?}", files_in(&dir));
}

#[test]
fn unwritable_output_exits_1_and_leaves_nothing() {
    let dir = scratch("unwritable");
    // Missing folders are created (as `animate` and `compare` do).
    let out = tiler(&dir, &["render", "--size", "16x16", "-o", "new/dir/x.png"]);
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    assert!(dir.join("new/dir/x.png").is_file());
    fs::remove_dir_all(dir.join("new")).unwrap();
    // The output's folder would be under a regular file: exit 1.
    fs::write(dir.join("file"), "").unwrap();
    let out = tiler(&dir, &["render", "--size", "16x16", "-o", "file/x.png"]);
    assert_eq!(code(&out), 1, "{}", stderr(&out));
    assert!(stderr(&out).contains("file"), "{}", stderr(&out));
    fs::remove_file(dir.join("file")).unwrap();
    // The output is an existing folder: a usage error, nothing written.
    fs::create_dir(dir.join("taken.png")).unwrap();
    let out = tiler(&dir, &["render", "--size", "16x16", "-o", "taken.png"]);
    assert_eq!(code(&out), 2, "{}", stderr(&out));
    assert!(stderr(&out).contains("folder"), "{}", stderr(&out));
    assert_eq!(files_in(&dir), ["taken.png"]);
}

#[test]
fn bench_prints_one_json_line() {
    let dir = scratch("bench");
    let scene = common::tests_dir().join("scenes/foundation/camera_basic.sdl");
    let out = tiler(
        &dir,
        &[
            "bench",
            scene.to_str().unwrap(),
            "--size",
            "80x60",
            "--frames",
            "3",
            "--threads",
            "2",
        ],
    );
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert_eq!(stdout.lines().count(), 1, "{stdout}");
    let v: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
    assert_eq!(v["size"], serde_json::json!([80, 60]));
    assert_eq!(v["frames"], 3);
    assert_eq!(v["threads"], 2);
    assert!(v["scene"].as_str().unwrap().ends_with("camera_basic.sdl"));
    // camera_basic: a cube (12 triangles) and a 32x16 sphere (960).
    assert_eq!(v["triangles"], 972);
    for key in [
        "ms_per_frame_median",
        "ms_per_frame_min",
        "cpu_ms_per_frame",
    ] {
        assert!(v[key].as_f64().is_some_and(|x| x >= 0.0), "{key}: {v}");
    }
    assert!(v["ms_per_frame_min"].as_f64() <= v["ms_per_frame_median"].as_f64());
    assert!(files_in(&dir).is_empty());
}

#[test]
fn bench_scene_error_exits_1() {
    let dir = scratch("bench_error");
    fs::write(dir.join("bad.sdl"), "sphere\npop\n").unwrap();
    let out = tiler(&dir, &["bench", "bad.sdl", "--frames", "1"]);
    assert_eq!(code(&out), 1, "{}", stderr(&out));
    assert!(stderr(&out).contains("bad.sdl:2:1"), "{}", stderr(&out));
}

/// `--lenient` (render, probe, compare, animate) draws what Hill's reader
/// draws, with one located warning for each thing skipped; without it the
/// first of them is the error (exit 1), ending with the hint.
#[test]
fn lenient_skips_what_hills_reader_skips() {
    let dir = scratch("lenient");
    let scene = "light 1 2 3 1 1 1\nextrude arch.dat\nmesh gone.3vn\nsphere\n";
    fs::write(dir.join("s.sdl"), scene).unwrap();
    let out = tiler(&dir, &["render", "s.sdl", "--size", "32x24"]);
    assert_eq!(code(&out), 1);
    let err = stderr(&out);
    assert!(
        err.starts_with("s.sdl:2:1: error: unknown statement 'extrude'"),
        "{err}"
    );
    assert!(
        err.trim_end().ends_with(
            "help: with --lenient, tiler skips this (as Hill's reader does) and draws the rest"
        ),
        "{err}"
    );
    assert_eq!(files_in(&dir), ["s.sdl"]);
    let expected = [
        "s.sdl:2:1: warning: unknown statement 'extrude'; skipped with the word after it",
        "s.sdl:3:6: warning: cannot open mesh file 'gone.3vn': no such file; the shape is drawn \
         without it",
    ];
    let runs: [&[&str]; 4] = [
        &["render", "s.sdl", "--lenient", "--size", "32x24"],
        &[
            "probe",
            "s.sdl",
            "--lenient",
            "--size",
            "32x24",
            "--pixel",
            "16,12",
        ],
        &[
            "compare",
            "s.sdl",
            "--lenient",
            "--size",
            "32x24",
            "--vary",
            "shading=flat,phong",
        ],
        &[
            "animate",
            "s.sdl",
            "--lenient",
            "--size",
            "32x24",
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
        let err = stderr(&out);
        assert_eq!(code(&out), 0, "{args:?}: {err}");
        // once each, also where compare reads the scene once a cell
        let warnings: Vec<&str> = err.lines().filter(|l| l.contains(": warning: ")).collect();
        assert_eq!(warnings, expected, "{args:?}");
    }
    assert!(files_in(&dir).contains(&"s.png".to_string()));
    // a warning in an added statement names the option
    let out = tiler(
        &dir,
        &[
            "render",
            "s.sdl",
            "--lenient",
            "--set",
            "bogus 1",
            "-o",
            "t.png",
        ],
    );
    assert_eq!(code(&out), 0);
    assert!(
        stderr(&out).contains("--set:1:1: warning: unknown statement 'bogus'"),
        "{}",
        stderr(&out)
    );
}

/// A scene with shapes and no light source renders, with a warning in both
/// modes (printed under --quiet too): it is black but for emission and the
/// global ambient.
#[test]
fn a_scene_without_light_warns() {
    let dir = scratch("unlit");
    fs::write(dir.join("dark.sdl"), "sphere\n").unwrap();
    for extra in [None, Some("--lenient"), Some("--quiet")] {
        let mut args = vec!["render", "dark.sdl", "--size", "32x24"];
        args.extend(extra);
        let out = tiler(&dir, &args);
        assert_eq!(code(&out), 0);
        let err = stderr(&out);
        assert!(
            err.starts_with("dark.sdl: warning: the scene has no light source"),
            "{extra:?}: {err}"
        );
        assert_eq!(
            err.lines().count(),
            if extra == Some("--quiet") { 1 } else { 2 }
        );
    }
    assert!(dir.join("dark.png").is_file());
}
