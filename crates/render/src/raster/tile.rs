//! Tiles: the screen cut into squares that threads fill independently.
//! Each tile owns its piece of the color and depth buffers and visits its
//! primitives in submission order, so the picture is the same bit for bit
//! whatever the number of threads.
//!
//! Within a tile, a triangle is filled row by row with integer edge
//! functions stepped incrementally (the unit's double loop of §4.2), the
//! depth tested (`GL_LESS`) before the fragment is shaded.

use crate::framebuffer::{pack, to_unorm8_fast, Rgbx, TileBuffer};
use crate::raster::setup::{edges, Edge, Plane, PrimInfo, RasterTri, SUBPIXEL_ONE};
use crate::varyings::{Layout, Varyings, MAX_VARYINGS};
use crate::wide::F32x8;

pub const TILE_SIZE: u32 = 64;

impl Plane {
    /// The plane at offsets (dx, dy) from its reference point:
    /// `a + dx·dx + dy·dy` in that order, the one order of operations every
    /// path of the fragment stage uses (so scalar and lane paths agree).
    #[inline(always)]
    pub fn at(&self, dx: f32, dy: f32) -> f32 {
        self.a + self.dx * dx + self.dy * dy
    }

    /// [`Plane::at`] on a group's lanes: offsets `dx` and one row `dy`
    /// (the same operations lane by lane: the same bits).
    #[inline(always)]
    pub fn at_lanes(&self, dx: F32x8, dy: f32) -> F32x8 {
        self.at_points(dx, F32x8::splat(dy))
    }

    /// [`Plane::at`] at eight points anywhere (a group of a queue).
    #[inline(always)]
    pub fn at_points(&self, dx: F32x8, dy: F32x8) -> F32x8 {
        self.a + self.dx * dx + self.dy * dy
    }
}

/// Interpolates the varyings of `tri` at pixel center offset (dx, dy) from
/// its reference point.
#[inline]
pub fn interpolate(
    tri: &RasterTri,
    planes: &[Plane],
    layout: &Layout,
    dx: f32,
    dy: f32,
    out: &mut Varyings,
) {
    let inv_w = tri.inv_w.at(dx, dy);
    let w = 1.0 / inv_w;
    let p = &planes[tri.planes as usize..tri.planes as usize + layout.count];
    for (k, plane) in p.iter().enumerate() {
        let v = plane.at(dx, dy);
        out[k] = if layout.screen_linear & (1 << k) != 0 {
            v
        } else {
            v * w
        };
    }
}

/// The pixels of row `py` (inclusive range, clipped to [x0, x1]) whose
/// centers the edges cover: solving E(px) = a·(256·px + 128) + b·cy + c ≥ 0
/// for px exactly in integers, so the row's pixels are visited without a
/// test each, and the result is that of testing each center.
#[cfg(test)]
fn row_span(edges: &[Edge; 3], cy: i64, x0: i32, x1: i32) -> Option<(i32, i32)> {
    let (mut lo, mut hi) = (x0 as i64, x1 as i64);
    for g in edges {
        let k = g.b * cy + g.c + g.a * (SUBPIXEL_ONE / 2);
        let step = g.a * SUBPIXEL_ONE;
        if step > 0 {
            // px ≥ ⌈−k / step⌉
            lo = lo.max(-(k.div_euclid(step)));
        } else if step < 0 {
            // px ≤ ⌊k / −step⌋
            hi = hi.min(k.div_euclid(-step));
        } else if k < 0 {
            return None;
        }
    }
    (lo <= hi).then_some((lo as i32, hi as i32))
}

/// One edge's bound on a row's pixels, stepped from row to row without a
/// division: E(px) = a·(256·px + 128) + b·cy + c ≥ 0 is px ≥ ⌈−k/s⌉ (a > 0)
/// or px ≤ ⌊k/s⌋ (a < 0) with k = b·cy + c + 128·a and s = 256·|a|; k
/// grows by 256·b a row, so ⌊k/s⌋ = q and k mod s = r are carried on.
#[derive(Clone, Copy)]
struct EdgeStep {
    /// 1: a left bound (a > 0), -1: a right bound (a < 0), 0: horizontal.
    side: i8,
    /// Horizontal edges: k itself; others: ⌊k/s⌋.
    q: i64,
    r: i64,
    s: i64,
    /// Horizontal edges: k's growth per row (and r stays 0 < s = 1).
    dq: i64,
    dr: i64,
}

impl EdgeStep {
    #[inline(always)]
    fn new(g: &Edge, cy: i64) -> EdgeStep {
        let k = g.b * cy + g.c + g.a * (SUBPIXEL_ONE / 2);
        let dk = g.b * SUBPIXEL_ONE;
        let step = g.a * SUBPIXEL_ONE;
        if step == 0 {
            return EdgeStep {
                side: 0,
                q: k,
                r: 0,
                s: 1,
                dq: dk,
                dr: 0,
            };
        }
        let s = step.abs();
        let (q, r) = div_rem_euclid(k, s);
        let (dq, dr) = div_rem_euclid(dk, s);
        EdgeStep {
            side: if step > 0 { 1 } else { -1 },
            q,
            r,
            s,
            dq,
            dr,
        }
    }

    /// The next row's bound: the same for every kind of edge, and without
    /// a branch (whether the remainder carries follows the edge's slope,
    /// which a branch predictor does not learn).
    #[inline(always)]
    fn next_row(&mut self) {
        self.q += self.dq;
        self.r += self.dr;
        let carry = (self.r >= self.s) as i64;
        self.r -= self.s & -carry;
        self.q += carry;
    }
}

/// ⌊k/s⌋ and k mod s (Euclidean, s > 0) without a 64-bit integer
/// division (tens of cycles, six per triangle and tile) and without a
/// branch: while k and s are below 2⁵² they are exact as doubles and the
/// correctly rounded quotient f is within ½ of k/s, on the same side of
/// every integer as k/s or on it (rounding is monotonic and integers are
/// representable), so its truncation is ⌊k/s⌋ or ⌊k/s⌋ + 1; a negative
/// remainder says which. Larger values take the integer division.
#[inline(always)]
fn div_rem_euclid(k: i64, s: i64) -> (i64, i64) {
    const EXACT: i64 = 1 << 52;
    if k.unsigned_abs() >= EXACT as u64 || s >= EXACT {
        return (k.div_euclid(s), k.rem_euclid(s));
    }
    let q = (k as f64 / s as f64) as i64;
    let r = k - q * s;
    // All ones when the remainder is negative (q one too big), else 0.
    let over = r >> 63;
    (q + over, r + (s & over))
}

/// The pixels of the current row (inclusive, clipped to [x0, x1]) whose
/// centers the three edges cover: [`row_span`] without its divisions.
#[inline]
fn step_span(steps: &[EdgeStep; 3], x0: i32, x1: i32) -> Option<(i32, i32)> {
    let (lo, hi) = step_bounds(steps, x0, x1);
    (lo <= hi).then_some((lo as i32, hi as i32))
}

/// The bounds of [`step_span`], `lo > hi` for an empty row, each edge's a
/// select rather than a branch on its side (a triangle's three sides are
/// a new pattern for the branch predictor at every triangle: photo_shapes
/// −7 % time for +2.5 % instructions). Both within [x0 − 1, x1 + 1].
#[inline(always)]
fn step_bounds(steps: &[EdgeStep; 3], x0: i32, x1: i32) -> (i64, i64) {
    let (x0, x1) = (x0 as i64, x1 as i64);
    let (mut lo, mut hi) = (x0, x1);
    for e in steps {
        // A left bound raises lo, a right one lowers hi, a horizontal
        // edge the centers are below empties the row.
        let below = if e.q < 0 { i64::MAX } else { i64::MIN };
        let l = match e.side {
            1 => -e.q,
            0 => below,
            _ => i64::MIN,
        };
        let h = if e.side == -1 { e.q } else { i64::MAX };
        lo = lo.max(l);
        hi = hi.min(h);
    }
    // lo ≥ x0 and hi ≤ x1 already: clamped, an empty row stays empty.
    (lo.min(x1 + 1), hi.max(x0 - 1))
}

/// Pixels of a row span handled together (the lanes of the raster core).
pub const LANES: usize = crate::lanes::LANES;

/// Up to [`LANES`] consecutive pixels of one row of a triangle that passed
/// the depth test (their depth already written).
#[derive(Clone, Copy, Debug)]
pub struct Group {
    /// The tile index of the first lane's pixel.
    pub i: usize,
    /// The first lane's pixel.
    pub px: u32,
    pub py: u32,
    /// Offsets of each lane's pixel center from the triangle's reference
    /// point (lanes past the span hold the values they would have).
    pub fx: F32x8,
    pub fy: f32,
    /// Bit k: lane k passed.
    pub pass: u32,
}

