//! Triangle setup: snapping to the sub-pixel grid, orientation, the pixel
//! bounding box, and plane equations (value at a reference point plus
//! screen-space gradients) for depth, 1/w and the varyings — a/w for
//! hyperbolic (perspective-correct, the unit's §4.3.2) interpolation, a
//! itself for screen-linear interpolation. Computed in f64 so that huge and
//! tiny triangles alike get stable gradients.

use crate::varyings::{Layout, Varyings};

/// Sub-pixel precision: 1/256 of a pixel.
pub const SUBPIXEL_BITS: u32 = 8;
pub const SUBPIXEL_ONE: i64 = 1 << SUBPIXEL_BITS;
const HALF: i64 = SUBPIXEL_ONE / 2;

/// A vertex after the perspective division and the viewport transformation.
#[derive(Clone, Copy, Debug)]
pub struct WinVertex {
    /// Image coordinates: x right, y down, in pixels.
    pub x: f32,
    pub y: f32,
    /// Window depth in [0, 1].
    pub z: f32,
    /// 1 / w_clip.
    pub inv_w: f32,
    pub var: Varyings,
}

/// a(x, y) = a + dx·(x − ref_x) + dy·(y − ref_y).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Plane {
    pub a: f32,
    pub dx: f32,
    pub dy: f32,
}

/// A triangle ready for the tiles, as a chunk stores it: 64 bytes, one
/// cache line (a big frame's records do not stay in cache between their
/// assembly and their fill: at 128 bytes, with the triangle's
/// [`PrimInfo`] and its planes' index inside, the 1080p OBJ of a million
/// triangles spent about 8 % more time at 1 thread, 14 % at 2, than at
/// 64 bytes fewer). What else a fill needs comes beside it
/// ([`RasterTri`]).
#[derive(Clone, Copy, Debug, Default)]
#[repr(C, align(64))]
pub struct TriRecord {
    /// Fixed-point corners, ordered so that the edge functions are
    /// positive inside (within ±2³¹ / 256 pixels: `bound_snapped` drops
    /// a triangle with a corner farther out).
    pub x: [i32; 3],
    pub y: [i32; 3],
    /// Pixels whose centers may be covered: min x, min y, max x, max y
    /// (inclusive; a picture is at most `MAX_SIZE` ≤ 2¹⁶ pixels a side).
    pub bbox: [u16; 4],
    pub ref_x: f32,
    pub ref_y: f32,
    pub z: Plane,
    pub inv_w: Plane,
}

const _: () = assert!(std::mem::size_of::<TriRecord>() == 64);
const _: () = assert!(crate::MAX_SIZE <= 1 << 16);

impl TriRecord {
    /// The corners' fixed-point x, widened for the edge functions.
    #[inline(always)]
    pub fn xs(&self) -> [i64; 3] {
        self.x.map(i64::from)
    }

    /// The corners' fixed-point y, widened for the edge functions.
    #[inline(always)]
    pub fn ys(&self) -> [i64; 3] {
        self.y.map(i64::from)
    }

    /// The pixel box (min x, min y, max x, max y, inclusive).
    #[inline(always)]
    pub fn bbox(&self) -> [i32; 4] {
        self.bbox.map(i32::from)
    }
}

/// A triangle as a fill sees it: its record ([`TriRecord`], reached
/// through `Deref`), what the fragment stage knows of its primitive, and
/// where its varyings' planes start in its chunk's plane arena.
#[derive(Clone, Copy, Debug)]
pub struct RasterTri<'a> {
    pub record: &'a TriRecord,
    pub info: &'a PrimInfo,
    /// First of this triangle's varying planes in its chunk's arena.
    pub planes: u32,
    /// `info.draw`, known from its chunk (a fill that needs nothing else
    /// of `info` does not read it).
    pub draw: u32,
}

impl<'a> RasterTri<'a> {
    #[inline(always)]
    pub fn new(record: &'a TriRecord, info: &'a PrimInfo, planes: u32) -> RasterTri<'a> {
        RasterTri {
            record,
            info,
            planes,
            draw: info.draw,
        }
    }
}

impl std::ops::Deref for RasterTri<'_> {
    type Target = TriRecord;
    #[inline(always)]
    fn deref(&self) -> &TriRecord {
        self.record
    }
}

/// What the fragment stage needs to know of the primitive a fragment came from.
#[derive(Clone, Copy, Debug, Default)]
pub struct PrimInfo {
    /// The draw (shape) it belongs to.
    pub draw: u32,
    /// The index of the mesh triangle it came from.
    pub triangle: u32,
    /// Seen from behind (clockwise on screen).
    pub back: bool,
    /// The provoking vertex's color, for flat shading.
    pub flat: [f32; 3],
}

impl PrimInfo {
    /// What a triangle of a draw that keeps no `PrimInfo`s shows
    /// (`assembly::Primitives::keep_info`).
    pub const NONE: PrimInfo = PrimInfo {
        draw: 0,
        triangle: 0,
        back: false,
        flat: [0.0; 3],
    };
}

