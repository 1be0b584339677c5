//! `tiler compare SCENE --vary STATEMENT=V1,V2,… [--vary …] -o grid.png`:
//! the scene rendered once per value (per pair of values for two `--vary`s:
//! the first varies down the rows, the second across the columns), laid out
//! in a grid, each cell captioned with what it varies (`shading=flat`).
//!
//! How a value gets into the scene, by what STATEMENT names:
//! - a **scene-wide** statement (`shading`, `background`, `drawMode`, the
//!   camera's, the shadows'…: the last one wins) is appended on a line of
//!   its own: `\nshading flat\n`;
//! - `STATEMENT.ARG` (an argument's name from the statement's usage, or
//!   its 1-based number) replaces that argument of every such statement in
//!   the file: `spot.cutoff=15,30,45` — this is how a statement that
//!   belongs to one light or shape (a spot's cutoff) is varied;
//! - a **macro** the scene defines (`def shape { sphere }`, then
//!   `use shape`) has its body replaced;
//! - any other statement is **current state** (`tessellation`,
//!   `textureFilter`, `perspectiveCorrect`…): it is put in front of the
//!   first line (same line, so error messages keep their line numbers). A
//!   scene that sets that statement itself would override it, so that is
//!   an error.
//!
//! In values, `x` between numbers stands for a space (`tessellation=8x4`
//! is `tessellation 8 4`). Cells are rendered by the same `Renderer` as
//! `tiler render`, so each equals a separate render of the edited scene.
//!
//! The grid is `cols·w` wide and `rows·(h + caption)` high: each cell's
//! picture with a white caption band under it, the text in black with
//! the built-in 5×7 font (`font`), at scale 2 when the cell is at least
//! 320 pixels wide, else 1. A caption wider than its cell is wrapped at
//! its spaces (within a word where one word is too wide), on up to
//! [`MAX_CAPTION_LINES`] lines, the last one ending in `...` when even
//! they are too few; the band is as high as the most lines of any caption
//! (one line: the band of a caption that fits).
//!
//! Errors name what the user wrote: a `--vary` whose statement is neither a
//! statement nor a macro of the scene is refused before any work, and a
//! value the scene reader rejects is reported as `--vary STATEMENT=VALUE:
//! why` (both usage errors, exit 2), not at a line of the edited text.

use std::path::PathBuf;

use anyhow::{anyhow, Context, Result};
use clap::Args;
use tiler_render::{Picture, Renderer, Threads};

use crate::args::{parse_size, ReadArgs, Size, ThreadArgs};
use crate::font;
use crate::output;

#[derive(Debug, Args)]
pub struct CompareArgs {
    /// The scene file (.sdl or .dat), - for standard input.
    pub scene: PathBuf,
    /// STATEMENT=V1,V2,…: one cell per value (two --vary: rows × columns).
    #[arg(
        long = "vary",
        value_name = "STATEMENT=V1,V2,…",
        required = true,
        value_parser = parse_vary
    )]
    pub vary: Vec<Vary>,
    /// The grid picture to write (.png or .ppm, a device, - for standard
    /// output).
    #[arg(short, long, value_name = "OUT", default_value = "compare.png")]
    pub output: PathBuf,
    /// The format where OUT has no extension (-, a device): png or ppm.
    #[arg(long, value_name = "png|ppm", value_parser = crate::args::parse_format)]
    pub format: Option<output::Format>,
    /// Size of each cell's picture, WIDTHxHEIGHT.
    #[arg(long, value_name = "WxH", default_value = "320x240", value_parser = parse_size)]
    pub size: Size,
    #[command(flatten)]
    pub threads: ThreadArgs,
    #[command(flatten)]
    pub read: ReadArgs,
}

/// One `--vary`: a statement (or macro) name and its values as written.
#[derive(Clone, Debug, PartialEq)]
pub struct Vary {
    pub statement: String,
    pub values: Vec<String>,
}

