//! Every kind of error, at its exact place. Lines and columns are those
//! glref (shared/glref) reports for the same text; messages are ours.

use std::path::PathBuf;

use tiler_sdl::{parse_str, SdlError};

/// A folder with a broken OBJ, a short .3vn and a file that is no picture.
fn fixtures() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tiler-sdl-errors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("bad.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n").unwrap();
    std::fs::write(
        dir.join("neg.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 1 0\nf 4/-4 3 2\n",
    )
    .unwrap();
    std::fs::write(dir.join("short.3vn"), "3 1 1\n0 0 0 1 0 0\n").unwrap();
    std::fs::write(dir.join("bad.png"), "not a png").unwrap();
    dir
}

fn error(source: &str) -> SdlError {
    match parse_str(source, "t.sdl", &fixtures()) {
        Ok(s) => panic!(
            "{source:?} read {} shapes, expected an error",
            s.shapes.len()
        ),
        Err(e) => e,
    }
}

/// (source, line, column, a part of the message); a table, one case a line.
#[rustfmt::skip]
const CASES: &[(&str, u32, u32, &str)] = &[
    // numbers
    ("translate 1 x 3", 1, 13, "expected a number (argument 2 of 'translate dx dy dz'), got 'x'"),
    ("scale 1e999 1 1", 1, 7, "too large to be a finite number"),
    ("translate 1 2 nan", 1, 15, "got 'nan'"),
    ("translate 1 2 inf", 1, 15, "got 'inf'"),
    ("translate 1 2 1.5.", 1, 15, "got '1.5.'"),
    ("1 2 3", 1, 1, "expected a statement keyword, got the number '1' (too many arguments?)"),
    // keywords
    ("Sphere", 1, 1, "unknown statement 'Sphere' (did you mean 'sphere'?)"),
    ("cube\n  exponent 3", 2, 3, "unknown statement 'exponent' (did you mean 'specularExponent'?)"),
    ("spherepop", 1, 1, "(did you mean 'sphere'?)"),
    ("translat 1 2 3", 1, 1, "(did you mean 'translate'?)"),
    ("cameraMove 1 2 3", 1, 1, "'slide du dv dn', 'roll deg', 'pitch deg' and 'yaw deg'"),
    ("}", 1, 1, "unexpected '}'"),
    ("shading Flat", 1, 9, "expected one of flat|gouraud|phong, got 'Flat' (did you mean 'flat'?)"),
    ("twoSided true", 1, 10, "expected T or F for 'twoSided', got 'true'"),
    ("cullBackFaces t", 1, 15, "expected T or F"),
    // the stack and macros
    ("push pop pop", 1, 10, "pop without a matching push"),
    ("def a { cube", 1, 7, "def a: no '}' closes this '{'"),
    ("def a { cube { }", 1, 14, "'{' inside its body"),
    ("def a { cube }\ndef a { sphere }", 2, 5, "def a: already defined at t.sdl:1:5"),
    ("use nothing", 1, 5, "no definition named 'nothing'"),
    ("def cube { }", 1, 5, "'cube' is a keyword and cannot be a name"),
    ("def 9a { }", 1, 5, "'9a' is not a name"),
    ("def a b", 1, 7, "expected '{', got 'b'"),
    ("def a { use a }\nuse a", 1, 9, "use a: more than 64 nested uses"),
    // missing arguments
    ("translate 1 2", 1, 1, "'translate': missing a number (argument 3 of 'translate dx dy dz') \
         at end of file"),
    ("def m { translate 1 2 }\nuse m", 1, 9, "at end of the definition"),
    ("texture", 1, 1, "'texture': missing none, image FILE, checker N r1 g1 b1 r2 g2 b2, \
         fakesphere, or a number n (Hill) at end of file"),
    ("def", 1, 1, "'def': missing a name"),
    // files
    ("mesh missing.obj", 1, 6, "cannot open mesh file 'missing.obj'"),
    ("cube\nmesh bad.obj", 2, 6, "line 4: face vertex index 4 is out of range"),
    ("mesh neg.obj", 1, 6, "line 6: face texture coordinate index -4 is out of range"),
    ("mesh short.3vn", 1, 6, "the file ended before vertex 2 of 3"),
    ("texture image missing.png", 1, 15, "cannot open picture 'missing.png'"),
    ("texture image bad.png", 1, 15, "cannot read picture"),
    ("makePixmap 1 bad.png", 1, 14, "cannot read picture"),
    ("envMap missing.png", 1, 8, "cannot open picture 'missing.png'"),
    ("bumpMap missing.png 2", 1, 9, "cannot open picture 'missing.png'"),
    // ranges
    ("tessellation 2 2", 1, 14, "argument 1 must be an integer in [3, 4096]"),
    ("tessellation 3 1", 1, 16, "argument 2 must be an integer in [2, 4096]"),
    ("tessellation 3.5 2", 1, 14, "an integer"),
    ("tessellation 4097 2", 1, 14, "an integer in [3, 4096]"),
    ("cameraShape 180 1 2", 1, 13, "viewAngle must be in (0, 180)"),
    ("cameraShape 0 1 2", 1, 13, "viewAngle must be in (0, 180)"),
    ("cameraShape 30 2 1", 1, 16, "need 0 < nearDist < farDist"),
    ("cameraShape 30 0 1", 1, 16, "need 0 < nearDist < farDist"),
    ("cameraOrtho 1 1 0 1 0 1", 1, 1, "cameraOrtho: need left != right"),
    ("camera 1 1 1 1 1 1 0 1 0", 1, 1, "eye equals look"),
    ("camera 0 5 0 0 0 0 0 1 0", 1, 1, "up is parallel"),
    ("light 1 1 1 1 1 1 attenuation 0 0 0", 1, 19, "all coefficients are zero"),
    ("light 1 1 1 1 1 1 attenuation 1 -1 0", 1, 33, "coefficients must be >= 0"),
    ("shadowBufferSize 15", 1, 18, "an integer in [16, 8192]"),
    ("shadowBufferSize 8193", 1, 18, "an integer in [16, 8192]"),
    ("shadowBias -1", 1, 12, "shadowBias must be >= 0"),
    ("shadowSoftness 17", 1, 16, "an integer in [0, 16]"),
    ("reflectivity 1.5", 1, 14, "reflectivity must be in [0, 1]"),
    ("specularExponent -1", 1, 18, "specularExponent must be >= 0"),
    ("taperedCylinder -1", 1, 17, "must be >= 0"),
    ("parameters 65", 1, 12, "an integer in [0, 64]"),
    ("parameters 2 1", 1, 1, "missing a number (argument 3 of 'parameters k p1 ... pk')"),
    ("rotate 30 0 0 0", 1, 11, "the axis is the zero vector"),
    // lights
    ("directionalLight 1 1 1 1 1 1 spot 0 0 -1 30 2", 1, 30,
     "the most recent light is a directionalLight"),
    ("directionalLight 0 0 0 1 1 1", 1, 18, "the zero vector"),
    ("light 1 1 1 1 1 1 spot 0 0 -1 91 2", 1, 31, "cutoff must be in [0, 90] or 180"),
    ("light 1 1 1 1 1 1 spot 0 0 -1 30 129", 1, 34, "exponent must be in [0, 128]"),
    ("light 1 1 1 1 1 1 spot 0 0 0 30 2", 1, 24, "the zero vector"),
    ("lightAmbient 1 1 1", 1, 1, "'lightAmbient' needs a preceding light"),
    ("spot 0 0 -1 30 2", 1, 1, "'spot' needs a preceding light"),
    // booleans and textures
    ("union cube", 1, 1, "'union' needs two objects"),
    ("union union cube sphere", 1, 1, "'union' needs two objects"),
    ("cube\ndifference cube square", 2, 17,
     "'square' cannot be an object of a boolean: a square is a surface"),
    ("union plane cube", 1, 7, "'plane' cannot be an object of a boolean: the plane is infinite"),
    ("intersection cube teapot", 1, 19,
     "'teapot' cannot be an object of a boolean: the teapot is not closed"),
    ("difference cube push scale 1 1 1 union sphere square pop", 1, 47, "a square is a surface"),
    ("texture 3", 1, 9, "slot 3 holds no picture"),
    ("texture -5", 1, 9, "Hill's procedural textures are -1"),
    ("texture 1.5", 1, 9, "must be an integer"),
    ("texture checker 0 1 1 1 0 0 0", 1, 17, "an integer in [1, 4096]"),
    ("texture Image x.png", 1, 9, "(did you mean 'image'?)"),
    ("texture 1 parameters 4 0 0 0 1 square", 1, 9, "slot 1 holds no picture"),
    ("texture -2 parameters 4 0 0 0 1 square", 1, 33, "empty rectangle"),
];