/// `GL_LESS` on up to [`LANES`] pixels of a row (`MASKED`: only those of
/// mask `cover`):
/// where `zs[k]` is below `depth[k]` the depth is replaced; bit k of the
/// result says so. A whole group is tested without branches
/// ([`crate::simd::depth_test8`]: compared, kept by a min, packed by a
/// movemask).
#[inline(always)]
fn depth_test<const MASKED: bool>(depth: &mut [f32], zs: &[f32; LANES], cover: u32) -> u32 {
    if let Ok(d) = <&mut [f32; LANES]>::try_from(&mut *depth) {
        return crate::simd::depth_test8::<MASKED>(d, zs, cover);
    }
    let mut pass = 0u32;
    for (k, d) in depth.iter_mut().enumerate() {
        if (!MASKED || (cover >> k) & 1 != 0) && zs[k] < *d {
            *d = zs[k];
            pass |= 1 << k;
        }
    }
    pass
}

/// The lanes of `cover` (of `n` pixels from tile index `i`, pixel (px, py))
/// depth-tested and written, the stencil written where they passed, and
/// `group` called when some did.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn visit<const MASKED: bool, F: FnMut(&Group)>(
    tile: &mut TileBuffer,
    tri: &RasterTri,
    (i, n, cover): (usize, usize, u32),
    (px, py): (i32, i32),
    fx: F32x8,
    fy: f32,
    group: &mut F,
) {
    let zs = tri.z.at_lanes(fx, fy).to_array();
    // A masked group tests a whole group of the depth buffer where it
    // has one (its lanes past `cover` keep their bits: see `depth_test8`).
    let m = if MASKED && i + LANES <= tile.depth.len() {
        LANES
    } else {
        n
    };
    let pass = depth_test::<MASKED>(&mut tile.depth[i..i + m], &zs, cover);
    if pass == 0 {
        return;
    }
    if !tile.ids.is_empty() {
        for k in passing(pass) {
            tile.ids[i + k] = tile.id;
        }
    }
    group(&Group {
        i,
        px: px as u32,
        py: py as u32,
        fx,
        fy,
        pass,
    });
}

/// The pixel-center offsets from `ref_x` of the group of [`LANES`]
/// pixels from column `px`: `((px + k) as f32 + 0.5) − ref_x`, as
/// `(px as f32 + (k + ½)) − ref_x`, the same value (both sums are exact:
/// a column is far below 2²²), in vector operations rather than a
/// conversion a lane.
#[inline(always)]
fn centers_from(px: i32, ref_x: f32) -> F32x8 {
    const CENTERS: F32x8 = F32x8([0.5, 1.5, 2.5, 3.5, 4.5, 5.5, 6.5, 7.5]);
    F32x8::splat(px as f32) + CENTERS - F32x8::splat(ref_x)
}

/// The tiler's double loop over `tri`'s pixels in `tile` (the unit's §4.2):
/// row by row, each row's covered span (exact, from the integer edge
/// functions), [`LANES`] pixels at a time: depth evaluated, tested
/// (`GL_LESS`) and written; `group` is called for each group where some
/// pixel passed. The one walk every fill shares. A narrow triangle (at most
/// [`LANES`] pixels wide in the tile) takes `walk_narrow` instead.
#[inline(always)]
pub fn walk_groups<F>(tile: &mut TileBuffer, tri: &RasterTri, mut group: F)
where
    F: FnMut(&Group),
{
    let x0 = tri.bbox()[0].max(tile.x0 as i32);
    let y0 = tri.bbox()[1].max(tile.y0 as i32);
    let x1 = tri.bbox()[2].min((tile.x0 + tile.width) as i32 - 1);
    let y1 = tri.bbox()[3].min((tile.y0 + tile.height) as i32 - 1);
    if x0 > x1 || y0 > y1 {
        return;
    }
    if x1 - x0 < LANES as i32 {
        return walk_narrow(tile, tri, (x0, y0, x1, y1), &mut group);
    }
    let e = edges(&tri.xs(), &tri.ys());
    let half = SUBPIXEL_ONE / 2;
    let cy0 = y0 as i64 * SUBPIXEL_ONE + half;
    let mut steps = [
        EdgeStep::new(&e[0], cy0),
        EdgeStep::new(&e[1], cy0),
        EdgeStep::new(&e[2], cy0),
    ];
    for py in y0..=y1 {
        let span = step_span(&steps, x0, x1);
        for s in &mut steps {
            s.next_row();
        }
        let Some((sx0, sx1)) = span else {
            continue;
        };
        let fy = py as f32 + 0.5 - tri.ref_y;
        let row = ((py as u32 - tile.y0) * tile.width) as usize;
        let mut px = sx0;
        while px <= sx1 {
            let n = ((sx1 - px + 1) as usize).min(LANES);
            let fx = centers_from(px, tri.ref_x);
            let i = row + (px as u32 - tile.x0) as usize;
            if n == LANES {
                visit::<false, F>(tile, tri, (i, n, 0), (px, py), fx, fy, &mut group);
            } else {
                // A span's last, partial group: tested as a masked whole
                // group (its lanes past the span keep their depths), not
                // lane by lane with a branch each.
                let cover = (1 << n) - 1;
                visit::<true, F>(tile, tri, (i, n, cover), (px, py), fx, fy, &mut group);
            }
            px += n as i32;
        }
    }
}

/// The covers of a narrow triangle's rows in the box `x0..=x1` ×
/// `y0..=y1` of a tile (x1 − x0 < [`LANES`], at most [`TILE_SIZE`] rows):
/// bit k of row r set where pixel (x0 + k, y0 + r)'s center is inside the
/// three edges (lanes past x1 are to be masked off: the callers do it
/// where it costs nothing), into `all` (zeros, the caller's: returned, the
/// array was copied by wide loads right after the rows' byte stores, which
/// stalled store forwarding); the number of rows.
#[inline(always)]
fn narrow_rows(
    tri: &RasterTri,
    (x0, y0, _, y1): (i32, i32, i32, i32),
    all: &mut [u8; crate::simd::TILE_ROWS],
) -> usize {
    let e = edges(&tri.xs(), &tri.ys());
    let half = SUBPIXEL_ONE / 2;
    let (cx0, cy0) = (
        x0 as i64 * SUBPIXEL_ONE + half,
        y0 as i64 * SUBPIXEL_ONE + half,
    );
    let rows = (y1 - y0 + 1) as usize;
    // Each row's lanes covered: edge j at lane k of row r is
    // first + step·k + down·r. In 32 bits when the corners' box, W × H
    // sub-pixels, has W·H < 2³⁰: every center read (lanes past the box
    // are masked off) lies in that box, where |E| = |dx·(y − y0) −
    // dy·(x − x0) + bias| ≤ W·H + H·W + 1 < 2³¹.
    let first = e.map(|g| g.at(cx0, cy0));
    let step = e.map(|g| g.a * SUBPIXEL_ONE);
    let down = e.map(|g| g.b * SUBPIXEL_ONE);
    let covers = &mut all[..rows];
    let extent = |v: &[i64; 3]| v[0].max(v[1]).max(v[2]) - v[0].min(v[1]).min(v[2]);
    let narrow = extent(&tri.xs())
        .checked_mul(extent(&tri.ys()))
        .is_some_and(|a| a < 1 << 30);
    if narrow {
        crate::simd::narrow_covers(
            first.map(|v| v as i32),
            step.map(|v| v as i32),
            down.map(|v| v as i32),
            covers,
        );
    } else {
        let mut at: [[i64; LANES]; 3] =
            std::array::from_fn(|j| std::array::from_fn(|k| first[j] + step[j] * k as i64));
        for c in covers.iter_mut() {
            for k in 0..LANES {
                // All three are ≥ 0 exactly when their OR has no sign bit.
                let inside = (at[0][k] | at[1][k] | at[2][k]) >= 0;
                *c |= (inside as u8) << k;
            }
            for (a, d) in at.iter_mut().zip(down) {
                for v in a.iter_mut() {
                    *v += d;
                }
            }
        }
    }
    rows
}

