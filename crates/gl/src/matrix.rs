//! The matrix stacks (Mesa's `main/matrix.c`): `glMatrixMode`, the
//! modelview, projection and texture stacks, `glLoadIdentity`,
//! `glLoadMatrix`, `glMultMatrix`, `glPushMatrix`/`glPopMatrix`,
//! `glTranslate`/`glRotate`/`glScale`, `gluLookAt`, `gluPerspective`,
//! `glFrustum` and `glOrtho`. Matrices are kept in f64; the projection is remembered as the
//! [`Projection`] it is while it is one, since the renderer takes a
//! `Projection`, not a matrix.

use glam::{DMat4, DVec3, DVec4, Mat4};
use tiler_scene::{Camera, Projection};

use crate::{Gl, GlError, MatrixMode};

/// `GL_MAX_MODELVIEW_STACK_DEPTH` (GL's minimum, 32) and the projection
/// and texture stacks' (GL's minimum, 2).
const MODELVIEW_DEPTH: usize = 32;
const PROJECTION_DEPTH: usize = 2;

/// The projection matrix, remembered as the `Projection` it is when it is
/// one (the renderer takes a `Projection`, not a matrix).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum ProjState {
    /// A representable projection (the identity is `glOrtho(-1,1,-1,1,1,-1)`).
    Spec(Projection),
    /// Anything else; the renderer cannot draw through it.
    Matrix(DMat4),
}

/// The identity projection, as the `glOrtho` that equals it.
pub(crate) const IDENTITY_ORTHO: Projection = Projection::Ortho {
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
    pub(crate) fn matrix(&self) -> DMat4 {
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

/// The transform state (Mesa's `gl_transform_attrib` and matrix stacks).
pub(crate) struct TransformState {
    matrix_mode: MatrixMode,
    modelview: Vec<DMat4>,
    pub(crate) projection: Vec<ProjState>,
    pub(crate) texture_matrix: Vec<DMat4>,
}

impl TransformState {
    /// GL's initial state: identities, `GL_MODELVIEW`.
    pub(crate) fn new() -> TransformState {
        TransformState {
            matrix_mode: MatrixMode::Modelview,
            modelview: vec![DMat4::IDENTITY],
            projection: vec![ProjState::Spec(IDENTITY_ORTHO)],
            texture_matrix: vec![DMat4::IDENTITY],
        }
    }
}

impl Gl {
    /// `glMatrixMode`.
    pub fn matrix_mode(&mut self, mode: MatrixMode) {
        if !self.in_begin() {
            self.transform.matrix_mode = mode;
        }
    }

    /// The current matrix mode's stack depth limit.
    fn depth_limit(&self) -> usize {
        match self.transform.matrix_mode {
            MatrixMode::Modelview => MODELVIEW_DEPTH,
            _ => PROJECTION_DEPTH,
        }
    }

    fn stack_len(&self) -> usize {
        match self.transform.matrix_mode {
            MatrixMode::Modelview => self.transform.modelview.len(),
            MatrixMode::Projection => self.transform.projection.len(),
            MatrixMode::Texture => self.transform.texture_matrix.len(),
        }
    }

    /// Post-multiplies the current matrix by `m` (`p`: the projection `m` is).
    fn mult(&mut self, m: DMat4, p: Option<Projection>) {
        if self.in_begin() {
            return;
        }
        match self.transform.matrix_mode {
            MatrixMode::Modelview => {
                let top = self
                    .transform
                    .modelview
                    .last_mut()
                    .expect("stack never empty");
                *top *= m;
            }
            MatrixMode::Projection => {
                let top = self
                    .transform
                    .projection
                    .last_mut()
                    .expect("stack never empty");
                *top = top.mul(m, p);
            }
            MatrixMode::Texture => {
                let top = self
                    .transform
                    .texture_matrix
                    .last_mut()
                    .expect("stack never empty");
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
        match self.transform.matrix_mode {
            MatrixMode::Modelview => *self.transform.modelview.last_mut().expect("never empty") = m,
            MatrixMode::Projection => {
                *self.transform.projection.last_mut().expect("never empty") =
                    if m == DMat4::IDENTITY {
                        ProjState::Spec(IDENTITY_ORTHO)
                    } else {
                        ProjState::Matrix(m)
                    }
            }
            MatrixMode::Texture => {
                *self
                    .transform
                    .texture_matrix
                    .last_mut()
                    .expect("never empty") = m
            }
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
        match self.transform.matrix_mode {
            MatrixMode::Modelview => self
                .transform
                .modelview
                .push(*self.transform.modelview.last().expect("")),
            MatrixMode::Projection => self
                .transform
                .projection
                .push(*self.transform.projection.last().expect("")),
            MatrixMode::Texture => self
                .transform
                .texture_matrix
                .push(*self.transform.texture_matrix.last().expect("")),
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
        match self.transform.matrix_mode {
            MatrixMode::Modelview => drop(self.transform.modelview.pop()),
            MatrixMode::Projection => drop(self.transform.projection.pop()),
            MatrixMode::Texture => drop(self.transform.texture_matrix.pop()),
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
        let mode = self.transform.matrix_mode;
        self.transform.matrix_mode = MatrixMode::Modelview;
        self.load(cam.eye_from_world());
        self.transform.matrix_mode = mode;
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
        *self.transform.modelview.last().expect("never empty")
    }
}
