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

/// x^f for the cosines of the equation: x clamped to [0, 1], f ≥ 0, with
/// 0^0 = 1 as OpenGL has it. exp2(f·log2 x) with polynomial log2 and exp2
/// (absolute error below 1e-6, far under the 1/255 of the picture), about
/// four times faster than libm's `powf` in the per-pixel loop.
#[inline]
pub fn pow01(x: f32, f: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    if f == 0.0 {
        return 1.0;
    }
    if x == 0.0 {
        return 0.0;
    }
    if x == 1.0 {
        return 1.0;
    }
    exp2(f * log2(x))
}

/// log2 of a positive, finite, normal x.
#[inline]
fn log2(x: f32) -> f32 {
    let (mut e, mut m) = exponent_mantissa(x);
    // Mantissa in [sqrt(1/2), sqrt(2)) for a symmetric range.
    if m > std::f32::consts::SQRT_2 {
        m *= 0.5;
        e += 1;
    }
    log2_series(e, m)
}

/// (e, m) with x = 2^e · m and m in [1, 2), for a positive, finite,
/// normal x (read off its bits).
#[inline(always)]
pub(crate) fn exponent_mantissa(x: f32) -> (i32, f32) {
    let bits = x.to_bits();
    let e = ((bits >> 23) & 0xff) as i32 - 127;
    (e, f32::from_bits((bits & 0x007f_ffff) | 0x3f80_0000))
}

/// log2(2^e · m) for m in [sqrt(1/2), sqrt(2)): e + log2(m), log2(m) =
/// 2/ln2 · atanh(z), z = (m − 1)/(m + 1), |z| ≤ 0.1716, by its series. The
/// arithmetic of `log2`, shared with the lanes' `pow01` (`lanes`).
#[inline(always)]
pub(crate) fn log2_series(e: i32, m: f32) -> f32 {
    let z = (m - 1.0) / (m + 1.0);
    let z2 = z * z;
    let series =
        z * (2.0 + z2 * (2.0 / 3.0 + z2 * (2.0 / 5.0 + z2 * (2.0 / 7.0 + z2 * (2.0 / 9.0)))));
    e as f32 + series * std::f32::consts::LOG2_E
}

/// 2^y for y ≤ 0 (underflows to 0 below −126).
#[inline]
fn exp2(y: f32) -> f32 {
    if y < -126.0 {
        return 0.0;
    }
    // floor without a libm call: truncate, then step down for negatives.
    let k = y as i32;
    let k = if (k as f32) > y { k - 1 } else { k };
    exp2_poly(k, y - k as f32)
}

/// 2^(k + t) for an integer k in [−126, 0] and t in [0, 1): 2^t = e^(t ln2)
/// by its Taylor series to degree 7 (error < 1e-7 on [0, 1)), times 2^k
/// made from its bits. The arithmetic of `exp2`, shared with the lanes'
/// `pow01` (`lanes`).
#[inline(always)]
pub(crate) fn exp2_poly(k: i32, t: f32) -> f32 {
    let u = t * std::f32::consts::LN_2;
    let p = 1.0
        + u * (1.0
            + u * (0.5
                + u * (1.0 / 6.0
                    + u * (1.0 / 24.0
                        + u * (1.0 / 120.0 + u * (1.0 / 720.0 + u * (1.0 / 5040.0)))))));
    p * f32::from_bits(((k + 127) as u32) << 23)
}

/// The factors for one light at eye-space point `pos` (homogeneous) with
/// unit normal `m`.
#[inline]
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
                pow01(c, light.spot_exponent)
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
        pow01(cos, material.shininess)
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

/// A per-light gate on the equation: how much of each light's diffuse and
/// specular reaches the point (its shadow test).
///
/// An ungated sum ([`Ungated`]) adds each light as ambient + diffuse +
/// specular. A gated one adds the light's ambient, then — only where its
/// diffuse or specular is not zero — asks the gate, and adds them scaled by
/// the fraction it gives, or leaves them out where it gives `None` (a gate
/// that keeps them for later, as the per-vertex terms under shadow buffers
/// do). The two orders of addition round differently, so [`Gate::GATED`]
/// chooses one at compile time, and a picture keeps its bits.
pub trait Gate {
    /// Whether the sum asks the gate (the gated order of additions).
    const GATED: bool;
    /// The fraction (0 to 1) of light `i`'s diffuse and specular `t` that
    /// reaches eye-space point `p`, or `None` to leave them out of the sum.
    fn gate(&mut self, i: usize, p: Vec3, t: &LightTerms) -> Option<f32>;
}

