//! Camera paths: the unit's "snapshots stored and then played back" (§4.5.1).
//!
//! A path file holds one key frame a line, `ex ey ez lx ly lz ux uy uz
//! viewAngle` (a `Camera::set` and the vertical field of view in degrees);
//! `#` starts a comment that runs to the end of the line, blank lines are
//! skipped. `CameraPath::parse` and `CameraPath::to_text` are inverses: the
//! numbers are written in Rust's shortest round-trip form.
//!
//! Between key frames the camera moves smoothly: the eye on a uniform
//! Catmull-Rom spline through the key eyes (the end segments use mirrored
//! ghost points, 2·P₀ − P₁), the orientation — the rotation whose columns are
//! u, v, n — by spherical linear interpolation of unit quaternions (the
//! shortest arc), and the view angle linearly. Key frame i of n sits at
//! t = i / (n − 1) of the normalized time t ∈ [0, 1].
//!
//! Interpolating eye and look separately (the obvious alternative) was
//! rejected: the look points are not where the camera goes, and a spline
//! through them swings the view direction unevenly; slerp turns it at a
//! constant rate and keeps u, v, n orthonormal by construction.
//!
//! `Orbit` is the path used when none is given: a circle around a scene's
//! bounding sphere, looking at its center.

use crate::camera::{Camera, Projection};
use crate::scene::{ProjectionSpec, Scene};
use glam::{DMat3, DQuat, DVec3};
use std::fmt;

/// One snapshot: the arguments of `Camera::set` and the view angle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KeyFrame {
    pub eye: DVec3,
    pub look: DVec3,
    pub up: DVec3,
    /// Vertical field of view, degrees.
    pub view_angle: f64,
}

/// A camera pose: where it is and how it is turned, without near/far/aspect.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    pub eye: DVec3,
    pub u: DVec3,
    pub v: DVec3,
    pub n: DVec3,
    pub view_angle: f64,
}

/// A path file that could not be read.
#[derive(Clone, Debug, PartialEq)]
pub struct PathError {
    /// 1-based line number (0: the file as a whole).
    pub line: usize,
    pub message: String,
}

impl fmt::Display for PathError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line == 0 {
            write!(f, "{}", self.message)
        } else {
            write!(f, "line {}: {}", self.line, self.message)
        }
    }
}

impl std::error::Error for PathError {}

/// The view angle of a camera's projection (an orthographic one has none:
/// the default 30° is used).
pub fn view_angle_of(camera: &Camera) -> f64 {
    match camera.projection {
        Projection::Perspective { view_angle, .. } => view_angle,
        Projection::Ortho { .. } => 30.0,
    }
}

impl KeyFrame {
    /// The snapshot of a camera: look one unit ahead (eye − n), up = v, so
    /// that `Camera::set` rebuilds the same u, v, n.
    pub fn from_camera(camera: &Camera) -> KeyFrame {
        KeyFrame {
            eye: camera.eye,
            look: camera.eye - camera.n,
            up: camera.v,
            view_angle: view_angle_of(camera),
        }
    }

    /// The pose `Camera::set(eye, look, up)` makes, or `None` when the frame
    /// is degenerate (look = eye, up parallel to the view direction, or not
    /// finite).
    pub fn pose(&self) -> Option<Pose> {
        let n = self.eye - self.look;
        let u = self.up.cross(n);
        let finite = [self.eye, self.look, self.up].iter().all(|p| p.is_finite())
            && self.view_angle.is_finite();
        if !finite || n.length() < 1e-12 || u.length() < 1e-12 * n.length() {
            return None;
        }
        let n = n.normalize();
        let u = u.normalize();
        Some(Pose {
            eye: self.eye,
            u,
            v: n.cross(u),
            n,
            view_angle: self.view_angle,
        })
    }
}

impl Pose {
    /// The pose of a camera.
    pub fn of(camera: &Camera) -> Pose {
        Pose {
            eye: camera.eye,
            u: camera.u,
            v: camera.v,
            n: camera.n,
            view_angle: view_angle_of(camera),
        }
    }

