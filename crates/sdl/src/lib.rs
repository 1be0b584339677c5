//! Hill's Scene Description Language: text → `tiler_scene::Scene`.
//!
//! The only crate that reads files (scenes, meshes, pictures). Takes a scene
//! file or its text; gives a [`Scene`] or one [`SdlError`] that names file,
//! line and column, what was expected and what was found, and — for an
//! error inside a macro — every `use` that led there. Nothing panics on bad
//! input and nothing is printed.
//!
//! Pipeline: [`lex`] (bytes → tokens) → [`statements`] (the one table of
//! keywords) → `build` (executes statements: CT stack, current material
//! and texture, def/use, scene-wide state, lights, camera) with `obj`,
//! `mesh3vn`, `polymesh` and `picture` for the files it names. Meshes get
//! their computed normals only after the whole file is read, because
//! `shading` is scene-wide (last wins) and flat shading changes them.
//!
//! Read **leniently** ([`ReadOptions::lenient`]), the reader skips what
//! Hill's own reader skips — a mesh or picture file that cannot be opened
//! (the shape is drawn without it), a word that is no statement (skipped to
//! the next statement keyword), a statement cut off by the end of the file,
//! a boolean it cannot draw — and says so in one [`Warning`] each, with the
//! place; Hill's ray-tracer fields are then mentioned once. Read strictly,
//! each of those is the error, marked [`SdlError::skippable`]. In both
//! modes a scene without a light source gets a warning: it is black but
//! for emission and the global ambient.

mod build;
pub mod lex;
pub mod limits;
mod mesh3vn;
mod obj;
mod picture;
mod polymesh;
pub mod statements;

use std::path::Path;

use tiler_scene::Scene;

pub use limits::Limits;

/// A secondary location of an error: a `use` that expanded the macro the
/// error is in, or the first definition of a redefined name.
#[derive(Debug, Clone, PartialEq)]
pub struct Note {
    pub file: String,
    pub line: u32,
    pub column: u32,
    pub message: String,
}

/// An error in a scene, with where it happened.
#[derive(Debug, Clone, PartialEq)]
pub struct SdlError {
    pub file: String,
    /// 1-based; 0 when the error has no place in the file (cannot read it).
    pub line: u32,
    pub column: u32,
    /// The whole sentence, with what was expected and found in it.
    pub message: String,
    /// What the reader wanted there (empty when not applicable).
    pub expected: String,
    /// What it found (a token's text, "end of file", …; empty when not applicable).
    pub found: String,
    /// The text of the line the error is on (for [`SdlError::render`]).
    pub source_line: Option<String>,
    /// The width of the offending token, for the caret.
    pub width: u32,
    /// Innermost `use` first, then outward; or the first definition of a name.
    pub notes: Vec<Note>,
    /// Whether a lenient read skips this fault (with a [`Warning`]) and
    /// draws the rest, as Hill's reader does.
    pub skippable: bool,
}

/// Something a read has to say about the scene without failing: what a
/// lenient read skipped, with its place, or a scene without light.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Warning {
    pub file: String,
    /// 1-based; 0 when the warning is about the whole file.
    pub line: u32,
    pub column: u32,
    pub message: String,
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.line == 0 {
            write!(f, "{}: warning: {}", self.file, self.message)
        } else {
            write!(
                f,
                "{}:{}:{}: warning: {}",
                self.file, self.line, self.column, self.message
            )
        }
    }
}

/// How a scene is read: within which budgets, and whether leniently.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ReadOptions {
    pub limits: Limits,
    /// Skip what Hill's reader skips, with a warning each, instead of
    /// failing (the crate's doc says what).
    pub lenient: bool,
}

/// A scene read, and its warnings in file order.
#[derive(Clone, Debug, PartialEq)]
pub struct Loaded {
    pub scene: Scene,
    pub warnings: Vec<Warning>,
}

impl SdlError {
    /// An error with only a message (expected/found empty, no notes).
    /// A word of the message longer than [`limits::QUOTE_CHARS`] is cut.
    pub fn new(file: &str, line: u32, column: u32, message: impl Into<String>) -> SdlError {
        let message: String = message.into();
        SdlError {
            file: file.into(),
            line,
            column,
            message: limits::shorten(&message).into_owned(),
            expected: String::new(),
            found: String::new(),
            source_line: None,
            width: 1,
            notes: Vec::new(),
            skippable: false,
        }
    }

    /// rustc-style text: `file:line:col: error: message`, the source line,
    /// a caret under the column, then one `note:` line per note.
    pub fn render(&self) -> String {
        let mut out = format!("{self}\n");
        if let Some(src) = &self.source_line {
            let number = self.line.to_string();
            let pad = " ".repeat(number.len());
            // A long line is shown as a window around the column.
            let col = (self.column.saturating_sub(1) as usize).min(src.len());
            let (shown, before_at) = window(src, col);
            out.push_str(&format!("{pad} |\n{number} | {shown}\n{pad} | "));
            // keep tabs so that the caret lines up under the same tab stops
            let before: String = shown[..before_at]
                .chars()
                .map(|c| if c == '\t' { '\t' } else { ' ' })
                .collect();
            out.push_str(&before);
            let width = (self.width.max(1) as usize).min(limits::QUOTE_CHARS);
            out.push_str(&"^".repeat(width));
            out.push('\n');
        }
        for n in &self.notes {
            out.push_str(&format!(
                "{}:{}:{}: note: {}\n",
                n.file, n.line, n.column, n.message
            ));
        }
        out
    }
}

