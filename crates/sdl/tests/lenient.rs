//! The lenient read (scene-format.md, "Reading leniently"): what Hill's
//! reader skips is skipped, with one located warning each; read strictly,
//! the same faults are errors marked `skippable`; every other fault stays an
//! error in both modes. And the warning for a scene without light.

use std::path::{Path, PathBuf};

use tiler_scene::Scene;
use tiler_sdl::{read_bytes, Limits, Loaded, ReadOptions, SdlError, Warning};

fn dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes")
}

#[allow(clippy::result_large_err)]
fn read(source: &str, lenient: bool) -> Result<Loaded, SdlError> {
    let options = ReadOptions {
        limits: Limits::default(),
        lenient,
    };
    read_bytes(source.as_bytes(), "t.sdl", &dir(), &options)
}

/// A lenient read that must succeed.
fn lenient(source: &str) -> (Scene, Vec<Warning>) {
    let read = read(source, true).unwrap_or_else(|e| panic!("{}", e.render()));
    (read.scene, read.warnings)
}

/// The warnings as `line:col message`.
fn places(warnings: &[Warning]) -> Vec<String> {
    warnings
        .iter()
        .map(|w| format!("{}:{} {}", w.line, w.column, w.message))
        .collect()
}

/// A strict read that must fail with a skippable error at `line:col`.
fn strict_skippable(source: &str, line: u32, col: u32) -> SdlError {
    let e = read(source, false).expect_err("a strict read fails");
    assert!(e.skippable, "{}", e.render());
    assert_eq!((e.line, e.column), (line, col), "{}", e.render());
    e
}

const LIGHT: &str = "light 1 2 3 1 1 1\n";

#[test]
fn an_unknown_word_is_skipped_to_the_next_statement_keyword() {
    let src = format!("{LIGHT}extrude arch.dat 3 4 sphere\nexponent 50 cube\n");
    let (scene, w) = lenient(&src);
    assert_eq!(scene.shapes.len(), 2);
    assert_eq!(
        places(&w),
        [
            "2:1 unknown statement 'extrude'; skipped with the 3 words after it",
            "3:1 unknown statement 'exponent' (did you mean 'specularExponent'?); skipped with \
             the word after it"
        ]
    );
    strict_skippable(&src, 2, 1);
    // a stray number (too many arguments) and a stray brace are skipped too
    let (scene, w) = lenient(&format!("{LIGHT}translate 1 2 3 4 cube }} sphere"));
    assert_eq!((scene.shapes.len(), w.len()), (2, 2), "{w:?}");
}

#[test]
fn a_place_in_a_macro_warns_once() {
    let src = format!("{LIGHT}def m {{ bogus cube }}\nuse m use m\nuse m\n");
    let (scene, w) = lenient(&src);
    assert_eq!(scene.shapes.len(), 3);
    assert_eq!(places(&w), ["2:9 unknown statement 'bogus'; skipped"]);
    let e = strict_skippable(&src, 2, 9);
    assert_eq!(e.notes.len(), 1, "the use that led there");
}

#[test]
fn a_missing_mesh_draws_the_shape_without_it() {
    let src = format!("{LIGHT}union mesh nosuch.3vn cube\nsphere\n");
    let (scene, w) = lenient(&src);
    // the boolean keeps its two objects: the mesh is an empty shape
    assert_eq!(scene.shapes.len(), 3);
    assert!(scene.shapes[0].mesh.triangles.is_empty());
    assert_eq!(w.len(), 1);
    assert!(
        w[0].message
            .starts_with("cannot open mesh file 'nosuch.3vn'")
            && w[0].message.ends_with("; the shape is drawn without it"),
        "{w:?}"
    );
    assert_eq!((w[0].line, w[0].column), (2, 12));
    let e = strict_skippable(&src, 2, 12);
    assert!(e.message.contains("cannot open mesh file"));
    // a mesh file that opens but does not read is an error in both modes
    let bad = format!("{LIGHT}mesh neat.bmp\n");
    assert!(!read(&bad, true).unwrap_err().skippable);
}

