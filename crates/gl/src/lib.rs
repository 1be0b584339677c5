//! The unit's OpenGL 1.x, GLU and GLUT calls in Rust: an immediate-mode
//! state machine ([`Gl`]) that turns the calls of one frame into a
//! [`tiler_scene::Scene`] and draws it with the same
//! [`tiler_render::Renderer`] as `tiler render` — there is no second
//! pipeline. A frame is `clear` … draws … `finish` (or `swap_buffers`),
//! which returns the [`Picture`].
//!
//! # How GL state becomes a scene
//! - **Space.** Everything is carried to eye coordinates at the call, as GL
//!   does: each `glBegin`/`glEnd` (or GLUT shape) becomes a [`Shape`] whose
//!   `world_from_object` is the modelview matrix in effect (the view is
//!   already in it), and the scene's camera is the identity view (eye at
//!   the origin looking down −z) with the projection matrix's perspective
//!   or ortho. `glLightfv(GL_POSITION)` multiplies the position by the
//!   modelview at the call and stores the result in a light with
//!   `moves_with_camera = true` (eye coordinates); `GL_SPOT_DIRECTION` is
//!   multiplied by the modelview's upper 3×3. Matrices are kept in f64 (the
//!   SDL reader's precision) and rounded to f32 once, when a shape is made.
//! - **Vertices.** `glVertex` takes the current normal and texture
//!   coordinate (the latter through the texture matrix); triangles are
//!   assembled with GL's provoking vertex last ([`assemble`]).
//! - **Lighting disabled** draws with the current color (`glColor3f`): such
//!   geometry gets an emissive-only material (emission = the color of each
//!   triangle's provoking vertex, ambient = diffuse = specular = black), so
//!   no light and no global ambient changes it. Under `GL_SMOOTH` GL would
//!   interpolate differing vertex colors; here each triangle takes its
//!   provoking vertex's color (a warning says so).
//! - **Scene-wide settings.** The renderer's shade model, two-sided and
//!   local-viewer lighting, global ambient, face culling, polygon mode and
//!   lights are scene-wide; GL's are per draw. A frame takes them from its
//!   first draw (the lights from its first lit draw); a later draw with
//!   different state is drawn with the first's and adds a [`Gl::warnings`]
//!   line. Lights enabled and set once per frame, as the unit's programs
//!   do, are exact.
//!
//! # Deviations (each reported by [`Gl::warnings`] when it matters)
//! Points are not drawn; lines are drawn as thin quads facing the eye (a
//! pixel wide at their ends), lit with the current normal. The depth test
//! is always on (`GL_LESS`); disabling it is recorded but has no effect.
//! Only the last viewport of a frame is used. A projection matrix that is
//! neither a `gluPerspective` nor a `glOrtho` applied to the identity (e.g.
//! a `glTranslate` in `GL_PROJECTION` mode) cannot be drawn: the last
//! representable one is used. GLUT's wire shapes draw every triangle edge
//! (the renderer's wire mode) rather than GLUT's patch or face outlines.
//! Normals are always renormalized (`GL_NORMALIZE`). `glFrustum` with
//! l = −r and b = −t is `gluPerspective` (fovy = 2·atan(t/n), aspect = r/t);
//! an off-center frustum cannot be drawn (as any other projection that is
//! not a perspective or an ortho). Under `GL_COLOR_MATERIAL` a primitive
//! takes the material current at its `glEnd`, so colors that change from
//! vertex to vertex give the last one (a warning says so).
//!
//! Texture objects (`glGenTextures`, `glBindTexture`, `glDeleteTextures`,
//! GL 1.1) each keep their picture, mipmaps, filters and wrap modes; the
//! texture environment (`glTexEnv`) belongs to the unit, not to an object,
//! as in GL. Name 0 is the default texture, bound at the start.
//!
//! GL errors never panic: they are recorded, and [`Gl::get_error`] returns
//! the first one since it was last called, as `glGetError` does; the call
//! that caused it has no effect.

pub mod assemble;
pub mod enums;
#[cfg(feature = "window")]
pub mod glut;
mod glut_shapes;

pub use enums::*;

use std::sync::Arc;

use glam::{DMat4, DVec3, DVec4, Mat4, Vec2, Vec3, Vec4};
use tiler_render::{Picture, RenderOptions, Renderer};
use tiler_scene::{
    Camera, CameraSpec, DrawMode, Image, Material, MaterialPair, Mesh, Projection, ProjectionSpec,
    RayTraceFields, Scene, Settings, Shape, TextureFilter, TextureMode, TextureSource, TextureWrap,
    Texturing,
};

/// `GL_MAX_MODELVIEW_STACK_DEPTH` (GL's minimum, 32) and the projection
/// and texture stacks' (GL's minimum, 2).
const MODELVIEW_DEPTH: usize = 32;
const PROJECTION_DEPTH: usize = 2;

/// Most texture names one `glGenTextures` gives (a bound on the memory a
/// call can ask for; GL itself has none).
const MAX_TEXTURE_NAMES: usize = 1 << 16;

/// The projection matrix, remembered as the `Projection` it is when it is
/// one (the renderer takes a `Projection`, not a matrix).
#[derive(Clone, Copy, Debug, PartialEq)]
enum ProjState {
    /// A representable projection (the identity is `glOrtho(-1,1,-1,1,1,-1)`).
    Spec(Projection),
    /// Anything else; the renderer cannot draw through it.
    Matrix(DMat4),
}

/// The identity projection, as the `glOrtho` that equals it.
const IDENTITY_ORTHO: Projection = Projection::Ortho {
    left: -1.0,
    right: 1.0,
    bottom: -1.0,
    top: 1.0,
    near: 1.0,
    far: -1.0,
};

fn projection_matrix(p: &Projection) -> DMat4 {
    Camera {
        projection: *p,
        ..Camera::default()
    }
    .clip_from_eye()
}

