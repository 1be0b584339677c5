//! Budgets: how much work and memory one scene may ask for, each checked
//! before the work is done (scene-format.md, "Budgets").
//!
//! Takes the sizes a scene asks for (statements executed, triangles, texels
//! of pictures and of shadow maps, bytes of files); gives an error at the
//! statement that crossed a budget instead of a hang or an allocation that
//! aborts. The defaults keep any scene under ~4 GiB of memory at the
//! default picture size; a program (or `tiler --max-…`) may raise them.
//! Also here: reading a file with a bound on its size, and the rule that
//! quotes at most [`QUOTE_CHARS`] characters of a word in a message.

use std::borrow::Cow;
use std::io::Read;
use std::path::Path;

/// The budgets of one scene read. `Limits::default()` is what `tiler` uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// Statements executed, counting every statement of every `use`
    /// expansion (a chain of defs that each use the previous twice doubles
    /// at each level).
    pub statements: u64,
    /// Tokens (words) in one scene file.
    pub tokens: u64,
    /// Triangles of all the shapes, counted before tessellating.
    pub triangles: u64,
    /// Shapes (each `use` of a shape is one more; the renderer keeps
    /// about 9 KB of state a shape).
    pub shapes: u64,
    /// Texels of all the distinct pictures, counted before decoding.
    pub texels: u64,
    /// Texels of the shadow-buffer depth maps: `shadowBufferSize`² per map,
    /// one map per directional light or spotlight of at most 80°, six per
    /// point light.
    pub shadow_texels: u64,
    /// Bytes of the scene file and the mesh files it reads, together.
    pub file_bytes: u64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            statements: 10_000_000,
            tokens: 16_000_000,
            triangles: 1 << 25,
            shapes: 1 << 18,
            texels: 1 << 24,
            shadow_texels: 1 << 26,
            file_bytes: 256 << 20,
        }
    }
}

/// The most characters of a word a message quotes.
pub const QUOTE_CHARS: usize = 80;

/// `text` with every run of non-blank characters longer than
/// [`QUOTE_CHARS`] cut to its first characters and `…` (with its closing
/// quote kept), so that a message never quotes a huge token whole.
pub fn shorten(text: &str) -> Cow<'_, str> {
    let long = text
        .split(char::is_whitespace)
        .any(|w| w.chars().nth(QUOTE_CHARS).is_some());
    if !long {
        return Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len().min(4096));
    let mut word = String::new();
    let flush = |word: &mut String, out: &mut String| {
        if word.chars().nth(QUOTE_CHARS).is_some() {
            let quotes = word.starts_with(['\'', '"', '`']) as usize
                + word.ends_with(['\'', '"', '`']) as usize;
            let count = word.chars().count() - quotes;
            let closing = word
                .chars()
                .last()
                .filter(|c| matches!(c, '\'' | '"' | '`' | ')'));
            out.extend(word.chars().take(QUOTE_CHARS - 4));
            out.push_str(&format!("… ({count} characters)"));
            out.extend(closing);
        } else {
            out.push_str(word);
        }
        word.clear();
    };
    for c in text.chars() {
        if c.is_whitespace() {
            flush(&mut word, &mut out);
            out.push(c);
        } else {
            word.push(c);
        }
    }
    flush(&mut word, &mut out);
    Cow::Owned(out)
}

/// What kind of thing a path that is not a regular file is, for messages.
pub fn describe_kind(meta: &std::fs::Metadata) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    let t = meta.file_type();
    if t.is_dir() {
        "a directory"
    } else if t.is_fifo() {
        "a FIFO (named pipe)"
    } else if t.is_char_device() {
        "a character device"
    } else if t.is_block_device() {
        "a block device"
    } else if t.is_socket() {
        "a socket"
    } else {
        "not a regular file"
    }
}

