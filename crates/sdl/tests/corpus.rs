//! Every scene of the SDL corpus (`shared/sdl-corpus/`, copied into the
//! repository as `tests/sdl-corpus/`) gives exactly what glref gives
//! (shared/glref/README.md, "The corpus"): the ones that render parse with
//! glref's triangle count, the others fail at glref's line and column with
//! its message. Also our own scenes in `tests/scenes/`, whose triangle
//! counts are glref's (`glref X.sdl -o x.png --frames 1` prints them).

use std::path::{Path, PathBuf};

use tiler_sdl::{load_file, SdlError};

fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/sdl-corpus")
}

fn scenes() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes")
}

enum Outcome {
    /// Reads, with this many shapes and (glref's) triangles.
    Renders { shapes: usize, triangles: usize },
    /// Fails at line:column with a message starting so, and these notes.
    Fails {
        at: (u32, u32),
        message: &'static str,
        notes: &'static [(u32, u32, &'static str)],
    },
}
use Outcome::*;

const TABLE: &[(&str, Outcome)] = &[
    (
        "jared_myScene.dat",
        Renders {
            shapes: 7,
            triangles: 84,
        },
    ),
    (
        "synthetic/tokenizer-edges.sdl",
        Renders {
            shapes: 4,
            triangles: 5964,
        },
    ),
    (
        "bookScene.dat",
        Fails {
            at: (7, 1),
            message: "unknown statement 'exponent' (did you mean 'specularExponent'?)",
            notes: &[],
        },
    ),
    (
        "hlscene1.dat",
        Fails {
            at: (45, 69),
            message: "cannot open mesh file 'pawn.3vn'",
            notes: &[],
        },
    ),
    (
        "room2.dat",
        Fails {
            at: (4, 14),
            message: "cannot open picture 'neat.bmp'",
            notes: &[],
        },
    ),
    (
        "stacked_cubes.dat",
        Fails {
            at: (177, 2),
            message: "unknown statement 'extrude'",
            notes: &[(226, 1, "expanded from 'use archWall' here")],
        },
    ),
    (
        "stacked_cubes2.dat",
        Fails {
            at: (207, 2),
            message: "unknown statement 'extrude'",
            notes: &[(261, 1, "expanded from 'use archWall' here")],
        },
    ),
    (
        "testscene2.dat",
        Fails {
            at: (9, 1),
            message: "'texture': missing none, image FILE, checker N r1 g1 b1 r2 g2 b2, \
                      fakesphere, or a number n (Hill) at end of file",
            notes: &[],
        },
    ),
    (
        "synthetic/booleans.sdl",
        Renders {
            shapes: 5,
            triangles: 3160,
        },
    ),
];

fn check(path: &Path, outcome: &Outcome) {
    let what = path.display();
    match (load_file(path), outcome) {
        (Ok(scene), Renders { shapes, triangles }) => {
            assert_eq!(scene.shapes.len(), *shapes, "{what}: shapes");
            assert_eq!(scene.triangle_count(), *triangles, "{what}: triangles");
            for s in &scene.shapes {
                s.mesh
                    .validate()
                    .unwrap_or_else(|e| panic!("{what}: {}: {e}", s.name));
            }
        }
        (Err(e), Fails { at, message, notes }) => {
            assert_eq!((e.line, e.column), *at, "{what}: {e}");
            assert!(e.message.starts_with(message), "{what}: {e}");
            assert!(e
                .file
                .ends_with(path.file_name().unwrap().to_str().unwrap()));
            let got: Vec<_> = e
                .notes
                .iter()
                .map(|n| (n.line, n.column, n.message.as_str()))
                .collect();
            assert_eq!(got, *notes, "{what}");
            assert!(
                !e.expected.is_empty() && !e.found.is_empty(),
                "{what}: {e:?}"
            );
        }
        (Ok(scene), Fails { .. }) => panic!(
            "{what}: read {} shapes, expected an error",
            scene.shapes.len()
        ),
        (Err(e), Renders { .. }) => panic!("{what}: {}", e.render()),
    }
}