impl ProjState {
    fn matrix(&self) -> DMat4 {
        match self {
            ProjState::Spec(p) => projection_matrix(p),
            ProjState::Matrix(m) => *m,
        }
    }

    /// This state post-multiplied by `m`, or by the projection `p` when
    /// the result is still representable.
    fn mul(&self, m: DMat4, p: Option<Projection>) -> ProjState {
        match (self, p) {
            (ProjState::Spec(s), Some(p)) if *s == IDENTITY_ORTHO => ProjState::Spec(p),
            _ if m == DMat4::IDENTITY => *self,
            _ => ProjState::Matrix(self.matrix() * m),
        }
    }
}

/// One GL light's state, position and spot direction already in eye space.
#[derive(Clone, Copy, Debug, PartialEq)]
struct LightState {
    enabled: bool,
    light: tiler_scene::Light,
}

impl LightState {
    fn default_for(i: u32) -> LightState {
        let white = if i == 0 { Vec3::ONE } else { Vec3::ZERO };
        LightState {
            enabled: false,
            light: tiler_scene::Light {
                position: Vec4::new(0.0, 0.0, 1.0, 0.0),
                ambient: Vec3::ZERO,
                diffuse: white,
                specular: white,
                spot_direction: Vec3::new(0.0, 0.0, -1.0),
                spot_cutoff: 180.0,
                spot_exponent: 0.0,
                attenuation: [1.0, 0.0, 0.0],
                moves_with_camera: true,
            },
        }
    }
}

/// OpenGL's default material: ambient 0.2, diffuse 0.8, specular and
/// emission black, shininess 0.
fn gl_default_material() -> Material {
    Material {
        ambient: Vec3::splat(0.2),
        diffuse: Vec3::splat(0.8),
        specular: Vec3::ZERO,
        emission: Vec3::ZERO,
        shininess: 0.0,
    }
}

/// A vertex as `glVertex` records it.
#[derive(Clone, Copy, Debug)]
struct Vertex {
    position: Vec4,
    normal: Vec3,
    texcoord: Vec2,
    color: Vec3,
}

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

/// The bound texture object's state (and `env`, the texture unit's).
#[derive(Clone, Debug)]
struct TextureState {
    image: Option<Arc<Image>>,
    /// Levels above 0 were given (`gluBuild2DMipmaps`).
    mipmapped: bool,
    min_filter: TexValue,
    mag_filter: TexValue,
    wrap_s: TexValue,
    wrap_t: TexValue,
    env: TexEnvMode,
}

impl TextureState {
    /// A new texture object's state: no picture, GL's initial filters
    /// and wrap modes; `env` is the unit's, carried along.
    fn default_object(env: TexEnvMode) -> TextureState {
        TextureState {
            image: None,
            mipmapped: false,
            min_filter: TexValue::NearestMipmapLinear,
            mag_filter: TexValue::Linear,
            wrap_s: TexValue::Repeat,
            wrap_t: TexValue::Repeat,
            env,
        }
    }
}

/// The GL context of one window: the state machine and the frame being drawn.
pub struct Gl {
    window: (u32, u32),
    threads: usize,
    viewport: (i32, i32, u32, u32),
    matrix_mode: MatrixMode,
    modelview: Vec<DMat4>,
    projection: Vec<ProjState>,
    texture_matrix: Vec<DMat4>,
    normal: Vec3,
    texcoord: Vec4,
    color: Vec3,
    lights: Vec<LightState>,
    global_ambient: Vec3,
    local_viewer: bool,
    two_side: bool,
    material: MaterialPair,
    shade_model: ShadeModel,
    lighting: bool,
    depth_test: bool,
    cull_face: bool,
    cull_mode: Face,
    polygon_mode: PolygonMode,
    texture_2d: bool,
    texture: TextureState,
    /// The texture objects not bound now, by name (the bound one is
    /// `texture`); names generated and not yet bound map to `None`.
    texture_objects: std::collections::BTreeMap<u32, Option<TextureState>>,
    bound_texture: u32,
    color_material: bool,
    color_material_face: Face,
    color_material_mode: MaterialParam,
    color_material_varies: bool,
    clear_color: Vec3,
    begun: Option<(Primitive, Vec<Vertex>)>,
    error: Option<GlError>,
    warnings: Vec<String>,
    // the frame
    background: Vec3,
    shapes: Vec<Shape>,
    frame: Option<FrameSettings>,
    frame_lights: Option<Vec<tiler_scene::Light>>,
    frame_ambient: Option<Vec3>,
    calls: u64,
}

impl Gl {
    /// A context for a window of `width × height` pixels
    /// (`glutInitWindowSize`), with GL's initial state; the viewport is
    /// the whole window. A zero size records `GL_INVALID_VALUE` and is
    /// taken as 1.
    pub fn new(width: u32, height: u32) -> Gl {
        let mut gl = Gl {
            window: (width.max(1), height.max(1)),
            threads: 1,
            viewport: (0, 0, width.max(1), height.max(1)),
            matrix_mode: MatrixMode::Modelview,
            modelview: vec![DMat4::IDENTITY],
            projection: vec![ProjState::Spec(IDENTITY_ORTHO)],
            texture_matrix: vec![DMat4::IDENTITY],
            normal: Vec3::Z,
            texcoord: Vec4::new(0.0, 0.0, 0.0, 1.0),
            color: Vec3::ONE,
            lights: (0..MAX_LIGHTS).map(LightState::default_for).collect(),
            global_ambient: Vec3::splat(0.2),
            local_viewer: false,
            two_side: false,
            material: MaterialPair {
                front: gl_default_material(),
                back: gl_default_material(),
            },
            shade_model: ShadeModel::Smooth,
            lighting: false,
            depth_test: false,
            cull_face: false,
            cull_mode: Face::Back,
            polygon_mode: PolygonMode::Fill,
            texture_2d: false,
            texture: TextureState::default_object(TexEnvMode::Modulate),
            texture_objects: std::collections::BTreeMap::new(),
            bound_texture: 0,
            color_material: false,
            color_material_face: Face::FrontAndBack,
            color_material_mode: MaterialParam::AmbientAndDiffuse,
            color_material_varies: false,
            clear_color: Vec3::ZERO,
            begun: None,
            error: None,
            warnings: Vec::new(),
            background: Vec3::ZERO,
            shapes: Vec::new(),
            frame: None,
            frame_lights: None,
            frame_ambient: None,
            calls: 0,
        };
        if width == 0 || height == 0 {
            gl.record(GlError::InvalidValue);
        }
        gl
    }

