//! Stage 5, tiles: the screen cut into [`TILE_SIZE`] squares that threads
//! fill independently. Each tile owns its piece of the color and depth
//! buffers and visits its primitives in submission order — the chunks in
//! order, each chunk's own list for the tile — so the picture is the same
//! bit for bit whatever the number of threads.

use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Condvar, Mutex, MutexGuard, RwLock, RwLockReadGuard, RwLockWriteGuard};

use crate::assembly::{assemble_job, jobs, Chunk, Primitives};
use crate::binning::Grid;
use crate::framebuffer::{tile_rows, write_tile, TileBuffer, TilePool};
use crate::raster::line::RasterLine;
use crate::raster::{Plane, RasterTri, TILE_SIZE};
use crate::waves::{Schedule, Task};

/// Chunks a wave holds at most: a frame is drawn in waves — each
/// assembled (and binned), then every tile it touches filled, a few
/// waves in flight at once ([`crate::waves`]) — so the memory of the
/// primitives and their bins is bounded by the waves in flight, not by
/// the scene. Each tile keeps its buffers (and
/// the caller's state for it) from wave to wave and visits the waves in
/// order, so the picture does not depend on where the waves are cut.
pub const WAVE: usize = 64;

/// Chunks a wave of a frame of `triangles` triangles holds by default:
/// those of 8 chunks of the biggest size (8 × [`crate::assembly::CHUNK`]
/// = 32k triangles), so that a big frame's wave (~3 MB of records and
/// bins) stays in its worker's cache from its assembly to its fill; a
/// small frame is one wave. The same at any thread count (the picture
/// does not depend on it anyway). Measured, at 1 thread (session 20,
/// interleaved, min of medians): the 1080p OBJ 124.0 → 114.7 ms against
/// waves of [`WAVE`] (waves of 4: about as 8; 16: between), gouraud_1m
/// 63.4 → 61.5, tiny_2m 68.9 → 67.6; small and projected in waves of 8
/// small chunks slower than in one (about 10 %). At 2 threads see
/// [`crate::waves`].
pub fn wave_for(triangles: usize) -> usize {
    let chunk = crate::assembly::chunk_size(triangles);
    (8 * crate::assembly::CHUNK).div_ceil(chunk).clamp(8, WAVE)
}

/// Waves in flight at once for `workers` workers ([`crate::waves`]): two
/// each (one being filled, the next assembled meanwhile), at most
/// [`RING_MAX`]; one for a single worker, whose next wave then reuses the
/// buffers it just read, still in cache. Measured (session 21,
/// interleaved, 1080p OBJ): 1 thread, 4 slots 6 % slower than 1 or 2; 2
/// threads, 4 slots a little faster than 2, 3 or 6 (within the noise).
pub fn ring_for(workers: usize) -> usize {
    match workers {
        0 | 1 => 1,
        n => (2 * n).min(RING_MAX),
    }
}

/// Waves in flight at most, whatever the threads: each slot keeps up to
/// a wave's chunks (~3 MB for a dense mesh) from frame to frame. With
/// more threads than half of it, some workers own no wave of their own
/// and fill or take others' (`waves::Schedule::next_task`).
pub const RING_MAX: usize = 8;

/// The chunk buffers of a frame's waves in flight: one slot a wave, kept
/// from wave to wave and from frame to frame.
#[derive(Default)]
pub struct WaveChunks {
    slots: Vec<Vec<Chunk>>,
}

/// The frame's tiles: `draws` assembled ([`assemble_job`]) wave by wave
/// into `chunks` (their memory reused), and `body` run on every tile that
/// some primitive of a wave touches, with that wave's chunks and the
/// tile's state; the threads share the work as [`crate::waves`] says. A
/// tile touched for the first time gets a cleared buffer from `pool` and
/// the state `open` makes for it; a tile never touched stays blank
/// (`TileBuffer::blank`: not cleared, not drawn). A wave holds `wave`
/// chunks (`usize::MAX`: every chunk in one wave, what a boolean's tile
/// needs: all of its leaves at once). The buffers come back in tile order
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

/// A tile's buffer and state, once a wave touched it.
type Slot<S> = Mutex<Option<(TileBuffer, S)>>;