/// Most cells in one grid.
const MAX_CELLS: usize = 64;

/// Most lines of one caption.
pub const MAX_CAPTION_LINES: usize = 3;

/// The most bytes of one grid picture (RGB): 1 GiB, e.g. 64 cells of
/// 2048x2048. Checked before the first cell is rendered.
pub const MAX_GRID_BYTES: u64 = 1 << 30;

pub fn parse_vary(text: &str) -> Result<Vary, String> {
    let (name, values) = text.split_once('=').ok_or_else(|| {
        format!("expected STATEMENT=V1,V2,… such as shading=flat,phong, found '{text}'")
    })?;
    let name = name.trim();
    if name.is_empty()
        || !name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '.')
    {
        return Err(format!("'{name}' is not a statement or macro name"));
    }
    let values: Vec<String> = values.split(',').map(|v| v.trim().to_string()).collect();
    if values.iter().any(|v| v.is_empty()) {
        return Err(format!("--vary {name}: an empty value in '{text}'"));
    }
    for v in &values {
        check_value(name, v)?;
    }
    Ok(Vary {
        statement: name.to_string(),
        values,
    })
}

/// A value must be arguments (and, after them, whole statements), never
/// SDL structure: no `{`, `}` (it would open or close a definition
/// around the rest of the scene) nor `!` (it would comment the rest of its
/// line out). For a statement of fixed arguments, the words of the value
/// up to its argument count must be no keywords, and a word after them
/// must start a statement (`shadows=buffer shadowSoftness 2`); a
/// `STATEMENT.ARG` takes exactly one word.
pub fn check_value(name: &str, value: &str) -> Result<(), String> {
    if let Some(c) = value.chars().find(|c| matches!(c, '{' | '}' | '!')) {
        return Err(format!(
            "--vary {name}: the value '{value}' holds '{c}': a value is a statement's \
             arguments, not SDL structure"
        ));
    }
    let text = value_text(value);
    let words: Vec<&str> = text.split_whitespace().collect();
    let is_keyword = |w: &str| tiler_sdl::statements::lookup(w).is_some();
    if let Some((keyword, _)) = name.split_once('.') {
        if words.len() != 1 || is_keyword(words[0]) {
            return Err(format!(
                "--vary {name}: the value '{value}' must be one argument of '{keyword}'"
            ));
        }
        return Ok(());
    }
    let Some(st) = tiler_sdl::statements::lookup(name) else {
        return Ok(()); // a macro: its body may be any statements
    };
    let Some(args) = st.args else {
        return Ok(()); // arguments of their own form (texture, parameters)
    };
    let n = args.len();
    let bad = || {
        format!(
            "--vary {name}: the value '{value}' must be the {n} argument(s) of '{name} {}'",
            st.usage
        )
    };
    if words.len() < n || words[..n].iter().any(|w| is_keyword(w)) {
        return Err(bad());
    }
    if words.len() > n && !is_keyword(words[n]) {
        return Err(bad());
    }
    Ok(())
}

/// A value as SDL text: `8x4` → `8 4` (an `x` between numbers).
pub fn value_text(value: &str) -> String {
    let numeric = |s: &str| !s.is_empty() && s.parse::<f64>().is_ok();
    if value.contains('x') && value.split('x').all(numeric) {
        value.replace('x', " ")
    } else {
        value.to_string()
    }
}

/// The byte ranges of the words of SDL text, as the scene reader splits
/// them (`tiler_sdl::lex`: comments left out, `{` and `}` words of their
/// own).
fn words(src: &str) -> Vec<std::ops::Range<usize>> {
    tiler_sdl::lex::tokenize(src.as_bytes())
        .into_iter()
        .map(|t| t.span)
        .collect()
}

/// Whether the last occurrence of `statement` wins wherever it stands
/// (scene-format.md; the statement table's `last_wins`).
fn scene_wide(statement: &str) -> bool {
    tiler_sdl::statements::lookup(statement).is_some_and(|s| s.last_wins())
}

