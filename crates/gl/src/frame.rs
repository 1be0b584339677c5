//! The frame: `glViewport`, `glClearColor`, `glClear`, the shapes the
//! draws make (with the scene-wide state taken from a frame's first draw),
//! the [`Scene`] they form and `glFinish`, which renders it.

use std::sync::Arc;

use glam::{DVec3, Vec3};
use tiler_render::{Picture, Renderer, Threads};
use tiler_scene::{
    Camera, CameraSpec, DrawMode, Material, MaterialPair, Mesh, Projection, ProjectionSpec,
    RayTraceFields, Scene, Settings, Shape,
};

use crate::matrix::{ProjState, IDENTITY_ORTHO};
use crate::{Face, Gl, GlError, PolygonMode, ShadeModel, COLOR_BUFFER_BIT, DEPTH_BUFFER_BIT};

/// The frame-wide state taken from the first draw of a frame.
#[derive(Clone, Debug, PartialEq)]
struct FrameSettings {
    shade_model: tiler_scene::ShadeModel,
    two_sided: bool,
    local_viewer: bool,
    cull_back_faces: bool,
    draw_mode: DrawMode,
    projection: ProjState,
}

/// The window and the frame being drawn.
pub(crate) struct FrameState {
    window: (u32, u32),
    pub(crate) viewport: (i32, i32, u32, u32),
    clear_color: Vec3,
    background: Vec3,
    shapes: Vec<Shape>,
    /// The scene-wide state of the frame's first draw.
    settings: Option<FrameSettings>,
    /// The lights and global ambient of the frame's first lit draw.
    lights: Option<Vec<tiler_scene::Light>>,
    ambient: Option<Vec3>,
}

impl FrameState {
    /// An empty frame of a `width × height` window (each at least 1), the
    /// viewport the whole window.
    pub(crate) fn new(width: u32, height: u32) -> FrameState {
        FrameState {
            window: (width.max(1), height.max(1)),
            viewport: (0, 0, width.max(1), height.max(1)),
            clear_color: Vec3::ZERO,
            background: Vec3::ZERO,
            shapes: Vec::new(),
            settings: None,
            lights: None,
            ambient: None,
        }
    }
}

impl Gl {
    /// The window's size in pixels (`glutGet(GLUT_WINDOW_WIDTH)`,
    /// `glutGet(GLUT_WINDOW_HEIGHT)`).
    pub fn window_size(&self) -> (u32, u32) {
        self.frame.window
    }

    /// `glViewport`. Only the last viewport of a frame is used.
    pub fn viewport(&mut self, x: i32, y: i32, width: i32, height: i32) {
        if self.in_begin() {
            return;
        }
        if width <= 0 || height <= 0 || width > tiler_render::MAX_SIZE as i32 {
            self.record(GlError::InvalidValue);
            return;
        }
        if height > tiler_render::MAX_SIZE as i32 {
            self.record(GlError::InvalidValue);
            return;
        }
        self.frame.viewport = (x, y, width as u32, height as u32);
    }

    /// `glClearColor` (alpha is ignored: pictures are RGB).
    pub fn clear_color(&mut self, r: f32, g: f32, b: f32, _a: f32) {
        if !self.in_begin() {
            self.frame.clear_color = Vec3::new(r, g, b).clamp(Vec3::ZERO, Vec3::ONE);
        }
    }

    /// `glClear`: with `COLOR_BUFFER_BIT`, starts a new frame filled with
    /// the clear color (the depth buffer is cleared with every frame).
    pub fn clear(&mut self, mask: u32) {
        if self.in_begin() {
            return;
        }
        if mask & !(COLOR_BUFFER_BIT | DEPTH_BUFFER_BIT) != 0 {
            self.record(GlError::InvalidValue);
            return;
        }
        if mask & COLOR_BUFFER_BIT != 0 {
            self.frame.background = self.frame.clear_color;
            self.frame.shapes.clear();
            self.frame.settings = None;
            self.frame.lights = None;
            self.frame.ambient = None;
        } else if mask & DEPTH_BUFFER_BIT != 0 && !self.frame.shapes.is_empty() {
            self.warn("glClear(GL_DEPTH_BUFFER_BIT) alone: the frame keeps one depth buffer");
        }
    }

