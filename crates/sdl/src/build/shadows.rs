//! Shadows: the scene-wide statements, `shadowReceiver` for the next shape,
//! and the budget of shadow-map texels checked after the last statement.

use tiler_scene::{Light, Shadows};

use super::{Args, Reader, Result};
use crate::statements::{self, ShadowOp};

impl Reader<'_> {
    pub(super) fn shadow(&mut self, op: ShadowOp, a: &Args) -> Result<()> {
        let s = &mut self.scene.settings;
        match op {
            ShadowOp::Shadows => {
                self.shadow_stmt = Some(a.stmt);
                s.shadows = statements::SHADOWS.nth(a.word(0));
            }
            ShadowOp::Receiver => self.receiver_next = true,
            ShadowOp::BufferSize => {
                s.shadow_buffer_size = a.f[0] as u32;
                self.shadow_stmt = Some(a.stmt);
            }
            ShadowOp::Bias => {
                self.check_range(a, 0, &statements::SHADOW_BIAS)?;
                self.scene.settings.shadow_bias = a.f[0] as f32;
            }
            ShadowOp::Softness => s.shadow_softness = a.f[0] as u32,
        }
        Ok(())
    }

    /// After the last statement: the depth maps of shadow buffers within
    /// their budget (reported at the last `shadows` or `shadowBufferSize`).
    pub(super) fn check_shadow_maps(&self) -> Result<()> {
        let settings = &self.scene.settings;
        if settings.shadows != Shadows::Buffer {
            return Ok(());
        }
        let maps: u64 = self.scene.lights.iter().map(shadow_map_count).sum();
        let size = u64::from(settings.shadow_buffer_size);
        let texels = maps * size * size;
        if texels > self.limits.shadow_texels {
            let at = self.shadow_stmt.unwrap_or(0);
            return Err(self.error(
                at,
                format!(
                    "shadow buffers of {size}x{size} for {} lights make {maps} depth maps of \
                     {texels} texels in all: more than the budget of {} (lower 'shadowBufferSize' \
                     or use fewer lights)",
                    self.scene.lights.len(),
                    self.limits.shadow_texels
                ),
                format!("at most {} shadow-map texels", self.limits.shadow_texels),
                format!("{texels} texels"),
            ));
        }
        Ok(())
    }
}

/// How many shadow-buffer depth maps a light gets (as the renderer makes
/// them): one for a directional light or a spotlight of at most 80°, six
/// otherwise (a `cameraLight` too: its maps are made from its place for
/// the frame's camera).
fn shadow_map_count(light: &Light) -> u64 {
    if light.is_directional() || (light.is_spot() && light.spot_cutoff <= 80.0) {
        1
    } else {
        6
    }
}
