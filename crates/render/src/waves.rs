//! The order of a frame's work between its threads: which wave to
//! assemble, which tile to fill with which wave, which tiles to write
//! into the picture — a state machine without threads of its own, driven
//! by `tiles::draw_waves_into`'s workers under one lock.
//!
//! A frame of several waves (`tiles::wave_for`) keeps up to `ring` of
//! them in flight, each in its own slot of chunk buffers. A wave is
//! assembled by one worker; once it and every earlier wave are
//! assembled, it is *published*: each tile it touches gets a fill of it,
//! run as soon as that tile has finished its fills of the earlier waves.
//! A slot is reused once every fill of its wave is done. So a tile sees
//! the waves in order (the picture does not depend on the threads), and
//! no worker waits at the end of a wave for another's last tile: it fills
//! another tile, or assembles a later wave.
//!
//! Each worker keeps to its own data where it can ([`Schedule::next_task`]):
//! it fills the waves it assembled, and wave `w` goes to worker
//! `w % workers`, so a slot's buffers stay with one worker from frame to
//! frame. On the machine this was measured on (2 vCPUs of a VM), data
//! made on one vCPU costs up to half as much again to read or to
//! overwrite on the other, even 32 MB of it (far more than a core's
//! cache); two 1-thread renders side by side did not slow each other,
//! one 2-thread render's memory-bound stages took 40–90 % more CPU time
//! than at 1 thread.
//!
//! The alternative it replaced: each wave's fill joined with the next
//! wave's assembly (`rayon::join`), a wait per wave, and the chunks and
//! tiles handed to whichever thread was free. Small waves kept the
//! records in cache at 1 thread, but at 2 threads their waits cost more
//! than the cache won, so waves were 64 chunks (~25 MB for a dense mesh)
//! streamed through memory. A frame of one wave (every small frame) has
//! nothing to pipeline and no schedule: its chunks, then its tiles, each
//! first on its own thread ([`for_each_owned`]), the rest on whoever is
//! free.
//!
//! Whoever waits (nothing to hand out, the frame not done) waits only on
//! tasks another worker is running: no task waits on anything, so every
//! wait ends ([`Schedule::running`]).

use std::collections::VecDeque;

/// The worker that assembles wave `wave` of a frame drawn by `workers`
/// workers when it can (and fills it): `wave % workers`. The vertex stage
/// makes a wave's vertices on the same one (`vertex::RunOwners`).
pub fn owner(wave: usize, workers: usize) -> usize {
    wave % workers.max(1)
}

/// Runs `body` on every item of `runs`, in parallel over the pool's
/// threads: each thread first the items `owner` gives it (by its index in
/// the pool; an owner no thread has is nobody's), in order, then
/// whatever is left, from the end (alone, every item in order). With an
/// owner that stays the same from frame to frame, an item's data stays in
/// one core's cache: the vertex stage's runs (`vertex::RunOwners`), a
/// frame of one wave's chunks (`owner`) and tiles (`tiles::tile_owner`).
/// Must run inside the pool; `body` must not call back into rayon.
pub fn for_each_owned<R: Send>(
    runs: Vec<R>,
    owner: impl Fn(usize) -> usize + Sync,
    body: impl Fn(usize, R) + Sync,
) {
    let workers = rayon::current_num_threads().max(1);
    if workers == 1 {
        // Alone: every item in order, without the locks.
        for (i, r) in runs.into_iter().enumerate() {
            body(i, r);
        }
        return;
    }
    let slots: Vec<std::sync::Mutex<Option<R>>> = runs
        .into_iter()
        .map(|r| std::sync::Mutex::new(Some(r)))
        .collect();
    let take = |i: usize| slots[i].lock().unwrap_or_else(|e| e.into_inner()).take();
    let worker = || {
        let me = rayon::current_thread_index().unwrap_or(0) % workers;
        for i in (0..slots.len()).filter(|&i| owner(i) == me) {
            if let Some(r) = take(i) {
                body(i, r);
            }
        }
        for i in (0..slots.len()).rev() {
            if let Some(r) = take(i) {
                body(i, r);
            }
        }
    };
    rayon::scope(|s| {
        for _ in 1..workers {
            s.spawn(|_| worker());
        }
        worker();
    });
}

