//! Clipping in homogeneous coordinates (Sutherland–Hodgman against the six
//! planes −w ≤ x, y, z ≤ w), before the perspective division, so that
//! vertices behind the eye and points at infinity (w = 0, the `plane`) come
//! out finite. New vertices get linearly interpolated varyings, which is
//! correct in clip space for perspective-correct ones (§4.1.7: "the color at
//! each new vertex must be computed").
//!
//! A screen-linear varying (`perspectiveCorrect F`, GLSL `noperspective`)
//! must instead take at a new corner the value that linear interpolation on
//! the screen of the *original* triangle gives there, so that the pieces of
//! a clipped triangle fit together without a bend. With clip-space
//! barycentrics λ of a point P of the triangle, its screen barycentrics are
//! μᵢ = λᵢ·wᵢ / w_P, so v·w is linear in clip space: the clipper carries
//! u = v·w (in f64) with the same parameter t as the position, and a new
//! corner gets v = u / w. No division happens before the end, so the
//! intermediate corners of successive planes may have any w (behind the
//! eye, 0): the order of the planes does not matter and nothing is divided
//! by a w near 0 except at a final corner, where w > 0 (assembly drops
//! polygons with a corner at w ≤ 0). Should u / w still not be finite in
//! f32 there, the corner keeps the clip-space value (never NaN). A varying
//! equal at the three corners (the shadow code's triangle index) is copied,
//! bit for bit, and corners of the original triangle keep their values.

use glam::Vec4;

use crate::varyings::{Varyings, MAX_VARYINGS};

/// A vertex in clip coordinates with its varyings.
#[derive(Clone, Copy, Debug, Default)]
pub struct ClipVertex {
    pub pos: Vec4,
    pub var: Varyings,
}

/// A triangle clipped by six planes has at most 9 corners.
pub const MAX_POLY: usize = 9 + 3;

/// A small convex polygon of clip vertices, on the stack.
#[derive(Clone, Copy)]
pub struct ClipPolygon {
    pub len: usize,
    pub v: [ClipVertex; MAX_POLY],
}

/// Bit i set: outside plane i (−x, +x, −y, +y, −z, +z).
#[inline]
pub fn outcode(p: Vec4) -> u8 {
    // Bit k of a mask: coordinate k (x, y, z) beyond the plane; spread to
    // bit 2k (the − planes) and 2k + 1 (the + planes). The same ordered
    // comparisons as p.x < −p.w, p.x > p.w, … (false for NaN).
    const SPREAD: [u8; 8] = [0, 1, 4, 5, 16, 17, 20, 21];
    let below = p.cmplt(Vec4::splat(-p.w)).bitmask() & 7;
    let above = p.cmpgt(Vec4::splat(p.w)).bitmask() & 7;
    SPREAD[below as usize] | SPREAD[above as usize] << 1
}

/// Signed distance to plane `i` (inside ≥ 0).
fn plane_distance(p: Vec4, i: usize) -> f32 {
    match i {
        0 => p.w + p.x,
        1 => p.w - p.x,
        2 => p.w + p.y,
        3 => p.w - p.y,
        4 => p.w + p.z,
        _ => p.w - p.z,
    }
}

fn lerp_vertex(a: &ClipVertex, b: &ClipVertex, t: f32, nvar: usize) -> ClipVertex {
    let mut var = [0.0; MAX_VARYINGS];
    for k in 0..nvar {
        var[k] = a.var[k] + (b.var[k] - a.var[k]) * t;
    }
    ClipVertex {
        pos: a.pos + (b.pos - a.pos) * t,
        var,
    }
}

/// The screen-linear varyings (bits of `screen_linear` below `nvar`) that
/// are not the same at every corner: the only ones clipping must treat
/// apart (a constant one is exact under any interpolation).
fn varying_screen_linear(corners: &[&ClipVertex], screen_linear: u32, nvar: usize) -> u32 {
    let mut mask = 0;
    for k in 0..nvar {
        if screen_linear & (1 << k) != 0
            && corners[1..]
                .iter()
                .any(|c| c.var[k].to_bits() != corners[0].var[k].to_bits())
        {
            mask |= 1 << k;
        }
    }
    mask
}

