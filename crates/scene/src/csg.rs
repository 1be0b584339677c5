//! Constructive solid geometry: Hill's `union A B`, `intersection A B` and
//! `difference A B` as plain data — a tree whose leaves are shapes of the
//! scene (indices into [`crate::Scene::shapes`]), each a closed solid
//! (its tessellated triangles bound a volume), and the two facts about a
//! leaf's mesh that a boolean needs: whether it is closed ([`open_edges`])
//! and which way it is wound ([`signed_volume`]).
//!
//! How a boolean is drawn (the exact boolean of the solids, per pixel) is
//! the renderer's business (`tiler-render`'s `csg` module).

use std::collections::HashMap;

use glam::{DMat4, DVec3, Mat4};

use crate::mesh::Mesh;

/// A boolean operation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CsgOp {
    /// A ∪ B: inside either.
    Union,
    /// A ∩ B: inside both.
    Intersection,
    /// A − B: inside A and not inside B.
    Difference,
}

impl CsgOp {
    /// The SDL keyword.
    pub fn keyword(self) -> &'static str {
        match self {
            CsgOp::Union => "union",
            CsgOp::Intersection => "intersection",
            CsgOp::Difference => "difference",
        }
    }

    /// Whether a point inside A (`a`) and inside B (`b`) is inside the result.
    #[inline]
    pub fn apply(self, a: bool, b: bool) -> bool {
        match self {
            CsgOp::Union => a | b,
            CsgOp::Intersection => a & b,
            CsgOp::Difference => a & !b,
        }
    }
}

/// A boolean expression over the scene's shapes.
#[derive(Clone, Debug, PartialEq)]
pub enum CsgExpr {
    /// A shape of the scene (its index in `Scene::shapes`), a closed solid.
    Shape(usize),
    /// `op left right`, read at `origin` (file:line).
    Op {
        op: CsgOp,
        origin: String,
        left: Box<CsgExpr>,
        right: Box<CsgExpr>,
    },
}

impl CsgExpr {
    /// The leaves (shape indices), left to right.
    pub fn leaves(&self) -> Vec<usize> {
        let mut out = Vec::new();
        self.walk(&mut |s, _| out.push(s), false);
        out
    }

    /// Each leaf with its polarity: true when the leaf is subtracted, i.e.
    /// it stands on the right of an odd number of `difference`s (its
    /// surface is then seen from inside where it bounds the result).
    pub fn polarities(&self) -> Vec<(usize, bool)> {
        let mut out = Vec::new();
        self.walk(&mut |s, neg| out.push((s, neg)), false);
        out
    }

    fn walk(&self, f: &mut impl FnMut(usize, bool), neg: bool) {
        match self {
            CsgExpr::Shape(s) => f(*s, neg),
            CsgExpr::Op {
                op, left, right, ..
            } => {
                left.walk(f, neg);
                right.walk(f, neg ^ (*op == CsgOp::Difference));
            }
        }
    }

    /// Whether a point is inside the result, given whether it is inside
    /// each leaf shape.
    pub fn eval(&self, inside: &impl Fn(usize) -> bool) -> bool {
        match self {
            CsgExpr::Shape(s) => inside(*s),
            CsgExpr::Op {
                op, left, right, ..
            } => op.apply(left.eval(inside), right.eval(inside)),
        }
    }

    /// The operation at the root (None for a lone shape).
    pub fn op(&self) -> Option<(CsgOp, &str)> {
        match self {
            CsgExpr::Shape(_) => None,
            CsgExpr::Op { op, origin, .. } => Some((*op, origin)),
        }
    }

    /// Where leaf `shape` stands, from the root down, as a reader says it:
    /// "the right operand of `difference` (scene.sdl:4), in the left
    /// operand of `union` (scene.sdl:2)"; None when it is not a leaf.
    pub fn describe_leaf(&self, shape: usize) -> Option<String> {
        let mut path = Vec::new();
        self.path_to(shape, &mut path).then(|| {
            path.iter()
                .rev()
                .map(|(side, op, origin)| format!("the {side} operand of `{op}` ({origin})"))
                .collect::<Vec<_>>()
                .join(", in ")
        })
    }

    fn path_to(&self, shape: usize, path: &mut Vec<(&'static str, &'static str, String)>) -> bool {
        match self {
            CsgExpr::Shape(s) => *s == shape,
            CsgExpr::Op {
                op,
                origin,
                left,
                right,
            } => {
                for (side, e) in [("left", left), ("right", right)] {
                    if e.path_to(shape, path) {
                        path.push((side, op.keyword(), origin.clone()));
                        return true;
                    }
                }
                false
            }
        }
    }

    /// The expression as text, leaves named by `name`: `difference(cube,
    /// sphere)`.
    pub fn to_text(&self, name: &impl Fn(usize) -> String) -> String {
        match self {
            CsgExpr::Shape(s) => name(*s),
            CsgExpr::Op {
                op, left, right, ..
            } => format!(
                "{}({}, {})",
                op.keyword(),
                left.to_text(name),
                right.to_text(name)
            ),
        }
    }
}