/// The scene text with one statement (or macro, or statement argument)
/// set to `value`.
pub fn edit_scene(src: &str, statement: &str, value: &str) -> Result<String> {
    let value = value_text(value);
    let w = words(src);
    let word = |k: usize| &src[w[k].clone()];
    // STATEMENT.ARG: that argument of every such statement.
    if let Some((keyword, arg)) = statement.split_once('.') {
        let st = tiler_sdl::statements::lookup(keyword).ok_or_else(|| {
            output::UsageError(format!(
                "--vary {statement}: '{keyword}' is not a statement"
            ))
        })?;
        let names: Vec<&str> = st.usage.split_whitespace().collect();
        let index = match arg.parse::<usize>() {
            Ok(n) if (1..=names.len()).contains(&n) => n,
            _ => {
                1 + names.iter().position(|n| *n == arg).ok_or_else(|| {
                    output::UsageError(format!(
                        "--vary {statement}: '{keyword} {}' has no argument '{arg}'",
                        st.usage
                    ))
                })?
            }
        };
        let mut out = String::new();
        let mut last = 0;
        let mut found = false;
        for k in (0..w.len()).filter(|&k| word(k) == keyword) {
            if let Some(std::ops::Range {
                start: from,
                end: to,
            }) = w.get(k + index).cloned()
            {
                if from >= last {
                    out.push_str(&src[last..from]);
                    out.push_str(&value);
                    last = to;
                    found = true;
                }
            }
        }
        if !found {
            return output::usage(format!(
                "--vary {statement}: the scene has no '{keyword}' statement"
            ));
        }
        out.push_str(&src[last..]);
        return Ok(out);
    }
    // A macro the scene defines: replace its body.
    for k in 0..w.len().saturating_sub(2) {
        if word(k) == "def" && word(k + 1) == statement && word(k + 2) == "{" {
            let close = (k + 3..w.len())
                .find(|&j| word(j) == "}")
                .ok_or_else(|| anyhow!("the macro '{statement}' has no closing '}}'"))?;
            let (from, to) = (w[k + 2].end, w[close].start);
            return Ok(format!("{} {value} {}", &src[..from], &src[to..]));
        }
    }
    if scene_wide(statement) {
        return Ok(format!("{src}\n{statement} {value}\n"));
    }
    if (0..w.len()).any(|k| word(k) == statement) {
        return output::usage(format!(
            "the scene sets '{statement}' itself: a current-state statement is varied by \
             putting it first, and the scene's own would override it (define a macro and vary \
             that instead)"
        ));
    }
    Ok(format!("{statement} {value} {src}"))
}

/// One cell of the grid: its caption and the scene text it renders.
pub struct Cell {
    pub caption: String,
    pub text: String,
}

/// The cells, row by row: the first `--vary` down, the second across.
pub fn cells(src: &str, vary: &[Vary]) -> Result<(usize, usize, Vec<Cell>)> {
    let (rows, cols): (&Vary, Option<&Vary>) = match vary {
        [a] => (a, None),
        [a, b] => (a, Some(b)),
        _ => return output::usage("give one or two --vary options (rows, then columns)"),
    };
    let mut out = Vec::new();
    let ncols = cols.map_or(1, |c| c.values.len());
    for r in &rows.values {
        let text = edit_scene(src, &rows.statement, r)?;
        let caption = format!("{}={r}", rows.statement);
        match cols {
            None => out.push(Cell { caption, text }),
            Some(c) => {
                for v in &c.values {
                    out.push(Cell {
                        caption: format!("{caption} {}={v}", c.statement),
                        text: edit_scene(&text, &c.statement, v)?,
                    });
                }
            }
        }
    }
    let (nrows, ncols) = if cols.is_none() {
        (1, out.len())
    } else {
        (rows.values.len(), ncols)
    };
    if out.len() > MAX_CELLS {
        return output::usage(format!("{} cells: at most {MAX_CELLS}", out.len()));
    }
    Ok((nrows, ncols, out))
}

