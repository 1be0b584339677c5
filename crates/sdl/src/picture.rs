//! Picture files (PNG, JPEG, BMP, PPM) → [`Image`]: 8-bit RGB, bottom row
//! first, so that (s, t) = (0, 0) is the lower-left corner as displayed.
//!
//! Gray and 16-bit pictures are accepted; alpha is composited over black
//! (c·a, rounded to 8 bits) except in BMP, whose 32-bit pixels are BGRX
//! (glref's reader ignores the fourth byte too). The format is found from
//! the file's first bytes, then its name.

use std::path::Path;

use tiler_scene::Image;

use crate::limits::describe_io_error;

/// Reads the picture at `path`; `name` is what the scene called it. Its
/// size is read from the header and checked before it is decoded: at most
/// `max_texels` texels, and not empty.
pub fn load_picture(path: &Path, name: &str, max_texels: u64) -> Result<Image, String> {
    let reader = image::ImageReader::open(path).map_err(|e| describe_io_error(&e))?;
    decode(reader, name, max_texels)
}

/// As [`load_picture`], from the file's bytes.
pub fn decode_picture(bytes: &[u8], name: &str, max_texels: u64) -> Result<Image, String> {
    decode(
        image::ImageReader::new(std::io::Cursor::new(bytes)),
        name,
        max_texels,
    )
}

fn decode<R: std::io::BufRead + std::io::Seek>(
    reader: image::ImageReader<R>,
    name: &str,
    max_texels: u64,
) -> Result<Image, String> {
    use image::ImageDecoder;
    let mut reader = reader
        .with_guessed_format()
        .map_err(|e| describe_io_error(&e))?;
    let mut limits = image::Limits::default();
    // the decoded picture (up to 16-bit RGBA) and its conversion
    limits.max_alloc = Some(max_texels.saturating_mul(8).saturating_add(1 << 20));
    reader.limits(limits);
    let is_bmp = reader.format() == Some(image::ImageFormat::Bmp);
    let decoder = reader.into_decoder().map_err(|e| e.to_string())?;
    let (w, h) = decoder.dimensions();
    if w == 0 || h == 0 {
        return Err(format!(
            "the picture is {w}x{h}: a texture needs at least one texel"
        ));
    }
    let texels = u64::from(w) * u64::from(h);
    if texels > max_texels {
        return Err(format!(
            "the picture is {w}x{h} = {texels} texels, more than the {max_texels} left of the \
             budget of texels of a scene's pictures"
        ));
    }
    let picture = image::DynamicImage::from_decoder(decoder).map_err(|e| e.to_string())?;
    from_dynamic(&picture, is_bmp, name)
}

fn from_dynamic(
    picture: &image::DynamicImage,
    ignore_alpha: bool,
    name: &str,
) -> Result<Image, String> {
    let rgba = picture.to_rgba16();
    let (w, h) = rgba.dimensions();
    let mut texels = Vec::new();
    texels
        .try_reserve_exact(w as usize * h as usize)
        .map_err(|_| format!("cannot allocate the {w}x{h} texels"))?;
    for j in 0..h {
        for i in 0..w {
            let p = rgba.get_pixel(i, h - 1 - j).0;
            let a = if ignore_alpha {
                65535.0
            } else {
                f64::from(p[3])
            };
            let c = |v: u16| (f64::from(v) * a / 65535.0 / 65535.0 * 255.0).round() as u8;
            texels.push([c(p[0]), c(p[1]), c(p[2])]);
        }
    }
    Ok(Image {
        width: w,
        height: h,
        texels,
        name: name.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_are_flipped_and_alpha_composited_over_black() {
        let mut im = image::RgbaImage::new(2, 2);
        im.put_pixel(0, 0, image::Rgba([255, 0, 0, 255])); // top left
        im.put_pixel(1, 0, image::Rgba([200, 100, 50, 128]));
        im.put_pixel(0, 1, image::Rgba([0, 0, 255, 255])); // bottom left
        im.put_pixel(1, 1, image::Rgba([10, 20, 30, 0]));
        let out = from_dynamic(&image::DynamicImage::ImageRgba8(im), false, "x").unwrap();
        assert_eq!(out.texel(0, 0), [0, 0, 255]);
        assert_eq!(out.texel(1, 0), [0, 0, 0]);
        assert_eq!(out.texel(0, 1), [255, 0, 0]);
        // 200·128/255 = 100.39 → 100; 100·128/255 = 50.2 → 50; 50·128/255 = 25.1 → 25
        assert_eq!(out.texel(1, 1), [100, 50, 25]);
    }

    #[test]
    fn gray_and_16_bit_pictures() {
        let g = image::GrayImage::from_raw(1, 1, vec![77]).unwrap();
        let out = from_dynamic(&image::DynamicImage::ImageLuma8(g), false, "g").unwrap();
        assert_eq!(out.texels, vec![[77, 77, 77]]);
        let mut w = image::ImageBuffer::<image::Rgb<u16>, Vec<u16>>::new(1, 1);
        w.put_pixel(0, 0, image::Rgb([65535, 32768, 257]));
        let out = from_dynamic(&image::DynamicImage::ImageRgb16(w), false, "w").unwrap();
        assert_eq!(out.texels, vec![[255, 128, 1]]);
    }

    #[test]
    fn files_round_trip_and_errors_are_texts() {
        let dir = std::env::temp_dir().join(format!("tiler-sdl-pic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("t.ppm");
        std::fs::write(&p, b"P3\n2 1\n255\n255 0 0  0 255 0\n").unwrap();
        let out = load_picture(&p, "t.ppm", 100).unwrap();
        assert_eq!((out.width, out.height), (2, 1));
        assert_eq!(out.texels, vec![[255, 0, 0], [0, 255, 0]]);
        let bad = dir.join("bad.png");
        std::fs::write(&bad, b"not a picture").unwrap();
        assert!(load_picture(&bad, "bad.png", 100).is_err());
        assert!(load_picture(&dir.join("missing.png"), "missing.png", 100).is_err());
        std::fs::remove_dir_all(&dir).ok();
    }
}