    /// Appends a mesh as a shape with the current state (`per_vertex_color`:
    /// the color of each vertex, for unlit geometry).
    pub(crate) fn add_mesh(&mut self, name: String, mesh: Mesh, colors: &[Vec3]) {
        if mesh.triangles.is_empty() {
            return;
        }
        self.note_frame_state();
        let world_from_object = self.modelview_matrix().as_mat4();
        let texturing = self.texturing();
        let origin = format!("gl call {}", self.calls);
        if self.light.enabled {
            self.frame.shapes.push(Shape {
                name,
                origin,
                mesh: Arc::new(mesh),
                world_from_object,
                material: self.light.material,
                texturing,
                ray_trace: RayTraceFields::default(),
                shadow_receiver: false,
                is_plane: false,
                parameters: Vec::new(),
            });
            return;
        }
        // Unlit: group the triangles by their provoking vertex's color.
        let smooth = self.light.shade_model != ShadeModel::Flat;
        let mut groups: Vec<(Vec3, Vec<[u32; 3]>)> = Vec::new();
        let mut mixed = false;
        for t in &mesh.triangles {
            let c = colors
                .get(t[2] as usize)
                .copied()
                .unwrap_or(self.immediate.color);
            mixed |= t.iter().any(|&k| colors.get(k as usize) != Some(&c));
            match groups.iter_mut().find(|g| g.0 == c) {
                Some(g) => g.1.push(*t),
                None => groups.push((c, vec![*t])),
            }
        }
        if mixed && smooth {
            self.warn(
                "unlit triangles with differing vertex colors take their provoking vertex's color",
            );
        }
        let base = Mesh {
            triangles: Vec::new(),
            ..mesh
        };
        for (c, tris) in groups {
            let m = Material {
                ambient: Vec3::ZERO,
                diffuse: Vec3::ZERO,
                specular: Vec3::ZERO,
                emission: c,
                shininess: 0.0,
            };
            self.frame.shapes.push(Shape {
                name: name.clone(),
                origin: origin.clone(),
                mesh: Arc::new(Mesh {
                    triangles: tris,
                    ..base.clone()
                }),
                world_from_object,
                material: MaterialPair { front: m, back: m },
                texturing: texturing.clone(),
                ray_trace: RayTraceFields::default(),
                shadow_receiver: false,
                is_plane: false,
                parameters: Vec::new(),
            });
        }
    }

    /// A prepared mesh (a GLUT shape) drawn with the current state; `wire`
    /// draws it as `glPolygonMode(GL_LINE)` would.
    pub(crate) fn add_solid(&mut self, name: String, mesh: Mesh, wire: bool) {
        let mode = self.polygon.polygon_mode;
        if wire {
            self.polygon.polygon_mode = PolygonMode::Line;
        }
        let colors = vec![self.immediate.color; mesh.positions.len()];
        self.add_mesh(name, mesh, &colors);
        self.polygon.polygon_mode = mode;
    }

    /// The scene-wide state of the draw being made; the first draw of a
    /// frame sets it, later ones that differ add a warning.
    fn note_frame_state(&mut self) {
        if !self.polygon.depth_test {
            self.warn("the depth test is always on (GL_LESS)");
        }
        let lit = self.light.enabled;
        let settings = FrameSettings {
            shade_model: match self.light.shade_model {
                ShadeModel::Flat => tiler_scene::ShadeModel::Flat,
                ShadeModel::Smooth => tiler_scene::ShadeModel::Gouraud,
                ShadeModel::PhongExt => tiler_scene::ShadeModel::Phong,
            },
            two_sided: self.light.two_side,
            local_viewer: self.light.local_viewer,
            cull_back_faces: self.polygon.cull_face && self.polygon.cull_mode != Face::Front,
            draw_mode: match self.polygon.polygon_mode {
                PolygonMode::Fill => DrawMode::Solid,
                PolygonMode::Line => DrawMode::Wire,
            },
            projection: *self.transform.projection.last().expect("never empty"),
        };
        if self.polygon.cull_face && self.polygon.cull_mode != Face::Back {
            self.warn("only glCullFace(GL_BACK) is drawn");
        }
        if let ProjState::Matrix(_) = settings.projection {
            self.warn("the projection matrix is not a gluPerspective or glOrtho of the identity");
        }
        match &self.frame.settings {
            None => self.frame.settings = Some(settings),
            Some(f) if *f != settings => {
                self.warn(
                    "per-draw state (shade model, light model, culling, polygon mode, \
                     projection) changed within a frame: the first draw's is used",
                );
            }
            _ => {}
        }
        if lit {
            let lights: Vec<tiler_scene::Light> = self
                .light
                .lights
                .iter()
                .filter(|l| l.enabled)
                .map(|l| l.light)
                .collect();
            let ambient = self.light.global_ambient;
            match &self.frame.lights {
                None => {
                    self.frame.lights = Some(lights);
                    self.frame_global_ambient(ambient);
                }
                Some(l) if *l != lights => {
                    self.warn("the lights changed within a frame: the first lit draw's are used");
                }
                _ => {}
            }
        }
    }

    fn frame_global_ambient(&mut self, ambient: Vec3) {
        self.frame.ambient = Some(ambient);
    }

