//! Polygon meshes as files hold them (separate position, texture and normal
//! indices per corner) → the renderer's indexed triangle [`Mesh`].
//!
//! Rules (scene-format.md, `mesh FILE`): polygons become triangle fans
//! (v0, vk, vk+1); every distinct (position, texture coordinate, normal)
//! corner becomes one vertex, numbered in order of first appearance.
//! Corners without a normal get a computed one: under flat shading the
//! face's Newell normal (so such corners are not shared between faces),
//! otherwise the normalized sum of the unnormalized Newell normals of the
//! faces sharing that vertex index (area-weighted; vertices are not welded
//! by position). Normals are computed in f64 from the stored f32 positions.

use std::collections::HashMap;

use glam::{DVec3, Vec2, Vec3};
use tiler_scene::Mesh;

/// One corner of a face: indices into the mesh's arrays (already checked).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Corner {
    pub v: u32,
    pub t: Option<u32>,
    pub n: Option<u32>,
}

/// A mesh file's contents.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PolyMesh {
    pub positions: Vec<Vec3>,
    pub texcoords: Vec<Vec2>,
    pub normals: Vec<Vec3>,
    /// Each face's corners; every face has at least 3.
    pub faces: Vec<Vec<Corner>>,
}

/// Newell's normal of a polygon, unnormalized (its length is twice the area).
pub fn newell(positions: &[Vec3], face: &[Corner]) -> DVec3 {
    let mut n = DVec3::ZERO;
    for (i, a) in face.iter().enumerate() {
        let b = face[(i + 1) % face.len()];
        let (a, b) = (
            positions[a.v as usize].as_dvec3(),
            positions[b.v as usize].as_dvec3(),
        );
        n.x += (a.y - b.y) * (a.z + b.z);
        n.y += (a.z - b.z) * (a.x + b.x);
        n.z += (a.x - b.x) * (a.y + b.y);
    }
    n
}

impl PolyMesh {
    /// The triangles of its fans: Σ (corners − 2).
    pub fn triangle_count(&self) -> u64 {
        self.faces.iter().map(|f| f.len() as u64 - 2).sum()
    }

    /// Whether some corner has no normal.
    pub fn missing_normals(&self) -> bool {
        self.faces.iter().flatten().any(|c| c.n.is_none())
    }

