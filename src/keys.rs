//! The keys of `tiler view`: which key does what to the camera (§4.5.1's
//! `myKeyboard`), kept apart from the window so that it is tested without
//! one and compiled in every build.
//!
//! The unit's keys are letters, taken with or without Shift; Ctrl reverses
//! them (the unit's `'F'-64`). One difference from the unit's code: its `F`
//! does `slide(0, 0, 0.2)`, which moves the eye along +n, *away* from what it
//! sees (the camera looks along −n); here `F` slides toward the view,
//! `slide(0, 0, -0.2)`, as the unit's text says ("pressing f will slide the
//! camera forward"). Its `P` (`pitch(-1)`, the nose up) is kept as written.

/// Distance of one slide step, world units (the unit's 0.2).
pub const SLIDE_STEP: f64 = 0.2;
/// Angle of one turn step, degrees (the unit's 1°).
pub const TURN_STEP: f64 = 1.0;
/// Degrees of look per pixel of mouse drag.
pub const DRAG_DEGREES_PER_PIXEL: f64 = 0.2;

/// A key, independent of the window library.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Key {
    /// A letter, digit or symbol key, as its unshifted lower-case character.
    Char(char),
    Up,
    Down,
    Left,
    Right,
    Space,
    Escape,
    Home,
}

/// Modifier keys held with a key.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Modifiers {
    pub ctrl: bool,
    pub shift: bool,
}

/// One of the unit's camera moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Move {
    Slide(f64, f64, f64),
    Roll(f64),
    Pitch(f64),
    Yaw(f64),
}

impl Move {
    pub fn apply(self, cam: &mut tiler_scene::Camera) {
        match self {
            Move::Slide(du, dv, dn) => cam.slide(du, dv, dn),
            Move::Roll(a) => cam.roll(a),
            Move::Pitch(a) => cam.pitch(a),
            Move::Yaw(a) => cam.yaw(a),
        }
    }
}

/// What a key asks for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Action {
    Camera(Move),
    /// Save a snapshot PNG of the current view.
    Snapshot,
    /// Append the camera as a key frame to the path file.
    Record,
    /// Back to the scene's own camera.
    Reset,
    Help,
    Quit,
}

/// The action of a key press, or `None` for a key that does nothing.
pub fn action(key: Key, mods: Modifiers) -> Option<Action> {
    let s = SLIDE_STEP;
    let a = TURN_STEP;
    // Ctrl reverses the unit's letter keys.
    let sign = if mods.ctrl { -1.0 } else { 1.0 };
    let m = |mv: Move| Some(Action::Camera(mv));
    match key {
        Key::Char('f') => m(Move::Slide(0.0, 0.0, -s * sign)),
        Key::Char('p') => m(Move::Pitch(-a * sign)),
        Key::Char('r') => m(Move::Roll(a * sign)),
        Key::Char('y') => m(Move::Yaw(-a * sign)),
        Key::Char('u') => m(Move::Slide(0.0, s * sign, 0.0)),
        // WASD without S (S is the snapshot): W forward (Ctrl-W back), A/D sideways.
        Key::Char('w') => m(Move::Slide(0.0, 0.0, -s * sign)),
        Key::Char('a') => m(Move::Slide(-s * sign, 0.0, 0.0)),
        Key::Char('d') => m(Move::Slide(s * sign, 0.0, 0.0)),
        Key::Up => m(Move::Slide(0.0, 0.0, -s)),
        Key::Down => m(Move::Slide(0.0, 0.0, s)),
        Key::Left => m(Move::Slide(-s, 0.0, 0.0)),
        Key::Right => m(Move::Slide(s, 0.0, 0.0)),
        Key::Char('s') if !mods.ctrl => Some(Action::Snapshot),
        Key::Space => Some(Action::Record),
        Key::Char('h') => Some(Action::Help),
        Key::Char('0') | Key::Home => Some(Action::Reset),
        Key::Escape => Some(Action::Quit),
        _ => None,
    }
}

/// The moves of a mouse drag by (dx, dy) pixels (y down): the view follows
/// the mouse — right turns right (yaw), down looks down (pitch).
pub fn drag(dx: f64, dy: f64) -> [Move; 2] {
    [
        Move::Yaw(dx * DRAG_DEGREES_PER_PIXEL),
        Move::Pitch(dy * DRAG_DEGREES_PER_PIXEL),
    ]
}

