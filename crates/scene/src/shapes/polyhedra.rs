//! The faceted solids: tetrahedron, octahedron, dodecahedron, icosahedron,
//! buckyball, diamond (shapes.md, "The faceted solids").
//!
//! Takes a vertex list (shapes.md's, deduplicated); gives the faces of its
//! convex hull: every plane through three points with all points on one
//! side is a face, and the points on it (coplanar points form one face).
//! Each face's vertices run counter-clockwise seen from outside, starting at
//! the smallest (x, then y, then z); faces are sorted by their outward unit
//! normal (x, then y, then z); both comparisons treat coordinates within
//! 1e-9 as equal. A face with k vertices is the fan (v0, v1, v2),
//! (v0, v2, v3), …; each face has its own vertices carrying the face normal
//! and texture (0, 0).
//!
//! The brute-force hull (O(n⁴) for n ≤ 60 points) is chosen over an
//! incremental hull because it needs no care with coplanar points, and its
//! first-found triple fixes each face normal's last bits the same way the
//! reference renderer (glref) does.

use crate::mesh::Mesh;
use glam::{DVec3, Vec2};
use std::cmp::Ordering;
use std::f64::consts::PI;

const EPS: f64 = 1e-9;

/// Lexicographic (x, y, z) order with coordinates within `EPS` equal.
fn cmp3(a: DVec3, b: DVec3) -> Ordering {
    for (x, y) in a.to_array().into_iter().zip(b.to_array()) {
        if x < y - EPS {
            return Ordering::Less;
        }
        if x > y + EPS {
            return Ordering::Greater;
        }
    }
    Ordering::Equal
}

/// Appends `p` unless an equal (within `EPS`) point is already there.
fn add(points: &mut Vec<DVec3>, p: DVec3) {
    if !points.iter().any(|&q| cmp3(q, p) == Ordering::Equal) {
        points.push(p);
    }
}

/// The eight sign combinations, (+,+,+) first, the last sign fastest.
fn signs() -> impl Iterator<Item = DVec3> {
    (0..8).map(|g| {
        let s = |bit: u32| if g & bit == 0 { 1.0 } else { -1.0 };
        DVec3::new(s(4), s(2), s(1))
    })
}

struct Face {
    normal: DVec3,
    vertices: Vec<usize>,
}

/// The faces of the convex hull of `points`, ordered as the module says.
fn hull(points: &[DVec3]) -> Vec<Face> {
    let n = points.len();
    let mut faces: Vec<Face> = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            for k in j + 1..n {
                let c = (points[j] - points[i]).cross(points[k] - points[i]);
                let l = c.length();
                if l < 1e-6 {
                    continue;
                }
                let mut c = c / l;
                let mut d = c.dot(points[i]);
                let heights = points.iter().map(|p| c.dot(*p) - d);
                let (lo, hi) =
                    heights.fold((f64::MAX, f64::MIN), |(lo, hi), h| (lo.min(h), hi.max(h)));
                if hi > EPS && lo < -EPS {
                    continue; // not a supporting plane
                }
                if hi > EPS {
                    (c, d) = (-c, -d);
                }
                if faces.iter().any(|f| cmp3(f.normal, c) == Ordering::Equal) {
                    continue;
                }
                let vertices = (0..n)
                    .filter(|&t| (c.dot(points[t]) - d).abs() <= EPS)
                    .collect();
                faces.push(Face {
                    normal: c,
                    vertices,
                });
            }
        }
    }
    for face in &mut faces {
        order_face(face, points);
    }
    faces.sort_by(|a, b| cmp3(a.normal, b.normal));
    faces
}

/// Sorts a face's vertices counter-clockwise about its outward normal and
/// rotates the smallest vertex to the front.
fn order_face(face: &mut Face, points: &[DVec3]) {
    let m = face.vertices.len() as f64;
    let center = face
        .vertices
        .iter()
        .fold(DVec3::ZERO, |acc, &t| acc + points[t] / m);
    let e1 = (points[face.vertices[0]] - center).normalize();
    let e2 = face.normal.cross(e1);
    let angle = |t: usize| {
        let q = points[t] - center;
        q.dot(e2).atan2(q.dot(e1))
    };
    face.vertices
        .sort_by(|&a, &b| angle(a).partial_cmp(&angle(b)).unwrap_or(Ordering::Equal));
    let mut start = 0;
    for t in 1..face.vertices.len() {
        if cmp3(points[face.vertices[t]], points[face.vertices[start]]) == Ordering::Less {
            start = t;
        }
    }
    face.vertices.rotate_left(start);
}

/// The hull of `points` as a mesh: per face its own vertices and a fan.
fn hull_mesh(points: &[DVec3]) -> Mesh {
    let mut mesh = Mesh::default();
    for face in hull(points) {
        let normal = face.normal.as_vec3();
        let k: Vec<u32> = face
            .vertices
            .iter()
            .map(|&t| mesh.push_vertex(points[t].as_vec3(), normal, Vec2::ZERO))
            .collect();
        for t in 1..k.len().saturating_sub(1) {
            mesh.push_triangle(k[0], k[t], k[t + 1]);
        }
    }
    mesh
}

/// The faceted solids' vertex lists (shapes.md), φ = (1 + √5)/2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Solid {
    Tetrahedron,
    Octahedron,
    Dodecahedron,
    Icosahedron,
    Buckyball,
    Diamond,
}

