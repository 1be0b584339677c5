//! Every file of the SDL corpus (`tests/sdl-corpus/`, a copy of the team's
//! shared `../shared/sdl-corpus` kept in the repository so that a clone
//! tests alone: real scene files from Hill's book and students, plus
//! synthetic edge cases, with their sources in its SOURCES.md) either
//! renders at 160x120 or fails with the error glref's README lists for it
//! ("The corpus"): the same place (line:column) and the same message.
//! A file added to the corpus without an entry here fails the test.

use crate::common;

use std::path::{Path, PathBuf};

use tiler_render::RenderOptions;

enum Expect {
    Renders,
    /// line, column, pieces the message must contain, whether notes (the
    /// `use` chain) must be given.
    Fails(u32, u32, &'static [&'static str], bool),
}

fn expectation(name: &str) -> Option<Expect> {
    use Expect::*;
    Some(match name {
        "jared_myScene.dat" => Renders,
        "synthetic/tokenizer-edges.sdl" => Renders,
        "bookScene.dat" => Fails(
            7,
            1,
            &[
                "unknown statement 'exponent'",
                "did you mean 'specularExponent'",
            ],
            false,
        ),
        "hlscene1.dat" => Fails(45, 69, &["cannot open mesh file 'pawn.3vn'"], false),
        "room2.dat" => Fails(4, 14, &["cannot open picture 'neat.bmp'"], false),
        "stacked_cubes.dat" | "stacked_cubes2.dat" => {
            Fails(0, 0, &["unknown statement 'extrude'"], true)
        }
        "testscene2.dat" => Fails(9, 1, &["'texture': missing", "at end of file"], false),
        // Drawn as the exact booleans (glref's README lists it as refused:
        // glref has no CSG).
        "synthetic/booleans.sdl" => Renders,
        _ => return None,
    })
}

fn corpus_dir() -> PathBuf {
    common::tests_dir().join("sdl-corpus")
}

/// Where `../shared/sdl-corpus` is beside the repository, the copy in
/// `tests/sdl-corpus/` holds the same files, byte for byte.
#[test]
fn the_copy_is_the_shared_corpus() {
    let shared = common::shared_dir().join("sdl-corpus");
    if !shared.is_dir() {
        eprintln!("no {}: the copy is not compared", shared.display());
        return;
    }
    fn walk(dir: &Path, base: &Path, out: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap().flatten() {
            let path = entry.path();
            if path.is_dir() {
                walk(&path, base, out);
            } else {
                out.push(path.strip_prefix(base).unwrap().to_path_buf());
            }
        }
    }
    let (mut theirs, mut ours) = (Vec::new(), Vec::new());
    walk(&shared, &shared, &mut theirs);
    walk(&corpus_dir(), &corpus_dir(), &mut ours);
    ours.retain(|p| p != Path::new("README.md"));
    theirs.sort();
    ours.sort();
    assert_eq!(
        ours,
        theirs,
        "tests/sdl-corpus/ lists other files than {}",
        shared.display()
    );
    for name in &ours {
        assert!(
            std::fs::read(corpus_dir().join(name)).unwrap()
                == std::fs::read(shared.join(name)).unwrap(),
            "tests/sdl-corpus/{} differs from the shared corpus: copy it again",
            name.display()
        );
    }
}

/// The scene files of the corpus: `*.dat` and `*.sdl` at its top and in
/// `synthetic/` (`meshes/` holds meshes, not scenes).
fn corpus_files() -> Vec<String> {
    let dir = corpus_dir();
    let mut files = Vec::new();
    for sub in ["", "synthetic"] {
        let folder = dir.join(sub);
        let entries = std::fs::read_dir(&folder)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", folder.display()));
        for entry in entries.flatten() {
            let path = entry.path();
            let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
            if path.is_file() && (ext == "dat" || ext == "sdl") {
                let name = path.file_name().unwrap().to_string_lossy().into_owned();
                files.push(if sub.is_empty() {
                    name
                } else {
                    format!("{sub}/{name}")
                });
            }
        }
    }
    files.sort();
    files
}

