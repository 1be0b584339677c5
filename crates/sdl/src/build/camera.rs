//! The camera's statements: `camera`, `cameraShape`, `cameraOrtho` (scene-wide,
//! the last one wins) and the moves `slide`, `roll`, `pitch`, `yaw`, kept in
//! file order after the last `camera`.

use tiler_scene::{CameraMove, ProjectionSpec};

use super::{d3, Args, Reader, Result};
use crate::statements::{self, CameraOp};

impl Reader<'_> {
    pub(super) fn camera(&mut self, op: CameraOp, a: &Args) -> Result<()> {
        let f = &a.f;
        match op {
            CameraOp::Set => {
                let (eye, look, up) = (d3(&f[0..3]), d3(&f[3..6]), d3(&f[6..9]));
                if (eye - look).length() == 0.0 || up.cross(eye - look).length() == 0.0 {
                    return Err(self.error(
                        a.stmt,
                        "camera: eye equals look, or up is parallel to the view direction",
                        "eye ≠ look and up not parallel to eye − look",
                        "a degenerate camera",
                    ));
                }
                self.scene.camera.set = Some((eye, look, up));
                self.scene.camera.moves.clear();
            }
            CameraOp::Shape => {
                self.check_range(a, 0, &statements::VIEW_ANGLE)?;
                if !(f[1] > 0.0 && f[2] > f[1]) {
                    return Err(self.bad(
                        a.tok[1],
                        format!(
                            "cameraShape: need 0 < nearDist < farDist, got {} and {}",
                            f[1], f[2]
                        ),
                        "0 < nearDist < farDist",
                    ));
                }
                self.scene.camera.projection = ProjectionSpec::Perspective {
                    view_angle: f[0],
                    near_far: Some((f[1], f[2])),
                };
            }
            CameraOp::Ortho => {
                if f[0] == f[1] || f[2] == f[3] || f[4] == f[5] {
                    return Err(self.error(
                        a.stmt,
                        "cameraOrtho: need left != right, bottom != top, near != far (glOrtho)",
                        "left ≠ right, bottom ≠ top, near ≠ far",
                        "an empty view volume",
                    ));
                }
                self.scene.camera.projection = ProjectionSpec::Ortho {
                    left: f[0],
                    right: f[1],
                    bottom: f[2],
                    top: f[3],
                    near: f[4],
                    far: f[5],
                };
            }
            CameraOp::Slide => self
                .scene
                .camera
                .moves
                .push(CameraMove::Slide(f[0], f[1], f[2])),
            CameraOp::Roll => self.scene.camera.moves.push(CameraMove::Roll(f[0])),
            CameraOp::Pitch => self.scene.camera.moves.push(CameraMove::Pitch(f[0])),
            CameraOp::Yaw => self.scene.camera.moves.push(CameraMove::Yaw(f[0])),
            CameraOp::Move => {
                return Err(self.bad(
                    a.stmt,
                    "'cameraMove' was replaced by the statements 'slide du dv dn', 'roll deg', \
                     'pitch deg' and 'yaw deg'",
                    "slide, roll, pitch or yaw",
                ))
            }
        }
        Ok(())
    }
}
