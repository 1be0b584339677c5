//! Stage 5, tiles: the screen cut into [`TILE_SIZE`] squares that threads
//! fill independently. Each tile owns its piece of the color and depth
//! buffers and visits its primitives in submission order — the chunks in
//! order, each chunk's own list for the tile — so the picture is the same
//! bit for bit whatever the number of threads.

use rayon::prelude::*;

use crate::assembly::{assemble, jobs, Chunk, Primitives};
use crate::binning::Grid;
use crate::framebuffer::{tile_rows, write_tile, TileBuffer, TilePool};
use crate::raster::line::RasterLine;
use crate::raster::{Plane, RasterTri, TILE_SIZE};

/// Chunks assembled (and binned) at a time: a frame is drawn in waves of
/// at most this many chunks — assemble a wave, fill every tile it touches,
/// go on with the next — so the memory of the primitives and their bins is
/// bounded by a wave, not by the scene. Each tile keeps its buffers (and
/// the caller's state for it) from wave to wave and visits the waves in
/// order, so the picture does not depend on where the waves are cut.
pub const WAVE: usize = 64;

/// Chunks a wave of a frame of `triangles` triangles holds by default,
/// drawn by `threads` threads. One thread: those of 8 chunks of the
/// biggest size ([`crate::assembly::CHUNK`], 32k triangles), so that a
/// big frame's wave (~4 MB of records and bins) stays in cache from its
/// assembly to its fill, and a small frame is one wave. More threads:
/// [`WAVE`] chunks — each wave ends in a wait for its last tile or
/// chunk, and a small wave covers few tiles, so fewer threads fill it.
/// Measured (session 20, interleaved, min of medians): the 1080p OBJ at
/// 1 thread 124.0 → 114.7 ms (waves of 4: about as 8; 16: between),
/// gouraud_1m 63.4 → 61.5, tiny_2m 68.9 → 67.6; at 2 threads waves of 16
/// were no faster on the OBJ and 8 % slower on tiny_2m (4 and 8 slower
/// still); small and projected in waves of 8 small chunks slower than in
/// one (about 10 %, in the noise of those runs).
pub fn wave_for(triangles: usize, threads: usize) -> usize {
    if threads > 1 {
        return WAVE;
    }
    let chunk = crate::assembly::chunk_size(triangles);
    (8 * crate::assembly::CHUNK).div_ceil(chunk).clamp(8, WAVE)
}

/// The chunks of two waves: the one being filled and the next, being
/// assembled meanwhile. Their buffers are kept from wave to wave and from
/// frame to frame.
#[derive(Default)]
pub struct WaveChunks {
    now: Vec<Chunk>,
    next: Vec<Chunk>,
}

/// The frame's tiles: `draws` assembled ([`assemble`]) wave by wave into
/// `chunks` (their memory reused), and `body` run, in parallel, on every
/// tile that some primitive of the wave touches, with that wave's chunks
/// and the tile's state. A tile touched for the first time gets a cleared
/// buffer from `pool` and the state `open` makes for it; a tile never
/// touched stays blank (`TileBuffer::blank`: not cleared, not drawn).
/// A wave holds `wave` chunks (`usize::MAX`: every chunk in one wave, what
/// a boolean's tile needs: all of its leaves at once). The buffers come back in tile order
/// (row by row), with their states.
#[allow(clippy::too_many_arguments)]
pub fn draw_waves<P, S>(
    draws: &[P],
    size: (u32, u32),
    chunks: &mut WaveChunks,
    pool: &TilePool,
    clear: [u8; 3],
    wave: usize,
    open: impl Fn(&mut TileBuffer) -> S + Sync,
    body: impl Fn(usize, &mut TileBuffer, &mut S, &[Chunk]) + Sync,
) -> Vec<(TileBuffer, Option<S>)>
where
    P: Primitives,
    S: Send,
{
    draw_waves_into(draws, size, chunks, pool, clear, wave, open, body, None)
}