fn render_file(path: &Path) -> Result<(), String> {
    let scene = tiler_sdl::load_file(path).map_err(|e| format!("SDL: {}", e.render()))?;
    let picture = tiler_render::render(
        &scene,
        RenderOptions {
            width: 160,
            height: 120,
            threads: 2,
        },
    )
    .map_err(|e| format!("render: {e}"))?;
    assert_eq!(picture.rgb.len(), 160 * 120 * 3);
    Ok(())
}

fn check_error(
    name: &str,
    err: &tiler_sdl::SdlError,
    line: u32,
    col: u32,
    pieces: &[&str],
) -> Result<(), String> {
    let text = err.render();
    if line != 0 && (err.line, err.column) != (line, col) {
        return Err(format!(
            "{name}: error at {}:{}, expected {line}:{col}:\n{text}",
            err.line, err.column
        ));
    }
    if err.line == 0 {
        return Err(format!("{name}: the error has no line:\n{text}"));
    }
    for piece in pieces {
        if !err.message.contains(piece) {
            return Err(format!("{name}: the message lacks \"{piece}\":\n{text}"));
        }
    }
    if !err.file.ends_with(name.rsplit('/').next().unwrap_or(name)) {
        return Err(format!("{name}: the error names file '{}'", err.file));
    }
    Ok(())
}

