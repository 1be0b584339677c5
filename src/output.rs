//! Where pictures go, the one module `render`, `animate`, `compare` and
//! `view` write through: PNG (8-bit RGB, through the `png` crate) or binary
//! PPM (P6, written by hand), chosen by the file name's extension (or by
//! `--format` where there is none: `-`, a device, a FIFO).
//!
//! Rules (README, "The command line"):
//! - a regular file (or a name that does not exist yet) is written to a
//!   temporary file in the destination's folder and renamed over it (a
//!   rename within one file system is atomic), so that an error never
//!   leaves a half-written picture; the temporary is removed on an error
//!   and on SIGINT or SIGTERM ([`install_signal_handler`]: exit 130);
//! - a destination that exists and is not a regular file — a character
//!   device such as `/dev/null`, a FIFO — is written directly, never
//!   replaced; `-` is standard output (PNG, or `--format ppm`);
//! - the output is never a file the command read (the scene, a mesh or a
//!   picture it names, a camera path): a usage error, exit 2;
//! - folders are created; an extension other than `.png` / `.ppm` (for a
//!   regular file) is a usage error.
//!
//! Rejected: writing in place with `O_TRUNC` (a crash leaves half a
//! picture) and `O_TMPFILE` + `linkat` (Linux-only, and not on every
//! file system).

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use anyhow::{bail, Context, Result};
use tiler_render::Picture;

/// A usage error (exit code 2): an option that cannot be carried out as
/// given. Raised anywhere as `anyhow::Error`, found by `cli::run`.
#[derive(Debug)]
pub struct UsageError(pub String);

impl std::fmt::Display for UsageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for UsageError {}

/// `Err(UsageError)` as an `anyhow::Error`.
pub fn usage<T>(message: impl Into<String>) -> Result<T> {
    Err(UsageError(message.into()).into())
}

/// Temporary files being written, removed by the signal handler.
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// On SIGINT, SIGTERM or SIGHUP: remove the temporary files being written
/// and exit with 130 (the shell's code for an interrupted command). Called
/// once by `cli::run`.
pub fn install_signal_handler() {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) else {
        return;
    };
    std::thread::spawn(move || {
        if signals.forever().next().is_some() {
            let pending = PENDING.lock().unwrap_or_else(|e| e.into_inner());
            for tmp in pending.iter() {
                let _ = fs::remove_file(tmp);
            }
            eprintln!("tiler: interrupted");
            std::process::exit(130);
        }
    });
}

/// A test hook (docs/reliability.md): with `TILER_TEST_SLOW_WRITE` set, a
/// write to a temporary file pauses halfway for that many milliseconds, so
/// that a test can send a real signal while the temporary exists.
fn test_pause() {
    if let Some(ms) = std::env::var_os("TILER_TEST_SLOW_WRITE")
        .and_then(|v| v.to_str().and_then(|s| s.parse::<u64>().ok()))
    {
        std::thread::sleep(std::time::Duration::from_millis(ms.min(60_000)));
    }
}

/// Where bytes for `path` go.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Destination {
    /// `-`: standard output.
    Stdout,
    /// An existing file that is not a regular file (a device, a FIFO), or
    /// any existing file named under `/dev/` or `/proc/` (`/dev/stdout`
    /// redirected to a file is a link to it: renaming over the name would
    /// replace the link): opened for writing as it is.
    Direct(PathBuf),
    /// A regular file or a new name: temporary file, then rename.
    Replace(PathBuf),
}

impl Destination {
    pub fn of(path: &Path) -> Destination {
        if path.as_os_str() == "-" {
            return Destination::Stdout;
        }
        let system = path.starts_with("/dev") || path.starts_with("/proc");
        match fs::metadata(path) {
            Ok(meta) if !meta.is_dir() && (!meta.is_file() || system) => {
                Destination::Direct(path.into())
            }
            _ => Destination::Replace(path.into()),
        }
    }
}

/// Checks an output path before any work: its format (by extension, or
/// `forced` by `--format` where there is none: a device, a FIFO or `-`,
/// PNG without it; `forced` must agree with an extension), that it is not
/// a folder and that it is none of `inputs` (the same file under any
/// name). Usage errors.
pub fn check_output(path: &Path, inputs: &[PathBuf], forced: Option<Format>) -> Result<Format> {
    let format = format_for(path, forced)?;
    check_not_input(path, inputs)?;
    if path.is_dir() {
        return usage(format!("cannot write '{}': it is a folder", path.display()));
    }
    Ok(format)
}