    /// `base` moved to this pose: eye and u, v, n replaced; a perspective
    /// projection takes this view angle (aspect, near and far stay).
    pub fn apply(&self, base: &Camera) -> Camera {
        let mut cam = *base;
        cam.eye = self.eye;
        cam.u = self.u;
        cam.v = self.v;
        cam.n = self.n;
        if let Projection::Perspective { view_angle, .. } = &mut cam.projection {
            *view_angle = self.view_angle;
        }
        cam
    }

    /// The orientation as a unit quaternion: the rotation whose columns are
    /// u, v, n (camera axes in world coordinates).
    pub fn rotation(&self) -> DQuat {
        DQuat::from_mat3(&DMat3::from_cols(self.u, self.v, self.n)).normalize()
    }

    fn from_parts(eye: DVec3, rotation: DQuat, view_angle: f64) -> Pose {
        let m = DMat3::from_quat(rotation.normalize());
        let mut p = Pose {
            eye,
            u: m.x_axis,
            v: m.y_axis,
            n: m.z_axis,
            view_angle,
        };
        // Re-orthonormalize against rounding (Gram–Schmidt from n).
        p.n = p.n.normalize();
        p.u = (p.u - p.n * p.u.dot(p.n)).normalize();
        p.v = p.n.cross(p.u);
        p
    }
}

/// A key-frame camera path (at least one key frame).
#[derive(Clone, Debug, PartialEq)]
pub struct CameraPath {
    keys: Vec<KeyFrame>,
    poses: Vec<Pose>,
}

fn parse_numbers(line: &str) -> Result<Vec<f64>, String> {
    line.split_whitespace()
        .map(|w| {
            w.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("expected a number, found `{w}`"))
        })
        .collect()
}

impl CameraPath {
    /// A path through the given key frames; an error names the first
    /// degenerate one (1-based, as a line of a file of only key frames).
    pub fn new(keys: Vec<KeyFrame>) -> Result<CameraPath, PathError> {
        if keys.is_empty() {
            return Err(PathError {
                line: 0,
                message: "the camera path has no key frames".into(),
            });
        }
        let mut poses = Vec::with_capacity(keys.len());
        for (i, k) in keys.iter().enumerate() {
            poses.push(check_key(k).map_err(|message| PathError {
                line: i + 1,
                message,
            })?);
        }
        Ok(CameraPath { keys, poses })
    }

    /// Reads a path file's text.
    pub fn parse(text: &str) -> Result<CameraPath, PathError> {
        let mut keys = Vec::new();
        let mut poses = Vec::new();
        for (i, raw) in text.lines().enumerate() {
            let line = raw.split('#').next().unwrap_or("");
            if line.trim().is_empty() {
                continue;
            }
            let err = |message: String| PathError {
                line: i + 1,
                message,
            };
            let x = parse_numbers(line).map_err(err)?;
            if x.len() != 10 {
                return Err(err(format!(
                    "expected 10 numbers `ex ey ez lx ly lz ux uy uz viewAngle`, found {}",
                    x.len()
                )));
            }
            let key = KeyFrame {
                eye: DVec3::new(x[0], x[1], x[2]),
                look: DVec3::new(x[3], x[4], x[5]),
                up: DVec3::new(x[6], x[7], x[8]),
                view_angle: x[9],
            };
            poses.push(check_key(&key).map_err(err)?);
            keys.push(key);
        }
        if keys.is_empty() {
            return Err(PathError {
                line: 0,
                message: "the camera path has no key frames".into(),
            });
        }
        Ok(CameraPath { keys, poses })
    }

    /// The path file's text: a header comment and one line a key frame.
    pub fn to_text(&self) -> String {
        let mut s = String::from("# ex ey ez  lx ly lz  ux uy uz  viewAngle\n");
        for k in &self.keys {
            s.push_str(&key_line(k));
            s.push('\n');
        }
        s
    }