/// v on the sub-pixel grid, rounded half away from zero (without a libm
/// call), before its conversion to an integer.
#[inline(always)]
fn snapped(v: f32) -> f64 {
    let t = v as f64 * SUBPIXEL_ONE as f64;
    if t >= 0.0 {
        t + 0.5
    } else {
        t - 0.5
    }
}

/// To the sub-pixel grid, rounding half away from zero.
#[inline]
pub fn snap(v: f32) -> i64 {
    snapped(v) as i64
}

/// As [`snap`], clamped to the range of i32 (one saturating conversion:
/// the same value as `snap(v).clamp(i32::MIN as i64, i32::MAX as i64)`).
#[inline]
pub fn snap_i32(v: f32) -> i32 {
    snapped(v) as i32
}

/// First pixel whose center lies at or after fixed-point coordinate `lo`.
#[inline(always)]
fn first_pixel(lo: i64) -> i64 {
    (lo - HALF).div_euclid(SUBPIXEL_ONE) + i64::from((lo - HALF).rem_euclid(SUBPIXEL_ONE) != 0)
}

/// Last pixel whose center lies at or before fixed-point coordinate `hi`.
#[inline(always)]
fn last_pixel(hi: i64) -> i64 {
    (hi - HALF).div_euclid(SUBPIXEL_ONE)
}

/// Edge function coefficients: E(x, y) = a·x + b·y + c in fixed point,
/// inside when E ≥ 0. The rule for centers exactly on an edge is folded
/// into c: in image space (y down) a left edge (dy < 0) or a top edge
/// (dy = 0, dx > 0) owns them, any other edge does not (c − 1).
#[derive(Clone, Copy, Debug)]
pub struct Edge {
    pub a: i64,
    pub b: i64,
    pub c: i64,
}

impl Edge {
    #[inline]
    pub fn at(&self, x: i64, y: i64) -> i64 {
        self.a * x + self.b * y + self.c
    }
}

#[inline(always)]
fn edge(x0: i64, y0: i64, x1: i64, y1: i64) -> Edge {
    let (dx, dy) = (x1 - x0, y1 - y0);
    // E(P) = dx·(Py − y0) − dy·(Px − x0); inside direction (−dy, dx).
    let top_left = dy < 0 || (dy == 0 && dx > 0);
    let bias = if top_left { 0 } else { -1 };
    Edge {
        a: -dy,
        b: dx,
        c: dy * x0 - dx * y0 + bias,
    }
}

/// The three edges of a positively oriented fixed-point triangle.
#[inline(always)]
pub fn edges(x: &[i64; 3], y: &[i64; 3]) -> [Edge; 3] {
    [
        edge(x[0], y[0], x[1], y[1]),
        edge(x[1], y[1], x[2], y[2]),
        edge(x[2], y[2], x[0], y[0]),
    ]
}

/// The fixed-point center of pixel `i`.
#[inline]
pub fn pixel_center(i: i64) -> i64 {
    i * SUBPIXEL_ONE + HALF
}

/// Snaps a triangle's image-space corners to the sub-pixel grid, orients
/// them positively and bounds the pixel centers they may cover. None when
/// the triangle has zero area or covers no pixel center of the picture: the
/// cheap test that lets most of a million tiny triangles go before any
/// varying is computed.
pub fn snap_and_bound(corners: [(f32, f32); 3], width: u32, height: u32) -> Option<Snapped> {
    bound_snapped(
        corners.map(|c| snap(c.0)),
        corners.map(|c| snap(c.1)),
        width,
        height,
    )
}

/// Orders fixed-point corners so that the edge functions are positive
/// inside (swapping the last two of a clockwise triangle); false for zero
/// area.
#[inline(always)]
pub fn orient(x: &mut [i64; 3], y: &mut [i64; 3]) -> bool {
    let area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
    if area < 0 {
        x.swap(1, 2);
        y.swap(1, 2);
    }
    area != 0
}

/// As [`snap_and_bound`] on corners already snapped.
#[inline(always)]
pub fn bound_snapped(mut x: [i64; 3], mut y: [i64; 3], width: u32, height: u32) -> Option<Snapped> {
    // The record holds corners in 32 bits (±2³¹ / 256: 8.4 million
    // pixels). A clipped triangle's corners are in the picture but for
    // the clipper's rounding, which only degenerate input (w near 0)
    // blows up this far: such a triangle is dropped (before, in 64 bits,
    // it was drawn as a sliver).
    if x.iter().chain(&y).any(|&v| i32::try_from(v).is_err()) {
        return None;
    }
    if !orient(&mut x, &mut y) {
        return None;
    }
    let min_x = first_pixel(x[0].min(x[1]).min(x[2])).max(0);
    let max_x = last_pixel(x[0].max(x[1]).max(x[2])).min(width as i64 - 1);
    let min_y = first_pixel(y[0].min(y[1]).min(y[2])).max(0);
    let max_y = last_pixel(y[0].max(y[1]).max(y[2])).min(height as i64 - 1);
    if min_x > max_x || min_y > max_y {
        return None;
    }
    covered(x, y, [min_x, min_y, max_x, max_y])
}