/// [`walk_groups`] for a triangle whose pixels in the tile, columns
/// x0..=x1, fit in one group: each row is one group whose lanes test the
/// three edge functions at their centers directly (E ≥ 0, the same test
/// the spans solve), with no per-edge division to set up — every row's
/// mask at once, in 32-bit lanes where the values allow
/// ([`crate::simd::narrow_covers`]), else in 64 bits.
#[inline(always)]
fn walk_narrow<F: FnMut(&Group)>(
    tile: &mut TileBuffer,
    tri: &RasterTri,
    (x0, y0, x1, y1): (i32, i32, i32, i32),
    group: &mut F,
) {
    let n = (x1 - x0 + 1) as usize;
    let mut covers = [0u8; crate::simd::TILE_ROWS];
    let rows = narrow_rows(tri, (x0, y0, x1, y1), &mut covers);
    let covers = &covers[..rows];
    let lanes = (1u32 << n) - 1;
    let fx = centers_from(x0, tri.ref_x);
    for (py, &c) in (y0..=y1).zip(covers.iter()) {
        let cover = c as u32 & lanes;
        if cover == 0 {
            continue;
        }
        let fy = py as f32 + 0.5 - tri.ref_y;
        let i = ((py as u32 - tile.y0) * tile.width + (x0 as u32 - tile.x0)) as usize;
        visit::<true, F>(tile, tri, (i, n, cover), (x0, py), fx, fy, group);
    }
}

/// The varyings of a group's lanes, structure of arrays: `v[k][lane]`,
/// each lane exactly [`interpolate`]'s value at its pixel.
pub type LaneVaryings = [F32x8; MAX_VARYINGS];

crate::simd::dispatch! {
    /// Interpolates the first `layout.count` varyings of `tri` at every
    /// lane of `g`; compiled for each `simd` variant.
    pub fn interpolate_lanes(
        tri: &RasterTri,
        planes: &[Plane],
        layout: &Layout,
        g: &Group,
        out: &mut LaneVaryings,
    ) -> () = interpolate_lanes_body;
}

#[inline(always)]
fn interpolate_lanes_body(
    tri: &RasterTri,
    planes: &[Plane],
    layout: &Layout,
    g: &Group,
    out: &mut LaneVaryings,
) {
    let w = group_w(tri, g);
    let p = &planes[tri.planes as usize..tri.planes as usize + layout.count];
    for (j, plane) in p.iter().enumerate() {
        let linear = layout.screen_linear & (1 << j) != 0;
        out[j] = group_plane(plane, g, (!linear).then_some(w));
    }
}

/// w = 1/(1/w) at every lane of a group: the perspective factor of
/// [`interpolate`] (its plane by [`Plane::at`], then the division).
#[inline(always)]
pub fn group_w(tri: &RasterTri, g: &Group) -> F32x8 {
    tri.inv_w.at_lanes(g.fx, g.fy).recip()
}

/// One varying at every lane of a group, as [`interpolate`] gives it: its
/// plane by [`Plane::at`], times the lane's w (`group_w`) unless the
/// varying is screen-linear (`w` None).
#[inline(always)]
pub fn group_plane(plane: &Plane, g: &Group, w: Option<F32x8>) -> F32x8 {
    let v = plane.at_lanes(g.fx, g.fy);
    match w {
        Some(w) => v * w,
        None => v,
    }
}

/// The passing lanes of a group's mask, lowest first.
#[inline(always)]
pub fn passing(mut pass: u32) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        (pass != 0).then(|| {
            let k = pass.trailing_zeros() as usize;
            pass &= pass - 1;
            k
        })
    })
}

/// Lane `k`'s first `nvar` varyings into `var`.
#[inline(always)]
fn gather(lanes: &LaneVaryings, k: usize, nvar: usize, var: &mut Varyings) {
    for j in 0..nvar {
        var[j] = lanes[j][k];
    }
}

/// Fills `tri` into `tile`; `shade` gives the color of a fragment from its
/// interpolated varyings.
pub fn fill_triangle<F>(
    tile: &mut TileBuffer,
    tri: &RasterTri,
    planes: &[Plane],
    layout: &Layout,
    mut shade: F,
) where
    F: FnMut(&PrimInfo, &Varyings, u32, u32) -> [u8; 3],
{
    let mut lanes: LaneVaryings = [F32x8::default(); MAX_VARYINGS];
    let mut var = [0.0f32; MAX_VARYINGS];
    let nvar = layout.count;
    let mut colors = std::mem::take(&mut tile.color);
    walk_groups(tile, tri, |g| {
        interpolate_lanes(tri, planes, layout, g, &mut lanes);
        for k in passing(g.pass) {
            gather(&lanes, k, nvar, &mut var);
            colors[g.i + k] = pack(shade(tri.info, &var, g.px + k as u32, g.py));
        }
    });
    tile.color = colors;
}

/// Fragments queued for shading in bulk: up to [`QUEUE`] pixels of one
/// triangle that passed the depth test, structure of arrays. Kernels over
/// a queue are plain loops over its `n` entries, which the compiler
/// vectorizes at the width of the `simd` variant it compiles them for.
/// The rows come first, each on a 32-byte boundary
/// (`fragment::Work`'s doc).
#[repr(C, align(64))]
pub struct Frags {
    /// Tile index of each fragment's pixel.
    pub at: [u32; QUEUE],
    /// Each fragment's pixel, x in the low 16 bits and y in the high 16
    /// (a picture is at most 16384 pixels a side): one row stored by the
    /// walk instead of two ([`Frags::px`], [`Frags::py`]).
    pub pxy: [u32; QUEUE],
    /// Offsets of the pixel centers from the triangle's reference point.
    pub fx: [f32; QUEUE],
    pub fy: [f32; QUEUE],
    /// Fragments queued.
    pub n: usize,
    /// Which walk (a triangle in a tile) the queue is of: a count that
    /// changes with each walk, so that what a kernel keeps across one
    /// walk's queues is known stale at the next.
    pub walk: u64,
}

const _: () = assert!(
    crate::MAX_SIZE <= 1 << 16,
    "Frags::pxy holds 16 bits a coordinate"
);

/// Fragments per queue: a tile row and a group more.
pub const QUEUE: usize = TILE_SIZE as usize + LANES;

impl Default for Frags {
    fn default() -> Self {
        Frags::new()
    }
}

impl Frags {
    pub fn new() -> Frags {
        Frags {
            n: 0,
            at: [0; QUEUE],
            pxy: [0; QUEUE],
            fx: [0.0; QUEUE],
            fy: [0.0; QUEUE],
            walk: 0,
        }
    }

    #[inline(always)]
    fn push(&mut self, g: &Group) {
        let n = self.n;
        // The rows' next LANES entries taken once each (one bounds check a
        // row; the queue is shaded before it has fewer than LANES free).
        let r = n..n + LANES;
        let (Some(at), Some(pxy), Some(fx), Some(fy)) = (
            self.at.get_mut(r.clone()),
            self.pxy.get_mut(r.clone()),
            self.fx.get_mut(r.clone()),
            self.fy.get_mut(r),
        ) else {
            unreachable!("a queue with fewer than LANES free entries");
        };
        if g.pass == (1 << LANES) - 1 {
            // A whole group: eight fragments in a row, stored as lanes.
            for k in 0..LANES {
                at[k] = (g.i + k) as u32;
                pxy[k] = (g.px + k as u32) | g.py << 16;
                fx[k] = g.fx[k];
                fy[k] = g.fy;
            }
            self.n = n + LANES;
            return;
        }
        // At most LANES fragments: `c % LANES` is c, without a check.
        let mut c = 0;
        for k in passing(g.pass) {
            let (j, k) = (c % LANES, k % LANES);
            at[j] = (g.i + k) as u32;
            pxy[j] = (g.px + k as u32) | g.py << 16;
            fx[j] = g.fx[k];
            fy[j] = g.fy;
            c += 1;
        }
        self.n = n + c;
    }

    /// Fills the entries up to a whole group ([`Frags::lanes`]) with
    /// copies of the last fragment.
    #[inline(always)]
    fn pad(&mut self) {
        let (n, lanes) = (self.n, self.lanes());
        if n > 0 {
            for k in n..lanes {
                self.at[k] = self.at[n - 1];
                self.pxy[k] = self.pxy[n - 1];
                self.fx[k] = self.fx[n - 1];
                self.fy[k] = self.fy[n - 1];
            }
        }
    }

    /// `n` rounded up to whole groups of [`LANES`]: the kernels compute
    /// this many entries, the copies of the last fragment after `n` (by
    /// `Frags::pad`) only so that no loop ends in a scalar remainder.
    /// Computed where it is used, not stored, so that the compiler sees
    /// a multiple of [`LANES`] in a kernel compiled apart from the walk
    /// (a stored count gave the loops over `0..lanes` a scalar remainder
    /// loop, which ran).
    #[inline(always)]
    pub fn lanes(&self) -> usize {
        self.n.div_ceil(LANES) * LANES
    }

