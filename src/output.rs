//! Pictures to files: PNG (8-bit RGB, through the `png` crate) or binary
//! PPM (P6, written by hand), chosen by the file name's extension.
//!
//! The picture is encoded in memory, written to a temporary file in the
//! destination's folder and renamed over the destination, so that an error
//! never leaves a half-written picture behind (a rename within one file
//! system is atomic).

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use tiler_render::Picture;

/// The picture formats `tiler` writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Png,
    Ppm,
}

impl Format {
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

/// Writes `picture` to `path` in the format its extension names, through a
/// temporary file in the same folder.
pub fn write_picture(path: &Path, picture: &Picture) -> Result<()> {
    let bytes = match Format::from_path(path) {
        Some(Format::Png) => encode_png(picture)?,
        Some(Format::Ppm) => encode_ppm(picture)?,
        None => bail!(
            "cannot write '{}': the output must end in .png or .ppm",
            path.display()
        ),
    };
    write_atomically(path, &bytes)
}

/// Writes `bytes` to a temporary file beside `path`, then renames it to `path`.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = temporary_path(path);
    let result = (|| -> std::io::Result<()> {
        let mut file = fs::File::create(&tmp)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        drop(file);
        fs::rename(&tmp, path)
    })();
    if let Err(err) = result {
        let _ = fs::remove_file(&tmp);
        return Err(err).with_context(|| format!("cannot write '{}'", path.display()));
    }
    Ok(())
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