/// [`draw_waves`], and with `picture` (`width × height` RGB bytes, top row
/// first) each tile written into it as RGB (`framebuffer::write_tile`)
/// once its last fill is done; a tile never touched is written as
/// `clear`. A tile written gives its buffer back to `pool` at once, so
/// that the next tile opened reuses memory still in cache: the caller
/// gets [`TileBuffer::blank`] ones in their place, with the tiles'
/// states. So a caller must not want the buffers after the last wave.
/// Must run inside the renderer's thread pool: its threads are the
/// workers.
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
    picture: Option<&mut [u8]>,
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
    let waves: Vec<_> = jobs.chunks(wave).collect();
    if waves.len() <= 1 {
        let jobs = waves.first().copied().unwrap_or_default();
        let tiles = one_wave(
            draws,
            jobs,
            (width, height),
            chunks,
            pool,
            clear,
            &open,
            &body,
            picture,
        );
        return close_tiles(tiles.into_iter(), place, clear);
    }
    let write = picture.is_some();
    let workers = rayon::current_num_threads();
    let ring = ring_for(workers);
    let schedule = Schedule::new(waves.len(), grid.len(), ring, workers, write);
    let ring = schedule.ring();
    if chunks.slots.len() < ring {
        chunks.slots.resize_with(ring, Vec::new);
    }
    for slot in &mut chunks.slots[..ring] {
        if slot.len() < wave {
            slot.resize_with(wave, Chunk::default);
        }
    }
    let slots: Vec<RwLock<Vec<Chunk>>> = chunks.slots.drain(..ring).map(RwLock::new).collect();
    let tiles: Vec<Slot<S>> = (0..grid.len()).map(|_| Mutex::new(None)).collect();
    let ts = TILE_SIZE as usize;
    let mut rows = picture.map(|out| tile_rows(out, (width, height)));
    let rows: Vec<Mutex<&mut [&mut [u8]]>> = match &mut rows {
        Some(rows) => rows.chunks_mut(ts).map(Mutex::new).collect(),
        None => Vec::new(),
    };
    // A tile into the picture, its buffer back to the pool.
    let write_out = |k: usize, slot: &mut Option<(TileBuffer, S)>| {
        write_tile(&mut lock(&rows[k]), slot.as_ref().map(|(t, _)| t), clear);
        if let Some((tile, _)) = slot {
            let (x0, y0, w, h) = place(k);
            let blank = TileBuffer::blank(x0, y0, w, h, clear);
            pool.give_back_one(std::mem::replace(tile, blank));
        }
    };
    let shared = Shared {
        state: Mutex::new((schedule, 0)),
        wake: Condvar::new(),
        epoch: AtomicUsize::new(0),
    };
    let run = |task: Task| match task {
        Task::Assemble { wave: w } => {
            let mut slot = write_lock(&slots[w % ring]);
            for (chunk, (d, range)) in slot.iter_mut().zip(waves[w]) {
                assemble_job(draws, *d, range.clone(), (width, height), chunk);
            }
        }
        Task::Fill {
            wave: w,
            tile: k,
            last,
        } => {
            let chunks = read_lock(&slots[w % ring]);
            let chunks = &chunks[..waves[w].len()];
            let mut slot = lock(&tiles[k]);
            let (tile, state) = slot.get_or_insert_with(|| {
                let (x0, y0, w, h) = place(k);
                let mut tile = pool.take(x0, y0, w, h, clear);
                let state = open(&mut tile);
                (tile, state)
            });
            body(k, tile, state, chunks);
            if last {
                write_out(k, &mut slot);
            }
        }
        Task::Write { tiles: ks, count } => {
            for &k in &ks[..count] {
                write_out(k as usize, &mut lock(&tiles[k as usize]));
            }
        }
    };
    let busy_tiles = |w: usize| -> Vec<u32> {
        let chunks = read_lock(&slots[w % ring]);
        let mut busy = vec![false; grid.len()];
        for c in &chunks[..waves[w].len()] {
            c.tri_bins.mark_busy(&mut busy);
            c.line_bins.mark_busy(&mut busy);
        }
        (0..grid.len() as u32)
            .filter(|&k| busy[k as usize])
            .collect()
    };
    // A worker is known by its thread's index in the pool, as the vertex
    // stage's runs were (`vertex::RunOwners`): wave w's vertices were made
    // by the thread that assembles it.
    let worker = || {
        let id = rayon::current_thread_index().unwrap_or(0) % workers;
        work(id, &shared, &run, &busy_tiles)
    };
    rayon::scope(|s| {
        for _ in 1..workers {
            s.spawn(|_| worker());
        }
        worker();
    });
    chunks.slots.splice(
        0..0,
        slots
            .into_iter()
            .map(|s| s.into_inner().unwrap_or_else(|e| e.into_inner())),
    );
    let tiles = tiles
        .into_iter()
        .map(|slot| slot.into_inner().unwrap_or_else(|e| e.into_inner()));
    close_tiles(tiles, place, clear)
}

