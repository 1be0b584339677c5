//! Color and depth: one [`TileBuffer`] per screen tile while drawing, each
//! written into the RGB picture (top row first) by the thread that filled
//! it ([`tile_rows`], [`write_tile`]).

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
        // A buffer of the same size (every full tile) is overwritten in
        // place: a vectorized fill, where `resize` after `clear` writes an
        // element at a time.
        self.color.truncate(n);
        self.color.fill(pack(clear));
        self.color.resize(n, pack(clear));
        self.depth.truncate(n);
        self.depth.fill(1.0);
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

    /// Puts one buffer back, for the next [`TilePool::take`] (on any
    /// thread): the last one given back is the first taken, its memory
    /// still in cache.
    pub fn give_back_one(&self, tile: TileBuffer) {
        if tile.blank.is_none() {
            if let Ok(mut free) = self.free.lock() {
                free.push(tile);
            }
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

/// The picture `rgb` (`width × height` RGB bytes, top row first) cut into
/// each tile's rows: tile k's row r (of its `width · 3` bytes) at
/// k · [`TILE_SIZE`] + r, tiles in tile order (row by row); a tile of the
/// last band shorter than [`TILE_SIZE`] has empty rows after its own. Each
/// tile can then be written on its own thread ([`write_tile`]).
pub fn tile_rows(rgb: &mut [u8], (width, height): (u32, u32)) -> Vec<&mut [u8]> {
    let ts = TILE_SIZE as usize;
    let (tiles_x, tiles_y) = (
        width.div_ceil(TILE_SIZE) as usize,
        height.div_ceil(TILE_SIZE) as usize,
    );
    let mut rows: Vec<&mut [u8]> = Vec::new();
    rows.resize_with(tiles_x * tiles_y * ts, Default::default);
    let line = width as usize * 3;
    for (y, pixels) in rgb.chunks_exact_mut(line).enumerate() {
        let at = y / ts * tiles_x * ts + y % ts;
        for (tx, piece) in pixels.chunks_mut(ts * 3).enumerate() {
            rows[at + tx * ts] = piece;
        }
    }
    rows
}

/// Writes a tile into its rows of the picture (`rows`, from
/// [`tile_rows`]): its color as RGB bytes, or `clear` for a tile no
/// primitive touched (`None`, or a [`TileBuffer::blank`] one).
pub fn write_tile(rows: &mut [&mut [u8]], tile: Option<&TileBuffer>, clear: [u8; 3]) {
    match tile.filter(|t| t.blank.is_none()) {
        Some(t) => {
            let w = t.width as usize;
            let pixels = t.color.chunks_exact(w.max(1));
            crate::simd::unpack_rgb_rows(rows.iter_mut().map(|r| &mut **r).zip(pixels));
        }
        None => {
            let clear = tile.and_then(|t| t.blank).unwrap_or(clear);
            // One row of the background, by doubling (a byte at a time, the
            // row cost a store and a division per byte per tile).
            let mut line = [0u8; 3 * TILE_SIZE as usize];
            line[..3].copy_from_slice(&clear);
            let mut done = 3;
            while done < line.len() {
                let n = done.min(line.len() - done);
                line.copy_within(..n, done);
                done += n;
            }
            for row in rows {
                let n = row.len();
                row.copy_from_slice(&line[..n]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tiles (in tile order, row by row) written into the RGB picture
    /// `rgb` through [`tile_rows`] and [`write_tile`], as the frame does.
    fn assemble_picture(size: (u32, u32), tiles: &[TileBuffer], rgb: &mut [u8]) {
        let mut rows = tile_rows(rgb, size);
        for (rows, t) in rows.chunks_mut(TILE_SIZE as usize).zip(tiles) {
            write_tile(rows, Some(t), [0; 3]);
        }
    }

    #[test]
    fn rows_unpack_to_rgb_bytes() {
        for n in 0..=9usize {
            let src: Vec<Rgbx> = (0..n)
                .map(|i| pack([i as u8 * 3, i as u8 * 3 + 1, i as u8 * 3 + 2]) | 0xab00_0000)
                .collect();
            let mut out = vec![0xee; 3 * n];
            crate::simd::unpack_rgb(&mut out, &src);
            let want: Vec<u8> = (0..3 * n as u8).collect();
            assert_eq!(out, want, "{n} pixels");
        }
    }

    /// Tiles (some blank) of a picture whose sides are not whole tiles,
    /// written through `tile_rows`, against the pixels read one by one.
    #[test]
    fn tiles_assemble_into_the_picture() {
        let (width, height) = (2 * TILE_SIZE + 5, TILE_SIZE + 3);
        let tiles_x = width.div_ceil(TILE_SIZE);
        let tiles_y = height.div_ceil(TILE_SIZE);
        let color = |x: u32, y: u32| [x as u8, y as u8, (x * 7 + y) as u8];
        let clear = [9, 8, 7];
        let tiles: Vec<TileBuffer> = (0..tiles_x * tiles_y)
            .map(|k| {
                let (x0, y0) = (k % tiles_x * TILE_SIZE, k / tiles_x * TILE_SIZE);
                let (w, h) = (TILE_SIZE.min(width - x0), TILE_SIZE.min(height - y0));
                if k % 2 == 1 {
                    return TileBuffer::blank(x0, y0, w, h, clear);
                }
                let mut t = TileBuffer::new(x0, y0, w, h, [0; 3]);
                for y in 0..h {
                    for x in 0..w {
                        t.color[(y * w + x) as usize] = pack(color(x0 + x, y0 + y)) | 0x5500_0000;
                    }
                }
                t
            })
            .collect();
        let mut rgb = vec![0xee; (width * height * 3) as usize];
        assemble_picture((width, height), &tiles, &mut rgb);
        for y in 0..height {
            for x in 0..width {
                let k = y / TILE_SIZE * tiles_x + x / TILE_SIZE;
                let want = if k % 2 == 1 { clear } else { color(x, y) };
                let i = ((y * width + x) * 3) as usize;
                assert_eq!(rgb[i..i + 3], want, "{x},{y}");
            }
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