/// Why a path cannot be opened, in words: "no such file", "a symbolic link
/// loop", "permission denied", …
pub fn describe_io_error(err: &std::io::Error) -> String {
    match err.raw_os_error() {
        Some(40) => "a loop of symbolic links".into(),
        Some(20) => "a part of the path is not a directory".into(),
        Some(36) => "the name is too long".into(),
        _ => match err.kind() {
            std::io::ErrorKind::NotFound => "no such file".into(),
            std::io::ErrorKind::PermissionDenied => "permission denied".into(),
            _ => {
                let text = err.to_string();
                // "Is a directory (os error 21)" → "is a directory"
                let text = text.split(" (os error").next().unwrap_or(&text);
                let mut c = text.chars();
                match c.next() {
                    Some(f) => f.to_lowercase().chain(c).collect(),
                    None => text.to_string(),
                }
            }
        },
    }
}

/// Reads at most `max` bytes of `path`: a regular file larger than `max`
/// is refused before a byte is read, anything else (a pipe, a device) is
/// read until `max` and refused past it. A directory is refused by name.
/// `regular_only` refuses FIFOs and devices too (meshes and pictures).
pub fn read_bounded(path: &Path, max: u64, regular_only: bool) -> Result<Vec<u8>, String> {
    let meta = std::fs::metadata(path).map_err(|e| describe_io_error(&e))?;
    if meta.is_dir() || (regular_only && !meta.is_file()) {
        return Err(format!(
            "it is {}, not a regular file",
            describe_kind(&meta)
        ));
    }
    if meta.is_file() && meta.len() > max {
        return Err(format!(
            "it is {} bytes, more than the budget of {max} bytes of files a scene reads",
            meta.len()
        ));
    }
    let file = std::fs::File::open(path).map_err(|e| describe_io_error(&e))?;
    let mut bytes = Vec::new();
    if meta.is_file() {
        bytes
            .try_reserve_exact(meta.len() as usize)
            .map_err(|_| format!("cannot allocate {} bytes to read it", meta.len()))?;
    }
    file.take(max.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| describe_io_error(&e))?;
    if bytes.len() as u64 > max {
        return Err(format!(
            "it is {} and gives more than the budget of {max} bytes of files a scene reads",
            describe_kind(&meta)
        ));
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_words_are_cut_short_words_kept() {
        assert_eq!(
            shorten("unknown statement 'cub'"),
            "unknown statement 'cub'"
        );
        let word = "x".repeat(1_000_000);
        let message = format!("unknown statement '{word}' here");
        let short = shorten(&message);
        assert!(short.len() < 200, "{short}");
        assert!(short.starts_with("unknown statement 'xxx"));
        assert!(short.ends_with("… (1000000 characters)' here"), "{short}");
    }

    #[test]
    fn bounded_reads() {
        let dir = std::env::temp_dir().join(format!("tiler-limits-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("ten");
        std::fs::write(&f, b"0123456789").unwrap();
        assert_eq!(read_bounded(&f, 10, true).unwrap().len(), 10);
        assert!(read_bounded(&f, 9, true).unwrap_err().contains("10 bytes"));
        assert!(read_bounded(&dir, 100, false)
            .unwrap_err()
            .contains("a directory"));
        let zero = Path::new("/dev/zero");
        assert!(read_bounded(zero, 1000, false)
            .unwrap_err()
            .contains("a character device"));
        assert!(read_bounded(zero, 1000, true)
            .unwrap_err()
            .contains("a character device"));
        assert_eq!(
            read_bounded(&dir.join("missing"), 10, true).unwrap_err(),
            "no such file"
        );
        let a = dir.join("loop-a");
        let b = dir.join("loop-b");
        let _ = std::fs::remove_file(&a);
        let _ = std::fs::remove_file(&b);
        std::os::unix::fs::symlink(&b, &a).unwrap();
        std::os::unix::fs::symlink(&a, &b).unwrap();
        assert!(read_bounded(&a, 10, true).unwrap_err().contains("loop"));
        std::fs::remove_dir_all(&dir).ok();
    }
}