/// The part of `line` to show for a caret at byte `col`: the whole line
/// when it is short, else about [`limits::QUOTE_CHARS`] bytes either side
/// with `…` where it was cut; and the byte offset of the column in it.
fn window(line: &str, col: usize) -> (String, usize) {
    let reach = limits::QUOTE_CHARS;
    if line.len() <= 2 * reach {
        let at = floor_boundary(line, col);
        return (line.to_string(), at);
    }
    let start = floor_boundary(line, col.saturating_sub(reach / 2));
    let end = floor_boundary(line, (col + reach).min(line.len()));
    let mut shown = String::new();
    if start > 0 {
        shown.push('…');
    }
    let at = shown.len() + floor_boundary(line, col) - start;
    shown.push_str(&line[start..end]);
    if end < line.len() {
        shown.push('…');
    }
    (shown, at)
}

/// The largest char boundary of `s` at or before `i`.
fn floor_boundary(s: &str, mut i: usize) -> usize {
    i = i.min(s.len());
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

impl std::fmt::Display for SdlError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.line == 0 {
            write!(f, "{}: error: {}", self.file, self.message)
        } else {
            write!(
                f,
                "{}:{}:{}: error: {}",
                self.file, self.line, self.column, self.message
            )
        }
    }
}

impl std::error::Error for SdlError {}

/// Reads a scene file (and the meshes and pictures it names) within the
/// default [`Limits`]. Names in messages are `path` as given; files are
/// resolved against its folder, then the working directory.
#[allow(clippy::result_large_err)] // the public API: one error per read
pub fn load_file(path: &Path) -> Result<Scene, SdlError> {
    load_file_with(path, &Limits::default())
}

/// As [`load_file`], within `limits`. The scene file may be a pipe or a
/// device (read up to the budget of file bytes), not a directory.
#[allow(clippy::result_large_err)]
pub fn load_file_with(path: &Path, limits: &Limits) -> Result<Scene, SdlError> {
    let options = ReadOptions {
        limits: *limits,
        lenient: false,
    };
    read_file(path, &options).map(|read| read.scene)
}

/// Reads a scene file as [`load_file`] does, with `options`, and gives
/// its warnings too.
#[allow(clippy::result_large_err)]
pub fn read_file(path: &Path, options: &ReadOptions) -> Result<Loaded, SdlError> {
    let name = path.display().to_string();
    let limits = &options.limits;
    let bytes = limits::read_bounded(path, limits.file_bytes, false).map_err(|why| {
        let mut err = SdlError::new(&name, 0, 0, format!("cannot open scene file: {why}"));
        err.expected = "a readable scene file".into();
        err.found = why;
        err
    })?;
    let base = path.parent().unwrap_or(Path::new(""));
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    build::read_scene(&bytes, &name, &stem, base, options).map_err(|e| *e)
}

/// Reads the contents of a mesh file as `mesh FILE` does — OBJ when `obj`,
/// else Hill's `.3vn` — and gives its triangle count or the error (for
/// fuzzing and tools; a scene reads its meshes itself).
pub fn read_mesh_text(text: &str, obj: bool) -> Result<u64, String> {
    let poly = if obj {
        obj::parse_obj(text)?
    } else {
        mesh3vn::parse_3vn(text)?
    };
    let triangles = poly.triangle_count();
    let mesh = poly.to_mesh(false);
    debug_assert_eq!(mesh.triangles.len() as u64, triangles);
    Ok(triangles)
}

/// Decodes a picture file's bytes as `texture image FILE` does, within
/// `max_texels` (for fuzzing and tools).
pub fn decode_picture(bytes: &[u8], max_texels: u64) -> Result<tiler_scene::Image, String> {
    picture::decode_picture(bytes, "picture", max_texels)
}

/// Reads a scene from text; `name` is used in messages, files are resolved
/// against `base_dir`, then the working directory.
#[allow(clippy::result_large_err)]
pub fn parse_str(source: &str, name: &str, base_dir: &Path) -> Result<Scene, SdlError> {
    parse_bytes(source.as_bytes(), name, base_dir)
}

/// As [`parse_str`], for text that need not be UTF-8.
#[allow(clippy::result_large_err)]
pub fn parse_bytes(source: &[u8], name: &str, base_dir: &Path) -> Result<Scene, SdlError> {
    parse_bytes_with(source, name, base_dir, &Limits::default())
}

/// As [`parse_bytes`], within `limits`.
#[allow(clippy::result_large_err)]
pub fn parse_bytes_with(
    source: &[u8],
    name: &str,
    base_dir: &Path,
    limits: &Limits,
) -> Result<Scene, SdlError> {
    let options = ReadOptions {
        limits: *limits,
        lenient: false,
    };
    read_bytes(source, name, base_dir, &options).map(|read| read.scene)
}

/// Reads a scene from bytes as [`parse_bytes`] does, with `options`, and
/// gives its warnings too.
#[allow(clippy::result_large_err)]
pub fn read_bytes(
    source: &[u8],
    name: &str,
    base_dir: &Path,
    options: &ReadOptions,
) -> Result<Loaded, SdlError> {
    let stem = Path::new(name)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| name.to_string());
    build::read_scene(source, name, &stem, base_dir, options).map_err(|e| *e)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn render_shows_line_caret_and_notes() {
        let mut e = SdlError::new("a.sdl", 3, 5, "unknown statement 'cub'");
        e.source_line = Some("\tab cub x".into());
        e.width = 3;
        e.notes.push(Note {
            file: "a.sdl".into(),
            line: 9,
            column: 1,
            message: "expanded from 'use m' here".into(),
        });
        assert_eq!(
            e.render(),
            "a.sdl:3:5: error: unknown statement 'cub'\n  |\n3 | \tab cub x\n  | \t   ^^^\n\
             a.sdl:9:1: note: expanded from 'use m' here\n"
        );
    }
}