/// One unit of a frame's work.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Task {
    /// Assemble wave `wave`'s chunks (into slot `wave % ring`).
    Assemble { wave: usize },
    /// Fill tile `tile` with wave `wave`'s chunks; `last`: no later wave
    /// touches it, write it into the picture after (its color in cache).
    Fill {
        wave: usize,
        tile: usize,
        last: bool,
    },
    /// Write the tiles `tiles[..count]` into the picture: every fill of
    /// them is done (a tile no wave touched is the background).
    Write { tiles: [u32; WRITES], count: usize },
}

/// Tiles at most in one [`Task::Write`]: a write of a tile is short.
pub const WRITES: usize = 8;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum TileAt {
    /// No fill of it queued or running.
    Idle,
    /// A fill of it in `ready`.
    Queued,
    /// A fill of it running.
    Running,
}

/// The state of a frame's work (see the module's doc).
pub struct Schedule {
    waves: usize,
    ring: usize,
    workers: usize,
    /// Whether tiles are written into a picture at the end.
    write: bool,
    /// Per wave, the worker that assembles it (once handed out).
    assembler: Vec<Option<usize>>,
    /// Per wave, once assembled: the tiles it touches.
    busy_tiles: Vec<Option<Vec<u32>>>,
    /// Waves published: every wave below is assembled and its fills known.
    published: usize,
    /// Per wave, fills not yet done.
    unfilled: Vec<usize>,
    /// Waves completely filled: every wave below (their slots are free).
    filled: usize,
    /// Per slot, per tile: whether the slot's wave touches the tile.
    busy: Vec<Vec<bool>>,
    tiles: Vec<TileAt>,
    /// Per worker, the fills that may run now of the waves it assembled,
    /// in the order they became ready.
    ready: Vec<VecDeque<(usize, usize)>>,
    writes: Vec<usize>,
    written: usize,
    /// Every wave published (the tiles idle then were put in `writes`).
    all_published: bool,
    /// Tasks handed out and not yet finished.
    running: usize,
    /// A task panicked: nothing more is handed out.
    aborted: bool,
}

impl Schedule {
    /// The schedule of `waves` waves over `tiles` tiles and `workers`
    /// workers, at most `ring` waves in flight; `write`: the tiles are
    /// written at the end.
    pub fn new(waves: usize, tiles: usize, ring: usize, workers: usize, write: bool) -> Schedule {
        let ring = ring.clamp(1, waves.max(1));
        let workers = workers.max(1);
        let mut s = Schedule {
            waves,
            ring,
            workers,
            write,
            assembler: vec![None; waves],
            busy_tiles: (0..waves).map(|_| None).collect(),
            published: 0,
            unfilled: vec![0; waves],
            filled: 0,
            busy: vec![vec![false; tiles]; ring],
            tiles: vec![TileAt::Idle; tiles],
            ready: vec![VecDeque::new(); workers],
            writes: Vec::new(),
            written: 0,
            all_published: false,
            running: 0,
            aborted: false,
        };
        // A frame of no wave: every tile is written at once.
        s.publish();
        s
    }

    /// The number of slots of chunk buffers the frame uses.
    pub fn ring(&self) -> usize {
        self.ring
    }

    /// The next task for worker `worker` (below the `workers` given to
    /// [`Schedule::new`]), if one may run now. Each worker keeps to its
    /// own data where it can: a wave's fills go to the worker that
    /// assembled it (its records are in that core's cache), and wave `w`
    /// is assembled by worker `w % workers` (so a slot's buffers stay
    /// with one worker). In order: its own fills (they free slots), its
    /// own next wave if its slot is free, another wave whose slot is
    /// free, another worker's fill, the writes.
    pub fn next_task(&mut self, worker: usize) -> Option<Task> {
        if self.aborted {
            return None;
        }
        let task = if let Some(fill) = self.ready[worker].pop_front() {
            self.fill(fill)
        } else if let Some(wave) = self.free_wave(|w| owner(w, self.workers) == worker) {
            self.assembler[wave] = Some(worker);
            Task::Assemble { wave }
        } else if let Some(wave) = self.free_wave(|_| true) {
            self.assembler[wave] = Some(worker);
            Task::Assemble { wave }
        } else if let Some(fill) = self.ready.iter_mut().find_map(|r| r.pop_front()) {
            self.fill(fill)
        } else if !self.writes.is_empty() {
            let mut tiles = [0; WRITES];
            let count = self.writes.len().min(WRITES);
            for (t, k) in tiles
                .iter_mut()
                .zip(self.writes.drain(self.writes.len() - count..))
            {
                *t = k as u32;
            }
            Task::Write { tiles, count }
        } else {
            return None;
        };
        self.running += 1;
        Some(task)
    }