/// As [`bound_snapped`] on corners that fit in 32 bits (screen vertices):
/// the same result, cheaper. The box comes first — it needs no
/// orientation, and most of a dense mesh's tiny triangles hold no pixel
/// center between their extremes — and its pixels by one shift each:
/// for these values `first_pixel` ⌈(lo − HALF)/256⌉ is exactly
/// `(lo + HALF − 1) >> 8` and `last_pixel` ⌊(hi − HALF)/256⌋ is
/// `(hi − HALF) >> 8`, in i64 without overflow.
#[inline(always)]
pub fn bound_screen(x: [i32; 3], y: [i32; 3], width: u32, height: u32) -> Option<Snapped> {
    let first = |lo: i32| (lo as i64 + (HALF - 1)) >> SUBPIXEL_BITS;
    let last = |hi: i32| (hi as i64 - HALF) >> SUBPIXEL_BITS;
    let min_x = first(x[0].min(x[1]).min(x[2])).max(0);
    let max_x = last(x[0].max(x[1]).max(x[2])).min(width as i64 - 1);
    if min_x > max_x {
        return None;
    }
    let min_y = first(y[0].min(y[1]).min(y[2])).max(0);
    let max_y = last(y[0].max(y[1]).max(y[2])).min(height as i64 - 1);
    if min_y > max_y {
        return None;
    }
    let (mut x, mut y) = (x.map(i64::from), y.map(i64::from));
    if !orient(&mut x, &mut y) {
        return None;
    }
    covered(x, y, [min_x, min_y, max_x, max_y])
}

/// The most pixel centers in a box that `covered` tests one by one
/// (callgrind, draw_frame, the 1M-triangle OBJ at 1080p: 3.171G
/// instructions with 1, 3.067G with 2, 3.040G with 4, 3.078G with 16,
/// 3.080G with 64): a bigger box seldom holds no center, and the tile walk
/// finds that out anyway.
pub const SMALL_BOX: i64 = 4;

/// The end of [`bound_snapped`]: oriented corners and their nonempty box
/// of pixels, None when a small box holds no covered center.
#[inline(always)]
fn covered(x: [i64; 3], y: [i64; 3], [min_x, min_y, max_x, max_y]: [i64; 4]) -> Option<Snapped> {
    // A small box: test its few centers exactly. Each edge function as
    // [`edge`] has it, E(P) = dx·(Py − y0) − dy·(Px − x0) + bias: the
    // same integer as a·Px + b·Py + c, with half the products.
    if (max_x - min_x + 1) * (max_y - min_y + 1) <= SMALL_BOX {
        #[inline(always)]
        fn edge(x0: i64, y0: i64, x1: i64, y1: i64) -> (i64, i64, i64, i64, i64) {
            let (dx, dy) = (x1 - x0, y1 - y0);
            let top_left = dy < 0 || (dy == 0 && dx > 0);
            (dx, dy, x0, y0, if top_left { 0 } else { -1 })
        }
        #[inline(always)]
        fn at((dx, dy, x0, y0, bias): (i64, i64, i64, i64, i64), cx: i64, cy: i64) -> i64 {
            dx * (cy - y0) - dy * (cx - x0) + bias
        }
        let e = [
            edge(x[0], y[0], x[1], y[1]),
            edge(x[1], y[1], x[2], y[2]),
            edge(x[2], y[2], x[0], y[0]),
        ];
        // The three values at the first center; a center is covered when
        // none is negative (the sign of their `|`).
        let (cx, cy) = (pixel_center(min_x), pixel_center(min_y));
        let first = e.map(|e| at(e, cx, cy));
        // One center, the usual case of a tiny triangle; else the values
        // stepped from center to center (a pixel right adds −256·dy, a row
        // down 256·dx: the same integers as `at` at each center), in plain
        // loops (an inclusive range's iterator costs more than the test).
        if min_x == max_x && min_y == max_y {
            if (first[0] | first[1] | first[2]) < 0 {
                return None;
            }
        } else {
            let step_x = e.map(|(_, dy, ..)| -dy * SUBPIXEL_ONE);
            let step_y = e.map(|(dx, ..)| dx * SUBPIXEL_ONE);
            let mut row = first;
            let mut py = min_y;
            'rows: loop {
                let mut v = row;
                let mut px = min_x;
                loop {
                    if (v[0] | v[1] | v[2]) >= 0 {
                        break 'rows;
                    }
                    if px == max_x {
                        break;
                    }
                    v = [v[0] + step_x[0], v[1] + step_x[1], v[2] + step_x[2]];
                    px += 1;
                }
                if py == max_y {
                    return None;
                }
                row = [row[0] + step_y[0], row[1] + step_y[1], row[2] + step_y[2]];
                py += 1;
            }
        }
    }
    // Every corner came from 32 bits (`bound_snapped`, `bound_screen`).
    Some((
        x.map(|v| v as i32),
        y.map(|v| v as i32),
        [min_x as i32, min_y as i32, max_x as i32, max_y as i32],
    ))
}

/// Triangles [`bound_screen_lanes`] bounds at once.
pub const BOUND_LANES: usize = 8;