/// The caption band's height for a cell width.
pub fn caption_scale(width: u32) -> u32 {
    if width >= 320 {
        2
    } else {
        1
    }
}

/// The caption band's height for a cell width and a number of lines.
pub fn caption_height(width: u32, lines: usize) -> u32 {
    let s = caption_scale(width);
    let lines = lines.clamp(1, MAX_CAPTION_LINES) as u32;
    font::GLYPH_H * s * lines + LINE_GAP * s * (lines - 1) + 6 * s
}

/// Font pixels between two lines of a caption.
const LINE_GAP: u32 = 3;

/// The characters of a caption line in a cell `width` pixels wide.
fn caption_room(width: u32) -> usize {
    let scale = caption_scale(width);
    ((width.saturating_sub(2 * scale) / (font::ADVANCE * scale)) as usize).max(1)
}

/// `caption` in lines of at most `room` characters: broken at spaces, a
/// word longer than a line split, at most [`MAX_CAPTION_LINES`] lines (the
/// last then ends in `...`).
pub fn wrap_caption(caption: &str, room: usize) -> Vec<String> {
    let room = room.max(1);
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for word in caption.split(' ').filter(|w| !w.is_empty()) {
        let mut word: Vec<char> = word.chars().collect();
        let used = line.chars().count();
        if used > 0 && used + 1 + word.len() <= room {
            line.push(' ');
            line.extend(&word);
            continue;
        }
        if used > 0 {
            lines.push(std::mem::take(&mut line));
        }
        while word.len() > room {
            lines.push(word.drain(..room).collect());
        }
        line = word.into_iter().collect();
    }
    if !line.is_empty() || lines.is_empty() {
        lines.push(line);
    }
    if lines.len() > MAX_CAPTION_LINES {
        lines.truncate(MAX_CAPTION_LINES);
        let last = &mut lines[MAX_CAPTION_LINES - 1];
        let keep = room.saturating_sub(3);
        *last = last.chars().take(keep).collect::<String>() + &"..."[..3.min(room)];
    }
    lines
}

/// The most lines any of `captions` takes in cells `width` pixels wide.
pub fn caption_lines<'a>(captions: impl IntoIterator<Item = &'a str>, width: u32) -> usize {
    let room = caption_room(width);
    captions
        .into_iter()
        .map(|c| wrap_caption(c, room).len())
        .max()
        .unwrap_or(1)
}

/// The grid's size in pixels for `cells` cells of `w` × `h`, `cols` a
/// row, captions of `lines` lines, or a usage error when its picture would
/// be more than [`MAX_GRID_BYTES`] (computed in u64: nothing wraps).
pub fn grid_size(cells: usize, cols: usize, w: u32, h: u32, lines: usize) -> Result<(u32, u32)> {
    let rows = cells.div_ceil(cols.max(1)) as u64;
    let gw = u64::from(w) * cols as u64;
    let gh = (u64::from(h) + u64::from(caption_height(w, lines))) * rows;
    let bytes = gw * gh * 3;
    if bytes > MAX_GRID_BYTES || gw > u64::from(u32::MAX) || gh > u64::from(u32::MAX) {
        return output::usage(format!(
            "{cells} cells of {w}x{h} make a grid of {gw}x{gh} pixels ({bytes} bytes): more \
             than the {MAX_GRID_BYTES} bytes of a grid (a smaller --size or fewer values)"
        ));
    }
    Ok((gw as u32, gh as u32))
}