    /// The renderer's worker threads (pictures are the same for any count).
    pub fn set_threads(&mut self, threads: usize) {
        self.threads = threads.max(1);
    }

    // ------------------------------------------------------------ errors

    fn record(&mut self, e: GlError) {
        if self.error.is_none() {
            self.error = Some(e);
        }
    }

    fn warn(&mut self, message: impl Into<String>) {
        let m = message.into();
        if !self.warnings.contains(&m) {
            self.warnings.push(m);
        }
    }

    /// `glGetError`: the first error recorded since the last call, cleared.
    pub fn get_error(&mut self) -> Option<GlError> {
        self.error.take()
    }

    /// What the calls asked for that the renderer draws differently (once each).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// Records `GL_INVALID_OPERATION` and returns true inside `glBegin`/`glEnd`.
    fn in_begin(&mut self) -> bool {
        self.calls += 1;
        if self.begun.is_some() {
            self.record(GlError::InvalidOperation);
            true
        } else {
            false
        }
    }

    // ---------------------------------------------------------- matrices

    /// `glMatrixMode`.
    pub fn matrix_mode(&mut self, mode: MatrixMode) {
        if !self.in_begin() {
            self.matrix_mode = mode;
        }
    }

    /// The current matrix mode's stack depth limit.
    fn depth_limit(&self) -> usize {
        match self.matrix_mode {
            MatrixMode::Modelview => MODELVIEW_DEPTH,
            _ => PROJECTION_DEPTH,
        }
    }

    fn stack_len(&self) -> usize {
        match self.matrix_mode {
            MatrixMode::Modelview => self.modelview.len(),
            MatrixMode::Projection => self.projection.len(),
            MatrixMode::Texture => self.texture_matrix.len(),
        }
    }

    /// Post-multiplies the current matrix by `m` (`p`: the projection `m` is).
    fn mult(&mut self, m: DMat4, p: Option<Projection>) {
        if self.in_begin() {
            return;
        }
        match self.matrix_mode {
            MatrixMode::Modelview => {
                let top = self.modelview.last_mut().expect("stack never empty");
                *top *= m;
            }
            MatrixMode::Projection => {
                let top = self.projection.last_mut().expect("stack never empty");
                *top = top.mul(m, p);
            }
            MatrixMode::Texture => {
                let top = self.texture_matrix.last_mut().expect("stack never empty");
                *top *= m;
            }
        }
    }

    /// `glLoadIdentity`.
    pub fn load_identity(&mut self) {
        self.load(DMat4::IDENTITY);
    }

    fn load(&mut self, m: DMat4) {
        if self.in_begin() {
            return;
        }
        match self.matrix_mode {
            MatrixMode::Modelview => *self.modelview.last_mut().expect("never empty") = m,
            MatrixMode::Projection => {
                *self.projection.last_mut().expect("never empty") = if m == DMat4::IDENTITY {
                    ProjState::Spec(IDENTITY_ORTHO)
                } else {
                    ProjState::Matrix(m)
                }
            }
            MatrixMode::Texture => *self.texture_matrix.last_mut().expect("never empty") = m,
        }
    }

    /// `glLoadMatrixf`: 16 numbers in column-major order, as GL takes them
    /// (the unit's `setModelViewMatrix` fills `m[12..15]` with the translation).
    pub fn load_matrix(&mut self, m: &[f32; 16]) {
        self.load(Mat4::from_cols_array(m).as_dmat4());
    }

    /// `glLoadMatrixd`.
    pub fn load_matrix_d(&mut self, m: &[f64; 16]) {
        self.load(DMat4::from_cols_array(m));
    }

    /// `glMultMatrixf`: column-major.
    pub fn mult_matrix(&mut self, m: &[f32; 16]) {
        self.mult(Mat4::from_cols_array(m).as_dmat4(), None);
    }

    /// `glPushMatrix`.
    pub fn push_matrix(&mut self) {
        if self.in_begin() {
            return;
        }
        if self.stack_len() >= self.depth_limit() {
            self.record(GlError::StackOverflow);
            return;
        }
        match self.matrix_mode {
            MatrixMode::Modelview => self.modelview.push(*self.modelview.last().expect("")),
            MatrixMode::Projection => self.projection.push(*self.projection.last().expect("")),
            MatrixMode::Texture => self
                .texture_matrix
                .push(*self.texture_matrix.last().expect("")),
        }
    }

    /// `glPopMatrix`.
    pub fn pop_matrix(&mut self) {
        if self.in_begin() {
            return;
        }
        if self.stack_len() <= 1 {
            self.record(GlError::StackUnderflow);
            return;
        }
        match self.matrix_mode {
            MatrixMode::Modelview => drop(self.modelview.pop()),
            MatrixMode::Projection => drop(self.projection.pop()),
            MatrixMode::Texture => drop(self.texture_matrix.pop()),
        }
    }

    /// `glTranslated`.
    pub fn translate(&mut self, x: f64, y: f64, z: f64) {
        self.mult(DMat4::from_translation(DVec3::new(x, y, z)), None);
    }

