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

/// A light's and the material's values in the equation, read once per
/// light (in a loop over points, so that no load can alias its stores).
#[derive(Clone, Copy)]
pub(crate) struct LightConsts {
    /// The light's position divided by its w (a local light).
    pub lp: Vec3,
    /// The unit direction toward a directional light.
    pub du: Vec3,
    /// kc, kl, kq.
    pub att: [f32; 3],
    pub cos_cutoff: f32,
    pub spot_exponent: f32,
    pub sd: Vec3,
    pub la: Vec3,
    pub ld: Vec3,
    pub ls: Vec3,
    pub amb: Vec3,
    pub dif: Vec3,
    pub spe: Vec3,
    pub f: f32,
}

impl LightConsts {
    #[inline(always)]
    pub(crate) fn new(light: &EyeLight, material: &Material) -> LightConsts {
        LightConsts {
            lp: light.position.truncate() / light.position.w,
            du: light.direction_unit,
            att: light.attenuation,
            cos_cutoff: light.spot_cos_cutoff.unwrap_or(0.0),
            spot_exponent: light.spot_exponent,
            sd: light.spot_direction,
            la: light.ambient,
            ld: light.diffuse,
            ls: light.specular,
            amb: material.ambient,
            dif: material.diffuse,
            spe: material.specular,
            f: material.shininess,
        }
    }
}

/// How the equation evaluates its choices. At one point ([`OnePoint`]) a
/// choice is a branch, and the side not taken is not computed; in a loop
/// over points that the compiler vectorizes ([`Lanes`]) both sides are
/// computed and one selected. Both give the same values, so the same bits.
pub(crate) trait Eval {
    /// x^f, as [`pow01`] gives it.
    fn pow01(x: f32, f: f32) -> f32;
    /// `if c { a() } else { b }`.
    fn pick(c: bool, a: impl FnOnce() -> f32, b: f32) -> f32;
}

/// The equation at one point (branches).
pub(crate) struct OnePoint;

impl Eval for OnePoint {
    #[inline(always)]
    fn pow01(x: f32, f: f32) -> f32 {
        pow01(x, f)
    }
    #[inline(always)]
    fn pick(c: bool, a: impl FnOnce() -> f32, b: f32) -> f32 {
        if c {
            a()
        } else {
            b
        }
    }
}

/// The equation in a loop over lanes (selects).
pub(crate) struct Lanes;

impl Eval for Lanes {
    #[inline(always)]
    fn pow01(x: f32, f: f32) -> f32 {
        if f == 0.0 {
            1.0
        } else {
            pow01_select(x, f)
        }
    }
    #[inline(always)]
    fn pick(c: bool, a: impl FnOnce() -> f32, b: f32) -> f32 {
        let a = a();
        if c {
            a
        } else {
            b
        }
    }
}

/// [`pow01`] (f ≠ 0) without branches: the same operations as the scalar
/// function, with selects in place of its early returns (so that a loop of
/// it vectorizes).
#[inline(always)]
pub(crate) fn pow01_select(x: f32, f: f32) -> f32 {
    let xk = x.clamp(0.0, 1.0);
    // log2, as `log2` (on a safe input where xk is 0).
    let safe = if xk == 0.0 { 1.0 } else { xk };
    let (e0, m0) = exponent_mantissa(safe);
    let big = m0 > std::f32::consts::SQRT_2;
    let m = if big { m0 * 0.5 } else { m0 };
    let e = if big { e0 + 1 } else { e0 };
    let log = log2_series(e, m);
    // exp2, as `exp2`.
    let y = f * log;
    let under = y < -126.0;
    let ys = if under { 0.0 } else { y };
    // floor(ys) for ys in [−126, 0] without a float→int conversion:
    // round through 1.5·2^23, step down, read the integer off the bits.
    const BIG: f32 = 12_582_912.0;
    let rn = (ys + BIG) - BIG;
    let fl = if rn > ys { rn - 1.0 } else { rn };
    let kf = ((fl + BIG).to_bits() as i32) - 0x4b40_0000;
    let r = exp2_poly(kf, ys - fl);
    let r = if under { 0.0 } else { r };
    let r = if xk == 1.0 { 1.0 } else { r };
    if xk == 0.0 {
        0.0
    } else {
        r
    }
}

/// 1/|v| then v·(1/|v|) where that is finite and positive, else 0 (glam's
/// `normalize_or_zero`, component by component).
#[inline(always)]
pub fn normalize_or_zero1(x: f32, y: f32, z: f32) -> (f32, f32, f32) {
    let len = ((x * x) + (y * y) + (z * z)).sqrt();
    let rcp = 1.0 / len;
    let ok = rcp.is_finite() && rcp > 0.0;
    (
        if ok { x * rcp } else { 0.0 },
        if ok { y * rcp } else { 0.0 },
        if ok { z * rcp } else { 0.0 },
    )
}

/// The unit vector s from the finite point `p` toward a local light at
/// `lp`, and the light's attenuation 1/(kc + kl·d + kq·d²) there.
#[inline(always)]
pub(crate) fn toward(lp: Vec3, [kc, kl, kq]: [f32; 3], p: [f32; 3]) -> ([f32; 3], f32) {
    let (dx, dy, dz) = (lp.x - p[0], lp.y - p[1], lp.z - p[2]);
    let dist = ((dx * dx) + (dy * dy) + (dz * dz)).sqrt();
    let pos_dist = dist > 0.0;
    (
        [
            if pos_dist { dx / dist } else { 0.0 },
            if pos_dist { dy / dist } else { 0.0 },
            if pos_dist { dz / dist } else { 0.0 },
        ],
        1.0 / (kc + kl * dist + kq * dist * dist),
    )
}

