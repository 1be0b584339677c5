//! The CT and its stack: `translate`, `rotate`, `scale` post-multiply the CT
//! (as `glTranslate/glRotate/glScale`); `push` and `pop` save only the CT.
//! A zero scale factor is legal, as in OpenGL: it flattens the shapes after
//! it (their normals then follow OpenGL's rule for a singular modelview,
//! which the renderer applies).

use glam::{DMat4, DVec3};

use super::{d3, Args, Reader, Result};
use crate::statements::TransformOp;

impl Reader<'_> {
    pub(super) fn transform(&mut self, op: TransformOp, a: &Args) -> Result<()> {
        let f = &a.f;
        match op {
            TransformOp::Translate => self.ct *= DMat4::from_translation(d3(f)),
            TransformOp::Rotate => {
                let axis = d3(&f[1..4]);
                if axis == DVec3::ZERO {
                    return Err(self.bad(
                        a.tok[1],
                        "rotate: the axis is the zero vector",
                        "a nonzero axis",
                    ));
                }
                self.ct *= DMat4::from_axis_angle(axis.normalize(), f[0].to_radians());
            }
            // A zero factor is legal, as for glScale: the shape is flattened.
            TransformOp::Scale => self.ct *= DMat4::from_scale(d3(f)),
            TransformOp::Push => self.stack.push(self.ct),
            TransformOp::Pop => match self.stack.pop() {
                Some(m) => self.ct = m,
                None => {
                    return Err(self.error(
                        a.stmt,
                        "pop without a matching push (the stack holds only the current \
                         transformation)",
                        "a preceding push",
                        "pop",
                    ))
                }
            },
            TransformOp::Identity => self.ct = DMat4::IDENTITY,
        }
        Ok(())
    }
}