fn scene_files(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    for sub in ["", "synthetic"] {
        for entry in std::fs::read_dir(dir.join(sub))
            .expect("the corpus is at tests/sdl-corpus (the repository's copy)")
        {
            let p = entry.unwrap().path();
            let ext = p.extension().and_then(|e| e.to_str()).unwrap_or("");
            if p.is_file() && (ext == "dat" || ext == "sdl") {
                let name = p.file_name().unwrap().to_str().unwrap();
                out.push(if sub.is_empty() {
                    name.to_string()
                } else {
                    format!("{sub}/{name}")
                });
            }
        }
    }
    out.sort();
    out
}

#[test]
fn every_corpus_scene_gives_what_glref_gives() {
    let dir = corpus();
    let mut listed: Vec<String> = TABLE.iter().map(|(f, _)| f.to_string()).collect();
    listed.sort();
    assert_eq!(
        scene_files(&dir),
        listed,
        "a corpus scene is missing from the table"
    );
    for (file, outcome) in TABLE {
        check(&dir.join(file), outcome);
    }
}

#[test]
fn corpus_details() {
    let dir = corpus();
    // jared: seven cubes, a light, Hill's settings
    let s = load_file(&dir.join("jared_myScene.dat")).unwrap();
    assert_eq!(s.name, "jared_myScene");
    assert!(s.shapes.iter().all(|s| s.name == "cube"));
    // the first cube is read inside "def cube1" (line 10), used at line 22
    assert_eq!(
        s.shapes[0].origin,
        format!("{}:10", dir.join("jared_myScene.dat").display())
    );
    assert_eq!(s.lights.len(), 1);
    assert_eq!(s.settings.background, tiler_scene::Vec3::splat(0.9));
    assert_eq!(s.shapes[0].material.front.shininess, 50.0);
    assert_eq!(
        s.shapes[0].material.front.diffuse,
        tiler_scene::Vec3::new(0.9, 0.1, 0.1)
    );
    assert_eq!(
        s.shapes[1].material.back.diffuse,
        tiler_scene::Vec3::new(0.1, 0.1, 0.9)
    );
    assert!(s.camera.set.is_none());
    // tokenizer edges: red sphere at x = +1, then blue cube at -1, teapot, sphere scaled 2
    let s = load_file(&dir.join("synthetic/tokenizer-edges.sdl")).unwrap();
    let names: Vec<_> = s.shapes.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["sphere", "cube", "teapot", "sphere"]);
    assert_eq!(s.shapes[0].material.front.diffuse, tiler_scene::Vec3::X);
    assert_eq!(s.shapes[0].world_from_object.w_axis.x, 1.0);
    assert_eq!(s.shapes[1].world_from_object.w_axis.x, -1.0);
    assert_eq!(s.shapes[3].world_from_object.x_axis.x, 2.0);
}

#[test]
fn rendered_messages_show_the_use_chain() {
    let e: SdlError = load_file(&corpus().join("stacked_cubes.dat")).unwrap_err();
    let text = e.render();
    let lines: Vec<&str> = text.lines().collect();
    assert!(
        lines[0].ends_with("stacked_cubes.dat:177:2: error: unknown statement 'extrude'"),
        "{text}"
    );
    assert!(lines[2].starts_with("177 | \textrude"), "{text}");
    assert_eq!(lines[3], "    | \t^^^^^^^", "{text}");
    assert!(lines[4].ends_with("stacked_cubes.dat:226:1: note: expanded from 'use archWall' here"));
}

#[test]
fn own_scenes_have_glrefs_triangle_counts() {
    for (file, shapes, triangles) in [
        ("generic.sdl", 23, 10138),
        ("meshes.sdl", 5, 385),
        ("meshes-flat.sdl", 2, 17),
        // corpus files with glref's substitutions (README "The corpus"); the
        // shape counts are those of SOURCES.md where it gives them
        ("book-fixed.dat", 19, 13728),
        ("stacked-cube.dat", 139, 5972),
        ("stacked2-cube.dat", 220, 15552),
        ("hlscene1-solids.dat", 25, 19972),
        ("room2-subst.dat", 37, 31458),
    ] {
        check(&scenes().join(file), &Renders { shapes, triangles });
    }
}