/// A usage error when `path` is one of `inputs` (compared as files: the
/// same device and inode, so also through another name or a link).
pub fn check_not_input(path: &Path, inputs: &[PathBuf]) -> Result<()> {
    use std::os::unix::fs::MetadataExt;
    let Ok(out) = fs::metadata(path) else {
        return Ok(());
    };
    if !out.is_file() {
        return Ok(());
    }
    for input in inputs {
        if let Ok(m) = fs::metadata(input) {
            if (m.dev(), m.ino()) == (out.dev(), out.ino()) {
                return usage(format!(
                    "the output '{}' is '{}', which this command reads: refusing to write over it",
                    path.display(),
                    input.display()
                ));
            }
        }
    }
    Ok(())
}

/// The picture formats `tiler` writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Png,
    Ppm,
}

impl Format {
    /// `PNG`, `PPM`.
    pub fn name(self) -> &'static str {
        match self {
            Format::Png => "PNG",
            Format::Ppm => "PPM",
        }
    }

    /// The format named by a path's extension (`.png` or `.ppm`, any case).
    pub fn from_path(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "png" => Some(Format::Png),
            "ppm" => Some(Format::Ppm),
            _ => None,
        }
    }
}

/// Encodes a picture as PNG, RGB8.
pub fn encode_png(picture: &Picture) -> Result<Vec<u8>> {
    check_size(picture)?;
    let mut bytes = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut bytes, picture.width, picture.height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().context("cannot encode PNG")?;
        writer
            .write_image_data(&picture.rgb)
            .context("cannot encode PNG")?;
        writer.finish().context("cannot encode PNG")?;
    }
    Ok(bytes)
}

/// Encodes a picture as binary PPM (P6, maxval 255).
pub fn encode_ppm(picture: &Picture) -> Result<Vec<u8>> {
    check_size(picture)?;
    let header = format!("P6\n{} {}\n255\n", picture.width, picture.height);
    let mut bytes = Vec::with_capacity(header.len() + picture.rgb.len());
    bytes.extend_from_slice(header.as_bytes());
    bytes.extend_from_slice(&picture.rgb);
    Ok(bytes)
}

fn check_size(picture: &Picture) -> Result<()> {
    let expected = picture.width as usize * picture.height as usize * 3;
    if picture.rgb.len() != expected {
        bail!(
            "picture of {}x{} has {} bytes, expected {expected}",
            picture.width,
            picture.height,
            picture.rgb.len()
        );
    }
    Ok(())
}

/// The format `path`'s extension names; PNG for standard output or a device
/// without one; a usage error for a regular file with neither extension.
fn format_of(path: &Path) -> Result<Format> {
    format_for(path, None)
}

/// [`format_of`] with `--format`: `forced` where the path has no
/// extension, else it must be the extension's.
fn format_for(path: &Path, forced: Option<Format>) -> Result<Format> {
    match (Format::from_path(path), Destination::of(path), forced) {
        (Some(f), _, Some(g)) if f != g => usage(format!(
            "--format {} but '{}' names {}: leave --format out or change the name",
            g.name().to_ascii_lowercase(),
            path.display(),
            f.name()
        )),
        (Some(f), _, _) => Ok(f),
        (None, Destination::Replace(_), _) => usage(format!(
            "cannot write '{}': the output must end in .png or .ppm (the extension chooses \
             the format)",
            path.display()
        )),
        (None, _, forced) => Ok(forced.unwrap_or(Format::Png)),
    }
}

/// Writes `picture` to `path` in the format its extension names (PNG for
/// standard output or a device without one), by [`write_bytes`].
pub fn write_picture(path: &Path, picture: &Picture) -> Result<()> {
    write_picture_as(path, picture, format_of(path)?)
}

/// Writes `picture` to `path` as `format` (checked by [`check_output`]).
pub fn write_picture_as(path: &Path, picture: &Picture, format: Format) -> Result<()> {
    let bytes = match format {
        Format::Png => encode_png(picture)?,
        Format::Ppm => encode_ppm(picture)?,
    };
    write_bytes(path, &bytes)
}

