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
#[derive(Clone, Copy, Debug)]
struct Frag {
    /// Tile-local pixel index.
    pixel: u32,
    /// Window depth, as the fill computes it.
    z: f32,
    /// The triangle's place among the tile's leaf triangles.
    s: u32,
}

/// What is known of the tile's `s`-th leaf triangle.
#[derive(Clone, Copy, Debug)]
struct Meta {
    boolean: u32,
    leaf: u8,
    /// The ray enters the leaf's solid through this triangle.
    enter: bool,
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
    pending: Vec<u32>,
    frags: Vec<Frag>,
    sorted: Vec<Frag>,
    start: Vec<u32>,
    meta: Vec<Meta>,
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
        tris: impl Iterator<Item = (&'t RasterTri, Leaf)>,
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
            blank: None,
        });
        (scratch.x0, scratch.y0, scratch.width, scratch.height) = (tile.x0, tile.y0, w, h);
        scratch.depth.clear();
        scratch.depth.resize(n, f32::INFINITY);
        self.frags.clear();
        self.meta.clear();
        self.winners.clear();
        // 1. Every leaf triangle's fragments, by the fill's own walk.
        for (s, (tri, leaf)) in tris.enumerate() {
            self.meta.push(Meta {
                boolean: leaf.boolean,
                leaf: leaf.leaf,
                enter: !tri.info.back ^ !leaf.outward ^ mirror,
            });
            let pending = &mut self.pending;
            pending.clear();
            walk_groups(scratch, tri, |g| {
                for k in passing(g.pass) {
                    pending.push((g.i + k) as u32);
                }
            });
            for &p in pending.iter() {
                let z = &mut scratch.depth[p as usize];
                self.frags.push(Frag {
                    pixel: p,
                    z: *z,
                    s: s as u32,
                });
                *z = f32::INFINITY;
            }
        }
        let count = self.meta.len();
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
        self.sorted.resize(
            self.frags.len(),
            Frag {
                pixel: 0,
                z: 0.0,
                s: 0,
            },
        );
        {
            let mut next: Vec<u32> = self.start[..n].to_vec();
            for f in &self.frags {
                let at = &mut next[f.pixel as usize];
                self.sorted[*at as usize] = *f;
                *at += 1;
            }
        }
        let meta = &self.meta;
        for p in 0..n {
            let (a, b) = (self.start[p] as usize, self.start[p + 1] as usize);
            if a == b {
                continue;
            }
            let list = &mut self.sorted[a..b];
            // By boolean, then depth; at equal depth a leaving fragment
            // first, then submission order (a total order: the same picture
            // whatever the thread count).
            list.sort_unstable_by(|x, y| {
                let (mx, my) = (meta[x.s as usize], meta[y.s as usize]);
                mx.boolean
                    .cmp(&my.boolean)
                    .then(x.z.total_cmp(&y.z))
                    .then(mx.enter.cmp(&my.enter))
                    .then(x.s.cmp(&y.s))
            });
            let mut rest = &*list;
            while let Some(first) = rest.first() {
                let bi = meta[first.s as usize].boolean;
                let len = rest
                    .iter()
                    .position(|f| meta[f.s as usize].boolean != bi)
                    .unwrap_or(rest.len());
                let (seg, tail) = rest.split_at(len);
                rest = tail;
                if let Some(win) = walk(seg, meta, &booleans[bi as usize]) {
                    self.winners.push(Winner {
                        pixel: p as u32,
                        s: win.s,
                        z: win.z,
                    });
                }
            }
        }
        count
    }
}

/// One boolean's fragments at one pixel, front to back: the first where
/// the boolean's value changes. Each leaf's count starts at what the
/// fragments imply for a closed solid (the exits not matched by entries
/// in front of the far end: a solid cut by the near plane starts inside).
fn walk(seg: &[Frag], meta: &[Meta], b: &Boolean) -> Option<Frag> {
    let mut count = [0i32; super::MAX_LEAVES];
    let n = b.leaves.min(super::MAX_LEAVES);
    for f in seg {
        let m = meta[f.s as usize];
        count[m.leaf as usize] -= if m.enter { 1 } else { -1 };
    }
    let mut inside = 0u64;
    for (l, c) in count.iter_mut().enumerate().take(n) {
        *c = (*c).max(0);
        if *c > 0 {
            inside |= 1 << l;
        }
    }
    let start = b.eval(inside);
    for f in seg {
        let m = meta[f.s as usize];
        let l = m.leaf as usize;
        count[l] += if m.enter { 1 } else { -1 };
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
        tris: impl Iterator<Item = (u64, &'t RasterTri, Leaf)>,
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