    /// The scene the calls of this frame have built: renderable by
    /// `Renderer` unchanged (its camera statement is the identity view; the
    /// projection's aspect is then the picture's, whereas [`Gl::camera`]
    /// keeps `gluPerspective`'s own).
    pub fn scene(&self) -> Scene {
        let f = self
            .frame
            .settings
            .clone()
            .unwrap_or_else(|| FrameSettings {
                shade_model: tiler_scene::ShadeModel::Gouraud,
                two_sided: self.light.two_side,
                local_viewer: self.light.local_viewer,
                cull_back_faces: false,
                draw_mode: DrawMode::Solid,
                projection: *self.transform.projection.last().expect("never empty"),
            });
        let settings = Settings {
            background: self.frame.background,
            global_ambient: self.frame.ambient.unwrap_or(self.light.global_ambient),
            local_viewer: f.local_viewer,
            two_sided: f.two_sided,
            shade_model: f.shade_model,
            draw_mode: f.draw_mode,
            cull_back_faces: f.cull_back_faces,
            ..Settings::default()
        };
        let projection = match self.frame_projection() {
            Projection::Perspective {
                view_angle,
                near,
                far,
                ..
            } => ProjectionSpec::Perspective {
                view_angle,
                near_far: Some((near, far)),
            },
            Projection::Ortho {
                left,
                right,
                bottom,
                top,
                near,
                far,
            } => ProjectionSpec::Ortho {
                left,
                right,
                bottom,
                top,
                near,
                far,
            },
        };
        Scene {
            name: "gl".into(),
            settings,
            camera: CameraSpec {
                set: Some((DVec3::ZERO, DVec3::NEG_Z, DVec3::Y)),
                moves: Vec::new(),
                projection,
            },
            lights: self.frame.lights.clone().unwrap_or_default(),
            shapes: self.frame.shapes.clone(),
            booleans: Vec::new(),
            files_read: Vec::new(),
        }
    }

    /// The projection of this frame: its first draw's, else the current
    /// one; an unrepresentable matrix falls back to the identity.
    fn frame_projection(&self) -> Projection {
        let p = match &self.frame.settings {
            Some(f) => f.projection,
            None => *self.transform.projection.last().expect("never empty"),
        };
        match p {
            ProjState::Spec(p) => p,
            ProjState::Matrix(_) => IDENTITY_ORTHO,
        }
    }

    /// The camera the frame is drawn through: the identity view (eye at the
    /// origin looking down −z, u = x, v = y, n = z) and the projection.
    pub fn camera(&self) -> Camera {
        let mut cam = Camera::default();
        cam.set(DVec3::ZERO, DVec3::NEG_Z, DVec3::Y);
        cam.projection = self.frame_projection();
        cam
    }

    /// `glFinish`: draws the frame and returns the window's picture (the
    /// viewport's rendering placed in a window of the clear color). The
    /// frame stays until the next `glClear(GL_COLOR_BUFFER_BIT)`.
    pub fn finish(&mut self) -> Picture {
        self.calls += 1;
        if self.immediate.begun.is_some() {
            self.record(GlError::InvalidOperation);
        }
        let (ww, wh) = self.frame.window;
        let (vx, vy, vw, vh) = self.frame.viewport;
        let scene = self.scene();
        let bg = self
            .frame
            .background
            .to_array()
            .map(tiler_render::framebuffer::to_unorm8);
        let camera = self.camera();
        let renderer = match self.renderer.take() {
            Some(mut r) => {
                r.set_scene(scene);
                Ok(r)
            }
            None => Threads::new(self.threads).map(|t| Renderer::new(scene, t)),
        };
        let rendered = renderer.and_then(|r| {
            let picture = r.render(&camera, (vw, vh));
            self.renderer = Some(r);
            picture
        });
        let view = match rendered {
            Ok(p) => p,
            Err(e) => {
                self.warn(format!("could not render: {e}"));
                return Picture {
                    width: ww,
                    height: wh,
                    rgb: bg.repeat((ww * wh) as usize),
                };
            }
        };
        if (vx, vy, vw, vh) == (0, 0, ww, wh) {
            return view;
        }
        let mut rgb = bg.repeat((ww * wh) as usize);
        // GL's viewport y counts from the bottom; picture rows from the top.
        let top = i64::from(wh) - (i64::from(vy) + i64::from(vh));
        for row in 0..i64::from(vh) {
            let wy = top + row;
            if wy < 0 || wy >= i64::from(wh) {
                continue;
            }
            for col in 0..i64::from(vw) {
                let wx = i64::from(vx) + col;
                if wx < 0 || wx >= i64::from(ww) {
                    continue;
                }
                let s = ((row * i64::from(vw) + col) * 3) as usize;
                let d = ((wy * i64::from(ww) + wx) * 3) as usize;
                rgb[d..d + 3].copy_from_slice(&view.rgb[s..s + 3]);
            }
        }
        Picture {
            width: ww,
            height: wh,
            rgb,
        }
    }

    /// `glutSwapBuffers`: the same as [`Gl::finish`].
    pub fn swap_buffers(&mut self) -> Picture {
        self.finish()
    }
}