    /// The first wave not handed out whose slot is free, of those `mine`
    /// accepts.
    fn free_wave(&self, mine: impl Fn(usize) -> bool) -> Option<usize> {
        let end = self.waves.min(self.filled + self.ring);
        (self.filled..end).find(|&w| self.assembler[w].is_none() && mine(w))
    }

    fn fill(&mut self, (wave, tile): (usize, usize)) -> Task {
        self.tiles[tile] = TileAt::Running;
        let last = self.write && self.all_published && self.later(wave, tile).is_none();
        Task::Fill { wave, tile, last }
    }

    /// Task `task` is done. For an assembly, the task is not over until
    /// the caller says which tiles the wave touches
    /// ([`Schedule::assembled`]).
    pub fn finish(&mut self, task: Task) {
        match task {
            Task::Assemble { .. } => {}
            Task::Fill { wave, tile, last } => {
                self.running -= 1;
                self.unfilled[wave] -= 1;
                match self.later(wave, tile) {
                    Some(w) => self.queue(w, tile),
                    None => {
                        self.tiles[tile] = TileAt::Idle;
                        if last {
                            self.written += 1;
                        } else if self.all_published {
                            self.writes.push(tile);
                        }
                    }
                }
                self.advance_filled();
            }
            Task::Write { count, .. } => {
                self.running -= 1;
                self.written += count;
            }
        }
    }

    /// Wave `wave`, assembled, touches the tiles `busy` (in increasing
    /// order): its assembly is over.
    pub fn assembled(&mut self, wave: usize, busy: Vec<u32>) {
        self.running -= 1;
        self.busy_tiles[wave] = Some(busy);
        self.publish();
    }

    /// A task panicked: hand out nothing more, and let every worker go.
    pub fn abort(&mut self) {
        self.aborted = true;
    }

    /// Whether the worker asking should stop: the frame is done, or a
    /// task panicked.
    pub fn done(&self) -> bool {
        self.aborted
            || (self.published == self.waves
                && self.filled == self.waves
                && (!self.write || self.written == self.tiles.len())
                && self.running == 0)
    }

    /// Tasks handed out and not finished: a worker finding no task while
    /// the frame is not done waits only if this is not 0 (else the
    /// schedule is wrong, and waiting would never end).
    pub fn running(&self) -> usize {
        self.running
    }

    /// Tile `tile`'s fill of wave `wave`, queued for its assembler.
    fn queue(&mut self, wave: usize, tile: usize) {
        self.tiles[tile] = TileAt::Queued;
        let worker = self.assembler[wave].unwrap_or(0);
        self.ready[worker].push_back((wave, tile));
    }

    /// The first published wave after `wave` that touches `tile`.
    fn later(&self, wave: usize, tile: usize) -> Option<usize> {
        (wave + 1..self.published).find(|w| self.busy[w % self.ring][tile])
    }

    /// Publishes every assembled wave whose earlier waves are published.
    fn publish(&mut self) {
        while self.published < self.waves {
            let w = self.published;
            let Some(tiles) = self.busy_tiles[w].take() else {
                break;
            };
            let slot = w % self.ring;
            self.unfilled[w] = tiles.len();
            for &k in &tiles {
                let k = k as usize;
                self.busy[slot][k] = true;
                if self.tiles[k] == TileAt::Idle {
                    self.queue(w, k);
                }
            }
            self.busy_tiles[w] = Some(tiles);
            self.published += 1;
        }
        if self.write && self.published == self.waves && !self.all_published {
            // Tiles without a fill to come are written now, the others as
            // their last fill ends (a tile idle now is never queued again).
            self.all_published = true;
            for (k, t) in self.tiles.iter().enumerate() {
                if *t == TileAt::Idle {
                    self.writes.push(k);
                }
            }
        }
        self.advance_filled();
    }

