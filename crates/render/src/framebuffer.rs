//! Color and depth: one [`TileBuffer`] per screen tile while drawing, put
//! together into the final RGB picture (top row first) at the end.

use rayon::prelude::*;

use crate::raster::TILE_SIZE;

/// A tile's pixel color: red, green and blue bytes packed in the low 24
/// bits (red lowest), so that a fragment's color is one 4-byte store.
pub type Rgbx = u32;

/// Packs an RGB byte triple into an [`Rgbx`].
#[inline(always)]
pub fn pack([r, g, b]: [u8; 3]) -> Rgbx {
    r as u32 | (g as u32) << 8 | (b as u32) << 16
}

/// The piece of the color and depth buffers one tile owns.
pub struct TileBuffer {
    pub x0: u32,
    pub y0: u32,
    pub width: u32,
    pub height: u32,
    pub color: Vec<Rgbx>,
    /// Window depth, cleared to 1.0 (the far plane).
    pub depth: Vec<f32>,
    /// The stencil buffer under `shadows projected` (receiver ids; empty
    /// otherwise): wherever a fragment passes the depth test, the walk
    /// writes [`TileBuffer::id`] here (`GL_REPLACE` on depth pass).
    pub ids: Vec<u32>,
    /// The stencil value the primitive being filled writes.
    pub id: u32,
    /// A tile no primitive touches: never cleared nor drawn, its buffers
    /// empty; the picture gets `clear` there (and a depth map 1.0).
    pub blank: Option<[u8; 3]>,
}

impl TileBuffer {
    pub fn new(x0: u32, y0: u32, width: u32, height: u32, clear: [u8; 3]) -> TileBuffer {
        let n = (width * height) as usize;
        TileBuffer {
            x0,
            y0,
            width,
            height,
            color: vec![pack(clear); n],
            depth: vec![1.0; n],
            ids: Vec::new(),
            id: 0,
            blank: None,
        }
    }

    /// A tile no primitive touches, in color `clear` (no memory).
    pub fn blank(x0: u32, y0: u32, width: u32, height: u32, clear: [u8; 3]) -> TileBuffer {
        TileBuffer {
            x0,
            y0,
            width,
            height,
            color: Vec::new(),
            depth: Vec::new(),
            ids: Vec::new(),
            id: 0,
            blank: Some(clear),
        }
    }
}

impl TileBuffer {
    /// Makes a used buffer the tile at (x0, y0), cleared: its memory is
    /// kept from frame to frame (see [`TilePool`]).
    pub fn reset(&mut self, x0: u32, y0: u32, width: u32, height: u32, clear: [u8; 3]) {
        let n = (width * height) as usize;
        (self.x0, self.y0, self.width, self.height) = (x0, y0, width, height);
        self.blank = None;
        self.color.clear();
        self.color.resize(n, pack(clear));
        self.depth.clear();
        self.depth.resize(n, 1.0);
        self.ids.clear();
    }
}

/// Tile buffers kept between the frames of one renderer, so that a frame
/// does not allocate (and fault in) its color and depth afresh. Every
/// buffer is fully reset before use: the picture does not depend on which
/// buffer a tile gets.
#[derive(Default)]
pub struct TilePool {
    free: std::sync::Mutex<Vec<TileBuffer>>,
}

impl TilePool {
    pub fn take(&self, x0: u32, y0: u32, width: u32, height: u32, clear: [u8; 3]) -> TileBuffer {
        let reused = self.free.lock().ok().and_then(|mut free| free.pop());
        match reused {
            Some(mut t) => {
                t.reset(x0, y0, width, height, clear);
                t
            }
            None => TileBuffer::new(x0, y0, width, height, clear),
        }
    }

    pub fn give_back(&self, tiles: Vec<TileBuffer>) {
        if let Ok(mut free) = self.free.lock() {
            free.extend(tiles.into_iter().filter(|t| t.blank.is_none()));
        }
    }
}

/// Converts a color in [0, 1] to 8 bits, rounding to nearest (as GL's
/// conversion to a normalized fixed-point framebuffer).
#[inline]
pub fn to_unorm8(c: f32) -> u8 {
    (c.clamp(0.0, 1.0) * 255.0 + 0.5) as u8
}