    /// Fragment `k`'s pixel column.
    #[inline(always)]
    pub fn px(&self, k: usize) -> u32 {
        self.pxy[k] & 0xffff
    }

    /// Fragment `k`'s pixel row.
    #[inline(always)]
    pub fn py(&self, k: usize) -> u32 {
        self.pxy[k] >> 16
    }

    /// Groups of [`LANES`] entries the kernels compute: `lanes / LANES`.
    #[inline(always)]
    pub fn groups(&self) -> usize {
        self.n.div_ceil(LANES)
    }

    /// The pixel-center offsets of group `g`.
    #[inline(always)]
    pub fn xy(&self, g: usize) -> (F32x8, F32x8) {
        (F32x8::load(&self.fx, g), F32x8::load(&self.fy, g))
    }

    /// Varying `plane` at every fragment (`w`: the perspective factors, or
    /// None for a screen-linear varying): [`Plane::at`] then the product,
    /// as [`interpolate`].
    #[inline(always)]
    pub fn plane(&self, plane: &Plane, w: Option<&[f32; QUEUE]>, out: &mut [f32; QUEUE]) {
        match w {
            None => {
                for g in 0..self.groups() {
                    let (x, y) = self.xy(g);
                    plane.at_points(x, y).store(out, g);
                }
            }
            Some(w) => {
                for g in 0..self.groups() {
                    let (x, y) = self.xy(g);
                    (plane.at_points(x, y) * F32x8::load(w, g)).store(out, g);
                }
            }
        }
    }

    /// The first `layout.count` varyings at every fragment, as
    /// [`interpolate`] gives them (`w`: working space for the perspective
    /// factors).
    #[inline(always)]
    pub fn varyings(
        &self,
        tri: &RasterTri,
        planes: &[Plane],
        layout: &Layout,
        w: &mut [f32; QUEUE],
        out: &mut [[f32; QUEUE]; MAX_VARYINGS],
    ) {
        self.w(tri, w);
        self.planes_except(tri, planes, layout, 0, w, out);
    }

    /// As [`Frags::varyings`] with the perspective factors `w` already
    /// computed ([`Frags::w`]), but not the varyings of mask `skip` (bit
    /// j: varying j), whose rows are left as they were.
    #[inline(always)]
    pub fn planes_except(
        &self,
        tri: &RasterTri,
        planes: &[Plane],
        layout: &Layout,
        skip: u32,
        w: &[f32; QUEUE],
        out: &mut [[f32; QUEUE]; MAX_VARYINGS],
    ) {
        let base = tri.planes as usize;
        if skip == 0 {
            for (j, out) in out.iter_mut().enumerate().take(layout.count) {
                let linear = layout.screen_linear & (1 << j) != 0;
                self.plane(&planes[base + j], (!linear).then_some(w), out);
            }
            return;
        }
        // The varyings to evaluate, one bit each (count ≤ MAX_VARYINGS =
        // 16): a loop over them only, not over every varying.
        const _: () = assert!(MAX_VARYINGS < 32);
        let mut todo = !skip & ((1u32 << layout.count) - 1);
        while todo != 0 {
            let j = todo.trailing_zeros() as usize;
            todo &= todo - 1;
            let linear = layout.screen_linear & (1 << j) != 0;
            self.plane(&planes[base + j], (!linear).then_some(w), &mut out[j]);
        }
    }

    /// Converts each fragment's color (`to_unorm8`, which clamps), packs
    /// it ([`pack`], lane-wise over whole groups) and writes it at the
    /// fragment's pixel (`packed`: working space).
    #[inline(always)]
    pub fn write_colors(
        &self,
        color: &[[f32; QUEUE]; 3],
        packed: &mut [Rgbx; QUEUE],
        colors: &mut [Rgbx],
    ) {
        let [r, g, b] = color;
        for (j, p) in packed
            .chunks_exact_mut(LANES)
            .take(self.groups())
            .enumerate()
        {
            let (r, g, b) = (F32x8::load(r, j), F32x8::load(g, j), F32x8::load(b, j));
            for k in 0..LANES {
                p[k] = pack_unorm8(r[k], g[k], b[k]);
            }
        }
        // The queue's pixels are in walk order (rows left to right, each
        // pixel once), so a whole group of entries whose last pixel is
        // LANES − 1 after its first is a row's run: written as one copy.
        let whole = self.n / LANES * LANES;
        for (at, p) in self.at[..whole]
            .chunks_exact(LANES)
            .zip(packed[..whole].chunks_exact(LANES))
        {
            let first = at[0] as usize;
            match colors.get_mut(first..first + LANES) {
                Some(out) if at[LANES - 1] as usize == first + LANES - 1 => out.copy_from_slice(p),
                _ => {
                    for (&at, &p) in at.iter().zip(p) {
                        colors[at as usize] = p;
                    }
                }
            }
        }
        for (&at, &p) in self.at[whole..self.n].iter().zip(&packed[whole..self.n]) {
            colors[at as usize] = p;
        }
    }

    /// 1/(1/w) at every fragment, as [`interpolate`].
    #[inline(always)]
    pub fn w(&self, tri: &RasterTri, out: &mut [f32; QUEUE]) {
        for g in 0..self.groups() {
            let (x, y) = self.xy(g);
            tri.inv_w.at_points(x, y).recip().store(out, g);
        }
    }
}

/// Fills `tri` into `tile` through a fragment queue: the passing pixels
/// are queued, and `shade` colors a full queue at a time (and the rest at
/// the end), writing `colors[at]`. Inlined whole into its caller, which is
/// compiled for a `simd` variant (`simd::dispatch_generic!`).
#[inline(always)]
pub fn fill_triangle_queued<F>(tile: &mut TileBuffer, tri: &RasterTri, frags: &mut Frags, shade: F)
where
    F: FnMut(&Frags, &mut [Rgbx]),
{
    fill_through_queue(tile, tri, frags, shade);
}

/// Fills `tri` into `tile` shading every group where it is, with no
/// queue: `shade` writes the colors of all [`LANES`] lanes of a group (those
/// that did not pass are computed too, from the offsets they would have,
/// and not written), which are written where the group passed. For a
/// program as cheap as the interpolated colors, where packing the passing
/// fragments of partial groups into a queue would cost more than the lanes
/// it saves.
#[inline(always)]
pub fn fill_triangle_in_place<W>(tile: &mut TileBuffer, tri: &RasterTri, mut shade: W)
where
    W: FnMut(&Group, &mut [Rgbx; LANES]),
{
    let mut colors = std::mem::take(&mut tile.color);
    let mut c = [0; LANES];
    walk_groups(
        tile,
        tri,
        #[inline(always)]
        |g| {
            shade(g, &mut c);
            match colors
                .get_mut(g.i..g.i + LANES)
                .and_then(|c| <&mut [Rgbx; LANES]>::try_from(c).ok())
            {
                Some(out) => write_passing(out, &c, g.pass),
                None => {
                    for k in passing(g.pass) {
                        colors[g.i + k] = c[k];
                    }
                }
            }
        },
    );
    tile.color = colors;
}

/// `out[k] = c[k]` for each lane k of `pass`, the others left as they
/// were: one select over the whole group (a group's lanes past its row or
/// its span are written back unchanged).
#[inline(always)]
fn write_passing(out: &mut [Rgbx; LANES], c: &[Rgbx; LANES], pass: u32) {
    if pass == (1 << LANES) - 1 {
        *out = *c;
        return;
    }
    crate::simd::select_lanes(out, c, pass);
}

/// The walk and the queue of [`fill_triangle_queued`].
#[inline(always)]
fn fill_through_queue<F>(tile: &mut TileBuffer, tri: &RasterTri, frags: &mut Frags, mut shade: F)
where
    F: FnMut(&Frags, &mut [Rgbx]),
{
    if tile.ids.is_empty() && fill_spans(tile, tri, frags, &mut shade) {
        return;
    }
    frags.n = 0;
    frags.walk = frags.walk.wrapping_add(1);
    let mut colors = std::mem::take(&mut tile.color);
    walk_groups(
        tile,
        tri,
        #[inline(always)]
        |g| queue_group(frags, g, &mut colors, &mut shade),
    );
    if frags.n > 0 {
        shade_queued(frags, &mut colors, &mut shade);
    }
    tile.color = colors;
}

/// Queues group `g`, and shades the queue when it is full (fewer than
/// [`LANES`] entries free): the walk's step of a queued fill.
#[inline(always)]
fn queue_group<F>(frags: &mut Frags, g: &Group, colors: &mut [Rgbx], shade: &mut F)
where
    F: FnMut(&Frags, &mut [Rgbx]),
{
    frags.push(g);
    if frags.n > QUEUE - LANES {
        shade_queued(frags, colors, shade);
    }
}