/// What [`bound_screen_lanes`] decided of its lanes, as bits (bit k:
/// lane k).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LaneBounds {
    /// Kept without asking: a triangle that needs clipping (no snapped
    /// corners), or one inside the view volume whose small box holds a
    /// covered center (snapped: [`LaneBounds::snapped`]).
    pub keep: u32,
    /// Of `keep`, those inside the view volume (with snapped corners).
    pub covered: u32,
    /// Inside the view volume, not decided here: [`bound_screen`] tells.
    pub ask: u32,
    /// The union of the corners' outcodes.
    pub any: [i32; BOUND_LANES],
    /// Oriented corners (of the covered lanes).
    pub(crate) x: [[i32; BOUND_LANES]; 3],
    pub(crate) y: [[i32; BOUND_LANES]; 3],
    /// Pixel boxes: min x, min y, max x, max y.
    pub(crate) bbox: [[i32; BOUND_LANES]; 4],
}

impl LaneBounds {
    /// Lane k's snapped corners and box, for a lane of `covered`.
    #[inline(always)]
    pub fn snapped(&self, k: usize) -> Snapped {
        (
            [self.x[0][k], self.x[1][k], self.x[2][k]],
            [self.y[0][k], self.y[1][k], self.y[2][k]],
            [
                self.bbox[0][k],
                self.bbox[1][k],
                self.bbox[2][k],
                self.bbox[3][k],
            ],
        )
    }
}

/// Corners at most this far out (in sub-pixels, either side of 0) are
/// bounded lane-wise: beyond any picture (`MAX_SIZE` ≤ 2¹⁶ pixels, 2²⁴
/// sub-pixels), and far from i32's ends.
pub const LANE_REACH: i32 = 1 << 25;

/// A small box's corners at most this far apart (in sub-pixels) are
/// tested lane-wise: its edge functions then fit in 32 bits.
pub const LANE_EXTENT: i32 = 2048;

/// The mask of a condition: all ones or 0.
#[inline(always)]
fn mask(b: bool) -> i32 {
    -i32::from(b)
}

/// Bit k set where lane k of `m` (a mask) is.
#[inline(always)]
fn bits(m: &[i32; BOUND_LANES]) -> u32 {
    let mut b = 0;
    for (k, &v) in m.iter().enumerate() {
        b |= ((v & 1) as u32) << k;
    }
    b
}

