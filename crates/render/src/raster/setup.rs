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

/// The most pixel centers in a box that [`covered`] tests one by one
/// (callgrind, draw_frame, the 1M-triangle OBJ at 1080p: 3.171G
/// instructions with 1, 3.067G with 2, 3.040G with 4, 3.078G with 16,
/// 3.080G with 64): a bigger box seldom holds no center, and the tile walk
/// finds that out anyway.
const SMALL_BOX: i64 = 4;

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

/// [`setup_snapped`] writing the triangle into `t`, field by field, where
/// it is to stay (a triangle's record when `t` is the last of the chunk's
/// list): false, `t` unspecified, when it has none. Built on the stack
/// and copied, its fields' narrow stores were read back by wide loads,
/// stalling store forwarding.
#[inline(always)]
pub fn setup_snapped_at<const N: usize>(
    w: [[f32; 4]; 3],
    var: [&[f32; N]; 3],
    (x, y, bbox): Snapped,
    layout: &Layout,
    arena: &mut Vec<Plane>,
    t: &mut TriRecord,
) -> bool {
    // Plane equations from the (unsnapped-order) vertices, in f64.
    let (x0, y0) = (w[0][0] as f64, w[0][1] as f64);
    let (e1x, e1y) = (w[1][0] as f64 - x0, w[1][1] as f64 - y0);
    let (e2x, e2y) = (w[2][0] as f64 - x0, w[2][1] as f64 - y0);
    let det = e1x * e2y - e2x * e1y;
    if det == 0.0 {
        return false;
    }
    let inv_det = 1.0 / det;
    let plane = |a0: f64, a1: f64, a2: f64| {
        let (d1, d2) = (a1 - a0, a2 - a0);
        Plane {
            a: a0 as f32,
            dx: ((d1 * e2y - d2 * e1y) * inv_det) as f32,
            dy: ((d2 * e1x - d1 * e2x) * inv_det) as f32,
        }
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
        arena.push(plane(values[0], values[1], values[2]));
    }
    t.x = x;
    t.y = y;
    // In the picture: 0 ≤ bbox < MAX_SIZE.
    t.bbox = bbox.map(|v| v as u16);
    t.ref_x = w[0][0];
    t.ref_y = w[0][1];
    t.z = plane(w[0][2] as f64, w[1][2] as f64, w[2][2] as f64);
    t.inv_w = plane(inv_w[0], inv_w[1], inv_w[2]);
    true
}

#[cfg(test)]
mod tests {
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

    #[test]
    fn bound_screen_is_bound_snapped() {
        let mut r = 0x2545_f491_4f6c_dd1du64;
        let mut next = move |range: i64| {
            r ^= r << 13;
            r ^= r >> 7;
            r ^= r << 17;
            (r % (2 * range as u64 + 1)) as i64 - range
        };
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