/// Writes `bytes` to `path` as its [`Destination`] says, creating its
/// folder if needed.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<()> {
    match Destination::of(path) {
        Destination::Stdout => {
            let mut out = std::io::stdout().lock();
            out.write_all(bytes)
                .and_then(|()| out.flush())
                .context("cannot write the picture to standard output")
        }
        Destination::Direct(path) => fs::OpenOptions::new()
            .write(true)
            .open(&path)
            .and_then(|mut f| f.write_all(bytes))
            .with_context(|| format!("cannot write '{}'", path.display())),
        Destination::Replace(path) => {
            if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
                fs::create_dir_all(dir)
                    .with_context(|| format!("cannot create the folder '{}'", dir.display()))?;
            }
            write_atomically(&path, bytes)
        }
    }
}

/// Writes `bytes` to a temporary file beside `path`, then renames it to
/// `path`; the temporary is removed on an error or a signal.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = temporary_path(path);
    PENDING
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .push(tmp.clone());
    let result = (|| -> std::io::Result<()> {
        let mut file = fs::OpenOptions::new()
            .write(true)
            .create(true)
            .truncate(true)
            .open(&tmp)?;
        let half = bytes.len() / 2;
        file.write_all(&bytes[..half])?;
        test_pause();
        file.write_all(&bytes[half..])?;
        file.sync_all()?;
        drop(file);
        fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    PENDING
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .retain(|p| p != &tmp);
    result.with_context(|| format!("cannot write '{}'", path.display()))
}

/// `DIR/.NAME.PID.tmp` for `DIR/NAME`.
fn temporary_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "picture".into());
    let tmp_name = format!(".{name}.{}.tmp", std::process::id());
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir.join(tmp_name),
        _ => PathBuf::from(tmp_name),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn picture() -> Picture {
        Picture {
            width: 2,
            height: 1,
            rgb: vec![255, 0, 0, 0, 128, 255],
        }
    }

    #[test]
    fn format_by_extension() {
        assert_eq!(Format::from_path(Path::new("a.png")), Some(Format::Png));
        assert_eq!(Format::from_path(Path::new("b/a.PPM")), Some(Format::Ppm));
        assert_eq!(Format::from_path(Path::new("a.jpg")), None);
        assert_eq!(Format::from_path(Path::new("png")), None);
    }

    #[test]
    fn format_option() {
        let png = Some(Format::Png);
        let ppm = Some(Format::Ppm);
        assert_eq!(format_for(Path::new("-"), ppm).unwrap(), Format::Ppm);
        assert_eq!(format_for(Path::new("-"), None).unwrap(), Format::Png);
        assert_eq!(format_for(Path::new("a.ppm"), ppm).unwrap(), Format::Ppm);
        assert!(format_for(Path::new("a.png"), ppm).is_err());
        assert!(format_for(Path::new("a"), png).is_err());
    }

    #[test]
    fn ppm_is_p6() {
        let bytes = encode_ppm(&picture()).unwrap();
        assert_eq!(&bytes[..11], b"P6\n2 1\n255\n");
        assert_eq!(&bytes[11..], &[255, 0, 0, 0, 128, 255]);
    }

    #[test]
    fn png_round_trips() {
        let bytes = encode_png(&picture()).unwrap();
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (2, 1));
        assert_eq!(info.color_type, png::ColorType::Rgb);
        assert_eq!(&buf[..info.buffer_size()], &picture().rgb[..]);
    }

    #[test]
    fn wrong_length_is_an_error() {
        let mut p = picture();
        p.rgb.pop();
        assert!(encode_png(&p).is_err());
        assert!(encode_ppm(&p).is_err());
    }

    #[test]
    fn failed_write_leaves_nothing() {
        let dir = std::env::temp_dir().join(format!("tiler-output-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        // The destination is a directory: the rename fails, the temporary goes.
        let dest = dir.join("taken.png");
        fs::create_dir(&dest).unwrap();
        assert!(write_picture(&dest, &picture()).is_err());
        let names: Vec<_> = fs::read_dir(&dir).unwrap().map(|e| e.unwrap()).collect();
        assert_eq!(names.len(), 1, "{names:?}");
        let ok = dir.join("ok.ppm");
        write_picture(&ok, &picture()).unwrap();
        assert_eq!(fs::read(&ok).unwrap().len(), 17);
        fs::remove_dir_all(&dir).unwrap();
    }
}
