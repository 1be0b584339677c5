//! Where a command's scene comes from — a file, standard input (`-`) or the
//! built-in teapot — and the statements the command line adds to it
//! (`--set STATEMENT`, `--camera "ex ey ez lx ly lz ux uy uz"`).
//!
//! Added statements go at the end of the scene, each on a line of its own,
//! as `compare` appends a scene-wide statement: the last `camera`,
//! `shading`, `background`… wins. An error inside one is reported against
//! the option that brought it (`--set:1:9: error: …`, with the option's text
//! and a caret), never against a line the user did not write, and is a
//! usage error (exit 2).
//!
//! A scene read from standard input resolves its relative file names (meshes,
//! pictures) from the working directory, and is named `<stdin>` in messages.

use std::io::Read;
use std::path::{Path, PathBuf};

use tiler_scene::Scene;
use tiler_sdl::SdlError;

/// The built-in scene `tiler render` draws when given no file.
pub const DEFAULT_SCENE: &str = include_str!("default_scene.sdl");
/// The name the built-in scene's picture takes by default (`teapot.png`).
pub const DEFAULT_SCENE_NAME: &str = "teapot";

/// The name of a scene read from standard input, in messages.
pub const STDIN_NAME: &str = "<stdin>";

/// A scene that could not be read, as the user sees it: rustc-style, with
/// the source line and caret. `usage` when the fault is in an option's text
/// (exit 2) rather than in a scene file (exit 1).
#[derive(Debug)]
pub struct SceneError {
    pub message: String,
    pub usage: bool,
}

impl std::fmt::Display for SceneError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for SceneError {}

/// One statement added by an option: `--set "shading flat"`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Extra {
    /// The option, as the user typed it: `--set`, `--camera`.
    pub option: &'static str,
    /// The statement.
    pub text: String,
}