/// The tiles as [`draw_waves_into`] gives them back: a tile never opened
/// as a blank buffer.
fn close_tiles<S>(
    tiles: impl Iterator<Item = Option<(TileBuffer, S)>>,
    place: impl Fn(usize) -> (u32, u32, u32, u32),
    clear: [u8; 3],
) -> Vec<(TileBuffer, Option<S>)> {
    tiles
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

/// [`draw_waves_into`] for a frame of one wave (every small frame): no
/// pipeline to schedule, so no schedule's workers (dearer to start and
/// to end): its chunks assembled ([`assemble_wave`]), then each tile
/// filled and, with `picture`, written at once (its color in cache) and
/// its buffer given back to `pool`, each first by its own thread
/// ([`tile_owner`]; the others' left over taken from the end by whoever
/// is free, `waves::for_each_owned`). Without `picture` (the tiles kept
/// whole for the caller), a rayon loop, a tile a unit of work.
#[allow(clippy::too_many_arguments)]
fn one_wave<P, S>(
    draws: &[P],
    jobs: &[(usize, std::ops::Range<usize>)],
    (width, height): (u32, u32),
    chunks: &mut WaveChunks,
    pool: &TilePool,
    clear: [u8; 3],
    open: &(impl Fn(&mut TileBuffer) -> S + Sync),
    body: &(impl Fn(usize, &mut TileBuffer, &mut S, &[Chunk]) + Sync),
    picture: Option<&mut [u8]>,
) -> Vec<Option<(TileBuffer, S)>>
where
    P: Primitives,
    S: Send,
{
    let grid = Grid::new(width, height);
    if chunks.slots.is_empty() {
        chunks.slots.push(Vec::new());
    }
    let slot = &mut chunks.slots[0];
    if slot.len() < jobs.len() {
        slot.resize_with(jobs.len(), Chunk::default);
    }
    assemble_wave(draws, jobs, (width, height), &mut slot[..jobs.len()]);
    let chunks = &slot[..jobs.len()];
    let fill = |k: usize, slot: &mut Option<(TileBuffer, S)>| {
        if !busy(chunks, k) {
            return;
        }
        let (tile, state) = slot.get_or_insert_with(|| {
            let (tx, ty) = (k as u32 % grid.tiles_x, k as u32 / grid.tiles_x);
            let (x0, y0) = (tx * TILE_SIZE, ty * TILE_SIZE);
            let (w, h) = (TILE_SIZE.min(width - x0), TILE_SIZE.min(height - y0));
            let mut tile = pool.take(x0, y0, w, h, clear);
            let state = open(&mut tile);
            (tile, state)
        });
        body(k, tile, state, chunks);
    };
    let mut tiles: Vec<Option<(TileBuffer, S)>> = (0..grid.len()).map(|_| None).collect();
    match picture {
        // Each tile its own unit of work (`with_max_len(1)`): rayon
        // otherwise cuts them into a few ranges, each run by one thread
        // from start to end, and a range holding the busy tiles leaves the
        // other thread idle.
        None => tiles
            .par_iter_mut()
            .enumerate()
            .with_max_len(1)
            .for_each(|(k, slot)| fill(k, slot)),
        Some(out) => {
            let mut rows = tile_rows(out, (width, height));
            let items: Vec<_> = tiles
                .iter_mut()
                .zip(rows.chunks_mut(TILE_SIZE as usize))
                .collect();
            crate::waves::for_each_owned(
                items,
                |k| tile_owner(k, grid.tiles_x as usize, rayon::current_num_threads()),
                |k, (slot, rows)| {
                    fill(k, slot);
                    write_tile(rows, slot.as_ref().map(|(t, _)| t), clear);
                    if let Some((tile, _)) = slot {
                        let blank =
                            TileBuffer::blank(tile.x0, tile.y0, tile.width, tile.height, clear);
                        pool.give_back_one(std::mem::replace(tile, blank));
                    }
                },
            )
        }
    }
    tiles
}

/// The chunks of a frame of one wave (`one_wave`), chunk j first by
/// its own thread (`waves::owner`, the same from frame to frame: its
/// buffers stay in that core's cache), the others' left over by whoever
/// is free. Apart from `one_wave` (not inlined into it): there, the same
/// loop changed how the fill kernels compiled (+0.6 % instructions on
/// small at 1 thread).
#[inline(never)]
fn assemble_wave<P: Primitives>(
    draws: &[P],
    jobs: &[(usize, std::ops::Range<usize>)],
    size: (u32, u32),
    chunks: &mut [Chunk],
) {
    let workers = rayon::current_num_threads();
    crate::waves::for_each_owned(
        chunks.iter_mut().zip(jobs).collect(),
        |j| crate::waves::owner(j, workers),
        |_, (chunk, (d, range))| assemble_job(draws, *d, range.clone(), size, chunk),
    );
}

/// The thread that fills and writes tile `k` of a frame of one wave
/// (`one_wave`) when it can, `tiles_x` tiles a row: rows of tiles dealt
/// in turn (a receding plane's busy rows shared out), the same from frame
/// to frame, so that the tile's part of the picture stays in that core's
/// cache. Handed to whichever thread was free, half of a 640×480
/// picture's lines came from the other core each frame (hill_pixmap at 2
/// threads, perf: writing the tiles out took 4 times the CPU time of 1
/// thread).
fn tile_owner(k: usize, tiles_x: usize, workers: usize) -> usize {
    (k / tiles_x.max(1)) % workers.max(1)
}

/// A frame's schedule shared by its workers.
struct Shared {
    /// The schedule, and how many workers sleep on `wake`.
    state: Mutex<(Schedule, usize)>,
    wake: Condvar,
    /// Bumped (under the lock) whenever a task ends: a waiting worker
    /// watches it.
    epoch: AtomicUsize,
}

/// Checks of `Shared::epoch` a worker spins for before it sleeps: a
/// frame's tasks are short, and waking a sleeping thread costs more (in
/// a VM, tens of microseconds).
const SPINS: usize = 2000;

/// One worker of a frame: runs the tasks the schedule hands out until the
/// frame is done, waiting only while another worker runs a task (first
/// spinning, then asleep). A task that panics aborts the schedule, so
/// that the others stop too (the panic goes on to the caller).
fn work(
    id: usize,
    shared: &Shared,
    run: &(impl Fn(Task) + Sync),
    busy_tiles: &(impl Fn(usize) -> Vec<u32> + Sync),
) {
    struct Abort<'a>(&'a Shared);
    impl Drop for Abort<'_> {
        fn drop(&mut self) {
            if std::thread::panicking() {
                // All under the lock, as every other change: a worker
                // checking the epoch under it cannot miss this one.
                let mut s = lock(&self.0.state);
                s.0.abort();
                self.0.epoch.fetch_add(1, Ordering::Release);
                self.0.wake.notify_all();
                drop(s);
            }
        }
    }
    let _abort = Abort(shared);
    let mut s = lock(&shared.state);
    loop {
        if let Some(task) = s.0.next_task(id) {
            drop(s);
            run(task);
            let assembled = match task {
                Task::Assemble { wave } => Some((wave, busy_tiles(wave))),
                _ => None,
            };
            s = lock(&shared.state);
            s.0.finish(task);
            if let Some((wave, busy)) = assembled {
                s.0.assembled(wave, busy);
            }
            shared.epoch.fetch_add(1, Ordering::Release);
            if s.1 > 0 {
                shared.wake.notify_all();
            }
            continue;
        }
        if s.0.done() {
            return;
        }
        assert!(s.0.running() > 0, "the frame's schedule is stuck");
        let seen = shared.epoch.load(Ordering::Acquire);
        drop(s);
        for i in 1..=SPINS {
            if shared.epoch.load(Ordering::Acquire) != seen {
                break;
            }
            match i % 256 {
                0 => std::thread::yield_now(),
                _ => std::hint::spin_loop(),
            }
        }
        s = lock(&shared.state);
        if shared.epoch.load(Ordering::Acquire) == seen {
            s.1 += 1;
            s = shared
                .wake
                .wait_while(s, |s| {
                    shared.epoch.load(Ordering::Acquire) == seen && !s.0.done()
                })
                .unwrap_or_else(|e| e.into_inner());
            s.1 -= 1;
        }
    }
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