/// The help text that `H` prints.
pub const HELP: &str = "\
tiler view keys (letters with or without Shift; Ctrl reverses them):
  F / Ctrl-F     slide forward / back (0.2)
  U / Ctrl-U     slide up / down
  P / Ctrl-P     pitch up / down (1 degree)
  Y / Ctrl-Y     yaw left / right
  R / Ctrl-R     roll
  W / Ctrl-W     forward / back;  A, D  slide left, right
  arrows         forward, back, left, right
  mouse drag     look around (yaw and pitch)
  S              save a snapshot PNG (SCENE-NNN.png, never overwriting)
  Space          append the camera as a key frame to SCENE.path
  0 / Home       back to the scene's camera
  H              this help
  Esc            quit
The camera is printed after every key; the scene reloads when its file changes.";

/// The camera as one line of stdout (`camera eye X Y Z u … v … n …`).
pub fn camera_line(cam: &tiler_scene::Camera) -> String {
    let v = |p: tiler_scene::DVec3| format!("{:.6} {:.6} {:.6}", p.x, p.y, p.z);
    format!(
        "camera eye {} u {} v {} n {}",
        v(cam.eye),
        v(cam.u),
        v(cam.v),
        v(cam.n)
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use tiler_scene::{Camera, DVec3};

    fn press(cam: &mut Camera, key: Key, ctrl: bool) {
        let mods = Modifiers { ctrl, shift: false };
        match action(key, mods) {
            Some(Action::Camera(m)) => m.apply(cam),
            other => panic!("{key:?} gave {other:?}"),
        }
    }

    fn teapot_camera() -> Camera {
        let mut cam = Camera::default();
        cam.set(DVec3::new(4.0, 4.0, 4.0), DVec3::ZERO, DVec3::Y);
        cam
    }

    #[test]
    fn f_moves_toward_what_the_camera_sees() {
        let mut cam = teapot_camera();
        let before = cam.eye.length();
        press(&mut cam, Key::Char('f'), false);
        assert!((cam.eye.length() - (before - 0.2)).abs() < 1e-12);
        press(&mut cam, Key::Char('f'), true);
        assert!((cam.eye.length() - before).abs() < 1e-12);
        // Shift does not matter.
        let mods = Modifiers {
            ctrl: false,
            shift: true,
        };
        assert_eq!(
            action(Key::Char('f'), mods),
            action(Key::Char('f'), Modifiers::default())
        );
    }

    #[test]
    fn p_pitches_up_and_y_yaws_left() {
        let mut cam = teapot_camera();
        let look_before = -cam.n;
        press(&mut cam, Key::Char('p'), false);
        // Looking up: the view direction gains height.
        assert!((-cam.n).y > look_before.y);
        let mut cam = teapot_camera();
        let left = -cam.u;
        press(&mut cam, Key::Char('y'), false);
        // Turning left: the view direction moves toward −u.
        assert!((-cam.n).dot(left) > 0.0);
        let mut cam = teapot_camera();
        press(&mut cam, Key::Char('u'), false);
        assert!(cam.eye.y > 4.0);
        press(&mut cam, Key::Char('r'), false);
        press(&mut cam, Key::Char('r'), true);
        assert!((cam.u - teapot_camera().u).length() < 1e-12);
    }

    #[test]
    fn every_move_is_undone_by_its_ctrl_key() {
        for c in ['f', 'p', 'r', 'y', 'u', 'w', 'a', 'd'] {
            let mut cam = teapot_camera();
            press(&mut cam, Key::Char(c), false);
            assert!(cam != teapot_camera(), "{c}");
            press(&mut cam, Key::Char(c), true);
            let home = teapot_camera();
            for (a, b) in [(cam.eye, home.eye), (cam.u, home.u), (cam.n, home.n)] {
                assert!((a - b).length() < 1e-12, "{c}");
            }
        }
    }

    #[test]
    fn other_keys() {
        let none = Modifiers::default();
        assert_eq!(action(Key::Char('s'), none), Some(Action::Snapshot));
        assert_eq!(action(Key::Space, none), Some(Action::Record));
        assert_eq!(action(Key::Char('h'), none), Some(Action::Help));
        assert_eq!(action(Key::Escape, none), Some(Action::Quit));
        assert_eq!(action(Key::Home, none), Some(Action::Reset));
        assert_eq!(action(Key::Char('q'), none), None);
    }

    #[test]
    fn drag_right_turns_right() {
        let mut cam = teapot_camera();
        for m in drag(10.0, 0.0) {
            m.apply(&mut cam);
        }
        assert!((-cam.n).dot(teapot_camera().u) > 0.0);
    }

    #[test]
    fn camera_line_lists_the_frame() {
        let line = camera_line(&teapot_camera());
        let nums: Vec<f64> = line
            .split_whitespace()
            .filter_map(|w| w.parse().ok())
            .collect();
        assert_eq!(nums.len(), 12);
        assert_eq!(&nums[..3], &[4.0, 4.0, 4.0]);
        assert!(line.starts_with("camera eye "));
    }
}
