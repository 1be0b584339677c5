//! `cylinder`, `cone`, `taperedCylinder s`: along +z, radius 1 at z = 0 and
//! s at z = 1 (shapes.md, "cylinder, cone, taperedCylinder s").
//!
//! Takes s, slices and stacks; gives the wall W(i, j) (h = j/stacks,
//! r = 1 + (s − 1)·h, position (r cos θ, r sin θ, h), normal
//! normalize(cos θ, sin θ, 1 − s), texture (i/slices, h); cells j outer,
//! i inner, a = W(i, j), b = W(i+1, j), c = W(i+1, j+1), d = W(i, j+1)),
//! then the base disk (normal −z, triangles (center, R(i+1), R(i))), then,
//! when s > 0, the cap disk (normal +z, triangles (center, R'(i), R'(i+1))).
//! A cone's apex row coincides, so the wall's apex triangles are dropped.
//! A negative (or NaN) s, which the reader should reject, is taken as 0.

use super::{cell, theta};
use crate::mesh::Mesh;
use glam::{Vec2, Vec3};

pub(super) fn tapered_cylinder(s: f32, slices: u32, stacks: u32) -> Mesh {
    let s = f64::from(s.max(0.0));
    let mut mesh = Mesh::default();
    let row = slices + 1;
    for j in 0..=stacks {
        let h = f64::from(j) / f64::from(stacks);
        let r = 1.0 + (s - 1.0) * h;
        for i in 0..=slices {
            let (sn, c) = theta(i, slices).sin_cos();
            let l = (c * c + sn * sn + (1.0 - s) * (1.0 - s)).sqrt();
            mesh.push_vertex(
                Vec3::new((r * c) as f32, (r * sn) as f32, h as f32),
                Vec3::new((c / l) as f32, (sn / l) as f32, ((1.0 - s) / l) as f32),
                Vec2::new((f64::from(i) / f64::from(slices)) as f32, h as f32),
            );
        }
    }
    for j in 0..stacks {
        for i in 0..slices {
            let a = j * row + i;
            cell(&mut mesh, a, a + 1, a + row + 1, a + row);
        }
    }
    // Base disk at z = 0, seen from below.
    let c0 = mesh.push_vertex(Vec3::ZERO, Vec3::NEG_Z, Vec2::new(0.5, 0.5));
    let r0 = c0 + 1;
    for i in 0..=slices {
        let (y, x) = theta(i, slices).sin_cos();
        mesh.push_vertex(
            Vec3::new(x as f32, y as f32, 0.0),
            Vec3::NEG_Z,
            Vec2::new((0.5 + 0.5 * x) as f32, (0.5 - 0.5 * y) as f32),
        );
    }
    for i in 0..slices {
        mesh.push_triangle(c0, r0 + i + 1, r0 + i);
    }
    if s > 0.0 {
        let c1 = mesh.push_vertex(Vec3::Z, Vec3::Z, Vec2::new(0.5, 0.5));
        let r1 = c1 + 1;
        for i in 0..=slices {
            let (sn, c) = theta(i, slices).sin_cos();
            let (x, y) = (s * c, s * sn);
            mesh.push_vertex(
                Vec3::new(x as f32, y as f32, 1.0),
                Vec3::Z,
                Vec2::new((0.5 + 0.5 * x / s) as f32, (0.5 + 0.5 * y / s) as f32),
            );
        }
        for i in 0..slices {
            mesh.push_triangle(c1, r1 + i, r1 + i + 1);
        }
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cone_drops_apex_triangles_and_has_no_cap() {
        // Wall 2·slices·stacks minus slices at the apex, plus the base fan.
        let m = tapered_cylinder(0.0, 10, 4);
        assert_eq!(m.triangle_count(), 2 * 10 * 4 - 10 + 10);
        assert!(m.positions.iter().all(|p| p.z < 1.0 || p.x.abs() < 1e-7));
    }

    #[test]
    fn wall_normals_and_positions() {
        let m = tapered_cylinder(0.5, 4, 2);
        // W(1, 1): θ = π/2, h = 0.5, r = 0.75; normal (0, 1, 0.5)/√1.25.
        let k = 5 + 1;
        assert!((m.positions[k].truncate() - Vec3::new(0.0, 0.75, 0.5)).length() < 1e-7);
        let n = Vec3::new(0.0, 1.0, 0.5) / 1.25f32.sqrt();
        assert!((m.normals[k] - n).length() < 1e-6);
        assert_eq!(m.texcoords[k], Vec2::new(0.25, 0.5));
        // Base ring R(1) = (0, 1, 0): texture (0.5, 0).
        let base = 3 * 5;
        assert!((m.texcoords[base + 2] - Vec2::new(0.5, 0.0)).length() < 1e-7);
        // Cap ring R'(1) = (0, 0.5, 1): texture (0.5, 1).
        let cap = base + 6;
        assert!((m.positions[cap + 2].truncate() - Vec3::new(0.0, 0.5, 1.0)).length() < 1e-7);
        assert!((m.texcoords[cap + 2] - Vec2::new(0.5, 1.0)).length() < 1e-7);
    }
}