/// One light's share of the equation at a point, per channel.
#[derive(Clone, Copy)]
pub(crate) struct PointTerms {
    pub lambert: f32,
    pub specular_power: f32,
    pub spot: f32,
    pub ambient: [f32; 3],
    pub diffuse: [f32; 3],
    pub specular: [f32; 3],
}

/// The equation's terms for one light (`l`) at one point, written once for
/// every caller: s the unit vector toward the light and `att` its
/// attenuation at the point, m the unit normal, `view` the unit vector
/// toward the viewer (asked for only where the specular term is computed).
/// `spot` and `blinn` fixed for a loop of points; `E` how choices are made.
#[inline(always)]
pub(crate) fn point_terms<E: Eval>(
    l: &LightConsts,
    (spot, blinn): (bool, bool),
    ([sx, sy, sz], att): ([f32; 3], f32),
    [nx, ny, nz]: [f32; 3],
    view: impl FnOnce() -> [f32; 3],
) -> PointTerms {
    let spot = if spot {
        let sd = l.sd;
        let c = ((-sx) * sd.x) + ((-sy) * sd.y) + ((-sz) * sd.z);
        // 0 outside the cone (c < cos cutoff), else c^ε (a NaN c inside:
        // hence the negation, not c >= cos cutoff).
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        E::pick(
            !(c < l.cos_cutoff),
            #[inline(always)]
            || E::pow01(c, l.spot_exponent),
            0.0,
        )
    } else {
        1.0
    };
    let kk = att * spot;
    let ndotl = (nx * sx) + (ny * sy) + (nz * sz);
    // (Closures inlined always: a call left in a loop of lanes would keep
    // it from being vectorized.)
    let specular_power = E::pick(
        ndotl > 0.0,
        #[inline(always)]
        || {
            let [vx, vy, vz] = view();
            let cos = if blinn {
                let (hx, hy, hz) = normalize_or_zero1(sx + vx, sy + vy, sz + vz);
                (nx * hx) + (ny * hy) + (nz * hz)
            } else {
                let t = 2.0 * ndotl;
                let (rx, ry, rz) = (-sx + t * nx, -sy + t * ny, -sz + t * nz);
                (rx * vx) + (ry * vy) + (rz * vz)
            };
            E::pow01(cos, l.f)
        },
        0.0,
    );
    let lambert = ndotl.max(0.0);
    let (kd, ks) = (kk * lambert, kk * specular_power);
    let (amb, dif, spe) = (l.amb, l.dif, l.spe);
    let (la, ld, ls) = (l.la, l.ld, l.ls);
    // Per channel: (k·ρa)·Ia, ((k·lambert)·ρd)·Id, ((k·phong^f)·ρs)·Is.
    PointTerms {
        lambert,
        specular_power,
        spot,
        ambient: [
            (kk * amb.x) * la.x,
            (kk * amb.y) * la.y,
            (kk * amb.z) * la.z,
        ],
        diffuse: [
            (kd * dif.x) * ld.x,
            (kd * dif.y) * ld.y,
            (kd * dif.z) * ld.z,
        ],
        specular: [
            (ks * spe.x) * ls.x,
            (ks * spe.y) * ls.y,
            (ks * spe.z) * ls.z,
        ],
    }
}

/// The factors for one light at eye-space point `pos` (homogeneous) with
/// unit normal `m`: `point_terms` at one point, with OpenGL's rules for a
/// point at infinity (w = 0: s = −D, d = ∞).
#[inline]
pub fn light_terms(
    state: &LightingState,
    light: &EyeLight,
    material: &Material,
    pos: Vec4,
    m: Vec3,
) -> LightTerms {
    let l = LightConsts::new(light, material);
    let finite = pos.w != 0.0;
    let p = if finite {
        pos.truncate() / pos.w
    } else {
        pos.truncate()
    };
    let (s, attenuation) = if light.position.w == 0.0 {
        (light.direction_unit.to_array(), 1.0)
    } else if finite {
        toward(l.lp, l.att, p.to_array())
    } else {
        let [kc, kl, kq] = light.attenuation;
        let att = if kl == 0.0 && kq == 0.0 {
            1.0 / kc
        } else {
            0.0
        };
        ((-p.normalize_or_zero()).to_array(), att)
    };
    let view = || {
        if !state.local_viewer {
            [0.0, 0.0, 1.0]
        } else if finite {
            (-p).normalize_or_zero().to_array()
        } else {
            (-p.normalize_or_zero()).to_array()
        }
    };
    let kind = (
        light.spot_cos_cutoff.is_some(),
        state.specular_model == SpecularModel::Blinn,
    );
    let t = point_terms::<OnePoint>(&l, kind, (s, attenuation), m.to_array(), view);
    LightTerms {
        s: Vec3::from_array(s),
        lambert: t.lambert,
        specular_power: t.specular_power,
        attenuation,
        spot: t.spot,
        ambient: Vec3::from_array(t.ambient),
        diffuse: Vec3::from_array(t.diffuse),
        specular: Vec3::from_array(t.specular),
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
