//! `cube`, `square` and `plane` (shapes.md, "cube", "square", "plane").
//!
//! - cube: −1 ≤ x, y, z ≤ 1; faces +x, −x, +y, −y, +z, −z, each with its
//!   normal n and in-face axes (u, v), u × v = n; corners a = n − u − v,
//!   b = n + u − v, c = n + u + v, d = n − u + v, texture (0,0), (1,0),
//!   (1,1), (0,1); triangles (a, b, c), (a, c, d).
//! - square: the +z face of the cube flattened to z = 0.
//! - plane: the whole plane z = 0 as O = (0,0,0,1) and the points at
//!   infinity D0 = (1,0,0,0), D1 = (0,1,0,0), D2 = (−1,0,0,0),
//!   D3 = (0,−1,0,0); triangles (O, D_k, D_(k+1 mod 4)); normal +z.
//!
//! The plane's texture coordinates continue the square's, s = (x + 1)/2,
//! t = (y + 1)/2, as homogeneous coordinates (s·w, t·w, q = w). What is
//! stored in `texcoords` is the (s·w, t·w) part: (0.5, 0.5) for O (w = 1)
//! and (x/2, y/2) for D_k (w = 0: only the direction part survives). The
//! renderer takes q = position.w and divides by the interpolated q per pixel
//! (OpenGL's `GL_OBJECT_LINEAR` planes (½,0,0,½), (0,½,0,½), q = (0,0,0,1)).

use super::cell;
use crate::mesh::Mesh;
use glam::{Vec2, Vec3};

const CORNERS: [(f32, f32); 4] = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
const TEX: [Vec2; 4] = [
    Vec2::new(0.0, 0.0),
    Vec2::new(1.0, 0.0),
    Vec2::new(1.0, 1.0),
    Vec2::new(0.0, 1.0),
];

pub(super) fn cube() -> Mesh {
    // (n, u, v) with u × v = n.
    const FACES: [[Vec3; 3]; 6] = [
        [Vec3::X, Vec3::NEG_Z, Vec3::Y],
        [Vec3::NEG_X, Vec3::Z, Vec3::Y],
        [Vec3::Y, Vec3::X, Vec3::NEG_Z],
        [Vec3::NEG_Y, Vec3::X, Vec3::Z],
        [Vec3::Z, Vec3::X, Vec3::Y],
        [Vec3::NEG_Z, Vec3::NEG_X, Vec3::Y],
    ];
    let mut mesh = Mesh::default();
    for [n, u, v] in FACES {
        let k: Vec<u32> = CORNERS
            .iter()
            .zip(TEX)
            .map(|(&(cu, cv), t)| mesh.push_vertex(n + cu * u + cv * v, n, t))
            .collect();
        cell(&mut mesh, k[0], k[1], k[2], k[3]);
    }
    mesh
}

pub(super) fn square() -> Mesh {
    let mut mesh = Mesh::default();
    for (&(x, y), t) in CORNERS.iter().zip(TEX) {
        mesh.push_vertex(Vec3::new(x, y, 0.0), Vec3::Z, t);
    }
    cell(&mut mesh, 0, 1, 2, 3);
    mesh
}

pub(super) fn plane() -> Mesh {
    let mut mesh = Mesh::default();
    let o = mesh.push_vertex(Vec3::ZERO, Vec3::Z, Vec2::new(0.5, 0.5));
    for d in [Vec3::X, Vec3::Y, Vec3::NEG_X, Vec3::NEG_Y] {
        let k = mesh.push_vertex(d, Vec3::Z, Vec2::new(0.5 * d.x, 0.5 * d.y));
        // A point at infinity: the direction d with w = 0.
        mesh.positions[k as usize].w = 0.0;
    }
    for k in 0..4 {
        mesh.push_triangle(o, o + 1 + k, o + 1 + (k + 1) % 4);
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec4;

    #[test]
    fn cube_faces_in_order_with_corners() {
        let m = cube();
        assert_eq!((m.vertex_count(), m.triangle_count()), (24, 12));
        // +x face: a = n − u − v = (1, −1, 1), c = (1, 1, −1).
        assert_eq!(m.positions[0], Vec4::new(1.0, -1.0, 1.0, 1.0));
        assert_eq!(m.positions[2], Vec4::new(1.0, 1.0, -1.0, 1.0));
        // −z face: a = (0,0,−1) + (1,0,0) − (0,1,0) = (1, −1, −1).
        assert_eq!(m.positions[20], Vec4::new(1.0, -1.0, -1.0, 1.0));
        assert_eq!(m.normals[20], Vec3::NEG_Z);
        assert_eq!(m.triangles[0], [0, 1, 2]);
        assert_eq!(m.triangles[1], [0, 2, 3]);
        assert!(m.positions.iter().all(|p| p.abs().max_element() == 1.0));
    }

    #[test]
    fn square_matches_shapes_md() {
        let m = square();
        assert_eq!(m.positions[1], Vec4::new(1.0, -1.0, 0.0, 1.0));
        assert_eq!(m.texcoords[3], Vec2::new(0.0, 1.0));
        assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3]]);
    }

    #[test]
    fn plane_has_points_at_infinity() {
        let m = plane();
        assert_eq!(m.positions[0], Vec4::new(0.0, 0.0, 0.0, 1.0));
        assert_eq!(m.positions[2], Vec4::new(0.0, 1.0, 0.0, 0.0));
        assert_eq!(m.positions[3], Vec4::new(-1.0, 0.0, 0.0, 0.0));
        assert_eq!(m.texcoords[0], Vec2::new(0.5, 0.5));
        assert_eq!(m.texcoords[3], Vec2::new(-0.5, 0.0));
        assert_eq!(
            m.triangles,
            vec![[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 1]]
        );
        // Homogeneous texture continuation: at the finite point (1, 1) = O + D0 + D1
        // s·w sums to 0.5 + 0.5 + 0 = 1 and q to 1, i.e. s = (1 + 1)/2.
        let sw = m.texcoords[0] + m.texcoords[1] + m.texcoords[2];
        let q = m.positions[0].w + m.positions[1].w + m.positions[2].w;
        assert_eq!(sw / q, Vec2::new(1.0, 1.0));
    }
}