/// Whether a scene argument means standard input.
pub fn is_stdin(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// `--set` text: one line of SDL (a statement and its arguments).
pub fn parse_statement(text: &str) -> Result<String, String> {
    if text.contains(['\n', '\r']) {
        return Err("a --set statement is one line".into());
    }
    if text.trim().is_empty() {
        return Err("expected a statement such as 'shading flat', found nothing".into());
    }
    Ok(text.trim().to_string())
}

/// `--camera "ex ey ez lx ly lz ux uy uz"`: nine numbers (commas allowed
/// between them), the `camera` statement's eye, look-at point and up.
pub fn parse_camera(text: &str) -> Result<String, String> {
    let words: Vec<&str> = text
        .split(|c: char| c.is_whitespace() || c == ',')
        .filter(|w| !w.is_empty())
        .collect();
    let numbers: Option<Vec<f64>> = words.iter().map(|w| w.parse::<f64>().ok()).collect();
    match numbers {
        Some(n) if n.len() == 9 && n.iter().all(|x| x.is_finite()) => {
            Ok(format!("camera {}", words.join(" ")))
        }
        _ => Err(format!(
            "expected nine numbers, the eye, the point looked at and up \
             (such as \"4 4 4 0 0 0 0 1 0\"), found '{}'",
            tiler_sdl::limits::shorten(text)
        )),
    }
}

/// A scene's text before it is read: its bytes, its name in messages and
/// the folder its file names resolve from.
pub struct Source {
    pub bytes: Vec<u8>,
    pub name: String,
    pub base: PathBuf,
}

/// The text of the scene file `path` (`-`: standard input), within the
/// run's budget of file bytes.
pub fn read_source(path: &Path) -> Result<Source, SceneError> {
    let limits = crate::session::limits();
    let fail = |name: &str, why: String| SceneError {
        message: SdlError::new(name, 0, 0, why)
            .render()
            .trim_end()
            .to_string(),
        usage: false,
    };
    if is_stdin(path) {
        let mut bytes = Vec::new();
        let read = std::io::stdin()
            .lock()
            .take(limits.file_bytes.saturating_add(1))
            .read_to_end(&mut bytes);
        let why = match read {
            Err(e) => Some(tiler_sdl::limits::describe_io_error(&e)),
            Ok(_) if bytes.len() as u64 > limits.file_bytes => Some(format!(
                "it gives more than the budget of {} bytes of files a scene reads",
                limits.file_bytes
            )),
            Ok(_) => None,
        };
        if let Some(why) = why {
            return Err(fail(STDIN_NAME, format!("cannot read the scene: {why}")));
        }
        return Ok(Source {
            bytes,
            name: STDIN_NAME.into(),
            base: PathBuf::new(),
        });
    }
    let name = path.display().to_string();
    let bytes = tiler_sdl::limits::read_bounded(path, limits.file_bytes, false)
        .map_err(|why| fail(&name, format!("cannot open scene file: {why}")))?;
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    Ok(Source { bytes, name, base })
}

/// Reads the scene at `path` (`-`: standard input; `None`: the text
/// `builtin.0`, named `builtin.1`) with `extras` appended, within the run's
/// budgets, leniently when `lenient` (`--lenient`); its warnings are
/// printed on standard error, each with its place (a warning in an added
/// statement named by its option).
pub fn read(
    path: Option<&Path>,
    builtin: (&str, &str),
    extras: &[Extra],
    lenient: bool,
) -> Result<Scene, SceneError> {
    let options = tiler_sdl::ReadOptions {
        limits: crate::session::limits(),
        lenient,
    };
    let source = match path {
        Some(p) if extras.is_empty() && !is_stdin(p) => {
            let read = tiler_sdl::read_file(p, &options).map_err(|e| SceneError {
                message: shown(&e),
                usage: false,
            })?;
            print_warnings(&read.warnings);
            return Ok(read.scene);
        }
        Some(p) => read_source(p)?,
        None => Source {
            bytes: builtin.0.as_bytes().to_vec(),
            name: builtin.1.to_string(),
            base: std::env::current_dir().unwrap_or_else(|_| PathBuf::from(".")),
        },
    };
    let (text, first_line) = with_extras(source.bytes, extras);
    let read =
        tiler_sdl::read_bytes(&text, &source.name, &source.base, &options).map_err(|mut err| {
            let usage = blame_extra(&mut err, &source.name, first_line, extras);
            SceneError {
                message: shown(&err),
                usage,
            }
        })?;
    let mut warnings = read.warnings;
    for w in &mut warnings {
        if let Some(extra) = extra_at(&w.file, w.line, &source.name, first_line, extras) {
            w.file = extra.option.to_string();
            w.line = 1;
        }
    }
    print_warnings(&warnings);
    Ok(read.scene)
}

/// What a scene error shows: the reader's text (source line, caret,
/// notes), and for a fault Hill's reader skips, the hint that
/// `--lenient` draws the rest.
pub fn shown(err: &SdlError) -> String {
    let mut text = err.render().trim_end().to_string();
    if err.skippable {
        text.push_str(LENIENT_HINT);
    }
    text
}

/// The last line of an error that `--lenient` would skip.
pub const LENIENT_HINT: &str =
    "\nhelp: with --lenient, tiler skips this (as Hill's reader does) and draws the rest";

/// Prints warnings on standard error, one a line (they are not success
/// output: `--quiet` keeps them).
pub fn print_warnings(warnings: &[tiler_sdl::Warning]) {
    for w in warnings {
        eprintln!("{w}");
    }
}

/// The scene's bytes with each extra statement on a line of its own after
/// them, and the line number of the first one.
pub fn with_extras(mut bytes: Vec<u8>, extras: &[Extra]) -> (Vec<u8>, u32) {
    let lines = bytes.iter().filter(|&&b| b == b'\n').count() as u32;
    for extra in extras {
        bytes.push(b'\n');
        bytes.extend_from_slice(extra.text.as_bytes());
    }
    if !extras.is_empty() {
        bytes.push(b'\n');
    }
    (bytes, lines + 2)
}

/// The added statement at `line` of `file`, when that is one of the lines
/// [`with_extras`] added after the scene `name`.
fn extra_at<'a>(
    file: &str,
    line: u32,
    name: &str,
    first_line: u32,
    extras: &'a [Extra],
) -> Option<&'a Extra> {
    if file != name || line < first_line || extras.is_empty() {
        return None;
    }
    let k = ((line - first_line) as usize).min(extras.len() - 1);
    Some(&extras[k])
}