/// Shades the queue (padded to whole groups) and empties it.
#[inline(always)]
fn shade_queued<F>(frags: &mut Frags, colors: &mut [Rgbx], shade: &mut F)
where
    F: FnMut(&Frags, &mut [Rgbx]),
{
    frags.pad();
    shade(frags, colors);
    frags.n = 0;
}

/// `tri`'s box of pixels clipped to `tile` (x0, y0, x1, y1, inclusive),
/// None when they do not meet.
#[inline(always)]
fn tile_box(tile: &TileBuffer, tri: &RasterTri) -> Option<(i32, i32, i32, i32)> {
    let x0 = tri.bbox()[0].max(tile.x0 as i32);
    let y0 = tri.bbox()[1].max(tile.y0 as i32);
    let x1 = tri.bbox()[2].min((tile.x0 + tile.width) as i32 - 1);
    let y1 = tri.bbox()[3].min((tile.y0 + tile.height) as i32 - 1);
    (x0 <= x1 && y0 <= y1).then_some((x0, y0, x1, y1))
}

/// The group where a span kernel stopped at [`crate::simd::SpanStop::Tail`]
/// (a row's last, partial group the depth row cannot hold whole), as
/// [`visit`] takes it: tile index, lanes and their mask, pixel, offsets.
#[inline(always)]
#[allow(clippy::type_complexity)]
fn tail_group(
    tile: &TileBuffer,
    tri: &RasterTri,
    at: &crate::simd::SpanAt,
    (y0, spans): (i32, &[(i32, i32)]),
) -> ((usize, usize, u32), (i32, i32), F32x8, f32) {
    let (px, py) = (at.px, y0 + at.row as i32);
    let m = ((spans[at.row].1 - px + 1) as usize).min(LANES);
    let fy = py as f32 + 0.5 - tri.ref_y;
    let fx = centers_from(px, tri.ref_x);
    let i = ((py as u32 - tile.y0) * tile.width + (px as u32 - tile.x0)) as usize;
    ((i, m, (1 << m) - 1), (px, py), fx, fy)
}

/// Every row's span of `tri` in the box `x0..=x1` × `y0..=y1` of a tile
/// (at most [`TILE_SIZE`] rows), as [`walk_groups`] steps them (an empty
/// row's first past its last), and the number of rows.
#[inline(always)]
fn row_spans(
    tri: &RasterTri,
    (x0, y0, x1, y1): (i32, i32, i32, i32),
) -> ([(i32, i32); TILE_SIZE as usize], usize) {
    let e = edges(&tri.xs(), &tri.ys());
    let cy0 = y0 as i64 * SUBPIXEL_ONE + SUBPIXEL_ONE / 2;
    let mut steps = [
        EdgeStep::new(&e[0], cy0),
        EdgeStep::new(&e[1], cy0),
        EdgeStep::new(&e[2], cy0),
    ];
    let mut spans = [(1, 0); TILE_SIZE as usize];
    let rows = ((y1 - y0 + 1) as usize).min(spans.len());
    // An empty row is any `lo > hi` (as the span kernels take it).
    for span in &mut spans[..rows] {
        let (lo, hi) = step_bounds(&steps, x0, x1);
        *span = (lo as i32, hi as i32);
        for s in &mut steps {
            s.next_row();
        }
    }
    (spans, rows)
}

/// The span kernels' view of `tri`'s rows from `y0` in `tile`.
#[inline(always)]
fn spans_of<'s>(
    tile: &TileBuffer,
    tri: &RasterTri,
    y0: i32,
    spans: &'s [(i32, i32)],
) -> crate::simd::Spans<'s> {
    crate::simd::Spans {
        spans,
        y0,
        tri: tile_tri(tile, tri),
    }
}

/// `tri` in `tile` as the fill kernels place and test it.
#[inline(always)]
fn tile_tri(tile: &TileBuffer, tri: &RasterTri) -> crate::simd::TileTri {
    crate::simd::TileTri {
        tile: (tile.x0, tile.y0, tile.width),
        ref_x: tri.ref_x,
        ref_y: tri.ref_y,
        za: tri.z.a,
        zdx: tri.z.dx,
        zdy: tri.z.dy,
    }
}

/// The narrowest box (in pixels, less one) [`fill_gouraud_spans`] takes:
/// for narrower triangles its per-row setup (the varyings' row terms, the
/// rows stepped first) costs more than the compiled walk's groups.
const WIDE: usize = 3 * LANES;

/// The fewest rows (less one) of a narrow triangle [`fill_gouraud_narrow`]
/// takes: the kernel's setup costs more than the compiled walk's rows on
/// fewer.
const TALL: i32 = 2;

/// The in-place fill of the interpolated vertex colors (`colors`: their
/// planes, `linear`: which are screen-linear) with each triangle's row
/// spans walked and shaded by [`crate::simd::gouraud_spans`] (AVX2: the
/// same depths, ids and colors as [`fill_triangle_in_place`] with the
/// Gouraud program), or, for a triangle at most one group wide in the
/// tile and at least `TALL` + 1 rows high, by [`crate::simd::gouraud_narrow`]
/// (`fill_gouraud_narrow`): false, with nothing done, where those kernels
/// are not the variant's, or the triangle is narrower than `WIDE` but
/// wider than a group, or narrow and shorter.
#[inline(always)]
pub fn fill_gouraud_spans(
    tile: &mut TileBuffer,
    tri: &RasterTri,
    colors: [&Plane; 3],
    linear: [bool; 3],
) -> bool {
    if crate::simd::isa() != crate::simd::Isa::Avx2 {
        return false;
    }
    let Some((x0, y0, x1, y1)) = tile_box(tile, tri) else {
        return true;
    };
    let narrow = x1 - x0 < LANES as i32;
    if (narrow && y1 - y0 < TALL) || (!narrow && x1 - x0 < WIDE as i32) {
        return false;
    }
    let coefs = |p: &Plane| (p.a, p.dx, p.dy);
    let planes = (coefs(&tri.inv_w), colors.map(coefs), linear);
    if narrow {
        return fill_gouraud_narrow(tile, tri, (x0, y0, x1, y1), planes);
    }
    let (spans, rows) = row_spans(tri, (x0, y0, x1, y1));
    let walk = spans_of(tile, tri, y0, &spans[..rows]);
    let mut at = crate::simd::SpanAt::START;
    loop {
        let (depth, color, ids) = (&mut tile.depth, &mut tile.color, &mut tile.ids);
        let stop = crate::simd::gouraud_spans(&walk, planes, depth, color, (ids, tile.id), &mut at);
        match stop {
            Some(crate::simd::SpanStop::Tail) => {
                // As `fill_triangle_in_place` fills it.
                let (lanes, pixel, fx, fy) = tail_group(tile, tri, &at, (y0, &spans));
                let mut out = std::mem::take(&mut tile.color);
                let mut write = |g: &Group| {
                    let w = group_w(tri, g);
                    for k in passing(g.pass) {
                        let c: [f32; 3] = std::array::from_fn(|c| {
                            group_plane(colors[c], g, (!linear[c]).then_some(w))[k]
                        });
                        out[g.i + k] = pack_unorm8(c[0], c[1], c[2]);
                    }
                };
                visit::<true, _>(tile, tri, lanes, pixel, fx, fy, &mut write);
                tile.color = out;
                (at.row, at.px) = (at.row + 1, i32::MIN);
            }
            Some(_) => return true,
            None => unreachable!("gouraud_spans is the AVX2 variant's"),
        }
    }
}

/// [`fill_gouraud_spans`] for a narrow triangle (box `x0..=x1` ×
/// `y0..=y1` in the tile, x1 − x0 < [`LANES`]): its rows' covers as
/// `walk_narrow` makes them, shaded by [`crate::simd::gouraud_narrow`].
/// False, with nothing done, where the last row's group would run past
/// the depth buffer (the in-place fill tests that one lane by lane).
#[inline(always)]
fn fill_gouraud_narrow(
    tile: &mut TileBuffer,
    tri: &RasterTri,
    (x0, y0, x1, y1): (i32, i32, i32, i32),
    planes: crate::simd::GouraudPlanes,
) -> bool {
    let last = ((y1 as u32 - tile.y0) * tile.width + (x0 as u32 - tile.x0)) as usize;
    if last + LANES > tile.depth.len() {
        return false;
    }
    let mut covers = [0u8; crate::simd::TILE_ROWS];
    let rows = narrow_rows(tri, (x0, y0, x1, y1), &mut covers);
    let lanes = ((1u32 << (x1 - x0 + 1)) - 1) as u8;
    for c in &mut covers[..rows] {
        *c &= lanes;
    }
    let narrow = crate::simd::NarrowRows {
        covers: &covers[..rows],
        x0,
        y0,
        tri: tile_tri(tile, tri),
    };
    let (depth, color, ids) = (&mut tile.depth, &mut tile.color, &mut tile.ids);
    crate::simd::gouraud_narrow(&narrow, planes, depth, color, (ids, tile.id))
}

