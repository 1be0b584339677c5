//! Indexed triangle meshes: what every shape becomes before it is drawn.
//!
//! One index addresses a position, a normal and a texture coordinate
//! together (the unit's second mesh layout of §4.3.1); readers of files with
//! separate indices per attribute unroll them into unique corners.

use glam::{Vec2, Vec3, Vec4};

#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Object-space positions; w = 1, or w = 0 for points at infinity (`plane`).
    pub positions: Vec<Vec4>,
    /// One unit normal per position.
    pub normals: Vec<Vec3>,
    /// One (s, t) per position.
    pub texcoords: Vec<Vec2>,
    /// Counter-clockwise seen from outside; the last corner is the provoking vertex.
    pub triangles: Vec<[u32; 3]>,
}

impl Mesh {
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// Appends a vertex and returns its index.
    pub fn push_vertex(&mut self, position: Vec3, normal: Vec3, texcoord: Vec2) -> u32 {
        let index = self.positions.len() as u32;
        self.positions.push(position.extend(1.0));
        self.normals.push(normal);
        self.texcoords.push(texcoord);
        index
    }

    /// Appends a triangle unless its three positions (as stored, in f32)
    /// are not distinct (shapes.md drops those).
    pub fn push_triangle(&mut self, a: u32, b: u32, c: u32) {
        let (pa, pb, pc) = (
            self.positions[a as usize],
            self.positions[b as usize],
            self.positions[c as usize],
        );
        if pa == pb || pb == pc || pa == pc {
            return;
        }
        self.triangles.push([a, b, c]);
    }

    /// Checks the invariants the renderer relies on: parallel attribute
    /// arrays, indices in range, finite numbers.
    pub fn validate(&self) -> Result<(), String> {
        let n = self.positions.len();
        if self.normals.len() != n || self.texcoords.len() != n {
            return Err(format!(
                "mesh has {n} positions but {} normals and {} texture coordinates",
                self.normals.len(),
                self.texcoords.len()
            ));
        }
        for (i, t) in self.triangles.iter().enumerate() {
            if t.iter().any(|&k| k as usize >= n) {
                return Err(format!("triangle {i} has an index out of range"));
            }
        }
        if !self.positions.iter().all(|p| p.is_finite())
            || !self.normals.iter().all(|p| p.is_finite())
            || !self.texcoords.iter().all(|p| p.is_finite())
        {
            return Err("mesh has a NaN or infinite number".into());
        }
        Ok(())
    }
}