/// The equation without shadows: every light reaches every point.
#[derive(Clone, Copy, Debug, Default)]
pub struct Ungated;

impl Gate for Ungated {
    const GATED: bool = false;
    #[inline(always)]
    fn gate(&mut self, _: usize, _: Vec3, _: &LightTerms) -> Option<f32> {
        Some(1.0)
    }
}

/// The eye-space point of a homogeneous position (finite, or the direction
/// itself at infinity).
#[inline]
pub fn point(pos: Vec4) -> Vec3 {
    if pos.w != 0.0 {
        pos.truncate() / pos.w
    } else {
        pos.truncate()
    }
}

/// The whole equation at one point, unclamped, summed once for every
/// caller: with `SEPARATE`, split as `GL_SEPARATE_SPECULAR_COLOR` splits
/// it — (emission + ambient + diffuse terms, specular terms) — else (the
/// whole sum, zero); each light's diffuse and specular gated by `gate`.
#[inline]
pub fn sum<const SEPARATE: bool, G: Gate>(
    state: &LightingState,
    material: &Material,
    pos: Vec4,
    m: Vec3,
    mut gate: G,
) -> (Vec3, Vec3) {
    let mut primary = base_color(state, material);
    let mut secondary = Vec3::ZERO;
    let p = if G::GATED { point(pos) } else { Vec3::ZERO };
    for (i, light) in state.lights.iter().enumerate() {
        let t = light_terms(state, light, material, pos, m);
        match (G::GATED, SEPARATE) {
            (false, false) => primary += t.ambient + t.diffuse + t.specular,
            (false, true) => {
                primary += t.ambient + t.diffuse;
                secondary += t.specular;
            }
            (true, false) => {
                primary += t.ambient;
                let ds = t.diffuse + t.specular;
                if ds != Vec3::ZERO {
                    if let Some(v) = gate.gate(i, p, &t) {
                        primary += ds * v;
                    }
                }
            }
            (true, true) => {
                primary += t.ambient;
                if t.diffuse != Vec3::ZERO || t.specular != Vec3::ZERO {
                    if let Some(v) = gate.gate(i, p, &t) {
                        primary += t.diffuse * v;
                        secondary += t.specular * v;
                    }
                }
            }
        }
    }
    (primary, secondary)
}

/// The whole equation, unclamped: [`sum`] ungated.
#[inline]
pub fn shade(state: &LightingState, material: &Material, pos: Vec4, m: Vec3) -> Vec3 {
    sum::<false, _>(state, material, pos, m, Ungated).0
}

/// The equation split as `GL_SEPARATE_SPECULAR_COLOR` does: (primary,
/// secondary) = (emission + ambient + diffuse terms, specular terms), both
/// unclamped — [`sum`] ungated.
#[inline]
pub fn shade_separate(
    state: &LightingState,
    material: &Material,
    pos: Vec4,
    m: Vec3,
) -> (Vec3, Vec3) {
    sum::<true, _>(state, material, pos, m, Ungated)
}

/// Colors are clamped to [0, 1] after lighting, as OpenGL does.
pub fn clamp_color(c: Vec3) -> Vec3 {
    c.clamp(Vec3::ZERO, Vec3::ONE)
}

/// One channel of [`clamp_color`]: glam's `max` then `min`, as the
/// comparisons they are (NaN becomes 0), in a form loops vectorize.
#[inline(always)]
pub fn clamp_channel(v: f32) -> f32 {
    let v = if v > 0.0 { v } else { 0.0 };
    if v < 1.0 {
        v
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pow01_agrees_with_powf() {
        // Colors need absolute accuracy (1/255); relative accuracy matters
        // only where the value is large enough to show.
        let (mut worst_abs, mut worst_rel) = (0.0f64, 0.0f64);
        for i in 0..=2000 {
            let x = i as f32 / 2000.0;
            for f in [0.0f32, 0.5, 1.0, 2.0, 4.0, 10.0, 17.5, 50.0, 128.0, 300.0] {
                let want = (x as f64).powf(f as f64);
                let got = pow01(x, f) as f64;
                worst_abs = worst_abs.max((got - want).abs());
                if want > 1e-3 {
                    worst_rel = worst_rel.max((got - want).abs() / want);
                }
            }
        }
        assert!(worst_abs < 1e-6, "worst absolute error {worst_abs}");
        assert!(worst_rel < 2e-6, "worst relative error {worst_rel}");
        assert_eq!(pow01(0.0, 0.0), 1.0);
        assert_eq!(pow01(0.0, 3.0), 0.0);
        assert_eq!(pow01(1.0, 77.0), 1.0);
    }
}
