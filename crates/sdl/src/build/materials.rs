//! The current material: its colors and shininess on the faces
//! `materialFace` chose, `defaultMaterials`, Hill's ray-tracer fields.

use tiler_scene::{Material, MaterialPair, RayTraceFields};

use super::{v3, Args, Reader, Result};
use crate::statements::{self, MaterialOp};

impl Reader<'_> {
    pub(super) fn material_statement(&mut self, op: MaterialOp, a: &Args) -> Result<()> {
        let f = &a.f;
        match op {
            MaterialOp::Ambient => self.set_material(|m| m.ambient = v3(f)),
            MaterialOp::Diffuse => self.set_material(|m| m.diffuse = v3(f)),
            MaterialOp::Specular => self.set_material(|m| m.specular = v3(f)),
            MaterialOp::Emissive => self.set_material(|m| m.emission = v3(f)),
            MaterialOp::SpecularExponent => {
                self.check_range(a, 0, &statements::SPECULAR_EXPONENT)?;
                self.set_material(|m| m.shininess = f[0] as f32);
            }
            MaterialOp::Face => (self.front, self.back) = statements::MATERIAL_FACE.nth(a.word(0)),
            MaterialOp::Defaults => {
                self.material = MaterialPair::default();
                self.params.clear();
                self.ray = RayTraceFields::default();
            }
            MaterialOp::Reflectivity => {
                self.check_range(a, 0, &statements::REFLECTIVITY)?;
                self.ray.reflectivity = f[0] as f32;
            }
            MaterialOp::Transparency => self.ray.transparency = f[0] as f32,
            MaterialOp::SpeedOfLight => self.ray.speed_of_light = f[0] as f32,
            MaterialOp::SpecularFraction => self.ray.specular_fraction = f[0] as f32,
            MaterialOp::SurfaceRoughness => self.ray.surface_roughness = f[0] as f32,
        }
        Ok(())
    }

    fn set_material(&mut self, change: impl Fn(&mut Material)) {
        if self.front {
            change(&mut self.material.front);
        }
        if self.back {
            change(&mut self.material.back);
        }
    }
}