/// A corner while a triangle with screen-linear varyings is clipped: the
/// clip vertex (its screen-linear varyings as clip-space interpolation
/// gives them, the fallback), w and u = v·w of the varyings of `mask` in
/// f64, and whether the corner is new.
#[derive(Clone, Copy)]
struct LinearCorner {
    cv: ClipVertex,
    w: f64,
    u: [f64; MAX_VARYINGS],
    new: bool,
}

impl LinearCorner {
    fn original(cv: ClipVertex, mask: u32) -> LinearCorner {
        let w = cv.pos.w as f64;
        let mut u = [0.0; MAX_VARYINGS];
        for (k, u) in u.iter_mut().enumerate() {
            if mask & (1 << k) != 0 {
                *u = cv.var[k] as f64 * w;
            }
        }
        LinearCorner {
            cv,
            w,
            u,
            new: false,
        }
    }

    fn lerp(a: &LinearCorner, b: &LinearCorner, t: f32, nvar: usize, mask: u32) -> LinearCorner {
        let t64 = t as f64;
        let mut u = [0.0; MAX_VARYINGS];
        for k in 0..nvar {
            if mask & (1 << k) != 0 {
                u[k] = a.u[k] + (b.u[k] - a.u[k]) * t64;
            }
        }
        LinearCorner {
            cv: lerp_vertex(&a.cv, &b.cv, t, nvar),
            w: a.w + (b.w - a.w) * t64,
            u,
            new: true,
        }
    }

    /// The clip vertex with screen-linear varyings v = u / w (a new corner).
    fn finish(&self, mask: u32) -> ClipVertex {
        let mut cv = self.cv;
        if self.new {
            for k in 0..MAX_VARYINGS {
                if mask & (1 << k) != 0 {
                    let v = (self.u[k] / self.w) as f32;
                    if self.w > 0.0 && v.is_finite() {
                        cv.var[k] = v;
                    }
                }
            }
        }
        cv
    }
}

/// Sutherland–Hodgman against the planes of `planes`: the corners that
/// remain and their number (0 when fewer than 3 remain).
fn clip_polygon<V: Copy>(
    tri: [V; 3],
    planes: u8,
    pos: impl Fn(&V) -> Vec4,
    lerp: impl Fn(&V, &V, f32) -> V,
) -> ([V; MAX_POLY], usize) {
    let mut cur = ([tri[0]; MAX_POLY], 3);
    cur.0[1] = tri[1];
    cur.0[2] = tri[2];
    let mut next = cur;
    for plane in 0..6 {
        if planes & (1 << plane) == 0 {
            continue;
        }
        next.1 = 0;
        for i in 0..cur.1 {
            let a = &cur.0[i];
            let b = &cur.0[(i + 1) % cur.1];
            let da = plane_distance(pos(a), plane);
            let db = plane_distance(pos(b), plane);
            if da >= 0.0 {
                next.0[next.1] = *a;
                next.1 += 1;
            }
            if (da >= 0.0) != (db >= 0.0) && next.1 < MAX_POLY {
                // Interpolate from the inside vertex for symmetry.
                let v = if da >= 0.0 {
                    lerp(a, b, da / (da - db))
                } else {
                    lerp(b, a, db / (db - da))
                };
                next.0[next.1] = v;
                next.1 += 1;
            }
        }
        std::mem::swap(&mut cur, &mut next);
        if cur.1 < 3 {
            cur.1 = 0;
            return cur;
        }
    }
    cur
}