    /// The triangle mesh, with normals computed for `flat` or smooth shading.
    pub fn to_mesh(&self, flat: bool) -> Mesh {
        let missing = self.missing_normals();
        let face_normals: Vec<DVec3> = if missing {
            self.faces
                .iter()
                .map(|f| newell(&self.positions, f))
                .collect()
        } else {
            Vec::new()
        };
        let vertex_normals: Vec<Vec3> = if missing && !flat {
            let mut sum = vec![DVec3::ZERO; self.positions.len()];
            for (f, n) in self.faces.iter().zip(&face_normals) {
                for c in f {
                    sum[c.v as usize] += *n;
                }
            }
            sum.iter()
                .map(|n| n.normalize_or_zero().as_vec3())
                .collect()
        } else {
            Vec::new()
        };
        let mut mesh = Mesh::default();
        // key: (position, texcoord or -1, normal index, or -1 computed
        // vertex normal, or -2 - face for a flat face normal)
        let mut seen: HashMap<(u32, i64, i64), u32> = HashMap::new();
        for (fi, face) in self.faces.iter().enumerate() {
            let mut ids = Vec::with_capacity(face.len());
            for c in face {
                let t = c.t.map_or(-1, i64::from);
                let n = match c.n {
                    Some(n) => i64::from(n),
                    None if flat => -2 - fi as i64,
                    None => -1,
                };
                let id = *seen.entry((c.v, t, n)).or_insert_with(|| {
                    let normal = match c.n {
                        Some(n) => self.normals[n as usize].normalize_or_zero(),
                        None if flat => face_normals[fi].normalize_or_zero().as_vec3(),
                        None => vertex_normals[c.v as usize],
                    };
                    let tex = c.t.map_or(Vec2::ZERO, |t| self.texcoords[t as usize]);
                    mesh.push_vertex(self.positions[c.v as usize], normal, tex)
                });
                ids.push(id);
            }
            for k in 1..ids.len() - 1 {
                mesh.triangles.push([ids[0], ids[k], ids[k + 1]]);
            }
        }
        mesh
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(v: u32) -> Corner {
        Corner {
            v,
            t: None,
            n: None,
        }
    }

    /// A unit square in z = 0 (CCW from +z) and a triangle folded up along
    /// its right edge into x = 1.
    fn folded() -> PolyMesh {
        PolyMesh {
            positions: vec![
                Vec3::new(0.0, 0.0, 0.0),
                Vec3::new(1.0, 0.0, 0.0),
                Vec3::new(1.0, 1.0, 0.0),
                Vec3::new(0.0, 1.0, 0.0),
                Vec3::new(1.0, 0.0, 2.0),
            ],
            faces: vec![vec![c(0), c(1), c(2), c(3)], vec![c(1), c(2), c(4)]],
            ..PolyMesh::default()
        }
    }

    #[test]
    fn newell_is_twice_the_area_along_the_normal() {
        let m = folded();
        assert_eq!(newell(&m.positions, &m.faces[0]), DVec3::new(0.0, 0.0, 2.0));
        // triangle (1,0,0) (1,1,0) (1,0,2): area 1, normal +x
        assert_eq!(newell(&m.positions, &m.faces[1]), DVec3::new(2.0, 0.0, 0.0));
    }

    #[test]
    fn smooth_normals_are_area_weighted_and_shared() {
        let mesh = folded().to_mesh(false);
        assert_eq!(mesh.vertex_count(), 5);
        assert_eq!(mesh.triangles, vec![[0, 1, 2], [0, 2, 3], [1, 2, 4]]);
        let s = 0.5f32.sqrt();
        assert!((mesh.normals[1] - Vec3::new(s, 0.0, s)).length() < 1e-6);
        assert_eq!(mesh.normals[0], Vec3::Z);
        assert_eq!(mesh.normals[3], Vec3::Z);
        assert_eq!(mesh.normals[4], Vec3::X);
        mesh.validate().unwrap();
    }

    #[test]
    fn flat_normals_split_corners_per_face() {
        let mesh = folded().to_mesh(true);
        assert_eq!(mesh.vertex_count(), 7);
        assert_eq!(mesh.triangles, vec![[0, 1, 2], [0, 2, 3], [4, 5, 6]]);
        assert!(mesh.normals[..4].iter().all(|&n| n == Vec3::Z));
        assert!(mesh.normals[4..].iter().all(|&n| n == Vec3::X));
    }

    #[test]
    fn given_normals_and_texcoords_are_unrolled_per_distinct_corner() {
        let m = PolyMesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
            texcoords: vec![Vec2::ZERO, Vec2::ONE],
            normals: vec![Vec3::new(0.0, 0.0, 2.0)],
            faces: vec![
                vec![
                    Corner {
                        v: 0,
                        t: Some(0),
                        n: Some(0),
                    },
                    Corner {
                        v: 1,
                        t: Some(1),
                        n: Some(0),
                    },
                    Corner {
                        v: 2,
                        t: Some(1),
                        n: Some(0),
                    },
                ],
                vec![
                    Corner {
                        v: 0,
                        t: Some(1),
                        n: Some(0),
                    },
                    Corner {
                        v: 2,
                        t: Some(1),
                        n: Some(0),
                    },
                    Corner {
                        v: 1,
                        t: Some(1),
                        n: Some(0),
                    },
                ],
            ],
        };
        let mesh = m.to_mesh(false);
        assert_eq!(mesh.vertex_count(), 4);
        assert_eq!(mesh.triangles, vec![[0, 1, 2], [3, 2, 1]]);
        assert_eq!(mesh.normals[0], Vec3::Z);
        assert_eq!(mesh.texcoords[3], Vec2::ONE);
    }
}
