//! Constructive solid geometry per pixel: `union`, `intersection` and
//! `difference` of closed solids drawn as the exact boolean of their
//! tessellated triangles (scene-format.md, "Shapes"; docs/csg.md).
//!
//! A boolean's leaves are ordinary draws: vertex stage, assembly,
//! clipping, setup and binning are the frame's own. What differs is in
//! each tile, before its triangles are filled (`resolve`):
//!
//! 1. every leaf triangle of the tile is walked with the frame's own
//!    coverage and depth (`raster::tile::walk_groups` on a scratch depth
//!    buffer), giving a list of fragments per pixel: depth, triangle, and
//!    whether the ray enters or leaves that leaf's solid there (the
//!    triangle's facing, the leaf's winding, the projection's handedness);
//! 2. each pixel's fragments are sorted front to back and walked with an
//!    inside-count per leaf (Goldfeather's algorithm, as an A-buffer): the
//!    count starts at what the fragments behind imply (a solid cut by the
//!    near plane starts inside), and the first fragment where the
//!    boolean's value changes is the visible surface of the boolean there;
//! 3. the leaf triangles are then filled in submission order through their
//!    usual fragment programs (flat, Gouraud, Phong, textures, shadows),
//!    each behind a gate (`CsgTile::gated`): the depth buffer is swapped
//!    for one that is −∞ except at the pixels that triangle won, where it
//!    holds the real depth — so the triangle passes `GL_LESS` exactly
//!    where it is the boolean's surface and nearer than what is already
//!    drawn, and nothing else of the pipeline knows.
//!
//! A subtracted leaf (on the right of an odd number of `difference`s) is
//! drawn turned inside out ([`SceneCsg::new`] reverses its triangles and
//! normals, keeping each triangle's provoking vertex), so where it bounds
//! the result it is a front face lit with its own material and the normal
//! pointing out of the result — what a geometry kernel's mesh of the
//! result would show.
//!
//! The depth pass of shadow maps evaluates the same boolean (`depth`), so
//! the solid casts and receives its exact shadow. The rejected alternative:
//! a geometry kernel on the triangles before drawing (exact, but a new
//! mesh per boolean, and slivers where the tessellations cross); the
//! per-pixel boolean needs nothing but the fragments the rasterizer makes.

pub mod depth;
pub mod resolve;

use std::sync::Arc;

use glam::DMat4;
use tiler_scene::csg::signed_volume;
use tiler_scene::{CsgExpr, CsgOp, Mesh, Scene, Shape};

pub use resolve::{CsgTile, Resolver};

/// Most leaves in one boolean (one bit each in the inside mask).
pub const MAX_LEAVES: usize = 64;

/// A shape that is a leaf of a boolean.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Leaf {
    /// Its boolean (index into [`SceneCsg::booleans`]).
    pub boolean: u32,
    /// Its place among the boolean's leaves (left to right).
    pub leaf: u8,
    /// The drawn mesh (turned inside out when subtracted) encloses a
    /// positive volume: a front face of it enters its solid.
    pub outward: bool,
}

/// One step of a boolean's expression in postfix order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Step {
    Leaf(u8),
    Op(CsgOp),
}

/// A boolean's expression compiled for the per-pixel walk.
#[derive(Clone, Debug)]
pub struct Boolean {
    steps: Vec<Step>,
    /// How many leaves.
    pub leaves: usize,
    /// With at most [`TABLE_LEAVES`] leaves, the value for every inside
    /// mask, one bit each (else empty: the steps are evaluated).
    table: Vec<u64>,
}

/// Booleans of at most this many leaves are evaluated by a truth table.
pub const TABLE_LEAVES: usize = 12;

impl Boolean {
    fn compile(e: &CsgExpr, leaves: &[usize], steps: &mut Vec<Step>) {
        match e {
            CsgExpr::Shape(s) => {
                let k = leaves.iter().position(|l| l == s).unwrap_or(0);
                steps.push(Step::Leaf(k as u8));
            }
            CsgExpr::Op {
                op, left, right, ..
            } => {
                Self::compile(left, leaves, steps);
                Self::compile(right, leaves, steps);
                steps.push(Step::Op(*op));
            }
        }
    }

    fn new(steps: Vec<Step>, leaves: usize) -> Boolean {
        let mut b = Boolean {
            steps,
            leaves,
            table: Vec::new(),
        };
        if leaves <= TABLE_LEAVES {
            let n = 1usize << leaves;
            let mut table = vec![0u64; n.div_ceil(64)];
            for mask in 0..n {
                if b.eval_steps(mask as u64) {
                    table[mask / 64] |= 1 << (mask % 64);
                }
            }
            b.table = table;
        }
        b
    }

    /// Whether a point inside the leaves whose bits `inside` sets is
    /// inside the boolean.
    #[inline]
    pub fn eval(&self, inside: u64) -> bool {
        match self.table.get((inside / 64) as usize) {
            Some(bits) => bits >> (inside % 64) & 1 != 0,
            None => self.eval_steps(inside),
        }
    }

    fn eval_steps(&self, inside: u64) -> bool {
        let mut stack = 0u64;
        for s in &self.steps {
            match *s {
                Step::Leaf(l) => stack = (stack << 1) | ((inside >> l) & 1),
                Step::Op(op) => {
                    let (a, b) = ((stack >> 1) & 1 != 0, stack & 1 != 0);
                    stack = ((stack >> 2) << 1) | u64::from(op.apply(a, b));
                }
            }
        }
        stack & 1 != 0
    }
}