/// Lays the pictures out, `cols` a row, each with its caption under it.
pub fn grid(pictures: &[(Picture, String)], cols: usize) -> Result<Picture> {
    let (w, h) = (pictures[0].0.width, pictures[0].0.height);
    let lines = caption_lines(pictures.iter().map(|(_, c)| c.as_str()), w);
    let cap = caption_height(w, lines);
    let scale = caption_scale(w);
    let room = caption_room(w);
    let (gw, gh) = grid_size(pictures.len(), cols, w, h, lines)?;
    let mut rgb = vec![255u8; gw as usize * gh as usize * 3];
    for (k, (p, caption)) in pictures.iter().enumerate() {
        let (cx, cy) = ((k % cols) as u32 * w, (k / cols) as u32 * (h + cap));
        let row = w as usize * 3;
        for y in 0..h {
            let s = y as usize * row;
            let d = ((cy + y) as usize * gw as usize + cx as usize) * 3;
            rgb[d..d + row].copy_from_slice(&p.rgb[s..s + row]);
        }
        // The caption, each line centered in the cell's width.
        for (i, text) in wrap_caption(caption, room).iter().enumerate() {
            let tw = font::text_width(text, scale);
            let tx = cx + w.saturating_sub(tw) / 2;
            let ty = cy + h + 3 * scale + i as u32 * (font::GLYPH_H + LINE_GAP) * scale;
            font::draw_text(&mut rgb, gw, gh, (tx, ty), text, scale, [0, 0, 0]);
        }
    }
    Ok(Picture {
        width: gw,
        height: gh,
        rgb,
    })
}

/// A usage error when `--vary NAME=…` names neither a statement (nor
/// `STATEMENT.ARG`) nor a macro `src` defines, with the nearest statement.
pub fn check_name(src: &str, vary: &Vary) -> Result<()> {
    let name = vary.statement.as_str();
    let keyword = name.split_once('.').map_or(name, |(k, _)| k);
    if tiler_sdl::statements::lookup(keyword).is_some() {
        return Ok(());
    }
    let w = words(src);
    let word = |k: usize| &src[w[k].clone()];
    if !name.contains('.') && (1..w.len()).any(|k| word(k - 1) == "def" && word(k) == name) {
        return Ok(());
    }
    let hint = tiler_sdl::statements::nearest_statement(keyword)
        .map(|n| format!(" (did you mean '{n}'?)"))
        .unwrap_or_default();
    let what = if name.contains('.') {
        "is not a statement"
    } else {
        "is neither a statement nor a macro the scene defines"
    };
    output::usage(format!(
        "--vary {name}={}: '{keyword}' {what}{hint}",
        vary.values.join(",")
    ))
}

/// Why a cell's scene did not read, named by what the user wrote: the
/// scene itself when it does not read unedited, else the `--vary` value
/// that breaks it alone (or both values together).
fn explain_failure(
    src: &str,
    read: &dyn Fn(&str) -> std::result::Result<(), Box<tiler_sdl::SdlError>>,
    vary: &[Vary],
    cell: &[&str],
    err: &tiler_sdl::SdlError,
) -> anyhow::Error {
    if let Err(base) = read(src) {
        return anyhow::Error::new(crate::scene_input::SceneError {
            message: crate::scene_input::shown(&base),
            usage: false,
        });
    }
    let named = |k: usize| format!("--vary {}={}", vary[k].statement, cell[k]);
    let alone = |k: usize| {
        edit_scene(src, &vary[k].statement, cell[k])
            .ok()
            .and_then(|text| read(&text).err())
    };
    let (who, why) = match (0..vary.len()).find_map(|k| alone(k).map(|e| (k, e))) {
        Some((k, e)) => (named(k), e),
        None => (
            (0..vary.len())
                .map(named)
                .collect::<Vec<_>>()
                .join(" with "),
            Box::new(err.clone()),
        ),
    };
    output::UsageError(format!("{who}: {}", why.message)).into()
}