#[test]
fn corpus_renders_or_fails_as_expected() {
    let files = corpus_files();
    assert!(
        files.len() >= 9,
        "only {} corpus files found in {}",
        files.len(),
        corpus_dir().display()
    );
    let mut failures = Vec::new();
    for name in &files {
        let path = corpus_dir().join(name);
        let Some(expect) = expectation(name) else {
            failures.push(format!(
                "{name}: not in this test's table: add what it should give"
            ));
            continue;
        };
        let outcome = match expect {
            Expect::Renders => {
                render_file(&path).map_err(|e| format!("{name}: should render: {e}"))
            }
            Expect::Fails(line, col, pieces, notes) => match tiler_sdl::load_file(&path) {
                Ok(_) => Err(format!("{name}: read without error, expected one")),
                Err(err) => check_error(name, &err, line, col, pieces).and_then(|()| {
                    if !err.skippable {
                        Err(format!(
                            "{name}: Hill's reader skips this, so --lenient should:\n{}",
                            err.render()
                        ))
                    } else if notes && err.notes.is_empty() {
                        Err(format!(
                            "{name}: the error lacks the 'use' chain:\n{}",
                            err.render()
                        ))
                    } else {
                        Ok(())
                    }
                }),
            },
        };
        if let Err(msg) = outcome {
            failures.push(msg);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

/// A warning expected: line, column, a piece of its message.
type Expected = (u32, u32, &'static str);

/// What a lenient read of each corpus file must say: one warning for each
/// thing skipped, as `(line, column, piece of the message)` (line 0: about
/// the whole file), in file order; with `true`, the warnings may also be
/// none.
fn lenient_warnings(name: &str) -> Option<(&'static [Expected], bool)> {
    const MESH: &str = "cannot open mesh file";
    Some(match name {
        "bookScene.dat" => (&[(7, 1, "unknown statement 'exponent'")], false),
        "hlscene1.dat" => (
            &[
                (
                    7,
                    1,
                    "'maxRecursionDepth' is one of Hill's ray-tracer fields",
                ),
                (45, 69, MESH),
                (46, 40, MESH),
                (47, 37, MESH),
                (49, 37, MESH),
                (50, 36, MESH),
            ],
            false,
        ),
        "jared_myScene.dat" => (&[], false),
        "room2.dat" => (
            &[
                (4, 14, "cannot open picture 'neat.bmp'"),
                (5, 14, "cannot open picture 'cool.bmp'"),
                (172, 3, "unknown statement 'taperedTube'"),
                (176, 2, "unknown statement 'taperedTube'"),
                (242, 3, "unknown statement 'taperedTube'"),
            ],
            false,
        ),
        "stacked_cubes.dat" => (&[(177, 2, "unknown statement 'extrude'")], false),
        "stacked_cubes2.dat" => (&[(207, 2, "unknown statement 'extrude'")], false),
        "testscene2.dat" => (&[(9, 1, "'texture': missing")], false),
        "synthetic/booleans.sdl" => (&[], false),
        "synthetic/tokenizer-edges.sdl" => (&[(0, 0, "no light source")], false),
        _ => return None,
    })
}

/// Every corpus file draws when read leniently, as Hill's reader draws
/// them all, and each thing skipped is named in a warning at its place.
#[test]
fn every_corpus_file_draws_leniently() {
    let options = tiler_sdl::ReadOptions {
        lenient: true,
        ..Default::default()
    };
    let mut failures = Vec::new();
    for name in corpus_files() {
        let Some((expected, may_be_none)) = lenient_warnings(&name) else {
            failures.push(format!("{name}: not in lenient_warnings: add its warnings"));
            continue;
        };
        let read = match tiler_sdl::read_file(&corpus_dir().join(&name), &options) {
            Ok(read) => read,
            Err(e) => {
                failures.push(format!("{name}: {}", e.render()));
                continue;
            }
        };
        let got: Vec<(u32, u32, &str)> = read
            .warnings
            .iter()
            .map(|w| (w.line, w.column, w.message.as_str()))
            .collect();
        let matches = got.len() == expected.len()
            && got
                .iter()
                .zip(expected)
                .all(|(g, e)| (g.0, g.1) == (e.0, e.1) && g.2.contains(e.2));
        if !(matches || may_be_none && got.is_empty()) {
            failures.push(format!("{name}: warnings {got:#?}, expected {expected:#?}"));
        }
        let file = name.rsplit('/').next().unwrap();
        if let Some(w) = read.warnings.iter().find(|w| !w.file.ends_with(file)) {
            failures.push(format!("{name}: a warning names {}", w.file));
        }
        let picture = tiler_render::render(
            &read.scene,
            RenderOptions {
                width: 160,
                height: 120,
                threads: 2,
            },
        )
        .expect("render");
        assert_eq!(picture.rgb.len(), 160 * 120 * 3);
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

/// The stacked-cubes files fail inside a macro: the error's place is the
/// `extrude` in the `def`, and the note is the `use` that expanded it.
#[test]
fn error_inside_a_macro_names_the_use() {
    let err = tiler_sdl::load_file(&corpus_dir().join("stacked_cubes.dat")).unwrap_err();
    assert_eq!((err.line, err.column), (177, 2), "{}", err.render());
    assert!(
        err.notes
            .iter()
            .any(|n| n.line == 226 && n.message.contains("use archWall")),
        "{}",
        err.render()
    );
    let text = err.render();
    assert!(
        text.contains("extrude hlArch2.dat") && text.contains('^'),
        "{text}"
    );
}

/// Hill's `.3vn` meshes of the corpus (`meshes/`) read and render as `mesh FILE`.
#[test]
fn corpus_meshes_render() {
    let dir = corpus_dir().join("meshes");
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).expect("meshes folder").flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if !name.ends_with(".3vn") {
            continue;
        }
        count += 1;
        let src = format!("light 10 10 10 1 1 1\nmesh {name}\n");
        let scene = tiler_sdl::parse_str(&src, &format!("<{name}>"), &dir)
            .unwrap_or_else(|e| panic!("{}", e.render()));
        assert!(scene.triangle_count() > 0, "{name} gave no triangles");
        tiler_render::render(
            &scene,
            RenderOptions {
                width: 160,
                height: 120,
                threads: 2,
            },
        )
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    }
    assert!(count >= 3, "only {count} .3vn files in {}", dir.display());
}