    /// `glRotated`: `angle` degrees counter-clockwise about (x, y, z)
    /// (normalized; the zero vector leaves the matrix unchanged).
    pub fn rotate(&mut self, angle: f64, x: f64, y: f64, z: f64) {
        let axis = DVec3::new(x, y, z);
        if axis.length_squared() == 0.0 || !axis.is_finite() {
            self.mult(DMat4::IDENTITY, None);
            return;
        }
        // The SDL reader's formula, so both paths round alike.
        self.mult(
            DMat4::from_axis_angle(axis.normalize(), angle.to_radians()),
            None,
        );
    }

    /// `glScaled`.
    pub fn scale(&mut self, x: f64, y: f64, z: f64) {
        self.mult(DMat4::from_scale(DVec3::new(x, y, z)), None);
    }

    /// `gluLookAt`: post-multiplies by the view matrix of the unit's
    /// `Camera::set(eye, look, up)` (n = eye − look, u = up × n, v = n × u),
    /// the same numbers `tiler render` uses for a `camera` statement.
    #[allow(clippy::too_many_arguments)]
    pub fn look_at(
        &mut self,
        ex: f64,
        ey: f64,
        ez: f64,
        lx: f64,
        ly: f64,
        lz: f64,
        ux: f64,
        uy: f64,
        uz: f64,
    ) {
        let mut cam = Camera::default();
        cam.set(
            DVec3::new(ex, ey, ez),
            DVec3::new(lx, ly, lz),
            DVec3::new(ux, uy, uz),
        );
        self.mult(cam.eye_from_world(), None);
    }

    /// Loads the unit's `Camera` into the modelview matrix, as its
    /// `setModelViewMatrix` does with `glLoadMatrixf` (kept in f64 here).
    pub fn load_camera(&mut self, cam: &Camera) {
        let mode = self.matrix_mode;
        self.matrix_mode = MatrixMode::Modelview;
        self.load(cam.eye_from_world());
        self.matrix_mode = mode;
    }

    /// `gluPerspective(fovy, aspect, near, far)`: fovy in degrees.
    pub fn perspective(&mut self, fovy: f64, aspect: f64, near: f64, far: f64) {
        let ok = fovy > 0.0 && fovy < 180.0 && aspect > 0.0 && near > 0.0 && far > near;
        if !ok || ![fovy, aspect, near, far].iter().all(|x| x.is_finite()) {
            self.calls += 1;
            self.record(GlError::InvalidValue);
            return;
        }
        let p = Projection::Perspective {
            view_angle: fovy,
            aspect,
            near,
            far,
        };
        self.mult(projection_matrix(&p), Some(p));
    }

    /// `glFrustum(left, right, bottom, top, near, far)`. A centered one
    /// (left = −right, bottom = −top) is the `gluPerspective` of the same
    /// matrix; an off-center one is kept as a matrix the renderer cannot
    /// draw through (a warning at the draw).
    pub fn frustum(&mut self, left: f64, right: f64, bottom: f64, top: f64, near: f64, far: f64) {
        let finite = [left, right, bottom, top, near, far]
            .iter()
            .all(|x| x.is_finite());
        if !finite || near <= 0.0 || far <= 0.0 || left == right || bottom == top || near == far {
            self.calls += 1;
            self.record(GlError::InvalidValue);
            return;
        }
        if left == -right && bottom == -top && right > 0.0 && top > 0.0 && far > near {
            let p = Projection::Perspective {
                view_angle: 2.0 * (top / near).atan().to_degrees(),
                aspect: right / top,
                near,
                far,
            };
            self.mult(projection_matrix(&p), Some(p));
            return;
        }
        let (w, h, d) = (right - left, top - bottom, far - near);
        let m = DMat4::from_cols(
            DVec4::new(2.0 * near / w, 0.0, 0.0, 0.0),
            DVec4::new(0.0, 2.0 * near / h, 0.0, 0.0),
            DVec4::new(
                (right + left) / w,
                (top + bottom) / h,
                -(far + near) / d,
                -1.0,
            ),
            DVec4::new(0.0, 0.0, -2.0 * far * near / d, 0.0),
        );
        self.mult(m, None);
    }

    /// `glOrtho`.
    pub fn ortho(&mut self, left: f64, right: f64, bottom: f64, top: f64, near: f64, far: f64) {
        if left == right || bottom == top || near == far {
            self.calls += 1;
            self.record(GlError::InvalidValue);
            return;
        }
        let p = Projection::Ortho {
            left,
            right,
            bottom,
            top,
            near,
            far,
        };
        self.mult(projection_matrix(&p), Some(p));
    }

    /// The modelview matrix (f64, as kept).
    pub fn modelview_matrix(&self) -> DMat4 {
        *self.modelview.last().expect("never empty")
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
        self.viewport = (x, y, width as u32, height as u32);
    }

    // ----------------------------------------------------------- state

    /// `glEnable`.
    pub fn enable(&mut self, cap: Cap) {
        self.set_cap(cap, true);
    }

    /// `glDisable`.
    pub fn disable(&mut self, cap: Cap) {
        self.set_cap(cap, false);
    }

    fn set_cap(&mut self, cap: Cap, on: bool) {
        if self.in_begin() {
            return;
        }
        match cap {
            Cap::Lighting => self.lighting = on,
            Cap::Light(Light(i)) => match self.lights.get_mut(i as usize) {
                Some(l) => l.enabled = on,
                None => self.record(GlError::InvalidEnum),
            },
            Cap::DepthTest => self.depth_test = on,
            Cap::CullFace => self.cull_face = on,
            Cap::Texture2D => self.texture_2d = on,
            Cap::Normalize => {}
            Cap::ColorMaterial => {
                self.color_material = on;
                if on {
                    self.apply_color_material();
                }
            }
        }
    }