/// The first pass of assembly on [`BOUND_LANES`] filled triangles at
/// once, from their screen vertices (corner c of lane k: outcode
/// `codes[c][k]`, snapped window position `x[c][k]`, `y[c][k]`): a
/// triangle outside one clip plane is rejected; one that needs clipping
/// is kept; one inside the view volume is bounded as [`bound_screen`]
/// does, with the same integers, when its box is small (at most
/// [`SMALL_BOX`] centers, as most of a dense mesh's triangles have), and
/// left to [`bound_screen`] otherwise. The definition of
/// `simd::bound_lanes` (AVX2), in plain loops over the lanes.
///
/// Why the integers fit in 32 bits: a lane is bounded here only when its
/// six corner values lie within ±[`LANE_REACH`] (its box's pixels by one
/// shift, as [`bound_screen`]), and its centers tested only when its
/// corners are less than [`LANE_EXTENT`] apart in x and in y: then every
/// difference in an edge function is under 2¹² and every product under
/// 2²⁴. The other lanes' corners are masked to 0 before any product.
#[inline(always)]
pub fn bound_screen_lanes(
    codes: &[[i32; BOUND_LANES]; 3],
    x: &[[i32; BOUND_LANES]; 3],
    y: &[[i32; BOUND_LANES]; 3],
    width: u32,
    height: u32,
) -> LaneBounds {
    const N: usize = BOUND_LANES;
    let half = HALF as i32;
    let one = SUBPIXEL_ONE as i32;
    let (w1, h1) = (width as i32 - 1, height as i32 - 1);
    let mut out = LaneBounds::default();
    let mut outside = [0i32; N];
    let mut inside = [0i32; N];
    let mut small = [0i32; N];
    let mut empty = [0i32; N];
    let mut row = [0i32; N];
    let mut column = [0i32; N];
    let mut count = [0i32; N];
    for k in 0..N {
        outside[k] = mask(codes[0][k] & codes[1][k] & codes[2][k] != 0);
        out.any[k] = codes[0][k] | codes[1][k] | codes[2][k];
        inside[k] = mask(out.any[k] == 0);
        let lo_x = x[0][k].min(x[1][k]).min(x[2][k]);
        let hi_x = x[0][k].max(x[1][k]).max(x[2][k]);
        let lo_y = y[0][k].min(y[1][k]).min(y[2][k]);
        let hi_y = y[0][k].max(y[1][k]).max(y[2][k]);
        let reach = (lo_x.min(lo_y) >= -LANE_REACH) & (hi_x.max(hi_y) <= LANE_REACH);
        // Held within reach, so that a far lane's values cannot overflow
        // (they mean nothing: such a lane is not decided).
        let (lo_x, hi_x) = (lo_x.max(-LANE_REACH), hi_x.min(LANE_REACH));
        let (lo_y, hi_y) = (lo_y.max(-LANE_REACH), hi_y.min(LANE_REACH));
        let min_x = ((lo_x + (half - 1)) >> SUBPIXEL_BITS).max(0);
        let max_x = ((hi_x - half) >> SUBPIXEL_BITS).min(w1);
        let min_y = ((lo_y + (half - 1)) >> SUBPIXEL_BITS).max(0);
        let max_y = ((hi_y - half) >> SUBPIXEL_BITS).min(h1);
        let none = (min_x > max_x) | (min_y > max_y);
        // Sizes held to 0..=5 before their product: small as `covered`
        // has it, at most SMALL_BOX centers.
        let bw = (max_x - min_x + 1).clamp(0, 5);
        let bh = (max_y - min_y + 1).clamp(0, 5);
        let near = (hi_x - lo_x < LANE_EXTENT) & (hi_y - lo_y < LANE_EXTENT);
        empty[k] = mask(reach & none);
        small[k] = mask(reach & !none & near & (bw * bh <= SMALL_BOX as i32)) & inside[k];
        row[k] = mask(bh == 1);
        column[k] = mask(bw == 1);
        count[k] = bw * bh;
        out.bbox[0][k] = min_x;
        out.bbox[1][k] = min_y;
        out.bbox[2][k] = max_x;
        out.bbox[3][k] = max_y;
    }
    // The small boxes' orientation (`orient`): the last two corners of a
    // clockwise triangle swapped; zero area covers nothing.
    let mut flat = [0i32; N];
    for k in 0..N {
        let m = small[k];
        let (x0, y0) = (x[0][k] & m, y[0][k] & m);
        let (x1, y1) = (x[1][k] & m, y[1][k] & m);
        let (x2, y2) = (x[2][k] & m, y[2][k] & m);
        let area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
        let f = mask(area < 0);
        flat[k] = mask(area == 0);
        out.x[0][k] = x0;
        out.y[0][k] = y0;
        out.x[1][k] = (x2 & f) | (x1 & !f);
        out.y[1][k] = (y2 & f) | (y1 & !f);
        out.x[2][k] = (x1 & f) | (x2 & !f);
        out.y[2][k] = (y1 & f) | (y2 & !f);
    }
    // Each small box's centers, row by row (a row, a column or 2×2),
    // against the edges as `covered` has them: E(P) = dx·(Py − y0) −
    // dy·(Px − x0) + bias, a left or top edge owning its centers.
    let (ox, oy) = (&out.x, &out.y);
    let mut hit = [0i32; N];
    for c in 0..SMALL_BOX as i32 {
        for k in 0..N {
            let (r, col) = (row[k], column[k]);
            let cx = (c & r) | ((c & 1) & !r & !col);
            let cy = (c & !r & col) | ((c >> 1) & !r & !col);
            let px = (out.bbox[0][k] + cx) * one + half;
            let py = (out.bbox[1][k] + cy) * one + half;
            let mut v = 0i32;
            for a in 0..3 {
                let b = (a + 1) % 3;
                let (dx, dy) = (ox[b][k] - ox[a][k], oy[b][k] - oy[a][k]);
                let bias = !mask((dy < 0) | ((dy == 0) & (dx > 0)));
                v |= dx * ((py - oy[a][k]) & small[k]) - dy * ((px - ox[a][k]) & small[k]) + bias;
            }
            hit[k] |= mask(c < count[k]) & !(v >> 31);
        }
    }
    let mut keep = [0i32; N];
    let mut covered = [0i32; N];
    let mut ask = [0i32; N];
    for k in 0..N {
        covered[k] = small[k] & !flat[k] & hit[k];
        keep[k] = !outside[k] & (!inside[k] | covered[k]);
        ask[k] = !outside[k] & inside[k] & !empty[k] & !small[k];
    }
    out.keep = bits(&keep);
    out.covered = bits(&covered);
    out.ask = bits(&ask);
    out
}

/// Sets up one triangle. Returns None when it covers no pixel center of
/// the `width`×`height` picture (including zero area after snapping).
/// Appends `layout.count` planes to `arena` when it returns Some.
pub fn setup_triangle(
    v: [&WinVertex; 3],
    layout: &Layout,
    width: u32,
    height: u32,
    arena: &mut Vec<Plane>,
) -> Option<TriRecord> {
    let snapped = snap_and_bound(
        [(v[0].x, v[0].y), (v[1].x, v[1].y), (v[2].x, v[2].y)],
        width,
        height,
    )?;
    setup_snapped(
        v.map(|v| [v.x, v.y, v.z, v.inv_w]),
        v.map(|v| &v.var),
        snapped,
        layout,
        arena,
    )
}

/// The snapped, oriented corners and pixel box of a triangle
/// ([`snap_and_bound`]'s result).
pub type Snapped = ([i32; 3], [i32; 3], [i32; 4]);

/// As [`setup_triangle`], the corners already snapped and bounded by
/// [`snap_and_bound`] (or [`bound_snapped`]) from the same window
/// positions: each corner's window x, y, z and 1/w (a [`WinVertex`]'s
/// first four fields) and its varyings, read where they are.
#[inline(always)]
pub fn setup_snapped(
    w: [[f32; 4]; 3],
    var: [&Varyings; 3],
    snapped: Snapped,
    layout: &Layout,
    arena: &mut Vec<Plane>,
) -> Option<TriRecord> {
    let mut t = TriRecord::default();
    setup_snapped_at(w, var, snapped, layout, arena, &mut t).then_some(t)
}

