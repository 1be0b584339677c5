//! The per-tile resolve of the booleans (see the module above): fragment
//! lists per pixel from the rasterizer's own walk, sorted front to back,
//! walked with an inside-count per leaf; then the gate through which each
//! leaf triangle is filled.

use std::cell::RefCell;

use crate::csg::{Boolean, Leaf};
use crate::framebuffer::TileBuffer;
use crate::raster::tile::{passing, walk_groups};
use crate::raster::RasterTri;

/// One fragment of a leaf triangle at a pixel of the tile.
#[derive(Clone, Copy, Debug, Default)]
struct Frag {
    /// The order of the walk: the window depth's bits made monotone (high
    /// 32 bits), whether the ray enters the leaf there (bit 31: a leaving
    /// fragment first at equal depth), the triangle's place among the
    /// tile's leaf triangles (low 31 bits: submission order).
    key: u64,
    /// Tile-local pixel index.
    pixel: u32,
    /// The leaf's boolean (high 24 bits) and its place in it (low 8).
    tag: u32,
}

impl Frag {
    #[inline]
    fn s(&self) -> u32 {
        (self.key & 0x7fff_ffff) as u32
    }

    #[inline]
    fn enter(&self) -> bool {
        self.key & 0x8000_0000 != 0
    }

    #[inline]
    fn z(&self) -> f32 {
        let o = (self.key >> 32) as u32;
        f32::from_bits(if o & 0x8000_0000 != 0 {
            o ^ 0x8000_0000
        } else {
            !o
        })
    }
}

/// A float's bits, ordered as the floats are (NaN aside).
#[inline]
fn ordered(z: f32) -> u32 {
    let b = z.to_bits();
    if b & 0x8000_0000 != 0 {
        !b
    } else {
        b ^ 0x8000_0000
    }
}

/// A boolean's visible surface at a pixel: the tile's `s`-th leaf
/// triangle at depth `z`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Winner {
    pub pixel: u32,
    pub s: u32,
    pub z: f32,
}

/// Working memory of the resolve, kept per thread from tile to tile.
#[derive(Default)]
pub struct Resolver {
    /// A depth buffer of +∞ the walks write into (reset after each).
    scratch: Option<TileBuffer>,
    frags: Vec<Frag>,
    sorted: Vec<Frag>,
    start: Vec<u32>,
    next: Vec<u32>,
    /// The leaves' inside-counts during a walk.
    count: Vec<i32>,
    /// Per pixel and boolean, the visible surface (pixel order).
    pub winners: Vec<Winner>,
}

thread_local! {
    static RESOLVER: RefCell<Resolver> = RefCell::new(Resolver::default());
}

/// Runs `f` with this thread's resolver.
pub fn with_resolver<R>(f: impl FnOnce(&mut Resolver) -> R) -> R {
    RESOLVER.with(|r| f(&mut r.borrow_mut()))
}

