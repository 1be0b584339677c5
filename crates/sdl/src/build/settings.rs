//! Scene-wide state (`background` … `cullBackFaces`, Hill's ray-tracer
//! settings: the last one wins) and `tessellation` (current state).

use super::{v3, Args, Reader, Result};
use crate::statements::{self, SettingOp};

impl Reader<'_> {
    pub(super) fn setting(&mut self, op: SettingOp, a: &Args) -> Result<()> {
        let f = &a.f;
        let s = &mut self.scene.settings;
        match op {
            SettingOp::Background => s.background = v3(f),
            SettingOp::GlobalAmbient => s.global_ambient = v3(f),
            SettingOp::LocalViewer => s.local_viewer = a.flag(0),
            SettingOp::TwoSided => s.two_sided = a.flag(0),
            SettingOp::Shading => s.shade_model = statements::SHADING.nth(a.word(0)),
            SettingOp::SpecularModel => {
                s.specular_model = statements::SPECULAR_MODEL.nth(a.word(0))
            }
            SettingOp::DrawMode => s.draw_mode = statements::DRAW_MODE.nth(a.word(0)),
            SettingOp::CullBackFaces => s.cull_back_faces = a.flag(0),
            SettingOp::Tessellation => (self.slices, self.stacks) = (f[0] as u32, f[1] as u32),
            SettingOp::MaxRecursionDepth => s.max_recursion_depth = f[0] as i32,
            SettingOp::MinReflectivity => s.min_reflectivity = f[0] as f32,
            SettingOp::MinTransparency => s.min_transparency = f[0] as f32,
        }
        Ok(())
    }
}