/// [`to_unorm8`] in a form loops vectorize: NaN and values below 0 go to 0
/// first (where `clamp` keeps NaN and the cast then gives 0), so
/// x = 255c + ½ is in [0.5, 255.5] and its truncation is ⌊x⌋, read off the
/// bits of ⌊x⌋ + 2²³ (exact: an integer below 2²³ then sits in the low
/// mantissa bits). The same byte as `to_unorm8` (tested on every class of
/// input).
#[inline(always)]
pub fn to_unorm8_fast(c: f32) -> u8 {
    // Comparisons and selects (not `min`, whose NaN rule keeps short
    // lanes of eight from vectorizing); for c ≥ 0 the same as c.min(1.0).
    let x = if c >= 0.0 {
        if c < 1.0 {
            c
        } else {
            1.0
        }
    } else {
        0.0
    };
    ((x * 255.0 + 0.5).floor() + 8_388_608.0).to_bits() as u8
}

/// Writes `n` packed pixels as RGB bytes into `out` (3·n bytes): four
/// pixels at a time as three 4-byte words, then one by one.
#[inline]
fn unpack_row(out: &mut [u8], src: &[Rgbx]) {
    let mut quads = out.chunks_exact_mut(12);
    let mut pixels = src.chunks_exact(4);
    for (o, p) in (&mut quads).zip(&mut pixels) {
        let (a, b, c, d) = (p[0] & 0xff_ffff, p[1] & 0xff_ffff, p[2] & 0xff_ffff, p[3]);
        o[0..4].copy_from_slice(&(a | b << 24).to_le_bytes());
        o[4..8].copy_from_slice(&(b >> 8 | c << 16).to_le_bytes());
        o[8..12].copy_from_slice(&(c >> 16 | d << 8).to_le_bytes());
    }
    let rest = quads.into_remainder();
    for (o, p) in rest.chunks_exact_mut(3).zip(pixels.remainder()) {
        o.copy_from_slice(&p.to_le_bytes()[..3]);
    }
}

/// Copies the tiles (in tile order, row by row) into one RGB picture, top
/// row first: each band of tile rows in parallel.
pub fn assemble_picture((width, height): (u32, u32), tiles: &[TileBuffer]) -> Vec<u8> {
    let mut rgb = vec![0u8; (width * height * 3) as usize];
    let tiles_x = width.div_ceil(TILE_SIZE) as usize;
    let band = (width * 3 * TILE_SIZE) as usize;
    rgb.par_chunks_mut(band)
        .zip(tiles.par_chunks(tiles_x))
        .for_each(|(out, row)| {
            for t in row {
                let w = t.width as usize;
                if let Some(c) = t.blank {
                    let line = [pack(c); TILE_SIZE as usize];
                    for r in 0..t.height {
                        let dst = ((r * width + t.x0) * 3) as usize;
                        unpack_row(&mut out[dst..dst + 3 * w], &line[..w]);
                    }
                    continue;
                }
                for r in 0..t.height {
                    let dst = ((r * width + t.x0) * 3) as usize;
                    let src = (r * t.width) as usize;
                    unpack_row(&mut out[dst..dst + 3 * w], &t.color[src..src + w]);
                }
            }
        });
    rgb
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_unpack_to_rgb_bytes() {
        for n in 0..=9usize {
            let src: Vec<Rgbx> = (0..n)
                .map(|i| pack([i as u8 * 3, i as u8 * 3 + 1, i as u8 * 3 + 2]) | 0xab00_0000)
                .collect();
            let mut out = vec![0xee; 3 * n];
            unpack_row(&mut out, &src);
            let want: Vec<u8> = (0..3 * n as u8).collect();
            assert_eq!(out, want, "{n} pixels");
        }
    }

    #[test]
    fn unorm8_fast_equals_to_unorm8() {
        let mut values = vec![
            f32::NAN,
            -f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            -0.0,
            0.0,
            1.0,
            f32::MIN_POSITIVE,
            -f32::MIN_POSITIVE,
            1.0 + f32::EPSILON,
            f32::MAX,
            f32::MIN,
        ];
        // Every 8-bit boundary and its neighbours, and a sweep of [−1, 2].
        for i in 0..=256 {
            let b = (i as f32 - 0.5) / 255.0;
            values.extend([
                b,
                f32::from_bits(b.to_bits() + 1),
                f32::from_bits(b.to_bits() - 1),
            ]);
        }
        values.extend((0..300_000).map(|i| i as f32 / 100_000.0 - 1.0));
        for &c in &values {
            assert_eq!(to_unorm8_fast(c), to_unorm8(c), "{c}");
        }
    }
}