    pub fn keys(&self) -> &[KeyFrame] {
        &self.keys
    }

    /// The pose at normalized time t ∈ [0, 1] (clamped): key i of n at
    /// i / (n − 1).
    pub fn sample(&self, t: f64) -> Pose {
        let n = self.poses.len();
        if n == 1 {
            return self.poses[0];
        }
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        let x = t * (n - 1) as f64;
        let i = (x.floor() as usize).min(n - 2);
        let s = x - i as f64;
        // On a key frame, exactly that key's camera (as `Camera::set` makes it).
        if s == 0.0 {
            return self.poses[i];
        }
        if s == 1.0 {
            return self.poses[i + 1];
        }
        let p1 = self.poses[i].eye;
        let p2 = self.poses[i + 1].eye;
        let p0 = if i > 0 {
            self.poses[i - 1].eye
        } else {
            2.0 * p1 - p2
        };
        let p3 = if i + 2 < n {
            self.poses[i + 2].eye
        } else {
            2.0 * p2 - p1
        };
        let eye = catmull_rom(p0, p1, p2, p3, s);
        let q = self.poses[i]
            .rotation()
            .slerp(self.poses[i + 1].rotation(), s);
        let angle = self.poses[i].view_angle * (1.0 - s) + self.poses[i + 1].view_angle * s;
        Pose::from_parts(eye, q, angle)
    }
}

/// One key frame as a path-file line.
pub fn key_line(k: &KeyFrame) -> String {
    let v = [
        k.eye.x,
        k.eye.y,
        k.eye.z,
        k.look.x,
        k.look.y,
        k.look.z,
        k.up.x,
        k.up.y,
        k.up.z,
        k.view_angle,
    ];
    v.iter()
        .map(|x| format!("{x}"))
        .collect::<Vec<_>>()
        .join(" ")
}

fn check_key(k: &KeyFrame) -> Result<Pose, String> {
    if !(k.view_angle > 0.0 && k.view_angle < 180.0) {
        return Err(format!(
            "the view angle must be between 0 and 180 degrees, found {}",
            k.view_angle
        ));
    }
    k.pose().ok_or_else(|| {
        "degenerate camera: look equals eye, or up is parallel to the view direction".into()
    })
}

/// Uniform Catmull-Rom between p1 (s = 0) and p2 (s = 1).
fn catmull_rom(p0: DVec3, p1: DVec3, p2: DVec3, p3: DVec3, s: f64) -> DVec3 {
    let s2 = s * s;
    let s3 = s2 * s;
    0.5 * (2.0 * p1
        + (p2 - p0) * s
        + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * s2
        + (3.0 * p1 - p0 - 3.0 * p2 + p3) * s3)
}

/// The sphere that near and far should follow as the camera flies: the
/// scene's bounding sphere when its near and far are automatic (no `camera`
/// statement and no near/far in `cameraShape`, scene-format.md), else `None`
/// (the scene's own near and far stay).
pub fn automatic_depth_range(scene: &Scene) -> Option<(DVec3, f64)> {
    match scene.camera.projection {
        ProjectionSpec::Perspective { near_far: None, .. } if scene.camera.set.is_none() => {
            Some(scene.bounding_sphere())
        }
        _ => None,
    }
}

/// Sets a perspective camera's near and far to hold the sphere from where
/// the eye is now, by the automatic camera's rule of scene-format.md:
/// near = max(d − 1.1r, 0.001d), far = d + 1.1r (d: eye to center). An
/// orthographic camera is left alone.
pub fn fit_depth_range(camera: &mut Camera, center: DVec3, radius: f64) {
    if let Projection::Perspective { near, far, .. } = &mut camera.projection {
        let d = (camera.eye - center).length();
        let f = d + 1.1 * radius;
        let mut n = (d - 1.1 * radius).max(0.001 * d);
        if n.is_nan() || n <= 0.0 {
            n = 0.001 * f;
        }
        if n > 0.0 && f > n && f.is_finite() {
            (*near, *far) = (n, f);
        }
    }
}