pub fn run(args: CompareArgs) -> Result<()> {
    let format =
        output::check_output(&args.output, std::slice::from_ref(&args.scene), args.format)?;
    let options = tiler_sdl::ReadOptions {
        limits: crate::session::limits(),
        lenient: args.read.lenient,
    };
    let source = crate::scene_input::read_source(&args.scene)?;
    let src = String::from_utf8_lossy(&source.bytes).into_owned();
    let (base, name) = (source.base, source.name);
    for vary in &args.vary {
        check_name(&src, vary)?;
    }
    let (_, cols, cells) = cells(&src, &args.vary)?;
    let lines = caption_lines(cells.iter().map(|c| c.caption.as_str()), args.size.width);
    grid_size(cells.len(), cols, args.size.width, args.size.height, lines)?;
    let size = (args.size.width, args.size.height);
    // One pool for every cell.
    let threads = Threads::new(args.threads.count())?;
    let read = |text: &str| {
        tiler_sdl::read_bytes(text.as_bytes(), &name, &base, &options)
            .map(|_| ())
            .map_err(Box::new)
    };
    let start = std::time::Instant::now();
    let mut pictures = Vec::with_capacity(cells.len());
    // Each cell reads its own text: a warning is printed the first time.
    let mut warned = std::collections::HashSet::new();
    for (k, cell) in cells.into_iter().enumerate() {
        let scene = match tiler_sdl::read_bytes(cell.text.as_bytes(), &name, &base, &options) {
            Ok(read) => {
                let new: Vec<_> = read
                    .warnings
                    .into_iter()
                    .filter(|w| warned.insert(w.clone()))
                    .collect();
                crate::scene_input::print_warnings(&new);
                read.scene
            }
            Err(err) => {
                let values = cell_values(&args.vary, k);
                return Err(explain_failure(&src, &read, &args.vary, &values, &err));
            }
        };
        output::check_not_input(&args.output, &scene.files_read)?;
        let renderer = Renderer::new(&scene, threads.clone());
        let picture = renderer
            .render(&renderer.scene_camera(size), size)
            .with_context(|| format!("cannot render {}", cell.caption))?;
        pictures.push((picture, cell.caption));
    }
    let count = pictures.len();
    let grid = grid(&pictures, cols)?;
    output::write_picture_as(&args.output, &grid, format)?;
    crate::session::report(&format!(
        "wrote {} ({count} cells of {}x{}, {}x{}, {})",
        crate::session::destination_text(&args.output, format),
        args.size.width,
        args.size.height,
        grid.width,
        grid.height,
        crate::session::duration_text(start.elapsed())
    ));
    Ok(())
}