/// When `err` (or one of its notes) lies in the added lines, names the
/// option instead: `--set:1:COL` with the option's text as the source line.
/// True when the error itself was in an option.
pub fn blame_extra(err: &mut SdlError, name: &str, first_line: u32, extras: &[Extra]) -> bool {
    let which = |file: &str, line: u32| extra_at(file, line, name, first_line, extras);
    for note in &mut err.notes {
        if let Some(extra) = which(&note.file, note.line) {
            note.file = extra.option.to_string();
            note.line = 1;
        }
    }
    match which(&err.file, err.line) {
        Some(extra) => {
            err.file = extra.option.to_string();
            err.line = 1;
            err.source_line = Some(extra.text.clone());
            if err.column as usize > extra.text.len() + 1 {
                err.column = extra.text.len() as u32 + 1;
            }
            true
        }
        None => false,
    }
}

/// Reads a scene file (`-`: standard input), or the built-in teapot for
/// `None`, with the statements `extras` adds; an error comes back as the
/// user sees it (rustc-style, with the source line and caret). Every
/// command reads its scene through this, leniently when `lenient`.
pub fn read_scene_with(
    path: Option<&Path>,
    extras: &[Extra],
    lenient: bool,
) -> Result<Scene, SceneError> {
    let read = read(path, (DEFAULT_SCENE, "<built-in teapot>"), extras, lenient);
    read.map(|mut scene| {
        if path.is_none() {
            scene.name = DEFAULT_SCENE_NAME.into();
        }
        scene
    })
}

/// [`read_scene_with`] without added statements.
pub fn read_scene(path: Option<&Path>, lenient: bool) -> Result<Scene, SceneError> {
    read_scene_with(path, &[], lenient)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cameras_and_statements() {
        assert_eq!(
            parse_camera("4 4 4  0 0 0  0 1 0").unwrap(),
            "camera 4 4 4 0 0 0 0 1 0"
        );
        assert_eq!(
            parse_camera("1,2,3,0,0,0,0,1,0").unwrap(),
            "camera 1 2 3 0 0 0 0 1 0"
        );
        for bad in [
            "",
            "1 2 3",
            "1 2 3 4 5 6 7 8 9 10",
            "a b c d e f g h i",
            "nan 0 0 0 0 0 0 1 0",
        ] {
            assert!(parse_camera(bad).is_err(), "{bad}");
        }
        assert_eq!(parse_statement(" shading flat ").unwrap(), "shading flat");
        assert!(parse_statement("a\nb").is_err());
        assert!(parse_statement("  ").is_err());
    }

    #[test]
    fn errors_in_extras_name_the_option() {
        let extras = [
            Extra {
                option: "--set",
                text: "shading flat".into(),
            },
            Extra {
                option: "--camera",
                text: "camera 1 2".into(),
            },
        ];
        let (text, first) = with_extras(b"sphere\ncube".to_vec(), &extras);
        assert_eq!(first, 3);
        assert_eq!(text, b"sphere\ncube\nshading flat\ncamera 1 2\n");
        let mut err = SdlError::new("s.sdl", 4, 8, "expected a number");
        assert!(blame_extra(&mut err, "s.sdl", first, &extras));
        assert_eq!((err.file.as_str(), err.line), ("--camera", 1));
        assert!(err.render().contains("1 | camera 1 2"), "{}", err.render());
        let mut err = SdlError::new("s.sdl", 2, 1, "bad");
        assert!(!blame_extra(&mut err, "s.sdl", first, &extras));
        assert_eq!(err.file, "s.sdl");
    }
}