/// [`fill_through_queue`] with the row spans walked by
/// [`crate::simd::walk_spans`] (AVX2: the same depths and the same queue
/// as [`walk_groups`] with [`Frags::push`]): false, with nothing done,
/// where that kernel is not the variant's, where the triangle is narrow
/// (`walk_narrow`) or the tile keeps a stencil of ids.
#[inline(always)]
fn fill_spans<F>(tile: &mut TileBuffer, tri: &RasterTri, frags: &mut Frags, shade: &mut F) -> bool
where
    F: FnMut(&Frags, &mut [Rgbx]),
{
    if crate::simd::isa() != crate::simd::Isa::Avx2 || !tile.ids.is_empty() {
        return false;
    }
    let Some((x0, y0, x1, y1)) = tile_box(tile, tri) else {
        return true;
    };
    frags.walk = frags.walk.wrapping_add(1);
    frags.n = 0;
    let mut colors = std::mem::take(&mut tile.color);
    if x1 - x0 < LANES as i32 {
        // Narrow: `walk_groups`' own walk of it.
        // The closure inlined (an attribute a closure can carry only as an
        // argument): one compiled apart is compiled for the baseline, not
        // for the variant of the walk.
        let mut group = std::convert::identity(
            #[inline(always)]
            |g: &Group| queue_group(frags, g, &mut colors, shade),
        );
        walk_narrow(tile, tri, (x0, y0, x1, y1), &mut group);
        if frags.n > 0 {
            shade_queued(frags, &mut colors, shade);
        }
        tile.color = colors;
        return true;
    }
    let (spans, rows) = row_spans(tri, (x0, y0, x1, y1));
    let walk = spans_of(tile, tri, y0, &spans[..rows]);
    let mut at = crate::simd::SpanAt::START;
    loop {
        let mut queue = crate::simd::QueueRows {
            at: &mut frags.at,
            pxy: &mut frags.pxy,
            fx: &mut frags.fx,
            fy: &mut frags.fy,
        };
        let limit = QUEUE - LANES;
        let stop = crate::simd::walk_spans(&walk, &mut tile.depth, &mut queue, &mut at, limit);
        frags.n = at.n;
        match stop {
            Some(crate::simd::SpanStop::Done) => break,
            Some(crate::simd::SpanStop::Full) => {
                shade_queued(frags, &mut colors, shade);
                at.n = 0;
            }
            Some(crate::simd::SpanStop::Tail) => {
                // Lane by lane, as `walk_groups` tests it.
                let (lanes, pixel, fx, fy) = tail_group(tile, tri, &at, (y0, &spans));
                let mut push = |g: &Group| queue_group(frags, g, &mut colors, shade);
                visit::<true, _>(tile, tri, lanes, pixel, fx, fy, &mut push);
                (at.row, at.px, at.n) = (at.row + 1, i32::MIN, frags.n);
            }
            None => unreachable!("walk_spans is the AVX2 variant's"),
        }
    }
    if frags.n > 0 {
        shade_queued(frags, &mut colors, shade);
    }
    tile.color = colors;
    true
}

/// Packs one fragment's color as [`Frags::write_colors`] does.
#[inline(always)]
pub fn pack_unorm8(r: f32, g: f32, b: f32) -> Rgbx {
    to_unorm8_fast(r) as u32 | (to_unorm8_fast(g) as u32) << 8 | (to_unorm8_fast(b) as u32) << 16
}

/// Fills `tri` into `tile` in one color (flat shading: no varying).
pub fn fill_triangle_flat(tile: &mut TileBuffer, tri: &RasterTri, color: [u8; 3]) {
    let mut colors = std::mem::take(&mut tile.color);
    let color = pack(color);
    walk_groups(tile, tri, |g| {
        for k in passing(g.pass) {
            colors[g.i + k] = color;
        }
    });
    tile.color = colors;
}

/// Fragments shaded together by [`fill_triangle_batched`].
pub const BATCH: usize = crate::lanes::LANES;