/// A circle around a sphere, looking at its center, up = +y.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orbit {
    pub center: DVec3,
    /// Distance from the center to the eye.
    pub distance: f64,
    /// Height of the eye above the center, as a fraction of `distance`.
    pub elevation: f64,
    /// Angle (radians, about +y) of the eye at t = 0.
    pub start: f64,
    pub view_angle: f64,
}

impl Orbit {
    /// The orbit that keeps a sphere (center, radius) in view, starting from
    /// the direction of the automatic camera (2.3, 1.3, 2) of scene-format.md.
    pub fn around(center: DVec3, radius: f64, view_angle: f64, aspect: f64) -> Orbit {
        let radius = if radius.is_finite() && radius > 0.0 {
            radius
        } else {
            1.0
        };
        let view_angle = if view_angle > 0.0 && view_angle < 180.0 {
            view_angle
        } else {
            30.0
        };
        let aspect = if aspect.is_finite() && aspect > 0.0 {
            aspect
        } else {
            1.0
        };
        let half_v = view_angle.to_radians() / 2.0;
        let half_h = (aspect * half_v.tan()).atan();
        let distance = radius / half_v.min(half_h).sin();
        let dir = DVec3::new(2.3, 1.3, 2.0).normalize();
        Orbit {
            center,
            distance,
            elevation: dir.y,
            start: dir.x.atan2(dir.z),
            view_angle,
        }
    }