    /// `glIsEnabled`.
    pub fn is_enabled(&self, cap: Cap) -> bool {
        match cap {
            Cap::Lighting => self.lighting,
            Cap::Light(Light(i)) => self.lights.get(i as usize).is_some_and(|l| l.enabled),
            Cap::DepthTest => self.depth_test,
            Cap::CullFace => self.cull_face,
            Cap::Texture2D => self.texture_2d,
            Cap::Normalize => true,
            Cap::ColorMaterial => self.color_material,
        }
    }

    /// `glColorMaterial(face, mode)`: which material components follow
    /// `glColor` while `GL_COLOR_MATERIAL` is enabled (`GL_AMBIENT`,
    /// `GL_DIFFUSE`, `GL_SPECULAR`, `GL_EMISSION` or
    /// `GL_AMBIENT_AND_DIFFUSE`, the initial one, of `GL_FRONT_AND_BACK`).
    pub fn color_material(&mut self, face: Face, mode: MaterialParam) {
        if self.in_begin() {
            return;
        }
        if mode == MaterialParam::Shininess {
            self.record(GlError::InvalidEnum);
            return;
        }
        self.color_material_face = face;
        self.color_material_mode = mode;
        if self.color_material {
            self.apply_color_material();
        }
    }

    /// Under `GL_COLOR_MATERIAL`, the current color into the material.
    fn apply_color_material(&mut self) {
        let c = self.color;
        let mode = self.color_material_mode;
        let set = |m: &mut Material| match mode {
            MaterialParam::Ambient => m.ambient = c,
            MaterialParam::Diffuse => m.diffuse = c,
            MaterialParam::Specular => m.specular = c,
            MaterialParam::Emission => m.emission = c,
            MaterialParam::AmbientAndDiffuse => {
                m.ambient = c;
                m.diffuse = c;
            }
            MaterialParam::Shininess => {}
        };
        match self.color_material_face {
            Face::Front => set(&mut self.material.front),
            Face::Back => set(&mut self.material.back),
            Face::FrontAndBack => {
                set(&mut self.material.front);
                set(&mut self.material.back);
            }
        }
    }

    /// `glCullFace`.
    pub fn cull_face(&mut self, face: Face) {
        if !self.in_begin() {
            self.cull_mode = face;
        }
    }

    /// `glPolygonMode(GL_FRONT_AND_BACK, mode)`.
    pub fn polygon_mode(&mut self, mode: PolygonMode) {
        if !self.in_begin() {
            self.polygon_mode = mode;
        }
    }

    /// `glShadeModel`.
    pub fn shade_model(&mut self, model: ShadeModel) {
        if !self.in_begin() {
            self.shade_model = model;
        }
    }

    /// `glClearColor` (alpha is ignored: pictures are RGB).
    pub fn clear_color(&mut self, r: f32, g: f32, b: f32, _a: f32) {
        if !self.in_begin() {
            self.clear_color = Vec3::new(r, g, b).clamp(Vec3::ZERO, Vec3::ONE);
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
            self.background = self.clear_color;
            self.shapes.clear();
            self.frame = None;
            self.frame_lights = None;
            self.frame_ambient = None;
        } else if mask & DEPTH_BUFFER_BIT != 0 && !self.shapes.is_empty() {
            self.warn("glClear(GL_DEPTH_BUFFER_BIT) alone: the frame keeps one depth buffer");
        }
    }

    /// `glColor3f`: the color of unlit geometry, and under
    /// `GL_COLOR_MATERIAL` the material's components `glColorMaterial` names.
    pub fn color3f(&mut self, r: f32, g: f32, b: f32) {
        let color = Vec3::new(r, g, b);
        if self.color_material {
            if let Some((_, vertices)) = &self.begun {
                if !vertices.is_empty() && color != self.color {
                    self.color_material_varies = true;
                }
            }
        }
        self.color = color;
        if self.color_material {
            self.apply_color_material();
        }
    }

    /// `glNormal3f`: the current normal.
    pub fn normal3f(&mut self, x: f32, y: f32, z: f32) {
        self.normal = Vec3::new(x, y, z);
    }

    /// `glTexCoord2f`: the current texture coordinate (r = 0, q = 1).
    pub fn tex_coord2f(&mut self, s: f32, t: f32) {
        self.texcoord = Vec4::new(s, t, 0.0, 1.0);
    }

    // ---------------------------------------------------------- lights

    /// `glLightfv`. Colors take 4 numbers (alpha ignored), the position 4,
    /// the spot direction 3, the scalars 1.
    pub fn light_fv(&mut self, light: Light, pname: LightParam, params: &[f32]) {
        if self.in_begin() {
            return;
        }
        let need = match pname {
            LightParam::Ambient
            | LightParam::Diffuse
            | LightParam::Specular
            | LightParam::Position => 4,
            LightParam::SpotDirection => 3,
            _ => 1,
        };
        let Some(i) = (light.0 < MAX_LIGHTS).then_some(light.0 as usize) else {
            self.record(GlError::InvalidEnum);
            return;
        };
        if params.len() < need || !params[..need].iter().all(|x| x.is_finite()) {
            self.record(GlError::InvalidValue);
            return;
        }
        let p = params;
        let mv = self.modelview_matrix();
        let color = Vec3::new(p[0], p[1.min(need - 1)], p[2.min(need - 1)]);
        let value = p[0];
        let bad = match pname {
            LightParam::SpotExponent => !(0.0..=128.0).contains(&value),
            LightParam::SpotCutoff => !((0.0..=90.0).contains(&value) || value == 180.0),
            LightParam::ConstantAttenuation
            | LightParam::LinearAttenuation
            | LightParam::QuadraticAttenuation => value < 0.0,
            _ => false,
        };
        if bad {
            self.record(GlError::InvalidValue);
            return;
        }
        let l = &mut self.lights[i].light;
        match pname {
            LightParam::Ambient => l.ambient = color,
            LightParam::Diffuse => l.diffuse = color,
            LightParam::Specular => l.specular = color,
            LightParam::Position => {
                let pos = DVec4::new(p[0].into(), p[1].into(), p[2].into(), p[3].into());
                // As the renderer carries world lights to eye space (f64).
                l.position = (mv * pos).as_vec4();
            }
            LightParam::SpotDirection => {
                let d = Vec3::new(p[0], p[1], p[2]).as_dvec3();
                l.spot_direction = mv.transform_vector3(d).as_vec3();
            }
            LightParam::SpotExponent => l.spot_exponent = value,
            LightParam::SpotCutoff => l.spot_cutoff = value,
            LightParam::ConstantAttenuation => l.attenuation[0] = value,
            LightParam::LinearAttenuation => l.attenuation[1] = value,
            LightParam::QuadraticAttenuation => l.attenuation[2] = value,
        }
    }