/// [`draw_waves`], and with `picture` (`width × height` RGB bytes, top row
/// first) each tile written into it as RGB (`framebuffer::write_tile`) by
/// the thread that filled it, right after its part of the last wave (its
/// color still in cache); a tile never touched is written as `clear`.
/// A tile written gives its buffer back to `pool` at once, so that the
/// next tile that thread opens reuses memory still in cache (a frame of
/// one wave clears and fills a few buffers, not one per tile): the caller
/// gets [`TileBuffer::blank`] ones in their place, with the tiles'
/// states. So a caller must not want the buffers after the last wave.
#[allow(clippy::too_many_arguments)]
pub fn draw_waves_into<P, S>(
    draws: &[P],
    (width, height): (u32, u32),
    chunks: &mut WaveChunks,
    pool: &TilePool,
    clear: [u8; 3],
    wave: usize,
    open: impl Fn(&mut TileBuffer) -> S + Sync,
    body: impl Fn(usize, &mut TileBuffer, &mut S, &[Chunk]) + Sync,
    mut picture: Option<&mut [u8]>,
) -> Vec<(TileBuffer, Option<S>)>
where
    P: Primitives,
    S: Send,
{
    let grid = Grid::new(width, height);
    let place = |k: usize| {
        let (tx, ty) = (k as u32 % grid.tiles_x, k as u32 / grid.tiles_x);
        let (x0, y0) = (tx * TILE_SIZE, ty * TILE_SIZE);
        (
            x0,
            y0,
            TILE_SIZE.min(width - x0),
            TILE_SIZE.min(height - y0),
        )
    };
    let jobs = jobs(draws);
    let wave = wave.clamp(1, jobs.len().max(1));
    let mut tiles: Vec<Option<(TileBuffer, S)>> = (0..grid.len()).map(|_| None).collect();
    let waves: Vec<_> = jobs.chunks(wave).collect();
    let WaveChunks { now, next } = chunks;
    if let Some(first) = waves.first() {
        assemble(draws, first, (width, height), now);
    }
    let ts = TILE_SIZE as usize;
    for (w, jobs) in waves.iter().enumerate() {
        let chunks = &now[..jobs.len()];
        let fill = |k: usize, slot: &mut Option<(TileBuffer, S)>| {
            if !busy(chunks, k) {
                return;
            }
            let (tile, state) = slot.get_or_insert_with(|| {
                let (x0, y0, w, h) = place(k);
                let mut tile = pool.take(x0, y0, w, h, clear);
                let state = open(&mut tile);
                (tile, state)
            });
            body(k, tile, state, chunks);
        };
        let out = match w + 1 == waves.len() {
            true => picture.take(),
            false => None,
        };
        // Every tile its own unit of work (`with_max_len(1)`): rayon
        // otherwise cuts the tiles into a few ranges, each filled by one
        // thread from start to end, and a range holding the busy tiles
        // leaves the other thread idle (in a small scene, half the fill).
        // The tiles filled with this wave while the next is assembled: the
        // fill of a wave is unbalanced (its triangles, in submission
        // order, often cover a few tiles), the assembly fills the gaps.
        rayon::join(
            || match out {
                // Only the tiles the wave touches are handed to rayon: a
                // loop over every tile cuts as many jobs, each wave.
                None => {
                    let busy_tiles: Vec<(usize, &mut Option<(TileBuffer, S)>)> = tiles
                        .iter_mut()
                        .enumerate()
                        .filter(|(k, _)| busy(chunks, *k))
                        .collect();
                    busy_tiles
                        .into_par_iter()
                        .with_max_len(1)
                        .for_each(|(k, slot)| fill(k, slot))
                }
                Some(out) => {
                    let mut rows = tile_rows(out, (width, height));
                    tiles
                        .par_iter_mut()
                        .zip(rows.par_chunks_mut(ts))
                        .enumerate()
                        .with_max_len(1)
                        .for_each(|(k, (slot, rows))| {
                            fill(k, slot);
                            write_tile(rows, slot.as_ref().map(|(t, _)| t), clear);
                            if let Some((tile, _)) = slot {
                                let (x0, y0, w, h) = place(k);
                                let blank = TileBuffer::blank(x0, y0, w, h, clear);
                                pool.give_back_one(std::mem::replace(tile, blank));
                            }
                        })
                }
            },
            || {
                if let Some(jobs) = waves.get(w + 1) {
                    assemble(draws, jobs, (width, height), next);
                }
            },
        );
        std::mem::swap(now, next);
    }
    // No wave (nothing to draw): every tile is the background.
    if let Some(out) = picture {
        tile_rows(out, (width, height))
            .par_chunks_mut(ts)
            .for_each(|rows| write_tile(rows, None, clear));
    }
    tiles
        .into_iter()
        .enumerate()
        .map(|(k, slot)| match slot {
            Some((tile, state)) => (tile, Some(state)),
            None => {
                let (x0, y0, w, h) = place(k);
                (TileBuffer::blank(x0, y0, w, h, clear), None)
            }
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
) -> impl Iterator<Item = ((u32, u32), RasterTri<'_>, &[Plane])> {
    chunks.iter().enumerate().flat_map(move |(c, chunk)| {
        let mut list = chunk.tri_bins.tile(tile);
        std::iter::from_fn(move || {
            let i = next_prefetched(&mut list, chunk)?;
            Some(((c as u32, i), chunk.tri(i), chunk.planes.as_slice()))
        })
    })
}

/// [`tris_of`] as a loop calling `f`, for a caller compiled per SIMD
/// variant: everything here is inlined into it (`Iterator::for_each`
/// calls `f` through a closure of its own, compiled apart for the
/// baseline), `f` too where it is an `#[inline(always)]` closure.
#[inline(always)]
pub fn for_each_tri(chunks: &[Chunk], tile: usize, mut f: impl FnMut(&RasterTri, &[Plane])) {
    for chunk in chunks {
        let mut list = chunk.tri_bins.tile(tile);
        while let Some(i) = next_prefetched(&mut list, chunk) {
            f(&chunk.tri(i), &chunk.planes);
        }
    }
}

/// The next triangle of a chunk's list for a tile, with the record a few
/// places ahead asked for: the records of a big frame are far from cache.
#[inline(always)]
fn next_prefetched(list: &mut crate::binning::TileList, chunk: &Chunk) -> Option<u32> {
    let i = list.next()?;
    if let Some(ahead) = list.ahead(PREFETCH_AHEAD - 1) {
        crate::simd::prefetch(&chunk.tris[ahead as usize]);
    }
    Some(i)
}

/// Whether any triangle or wire edge of `chunks` touches tile `tile`.
pub fn busy(chunks: &[Chunk], tile: usize) -> bool {
    chunks
        .iter()
        .any(|c| !c.tri_bins.is_empty_at(tile) || !c.line_bins.is_empty_at(tile))
}

/// Tile `tile`'s wire edges in submission order.
#[inline]
pub fn lines_of(chunks: &[Chunk], tile: usize) -> impl Iterator<Item = &RasterLine> {
    chunks.iter().flat_map(move |chunk| {
        chunk
            .line_bins
            .tile(tile)
            .map(move |i| &chunk.lines[i as usize])
    })
}