#[test]
fn every_error_at_its_place() {
    let mut failures = Vec::new();
    for &(source, line, column, part) in CASES {
        let e = error(source);
        if (e.line, e.column) != (line, column) || !e.message.contains(part) {
            failures.push(format!(
                "{source:?}: want {line}:{column} '{part}', got {e}"
            ));
        }
        if e.expected.is_empty() || e.found.is_empty() {
            failures.push(format!("{source:?}: expected/found missing: {e:?}"));
        }
        if e.file != "t.sdl" || e.source_line.is_none() {
            failures.push(format!("{source:?}: file or source line missing: {e:?}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn a_use_chain_names_every_use_innermost_first() {
    let e = error("def inner { pop }\ndef outer {\n  use inner }\npush\n use outer\nuse outer");
    assert_eq!((e.line, e.column), (1, 13));
    let notes: Vec<_> = e
        .notes
        .iter()
        .map(|n| (n.line, n.column, n.message.as_str()))
        .collect();
    assert_eq!(
        notes,
        [
            (3, 3, "expanded from 'use inner' here"),
            (6, 1, "expanded from 'use outer' here")
        ]
    );
    assert_eq!(
        e.render(),
        "t.sdl:1:13: error: pop without a matching push (the stack holds only the current \
         transformation)\n  |\n1 | def inner { pop }\n  |             ^^^\n\
         t.sdl:3:3: note: expanded from 'use inner' here\n\
         t.sdl:6:1: note: expanded from 'use outer' here\n"
    );
}

#[test]
fn recursion_stops_at_64_uses() {
    let e = error("def a { use a }\nuse a");
    assert_eq!(e.notes.len(), 64);
    assert_eq!((e.notes[63].line, e.notes[63].column), (2, 1));
    // 64 nested uses are fine
    let mut src = String::from("def m0 { cube }\n");
    for i in 1..64 {
        src.push_str(&format!("def m{i} {{ use m{} }}\n", i - 1));
    }
    src.push_str("use m63\n");
    assert_eq!(
        parse_str(&src, "t.sdl", &fixtures()).unwrap().shapes.len(),
        1
    );
    src.push_str("def m64 { use m63 }\nuse m64\n");
    assert!(error(&src).message.contains("more than 64 nested uses"));
}

#[test]
fn a_redefinition_names_both_places() {
    let e = error("def a { cube }\n  def a { sphere }");
    assert_eq!((e.line, e.column), (2, 7));
    assert_eq!((e.notes[0].line, e.notes[0].column), (1, 5));
    assert!(e.notes[0].message.contains("first defined here"));
}

#[test]
fn undefined_macros_suggest_a_defined_name() {
    let e = error("def jackPart { cube }\nuse jackpart");
    assert!(e.message.contains("(did you mean 'jackPart'?)"), "{e}");
}

#[test]
fn messages_are_single_lines_and_carets_sit_under_the_token() {
    let e = error("cube\n\ttranslate 1 oops 3\n");
    assert_eq!(e.width, 4);
    let text = e.render();
    assert!(
        text.contains("2 | \ttranslate 1 oops 3\n  | \t            ^^^^\n"),
        "{text}"
    );
    assert!(!e.message.contains('\n'));
}

#[test]
fn a_missing_scene_file_is_an_error_without_a_line() {
    let e = tiler_sdl::load_file(std::path::Path::new("no/such/scene.sdl")).unwrap_err();
    assert_eq!((e.file.as_str(), e.line), ("no/such/scene.sdl", 0));
    assert!(
        e.to_string()
            .starts_with("no/such/scene.sdl: error: cannot open scene file"),
        "{e}"
    );
    assert_eq!(e.render(), format!("{e}\n"));
}

/// Random statements, numbers, braces and words never panic: each text
/// reads or gives an error with a place in the file.
#[test]
fn token_soup_never_panics() {
    let words: Vec<&str> = tiler_sdl::statements::STATEMENTS
        .iter()
        .map(|s| s.keyword)
        .chain([
            "{",
            "}",
            "1",
            "-1",
            "0",
            "2.5",
            "1e999",
            "T",
            "F",
            "x",
            "a",
            "b",
            "none",
            "flat",
            "image",
            "checker",
            "quads.obj",
            "neat.bmp",
            "-3",
            "7",
            "64",
            "4096",
        ])
        .collect();
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes");
    let mut seed: u64 = 0x5eed;
    let mut next = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 33) as usize
    };
    for _ in 0..2000 {
        let n = next() % 40;
        let text: Vec<&str> = (0..n).map(|_| words[next() % words.len()]).collect();
        let text = text.join(if next() % 2 == 0 { " " } else { "\n" });
        if let Err(e) = parse_str(&text, "t.sdl", &dir) {
            assert!(e.line >= 1 && e.column >= 1, "{text:?}: {e}");
            let _ = e.render();
        }
    }
}