/// A scene's booleans, prepared once per renderer.
#[derive(Clone, Debug, Default)]
pub struct SceneCsg {
    /// Per shape: its leaf, or None for a shape drawn as it is.
    pub leaves: Vec<Option<Leaf>>,
    /// Per shape: the shape as drawn when it differs from the scene's (a
    /// subtracted leaf turned inside out).
    pub drawn: Vec<Option<Shape>>,
    pub booleans: Vec<Boolean>,
}

/// `mesh` turned inside out: each triangle (a, b, c) becomes (b, a, c)
/// (the provoking vertex c kept) and every normal reversed.
pub fn inside_out(mesh: &Mesh) -> Mesh {
    Mesh {
        positions: mesh.positions.clone(),
        normals: mesh.normals.iter().map(|n| -*n).collect(),
        texcoords: mesh.texcoords.clone(),
        triangles: mesh.triangles.iter().map(|t| [t[1], t[0], t[2]]).collect(),
    }
}

impl SceneCsg {
    /// Compiles every boolean of the scene. A boolean with more than
    /// [`MAX_LEAVES`] leaves, or a shape already a leaf of an earlier
    /// boolean, is left out (its shapes drawn as they are; the SDL reader
    /// refuses both).
    pub fn new(scene: &Scene) -> SceneCsg {
        let n = scene.shapes.len();
        let mut csg = SceneCsg {
            leaves: vec![None; n],
            drawn: vec![None; n],
            booleans: Vec::new(),
        };
        for e in &scene.booleans {
            let pol = e.polarities();
            let leaves: Vec<usize> = pol.iter().map(|&(s, _)| s).collect();
            let fits = leaves.len() <= MAX_LEAVES
                && leaves.iter().all(|&s| s < n && csg.leaves[s].is_none())
                && (1..leaves.len()).all(|i| !leaves[..i].contains(&leaves[i]));
            if !fits {
                continue;
            }
            let mut steps = Vec::new();
            Boolean::compile(e, &leaves, &mut steps);
            let b = csg.booleans.len() as u32;
            for (k, &(s, subtracted)) in pol.iter().enumerate() {
                let shape = &scene.shapes[s];
                let mut volume = signed_volume(&shape.mesh, &shape.world_from_object);
                if subtracted {
                    csg.drawn[s] = Some(Shape {
                        mesh: Arc::new(inside_out(&shape.mesh)),
                        ..shape.clone()
                    });
                    volume = -volume;
                }
                csg.leaves[s] = Some(Leaf {
                    boolean: b,
                    leaf: k as u8,
                    outward: volume > 0.0,
                });
            }
            csg.booleans.push(Boolean::new(steps, leaves.len()));
        }
        csg
    }

    /// Whether the scene has a boolean to draw.
    pub fn any(&self) -> bool {
        !self.booleans.is_empty()
    }

    /// Shape `i` as drawn: the scene's own, or its inside-out copy.
    pub fn shape<'a>(&'a self, i: usize, scene_shape: &'a Shape) -> &'a Shape {
        self.drawn
            .get(i)
            .and_then(Option::as_ref)
            .unwrap_or(scene_shape)
    }

    /// Shape `i`'s leaf, if it is one.
    pub fn leaf(&self, i: usize) -> Option<Leaf> {
        self.leaves.get(i).copied().flatten()
    }
}

/// Whether a projection mirrors the picture (a front face of a solid then
/// faces away from the viewer): `gluPerspective` and `glOrtho` with
/// left < right, bottom < top, near < far have det < 0 (the flip of z),
/// so a positive determinant of clip_from_world mirrors.
pub fn mirrors(clip_from_world: DMat4) -> bool {
    clip_from_world.determinant() > 0.0
}

/// Which shapes are subtracted leaves (they cast no projected shadow:
/// docs/csg.md).
pub fn subtracted(scene: &Scene) -> Vec<bool> {
    let mut out = vec![false; scene.shapes.len()];
    for e in &scene.booleans {
        for (s, neg) in e.polarities() {
            if let Some(o) = out.get_mut(s) {
                *o |= neg;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn postfix_evaluation_is_the_expression() {
        let op = |op, l, r| CsgExpr::Op {
            op,
            origin: String::new(),
            left: Box::new(l),
            right: Box::new(r),
        };
        let e = op(
            CsgOp::Difference,
            op(CsgOp::Intersection, CsgExpr::Shape(4), CsgExpr::Shape(2)),
            op(CsgOp::Union, CsgExpr::Shape(7), CsgExpr::Shape(1)),
        );
        let leaves = e.leaves();
        let mut steps = Vec::new();
        Boolean::compile(&e, &leaves, &mut steps);
        let b = Boolean::new(steps, 4);
        let slow = Boolean {
            table: Vec::new(),
            ..b.clone()
        };
        for mask in 0u64..16 {
            assert_eq!(b.eval(mask), slow.eval(mask));
            let inside = |s: usize| {
                let k = leaves.iter().position(|&l| l == s).unwrap();
                mask >> k & 1 != 0
            };
            assert_eq!(b.eval(mask), e.eval(&inside), "{mask:04b}");
        }
    }
}