fn vertices(solid: Solid) -> Vec<DVec3> {
    let phi = (1.0 + 5f64.sqrt()) / 2.0;
    let (ip, ip2) = (1.0 / phi, 1.0 / (phi * phi));
    let mut p = Vec::new();
    match solid {
        Solid::Tetrahedron => {
            for v in [
                [1.0, 1.0, 1.0],
                [1.0, -1.0, -1.0],
                [-1.0, 1.0, -1.0],
                [-1.0, -1.0, 1.0],
            ] {
                add(&mut p, DVec3::from_array(v));
            }
        }
        Solid::Octahedron => {
            for s in [-1.0, 1.0] {
                add(&mut p, DVec3::new(s, 0.0, 0.0));
                add(&mut p, DVec3::new(0.0, s, 0.0));
                add(&mut p, DVec3::new(0.0, 0.0, s));
            }
        }
        Solid::Icosahedron => {
            for s in signs() {
                let (a, b) = (s.x, s.y);
                add(&mut p, DVec3::new(0.0, a * ip, b));
                add(&mut p, DVec3::new(a * ip, b, 0.0));
                add(&mut p, DVec3::new(a, 0.0, b * ip));
            }
        }
        Solid::Dodecahedron => {
            for s in signs() {
                let (a, b, c) = (s.x, s.y, s.z);
                add(&mut p, DVec3::new(a * ip, b * ip, c * ip));
                add(&mut p, DVec3::new(a, 0.0, b * ip2));
                add(&mut p, DVec3::new(0.0, a * ip2, b));
                add(&mut p, DVec3::new(a * ip2, b, 0.0));
            }
        }
        Solid::Buckyball => {
            let bases = [
                DVec3::new(0.0, 1.0, 3.0 * phi),
                DVec3::new(1.0, 2.0 + phi, 2.0 * phi),
                DVec3::new(phi, 2.0, phi * phi * phi),
            ];
            for base in bases {
                for s in signs() {
                    let x = s * base / (3.0 * phi);
                    // The even permutations: (a,b,c), (b,c,a), (c,a,b).
                    add(&mut p, x);
                    add(&mut p, DVec3::new(x.y, x.z, x.x));
                    add(&mut p, DVec3::new(x.z, x.x, x.y));
                }
            }
        }
        Solid::Diamond => {
            for i in 0..8 {
                let th = 2.0 * PI * f64::from(i) / 8.0 + PI / 8.0;
                let (sn, c) = th.sin_cos();
                add(&mut p, DVec3::new(c, sn, 0.0));
                add(&mut p, DVec3::new(0.6 * c, 0.6 * sn, 0.35));
            }
            add(&mut p, DVec3::new(0.0, 0.0, -0.8));
        }
    }
    p
}

pub(super) fn polyhedron(solid: Solid) -> Mesh {
    hull_mesh(&vertices(solid))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn face_sizes(solid: Solid) -> Vec<usize> {
        let mut sizes: Vec<usize> = hull(&vertices(solid))
            .iter()
            .map(|f| f.vertices.len())
            .collect();
        sizes.sort_unstable();
        sizes
    }

    #[test]
    fn faces_of_each_solid() {
        assert_eq!(face_sizes(Solid::Tetrahedron), vec![3; 4]);
        assert_eq!(face_sizes(Solid::Octahedron), vec![3; 8]);
        assert_eq!(face_sizes(Solid::Icosahedron), vec![3; 20]);
        assert_eq!(face_sizes(Solid::Dodecahedron), vec![5; 12]);
        let mut bucky = vec![5; 12];
        bucky.extend([6; 20]);
        assert_eq!(face_sizes(Solid::Buckyball), bucky);
        // Diamond: 8 pavilion triangles, 8 crown quads, the octagonal table.
        let mut diamond = vec![3; 8];
        diamond.extend([4; 8]);
        diamond.push(8);
        assert_eq!(face_sizes(Solid::Diamond), diamond);
    }

    #[test]
    fn vertex_counts() {
        let counts = [
            (Solid::Tetrahedron, 4),
            (Solid::Octahedron, 6),
            (Solid::Icosahedron, 12),
            (Solid::Dodecahedron, 20),
            (Solid::Buckyball, 60),
            (Solid::Diamond, 17),
        ];
        for (solid, n) in counts {
            assert_eq!(vertices(solid).len(), n, "{solid:?}");
        }
    }

    #[test]
    fn faces_sorted_and_started_at_smallest_vertex() {
        for solid in [Solid::Dodecahedron, Solid::Buckyball, Solid::Diamond] {
            let points = vertices(solid);
            let faces = hull(&points);
            for w in faces.windows(2) {
                assert_eq!(cmp3(w[0].normal, w[1].normal), Ordering::Less);
            }
            for f in &faces {
                let first = points[f.vertices[0]];
                assert!(f
                    .vertices
                    .iter()
                    .all(|&t| cmp3(first, points[t]) != Ordering::Greater));
                // Counter-clockwise about the outward normal, outward from the origin.
                let (a, b, c) = (
                    points[f.vertices[0]],
                    points[f.vertices[1]],
                    points[f.vertices[2]],
                );
                assert!((b - a).cross(c - a).dot(f.normal) > 0.0);
                assert!(f.normal.dot(a) > 0.0);
            }
        }
    }

    #[test]
    fn octahedron_first_face_is_the_all_negative_one() {
        // Smallest normal: (−1,−1,−1)/√3; its vertices CCW from outside,
        // starting at (−1,0,0): (−1,0,0), (0,0,−1), (0,−1,0).
        let m = polyhedron(Solid::Octahedron);
        let s = -1.0 / 3f32.sqrt();
        assert!((m.normals[0] - glam::Vec3::splat(s)).length() < 1e-7);
        let p: Vec<_> = (0..3).map(|k| m.positions[k].truncate()).collect();
        assert_eq!(
            p,
            vec![glam::Vec3::NEG_X, glam::Vec3::NEG_Z, glam::Vec3::NEG_Y]
        );
    }
}
