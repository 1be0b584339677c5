//! Stage 5, tiles: the screen cut into [`TILE_SIZE`] squares that threads
//! fill independently. Each tile owns its piece of the color and depth
//! buffers and visits its primitives in submission order — the chunks in
//! order, each chunk's own list for the tile — so the picture is the same
//! bit for bit whatever the number of threads.

use rayon::prelude::*;

use crate::assembly::Chunk;
use crate::binning::Grid;
use crate::framebuffer::{TileBuffer, TilePool};
use crate::raster::line::RasterLine;
use crate::raster::{Plane, RasterTri, TILE_SIZE};

/// Runs `body` on every tile of a `width`×`height` target that `busy`
/// says some primitive touches, in parallel, each on a cleared buffer from
/// `pool`; the other tiles stay blank (`TileBuffer::blank`: not cleared,
/// not drawn). The buffers come back in tile order (row by row), with what
/// `body` returned.
pub fn for_each_tile<R, F>(
    grid: Grid,
    (width, height): (u32, u32),
    pool: &TilePool,
    clear: [u8; 3],
    busy: impl Fn(usize) -> bool + Sync,
    body: F,
) -> Vec<(TileBuffer, Option<R>)>
where
    R: Send,
    F: Fn(usize, &mut TileBuffer) -> R + Sync,
{
    (0..grid.len())
        .into_par_iter()
        .map(|k| {
            let (tx, ty) = (k as u32 % grid.tiles_x, k as u32 / grid.tiles_x);
            let (x0, y0) = (tx * TILE_SIZE, ty * TILE_SIZE);
            let (w, h) = (TILE_SIZE.min(width - x0), TILE_SIZE.min(height - y0));
            if !busy(k) {
                return (TileBuffer::blank(x0, y0, w, h, clear), None);
            }
            let mut tile = pool.take(x0, y0, w, h, clear);
            let r = body(k, &mut tile);
            (tile, Some(r))
        })
        .collect()
}

/// How many triangles ahead of the one being filled [`tris_of`] asks the
/// CPU to fetch.
const PREFETCH_AHEAD: usize = 4;

/// Tile `tile`'s triangles in submission order: ((chunk, index in the
/// chunk), the triangle, its chunk's planes).
#[inline]
pub fn tris_of(
    chunks: &[Chunk],
    tile: usize,
) -> impl Iterator<Item = ((u32, u32), &RasterTri, &[Plane])> {
    chunks.iter().enumerate().flat_map(move |(c, chunk)| {
        let list = chunk.tri_bins.tile(tile);
        list.iter().enumerate().map(move |(j, &i)| {
            // The records of a big frame are far from cache: ask for the
            // one a few places ahead while this one is filled.
            if let Some(&ahead) = list.get(j + PREFETCH_AHEAD) {
                crate::simd::prefetch(&chunk.tris[ahead as usize]);
            }
            (
                (c as u32, i),
                &chunk.tris[i as usize],
                chunk.planes.as_slice(),
            )
        })
    })
}

/// Whether any triangle or wire edge of `chunks` touches tile `tile`.
pub fn busy(chunks: &[Chunk], tile: usize) -> bool {
    chunks
        .iter()
        .any(|c| !c.tri_bins.tile(tile).is_empty() || !c.line_bins.tile(tile).is_empty())
}

/// Tile `tile`'s wire edges in submission order.
#[inline]
pub fn lines_of(chunks: &[Chunk], tile: usize) -> impl Iterator<Item = &RasterLine> {
    chunks.iter().flat_map(move |chunk| {
        chunk
            .line_bins
            .tile(tile)
            .iter()
            .map(move |&i| &chunk.lines[i as usize])
    })
}
