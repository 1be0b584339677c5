//! Immediate mode: the current normal, texture coordinate and color, and
//! `glBegin`/`glVertex`/`glEnd`, which assemble the vertices into a mesh
//! ([`crate::assemble`]; lines as thin quads facing the eye) and hand it
//! to the frame.

use glam::{DMat4, DVec3, Vec2, Vec3, Vec4};
use tiler_scene::Mesh;

use crate::{assemble, Gl, GlError, Primitive};

/// A vertex as `glVertex` records it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Vertex {
    pub(crate) position: Vec4,
    pub(crate) normal: Vec3,
    pub(crate) texcoord: Vec2,
    pub(crate) color: Vec3,
}

/// The current vertex attributes (Mesa's `ctx->Current`) and the
/// primitive being specified between `glBegin` and `glEnd`.
pub(crate) struct Immediate {
    normal: Vec3,
    texcoord: Vec4,
    pub(crate) color: Vec3,
    pub(crate) begun: Option<(Primitive, Vec<Vertex>)>,
}

impl Immediate {
    /// GL's initial state: normal +z, texture coordinate (0, 0, 0, 1), white.
    pub(crate) fn new() -> Immediate {
        Immediate {
            normal: Vec3::Z,
            texcoord: Vec4::new(0.0, 0.0, 0.0, 1.0),
            color: Vec3::ONE,
            begun: None,
        }
    }
}

impl Gl {
    /// `glColor3f`: the color of unlit geometry, and under
    /// `GL_COLOR_MATERIAL` the material's components `glColorMaterial` names.
    pub fn color3f(&mut self, r: f32, g: f32, b: f32) {
        let color = Vec3::new(r, g, b);
        if self.light.color_material {
            if let Some((_, vertices)) = &self.immediate.begun {
                if !vertices.is_empty() && color != self.immediate.color {
                    self.light.color_material_varies = true;
                }
            }
            self.light.apply_color_material(color);
        }
        self.immediate.color = color;
    }

    /// `glNormal3f`: the current normal.
    pub fn normal3f(&mut self, x: f32, y: f32, z: f32) {
        self.immediate.normal = Vec3::new(x, y, z);
    }

    /// `glTexCoord2f`: the current texture coordinate (r = 0, q = 1).
    pub fn tex_coord2f(&mut self, s: f32, t: f32) {
        self.immediate.texcoord = Vec4::new(s, t, 0.0, 1.0);
    }

    /// `glBegin`.
    pub fn begin(&mut self, prim: Primitive) {
        if self.in_begin() {
            return;
        }
        self.immediate.begun = Some((prim, Vec::new()));
    }

    /// `glVertex3f`: a vertex with the current normal, texture coordinate
    /// (through the texture matrix) and color. Outside `glBegin`/`glEnd` it
    /// does nothing (GL leaves that undefined).
    pub fn vertex3f(&mut self, x: f32, y: f32, z: f32) {
        self.vertex4f(x, y, z, 1.0);
    }

    /// `glVertex2f`: z = 0.
    pub fn vertex2f(&mut self, x: f32, y: f32) {
        self.vertex4f(x, y, 0.0, 1.0);
    }

    /// `glVertex4f`.
    pub fn vertex4f(&mut self, x: f32, y: f32, z: f32, w: f32) {
        let tm = *self.transform.texture_matrix.last().expect("never empty");
        let tc = if tm == DMat4::IDENTITY {
            Vec2::new(self.immediate.texcoord.x, self.immediate.texcoord.y)
        } else {
            let t = tm * self.immediate.texcoord.as_dvec4();
            let q = if t.w != 0.0 { t.w } else { 1.0 };
            Vec2::new((t.x / q) as f32, (t.y / q) as f32)
        };
        let v = Vertex {
            position: Vec4::new(x, y, z, w),
            normal: self.immediate.normal,
            texcoord: tc,
            color: self.immediate.color,
        };
        if let Some((_, verts)) = &mut self.immediate.begun {
            verts.push(v);
        }
    }

