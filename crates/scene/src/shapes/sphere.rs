//! `sphere`: radius 1, poles on ±z (shapes.md, "sphere").
//!
//! Takes slices and stacks; gives V(i, j) = (sin φ cos θ, sin φ sin θ, cos φ)
//! with θ = 2π·i/slices, φ = π·j/stacks, normal = position, texture
//! (i/slices, 1 − j/stacks); cells j outer, i inner, a = V(i, j),
//! b = V(i, j+1), c = V(i+1, j+1), d = V(i+1, j). The pole rows are set to
//! exactly (0, 0, ±1) (sin π in f64 is not 0), so the triangles touching a
//! pole twice are dropped.

use super::{cell, theta};
use crate::mesh::Mesh;
use glam::{Vec2, Vec3};
use std::f64::consts::PI;

pub(super) fn sphere(slices: u32, stacks: u32) -> Mesh {
    let mut mesh = Mesh::default();
    let row = slices + 1;
    for j in 0..=stacks {
        let phi = PI * f64::from(j) / f64::from(stacks);
        let (mut sp, mut cp) = phi.sin_cos();
        if j == 0 {
            (sp, cp) = (0.0, 1.0);
        } else if j == stacks {
            (sp, cp) = (0.0, -1.0);
        }
        for i in 0..=slices {
            let (st, ct) = theta(i, slices).sin_cos();
            let p = Vec3::new((sp * ct) as f32, (sp * st) as f32, cp as f32);
            let tex = Vec2::new(
                (f64::from(i) / f64::from(slices)) as f32,
                (1.0 - f64::from(j) / f64::from(stacks)) as f32,
            );
            mesh.push_vertex(p, p, tex);
        }
    }
    for j in 0..stacks {
        for i in 0..slices {
            let a = j * row + i;
            cell(&mut mesh, a, a + row, a + row + 1, a + 1);
        }
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pole_triangles_are_dropped() {
        // 2·slices·stacks cells' triangles minus one per cell touching a pole.
        let m = sphere(32, 16);
        assert_eq!(m.triangle_count(), 2 * 32 * 16 - 2 * 32);
        for t in &m.triangles {
            let poles = t
                .iter()
                .filter(|&&k| m.positions[k as usize].z.abs() == 1.0)
                .count();
            assert!(poles <= 1, "a kept triangle touches a pole twice");
        }
    }

    #[test]
    fn vertices_follow_the_formula() {
        let m = sphere(8, 4);
        // V(1, 1): θ = π/4, φ = π/4.
        let v = m.positions[(9 + 1) as usize];
        let s = std::f64::consts::FRAC_1_SQRT_2;
        assert!((v.x as f64 - s * s).abs() < 1e-7);
        assert!((v.y as f64 - s * s).abs() < 1e-7);
        assert!((v.z as f64 - s).abs() < 1e-7);
        assert_eq!(m.texcoords[10], Vec2::new(0.125, 0.75));
        // Poles exactly on ±z.
        assert_eq!(m.positions[0].truncate(), Vec3::Z);
        assert_eq!(m.positions[(4 * 9) as usize].truncate(), -Vec3::Z);
        assert_eq!(m.texcoords[(4 * 9 + 8) as usize], Vec2::new(1.0, 0.0));
    }
}
