//! The budgets of scene-format.md ("Budgets"): each refused before the work
//! it bounds, with an error at the statement that crossed it; and the mesh
//! cache keyed on what a shape really uses.
#![allow(clippy::result_large_err)] // the API's own error type

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use tiler_sdl::{parse_bytes_with, parse_str, Limits, SdlError};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tiler-sdl-budgets-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn read_with(source: &str, limits: &Limits) -> Result<tiler_scene::Scene, SdlError> {
    parse_bytes_with(source.as_bytes(), "t.sdl", Path::new(""), limits)
}

fn error_with(source: &str, limits: &Limits) -> SdlError {
    match read_with(source, limits) {
        Ok(s) => panic!(
            "{source:?}: read {} shapes, expected an error",
            s.shapes.len()
        ),
        Err(e) => e,
    }
}

/// `def a0 { BODY } def a1 { use a0 use a0 } … use aN`: 2^N expansions.
fn doubling(body: &str, levels: usize) -> String {
    let mut s = format!("def a0 {{ {body} }}\n");
    for i in 1..=levels {
        s += &format!("def a{i} {{ use a{} use a{} }}\n", i - 1, i - 1);
    }
    s + &format!("use a{levels}\n")
}

#[test]
fn a_doubling_fan_out_is_refused_at_once_at_its_use() {
    let start = Instant::now();
    let e = error_with(&doubling("translate 0 0 0", 60), &Limits::default());
    assert!(
        start.elapsed() < Duration::from_millis(500),
        "{:?}",
        start.elapsed()
    );
    assert_eq!((e.line, e.column), (62, 1), "{e}");
    assert!(e.message.contains("budget of 10000000 statements"), "{e}");
    // the same with the definitions in reverse order (names used before
    // they are defined are counted when the outer use runs)
    let mut s = String::from("def b0 { use a60 }\n");
    s += &doubling("cube", 60).replace("use a60\n", "use b0\n");
    let e = error_with(&s, &Limits::default());
    assert!(e.message.contains("budget"), "{e}");
    assert!(start.elapsed() < Duration::from_millis(1000));
}

#[test]
fn statements_executed_are_counted_one_by_one_too() {
    let limits = Limits {
        statements: 100,
        ..Limits::default()
    };
    // 100 statements are fine, 101 are not: the 101st is named
    let ok = "translate 0 0 0\n".repeat(100);
    assert!(read_with(&ok, &limits).is_ok());
    let e = error_with(&(ok + "cube\n"), &limits);
    assert_eq!((e.line, e.column), (101, 1), "{e}");
    assert!(e.message.contains("more than 100 statements"), "{e}");
    // under the budget, uses run as before
    let s = doubling("cube", 4);
    assert_eq!(read_with(&s, &limits).unwrap().shapes.len(), 16);
}

#[test]
fn triangles_are_counted_before_tessellating() {
    let start = Instant::now();
    let e = error_with(
        "tessellation 4096 2 light 1 2 3 1 1 1 teapot",
        &Limits::default(),
    );
    assert!(
        start.elapsed() < Duration::from_millis(200),
        "{:?}",
        start.elapsed()
    );
    assert_eq!((e.line, e.column), (1, 39), "{e}");
    assert!(e.message.contains("67108864 triangles"), "{e}");
    // the budget is the sum over shapes: 2^13 spheres of 8192 triangles
    // stop at the sphere that crosses it (and the 40-level fan-out of
    // spheres at its use, by the statements it would run)
    let s = format!("tessellation 64 64\n{}", doubling("sphere", 13));
    let e = error_with(&s, &Limits::default());
    assert!(e.message.contains("budget of 33554432"), "{e}");
    assert_eq!((e.line, e.column), (2, 10), "{e}");
    let e = error_with(&doubling("sphere", 40), &Limits::default());
    assert!(e.message.contains("budget"), "{e}");
    let limits = Limits {
        triangles: 1024,
        ..Limits::default()
    };
    assert!(read_with("sphere", &limits).is_ok()); // 2·32·16
    let e = error_with("cube\nsphere", &limits);
    assert_eq!((e.line, e.column), (2, 1), "{e}");
}

#[test]
fn shapes_are_counted() {
    let limits = Limits {
        shapes: 3,
        ..Limits::default()
    };
    assert!(read_with("cube cube cube", &limits).is_ok());
    let e = error_with("cube cube cube cube", &limits);
    assert_eq!((e.line, e.column), (1, 16), "{e}");
    assert!(e.message.contains("budget of 3 shapes"), "{e}");
    // 2^18 cubes are refused at the first cube past the default budget
    let e = error_with(&doubling("cube", 19), &Limits::default());
    assert!(e.message.contains("budget of 262144 shapes"), "{e}");
}

