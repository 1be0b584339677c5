//! The generic shapes of SDL, tessellated triangle by triangle exactly as
//! `shared/shapes.md` says (vertex order included: flat shading takes each
//! triangle's last vertex).
//!
//! Takes a [`GenericShape`] and the current `tessellation slices stacks`;
//! gives an object-space [`Mesh`]. One file per family: `sphere`,
//! `cylinder` (cylinder, cone, taperedCylinder), `torus`, `cube` (cube,
//! square, plane), `teapot` (Newell's patches), `polyhedra` (the faceted
//! solids as convex hulls of their vertex lists). Angles are computed in
//! f64 and stored as f32; triangles whose three stored positions are not
//! distinct are dropped (by [`Mesh::push_triangle`]).

mod cube;
mod cylinder;
mod polyhedra;
mod sphere;
mod teapot;
mod torus;
pub use torus::torus_with_radii;

use crate::mesh::Mesh;
use polyhedra::Solid;
use std::f64::consts::PI;

/// SDL's generic shapes (scene-format.md, "Shapes").
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GenericShape {
    Cube,
    Sphere,
    Cylinder,
    Cone,
    /// `taperedCylinder s`: the radius at z = 1.
    TaperedCylinder(f32),
    Torus,
    Teapot,
    Square,
    Plane,
    Tetrahedron,
    Octahedron,
    Dodecahedron,
    Icosahedron,
    Buckyball,
    Diamond,
}

impl GenericShape {
    /// The SDL keyword that makes this shape.
    pub fn keyword(&self) -> &'static str {
        match self {
            GenericShape::Cube => "cube",
            GenericShape::Sphere => "sphere",
            GenericShape::Cylinder => "cylinder",
            GenericShape::Cone => "cone",
            GenericShape::TaperedCylinder(_) => "taperedCylinder",
            GenericShape::Torus => "torus",
            GenericShape::Teapot => "teapot",
            GenericShape::Square => "square",
            GenericShape::Plane => "plane",
            GenericShape::Tetrahedron => "tetrahedron",
            GenericShape::Octahedron => "octahedron",
            GenericShape::Dodecahedron => "dodecahedron",
            GenericShape::Icosahedron => "icosahedron",
            GenericShape::Buckyball => "buckyball",
            GenericShape::Diamond => "diamond",
        }
    }
}

impl GenericShape {
    /// The tessellation this shape really uses at `tessellation slices
    /// stacks`: (slices, stacks) after clamping for the curved shapes, the
    /// teapot's patch grid k = max(2, slices/4) alone (it ignores stacks),
    /// (0, 0) for the shapes that ignore both. Two statements with the same
    /// key make the same mesh, so it keys the reader's mesh cache.
    pub fn tessellation_key(&self, slices: u32, stacks: u32) -> (u32, u32) {
        let slices = slices.clamp(3, 4096);
        let stacks = stacks.clamp(2, 4096);
        match self {
            GenericShape::Sphere
            | GenericShape::Cylinder
            | GenericShape::Cone
            | GenericShape::TaperedCylinder(_)
            | GenericShape::Torus => (slices, stacks),
            GenericShape::Teapot => ((slices / 4).max(2), 0),
            _ => (0, 0),
        }
    }

    /// An upper bound of the triangles [`tessellate`] makes at `slices` ×
    /// `stacks`, computed without tessellating (exact but for the
    /// degenerate triangles that are dropped), so that a scene's triangle
    /// budget is checked before a byte is allocated.
    pub fn triangle_bound(&self, slices: u32, stacks: u32) -> u64 {
        let (a, b) = self.tessellation_key(slices, stacks);
        let (a, b) = (u64::from(a), u64::from(b));
        match self {
            GenericShape::Sphere | GenericShape::Torus => 2 * a * b,
            // the wall, the base disk and the cap disk
            GenericShape::Cylinder | GenericShape::Cone | GenericShape::TaperedCylinder(_) => {
                2 * a * b + 2 * a
            }
            // 32 patches of k × k cells, two triangles each
            GenericShape::Teapot => 64 * a * a,
            GenericShape::Cube => 12,
            GenericShape::Square => 2,
            GenericShape::Plane => 4,
            // the faceted solids are small and fixed: a generous bound
            _ => 256,
        }
    }
}

/// Tessellates `shape` at `slices` × `stacks` (clamped to 3..=4096 and
/// 2..=4096; only the curved shapes use them, the teapot only slices).
pub fn tessellate(shape: GenericShape, slices: u32, stacks: u32) -> Mesh {
    let slices = slices.clamp(3, 4096);
    let stacks = stacks.clamp(2, 4096);
    match shape {
        GenericShape::Cube => cube::cube(),
        GenericShape::Sphere => sphere::sphere(slices, stacks),
        GenericShape::Cylinder => cylinder::tapered_cylinder(1.0, slices, stacks),
        GenericShape::Cone => cylinder::tapered_cylinder(0.0, slices, stacks),
        GenericShape::TaperedCylinder(s) => cylinder::tapered_cylinder(s, slices, stacks),
        GenericShape::Torus => torus::torus(slices, stacks),
        GenericShape::Teapot => teapot::teapot(slices),
        GenericShape::Square => cube::square(),
        GenericShape::Plane => cube::plane(),
        GenericShape::Tetrahedron => polyhedra::polyhedron(Solid::Tetrahedron),
        GenericShape::Octahedron => polyhedra::polyhedron(Solid::Octahedron),
        GenericShape::Dodecahedron => polyhedra::polyhedron(Solid::Dodecahedron),
        GenericShape::Icosahedron => polyhedra::polyhedron(Solid::Icosahedron),
        GenericShape::Buckyball => polyhedra::polyhedron(Solid::Buckyball),
        GenericShape::Diamond => polyhedra::polyhedron(Solid::Diamond),
    }
}

/// θ_i = 2π·i/slices, in f64.
fn theta(i: u32, slices: u32) -> f64 {
    2.0 * PI * f64::from(i) / f64::from(slices)
}

/// A grid cell with corners a, b, c, d counter-clockwise seen from outside:
/// the triangles (a, b, c) and (a, c, d), each dropped if degenerate.
fn cell(mesh: &mut Mesh, a: u32, b: u32, c: u32, d: u32) {
    mesh.push_triangle(a, b, c);
    mesh.push_triangle(a, c, d);
}

#[cfg(test)]
mod tests;