    /// `glLightf`: a scalar parameter (a vector one records `GL_INVALID_ENUM`).
    pub fn light_f(&mut self, light: Light, pname: LightParam, value: f32) {
        match pname {
            LightParam::SpotExponent
            | LightParam::SpotCutoff
            | LightParam::ConstantAttenuation
            | LightParam::LinearAttenuation
            | LightParam::QuadraticAttenuation => self.light_fv(light, pname, &[value]),
            _ => {
                self.calls += 1;
                self.record(GlError::InvalidEnum)
            }
        }
    }

    /// `glLightModelfv` / `glLightModeli`: the ambient takes 4 numbers,
    /// local viewer and two side one (nonzero = `GL_TRUE`).
    pub fn light_model(&mut self, pname: LightModelParam, params: &[f32]) {
        if self.in_begin() {
            return;
        }
        let need = if pname == LightModelParam::Ambient {
            4
        } else {
            1
        };
        if params.len() < need || !params[..need].iter().all(|x| x.is_finite()) {
            self.record(GlError::InvalidValue);
            return;
        }
        match pname {
            LightModelParam::Ambient => {
                self.global_ambient = Vec3::new(params[0], params[1], params[2])
            }
            LightModelParam::LocalViewer => self.local_viewer = params[0] != 0.0,
            LightModelParam::TwoSide => self.two_side = params[0] != 0.0,
        }
    }

    // -------------------------------------------------------- materials

    /// `glMaterialfv`: colors take 4 numbers (alpha ignored), shininess 1
    /// (0–128). Allowed between `glBegin` and `glEnd`; a primitive takes
    /// the material current at its `glEnd`.
    pub fn material_fv(&mut self, face: Face, pname: MaterialParam, params: &[f32]) {
        self.calls += 1;
        let need = if pname == MaterialParam::Shininess {
            1
        } else {
            4
        };
        if params.len() < need || !params[..need].iter().all(|x| x.is_finite()) {
            self.record(GlError::InvalidValue);
            return;
        }
        if pname == MaterialParam::Shininess && !(0.0..=128.0).contains(&params[0]) {
            self.record(GlError::InvalidValue);
            return;
        }
        let c = Vec3::new(params[0], params[1.min(need - 1)], params[2.min(need - 1)]);
        let set = |m: &mut Material| match pname {
            MaterialParam::Ambient => m.ambient = c,
            MaterialParam::Diffuse => m.diffuse = c,
            MaterialParam::Specular => m.specular = c,
            MaterialParam::Emission => m.emission = c,
            MaterialParam::AmbientAndDiffuse => {
                m.ambient = c;
                m.diffuse = c
            }
            MaterialParam::Shininess => m.shininess = params[0],
        };
        match face {
            Face::Front => set(&mut self.material.front),
            Face::Back => set(&mut self.material.back),
            Face::FrontAndBack => {
                set(&mut self.material.front);
                set(&mut self.material.back);
            }
        }
    }

    /// `glMaterialf`: `GL_SHININESS`.
    pub fn material_f(&mut self, face: Face, pname: MaterialParam, value: f32) {
        if pname != MaterialParam::Shininess {
            self.calls += 1;
            self.record(GlError::InvalidEnum);
            return;
        }
        self.material_fv(face, pname, &[value]);
    }

    // --------------------------------------------------------- textures

    /// `glTexImage2D(GL_TEXTURE_2D, level, …, GL_UNSIGNED_BYTE, data)`:
    /// rows bottom first, as GL reads them. Level 0 sets the picture;
    /// other levels are accepted and ignored (the renderer builds the
    /// mipmap chain itself, as `gluBuild2DMipmaps` would).
    pub fn tex_image_2d(
        &mut self,
        level: i32,
        width: u32,
        height: u32,
        format: PixelFormat,
        data: &[u8],
    ) {
        if self.in_begin() {
            return;
        }
        if level < 0 || width == 0 || height == 0 || width > 16384 || height > 16384 {
            self.record(GlError::InvalidValue);
            return;
        }
        let bpp = format.bytes();
        if data.len() < width as usize * height as usize * bpp {
            self.record(GlError::InvalidValue);
            return;
        }
        if level > 0 {
            self.texture.mipmapped = true;
            return;
        }
        let texels = data
            .chunks_exact(bpp)
            .take(width as usize * height as usize)
            .map(|t| match format {
                PixelFormat::Luminance => [t[0]; 3],
                _ => [t[0], t[1], t[2]],
            })
            .collect();
        self.texture.image = Some(Arc::new(Image {
            width,
            height,
            texels,
            name: "glTexImage2D".into(),
        }));
        self.texture.mipmapped = false;
    }

    /// `gluBuild2DMipmaps`: level 0 and (implicitly) the whole chain.
    pub fn build_2d_mipmaps(&mut self, width: u32, height: u32, format: PixelFormat, data: &[u8]) {
        self.tex_image_2d(0, width, height, format, data);
        if self.texture.image.is_some() {
            self.texture.mipmapped = true;
        }
    }