    /// The pose at t ∈ [0, 1): one full turn, counter-clockwise seen from +y.
    pub fn sample(&self, t: f64) -> Pose {
        let t = if t.is_finite() { t } else { 0.0 };
        let a = self.start + t * std::f64::consts::TAU;
        let h = self.elevation.clamp(-0.99, 0.99);
        let r = (1.0 - h * h).sqrt();
        let eye = self.center + self.distance * DVec3::new(r * a.sin(), h, r * a.cos());
        let key = KeyFrame {
            eye,
            look: self.center,
            up: DVec3::Y,
            view_angle: self.view_angle,
        };
        key.pose().unwrap_or(Pose {
            eye,
            u: DVec3::X,
            v: DVec3::Y,
            n: DVec3::Z,
            view_angle: self.view_angle,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(e: [f64; 3], l: [f64; 3], a: f64) -> KeyFrame {
        KeyFrame {
            eye: DVec3::from(e),
            look: DVec3::from(l),
            up: DVec3::Y,
            view_angle: a,
        }
    }

    fn orthonormal(p: &Pose) -> bool {
        let ok = |x: f64, y: f64| (x - y).abs() < 1e-9;
        ok(p.u.length(), 1.0)
            && ok(p.v.length(), 1.0)
            && ok(p.n.length(), 1.0)
            && ok(p.u.dot(p.v), 0.0)
            && ok(p.v.dot(p.n), 0.0)
            && ok(p.n.dot(p.u), 0.0)
            && ok(p.u.cross(p.v).dot(p.n), 1.0)
    }

    #[test]
    fn path_round_trips_through_text() {
        let path = CameraPath::new(vec![
            key([4.0, 4.0, 4.0], [0.0, 0.0, 0.0], 30.0),
            key([0.1, 1.0 / 3.0, -7.25e-3], [1.0, 2.0, 3.0], 45.5),
            KeyFrame {
                eye: DVec3::new(-1e10, 2.0, 3.0),
                look: DVec3::new(0.0, 0.0, 1e-300),
                up: DVec3::new(0.3, 0.9, -0.1),
                view_angle: 179.0,
            },
        ])
        .unwrap();
        let text = path.to_text();
        let back = CameraPath::parse(&text).unwrap();
        assert_eq!(back, path);
        assert_eq!(back.to_text(), text);
    }

    #[test]
    fn camera_snapshot_round_trips() {
        let mut cam = Camera::default();
        cam.set(DVec3::new(4.0, 4.0, 4.0), DVec3::ZERO, DVec3::Y);
        cam.roll(17.0);
        cam.yaw(-33.0);
        cam.slide(0.3, -0.2, 1.1);
        let path = CameraPath::parse(&key_line(&KeyFrame::from_camera(&cam))).unwrap();
        let back = path.sample(0.0).apply(&Camera::default());
        for (a, b) in [
            (back.eye, cam.eye),
            (back.u, cam.u),
            (back.v, cam.v),
            (back.n, cam.n),
        ] {
            assert!((a - b).length() < 1e-12, "{a} vs {b}");
        }
    }

    #[test]
    fn comments_blank_lines_and_errors() {
        let text = "# a flight\n\n4 4 4  0 0 0  0 1 0  30  # start\n  1 1 1 0 0 0 0 1 0 40\n";
        let p = CameraPath::parse(text).unwrap();
        assert_eq!(p.keys().len(), 2);
        assert_eq!(p.keys()[1].view_angle, 40.0);
        let e = CameraPath::parse("1 2 3\n").unwrap_err();
        assert_eq!(e.line, 1);
        let e = CameraPath::parse("# x\n1 1 1 0 0 0 0 1 0 zz\n").unwrap_err();
        assert_eq!(e.line, 2);
        assert!(e.message.contains("zz"));
        // look = eye, up along the view direction, bad angle, empty.
        assert!(CameraPath::parse("1 1 1 1 1 1 0 1 0 30").is_err());
        assert!(CameraPath::parse("0 5 0 0 0 0 0 1 0 30").is_err());
        assert!(CameraPath::parse("4 4 4 0 0 0 0 1 0 180").is_err());
        assert!(CameraPath::parse("1 1 1 0 0 0 0 1 0 nan").is_err());
        assert!(CameraPath::parse("# nothing\n").is_err());
    }

    #[test]
    fn sample_hits_key_frames_and_stays_orthonormal() {
        let keys = vec![
            key([4.0, 4.0, 4.0], [0.0, 0.0, 0.0], 30.0),
            key([-4.0, 2.0, 4.0], [0.0, 1.0, 0.0], 40.0),
            key([-4.0, 1.0, -4.0], [0.0, 0.0, 0.0], 20.0),
            key([5.0, -3.0, -1.0], [1.0, 0.0, 0.0], 60.0),
        ];
        let path = CameraPath::new(keys.clone()).unwrap();
        for (i, k) in keys.iter().enumerate() {
            let want = k.pose().unwrap();
            if i == 0 || i == 3 {
                // The ends are the keys exactly.
                assert_eq!(path.sample(i as f64 / 3.0), want);
            }
            let got = path.sample(i as f64 / 3.0);
            assert!((got.eye - want.eye).length() < 1e-9);
            assert!((got.n - want.n).length() < 1e-9);
            assert!((got.u - want.u).length() < 1e-9);
            assert!((got.view_angle - want.view_angle).abs() < 1e-9);
        }
        for i in 0..=1000 {
            let p = path.sample(i as f64 / 1000.0);
            assert!(orthonormal(&p), "t = {}", i as f64 / 1000.0);
        }
        // Halfway through the first segment the view angle is the mean.
        assert!((path.sample(1.0 / 6.0).view_angle - 35.0).abs() < 1e-9);
        // Out-of-range t clamps.
        assert_eq!(path.sample(-1.0), path.sample(0.0));
        assert_eq!(path.sample(2.0), path.sample(1.0));
    }

    #[test]
    fn motion_is_smooth() {
        // Catmull-Rom is C1: no jump in the eye's velocity at a key frame.
        let path = CameraPath::new(vec![
            key([4.0, 0.0, 0.0], [0.0, 0.0, 0.0], 30.0),
            key([0.0, 0.0, 4.0], [0.0, 0.0, 0.0], 30.0),
            key([-4.0, 1.0, 0.0], [0.0, 0.0, 0.0], 30.0),
        ])
        .unwrap();
        let h = 1e-6;
        let before = (path.sample(0.5).eye - path.sample(0.5 - h).eye) / h;
        let after = (path.sample(0.5 + h).eye - path.sample(0.5).eye) / h;
        assert!((before - after).length() < 1e-3 * before.length());
        // Slerp turns at a constant rate within a segment.
        let q0 = path.sample(0.0).rotation();
        let qa = path.sample(0.125).rotation();
        let qb = path.sample(0.25).rotation();
        assert!((q0.angle_between(qa) - qa.angle_between(qb)).abs() < 1e-9);
    }

    #[test]
    fn slerp_takes_the_short_way() {
        // Yaw +170° and −170°: halfway is 180° (20° of turning), not 0°.
        let mut a = Camera::default();
        let mut b = a;
        a.yaw(170.0);
        b.yaw(-170.0);
        let path =
            CameraPath::new(vec![KeyFrame::from_camera(&a), KeyFrame::from_camera(&b)]).unwrap();
        let mut c = Camera::default();
        c.yaw(180.0);
        assert!((path.sample(0.5).n - c.n).length() < 1e-9);
        assert!((path.sample(0.5).u - c.u).length() < 1e-9);
    }

    #[test]
    fn depth_range_follows_the_eye() {
        let mut scene = Scene::default();
        assert!(automatic_depth_range(&scene).is_some());
        let (c, r) = scene.bounding_sphere();
        // At the automatic camera's eye it is that camera's near and far.
        let auto = scene.camera(4.0 / 3.0);
        let mut cam = auto;
        fit_depth_range(&mut cam, c, r);
        match (cam.projection, auto.projection) {
            (
                Projection::Perspective { near, far, .. },
                Projection::Perspective {
                    near: n0, far: f0, ..
                },
            ) => assert!((near - n0).abs() < 1e-12 && (far - f0).abs() < 1e-12),
            _ => panic!("perspective expected"),
        }
        // Nearer, near and far come nearer; inside the sphere near stays > 0.
        cam.eye = c + DVec3::new(0.0, 0.0, 3.0 * r);
        fit_depth_range(&mut cam, c, r);
        match cam.projection {
            Projection::Perspective { near, far, .. } => {
                assert!((near - 1.9 * r).abs() < 1e-12 && (far - 4.1 * r).abs() < 1e-12)
            }
            _ => panic!(),
        }
        cam.eye = c;
        fit_depth_range(&mut cam, c, r);
        match cam.projection {
            Projection::Perspective { near, far, .. } => assert!(near > 0.0 && far > near),
            _ => panic!(),
        }
        scene.camera.set = Some((DVec3::ONE, DVec3::ZERO, DVec3::Y));
        assert!(automatic_depth_range(&scene).is_none());
    }

    #[test]
    fn orbit_keeps_the_sphere_in_view() {
        let c = DVec3::new(1.0, 2.0, 3.0);
        let orbit = Orbit::around(c, 2.0, 30.0, 4.0 / 3.0);
        let first = orbit.sample(0.0);
        // Starts where the automatic camera stands.
        let dir = DVec3::new(2.3, 1.3, 2.0).normalize();
        assert!(((first.eye - c).normalize() - dir).length() < 1e-9);
        for i in 0..100 {
            let p = orbit.sample(i as f64 / 100.0);
            assert!(orthonormal(&p));
            assert!(((p.eye - c).length() - orbit.distance).abs() < 1e-9);
            // Looks at the center.
            assert!(((c - p.eye).normalize() + p.n).length() < 1e-9);
            // The sphere fits in the vertical field of view.
            assert!(2.0 / orbit.distance <= (15f64).to_radians().sin() + 1e-12);
        }
        // A full turn comes back.
        assert!((orbit.sample(1.0).eye - first.eye).length() < 1e-9);
        assert!((orbit.sample(0.5).eye - first.eye).length() > 1.0);
    }
}
