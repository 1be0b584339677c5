//! The unit's `Camera` class (§4.5): an eye and an orthonormal frame u, v, n
//! (the camera looks along −n), moved by `slide`, `roll`, `pitch` and `yaw`
//! exactly as the unit's code moves it, plus the view volume's shape.
//!
//! Computed in double precision; the renderer takes the matrices as f32.

use glam::{DMat4, DVec3, DVec4};

/// The view volume: `gluPerspective` or `glOrtho`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// `gluPerspective(view_angle, aspect, near, far)`; view_angle in degrees, vertical.
    Perspective {
        view_angle: f64,
        aspect: f64,
        near: f64,
        far: f64,
    },
    /// `glOrtho(left, right, bottom, top, near, far)`.
    Ortho {
        left: f64,
        right: f64,
        bottom: f64,
        top: f64,
        near: f64,
        far: f64,
    },
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    pub eye: DVec3,
    pub u: DVec3,
    pub v: DVec3,
    pub n: DVec3,
    pub projection: Projection,
}

impl Default for Camera {
    fn default() -> Self {
        let mut cam = Camera {
            eye: DVec3::ZERO,
            u: DVec3::X,
            v: DVec3::Y,
            n: DVec3::Z,
            projection: Projection::Perspective {
                view_angle: 30.0,
                aspect: 4.0 / 3.0,
                near: 0.5,
                far: 50.0,
            },
        };
        cam.set(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, DVec3::Y);
        cam
    }
}

fn rotate_pair(a: DVec3, b: DVec3, degrees: f64) -> (DVec3, DVec3) {
    let (sn, cs) = (degrees.to_radians()).sin_cos();
    (cs * a - sn * b, sn * a + cs * b)
}

impl Camera {
    /// `Camera::set(eye, look, up)`: n = eye − look, u = up × n, v = n × u,
    /// normalized (the same frame as `gluLookAt`).
    pub fn set(&mut self, eye: DVec3, look: DVec3, up: DVec3) {
        self.eye = eye;
        let n = eye - look;
        let u = up.cross(n);
        self.n = n.normalize_or_zero();
        self.u = u.normalize_or_zero();
        self.v = self.n.cross(self.u);
    }

    /// A camera made by `set`, with the given projection.
    pub fn looking_at(eye: DVec3, look: DVec3, up: DVec3, projection: Projection) -> Camera {
        let mut cam = Camera {
            projection,
            ..Camera::default()
        };
        cam.set(eye, look, up);
        cam
    }

    /// `Camera::setShape(viewAngle, aspect, near, far)`.
    pub fn set_shape(&mut self, view_angle: f64, aspect: f64, near: f64, far: f64) {
        self.projection = Projection::Perspective {
            view_angle,
            aspect,
            near,
            far,
        };
    }

    /// `slide(du, dv, dn)`: eye += du·u + dv·v + dn·n.
    pub fn slide(&mut self, du: f64, dv: f64, dn: f64) {
        self.eye += du * self.u + dv * self.v + dn * self.n;
    }

    /// `roll(deg)`: u' = cs·u − sn·v, v' = sn·u + cs·v.
    pub fn roll(&mut self, degrees: f64) {
        (self.u, self.v) = rotate_pair(self.u, self.v, degrees);
    }

    /// `pitch(deg)`: v' = cs·v − sn·n, n' = sn·v + cs·n.
    pub fn pitch(&mut self, degrees: f64) {
        (self.v, self.n) = rotate_pair(self.v, self.n, degrees);
    }

    /// `yaw(deg)`: n' = cs·n − sn·u, u' = sn·n + cs·u.
    pub fn yaw(&mut self, degrees: f64) {
        (self.n, self.u) = rotate_pair(self.n, self.u, degrees);
    }

    /// Re-orthonormalizes u, v, n (Gram–Schmidt from n), so that long flights
    /// do not drift. The moves above preserve orthonormality up to rounding.
    pub fn orthonormalize(&mut self) {
        self.n = self.n.normalize();
        self.u = (self.u - self.n * self.u.dot(self.n)).normalize();
        self.v = self.n.cross(self.u);
    }

    /// The look point one unit in front of the eye.
    pub fn look(&self) -> DVec3 {
        self.eye - self.n
    }

    /// The aspect ratio of a perspective projection is the picture's: this
    /// returns a copy with the aspect replaced (ortho is unchanged).
    pub fn with_aspect(mut self, aspect: f64) -> Camera {
        if let Projection::Perspective { aspect: a, .. } = &mut self.projection {
            *a = aspect;
        }
        self
    }

    /// The unit's matrix V (`setModelViewMatrix`): world → eye.
    pub fn eye_from_world(&self) -> DMat4 {
        let (u, v, n, e) = (self.u, self.v, self.n, self.eye);
        DMat4::from_cols(
            DVec4::new(u.x, v.x, n.x, 0.0),
            DVec4::new(u.y, v.y, n.y, 0.0),
            DVec4::new(u.z, v.z, n.z, 0.0),
            DVec4::new(-e.dot(u), -e.dot(v), -e.dot(n), 1.0),
        )
    }