/// Clips the triangle against the planes named in `planes` (an outcode
/// union) and returns the polygon that remains (possibly empty). The
/// varyings of `screen_linear` (bits, `Layout::screen_linear`) get at new
/// corners the screen-linear interpolation of the original triangle.
pub fn clip_triangle(
    tri: [ClipVertex; 3],
    planes: u8,
    nvar: usize,
    screen_linear: u32,
) -> ClipPolygon {
    let mask = varying_screen_linear(&[&tri[0], &tri[1], &tri[2]], screen_linear, nvar);
    if mask == 0 {
        let (v, len) = clip_polygon(tri, planes, |c| c.pos, |a, b, t| lerp_vertex(a, b, t, nvar));
        return ClipPolygon { len, v };
    }
    let (v, len) = clip_polygon(
        tri.map(|c| LinearCorner::original(c, mask)),
        planes,
        |c| c.cv.pos,
        |a, b, t| LinearCorner::lerp(a, b, t, nvar, mask),
    );
    let mut out = ClipPolygon {
        len,
        v: [tri[0]; MAX_POLY],
    };
    for (o, c) in out.v.iter_mut().zip(&v[..len]) {
        *o = c.finish(mask);
    }
    out
}

/// Clips a line segment; None when nothing remains. The varyings of
/// `screen_linear` get at a new end the screen-linear interpolation of the
/// original segment.
pub fn clip_line(
    a: ClipVertex,
    b: ClipVertex,
    nvar: usize,
    screen_linear: u32,
) -> Option<(ClipVertex, ClipVertex)> {
    let (mut t0, mut t1) = (0.0f32, 1.0f32);
    for plane in 0..6 {
        let da = plane_distance(a.pos, plane);
        let db = plane_distance(b.pos, plane);
        if da < 0.0 && db < 0.0 {
            return None;
        }
        if da < 0.0 {
            t0 = t0.max(da / (da - db));
        } else if db < 0.0 {
            t1 = t1.min(da / (da - db));
        }
    }
    if t0 > t1 {
        return None;
    }
    let mask = varying_screen_linear(&[&a, &b], screen_linear, nvar);
    let end = |t: f32| {
        let mut v = lerp_vertex(&a, &b, t, nvar);
        if mask != 0 && t != 0.0 && t != 1.0 {
            let (ca, cb) = (
                LinearCorner::original(a, mask),
                LinearCorner::original(b, mask),
            );
            v = LinearCorner::lerp(&ca, &cb, t, nvar, mask).finish(mask);
        }
        v
    };
    Some((end(t0), end(t1)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cv(x: f32, y: f32, z: f32, w: f32, c: f32) -> ClipVertex {
        let mut var = [0.0; MAX_VARYINGS];
        var[0] = c;
        ClipVertex {
            pos: Vec4::new(x, y, z, w),
            var,
        }
    }

    #[test]
    fn outcode_is_the_six_comparisons() {
        let scalar = |p: Vec4| {
            let tests = [
                p.x < -p.w,
                p.x > p.w,
                p.y < -p.w,
                p.y > p.w,
                p.z < -p.w,
                p.z > p.w,
            ];
            tests
                .iter()
                .enumerate()
                .fold(0u8, |c, (i, &t)| c | (u8::from(t) << i))
        };
        let values = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.5,
            2.0,
            -3.0,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
            f32::MIN_POSITIVE,
        ];
        for &x in &values {
            for &y in &values {
                for &z in &values {
                    for &w in &values {
                        let p = Vec4::new(x, y, z, w);
                        assert_eq!(outcode(p), scalar(p), "{p:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn one_corner_out_gives_a_quadrilateral() {
        let t = [
            cv(0.0, 0.0, 0.0, 1.0, 0.0),
            cv(2.0, 0.0, 0.0, 1.0, 1.0),
            cv(0.0, 0.5, 0.0, 1.0, 0.0),
        ];
        let codes = outcode(t[0].pos) | outcode(t[1].pos) | outcode(t[2].pos);
        let p = clip_triangle(t, codes, 1, 0);
        assert_eq!(p.len, 4);
        for v in &p.v[..p.len] {
            assert!(v.pos.x <= v.pos.w + 1e-6);
        }
        // The new vertex on edge 0→1 at x = 1 has half the color.
        assert!(p.v[..p.len]
            .iter()
            .any(|v| (v.pos.x - 1.0).abs() < 1e-6 && (v.var[0] - 0.5).abs() < 1e-6));
    }

    #[test]
    fn a_point_at_infinity_becomes_finite() {
        // A direction behind the far plane (w = 0) clipped against far.
        let t = [
            cv(0.0, 0.0, 0.0, 1.0, 0.0),
            cv(0.0, 0.0, 1.0, 0.0, 0.0),
            cv(0.5, 0.0, 0.0, 1.0, 0.0),
        ];
        let codes = outcode(t[0].pos) | outcode(t[1].pos) | outcode(t[2].pos);
        let p = clip_triangle(t, codes, 1, 0);
        assert!(p.len >= 3);
        assert!(p.v[..p.len]
            .iter()
            .all(|v| v.pos.w > 0.0 && v.pos.z <= v.pos.w + 1e-6));
    }

    #[test]
    fn fully_outside_is_empty() {
        let t = [
            cv(2.0, 0.0, 0.0, 1.0, 0.0),
            cv(3.0, 0.0, 0.0, 1.0, 0.0),
            cv(2.0, 1.0, 0.0, 1.0, 0.0),
        ];
        let p = clip_triangle(t, 2, 1, 0);
        assert_eq!(p.len, 0);
    }

    /// xorshift64*: a fixed sequence of numbers in [lo, hi).
    struct Rng(u64);

    impl Rng {
        fn range(&mut self, lo: f32, hi: f32) -> f32 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            let bits = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 40;
            lo + (hi - lo) * (bits as f32 / (1u64 << 24) as f32)
        }
    }

    /// Varyings 0 and 3 screen-linear and different at each corner, 2
    /// screen-linear and the same at every corner, 1 perspective-correct.
    const NVAR: usize = 4;
    const LINEAR: u32 = 0b1101;

    fn random_corner(rng: &mut Rng, w: f32) -> ClipVertex {
        let mut var = [0.0; MAX_VARYINGS];
        var[0] = rng.range(-1.0, 1.0);
        var[1] = rng.range(-1.0, 1.0);
        var[2] = 0.3;
        var[3] = rng.range(0.0, 8.0);
        ClipVertex {
            pos: Vec4::new(
                rng.range(-3.0, 3.0),
                rng.range(-3.0, 3.0),
                rng.range(-3.0, 3.0),
                w,
            ),
            var,
        }
    }

    fn screen(p: Vec4) -> (f64, f64) {
        (p.x as f64 / p.w as f64, p.y as f64 / p.w as f64)
    }

    /// Varying k of the triangle interpolated linearly on the screen (after
    /// the division by w), at the screen point (x, y), in f64: the affine
    /// function through the projected corners; also the size of its
    /// gradient. Corners with w < 0 project through the eye, as OpenGL's
    /// window coordinates do.
    fn screen_affine(tri: &[ClipVertex; 3], k: usize, (x, y): (f64, f64)) -> (f64, f64) {
        let [(x0, y0), (x1, y1), (x2, y2)] = tri.map(|c| screen(c.pos));
        let [s0, s1, s2] = tri.map(|c| c.var[k] as f64);
        let det = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
        let a = ((s1 - s0) * (y2 - y0) - (s2 - s0) * (y1 - y0)) / det;
        let b = ((x1 - x0) * (s2 - s0) - (x2 - x0) * (s1 - s0)) / det;
        (s0 + a * (x - x0) + b * (y - y0), a.abs() + b.abs())
    }

    /// How far a corner's screen-linear varying k is from the original
    /// triangle's, in units of what f32 positions and values allow: the
    /// error of the screen position (relative 1e-6, through the gradient)
    /// plus 1e-6 of the values.
    fn screen_linear_error(tri: &[ClipVertex; 3], v: &ClipVertex, k: usize) -> f64 {
        let (x, y) = screen(v.pos);
        let (want, grad) = screen_affine(tri, k, (x, y));
        let scale = tri
            .iter()
            .map(|c| c.var[k].abs() as f64)
            .fold(1.0, f64::max);
        let allowed = 1e-6 * (grad * (1.0 + x.abs() + y.abs()) + scale + want.abs());
        (v.var[k] as f64 - want).abs() / allowed
    }

    /// Random triangles cut by every plane, near included, with corners
    /// behind the eye: every corner of a polygon that assembly keeps (all
    /// w > 0) has the screen-linear varyings the whole triangle gives at
    /// its window position; the perspective-correct varying, the constant
    /// one and the positions are those of clip-space interpolation, bit for
    /// bit. Clip-space interpolation of the screen-linear ones (what the
    /// clipper did before) fails the same check.
    #[test]
    fn new_corners_take_the_screen_linear_values_of_the_whole_triangle() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let (mut cut_by, mut checked, mut old_wrong, mut behind, mut worst) =
            ([0usize; 6], 0, 0, 0, 0.0f64);
        for _ in 0..20_000 {
            let tri: [ClipVertex; 3] = std::array::from_fn(|_| {
                let w = rng.range(-1.5, 3.0);
                let w = if w.abs() < 0.05 { 0.05 } else { w };
                random_corner(&mut rng, w)
            });
            let codes = tri.map(|c| outcode(c.pos));
            let any = codes[0] | codes[1] | codes[2];
            if codes[0] & codes[1] & codes[2] != 0 || any == 0 {
                continue;
            }
            let p = clip_triangle(tri, any, NVAR, LINEAR);
            let old = clip_triangle(tri, any, NVAR, 0);
            assert_eq!(p.len, old.len);
            for (v, o) in p.v[..p.len].iter().zip(&old.v[..p.len]) {
                assert_eq!(
                    v.pos.to_array().map(f32::to_bits),
                    o.pos.to_array().map(f32::to_bits)
                );
                assert_eq!(v.var[1].to_bits(), o.var[1].to_bits());
                assert_eq!(v.var[2].to_bits(), 0.3f32.to_bits());
            }
            if p.len < 3 || p.v[..p.len].iter().any(|v| v.pos.w <= 0.0) {
                continue;
            }
            for (plane, n) in cut_by.iter_mut().enumerate() {
                if any & (1 << plane) != 0 {
                    *n += 1;
                }
            }
            let mut old_off = false;
            behind += tri.iter().any(|c| c.pos.w < 0.0) as usize;
            for (v, o) in p.v[..p.len].iter().zip(&old.v[..p.len]) {
                for k in [0, 3] {
                    let e = screen_linear_error(&tri, v, k);
                    worst = worst.max(e);
                    assert!(e <= 8.0, "{tri:?}: corner {v:?}, varying {k}: error {e}");
                    old_off |= screen_linear_error(&tri, o, k) > 1000.0;
                }
            }
            checked += 1;
            old_wrong += old_off as usize;
        }
        assert!(
            cut_by.iter().all(|&n| n >= 100),
            "planes exercised: {cut_by:?}"
        );
        assert!(checked >= 1000, "{checked} polygons checked");
        assert!(
            behind >= 1000,
            "{behind} triangles with a corner behind the eye"
        );
        // Most cut triangles bend under clip-space interpolation.
        assert!(old_wrong * 2 > checked, "{old_wrong} of {checked}");
        eprintln!(
            "{checked} polygons ({behind} from behind the eye), worst {worst:.2}, \
             cut by {cut_by:?}, old wrong {old_wrong}"
        );
    }

    /// The same for segments (wire mode): the new ends' screen-linear
    /// varyings are those of the whole projected segment at their position.
    #[test]
    fn new_line_ends_take_the_screen_linear_values_of_the_whole_segment() {
        let mut rng = Rng(0x1234_5678_9abc_def1);
        let (mut checked, mut old_wrong, mut behind) = (0, 0, 0);
        for _ in 0..20_000 {
            let [a, b] = [0, 1].map(|_| {
                let w = rng.range(-1.5, 3.0);
                random_corner(&mut rng, if w.abs() < 0.05 { 0.05 } else { w })
            });
            let Some((p, q)) = clip_line(a, b, NVAR, LINEAR) else {
                continue;
            };
            let (old_p, old_q) = clip_line(a, b, NVAR, 0).unwrap();
            for (v, o) in [(p, old_p), (q, old_q)] {
                assert_eq!(
                    v.pos.to_array().map(f32::to_bits),
                    o.pos.to_array().map(f32::to_bits)
                );
                assert_eq!(v.var[1].to_bits(), o.var[1].to_bits());
                assert_eq!(v.var[2].to_bits(), 0.3f32.to_bits());
                if v.pos.w <= 0.0 {
                    continue;
                }
                // The parameter of v's screen position along the screen
                // segment, from its longer coordinate.
                let (sa, sb, sv) = (screen(a.pos), screen(b.pos), screen(v.pos));
                let s = if (sb.0 - sa.0).abs() > (sb.1 - sa.1).abs() {
                    (sv.0 - sa.0) / (sb.0 - sa.0)
                } else {
                    (sv.1 - sa.1) / (sb.1 - sa.1)
                };
                let span = (sb.0 - sa.0).abs().max((sb.1 - sa.1).abs());
                let mut old_off = false;
                for k in [0, 3] {
                    let (va, vb) = (a.var[k] as f64, b.var[k] as f64);
                    let want = va + s * (vb - va);
                    let scale = va.abs().max(vb.abs()).max(1.0);
                    // Position error (relative 1e-6 of the screen point)
                    // through the slope along the segment.
                    let allowed =
                        1e-5 * (scale + (vb - va).abs() * (1.0 + sv.0.abs() + sv.1.abs()) / span);
                    assert!(
                        (v.var[k] as f64 - want).abs() <= allowed,
                        "{a:?} {b:?}: end {v:?}, varying {k}: {} for {want}",
                        v.var[k]
                    );
                    old_off |= (o.var[k] as f64 - want).abs() > 100.0 * allowed;
                }
                checked += 1;
                old_wrong += old_off as usize;
                behind += (a.pos.w < 0.0 || b.pos.w < 0.0) as usize;
            }
        }
        assert!(checked >= 1000, "{checked} ends checked");
        assert!(behind >= 100, "{behind} segments from behind the eye");
        // Ends kept from the segment are exact either way; new ones were
        // off under clip-space interpolation.
        assert!(old_wrong * 4 > checked, "{old_wrong} of {checked}");
        eprintln!("{checked} line ends, old wrong {old_wrong}, behind the eye {behind}");
    }

    /// Corners at w = 0 (points at infinity) or w within a hair of it, and
    /// new corners at w = 0 between planes: never NaN nor infinite.
    #[test]
    fn w_near_zero_gives_finite_varyings() {
        let mut rng = Rng(42);
        let ws = [0.0, 1e-30, -1e-30, 1e-7, -1e-7, 1.0, -1.0, 2.0];
        for i in 0..20_000 {
            let tri: [ClipVertex; 3] = std::array::from_fn(|c| {
                random_corner(&mut rng, ws[(i / 8usize.pow(c as u32)) % 8])
            });
            let codes = tri.map(|c| outcode(c.pos));
            let p = clip_triangle(tri, codes[0] | codes[1] | codes[2], NVAR, LINEAR);
            for v in &p.v[..p.len] {
                assert!(
                    v.var[..NVAR].iter().all(|x| x.is_finite()),
                    "{tri:?}: {v:?}"
                );
            }
            if let Some((a, b)) = clip_line(tri[0], tri[1], NVAR, LINEAR) {
                assert!(a.var[..NVAR]
                    .iter()
                    .chain(&b.var[..NVAR])
                    .all(|x| x.is_finite()));
            }
        }
        // A side plane through w = 0: the new corner on −x between
        // (−1, 0, 0, −1)·… is at w = 0 exactly, then cut by near.
        let mut a = cv(1.0, 0.0, 0.0, 1.0, 0.0);
        let mut b = cv(-1.0, 0.0, 0.0, -1.0, 1.0);
        let mut c = cv(0.0, 0.5, 0.0, 1.0, 2.0);
        for v in [&mut a, &mut b, &mut c] {
            v.var[3] = v.var[0];
        }
        let tri = [a, b, c];
        let codes = tri.map(|c| outcode(c.pos));
        let p = clip_triangle(tri, codes[0] | codes[1] | codes[2], NVAR, LINEAR);
        for v in &p.v[..p.len] {
            assert!(v.var[..NVAR].iter().all(|x| x.is_finite()), "{v:?}");
        }
    }
}