fn read_lock<T>(m: &RwLock<T>) -> RwLockReadGuard<'_, T> {
    m.read().unwrap_or_else(|e| e.into_inner())
}

fn write_lock<T>(m: &RwLock<T>) -> RwLockWriteGuard<'_, T> {
    m.write().unwrap_or_else(|e| e.into_inner())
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

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use glam::{DMat4, Mat4, Vec4};
    use tiler_scene::{Material, Mesh, Shape};

    use super::*;
    use crate::assembly::Facing;
    use crate::shadow::buffer::DepthDraw;

    /// `n`×`n` quads over the whole view, in rows.
    fn quads(n: u32) -> Shape {
        let at = |i: u32| -1.0 + 2.0 * i as f32 / n as f32;
        let positions: Vec<Vec4> = (0..=n)
            .flat_map(|y| (0..=n).map(move |x| Vec4::new(at(x), at(y), 0.0, 1.0)))
            .collect();
        let v = |x: u32, y: u32| y * (n + 1) + x;
        let triangles = (0..n)
            .flat_map(|y| {
                (0..n).flat_map(move |x| {
                    let (a, b, c, d) = (v(x, y), v(x + 1, y), v(x + 1, y + 1), v(x, y + 1));
                    [[a, b, c], [a, c, d]]
                })
            })
            .collect();
        let mesh = Mesh {
            normals: vec![glam::Vec3::Z; positions.len()],
            texcoords: vec![glam::Vec2::ZERO; positions.len()],
            positions,
            triangles,
        };
        Shape::new("quads", Arc::new(mesh), Mat4::IDENTITY, Material::default())
    }

    /// Each tile's triangles (draw, triangle) as the waves gave them, in
    /// order, for `size`×`size`.
    fn seen(shapes: &[Shape], size: u32, wave: usize) -> Vec<Vec<(u32, u32)>> {
        let draws: Vec<DepthDraw> = shapes
            .iter()
            .map(|s| DepthDraw::new(s, DMat4::IDENTITY, size, Facing::Ignored))
            .collect();
        let (mut chunks, pool) = (WaveChunks::default(), TilePool::default());
        let open = |_: &mut TileBuffer| Vec::new();
        let body = |k, _: &mut TileBuffer, seen: &mut Vec<(u32, u32)>, chunks: &[Chunk]| {
            seen.extend(tris_of(chunks, k).map(|(_, t, _)| (t.draw, t.info.triangle)));
        };
        let tiles = draw_waves(
            &draws,
            (size, size),
            &mut chunks,
            &pool,
            [0; 3],
            wave,
            open,
            body,
        );
        tiles
            .into_iter()
            .map(|(_, s)| s.unwrap_or_default())
            .collect()
    }

    fn pool(threads: usize) -> rayon::ThreadPool {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
    }

    #[test]
    fn every_tile_sees_its_triangles_in_order_whatever_the_waves_and_threads() {
        // 3 draws of 2 × 40² triangles: 16 chunks of 600 (`chunk_size`),
        // over 5 × 5 tiles.
        let shapes: Vec<Shape> = (0..3).map(|_| quads(40)).collect();
        let want = pool(1).install(|| seen(&shapes, 300, usize::MAX));
        assert!(want.iter().all(|s| !s.is_empty()));
        for threads in [1, 2, 3] {
            for wave in [1, 2, 5] {
                let got = pool(threads).install(|| seen(&shapes, 300, wave));
                assert_eq!(got, want, "{threads} threads, waves of {wave}");
            }
        }
    }

    #[test]
    fn waves_in_flight_grow_with_the_threads_up_to_a_bound() {
        let rings: Vec<usize> = [0, 1, 2, 3, 4, 64].map(ring_for).to_vec();
        assert_eq!(rings, [1, 1, 4, 6, 8, RING_MAX]);
    }

    #[test]
    fn a_panicking_fill_reaches_the_caller_and_stops_every_worker() {
        let shapes: Vec<Shape> = (0..3).map(|_| quads(40)).collect();
        let draws: Vec<DepthDraw> = shapes
            .iter()
            .map(|s| DepthDraw::new(s, DMat4::IDENTITY, 300, Facing::Ignored))
            .collect();
        let run = std::panic::AssertUnwindSafe(|| {
            pool(2).install(|| {
                let (mut chunks, tiles) = (WaveChunks::default(), TilePool::default());
                let body = |k, _: &mut TileBuffer, _: &mut (), _: &[Chunk]| assert!(k != 7);
                draw_waves(
                    &draws,
                    (300, 300),
                    &mut chunks,
                    &tiles,
                    [0; 3],
                    1,
                    |_| (),
                    body,
                )
            })
        });
        assert!(std::panic::catch_unwind(run).is_err());
    }
}