/// What every plane of a triangle is computed from: the edges from corner
/// 0 of its window positions (x, y first), in f64, and 1 / det of them.
#[derive(Clone, Copy)]
struct PlaneBasis {
    e1x: f64,
    e1y: f64,
    e2x: f64,
    e2y: f64,
    inv_det: f64,
}

impl PlaneBasis {
    /// None for zero area.
    #[inline(always)]
    fn of(w: &[[f32; 4]; 3]) -> Option<PlaneBasis> {
        let (x0, y0) = (w[0][0] as f64, w[0][1] as f64);
        let (e1x, e1y) = (w[1][0] as f64 - x0, w[1][1] as f64 - y0);
        let (e2x, e2y) = (w[2][0] as f64 - x0, w[2][1] as f64 - y0);
        let det = e1x * e2y - e2x * e1y;
        if det == 0.0 {
            return None;
        }
        Some(PlaneBasis {
            e1x,
            e1y,
            e2x,
            e2y,
            inv_det: 1.0 / det,
        })
    }

    /// The plane of values `a0`, `a1`, `a2` at the corners.
    #[inline(always)]
    fn plane(&self, a0: f64, a1: f64, a2: f64) -> Plane {
        let (d1, d2) = (a1 - a0, a2 - a0);
        Plane {
            a: a0 as f32,
            dx: ((d1 * self.e2y - d2 * self.e1y) * self.inv_det) as f32,
            dy: ((d2 * self.e1x - d1 * self.e2x) * self.inv_det) as f32,
        }
    }
}

/// [`setup_snapped`] writing the triangle into `t`, field by field, where
/// it is to stay (a triangle's record when `t` is the last of the chunk's
/// list): false, `t` unspecified, when it has none. Built on the stack
/// and copied, its fields' narrow stores were read back by wide loads,
/// stalling store forwarding.
#[inline(always)]
pub fn setup_snapped_at<const N: usize>(
    w: [[f32; 4]; 3],
    var: [&[f32; N]; 3],
    snapped: Snapped,
    layout: &Layout,
    arena: &mut Vec<Plane>,
    t: &mut TriRecord,
) -> bool {
    // Plane equations from the (unsnapped-order) vertices, in f64.
    let Some(basis) = PlaneBasis::of(&w) else {
        return false;
    };
    let inv_w = w.map(|w| w[3] as f64);
    for k in 0..layout.count {
        let values: [f64; 3] = if layout.screen_linear & (1 << k) != 0 {
            [var[0][k] as f64, var[1][k] as f64, var[2][k] as f64]
        } else {
            [
                var[0][k] as f64 * inv_w[0],
                var[1][k] as f64 * inv_w[1],
                var[2][k] as f64 * inv_w[2],
            ]
        };
        arena.push(basis.plane(values[0], values[1], values[2]));
    }
    let (x, y, bbox) = snapped;
    t.x = x;
    t.y = y;
    // In the picture: 0 ≤ bbox < MAX_SIZE.
    t.bbox = bbox.map(|v| v as u16);
    t.ref_x = w[0][0];
    t.ref_y = w[0][1];
    t.z = basis.plane(w[0][2] as f64, w[1][2] as f64, w[2][2] as f64);
    t.inv_w = basis.plane(inv_w[0], inv_w[1], inv_w[2]);
    true
}

