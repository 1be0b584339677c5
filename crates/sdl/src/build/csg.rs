//! Booleans: `union A B`, `intersection A B`, `difference A B`. A boolean
//! statement opens a node that the next two objects (shapes or booleans)
//! complete; a completed top-level boolean goes to `Scene::booleans`.
//! After the last statement (when mesh files are finished) every leaf is
//! checked: a boolean needs closed solids, so a `square`, a `plane`, a
//! teapot or a mesh with holes is an error located at its statement.

use tiler_scene::csg::{open_edges, signed_volume};
use tiler_scene::{CsgExpr, CsgOp};

use super::{Reader, Result};

/// Most shapes in one boolean (the renderer's inside mask has a bit each).
pub const MAX_LEAVES: usize = 64;

/// A boolean statement waiting for its objects.
pub(super) struct Open {
    /// The statement's token.
    pub tok: usize,
    op: CsgOp,
    origin: String,
    left: Option<CsgExpr>,
}

/// The booleans being read.
#[derive(Default)]
pub(super) struct Booleans {
    pub open: Vec<Open>,
    /// Every leaf: (shape index, its statement's token).
    leaves: Vec<(usize, usize)>,
    /// Each top-level boolean's statement token (as `Scene::booleans`).
    tops: Vec<usize>,
}

impl Booleans {
    /// The token of the innermost boolean still waiting for an object.
    pub fn last_open(&self) -> Option<usize> {
        self.open.last().map(|o| o.tok)
    }
}

impl Reader<'_> {
    /// `union`, `intersection`, `difference` at statement `stmt`.
    pub(super) fn open_boolean(&mut self, stmt: usize, op: CsgOp) {
        let t = &self.toks[stmt];
        let origin = format!("{}:{}", self.file, t.line);
        self.booleans.open.push(Open {
            tok: stmt,
            op,
            origin,
            left: None,
        });
    }

    /// Shape `shape` (read at statement `stmt`) is finished: it completes
    /// the open booleans it belongs to.
    pub(super) fn object_done(&mut self, shape: usize, stmt: usize) {
        if self.booleans.open.is_empty() {
            return;
        }
        self.booleans.leaves.push((shape, stmt));
        let mut done = CsgExpr::Shape(shape);
        let mut tok = stmt;
        while let Some(top) = self.booleans.open.last_mut() {
            match top.left.take() {
                None => {
                    top.left = Some(done);
                    return;
                }
                Some(left) => {
                    let Some(top) = self.booleans.open.pop() else {
                        return;
                    };
                    tok = top.tok;
                    done = CsgExpr::Op {
                        op: top.op,
                        origin: top.origin,
                        left: Box::new(left),
                        right: Box::new(done),
                    };
                }
            }
        }
        self.scene.booleans.push(done);
        self.booleans.tops.push(tok);
    }

    /// Every leaf must be a closed solid with a volume (after the meshes
    /// are finished).
    pub(super) fn check_booleans(&self) -> Result<()> {
        for (e, &tok) in self.scene.booleans.iter().zip(&self.booleans.tops) {
            let n = e.leaves().len();
            if n > MAX_LEAVES {
                let kw = self.kw(tok).to_string();
                return Err(self.bad(
                    tok,
                    format!(
                        "'{kw}' combines {n} shapes: a boolean may have at most {MAX_LEAVES} \
                         (split it into booleans side by side)"
                    ),
                    format!("at most {MAX_LEAVES} shapes"),
                ));
            }
        }
        for &(shape, tok) in &self.booleans.leaves {
            let s = &self.scene.shapes[shape];
            let kw = self.kw(tok).to_string();
            let fail = |why: String| {
                Err(self.bad(
                    tok,
                    format!(
                        "'{}' cannot be an object of a boolean: {why}; union, intersection and \
                         difference need closed solids (cube, sphere, cylinder, cone, \
                         taperedCylinder, torus, the polyhedra, or a closed mesh)",
                        s.name
                    ),
                    "a closed solid",
                ))
            };
            if s.is_plane {
                return fail("the plane is infinite".into());
            }
            if self.lenient && s.mesh.triangles.is_empty() {
                // a mesh file a lenient read did not find (warned): the
                // empty solid
                continue;
            }
            let open = open_edges(&s.mesh);
            if open > 0 {
                let what = match kw.as_str() {
                    "square" => "a square is a surface, not a solid".to_string(),
                    "teapot" => format!(
                        "the teapot is not closed ({open} of its edges border a hole or a \
                         face wound the other way)"
                    ),
                    _ => format!(
                        "its triangles do not close ({open} edges border a hole or a face \
                         wound the other way)"
                    ),
                };
                return fail(what);
            }
            let v = signed_volume(&s.mesh, &s.world_from_object);
            if !v.is_finite() || v == 0.0 {
                return fail("it encloses no volume".into());
            }
        }
        Ok(())
    }
}