    /// `glEnd`: the vertices become a shape of the frame.
    pub fn end(&mut self) {
        self.calls += 1;
        let Some((prim, verts)) = self.immediate.begun.take() else {
            self.record(GlError::InvalidOperation);
            return;
        };
        if std::mem::take(&mut self.light.color_material_varies) {
            self.warn(
                "glColor changed between the vertices of a primitive under GL_COLOR_MATERIAL: \
                 the primitive takes the material at its glEnd",
            );
        }
        let name = format!("glBegin({})", prim.gl_name());
        match prim {
            Primitive::Points => {
                self.warn("GL_POINTS are not drawn (the renderer has no points)");
            }
            Primitive::Lines | Primitive::LineStrip | Primitive::LineLoop => {
                let segs = assemble::segments(prim, verts.len());
                let (mesh, colors) = self.line_quads(&verts, &segs);
                self.add_mesh(name, mesh, &colors);
            }
            _ => {
                let tris = assemble::triangles(prim, verts.len());
                let mut mesh = Mesh::default();
                for v in &verts {
                    mesh.positions.push(v.position);
                    mesh.normals.push(v.normal);
                    mesh.texcoords.push(v.texcoord);
                }
                mesh.triangles = tris;
                self.add_mesh(name, mesh, &verts_colors(&verts));
            }
        }
    }

    /// Lines as quads a pixel wide at their ends, facing the eye: built in
    /// eye space from the modelview and projection in effect, then carried
    /// back to object space so the shape takes the modelview like any other.
    fn line_quads(&mut self, verts: &[Vertex], segs: &[[u32; 2]]) -> (Mesh, Vec<Vec3>) {
        self.warn("lines are drawn as thin quads facing the eye");
        let mv = self.modelview_matrix();
        let object_from_eye = mv.inverse();
        let proj = self
            .transform
            .projection
            .last()
            .expect("never empty")
            .matrix();
        let (_, _, _, vh) = self.frame.viewport;
        let mut mesh = Mesh::default();
        let mut colors = Vec::new();
        if !object_from_eye.is_finite() {
            return (mesh, colors);
        }
        // Half a pixel, in eye units at eye depth z: (clip w / proj[1][1]) / height.
        let half_width = |pe: DVec3| -> f64 {
            let clip = proj * pe.extend(1.0);
            let sy = proj.y_axis.y.abs().max(1e-12);
            clip.w.abs() / sy / f64::from(vh)
        };
        for &[a, b] in segs {
            let (va, vb) = (verts[a as usize], verts[b as usize]);
            let pa = mv * va.position.as_dvec4();
            let pb = mv * vb.position.as_dvec4();
            if pa.w == 0.0 || pb.w == 0.0 {
                continue;
            }
            let (ea, eb) = (pa.truncate() / pa.w, pb.truncate() / pb.w);
            let dir = eb - ea;
            // Perpendicular to the line and to the view ray at its middle.
            let view = (ea + eb) / 2.0;
            let side = dir.cross(if view.length() > 0.0 { view } else { DVec3::Z });
            if side.length() == 0.0 {
                continue;
            }
            let side = side.normalize();
            let wa = side * half_width(ea);
            let wb = side * half_width(eb);
            let base = mesh.positions.len() as u32;
            for (p, v) in [(ea - wa, va), (ea + wa, va), (eb + wb, vb), (eb - wb, vb)] {
                let o = object_from_eye * p.extend(1.0);
                mesh.positions.push(o.as_vec4());
                mesh.normals.push(v.normal);
                mesh.texcoords.push(v.texcoord);
                colors.push(v.color);
            }
            // Both windings, so that culling keeps one (the other fails
            // GL_LESS); the segment's second vertex (GL's provoking) last.
            let b = base;
            mesh.triangles.extend([
                [b, b + 1, b + 2],
                [b, b + 2, b + 3],
                [b + 1, b, b + 2],
                [b + 2, b, b + 3],
            ]);
        }
        (mesh, colors)
    }
}

fn verts_colors(verts: &[Vertex]) -> Vec<Vec3> {
    verts.iter().map(|v| v.color).collect()
}