impl Resolver {
    /// Resolves the booleans over the pixels of `tile` (its position and
    /// size only) from its leaf triangles `tris` in submission order
    /// (`mirror`: the projection mirrors, see [`crate::csg::mirrors`]).
    /// Returns how many triangles there were; the visible surfaces are in
    /// [`Resolver::winners`].
    pub fn resolve<'t>(
        &mut self,
        tile: &TileBuffer,
        tris: impl Iterator<Item = (RasterTri<'t>, Leaf)>,
        booleans: &[Boolean],
        mirror: bool,
    ) -> usize {
        let (w, h) = (tile.width, tile.height);
        let n = (w * h) as usize;
        let scratch = self.scratch.get_or_insert_with(|| TileBuffer {
            x0: 0,
            y0: 0,
            width: 0,
            height: 0,
            color: Vec::new(),
            depth: Vec::new(),
            ids: Vec::new(),
            id: 0,
            blank: None,
        });
        (scratch.x0, scratch.y0, scratch.width, scratch.height) = (tile.x0, tile.y0, w, h);
        scratch.depth.clear();
        scratch.depth.resize(n, f32::INFINITY);
        self.frags.clear();
        self.winners.clear();
        // 1. Every leaf triangle's fragments, by the fill's own walk.
        let mut count = 0;
        for (s, (tri, leaf)) in tris.enumerate() {
            count = s + 1;
            let enter = !tri.info.back ^ !leaf.outward ^ mirror;
            let low = (u64::from(enter) << 31) | (s as u64 & 0x7fff_ffff);
            let tag = (leaf.boolean << 8) | u32::from(leaf.leaf);
            let first = self.frags.len();
            let frags = &mut self.frags;
            walk_groups(scratch, &tri, |g| {
                for k in passing(g.pass) {
                    frags.push(Frag {
                        key: low,
                        pixel: (g.i + k) as u32,
                        tag,
                    });
                }
            });
            // The depth each fragment wrote (the fill's own), then +∞ again.
            for f in &mut self.frags[first..] {
                let z = &mut scratch.depth[f.pixel as usize];
                f.key |= u64::from(ordered(*z)) << 32;
                *z = f32::INFINITY;
            }
        }
        if self.frags.is_empty() {
            return count;
        }
        // 2. Per pixel (a counting sort), front to back.
        self.start.clear();
        self.start.resize(n + 1, 0);
        for f in &self.frags {
            self.start[f.pixel as usize + 1] += 1;
        }
        for i in 0..n {
            self.start[i + 1] += self.start[i];
        }
        self.sorted.clear();
        self.sorted.resize(self.frags.len(), Frag::default());
        self.next.clear();
        self.next.extend_from_slice(&self.start[..n]);
        for f in &self.frags {
            let at = &mut self.next[f.pixel as usize];
            self.sorted[*at as usize] = *f;
            *at += 1;
        }
        self.count.clear();
        self.count.resize(super::MAX_LEAVES, 0);
        for p in 0..n {
            let (a, b) = (self.start[p] as usize, self.start[p + 1] as usize);
            if a == b {
                continue;
            }
            let list = &mut self.sorted[a..b];
            // Front to back; at equal depth a leaving fragment first, then
            // submission order (a total order: the same picture whatever
            // the thread count).
            insertion_sort(list);
            let single = list.iter().all(|f| f.tag >> 8 == list[0].tag >> 8);
            if single {
                let bi = list[0].tag >> 8;
                if let Some(win) = walk(list, bi, &booleans[bi as usize], &mut self.count, true) {
                    self.winners.push(win.winner(p));
                }
                continue;
            }
            // Several booleans here: each walks its own fragments.
            let mut done: Vec<u32> = Vec::new();
            for f in list.iter() {
                let bi = f.tag >> 8;
                if done.contains(&bi) {
                    continue;
                }
                done.push(bi);
                if let Some(win) = walk(list, bi, &booleans[bi as usize], &mut self.count, false) {
                    self.winners.push(win.winner(p));
                }
            }
        }
        count
    }
}

impl Frag {
    fn winner(&self, pixel: usize) -> Winner {
        Winner {
            pixel: pixel as u32,
            s: self.s(),
            z: self.z(),
        }
    }
}

/// Sorts a pixel's few fragments by key.
#[inline]
fn insertion_sort(list: &mut [Frag]) {
    for i in 1..list.len() {
        let f = list[i];
        let mut j = i;
        while j > 0 && list[j - 1].key > f.key {
            list[j] = list[j - 1];
            j -= 1;
        }
        list[j] = f;
    }
}