/// [`setup_snapped_at`] for a triangle whose varyings are its three lit
/// colors (`layout.count` 3: the Gouraud program's): the same planes,
/// bit for bit, computed four at a time (the colors' and depth's, in
/// f64 lanes: each lane the scalar plane's operations, depth's values
/// times 1.0, a screen-linear color's too), then 1/w's.
#[inline(always)]
pub fn setup_colors_at(
    w: [[f32; 4]; 3],
    colors: [&[f32; 3]; 3],
    snapped: Snapped,
    layout: &Layout,
    arena: &mut Vec<Plane>,
    t: &mut TriRecord,
) -> bool {
    debug_assert_eq!(layout.count, 3);
    let Some(basis) = PlaneBasis::of(&w) else {
        return false;
    };
    let inv_w = w.map(|w| w[3] as f64);
    // Corner c's values: colors k = 0, 1, 2 (a/w, or a where
    // screen-linear), then its depth.
    let mut v = [[0.0f64; 4]; 3];
    for c in 0..3 {
        for k in 0..3 {
            let s = if layout.screen_linear & (1 << k) != 0 {
                1.0
            } else {
                inv_w[c]
            };
            v[c][k] = colors[c][k] as f64 * s;
        }
        v[c][3] = w[c][2] as f64 * 1.0;
    }
    let (mut a, mut dx, mut dy) = ([0.0f32; 4], [0.0f32; 4], [0.0f32; 4]);
    for l in 0..4 {
        let (d1, d2) = (v[1][l] - v[0][l], v[2][l] - v[0][l]);
        a[l] = v[0][l] as f32;
        // `PlaneBasis::plane`'s operations, lane by lane.
        dx[l] = ((d1 * basis.e2y - d2 * basis.e1y) * basis.inv_det) as f32;
        dy[l] = ((d2 * basis.e1x - d1 * basis.e2x) * basis.inv_det) as f32;
    }
    let plane = |l: usize| Plane {
        a: a[l],
        dx: dx[l],
        dy: dy[l],
    };
    arena.extend_from_slice(&[plane(0), plane(1), plane(2)]);
    let (x, y, bbox) = snapped;
    t.x = x;
    t.y = y;
    // In the picture: 0 ≤ bbox < MAX_SIZE.
    t.bbox = bbox.map(|v| v as u16);
    t.ref_x = w[0][0];
    t.ref_y = w[0][1];
    t.z = plane(3);
    t.inv_w = basis.plane(inv_w[0], inv_w[1], inv_w[2]);
    true
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    #[test]
    fn small_boxes_are_kept_exactly_when_a_center_is_covered() {
        // The stepped test of `covered` against every center of the box
        // tested from scratch with the edge functions of `edges`.
        let mut seed = 0x2545_f491u32;
        let mut rnd = |n: i64| {
            seed ^= seed << 13;
            seed ^= seed >> 17;
            seed ^= seed << 5;
            (seed % n as u32) as i64
        };
        let (mut kept, mut dropped) = (0, 0);
        for _ in 0..200_000 {
            let (ox, oy) = (rnd(20 * SUBPIXEL_ONE), rnd(20 * SUBPIXEL_ONE));
            let span = 1 + rnd(5 * SUBPIXEL_ONE);
            let x = [ox + rnd(span), ox + rnd(span), ox + rnd(span)];
            let y = [oy + rnd(span), oy + rnd(span), oy + rnd(span)];
            let got = bound_snapped(x, y, 64, 64);
            let (mut xo, mut yo) = (x, y);
            let want = orient(&mut xo, &mut yo) && {
                let e = edges(&xo, &yo);
                let (x0, x1) = (
                    first_pixel(*xo.iter().min().unwrap()),
                    last_pixel(*xo.iter().max().unwrap()),
                );
                let (y0, y1) = (
                    first_pixel(*yo.iter().min().unwrap()),
                    last_pixel(*yo.iter().max().unwrap()),
                );
                (y0.max(0)..=y1.min(63)).any(|py| {
                    (x0.max(0)..=x1.min(63)).any(|px| {
                        let (cx, cy) = (pixel_center(px), pixel_center(py));
                        e.iter().all(|e| e.at(cx, cy) >= 0)
                    })
                })
            };
            // Big boxes are kept without the test (the tile walk finds
            // their centers): compare the small ones only.
            let small = got
                .is_none_or(|(_, _, [a, b, c, d])| (c - a + 1) * (d - b + 1) <= SMALL_BOX as i32);
            if small {
                assert_eq!(got.is_some(), want, "{x:?} {y:?}");
                if want {
                    kept += 1;
                } else {
                    dropped += 1;
                }
            }
        }
        assert!(
            kept > 1000 && dropped > 1000,
            "{kept} kept, {dropped} dropped"
        );
    }

    #[test]
    fn pixel_ranges_follow_centers() {
        // Centers at 0.5, 1.5, ...: [0.5, 1.5] covers pixels 0 and 1.
        assert_eq!(first_pixel(128), 0);
        assert_eq!(first_pixel(129), 1);
        assert_eq!(last_pixel(128 + 256), 1);
        assert_eq!(last_pixel(128 + 255), 0);
        assert_eq!(first_pixel(-1000), -4);
    }

    /// A xorshift64 stream from `seed`: `next(range)` is uniform in
    /// −range..=range.
    pub(crate) fn xorshift(seed: u64) -> impl FnMut(i64) -> i64 {
        let mut r = seed;
        move |range: i64| {
            r ^= r << 13;
            r ^= r >> 7;
            r ^= r << 17;
            (r % (2 * range as u64 + 1)) as i64 - range
        }
    }

    /// Screen-vertex corners for the lane tests: tiny, small and big
    /// triangles about a `w`×`h` picture, now and then a corner at the
    /// ends of i32 or a corner outside a clip plane (its outcode set, its
    /// position 0, as `screen_vertex` makes it).
    pub(crate) fn lane_corners(
        n: usize,
        next: &mut impl FnMut(i64) -> i64,
        (w, h): (i64, i64),
    ) -> ([i32; 3], [i32; 3], [i32; 3]) {
        let spread = [300, 700, 1500, 20_000][n % 4];
        let (cx, cy) = (next(w * 256), next(h * 256));
        let mut x = [0; 3].map(|_| (cx + next(spread)) as i32);
        let mut y = [0; 3].map(|_| (cy + next(spread)) as i32);
        let mut codes = [0; 3];
        if n % 97 == 5 {
            x[n % 3] = [i32::MIN, i32::MAX][n / 97 % 2];
        }
        if n % 13 == 3 {
            let c = n / 13 % 3;
            codes[c] = 1 << (n % 6);
            (x[c], y[c]) = (0, 0);
            if n % 39 == 3 {
                codes = [codes[c]; 3];
            }
        }
        (codes, x, y)
    }

    #[test]
    fn lanes_bound_as_bound_screen() {
        let mut next = xorshift(0x2545_f491_4f6c_dd1d);
        let (w, h) = (40u32, 30u32);
        let (mut inside, mut decided, mut covered) = (0, 0, 0);
        for n in 0..40_000 {
            let mut codes = [[0; BOUND_LANES]; 3];
            let mut x = [[0; BOUND_LANES]; 3];
            let mut y = [[0; BOUND_LANES]; 3];
            let mut tris = [([0; 3], [0; 3], [0; 3]); BOUND_LANES];
            for (k, t) in tris.iter_mut().enumerate() {
                *t = lane_corners(n * BOUND_LANES + k, &mut next, (w as i64, h as i64));
                for c in 0..3 {
                    (codes[c][k], x[c][k], y[c][k]) = (t.0[c], t.1[c], t.2[c]);
                }
            }
            let got = bound_screen_lanes(&codes, &x, &y, w, h);
            for (k, (c, tx, ty)) in tris.into_iter().enumerate() {
                let bit = |m: u32| m & (1 << k) != 0;
                let any = c[0] | c[1] | c[2];
                assert_eq!(got.any[k], any);
                if c[0] & c[1] & c[2] != 0 {
                    assert!(!bit(got.keep) && !bit(got.ask), "{c:?}");
                } else if any != 0 {
                    assert!(bit(got.keep) && !bit(got.covered) && !bit(got.ask), "{c:?}");
                } else {
                    inside += 1;
                    let want = bound_screen(tx, ty, w, h);
                    if bit(got.ask) {
                        assert!(!bit(got.keep));
                        continue;
                    }
                    decided += 1;
                    assert_eq!(bit(got.keep), want.is_some(), "{tx:?} {ty:?}");
                    assert_eq!(bit(got.covered), want.is_some());
                    if let Some(want) = want {
                        covered += 1;
                        assert_eq!(got.snapped(k), want, "{tx:?} {ty:?}");
                    }
                }
            }
        }
        // Most of these boxes are small: the lanes decide them.
        assert!(decided * 10 > inside * 6, "{decided} of {inside} decided");
        assert!(
            covered > 10_000 && decided - covered > 10_000,
            "{covered} of {decided}"
        );
    }

    #[test]
    fn colors_set_up_as_any_varyings() {
        // Random triangles, 1/w and colors, perspective-correct or not:
        // `setup_colors_at` against `setup_snapped_at`, bit for bit.
        let mut r = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move || {
            r ^= r << 13;
            r ^= r >> 7;
            r ^= r << 17;
            (r >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut compared, mut flat) = (0, 0);
        for n in 0..20_000 {
            let mut layout = Layout::default();
            layout.reserve(3, n % 2 == 1);
            let spread = [2.0, 30.0, 900.0][n % 3];
            let w: [[f32; 4]; 3] = std::array::from_fn(|_| {
                [
                    (100.0 + spread * next()) as f32,
                    (80.0 + spread * next()) as f32,
                    next() as f32,
                    (0.01 + 10.0 * next()) as f32,
                ]
            });
            let colors: [[f32; 3]; 3] =
                std::array::from_fn(|_| std::array::from_fn(|_| (next() * 1.2) as f32));
            let var = [&colors[0], &colors[1], &colors[2]];
            let snapped = ([1, 2, 3], [4, 5, 6], [7, 8, 9, 10]);
            let (mut want, mut got) = (TriRecord::default(), TriRecord::default());
            let (mut want_planes, mut got_planes) = (vec![], vec![]);
            let a = setup_snapped_at(w, var, snapped, &layout, &mut want_planes, &mut want);
            let b = setup_colors_at(w, var, snapped, &layout, &mut got_planes, &mut got);
            assert_eq!(a, b);
            if !a {
                flat += 1;
                continue;
            }
            compared += 1;
            assert_eq!(
                format!("{got:?} {got_planes:?}"),
                format!("{want:?} {want_planes:?}")
            );
            let bits = |p: &[Plane]| {
                p.iter()
                    .flat_map(|p| [p.a, p.dx, p.dy].map(f32::to_bits))
                    .collect::<Vec<_>>()
            };
            assert_eq!(bits(&got_planes), bits(&want_planes));
            assert_eq!(bits(&[got.z, got.inv_w]), bits(&[want.z, want.inv_w]));
        }
        assert!(compared > 19_000, "{compared} compared, {flat} flat");
    }

    #[test]
    fn bound_screen_is_bound_snapped() {
        let mut next = xorshift(0x2545_f491_4f6c_dd1d);
        let (w, h) = (40, 30);
        for n in 0..200_000 {
            // Tiny, small and big triangles about the picture, and values
            // at the ends of i32.
            let spread = [300, 1500, 20_000][n % 3];
            let (cx, cy) = (next(w * 256), next(h * 256));
            let mut x = [0; 3].map(|_| (cx + next(spread)) as i32);
            let y = [0; 3].map(|_| (cy + next(spread)) as i32);
            if n % 1000 == 7 {
                x[n / 1000 % 3] = [i32::MIN, i32::MAX][n / 3000 % 2];
            }
            let want = bound_snapped(x.map(i64::from), y.map(i64::from), w as u32, h as u32);
            let got = bound_screen(x, y, w as u32, h as u32);
            assert_eq!(format!("{got:?}"), format!("{want:?}"), "{x:?} {y:?}");
        }
    }
}