/// As [`fill_triangle`], but the fragments that pass the depth test are
/// shaded [`BATCH`] at a time: `shade` gets their varyings (the first `n`
/// entries are real) and their indices in the tile, and writes their
/// colors. Coverage, depth and the varyings are exactly those of
/// [`fill_triangle`]; only the color writes are deferred, which is safe
/// since a triangle visits each pixel once.
pub fn fill_triangle_batched<F>(
    tile: &mut TileBuffer,
    tri: &RasterTri,
    planes: &[Plane],
    layout: &Layout,
    mut shade: F,
) where
    F: FnMut(&PrimInfo, &[Varyings; BATCH], usize, &[usize; BATCH], &mut [[u8; 3]; BATCH]),
{
    let mut lanes: LaneVaryings = [F32x8::default(); MAX_VARYINGS];
    let mut vars = [[0.0f32; MAX_VARYINGS]; BATCH];
    let mut at = [0usize; BATCH];
    let mut out = [[0u8; 3]; BATCH];
    let mut n = 0;
    let nvar = layout.count;
    let mut colors = std::mem::take(&mut tile.color);
    walk_groups(tile, tri, |g| {
        interpolate_lanes(tri, planes, layout, g, &mut lanes);
        for k in passing(g.pass) {
            gather(&lanes, k, nvar, &mut vars[n]);
            at[n] = g.i + k;
            n += 1;
            if n == BATCH {
                shade(tri.info, &vars, n, &at, &mut out);
                for m in 0..n {
                    colors[at[m]] = pack(out[m]);
                }
                n = 0;
            }
        }
    });
    if n > 0 {
        shade(tri.info, &vars, n, &at, &mut out);
        for k in 0..n {
            colors[at[k]] = pack(out[k]);
        }
    }
    tile.color = colors;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::raster::setup::{bound_snapped, pixel_center, TriRecord};

    /// The edges of a random fixed-point triangle, oriented positively
    /// (None for zero area).
    fn oriented_edges(x: &mut [i64; 3], y: &mut [i64; 3]) -> Option<[Edge; 3]> {
        crate::raster::setup::orient(x, y).then(|| edges(x, y))
    }

    #[test]
    fn division_by_doubles_equals_integer_division() {
        let mut seed = 11u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            seed
        };
        let big = (1i64 << 52) - 1;
        let mut ks = vec![
            0,
            1,
            -1,
            big,
            -big,
            big + 1,
            -big - 1,
            i64::MAX,
            i64::MIN + 1,
        ];
        let mut ss = vec![1, 2, 3, 255, 256, 257, big, big + 1, i64::MAX];
        for _ in 0..200_000 {
            let bits = rnd() % 63;
            ks.push((rnd() as i64) >> (63 - bits));
            ss.push(((rnd() >> (rnd() % 63)) as i64).max(1));
        }
        for (i, &k) in ks.iter().enumerate() {
            for &s in [ss[i % ss.len()], ss[(i * 7 + 3) % ss.len()], 256 * 37].iter() {
                let want = (k.div_euclid(s), k.rem_euclid(s));
                assert_eq!(div_rem_euclid(k, s), want, "{k} / {s}");
                // Near multiples, where the rounded quotient is an integer.
                for d in [-1, 0, 1] {
                    let m = (k / s).saturating_mul(s).saturating_add(d);
                    assert_eq!(
                        div_rem_euclid(m, s),
                        (m.div_euclid(s), m.rem_euclid(s)),
                        "{m} / {s}"
                    );
                }
            }
        }
    }

    #[test]
    fn stepped_spans_equal_divided_spans() {
        let mut seed = 7u64;
        let mut rnd = |m: i64| {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
            ((seed >> 33) as i64) % m
        };
        for t in 0..20000 {
            // Small and huge triangles, some with far-off corners.
            let range = if t % 3 == 0 { 4000 * 256 } else { 60 * 256 };
            let mut x = [rnd(range), rnd(range), rnd(range)].map(|v| v - range / 4);
            let mut y = [rnd(range), rnd(range), rnd(range)].map(|v| v - range / 4);
            if t % 7 == 0 {
                y[1] = y[0]; // a horizontal edge
            }
            let Some(e) = oriented_edges(&mut x, &mut y) else {
                continue;
            };
            let y0 = rnd(50) as i32 - 10;
            let mut steps = [
                EdgeStep::new(&e[0], pixel_center(y0 as i64)),
                EdgeStep::new(&e[1], pixel_center(y0 as i64)),
                EdgeStep::new(&e[2], pixel_center(y0 as i64)),
            ];
            for py in y0..y0 + 80 {
                let want = row_span(&e, pixel_center(py as i64), -5, 70);
                assert_eq!(step_span(&steps, -5, 70), want, "row {py} of {x:?} {y:?}");
                for s in &mut steps {
                    s.next_row();
                }
            }
        }
    }

    #[test]
    fn interpolated_lanes_equal_scalar_interpolation_under_every_variant() {
        use crate::raster::setup::{setup_triangle, WinVertex};
        let mut seed = 11u32;
        let mut rnd = || {
            seed = seed.wrapping_mul(1664525).wrapping_add(1013904223);
            (seed >> 8) as f32 / (1u32 << 24) as f32
        };
        let mut layout = Layout::default();
        layout.reserve(5, false);
        layout.reserve(3, true);
        let variants = crate::simd::Variants::hold();
        for isa in crate::simd::available() {
            assert!(variants.force(isa));
            for _ in 0..300 {
                let v: [WinVertex; 3] = std::array::from_fn(|_| WinVertex {
                    x: rnd() * 60.0,
                    y: rnd() * 60.0,
                    z: rnd(),
                    inv_w: 0.1 + rnd(),
                    var: std::array::from_fn(|_| rnd() * 4.0 - 2.0),
                });
                let mut arena = Vec::new();
                let info = PrimInfo::default();
                let Some(rec) = setup_triangle([&v[0], &v[1], &v[2]], &layout, 64, 64, &mut arena)
                else {
                    continue;
                };
                let t = RasterTri::new(&rec, &info, 0);
                let g = Group {
                    i: 0,
                    px: 3,
                    py: 5,
                    fx: F32x8::from_fn(|k| (3 + k) as f32 + 0.5 - t.ref_x),
                    fy: 5.5 - t.ref_y,
                    pass: 0xff,
                };
                let mut lanes: LaneVaryings = [F32x8::default(); MAX_VARYINGS];
                interpolate_lanes(&t, &arena, &layout, &g, &mut lanes);
                for k in 0..LANES {
                    let mut var = [0.0; MAX_VARYINGS];
                    interpolate(&t, &arena, &layout, g.fx[k], g.fy, &mut var);
                    for j in 0..layout.count {
                        assert_eq!(lanes[j][k].to_bits(), var[j].to_bits(), "{isa:?} lane {k}");
                    }
                }
            }
        }
    }

    /// Queued fragments' colors land at their pixels, whether a group of
    /// entries is one row's run (copied whole) or not (scattered).
    #[test]
    fn queued_colors_are_written_at_their_pixels() {
        let mut seed = 21u64;
        let mut rnd = |m: u64| {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
            (seed >> 33) % m
        };
        for _ in 0..2000 {
            let mut f = Frags::new();
            let mut i = rnd(20) as usize;
            while f.n <= QUEUE - LANES && i + LANES <= 64 * 64 {
                let pass = match rnd(3) {
                    0 => 0xff,
                    _ => rnd(256) as u32,
                };
                let g = Group {
                    i,
                    px: 0,
                    py: 0,
                    fx: F32x8::splat(0.0),
                    fy: 0.0,
                    pass,
                };
                f.push(&g);
                i += LANES + rnd(3) as usize * rnd(70) as usize;
            }
            f.pad();
            let color: [[f32; QUEUE]; 3] = std::array::from_fn(|c| {
                std::array::from_fn(|k| ((k * 3 + c) % 256) as f32 / 255.0)
            });
            let mut packed = [0; QUEUE];
            let (mut got, mut want) = (vec![7; 64 * 64], vec![7; 64 * 64]);
            f.write_colors(&color, &mut packed, &mut got);
            for k in 0..f.n {
                want[f.at[k] as usize] = pack_unorm8(color[0][k], color[1][k], color[2][k]);
            }
            assert_eq!(got, want);
        }
    }

    #[test]
    fn in_place_groups_write_exactly_their_passing_lanes() {
        let mut seed = 5u64;
        let mut rnd = |m: u64| {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
            (seed >> 33) % m
        };
        // Under every variant this CPU has (`simd::select_lanes`).
        let variants = crate::simd::Variants::hold();
        for isa in crate::simd::available() {
            assert!(variants.force(isa));
            for case in 0..3000 {
                let pass = match case % 3 {
                    0 => 0xff,
                    _ => rnd(256) as u32,
                };
                let old: [Rgbx; LANES] = std::array::from_fn(|_| rnd(1 << 24) as u32);
                let c: [Rgbx; LANES] = std::array::from_fn(|_| rnd(1 << 24) as u32);
                let mut got = old;
                write_passing(&mut got, &c, pass);
                for k in 0..LANES {
                    let want = if pass & (1 << k) != 0 { c[k] } else { old[k] };
                    assert_eq!(got[k], want, "{isa:?}: pass {pass:#x}, lane {k}");
                }
            }
        }
    }

    #[test]
    fn row_span_is_exactly_the_covered_centers() {
        let mut seed = 99u64;
        let mut rnd = |m: i64| {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
            ((seed >> 33) as i64) % m
        };
        for _ in 0..3000 {
            let mut x = [rnd(40 * 256), rnd(40 * 256), rnd(40 * 256)];
            let mut y = [rnd(40 * 256), rnd(40 * 256), rnd(40 * 256)];
            let Some(e) = oriented_edges(&mut x, &mut y) else {
                continue;
            };
            for py in 0..40 {
                let cy = pixel_center(py);
                let want: Vec<i32> = (0..40)
                    .filter(|&px| e.iter().all(|g| g.at(pixel_center(px), cy) >= 0))
                    .map(|px| px as i32)
                    .collect();
                let got: Vec<i32> = match row_span(&e, cy, 0, 39) {
                    Some((a, b)) => (a..=b).collect(),
                    None => vec![],
                };
                assert_eq!(got, want, "row {py} of {x:?} {y:?}");
            }
        }
    }

    /// Every pixel center each walk visits, narrow or not, is exactly one
    /// the three edge functions cover, in a tile away from the origin.
    #[test]
    fn walks_visit_exactly_the_covered_centers() {
        let mut seed = 5u64;
        let mut rnd = |m: i64| {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
            ((seed >> 33) as i64) % m
        };
        let (tx, ty) = (64u32, 128u32);
        let (mut small, mut slivers) = (0, 0);
        for t in 0..4000 {
            // Mostly narrow triangles (up to 12 pixels wide), some wide,
            // some within 4×4 pixels, and slivers 12000 pixels tall (too
            // big for the 32-bit edges of the narrow walk).
            let (w, h) = match t % 8 {
                0 | 4 => (80 * 256, 40 * 256),
                1 | 5 => (4 * 256, 4 * 256),
                7 => (10 * 256, 12_000 * 256),
                _ => (12 * 256, 40 * 256),
            };
            let oy = if t % 8 == 7 { -6000 * 256 } else { 124 * 256 };
            let (ox, oy) = (60 * 256 + rnd(20 * 256), oy + rnd(20 * 256));
            let mut x = [ox + rnd(w), ox + rnd(w), ox + rnd(w)];
            let mut y = [oy + rnd(h), oy + rnd(h), oy + rnd(h)];
            let Some(e) = oriented_edges(&mut x, &mut y) else {
                continue;
            };
            let bbox = match bound_snapped(x, y, 4096, 4096) {
                Some((_, _, bbox)) => bbox,
                // Covers no center: an empty box.
                None => [1, 1, 0, 0],
            };
            if t % 4 == 1 && bbox[0] <= bbox[2] {
                small += 1;
            }
            if t % 8 == 7 && bbox[0] <= bbox[2] && bbox[1] <= 192 && bbox[3] >= 128 {
                slivers += 1;
            }
            let rec = TriRecord {
                x: x.map(|v| v as i32),
                y: y.map(|v| v as i32),
                bbox: bbox.map(|v| v as u16),
                ref_x: 0.0,
                ref_y: 0.0,
                z: Plane::default(),
                inv_w: Plane::default(),
            };
            let tri = RasterTri::new(&rec, &PrimInfo::NONE, 0);
            let mut tile = TileBuffer::new(tx, ty, 64, 64, [0; 3]);
            let mut got = Vec::new();
            walk_groups(&mut tile, &tri, |g| {
                for k in passing(g.pass) {
                    got.push((g.px + k as u32, g.py));
                }
            });
            got.sort_unstable();
            let mut want = Vec::new();
            for py in ty..ty + 64 {
                for px in tx..tx + 64 {
                    let (cx, cy) = (pixel_center(px as i64), pixel_center(py as i64));
                    if e.iter().all(|g| g.at(cx, cy) >= 0) {
                        want.push((px, py));
                    }
                }
            }
            want.sort_unstable();
            assert_eq!(got, want, "{x:?} {y:?}");
        }
        assert!(small > 300, "{small} small boxes");
        assert!(slivers > 100, "{slivers} slivers through the tile");
    }

    /// What a fill through the queue did: each shaded queue (its entries'
    /// tile index, pixel and offsets' bits) and the depths it left.
    type Trace = (Vec<Vec<(u32, u32, u32, u32)>>, Vec<u32>);

    fn trace(tile: &mut TileBuffer, tri: &RasterTri, spans: bool) -> Trace {
        let mut frags = Frags::new();
        let mut queues = Vec::new();
        let mut shade = |f: &Frags, _: &mut [Rgbx]| {
            let q = (0..f.n).map(|k| (f.at[k], f.pxy[k], f.fx[k].to_bits(), f.fy[k].to_bits()));
            queues.push(q.collect::<Vec<_>>());
        };
        if spans {
            assert!(fill_spans(tile, tri, &mut frags, &mut shade));
        } else {
            // `fill_through_queue` without `fill_spans`.
            frags.n = 0;
            let mut colors = std::mem::take(&mut tile.color);
            walk_groups(tile, tri, |g| {
                queue_group(&mut frags, g, &mut colors, &mut shade)
            });
            if frags.n > 0 {
                shade_queued(&mut frags, &mut colors, &mut shade);
            }
            tile.color = colors;
        }
        (queues, tile.depth.iter().map(|d| d.to_bits()).collect())
    }

    /// A random value in 0..m, from `seed`.
    fn rnd(seed: &mut u64, m: i64) -> i64 {
        *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
        ((*seed >> 33) as i64) % m
    }

    /// A random plane, its values about ±scale over the tile.
    fn random_plane(seed: &mut u64, scale: f32) -> Plane {
        let mut f = || (rnd(seed, 1000) as f32 - 500.0) / 997.0 * scale;
        Plane {
            a: f(),
            dx: f() / 64.0,
            dy: f() / 64.0,
        }
    }

    /// A random triangle of up to `size` subpixels a side near pixel
    /// (x, y), with a random depth plane (None: no area or no center).
    fn random_tri(seed: &mut u64, (x, y): (i64, i64), size: i64) -> Option<TriRecord> {
        let (ox, oy) = (x * 256 + rnd(seed, 30 * 256), y * 256 + rnd(seed, 30 * 256));
        let mut x = [0; 3].map(|_| ox + rnd(seed, size));
        let mut y = [0; 3].map(|_| oy + rnd(seed, size));
        if !crate::raster::setup::orient(&mut x, &mut y) {
            return None;
        }
        let (_, _, bbox) = bound_snapped(x, y, 4096, 4096)?;
        Some(TriRecord {
            x: x.map(|v| v as i32),
            y: y.map(|v| v as i32),
            bbox: bbox.map(|v| v as u16),
            ref_x: x[0] as f32 / 256.0,
            ref_y: y[0] as f32 / 256.0,
            z: random_plane(seed, 1.0),
            inv_w: Plane::default(),
        })
    }

    /// Tile (128, 64), whole or cut short at the picture's edge by case
    /// `t`, its depths with ties, ±∞ and NaN.
    fn random_tile(seed: &mut u64, t: usize) -> TileBuffer {
        let (w, h) = [(64, 64), (61, 64), (37, 13)][t % 3];
        let mut tile = TileBuffer::new(128, 64, w, h, [0; 3]);
        for d in tile.depth.iter_mut() {
            *d = match rnd(seed, 40) {
                0 => f32::NAN,
                1 => f32::NEG_INFINITY,
                2..=20 => f32::INFINITY,
                r => (r as f32 * 25.0 - 500.0) / 997.0,
            };
        }
        tile
    }

    /// A tile with `tile`'s buffers.
    fn copy_of(tile: &TileBuffer) -> TileBuffer {
        let mut other = TileBuffer::new(tile.x0, tile.y0, tile.width, tile.height, [0; 3]);
        other.depth.clone_from(&tile.depth);
        other.color.clone_from(&tile.color);
        other.ids.clone_from(&tile.ids);
        other.id = tile.id;
        other
    }

    /// The AVX2 span walk (`simd::walk_spans` in `fill_spans`) leaves the
    /// same depths and shades the same queues, entry for entry and bit for
    /// bit, as the walk of every variant: wide, narrow and partly hidden
    /// triangles, tiles cut short at the picture's edge (a span's last
    /// group past the depth row), depths with ties, ±∞ and NaN.
    #[test]
    fn span_walk_is_the_walk() {
        let variants = crate::simd::Variants::hold();
        if !variants.force(crate::simd::Isa::Avx2) {
            return;
        }
        let mut seed = 17u64;
        let mut flushes = 0;
        for t in 0..3000 {
            let size = if t % 5 == 0 { 12 * 256 } else { 90 * 256 };
            let Some(rec) = random_tri(&mut seed, (120, 56), size) else {
                continue;
            };
            let tri = RasterTri::new(&rec, &PrimInfo::NONE, 0);
            let mut tile = random_tile(&mut seed, t);
            let mut other = copy_of(&tile);
            let want = trace(&mut tile, &tri, false);
            let got = trace(&mut other, &tri, true);
            flushes += want.0.len();
            assert_eq!(
                got, want,
                "triangle {t}: {tri:?} in a {}×{} tile",
                tile.width, tile.height
            );
        }
        assert!(flushes > 3000, "{flushes} queues");
    }

    /// The AVX2 Gouraud span fill (`fill_gouraud_spans`) leaves the same
    /// depths, stencil ids and colors, bit for bit, as the in-place fill
    /// of every variant: wide and partly hidden triangles, tiles cut short
    /// at the picture's edge, perspective and screen-linear colors over
    /// and out of [0, 1], depths with ties, ±∞ and NaN.
    #[test]
    fn gouraud_span_fill_is_the_in_place_fill() {
        let variants = crate::simd::Variants::hold();
        if !variants.force(crate::simd::Isa::Avx2) {
            return;
        }
        let mut seed = 23u64;
        let (mut taken, mut narrow) = (0, 0);
        for t in 0..4000 {
            // Every fourth one small: narrow ones (`gouraud_narrow`).
            let size = if t % 4 == 3 { 9 * 256 } else { 100 * 256 };
            let Some(mut rec) = random_tri(&mut seed, (110, 50), size) else {
                continue;
            };
            rec.inv_w = random_plane(&mut seed, 0.01);
            rec.inv_w.a = 1.0 + rec.inv_w.a.abs() * 100.0;
            let tri = RasterTri::new(&rec, &PrimInfo::NONE, 0);
            let colors = [0; 3].map(|_| random_plane(&mut seed, 2.0));
            let linear = [t % 2 == 0, t % 4 < 2, t % 5 == 0];
            let mut tile = random_tile(&mut seed, t);
            for c in tile.color.iter_mut() {
                *c = rnd(&mut seed, 1 << 24) as u32;
            }
            if t % 2 == 1 {
                tile.ids = vec![0; tile.depth.len()];
                tile.id = 7;
            }
            let mut other = copy_of(&tile);
            fill_triangle_in_place(&mut tile, &tri, |g: &Group, out: &mut [Rgbx; LANES]| {
                let w = group_w(&tri, g);
                let c: [F32x8; 3] =
                    std::array::from_fn(|c| group_plane(&colors[c], g, (!linear[c]).then_some(w)));
                for (k, o) in out.iter_mut().enumerate() {
                    *o = pack_unorm8(c[0][k], c[1][k], c[2][k]);
                }
            });
            let planes = [&colors[0], &colors[1], &colors[2]];
            if !fill_gouraud_spans(&mut other, &tri, planes, linear) {
                continue;
            }
            taken += 1;
            narrow += (tri.bbox()[2] - tri.bbox()[0] < LANES as i32) as usize;
            let bits = |t: &TileBuffer| t.depth.iter().map(|d| d.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&other), bits(&tile), "depths, triangle {t}");
            assert_eq!(other.ids, tile.ids, "ids, triangle {t}");
            assert_eq!(other.color, tile.color, "colors, triangle {t}");
        }
        assert!(taken > 1000, "{taken} triangles through the kernels");
        assert!(narrow > 300, "{narrow} narrow triangles through the kernel");
    }
}