/// Boolean `bi`'s fragments at one pixel, front to back: the first where
/// the boolean's value changes. Each leaf's count starts at what the
/// fragments imply for a closed solid (the exits not matched by entries
/// in front of the far end: a solid cut by the near plane starts inside).
fn walk(list: &[Frag], bi: u32, b: &Boolean, count: &mut [i32], single: bool) -> Option<Frag> {
    let n = b.leaves.min(super::MAX_LEAVES);
    let count = &mut count[..n];
    count.fill(0);
    let mine = |f: &&Frag| single || f.tag >> 8 == bi;
    for f in list.iter().filter(mine) {
        count[(f.tag & 0xff) as usize] -= if f.enter() { 1 } else { -1 };
    }
    let mut inside = 0u64;
    for (l, c) in count.iter_mut().enumerate() {
        *c = (*c).max(0);
        if *c > 0 {
            inside |= 1 << l;
        }
    }
    let start = b.eval(inside);
    for f in list.iter().filter(mine) {
        let l = (f.tag & 0xff) as usize;
        count[l] += if f.enter() { 1 } else { -1 };
        if count[l] > 0 {
            inside |= 1 << l;
        } else {
            inside &= !(1 << l);
        }
        if b.eval(inside) != start {
            return Some(*f);
        }
    }
    None
}

/// One tile's resolved booleans for the color pass: the pixels each leaf
/// triangle won, and the gate it is filled through.
pub struct CsgTile {
    /// Each leaf triangle's id (its chunk and index there), in the order
    /// the resolve saw them (ascending).
    ids: Vec<u64>,
    /// Pixels won by triangle s: `pixels[start[s]..start[s + 1]]`.
    start: Vec<u32>,
    pixels: Vec<u32>,
    /// The depth buffer a gated fill sees: −∞ but at its pixels.
    gate: Vec<f32>,
}

/// A rasterized triangle's id: its chunk and its index in the chunk.
#[inline]
pub fn tri_id((chunk, index): (u32, u32)) -> u64 {
    (u64::from(chunk) << 32) | u64::from(index)
}

impl CsgTile {
    /// Resolves the tile's booleans from its leaf triangles (id, triangle,
    /// leaf) in submission order.
    pub fn new<'t>(
        tile: &TileBuffer,
        tris: impl Iterator<Item = (u64, RasterTri<'t>, Leaf)>,
        booleans: &[Boolean],
        mirror: bool,
    ) -> CsgTile {
        let mut ids = Vec::new();
        let (start, pixels) = with_resolver(|r| {
            let count = r.resolve(
                tile,
                tris.map(|(id, t, l)| {
                    ids.push(id);
                    (t, l)
                }),
                booleans,
                mirror,
            );
            let mut start = vec![0u32; count + 1];
            for w in &r.winners {
                start[w.s as usize + 1] += 1;
            }
            for s in 0..count {
                start[s + 1] += start[s];
            }
            let mut next = start.clone();
            let mut pixels = vec![0u32; r.winners.len()];
            for w in &r.winners {
                let at = &mut next[w.s as usize];
                pixels[*at as usize] = w.pixel;
                *at += 1;
            }
            (start, pixels)
        });
        CsgTile {
            ids,
            start,
            pixels,
            gate: vec![f32::NEG_INFINITY; (tile.width * tile.height) as usize],
        }
    }

    /// Runs `fill` (leaf triangle `id`) where it is its boolean's visible
    /// surface: elsewhere the depth test fails; there it is `GL_LESS`
    /// against the real depth, which it then updates.
    pub fn gated(&mut self, tile: &mut TileBuffer, id: u64, fill: impl FnOnce(&mut TileBuffer)) {
        let Ok(s) = self.ids.binary_search(&id) else {
            return;
        };
        let px = &self.pixels[self.start[s] as usize..self.start[s + 1] as usize];
        if px.is_empty() {
            return;
        }
        for &i in px {
            self.gate[i as usize] = tile.depth[i as usize];
        }
        std::mem::swap(&mut tile.depth, &mut self.gate);
        fill(tile);
        std::mem::swap(&mut tile.depth, &mut self.gate);
        for &i in px {
            tile.depth[i as usize] = self.gate[i as usize];
            self.gate[i as usize] = f32::NEG_INFINITY;
        }
    }
}
