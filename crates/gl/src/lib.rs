//! The unit's OpenGL 1.x, GLU and GLUT calls in Rust: an immediate-mode
//! state machine ([`Gl`]) that turns the calls of one frame into a
//! [`tiler_scene::Scene`] and draws it with the same
//! [`tiler_render::Renderer`] as `tiler render` — there is no second
//! pipeline. A frame is `clear` … draws … `finish` (or `swap_buffers`),
//! which returns the [`Picture`](tiler_render::Picture).
//!
//! # How GL state becomes a scene
//! - **Space.** Everything is carried to eye coordinates at the call, as GL
//!   does: each `glBegin`/`glEnd` (or GLUT shape) becomes a [`Shape`](tiler_scene::Shape) whose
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
//! texture environment (`glTexEnv`) and `GL_TEXTURE_2D` belong to the
//! unit, not to an object, as in GL. Name 0 is the default texture, bound
//! at the start.
//!
//! GL errors never panic: they are recorded, and [`Gl::get_error`] returns
//! the first one since it was last called, as `glGetError` does; the call
//! that caused it has no effect.

pub mod assemble;
pub mod enums;
mod frame;
pub mod glut;
mod immediate;
mod light;
mod matrix;
mod texture;

pub use enums::*;

use frame::FrameState;
use immediate::Immediate;
use light::LightingState;
use matrix::TransformState;
use texture::TextureState;

/// Face culling, polygon mode and the depth test (Mesa's
/// `gl_polygon_attrib` and `gl_depthbuffer_attrib`).
struct PolygonState {
    depth_test: bool,
    cull_face: bool,
    cull_mode: Face,
    polygon_mode: PolygonMode,
}

/// The GL context of one window: the state machine, by the groups of GL
/// state (as Mesa's `gl_context`), and the frame being drawn.
pub struct Gl {
    threads: usize,
    /// The renderer of every frame, made at the first `glFinish` and kept
    /// (its thread pool and buffers); each frame's scene is prepared in it.
    renderer: Option<tiler_render::Renderer<tiler_scene::Scene>>,
    /// The matrix stacks ([`matrix`]).
    transform: TransformState,
    /// The current vertex attributes and the primitive being specified
    /// ([`immediate`]).
    immediate: Immediate,
    /// Lighting, lights, light model, material, shade model ([`light`]).
    light: LightingState,
    polygon: PolygonState,
    /// The texture ([`texture`]).
    texture: TextureState,
    /// The window, the viewport and the frame being drawn ([`frame`]).
    frame: FrameState,
    error: Option<GlError>,
    warnings: Vec<String>,
    calls: u64,
}

impl Gl {
    /// A context for a window of `width × height` pixels
    /// (`glutInitWindowSize`), with GL's initial state; the viewport is
    /// the whole window. A zero size records `GL_INVALID_VALUE` and is
    /// taken as 1.
    pub fn new(width: u32, height: u32) -> Gl {
        let mut gl = Gl {
            threads: 1,
            renderer: None,
            transform: TransformState::new(),
            immediate: Immediate::new(),
            light: LightingState::new(),
            polygon: PolygonState {
                depth_test: false,
                cull_face: false,
                cull_mode: Face::Back,
                polygon_mode: PolygonMode::Fill,
            },
            texture: TextureState::new(),
            frame: FrameState::new(width, height),
            error: None,
            warnings: Vec::new(),
            calls: 0,
        };
        if width == 0 || height == 0 {
            gl.record(GlError::InvalidValue);
        }
        gl
    }

    /// The renderer's worker threads (pictures are the same for any count).
    pub fn set_threads(&mut self, threads: usize) {
        let threads = threads.max(1);
        if threads != self.threads {
            self.renderer = None;
        }
        self.threads = threads;
    }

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
        if self.immediate.begun.is_some() {
            self.record(GlError::InvalidOperation);
            true
        } else {
            false
        }
    }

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
            Cap::Lighting => self.light.enabled = on,
            Cap::Light(Light(i)) => match self.light.lights.get_mut(i as usize) {
                Some(l) => l.enabled = on,
                None => self.record(GlError::InvalidEnum),
            },
            Cap::DepthTest => self.polygon.depth_test = on,
            Cap::CullFace => self.polygon.cull_face = on,
            Cap::Texture2D => self.texture.enabled = on,
            Cap::Normalize => {}
            Cap::ColorMaterial => {
                self.light.color_material = on;
                if on {
                    self.light.apply_color_material(self.immediate.color);
                }
            }
        }
    }

    /// `glIsEnabled`.
    pub fn is_enabled(&self, cap: Cap) -> bool {
        match cap {
            Cap::Lighting => self.light.enabled,
            Cap::Light(Light(i)) => self.light.lights.get(i as usize).is_some_and(|l| l.enabled),
            Cap::DepthTest => self.polygon.depth_test,
            Cap::CullFace => self.polygon.cull_face,
            Cap::Texture2D => self.texture.enabled,
            Cap::Normalize => true,
            Cap::ColorMaterial => self.light.color_material,
        }
    }

    /// `glCullFace`.
    pub fn cull_face(&mut self, face: Face) {
        if !self.in_begin() {
            self.polygon.cull_mode = face;
        }
    }

    /// `glPolygonMode(GL_FRONT_AND_BACK, mode)`.
    pub fn polygon_mode(&mut self, mode: PolygonMode) {
        if !self.in_begin() {
            self.polygon.polygon_mode = mode;
        }
    }
}