    /// Frees the slots of the waves whose every fill is done, in order.
    fn advance_filled(&mut self) {
        while self.filled < self.published && self.unfilled[self.filled] == 0 {
            let w = self.filled;
            let slot = w % self.ring;
            if let Some(tiles) = &self.busy_tiles[w] {
                for &k in tiles {
                    self.busy[slot][k as usize] = false;
                }
            }
            self.filled += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_item_runs_once_and_its_owner_takes_it_first() {
        use std::sync::Mutex;
        // Owners 0..4 for 1 to 3 threads: an owner no thread has is
        // nobody's own, its items left for whoever is free.
        let owner = |i: usize| (i / 7) % 4;
        for threads in 1..=3 {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("a pool");
            let ran: Mutex<Vec<(usize, usize)>> = Mutex::new(Vec::new());
            pool.install(|| {
                for_each_owned((0..50).collect(), owner, |i, item: usize| {
                    assert_eq!(i, item);
                    let me = rayon::current_thread_index().unwrap_or(0);
                    ran.lock().unwrap().push((i, me));
                })
            });
            let ran = ran.into_inner().unwrap();
            if threads == 1 {
                // Alone: every item in order.
                let order: Vec<usize> = ran.iter().map(|&(i, _)| i).collect();
                assert_eq!(order, (0..50).collect::<Vec<_>>());
            }
            let mut items: Vec<usize> = ran.iter().map(|&(i, _)| i).collect();
            items.sort();
            assert_eq!(items, (0..50).collect::<Vec<_>>(), "{threads} threads");
        }
    }

    /// A small deterministic generator (xorshift).
    struct Rng(u64);
    impl Rng {
        fn next(&mut self, n: usize) -> usize {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 % n as u64) as usize
        }
    }

    /// Runs a schedule with `workers` workers finishing their tasks in a
    /// random order, and checks what the module's doc promises.
    fn simulate(seed: u64, waves: usize, tiles: usize, ring: usize, workers: usize, write: bool) {
        let mut rng = Rng(seed);
        // Which tiles each wave touches (some waves none).
        let touches: Vec<Vec<u32>> = (0..waves)
            .map(|_| {
                let p = rng.next(4);
                (0..tiles as u32).filter(|_| rng.next(4) < p).collect()
            })
            .collect();
        let mut s = Schedule::new(waves, tiles, ring, workers, write);
        let ring = s.ring();
        // (worker, task) running.
        let mut running: Vec<(usize, Task)> = Vec::new();
        let mut assembled = vec![false; waves];
        let mut fills_done: Vec<Vec<usize>> = vec![Vec::new(); tiles];
        let mut fills_of_wave = vec![0; waves];
        let mut written = vec![false; tiles];
        let mut steps = 0;
        while !s.done() {
            steps += 1;
            assert!(steps < 100_000, "no end");
            let idle: Vec<usize> = (0..workers)
                .filter(|w| !running.iter().any(|(r, _)| r == w))
                .collect();
            let start = running.is_empty() || (!idle.is_empty() && rng.next(2) == 0);
            let worker = match idle.is_empty() {
                true => 0,
                false => idle[rng.next(idle.len())],
            };
            let task = if start { s.next_task(worker) } else { None };
            match task {
                Some(t) => {
                    match t {
                        Task::Assemble { wave } => {
                            assert!(!assembled[wave], "assembled twice");
                            if wave >= ring {
                                let old = wave - ring;
                                assert_eq!(fills_of_wave[old], touches[old].len(), "slot reused");
                            }
                        }
                        Task::Fill { wave, tile, last } => {
                            let later =
                                (wave + 1..waves).any(|w| touches[w].contains(&(tile as u32)));
                            assert_eq!(last, write && !later && s.all_published);
                            assert!(assembled[wave], "filled before assembled");
                            assert!(touches[wave].contains(&(tile as u32)));
                            assert!(
                                !running.iter().any(
                                    |(_, r)| matches!(r, Task::Fill { tile: t, .. } if *t == tile)
                                ),
                                "a tile filled twice at once"
                            );
                            // Every earlier wave touching it is done.
                            for w in 0..wave {
                                if touches[w].contains(&(tile as u32)) {
                                    assert!(fills_done[tile].contains(&w), "out of order");
                                }
                            }
                        }
                        Task::Write { tiles: ks, count } => {
                            for &k in &ks[..count] {
                                let tile = k as usize;
                                assert!(!written[tile], "written twice");
                                let all: Vec<usize> =
                                    (0..waves).filter(|&w| touches[w].contains(&k)).collect();
                                assert_eq!(fills_done[tile], all, "written before its fills");
                            }
                        }
                    }
                    running.push((worker, t));
                }
                None if running.is_empty() => {
                    assert!(s.running() == 0);
                    // Nothing runs and nothing may start: only the end.
                    assert!(s.next_task(0).is_none() && s.done(), "stuck");
                }
                None => {
                    let (_, t) = running.swap_remove(rng.next(running.len()));
                    s.finish(t);
                    match t {
                        Task::Assemble { wave } => {
                            assembled[wave] = true;
                            s.assembled(wave, touches[wave].clone());
                        }
                        Task::Fill { wave, tile, last } => {
                            fills_done[tile].push(wave);
                            fills_of_wave[wave] += 1;
                            if last {
                                assert!(!written[tile], "written twice");
                                written[tile] = true;
                            }
                        }
                        Task::Write { tiles: ks, count } => {
                            for &k in &ks[..count] {
                                written[k as usize] = true;
                            }
                        }
                    }
                }
            }
        }
        assert!(running.is_empty());
        for k in 0..tiles {
            let all: Vec<usize> = (0..waves)
                .filter(|&w| touches[w].contains(&(k as u32)))
                .collect();
            assert_eq!(fills_done[k], all);
        }
        assert_eq!(written, vec![write; tiles]);
    }

    #[test]
    fn every_order_keeps_the_promises() {
        for seed in 1..600u64 {
            let waves = (seed % 9) as usize;
            let tiles = 1 + (seed % 7) as usize;
            let ring = 1 + (seed % 5) as usize;
            let workers = 1 + (seed % 3) as usize;
            simulate(seed * 7919, waves, tiles, ring, workers, seed % 2 == 0);
        }
    }

    #[test]
    fn one_worker_runs_the_waves_in_turn() {
        let mut s = Schedule::new(2, 3, 2, 1, true);
        let mut order = Vec::new();
        while let Some(t) = s.next_task(0) {
            order.push(t);
            s.finish(t);
            if let Task::Assemble { wave } = t {
                s.assembled(wave, if wave == 0 { vec![0, 2] } else { vec![2] });
            }
        }
        assert!(s.done());
        use Task::*;
        assert_eq!(
            order,
            [
                Assemble { wave: 0 },
                Fill {
                    wave: 0,
                    tile: 0,
                    last: false
                },
                Fill {
                    wave: 0,
                    tile: 2,
                    last: false
                },
                Assemble { wave: 1 },
                Fill {
                    wave: 1,
                    tile: 2,
                    last: true
                },
                Write {
                    tiles: [0, 1, 0, 0, 0, 0, 0, 0],
                    count: 2
                },
            ]
        );
    }

    #[test]
    fn a_wave_is_filled_by_its_assembler() {
        // Two workers, two waves touching different tiles: each worker
        // assembles its wave and fills its tiles.
        let mut s = Schedule::new(2, 2, 4, 2, false);
        assert_eq!(s.next_task(0), Some(Task::Assemble { wave: 0 }));
        assert_eq!(s.next_task(1), Some(Task::Assemble { wave: 1 }));
        s.finish(Task::Assemble { wave: 1 });
        s.assembled(1, vec![1]);
        s.finish(Task::Assemble { wave: 0 });
        s.assembled(0, vec![0]);
        assert_eq!(
            s.next_task(1),
            Some(Task::Fill {
                wave: 1,
                tile: 1,
                last: false
            })
        );
        assert_eq!(
            s.next_task(0),
            Some(Task::Fill {
                wave: 0,
                tile: 0,
                last: false
            })
        );
    }
}