#[test]
fn a_mesh_file_counts_its_triangles_and_its_bytes() {
    let dir = scratch("mesh");
    std::fs::write(
        dir.join("quad.obj"),
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n",
    )
    .unwrap();
    let limits = Limits {
        triangles: 3,
        ..Limits::default()
    };
    let read = |s: &str, l: &Limits| parse_bytes_with(s.as_bytes(), "t.sdl", &dir, l);
    assert!(read("mesh quad.obj", &limits).is_ok());
    let e = read("mesh quad.obj mesh quad.obj", &limits).unwrap_err();
    assert_eq!((e.line, e.column), (1, 15), "{e}");
    let small = Limits {
        file_bytes: 40,
        ..Limits::default()
    };
    let e = read("mesh quad.obj", &small).unwrap_err();
    assert!(e.message.contains("budget of"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn shadow_maps_are_counted_per_light() {
    let point = "light 1 2 3 1 1 1\n";
    // 8192² × 6 maps of a point light: refused at shadowBufferSize
    let e = error_with(
        &format!("shadows buffer\nshadowBufferSize 8192\n{point}cube"),
        &Limits::default(),
    );
    assert_eq!((e.line, e.column), (2, 1), "{e}");
    assert!(e.message.contains("6 depth maps"), "{e}");
    // without shadow buffers the size costs nothing
    assert!(read_with(
        &format!("shadows projected\nshadowBufferSize 8192\n{point}cube"),
        &Limits::default()
    )
    .is_ok());
    // a narrow spotlight has one map
    let spot = "shadows buffer shadowBufferSize 8192 light 1 2 3 1 1 1 spot 0 0 -1 30 1 cube";
    assert!(read_with(spot, &Limits::default()).is_ok());
    // a camera light has six, as a point light (a narrow one, one)
    let camera = "shadows buffer shadowBufferSize 2048 light 1 2 3 1 1 1 \
                  cameraLight 1 1 1 cube";
    assert!(read_with(camera, &Limits::default()).is_ok());
    let e = error_with(&format!("{camera} cameraLight 1 1 1"), &Limits::default());
    assert!(e.message.contains("18 depth maps"), "{e}");
    let narrow = format!("{camera} cameraLight 1 1 1 spot 0 0 -1 30 1");
    assert!(read_with(&narrow, &Limits::default()).is_ok());
    let two = format!("{narrow} cameraLight 1 1 1 spot 0 0 -1 30 1");
    assert!(read_with(&two, &Limits::default()).is_ok());
    let e = error_with(&format!("{narrow} cameraLight 1 1 1"), &Limits::default());
    assert!(e.message.contains("19 depth maps"), "{e}");
    // the default size, eight point lights: 48 maps of 1024² is fine
    let eight = format!("shadows buffer {} cube", point.repeat(8));
    assert!(read_with(&eight, &Limits::default()).is_ok());
}

#[test]
fn huge_words_are_quoted_short_and_found_fast() {
    let word = "x".repeat(1_000_000);
    let start = Instant::now();
    let e = error_with(&word, &Limits::default());
    assert!(
        start.elapsed() < Duration::from_millis(500),
        "{:?}",
        start.elapsed()
    );
    let text = e.render();
    assert!(text.len() < 1000, "{} bytes", text.len());
    assert!(e.message.contains("1000000 characters"), "{e}");
    // a word near a keyword still gets its suggestion
    let e = error_with("cub", &Limits::default());
    assert!(e.message.contains("did you mean 'cube'"), "{e}");
    // a long line is shown as a window around the column, caret in place
    let line = format!("{} cub {}", "cube ".repeat(100), "cube ".repeat(100));
    let text = error_with(&line, &Limits::default()).render();
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[2].len() < 250, "{}", lines[2]);
    let caret = lines[3].chars().position(|c| c == '^').unwrap();
    let shown: String = lines[2].chars().skip(caret).take(4).collect();
    assert_eq!(shown, "cub ", "{text}");
}

#[test]
fn too_many_words_are_refused() {
    let limits = Limits {
        tokens: 10,
        ..Limits::default()
    };
    assert!(read_with("cube cube cube cube cube cube cube cube cube cube", &limits).is_ok());
    let e = error_with(
        "cube cube cube cube cube cube cube cube cube cube cube",
        &limits,
    );
    assert!(e.message.contains("more than 10 words"), "{e}");
}

#[test]
fn pictures_are_measured_before_they_are_decoded() {
    let dir = scratch("pictures");
    // a header that claims 13000 × 13000 and no pixel data: refused by its size
    std::fs::write(dir.join("huge.ppm"), b"P6\n13000 13000\n255\n").unwrap();
    std::fs::write(dir.join("empty.ppm"), b"P6\n0 0\n255\n").unwrap();
    std::fs::write(dir.join("flat.ppm"), b"P6\n0 5\n255\n").unwrap();
    std::fs::write(dir.join("one.ppm"), b"P6\n1 1\n255\n\x01\x02\x03").unwrap();
    let read = |s: &str| parse_str(s, "t.sdl", &dir);
    let e = read("texture image huge.ppm cube").unwrap_err();
    assert!(e.message.contains("13000x13000"), "{e}");
    assert!(e.message.contains("budget"), "{e}");
    for empty in ["empty.ppm", "flat.ppm"] {
        let e = read(&format!("texture image {empty} cube")).unwrap_err();
        assert_eq!((e.line, e.column), (1, 15), "{e}");
    }
    assert!(read("texture image one.ppm cube").is_ok());
    // the budget is over all distinct pictures; one picture twice counts once
    let limits = Limits {
        texels: 1,
        ..Limits::default()
    };
    let with = |s: &str| parse_bytes_with(s.as_bytes(), "t.sdl", &dir, &limits);
    assert!(with("texture image one.ppm cube texture image one.ppm cube").is_ok());
    std::fs::copy(dir.join("one.ppm"), dir.join("two.ppm")).unwrap();
    let e = with("texture image one.ppm cube texture image two.ppm cube").unwrap_err();
    assert_eq!((e.line, e.column), (1, 42), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn files_that_are_not_files_are_named() {
    let dir = scratch("kinds");
    std::fs::create_dir(dir.join("folder.obj")).unwrap();
    std::os::unix::fs::symlink(dir.join("b.obj"), dir.join("a.obj")).unwrap();
    std::os::unix::fs::symlink(dir.join("a.obj"), dir.join("b.obj")).unwrap();
    let fifo = dir.join("pipe.obj");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    let read = |s: &str| parse_str(s, "t.sdl", &dir);
    let cases = [
        ("mesh folder.obj", "a directory"),
        ("mesh a.obj", "a loop of symbolic links"),
        ("mesh /dev/zero", "a character device"),
        ("texture image /dev/zero cube", "a character device"),
        ("mesh missing.obj", "no such file"),
    ];
    for (source, want) in cases {
        let e = read(source).unwrap_err();
        assert!(e.message.contains(want), "{source}: {e}");
    }
    if made.is_ok_and(|s| s.success()) {
        let e = read("mesh pipe.obj").unwrap_err();
        assert!(e.message.contains("a FIFO"), "{e}");
    }
    // a zero-filled mesh file: the message quotes only the start of it
    std::fs::write(dir.join("zeros.3vn"), vec![0u8; 5 << 20]).unwrap();
    let e = read("mesh zeros.3vn").unwrap_err();
    assert!(e.render().len() < 1000, "{} bytes", e.render().len());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_scene_file_that_is_a_device_is_read_only_up_to_the_budget() {
    let limits = Limits {
        file_bytes: 1 << 20,
        ..Limits::default()
    };
    let e = tiler_sdl::load_file_with(Path::new("/dev/zero"), &limits).unwrap_err();
    assert!(e.message.contains("a character device"), "{e}");
    let e = tiler_sdl::load_file_with(Path::new("/"), &limits).unwrap_err();
    assert!(e.message.contains("a directory"), "{e}");
}

#[test]
fn the_mesh_cache_keys_on_what_the_shape_uses() {
    let mut s = String::new();
    for stacks in 2..12 {
        s += &format!("tessellation 32 {stacks} teapot sphere\n");
    }
    let scene = parse_str(&s, "t.sdl", Path::new("")).unwrap();
    let teapots: Vec<_> = scene.shapes.iter().filter(|s| s.name == "teapot").collect();
    assert_eq!(teapots.len(), 10);
    for t in &teapots {
        assert!(
            Arc::ptr_eq(&t.mesh, &teapots[0].mesh),
            "the teapot ignores stacks"
        );
    }
    let spheres: Vec<_> = scene.shapes.iter().filter(|s| s.name == "sphere").collect();
    assert!(!Arc::ptr_eq(&spheres[0].mesh, &spheres[1].mesh));
    // cubes ignore the tessellation entirely
    let scene = parse_str(
        "tessellation 3 2 cube tessellation 99 9 cube",
        "t.sdl",
        Path::new(""),
    )
    .unwrap();
    assert!(Arc::ptr_eq(&scene.shapes[0].mesh, &scene.shapes[1].mesh));
}

#[test]
fn a_caret_is_as_wide_as_the_word_shown() {
    // 'cub' + a byte that is not UTF-8 + 'e': shown as five characters
    let e =
        tiler_sdl::parse_bytes(b"light 1 2 3 1 1 1 cub\xffe", "t.sdl", Path::new("")).unwrap_err();
    let text = e.render();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[2], "1 | light 1 2 3 1 1 1 cub\u{fffd}e", "{text}");
    assert_eq!(lines[3], format!("  | {}^^^^^", " ".repeat(18)), "{text}");
}