/// The values cell `k` takes, one per `--vary` (rows first).
fn cell_values(vary: &[Vary], k: usize) -> Vec<&str> {
    match vary {
        [a] => vec![a.values[k].as_str()],
        [a, b] => {
            let n = b.values.len();
            vec![a.values[k / n].as_str(), b.values[k % n].as_str()]
        }
        _ => Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_and_edits() {
        assert_eq!(value_text("8x4"), "8 4");
        assert_eq!(value_text("mix"), "mix");
        assert_eq!(value_text("1x"), "1x");
        let src = "! a scene\nsphere\n";
        assert_eq!(
            edit_scene(src, "shading", "flat").unwrap(),
            "! a scene\nsphere\n\nshading flat\n"
        );
        assert_eq!(
            edit_scene(src, "tessellation", "8x4").unwrap(),
            "tessellation 8 4 ! a scene\nsphere\n"
        );
        assert!(edit_scene("tessellation 4 4 sphere", "tessellation", "8x4").is_err());
        let m = "def cut { 30 } ! def cut { 1 }\nlight 0 5 0 1 1 1 spot 0 -1 0 use cut 8\n";
        let e = edit_scene(m, "cut", "12").unwrap();
        assert!(e.starts_with("def cut { 12 } ! def cut { 1 }"), "{e}");
        let s = "light 0 5 0 1 1 1 spot 0 -1 0 30 8 ! spot 1 2 3 4 5\nspot 0 0 -1 45 2";
        let e = edit_scene(s, "spot.cutoff", "12").unwrap();
        assert_eq!(
            e,
            "light 0 5 0 1 1 1 spot 0 -1 0 12 8 ! spot 1 2 3 4 5\nspot 0 0 -1 12 2"
        );
        let e = edit_scene(s, "spot.5", "0").unwrap();
        assert!(e.contains("30 0 !") && e.ends_with("45 0"), "{e}");
        assert!(edit_scene(s, "spot.exponent", "0")
            .unwrap()
            .ends_with("45 0"));
        assert!(edit_scene(s, "spot.size", "0").is_err());
        assert!(edit_scene(s, "spott.cutoff", "0").is_err());
        assert!(edit_scene(s, "attenuation.kc", "0").is_err());
    }

    #[test]
    fn scene_wide_statements_are_the_tables() {
        // The 18 of scene-format.md: the settings but tessellation, the
        // camera's three, the shadows' four but shadowReceiver.
        let wide = tiler_sdl::statements::STATEMENTS
            .iter()
            .filter(|s| scene_wide(s.keyword))
            .count();
        assert_eq!(wide, 18);
        assert!(scene_wide("shadowSoftness") && scene_wide("cameraOrtho"));
        assert!(!scene_wide("tessellation") && !scene_wide("shadowReceiver"));
        assert!(!scene_wide("nosuch"));
    }

    #[test]
    fn edits_follow_the_readers_words() {
        // A vertical tab separates words for the reader (and so here).
        let e = edit_scene("spot 0 0 -1\x0b45 2\n", "spot.cutoff", "9").unwrap();
        assert_eq!(e, "spot 0 0 -1\x0b9 2\n");
    }

    #[test]
    fn vary_parsing() {
        let v = parse_vary("shading=flat, gouraud,phong").unwrap();
        assert_eq!(v.statement, "shading");
        assert_eq!(v.values, ["flat", "gouraud", "phong"]);
        assert!(parse_vary("shading").is_err());
        assert!(parse_vary("shading=flat,,phong").is_err());
        assert!(parse_vary("=flat").is_err());
    }

    #[test]
    fn captions_wrap() {
        assert_eq!(wrap_caption("shading=flat", 29), ["shading=flat"]);
        assert_eq!(
            wrap_caption("shading=flat tessellation=16x8", 29),
            ["shading=flat", "tessellation=16x8"]
        );
        assert_eq!(wrap_caption("abcdefgh", 3), ["abc", "def", "gh"]);
        assert_eq!(wrap_caption("abcdefghijklm", 3), ["abc", "def", "..."]);
        assert_eq!(wrap_caption("a b c d e f g h", 3), ["a b", "c d", "..."]);
        assert_eq!(
            wrap_caption("shadows=buffer x", 8),
            ["shadows=", "buffer x"]
        );
        assert_eq!(caption_lines(["a", "b c"], 240), 1);
        assert_eq!(caption_height(240, 1), 13);
        assert_eq!(caption_height(240, 2), 23);
        assert_eq!(caption_height(320, 1), 26);
    }

    #[test]
    fn cells_are_rows_by_columns() {
        let a = parse_vary("shading=flat,phong").unwrap();
        let b = parse_vary("tessellation=8x4,16x8,32x16").unwrap();
        let (r, c, cells) = cells("sphere", &[a.clone(), b]).unwrap();
        assert_eq!((r, c, cells.len()), (2, 3, 6));
        assert_eq!(cells[1].caption, "shading=flat tessellation=16x8");
        assert!(cells[1].text.starts_with("tessellation 16 8 sphere"));
        assert!(cells[1].text.ends_with("shading flat\n"));
        let (r, c, _) = super::cells("sphere", &[a]).unwrap();
        assert_eq!((r, c), (1, 2));
    }
}
