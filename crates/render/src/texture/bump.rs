//! Blinn's bump mapping (the unit's §4.3.3, as scene-format.md defines it):
//! m' = normalize(m + d), d = (m × p_v)·texture_u − (m × p_u)·texture_v.
//!
//! p_u, p_v = ∂P/∂s, ∂P/∂t of each triangle from its object-space corners
//! and texture coordinates (E1 = P1 − P0, E2 = P2 − P0,
//! D = Δs1·Δt2 − Δs2·Δt1, p_u = (E1·Δt2 − E2·Δt1)/D,
//! p_v = (E2·Δs1 − E1·Δs2)/D, both 0 when D = 0; the `plane`: (2, 0, 0),
//! (0, 2, 0)), taken to eye space by the modelview as tangent vectors.
//! texture(s, t) = strength·g(s, t), g the mean of R, G and B sampled with
//! `GL_LINEAR` on level 0; texture_u, texture_v central differences one
//! texel apart: strength·(g(s + 1/W, t) − g(s − 1/W, t))·W/2 and likewise
//! in t.

use glam::{Vec2, Vec3};

use super::sample::{bilinear, Wrap};
use super::Level;

/// (p_u, p_v) in object space of the triangle with corners `p` and texture
/// coordinates `st`.
pub fn tangents(p: [Vec3; 3], st: [Vec2; 3]) -> (Vec3, Vec3) {
    let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
    let (d1, d2) = (st[1] - st[0], st[2] - st[0]);
    let det = d1.x * d2.y - d2.x * d1.y;
    if det == 0.0 || !det.is_finite() {
        return (Vec3::ZERO, Vec3::ZERO);
    }
    let pu = (e1 * d2.y - e2 * d1.y) / det;
    let pv = (e2 * d1.x - e1 * d2.x) / det;
    (pu, pv)
}

/// The plane's tangents (its texture coordinates are homogeneous).
pub const PLANE_TANGENTS: (Vec3, Vec3) = (Vec3::new(2.0, 0.0, 0.0), Vec3::new(0.0, 2.0, 0.0));

#[inline]
fn gray<W: Wrap>(level: &Level, st: Vec2) -> f32 {
    let c = bilinear::<W>(level, st);
    (c.x + c.y + c.z) / 3.0
}

/// (texture_u, texture_v) at `st`.
#[inline]
pub fn gradient<W: Wrap>(level: &Level, st: Vec2, strength: f32) -> (f32, f32) {
    let (w, h) = (level.width as f32, level.height as f32);
    let dx = Vec2::new(1.0 / w, 0.0);
    let dy = Vec2::new(0.0, 1.0 / h);
    let tu = strength * (gray::<W>(level, st + dx) - gray::<W>(level, st - dx)) * 0.5 * w;
    let tv = strength * (gray::<W>(level, st + dy) - gray::<W>(level, st - dy)) * 0.5 * h;
    (tu, tv)
}

/// m' = normalize(m + (m × p_v)·t_u − (m × p_u)·t_v).
#[inline]
pub fn perturb(m: Vec3, pu: Vec3, pv: Vec3, tu: f32, tv: f32) -> Vec3 {
    (m + m.cross(pv) * tu - m.cross(pu) * tv).normalize_or_zero()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tangents_of_the_square() {
        // The square's lower-right triangle: (−1,−1) (1,−1) (1,1), s = (x+1)/2.
        let p = [
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(1.0, -1.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
        ];
        let st = [
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 1.0),
        ];
        assert_eq!(tangents(p, st), PLANE_TANGENTS);
        assert_eq!(tangents(p, [Vec2::ZERO; 3]), (Vec3::ZERO, Vec3::ZERO));
    }

    #[test]
    fn a_ramp_in_s_tilts_the_normal_against_p_u() {
        // m = z, p_u = x, p_v = y: m × p_v = −x, so d = −x·t_u.
        let m2 = perturb(Vec3::Z, Vec3::X, Vec3::Y, 1.0, 0.0);
        let want = Vec3::new(-1.0, 0.0, 1.0).normalize();
        assert!((m2 - want).length() < 1e-6);
    }
}
