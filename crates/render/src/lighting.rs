//! The shading model, once: OpenGL's lighting equation (the unit's §4.1.5–
//! §4.1.8), evaluated in eye coordinates.
//!
//! color = emission + ambient·globalAmbient
//!       + Σ_i att_i · spot_i · (ambient·lightAmbient_i
//!                               + diffuse·lightDiffuse_i · lambert
//!                               + specular·lightSpecular_i · phong^f)
//!
//! lambert = max(0, s·m); phong = max(0, h·m) with h = s + v (Blinn, OpenGL)
//! or max(0, r·v) with r = −s + 2(s·m)m (the unit's mirror direction); the
//! specular term only where s·m > 0. v = (0, 0, 1) unless the viewer is
//! local. att = 1/(kc + kl·d + kq·d²) for local sources; spot = (−s·d̂)^ε
//! inside the cone, 0 outside. Vertices at infinity (w = 0) follow OpenGL's
//! homogeneous rules: s = −D, d = ∞. The result is not clamped here.

use glam::{Vec3, Vec4};
use tiler_scene::{Material, SpecularModel};

use crate::state::{EyeLight, LightingState};

/// The per-light factors of the equation at one point, for `probe`-style
/// inspection and for shadow gating.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LightTerms {
    /// Unit vector from the point to the light (the unit's s).
    pub s: Vec3,
    pub lambert: f32,
    /// phong^f (0 where s·m ≤ 0).
    pub specular_power: f32,
    pub attenuation: f32,
    pub spot: f32,
    /// att·spot·ambient·lightAmbient.
    pub ambient: Vec3,
    /// att·spot·(diffuse + specular) contributions.
    pub diffuse: Vec3,
    pub specular: Vec3,
}

/// The factors for one light at eye-space point `pos` (homogeneous) with
/// unit normal `m`.
pub fn light_terms(
    state: &LightingState,
    light: &EyeLight,
    material: &Material,
    pos: Vec4,
    m: Vec3,
) -> LightTerms {
    let finite = pos.w != 0.0;
    let p = if finite {
        pos.truncate() / pos.w
    } else {
        pos.truncate()
    };
    let (s, attenuation) = if light.position.w == 0.0 {
        (light.direction_unit, 1.0)
    } else if finite {
        let d = light.position.truncate() / light.position.w - p;
        let dist = d.length();
        let [kc, kl, kq] = light.attenuation;
        let s = if dist > 0.0 { d / dist } else { Vec3::ZERO };
        (s, 1.0 / (kc + kl * dist + kq * dist * dist))
    } else {
        let [kc, kl, kq] = light.attenuation;
        let att = if kl == 0.0 && kq == 0.0 {
            1.0 / kc
        } else {
            0.0
        };
        (-p.normalize_or_zero(), att)
    };
    let spot = match light.spot_cos_cutoff {
        None => 1.0,
        Some(cos_cutoff) => {
            let c = (-s).dot(light.spot_direction);
            if c < cos_cutoff {
                0.0
            } else {
                c.max(0.0).powf(light.spot_exponent)
            }
        }
    };
    let k = attenuation * spot;
    let ndotl = m.dot(s);
    let lambert = ndotl.max(0.0);
    let specular_power = if ndotl > 0.0 {
        let v = if !state.local_viewer {
            Vec3::Z
        } else if finite {
            (-p).normalize_or_zero()
        } else {
            -p.normalize_or_zero()
        };
        let cos = match state.specular_model {
            SpecularModel::Blinn => m.dot((s + v).normalize_or_zero()),
            SpecularModel::Mirror => (-s + 2.0 * ndotl * m).dot(v),
        };
        cos.max(0.0).powf(material.shininess)
    } else {
        0.0
    };
    LightTerms {
        s,
        lambert,
        specular_power,
        attenuation,
        spot,
        ambient: k * material.ambient * light.ambient,
        diffuse: k * lambert * material.diffuse * light.diffuse,
        specular: k * specular_power * material.specular * light.specular,
    }
}

/// emission + ambient·globalAmbient: the part of the color no light gives.
pub fn base_color(state: &LightingState, material: &Material) -> Vec3 {
    material.emission + material.ambient * state.global_ambient
}

/// The whole equation, unclamped.
pub fn shade(state: &LightingState, material: &Material, pos: Vec4, m: Vec3) -> Vec3 {
    let mut c = base_color(state, material);
    for light in &state.lights {
        let t = light_terms(state, light, material, pos, m);
        c += t.ambient + t.diffuse + t.specular;
    }
    c
}

/// Colors are clamped to [0, 1] after lighting, as OpenGL does.
pub fn clamp_color(c: Vec3) -> Vec3 {
    c.clamp(Vec3::ZERO, Vec3::ONE)
}
