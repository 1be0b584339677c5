//! `torus`: in the xy-plane about the z-axis, ring radius 1, tube radius 0.2
//! (shapes.md, "torus").
//!
//! Takes slices (around the ring, θ_i = 2π·i/slices) and stacks (around the
//! tube, φ_j = 2π·j/stacks); gives T(i, j) = ((1 + 0.2 cos φ) cos θ,
//! (1 + 0.2 cos φ) sin θ, 0.2 sin φ), normal (cos φ cos θ, cos φ sin θ,
//! sin φ), texture (i/slices, j/stacks); cells j outer, i inner,
//! a = T(i, j), b = T(i+1, j), c = T(i+1, j+1), d = T(i, j+1).

use super::{cell, theta};
use crate::mesh::Mesh;
use glam::{Vec2, Vec3};
use std::f64::consts::PI;

pub(super) fn torus(slices: u32, stacks: u32) -> Mesh {
    torus_with_radii(1.0, 0.2, slices, stacks)
}

/// The same construction with ring radius `ring` and tube radius `tube`
/// (GLUT's `glutSolidTorus(tube, ring, stacks, slices)`); `torus` is
/// (1, 0.2).
pub fn torus_with_radii(ring: f64, tube: f64, slices: u32, stacks: u32) -> Mesh {
    let mut mesh = Mesh::default();
    let row = slices + 1;
    for j in 0..=stacks {
        let phi = 2.0 * PI * f64::from(j) / f64::from(stacks);
        let (sp, cp) = phi.sin_cos();
        for i in 0..=slices {
            let (st, ct) = theta(i, slices).sin_cos();
            let r = ring + tube * cp;
            mesh.push_vertex(
                Vec3::new((r * ct) as f32, (r * st) as f32, (tube * sp) as f32),
                Vec3::new((cp * ct) as f32, (cp * st) as f32, sp as f32),
                Vec2::new(
                    (f64::from(i) / f64::from(slices)) as f32,
                    (f64::from(j) / f64::from(stacks)) as f32,
                ),
            );
        }
    }
    for j in 0..stacks {
        for i in 0..slices {
            let a = j * row + i;
            cell(&mut mesh, a, a + 1, a + row + 1, a + row);
        }
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vertices_follow_the_formula() {
        let m = torus(4, 4);
        // T(0, 0) = (1.2, 0, 0); T(1, 1) (index row + 1 = 6): θ = φ = π/2 → (0, 1, 0.2), normal +z.
        assert_eq!(m.positions[0].truncate(), Vec3::new(1.2, 0.0, 0.0));
        let v = m.positions[5 + 1];
        assert!((v - glam::Vec4::new(0.0, 1.0, 0.2, 1.0)).length() < 1e-6);
        assert!((m.normals[6] - Vec3::Z).length() < 1e-6);
        assert_eq!(m.texcoords[6], Vec2::new(0.25, 0.25));
        assert_eq!(m.triangle_count(), 2 * 4 * 4);
    }
}