#[test]
fn a_missing_picture_leaves_the_shapes_untextured() {
    let src = format!(
        "{LIGHT}makePixmap 1 nosuch.bmp makePixmap 2 neat.bmp\n\
         texture 1 sphere texture 2 cube texture image gone.png square\n\
         envMap gone.png bumpMap gone.png 0.5 torus\n"
    );
    let (scene, w) = lenient(&src);
    assert_eq!(scene.shapes.len(), 4);
    assert!(scene.shapes[0].texturing.texture.is_none());
    assert!(scene.shapes[1].texturing.texture.is_some());
    assert!(scene.shapes[2].texturing.texture.is_none());
    let torus = &scene.shapes[3].texturing;
    assert!(torus.env_map.is_none() && torus.bump_map.is_none());
    // one warning a missing file: `texture 1` says nothing more
    let at: Vec<(u32, u32)> = w.iter().map(|w| (w.line, w.column)).collect();
    assert_eq!(at, [(2, 14), (3, 47), (4, 8), (4, 25)], "{w:?}");
    assert!(w[0]
        .message
        .ends_with("the slot stays empty (its shapes untextured)"));
    strict_skippable(&src, 2, 14);
    // a slot never filled
    let (scene, w) = lenient(&format!("{LIGHT}texture 3 cube"));
    assert!(scene.shapes[0].texturing.texture.is_none());
    assert!(w[0].message.contains("slot 3 holds no picture"), "{w:?}");
    strict_skippable(&format!("{LIGHT}texture 3 cube"), 2, 9);
}

#[test]
fn a_statement_cut_off_by_the_end_is_skipped() {
    let (scene, w) = lenient(&format!("{LIGHT}sphere\ntexture"));
    assert_eq!(scene.shapes.len(), 1);
    assert_eq!(w.len(), 1);
    assert!(w[0].message.contains("'texture': missing"), "{w:?}");
    assert!(w[0].message.ends_with("at end of file; skipped"), "{w:?}");
    strict_skippable(&format!("{LIGHT}sphere\ntexture"), 3, 1);
    let (_, w) = lenient(&format!("{LIGHT}def m {{ translate 1 2 }} use m cube"));
    assert!(w[0].message.contains("end of the definition"), "{w:?}");
}

#[test]
fn ray_tracer_fields_are_mentioned_once() {
    let src = format!("{LIGHT}transparency .5 maxRecursionDepth 3 speedOfLight .9 sphere");
    let (scene, w) = lenient(&src);
    assert_eq!(scene.shapes[0].ray_trace.transparency, 0.5);
    assert_eq!(w.len(), 1, "{w:?}");
    assert_eq!((w[0].line, w[0].column), (2, 1));
    assert!(w[0].message.contains("ray-tracer fields"), "{w:?}");
    // read strictly they are read without a word
    assert!(read(&src, false).unwrap().warnings.is_empty());
}

#[test]
fn other_faults_stay_errors() {
    for src in [
        "translate 1 x 2 cube",
        "pop",
        "def m { cube",
        "use nothing",
        "specularExponent -1",
        "tessellation 0 0",
    ] {
        let e = read(src, true).expect_err(src);
        assert!(!e.skippable, "{src}: {}", e.render());
    }
    let options = ReadOptions {
        limits: Limits {
            shapes: 1,
            ..Limits::default()
        },
        lenient: true,
    };
    let e = read_bytes(b"bogus cube cube", "t.sdl", &dir(), &options).unwrap_err();
    assert!(e.message.contains("budget"), "{}", e.render());
}

#[test]
fn a_scene_without_light_warns_in_both_modes() {
    for lenient in [false, true] {
        let w = read("sphere", lenient).unwrap().warnings;
        assert_eq!(w.len(), 1);
        assert_eq!((w[0].file.as_str(), w[0].line), ("t.sdl", 0));
        assert!(w[0].message.contains("no light source"), "{w:?}");
        assert!(w[0]
            .to_string()
            .starts_with("t.sdl: warning: the scene has no light"));
        // lit, or with nothing to light: no warning
        for quiet in [
            "cameraLight 1 1 1 sphere",
            "background 1 0 0",
            "directionalLight 0 0 1 1 1 1 cube",
        ] {
            assert!(read(quiet, lenient).unwrap().warnings.is_empty(), "{quiet}");
        }
    }
}

#[test]
fn warnings_name_their_place() {
    let w = Warning {
        file: "a.sdl".into(),
        line: 3,
        column: 7,
        message: "m".into(),
    };
    assert_eq!(w.to_string(), "a.sdl:3:7: warning: m");
}