/// The welded corner ids of every triangle: corners at the same position
/// get the same id, since meshes repeat a position where normals or texture
/// coordinates differ (a cube's edges, a sphere's seam). Positions are
/// compared on a grid of 2⁻²⁰ of the mesh's extent, so that the seam of a
/// sphere (sin 2π in f64 is not 0) welds too: on screen such corners snap
/// to the same sub-pixel point.
fn welded(mesh: &Mesh) -> Vec<[u32; 3]> {
    let extent = mesh
        .positions
        .iter()
        .map(|p| p.truncate().abs().max_element())
        .filter(|e| e.is_finite())
        .fold(0.0f32, f32::max);
    let cell = f64::from(extent.max(f32::MIN_POSITIVE)) / f64::from(1u32 << 20);
    let mut ids: HashMap<[i64; 4], u32> = HashMap::new();
    let id_of: Vec<u32> = mesh
        .positions
        .iter()
        .map(|p| {
            let q = |v: f32| (f64::from(v) / cell).round() as i64;
            let key = [q(p.x), q(p.y), q(p.z), q(p.w)];
            let n = ids.len() as u32;
            *ids.entry(key).or_insert(n)
        })
        .collect();
    mesh.triangles
        .iter()
        .map(|t| t.map(|i| id_of.get(i as usize).copied().unwrap_or(u32::MAX)))
        .collect()
}

/// How many edges of the mesh (corners welded by position) are not
/// matched by an edge running the other way: 0 for a closed surface
/// wound consistently — what a boolean needs to tell inside from outside.
/// A `square` has 4, a mesh with a hole one per edge of its rim; a solid
/// with one face wound the wrong way counts that face's edges twice.
pub fn open_edges(mesh: &Mesh) -> usize {
    let mut balance: HashMap<(u32, u32), i32> = HashMap::new();
    for t in welded(mesh) {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            if a == b {
                continue;
            }
            let (key, d) = if a < b { ((a, b), 1) } else { ((b, a), -1) };
            *balance.entry(key).or_insert(0) += d;
        }
    }
    balance.values().map(|v| v.unsigned_abs() as usize).sum()
}

/// The signed volume the mesh encloses after `world_from_object`:
/// positive when its triangles run counter-clockwise seen from outside,
/// negative when they are wound inside out (or mirrored by the CT), 0 for
/// a flat or open-and-degenerate one. Points at infinity (w = 0) give NaN.
pub fn signed_volume(mesh: &Mesh, world_from_object: &Mat4) -> f64 {
    let m: DMat4 = world_from_object.as_dmat4();
    let world: Vec<DVec3> = mesh
        .positions
        .iter()
        .map(|p| {
            let w = m * p.as_dvec4();
            if w.w == 0.0 {
                DVec3::NAN
            } else {
                w.truncate() / w.w
            }
        })
        .collect();
    // Relative to a point of the mesh, so that a solid far from the origin
    // keeps its digits.
    let o = world.first().copied().unwrap_or(DVec3::ZERO);
    let mut v = 0.0;
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| world.get(i as usize).copied().unwrap_or(DVec3::NAN) - o);
        v += a.dot(b.cross(c));
    }
    v / 6.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes::{tessellate, GenericShape};

    #[test]
    fn the_solid_shapes_are_closed_and_wound_outward() {
        for shape in [
            GenericShape::Cube,
            GenericShape::Sphere,
            GenericShape::Cylinder,
            GenericShape::Cone,
            GenericShape::TaperedCylinder(0.5),
            GenericShape::Torus,
            GenericShape::Tetrahedron,
            GenericShape::Octahedron,
            GenericShape::Dodecahedron,
            GenericShape::Icosahedron,
            GenericShape::Buckyball,
            GenericShape::Diamond,
        ] {
            for (sl, st) in [(3, 3), (8, 4), (32, 16)] {
                let m = tessellate(shape, sl, st);
                assert_eq!(open_edges(&m), 0, "{shape:?} {sl}x{st}");
                assert!(
                    signed_volume(&m, &Mat4::IDENTITY) > 0.0,
                    "{shape:?} {sl}x{st}"
                );
            }
        }
        let sq = tessellate(GenericShape::Square, 8, 4);
        assert_eq!(open_edges(&sq), 4);
        let m = tessellate(GenericShape::Cube, 1, 1);
        let v = signed_volume(&m, &Mat4::from_scale(glam::Vec3::new(1.0, 2.0, -1.0)));
        assert!((v + 16.0).abs() < 1e-9, "{v}");
    }

    #[test]
    fn polarity_and_evaluation() {
        // difference(0, union(1, difference(2, 3)))
        let op = |op, l, r| CsgExpr::Op {
            op,
            origin: "f:1".into(),
            left: Box::new(l),
            right: Box::new(r),
        };
        let e = op(
            CsgOp::Difference,
            CsgExpr::Shape(0),
            op(
                CsgOp::Union,
                CsgExpr::Shape(1),
                op(CsgOp::Difference, CsgExpr::Shape(2), CsgExpr::Shape(3)),
            ),
        );
        assert_eq!(
            e.polarities(),
            vec![(0, false), (1, true), (2, true), (3, false)]
        );
        assert!(e.eval(&|s| s == 0 || s == 3));
        assert!(!e.eval(&|s| s == 0 || s == 1));
        assert_eq!(
            e.describe_leaf(3).unwrap(),
            "the right operand of `difference` (f:1), in the right operand of `union` (f:1), \
             in the right operand of `difference` (f:1)"
        );
        assert_eq!(e.describe_leaf(7), None);
    }
}
