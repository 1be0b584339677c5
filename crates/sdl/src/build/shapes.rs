//! Shapes: generic shapes (tessellated once per shape and tessellation,
//! shared), `mesh` files (finished after the last statement), booleans; each
//! shape takes the CT, material and texture state when it is read, within
//! the budgets of shapes and triangles.

use std::collections::HashMap;
use std::sync::Arc;

use glam::Vec2;
use tiler_scene::shapes::{tessellate, GenericShape};
use tiler_scene::{CsgOp, Mesh, ShadeModel, Shape, TextureSource, Texturing};

use super::{Args, Reader, Result, TexSel};
use crate::limits::read_bounded;
use crate::mesh3vn::parse_3vn;
use crate::obj::parse_obj;
use crate::polymesh::PolyMesh;
use crate::statements::{self, ShapeOp};

impl Reader<'_> {
    pub(super) fn shape(&mut self, op: ShapeOp, a: &Args) -> Result<()> {
        match op {
            ShapeOp::Generic(shape) => self.generic(a, shape),
            ShapeOp::TaperedCylinder => {
                self.check_range(a, 0, &statements::TOP_RADIUS)?;
                self.generic(a, GenericShape::TaperedCylinder(a.f[0] as f32))
            }
            ShapeOp::Mesh => self.mesh(a),
            ShapeOp::Union => self.boolean(a, CsgOp::Union),
            ShapeOp::Intersection => self.boolean(a, CsgOp::Intersection),
            ShapeOp::Difference => self.boolean(a, CsgOp::Difference),
        }
    }

    fn boolean(&mut self, a: &Args, op: CsgOp) -> Result<()> {
        self.open_boolean(a.stmt, op);
        Ok(())
    }

    fn generic(&mut self, a: &Args, shape: GenericShape) -> Result<()> {
        let taper = match shape {
            GenericShape::TaperedCylinder(s) => s.to_bits(),
            _ => 0,
        };
        self.count_triangles(a.stmt, shape.triangle_bound(self.slices, self.stacks))?;
        let key = (
            shape.keyword(),
            taper,
            shape.tessellation_key(self.slices, self.stacks),
        );
        let mesh = match self.generic.get(&key) {
            Some(m) => m.clone(),
            None => {
                let m = Arc::new(tessellate(shape, self.slices, self.stacks));
                self.generic.insert(key, m.clone());
                m
            }
        };
        let name = match shape {
            GenericShape::TaperedCylinder(_) => {
                format!("taperedCylinder {}", self.toks[a.tok[0]].text)
            }
            _ => shape.keyword().to_string(),
        };
        let square = matches!(shape, GenericShape::Square).then_some(());
        self.add_shape(a.stmt, name, mesh, shape == GenericShape::Plane, square)
    }

    fn mesh(&mut self, a: &Args) -> Result<()> {
        let tok = a.tok[0];
        let found = self.resolve(tok, "mesh file");
        let Some(path) = self.skip_file(found, "the shape is drawn without it")? else {
            let name = format!("mesh {} (not found)", self.toks[tok].text);
            return self.add_shape(a.stmt, name, Arc::new(Mesh::default()), false, None);
        };
        let poly = match self.polys.get(&path) {
            Some(p) => p.clone(),
            None => {
                let cannot = |why: String| {
                    self.bad(
                        tok,
                        format!("cannot read mesh file '{}': {why}", path.display()),
                        "an OBJ or .3vn mesh",
                    )
                };
                let left = self.limits.file_bytes.saturating_sub(self.file_bytes);
                let bytes = read_bounded(&path, left, true).map_err(cannot)?;
                let text = String::from_utf8_lossy(&bytes);
                let is_obj = path
                    .extension()
                    .is_some_and(|e| e.eq_ignore_ascii_case("obj"));
                let parsed = if is_obj {
                    parse_obj(&text)
                } else {
                    parse_3vn(&text)
                };
                let poly = Arc::new(
                    parsed.map_err(|why| cannot(crate::limits::shorten(&why).into_owned()))?,
                );
                self.file_bytes += bytes.len() as u64;
                self.scene.files_read.push(path.clone());
                self.polys.insert(path, poly.clone());
                poly
            }
        };
        self.count_triangles(a.stmt, poly.triangle_count())?;
        let name = format!("mesh {}", self.toks[tok].text);
        self.add_shape(a.stmt, name, Arc::new(Mesh::default()), false, None)?;
        self.unfinished.push((self.scene.shapes.len() - 1, poly));
        Ok(())
    }

    /// Adds a shape's triangles to the budget, or refuses the shape (also
    /// when it is one shape more than the budget of shapes).
    fn count_triangles(&mut self, stmt: usize, triangles: u64) -> Result<()> {
        if self.scene.shapes.len() as u64 >= self.limits.shapes {
            let kw = self.kw(stmt).to_string();
            return Err(self.error(
                stmt,
                format!(
                    "'{kw}' is one shape more than the budget of {} shapes (raise it with \
                     --max-shapes)",
                    self.limits.shapes
                ),
                format!("at most {} shapes", self.limits.shapes),
                "one more shape",
            ));
        }
        let total = self.triangles.saturating_add(triangles);
        if total > self.limits.triangles {
            let kw = self.kw(stmt).to_string();
            return Err(self.error(
                stmt,
                format!(
                    "'{kw}' makes {triangles} triangles, {total} in the scene so far: more than \
                     the budget of {} (lower 'tessellation', or raise the budget with \
                     --max-triangles)",
                    self.limits.triangles
                ),
                format!("at most {} triangles", self.limits.triangles),
                format!("{total} triangles"),
            ));
        }
        self.triangles = total;
        Ok(())
    }

    /// Appends a shape with the current state. `square` asks for Hill's
    /// `parameters 4 x0 y0 x1 y1` texture rectangle.
    fn add_shape(
        &mut self,
        stmt: usize,
        name: String,
        mut mesh: Arc<Mesh>,
        is_plane: bool,
        square: Option<()>,
    ) -> Result<()> {
        let texture = match &self.texture {
            TexSel::None => None,
            TexSel::Source(s) => Some(s.clone()),
            TexSel::HillChecker => Some(TextureSource::Procedural(self.hill_checker())),
        };
        if square.is_some() && texture.is_some() && self.params.len() == 4 {
            let p = &self.params;
            let (x0, y0, x1, y1) = (p[0], p[1], p[2], p[3]);
            if x0 == x1 || y0 == y1 {
                return Err(self.error(
                    stmt,
                    "square: 'parameters 4 x0 y0 x1 y1' has an empty rectangle",
                    "x0 ≠ x1 and y0 ≠ y1",
                    format!("parameters 4 {x0} {y0} {x1} {y1}"),
                ));
            }
            let mut m = (*mesh).clone();
            for (tc, pos) in m.texcoords.iter_mut().zip(&m.positions) {
                let (x, y) = (f64::from(pos.x), f64::from(pos.y));
                *tc = Vec2::new(((x - x0) / (x1 - x0)) as f32, ((y - y0) / (y1 - y0)) as f32);
            }
            mesh = Arc::new(m);
        }
        let t = &self.toks[stmt];
        self.scene.shapes.push(Shape {
            name,
            origin: format!("{}:{}", self.file, t.line),
            mesh,
            world_from_object: self.ct.as_mat4(),
            material: self.material,
            texturing: Texturing {
                texture,
                ..self.texturing.clone()
            },
            ray_trace: self.ray,
            shadow_receiver: std::mem::take(&mut self.receiver_next),
            is_plane,
            parameters: self.params.iter().map(|&x| x as f32).collect(),
        });
        self.object_done(self.scene.shapes.len() - 1, stmt);
        Ok(())
    }

    pub(super) fn finish_meshes(&mut self) {
        let flat = self.scene.settings.shade_model == ShadeModel::Flat;
        let mut done: HashMap<*const PolyMesh, Arc<Mesh>> = HashMap::new();
        for (i, poly) in std::mem::take(&mut self.unfinished) {
            let mesh = done
                .entry(Arc::as_ptr(&poly))
                .or_insert_with(|| Arc::new(poly.to_mesh(flat)))
                .clone();
            self.scene.shapes[i].mesh = mesh;
        }
    }
}
