//! Lights: `light`, `directionalLight`, `cameraLight` add one; the other
//! statements change the most recent (`GL_AMBIENT` … `GL_SPOT_*`,
//! attenuation).

use tiler_scene::Light;

use super::{v3, Args, Reader, Result};
use crate::statements::{self, LightOp};

impl Reader<'_> {
    pub(super) fn light_statement(&mut self, op: LightOp, a: &Args) -> Result<()> {
        let f = &a.f;
        match op {
            LightOp::Point => {
                let light = Light::point(v3(&f[0..3]), v3(&f[3..6]));
                self.scene.lights.push(light);
            }
            LightOp::Directional => {
                if f[0..3].iter().all(|&x| x == 0.0) {
                    return Err(self.bad(
                        a.tok[0],
                        "directionalLight: the direction is the zero vector",
                        "a nonzero direction",
                    ));
                }
                let light = Light::directional(v3(&f[0..3]), v3(&f[3..6]));
                self.scene.lights.push(light);
            }
            LightOp::AtCamera => self.scene.lights.push(Light::at_camera(v3(f))),
            LightOp::Ambient => self.light(a)?.ambient = v3(f),
            LightOp::Diffuse => self.light(a)?.diffuse = v3(f),
            LightOp::Specular => self.light(a)?.specular = v3(f),
            LightOp::Spot => self.spot(a)?,
            LightOp::Attenuation => {
                for i in 0..3 {
                    self.check_range(a, i, &statements::ATTENUATION)?;
                }
                if f.iter().all(|&x| x == 0.0) {
                    return Err(self.error(
                        a.stmt,
                        "attenuation: all coefficients are zero",
                        "kc, kl, kq not all zero",
                        "0 0 0",
                    ));
                }
                self.light(a)?.attenuation = [f[0] as f32, f[1] as f32, f[2] as f32];
            }
        }
        Ok(())
    }

    /// `spot dx dy dz cutoff exponent`: the most recent light, a point
    /// light, becomes a spotlight.
    fn spot(&mut self, a: &Args) -> Result<()> {
        let f = &a.f;
        if self.light(a)?.is_directional() {
            return Err(self.error(
                a.stmt,
                "spot: the most recent light is a directionalLight; spotlights must be point \
                 lights",
                "a preceding light or cameraLight",
                "a directionalLight",
            ));
        }
        self.check_range(a, 3, &statements::SPOT_CUTOFF)?;
        self.check_range(a, 4, &statements::SPOT_EXPONENT)?;
        if f[0..3].iter().all(|&x| x == 0.0) {
            return Err(self.bad(
                a.tok[0],
                "spot: the direction is the zero vector",
                "a nonzero direction",
            ));
        }
        let light = self.light(a)?;
        light.spot_direction = v3(&f[0..3]);
        light.spot_cutoff = f[3] as f32;
        light.spot_exponent = f[4] as f32;
        Ok(())
    }

    fn light(&mut self, a: &Args) -> Result<&mut Light> {
        if self.scene.lights.is_empty() {
            let kw = self.kw(a.stmt).to_string();
            return Err(self.error(
                a.stmt,
                format!("'{kw}' needs a preceding light, directionalLight or cameraLight"),
                "a preceding light",
                "no light",
            ));
        }
        Ok(self.scene.lights.last_mut().expect("checked above"))
    }
}