    /// The projection matrix: eye → clip, as `gluPerspective` / `glOrtho`.
    pub fn clip_from_eye(&self) -> DMat4 {
        match self.projection {
            Projection::Perspective {
                view_angle,
                aspect,
                near,
                far,
            } => {
                let f = 1.0 / (view_angle.to_radians() / 2.0).tan();
                DMat4::from_cols(
                    DVec4::new(f / aspect, 0.0, 0.0, 0.0),
                    DVec4::new(0.0, f, 0.0, 0.0),
                    DVec4::new(0.0, 0.0, (far + near) / (near - far), -1.0),
                    DVec4::new(0.0, 0.0, 2.0 * far * near / (near - far), 0.0),
                )
            }
            Projection::Ortho {
                left,
                right,
                bottom,
                top,
                near,
                far,
            } => DMat4::from_cols(
                DVec4::new(2.0 / (right - left), 0.0, 0.0, 0.0),
                DVec4::new(0.0, 2.0 / (top - bottom), 0.0, 0.0),
                DVec4::new(0.0, 0.0, -2.0 / (far - near), 0.0),
                DVec4::new(
                    -(right + left) / (right - left),
                    -(top + bottom) / (top - bottom),
                    -(far + near) / (far - near),
                    1.0,
                ),
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: DMat4, b: DMat4) -> bool {
        a.to_cols_array()
            .iter()
            .zip(b.to_cols_array())
            .all(|(x, y)| (x - y).abs() < 1e-12)
    }

    #[test]
    fn set_equals_glu_look_at() {
        let eye = DVec3::new(4.0, 4.0, 4.0);
        let cam = Camera::looking_at(eye, DVec3::ZERO, DVec3::Y, Camera::default().projection);
        assert!(close(
            cam.eye_from_world(),
            glam::dcamera::rh::view::look_at_mat4(eye, DVec3::ZERO, DVec3::Y)
        ));
    }

    #[test]
    fn perspective_equals_glu_perspective() {
        let mut cam = Camera::default();
        cam.set_shape(30.0, 64.0 / 48.0, 0.5, 50.0);
        let glu = glam::dcamera::rh::proj::opengl::perspective(
            30f64.to_radians(),
            64.0 / 48.0,
            0.5,
            50.0,
        );
        assert!(close(cam.clip_from_eye(), glu));
    }

    #[test]
    fn ortho_equals_gl_ortho() {
        let cam = Camera {
            projection: Projection::Ortho {
                left: -2.0,
                right: 3.0,
                bottom: -1.0,
                top: 4.0,
                near: 0.5,
                far: 9.0,
            },
            ..Camera::default()
        };
        let gl = glam::dcamera::rh::proj::opengl::orthographic(-2.0, 3.0, -1.0, 4.0, 0.5, 9.0);
        assert!(close(cam.clip_from_eye(), gl));
    }

    #[test]
    fn slide_moves_along_own_axes() {
        let mut cam = Camera::default(); // eye (0,0,5) looking at origin: u = x, v = y, n = z
        cam.slide(1.0, 2.0, -3.0);
        assert!((cam.eye - DVec3::new(1.0, 2.0, 2.0)).length() < 1e-12);
    }

    #[test]
    fn roll_pitch_yaw_by_hand() {
        let mut cam = Camera::default();
        cam.roll(90.0); // u' = -v, v' = u
        assert!((cam.u + DVec3::Y).length() < 1e-12);
        assert!((cam.v - DVec3::X).length() < 1e-12);
        let mut cam = Camera::default();
        cam.pitch(90.0); // v' = -n, n' = v
        assert!((cam.v + DVec3::Z).length() < 1e-12);
        assert!((cam.n - DVec3::Y).length() < 1e-12);
        let mut cam = Camera::default();
        cam.yaw(90.0); // n' = -u, u' = n
        assert!((cam.n + DVec3::X).length() < 1e-12);
        assert!((cam.u - DVec3::Z).length() < 1e-12);
        let mut cam = Camera::default();
        cam.yaw(30.0);
        let (s, c) = 30f64.to_radians().sin_cos();
        assert!((cam.n - DVec3::new(-s, 0.0, c)).length() < 1e-12);
        assert!((cam.u - DVec3::new(c, 0.0, s)).length() < 1e-12);
    }

    #[test]
    fn long_random_flight_stays_orthonormal() {
        let mut cam = Camera::default();
        let mut seed: u64 = 12345;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        for _ in 0..100_000 {
            match (next() * 2.0 + 2.0) as i32 {
                0 => cam.roll(next() * 10.0),
                1 => cam.pitch(next() * 10.0),
                2 => cam.yaw(next() * 10.0),
                _ => cam.slide(next(), next(), next()),
            }
        }
        for (a, b) in [(cam.u, cam.v), (cam.v, cam.n), (cam.n, cam.u)] {
            assert!(a.dot(b).abs() < 1e-5);
        }
        for a in [cam.u, cam.v, cam.n] {
            assert!((a.length() - 1.0).abs() < 1e-5);
        }
    }
}
