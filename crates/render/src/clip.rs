//! Clipping in homogeneous coordinates (Sutherland–Hodgman against the six
//! planes −w ≤ x, y, z ≤ w), before the perspective division, so that
//! vertices behind the eye and points at infinity (w = 0, the `plane`) come
//! out finite. New vertices get linearly interpolated varyings, which is
//! correct in clip space (§4.1.7: "the color at each new vertex must be
//! computed").

use glam::Vec4;

use crate::varyings::{Varyings, MAX_VARYINGS};

/// A vertex in clip coordinates with its varyings.
#[derive(Clone, Copy, Debug)]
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
pub fn outcode(p: Vec4) -> u8 {
    let mut c = 0;
    if p.x < -p.w {
        c |= 1;
    }
    if p.x > p.w {
        c |= 2;
    }
    if p.y < -p.w {
        c |= 4;
    }
    if p.y > p.w {
        c |= 8;
    }
    if p.z < -p.w {
        c |= 16;
    }
    if p.z > p.w {
        c |= 32;
    }
    c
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

/// Clips the triangle against the planes named in `planes` (an outcode
/// union) and returns the polygon that remains (possibly empty).
pub fn clip_triangle(tri: [ClipVertex; 3], planes: u8, nvar: usize) -> ClipPolygon {
    let mut cur = ClipPolygon {
        len: 3,
        v: [tri[0]; MAX_POLY],
    };
    cur.v[1] = tri[1];
    cur.v[2] = tri[2];
    let mut next = cur;
    for plane in 0..6 {
        if planes & (1 << plane) == 0 {
            continue;
        }
        next.len = 0;
        for i in 0..cur.len {
            let a = &cur.v[i];
            let b = &cur.v[(i + 1) % cur.len];
            let da = plane_distance(a.pos, plane);
            let db = plane_distance(b.pos, plane);
            if da >= 0.0 {
                next.v[next.len] = *a;
                next.len += 1;
            }
            if (da >= 0.0) != (db >= 0.0) && next.len < MAX_POLY {
                // Interpolate from the inside vertex for symmetry.
                let v = if da >= 0.0 {
                    lerp_vertex(a, b, da / (da - db), nvar)
                } else {
                    lerp_vertex(b, a, db / (db - da), nvar)
                };
                next.v[next.len] = v;
                next.len += 1;
            }
        }
        std::mem::swap(&mut cur, &mut next);
        if cur.len < 3 {
            cur.len = 0;
            return cur;
        }
    }
    cur
}

/// Clips a line segment; None when nothing remains.
pub fn clip_line(a: ClipVertex, b: ClipVertex, nvar: usize) -> Option<(ClipVertex, ClipVertex)> {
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
    Some((lerp_vertex(&a, &b, t0, nvar), lerp_vertex(&a, &b, t1, nvar)))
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
    fn one_corner_out_gives_a_quadrilateral() {
        let t = [
            cv(0.0, 0.0, 0.0, 1.0, 0.0),
            cv(2.0, 0.0, 0.0, 1.0, 1.0),
            cv(0.0, 0.5, 0.0, 1.0, 0.0),
        ];
        let codes = outcode(t[0].pos) | outcode(t[1].pos) | outcode(t[2].pos);
        let p = clip_triangle(t, codes, 1);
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
        let p = clip_triangle(t, codes, 1);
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
        let p = clip_triangle(t, 2, 1);
        assert_eq!(p.len, 0);
    }
}
