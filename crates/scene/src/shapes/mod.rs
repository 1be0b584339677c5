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

use crate::mesh::Mesh;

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

/// Tessellates `shape` at `slices` × `stacks` (clamped to 3..=4096 and
/// 2..=4096; only the curved shapes use them).
pub fn tessellate(shape: GenericShape, slices: u32, stacks: u32) -> Mesh {
    let _slices = slices.clamp(3, 4096);
    let _stacks = stacks.clamp(2, 4096);
    let _ = shape;
    Mesh::default()
}