    /// `glTexParameteri(GL_TEXTURE_2D, …)`.
    pub fn tex_parameter(&mut self, pname: TexParam, value: TexValue) {
        if self.in_begin() {
            return;
        }
        let wrap = matches!(
            value,
            TexValue::Repeat | TexValue::ClampToEdge | TexValue::Clamp
        );
        let ok = match pname {
            TexParam::MinFilter => !wrap,
            TexParam::MagFilter => matches!(value, TexValue::Nearest | TexValue::Linear),
            TexParam::WrapS | TexParam::WrapT => wrap,
        };
        if !ok {
            self.record(GlError::InvalidEnum);
            return;
        }
        match pname {
            TexParam::MinFilter => self.texture.min_filter = value,
            TexParam::MagFilter => self.texture.mag_filter = value,
            TexParam::WrapS => self.texture.wrap_s = value,
            TexParam::WrapT => self.texture.wrap_t = value,
        }
    }

    /// `glGenTextures(n)`: `n` names no texture object uses (they become
    /// objects when first bound).
    pub fn gen_textures(&mut self, n: usize) -> Vec<u32> {
        if self.in_begin() {
            return Vec::new();
        }
        if n > MAX_TEXTURE_NAMES {
            self.record(GlError::InvalidValue);
            return Vec::new();
        }
        let mut names = Vec::with_capacity(n);
        let mut next = 1u32;
        while names.len() < n {
            if next != self.bound_texture && !self.texture_objects.contains_key(&next) {
                self.texture_objects.insert(next, None);
                names.push(next);
            }
            next += 1;
        }
        names
    }

    /// `glBindTexture(GL_TEXTURE_2D, name)`: makes `name` the texture that
    /// `glTexImage2D`, `glTexParameter` and drawing use, creating it on its
    /// first bind (0: the default texture).
    pub fn bind_texture(&mut self, name: u32) {
        if self.in_begin() || name == self.bound_texture {
            return;
        }
        let env = self.texture.env;
        let fresh = TextureState::default_object(env);
        let next = self
            .texture_objects
            .remove(&name)
            .flatten()
            .unwrap_or(fresh);
        let old = std::mem::replace(&mut self.texture, next);
        self.texture_objects.insert(self.bound_texture, Some(old));
        self.bound_texture = name;
        self.texture.env = env;
    }

    /// `glDeleteTextures`: the objects go (a bound one leaves the default
    /// texture bound); 0 and unused names are ignored.
    pub fn delete_textures(&mut self, names: &[u32]) {
        if self.in_begin() {
            return;
        }
        for &name in names.iter().filter(|&&n| n != 0) {
            if name == self.bound_texture {
                self.bind_texture(0);
            }
            self.texture_objects.remove(&name);
        }
    }

    /// `glIsTexture`: whether `name` is a texture object (bound once, not
    /// deleted).
    pub fn is_texture(&self, name: u32) -> bool {
        name != 0
            && (name == self.bound_texture
                || self.texture_objects.get(&name).is_some_and(Option::is_some))
    }

    /// `glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, mode)`.
    pub fn tex_env(&mut self, mode: TexEnvMode) {
        if !self.in_begin() {
            self.texture.env = mode;
        }
    }

    // ------------------------------------------------------- primitives

    /// `glBegin`.
    pub fn begin(&mut self, prim: Primitive) {
        if self.in_begin() {
            return;
        }
        self.begun = Some((prim, Vec::new()));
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
        let tm = *self.texture_matrix.last().expect("never empty");
        let tc = if tm == DMat4::IDENTITY {
            Vec2::new(self.texcoord.x, self.texcoord.y)
        } else {
            let t = tm * self.texcoord.as_dvec4();
            let q = if t.w != 0.0 { t.w } else { 1.0 };
            Vec2::new((t.x / q) as f32, (t.y / q) as f32)
        };
        let v = Vertex {
            position: Vec4::new(x, y, z, w),
            normal: self.normal,
            texcoord: tc,
            color: self.color,
        };
        if let Some((_, verts)) = &mut self.begun {
            verts.push(v);
        }
    }

