//! Reflection mapping with a sphere-map picture (`GL_SPHERE_MAP`, the
//! OpenGL 1.x specification §2.10.4): from the unit eye-space position u
//! and unit normal m, r = u − 2m(m·u), p = 2√(r_x² + r_y² + (r_z + 1)²),
//! (s, t) = (r_x/p + ½, r_y/p + ½). Evaluated per vertex under flat and
//! Gouraud shading (then interpolated), per pixel under Phong and bump
//! mapping. The env color is then blended as scene-format.md says:
//! (1 − k)·c + k·env, k = `reflectivity` when > 0, else 1.

use glam::{Vec2, Vec3};

/// `GL_SPHERE_MAP` coordinates at eye-space point `pos` with unit normal `m`.
#[inline]
pub fn sphere_map(pos: Vec3, m: Vec3) -> Vec2 {
    let u = pos.normalize_or_zero();
    let r = u - 2.0 * m * m.dot(u);
    let p = 2.0 * (r.x * r.x + r.y * r.y + (r.z + 1.0) * (r.z + 1.0)).sqrt();
    if p > 0.0 && p.is_finite() {
        Vec2::new(r.x / p + 0.5, r.y / p + 0.5)
    } else {
        Vec2::splat(0.5)
    }
}

/// The env map's weight k for a material's `reflectivity`.
pub fn blend_weight(reflectivity: f32) -> f32 {
    if reflectivity > 0.0 {
        reflectivity.min(1.0)
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn head_on_mirror_reflects_the_map_center() {
        // Looking down −z at a normal facing the eye: r = (0, 0, 1), p = 4.
        let st = sphere_map(Vec3::new(0.0, 0.0, -5.0), Vec3::Z);
        assert_eq!(st, Vec2::new(0.5, 0.5));
    }

    #[test]
    fn a_normal_tilted_45_degrees_reaches_the_rim_direction() {
        // m at 45° in x: r = u − 2m(m·u) with u = −z is +x: p = 2√2.
        let m = Vec3::new(1.0, 0.0, 1.0).normalize();
        let st = sphere_map(Vec3::new(0.0, 0.0, -1.0), m);
        assert!((st.x - (1.0 / (2.0 * 2f32.sqrt()) + 0.5)).abs() < 1e-6);
        assert!((st.y - 0.5).abs() < 1e-6);
    }
}
