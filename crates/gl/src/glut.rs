//! GLUT: its window and callbacks ([`Glut`], feature `window`, in the
//! default build; `window.rs`), and its solid and wire shapes, made from
//! `tiler_scene::shapes` where they match (the same tessellation SDL's
//! generic shapes use):
//!
//! | GLUT | mesh |
//! |---|---|
//! | `glutSolidSphere(r, slices, stacks)` | SDL `sphere` at `slices stacks`, positions × r (poles on ±z, as GLUT's) |
//! | `glutSolidCube(size)` | SDL `cube` (±1), positions × size/2 |
//! | `glutSolidTorus(inner, outer, nsides, rings)` | SDL `torus`'s construction with tube radius `inner` and ring radius `outer` (rings around the ring, nsides around the tube); `(0.2, 1, s, r)` is SDL's `torus` at `tessellation r s` exactly |
//! | `glutSolidTeapot(size)` | SDL `teapot` (which is `glutSolidTeapot(1.0)`) with GLUT's 7 cells per patch side (10 for the wire teapot, as GLUT 3.7), positions × size |
//!
//! The wire versions draw the same triangles as `glPolygonMode(GL_LINE)`.

#[cfg(feature = "window")]
mod window;
#[cfg(feature = "window")]
pub use window::*;

use glam::Vec4;
use tiler_scene::shapes::{tessellate, torus_with_radii, GenericShape};
use tiler_scene::Mesh;

use crate::{Gl, GlError};

fn scaled(mut mesh: Mesh, s: f32) -> Mesh {
    if s != 1.0 {
        for p in &mut mesh.positions {
            *p = Vec4::new(p.x * s, p.y * s, p.z * s, p.w);
        }
    }
    mesh
}

/// The torus of shapes.md with ring radius `outer` and tube radius `inner`
/// (the scene crate's construction; GLUT's counts clamped as SDL's are).
fn torus(inner: f64, outer: f64, nsides: u32, rings: u32) -> Mesh {
    torus_with_radii(outer, inner, rings.clamp(3, 4096), nsides.clamp(2, 4096))
}

impl Gl {
    fn glut_shape(&mut self, name: String, mesh: Mesh, wire: bool) {
        self.calls += 1;
        if self.immediate.begun.is_some() {
            self.record(GlError::InvalidOperation);
            return;
        }
        self.add_solid(name, mesh, wire);
    }

    fn teapot(&mut self, size: f64, wire: bool) {
        let cells = if wire { 10 } else { 7 };
        let mesh = scaled(tessellate(GenericShape::Teapot, 4 * cells, 2), size as f32);
        let kind = if wire { "Wire" } else { "Solid" };
        self.glut_shape(format!("glut{kind}Teapot({size})"), mesh, wire);
    }

    /// `glutSolidTeapot(size)`.
    pub fn solid_teapot(&mut self, size: f64) {
        self.teapot(size, false);
    }

    /// `glutWireTeapot(size)`.
    pub fn wire_teapot(&mut self, size: f64) {
        self.teapot(size, true);
    }

    /// The teapot at SDL's `tessellation slices …` (⌊slices/4⌋ cells a
    /// patch side), for comparing with a scene's `teapot`.
    pub fn solid_teapot_tessellated(&mut self, size: f64, slices: u32) {
        let mesh = scaled(tessellate(GenericShape::Teapot, slices, 2), size as f32);
        self.glut_shape(format!("teapot({size}, {slices})"), mesh, false);
    }

    fn sphere(&mut self, radius: f64, slices: u32, stacks: u32, wire: bool) {
        let mesh = scaled(
            tessellate(GenericShape::Sphere, slices, stacks),
            radius as f32,
        );
        self.glut_shape(
            format!("glutSphere({radius}, {slices}, {stacks})"),
            mesh,
            wire,
        );
    }

    /// `glutSolidSphere(radius, slices, stacks)`.
    pub fn solid_sphere(&mut self, radius: f64, slices: u32, stacks: u32) {
        self.sphere(radius, slices, stacks, false);
    }

    /// `glutWireSphere(radius, slices, stacks)`.
    pub fn wire_sphere(&mut self, radius: f64, slices: u32, stacks: u32) {
        self.sphere(radius, slices, stacks, true);
    }

    fn cube(&mut self, size: f64, wire: bool) {
        let mesh = scaled(tessellate(GenericShape::Cube, 3, 2), (size / 2.0) as f32);
        self.glut_shape(format!("glutCube({size})"), mesh, wire);
    }

    /// `glutSolidCube(size)`.
    pub fn solid_cube(&mut self, size: f64) {
        self.cube(size, false);
    }

    /// `glutWireCube(size)`.
    pub fn wire_cube(&mut self, size: f64) {
        self.cube(size, true);
    }

    fn torus_shape(&mut self, inner: f64, outer: f64, nsides: u32, rings: u32, wire: bool) {
        let mesh = torus(inner, outer, nsides, rings);
        self.glut_shape(
            format!("glutTorus({inner}, {outer}, {nsides}, {rings})"),
            mesh,
            wire,
        );
    }

    /// `glutSolidTorus(innerRadius, outerRadius, nsides, rings)`.
    pub fn solid_torus(&mut self, inner: f64, outer: f64, nsides: u32, rings: u32) {
        self.torus_shape(inner, outer, nsides, rings, false);
    }

    /// `glutWireTorus(innerRadius, outerRadius, nsides, rings)`.
    pub fn wire_torus(&mut self, inner: f64, outer: f64, nsides: u32, rings: u32) {
        self.torus_shape(inner, outer, nsides, rings, true);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torus_is_sdl_torus() {
        assert_eq!(
            torus(0.2, 1.0, 16, 32),
            tessellate(GenericShape::Torus, 32, 16)
        );
    }
}