    /// `glEnd`: the vertices become a shape of the frame.
    pub fn end(&mut self) {
        self.calls += 1;
        let Some((prim, verts)) = self.begun.take() else {
            self.record(GlError::InvalidOperation);
            return;
        };
        if std::mem::take(&mut self.color_material_varies) {
            self.warn("glColor changed between the vertices of a primitive under GL_COLOR_MATERIAL: the primitive takes the material at its glEnd");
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
        let proj = self.projection.last().expect("never empty").matrix();
        let (_, _, _, vh) = self.viewport;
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

    /// Appends a mesh as a shape with the current state (`per_vertex_color`:
    /// the color of each vertex, for unlit geometry).
    fn add_mesh(&mut self, name: String, mesh: Mesh, colors: &[Vec3]) {
        if mesh.triangles.is_empty() {
            return;
        }
        self.note_frame_state();
        let world_from_object = self.modelview_matrix().as_mat4();
        let texturing = self.texturing();
        let origin = format!("gl call {}", self.calls);
        if self.lighting {
            self.shapes.push(Shape {
                name,
                origin,
                mesh: Arc::new(mesh),
                world_from_object,
                material: self.material,
                texturing,
                ray_trace: RayTraceFields::default(),
                shadow_receiver: false,
                is_plane: false,
                parameters: Vec::new(),
            });
            return;
        }
        // Unlit: group the triangles by their provoking vertex's color.
        let smooth = self.shade_model != ShadeModel::Flat;
        let mut groups: Vec<(Vec3, Vec<[u32; 3]>)> = Vec::new();
        let mut mixed = false;
        for t in &mesh.triangles {
            let c = colors.get(t[2] as usize).copied().unwrap_or(self.color);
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
            self.shapes.push(Shape {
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
    fn add_solid(&mut self, name: String, mesh: Mesh, wire: bool) {
        let mode = self.polygon_mode;
        if wire {
            self.polygon_mode = PolygonMode::Line;
        }
        let colors = vec![self.color; mesh.positions.len()];
        self.add_mesh(name, mesh, &colors);
        self.polygon_mode = mode;
    }

    /// The texturing of a shape drawn now.
    fn texturing(&mut self) -> Texturing {
        let t = self.texture.clone();
        let mut out = Texturing::default();
        if !self.texture_2d {
            return out;
        }
        let Some(image) = t.image else {
            return out;
        };
        if t.min_filter.is_mipmap() && !t.mipmapped {
            self.warn("the texture has a mipmap filter but no mipmaps: incomplete, so not applied (as GL)");
            return out;
        }
        out.texture = Some(TextureSource::Image(image));
        out.mode = match t.env {
            TexEnvMode::Replace => TextureMode::Replace,
            TexEnvMode::Modulate => TextureMode::Modulate,
            TexEnvMode::Decal => TextureMode::Replace,
        };
        out.filter = match (t.min_filter, t.mag_filter) {
            (TexValue::Nearest, TexValue::Nearest) => TextureFilter::Nearest,
            (TexValue::Linear, TexValue::Linear) => TextureFilter::Linear,
            (TexValue::LinearMipmapLinear, TexValue::Linear) => TextureFilter::Mipmap,
            (min, _) => {
                self.warn(format!(
                    "texture filters {min:?}/{:?} drawn as the nearest of nearest, linear, linear-mipmap-linear",
                    t.mag_filter
                ));
                match min {
                    TexValue::Nearest | TexValue::NearestMipmapNearest => TextureFilter::Nearest,
                    TexValue::Linear | TexValue::LinearMipmapNearest => TextureFilter::Linear,
                    _ => TextureFilter::Mipmap,
                }
            }
        };
        let clamp = |v: TexValue| v != TexValue::Repeat;
        if clamp(t.wrap_s) != clamp(t.wrap_t) {
            self.warn("different wrap modes for s and t: drawn with s's");
        }
        out.wrap = if clamp(t.wrap_s) {
            TextureWrap::Clamp
        } else {
            TextureWrap::Repeat
        };
        out
    }

    /// The scene-wide state of the draw being made; the first draw of a
    /// frame sets it, later ones that differ add a warning.
    fn note_frame_state(&mut self) {
        if !self.depth_test {
            self.warn("the depth test is always on (GL_LESS)");
        }
        let lit = self.lighting;
        let settings = FrameSettings {
            shade_model: match self.shade_model {
                ShadeModel::Flat => tiler_scene::ShadeModel::Flat,
                ShadeModel::Smooth => tiler_scene::ShadeModel::Gouraud,
                ShadeModel::PhongExt => tiler_scene::ShadeModel::Phong,
            },
            two_sided: self.two_side,
            local_viewer: self.local_viewer,
            cull_back_faces: self.cull_face && self.cull_mode != Face::Front,
            draw_mode: match self.polygon_mode {
                PolygonMode::Fill => DrawMode::Solid,
                PolygonMode::Line => DrawMode::Wire,
            },
            projection: *self.projection.last().expect("never empty"),
        };
        if self.cull_face && self.cull_mode != Face::Back {
            self.warn("only glCullFace(GL_BACK) is drawn");
        }
        if let ProjState::Matrix(_) = settings.projection {
            self.warn("the projection matrix is not a gluPerspective or glOrtho of the identity");
        }
        match &self.frame {
            None => self.frame = Some(settings),
            Some(f) if *f != settings => {
                self.warn("per-draw state (shade model, light model, culling, polygon mode, projection) changed within a frame: the first draw's is used");
            }
            _ => {}
        }
        if lit {
            let lights: Vec<tiler_scene::Light> = self
                .lights
                .iter()
                .filter(|l| l.enabled)
                .map(|l| l.light)
                .collect();
            let ambient = self.global_ambient;
            match &self.frame_lights {
                None => {
                    self.frame_lights = Some(lights);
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
        self.frame_ambient = Some(ambient);
    }

    // ------------------------------------------------------------ frames

    /// The scene the calls of this frame have built: renderable by
    /// `Renderer` unchanged (its camera statement is the identity view; the
    /// projection's aspect is then the picture's, whereas [`Gl::camera`]
    /// keeps `gluPerspective`'s own).
    pub fn scene(&self) -> Scene {
        let f = self.frame.clone().unwrap_or_else(|| FrameSettings {
            shade_model: tiler_scene::ShadeModel::Gouraud,
            two_sided: self.two_side,
            local_viewer: self.local_viewer,
            cull_back_faces: false,
            draw_mode: DrawMode::Solid,
            projection: *self.projection.last().expect("never empty"),
        });
        let settings = Settings {
            background: self.background,
            global_ambient: self.frame_ambient.unwrap_or(self.global_ambient),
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
            lights: self.frame_lights.clone().unwrap_or_default(),
            shapes: self.shapes.clone(),
            files_read: Vec::new(),
        }
    }

    /// The projection of this frame: its first draw's, else the current
    /// one; an unrepresentable matrix falls back to the identity.
    fn frame_projection(&self) -> Projection {
        let p = match &self.frame {
            Some(f) => f.projection,
            None => *self.projection.last().expect("never empty"),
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
        if self.begun.is_some() {
            self.record(GlError::InvalidOperation);
        }
        let (ww, wh) = self.window;
        let (vx, vy, vw, vh) = self.viewport;
        let scene = self.scene();
        let opts = RenderOptions {
            width: vw,
            height: vh,
            threads: self.threads,
        };
        let bg = self
            .background
            .to_array()
            .map(tiler_render::framebuffer::to_unorm8);
        let rendered = Renderer::new(&scene, opts).and_then(|r| r.render(&self.camera()));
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

fn verts_colors(verts: &[Vertex]) -> Vec<Vec3> {
    verts.iter().map(|v| v.color).collect()
}
