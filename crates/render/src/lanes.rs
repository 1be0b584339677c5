//! The lighting equation of `lighting` for eight points at once, in
//! structure-of-arrays form so that the compiler vectorizes it: the vertex
//! stage lights a dense mesh eight vertices at a time.
//!
//! Every operation is the scalar one of `lighting::light_terms` and
//! `lighting::shade` in the same order (the same products, the same
//! reciprocal square roots, the same `pow01`), so a lane gives the same
//! bits as the scalar code; `tests::lanes_equal_scalar` checks it. Points
//! at infinity (w = 0) are not handled here: callers use the scalar path
//! for them.

use glam::{Vec3, Vec4};
use tiler_scene::{Material, SpecularModel};

use crate::lighting::base_color;
use crate::state::{EyeLight, LightingState};

/// Points per batch.
pub const LANES: usize = 8;

type L = [f32; LANES];

#[inline(always)]
fn splat(v: f32) -> L {
    [v; LANES]
}

/// 1/|v| then v·(1/|v|) where that is finite and positive, else 0 (glam's
/// `normalize_or_zero`).
#[inline(always)]
fn normalize_or_zero(x: &mut L, y: &mut L, z: &mut L) {
    for k in 0..LANES {
        let len = ((x[k] * x[k]) + (y[k] * y[k]) + (z[k] * z[k])).sqrt();
        let rcp = 1.0 / len;
        let ok = rcp.is_finite() && rcp > 0.0;
        x[k] = if ok { x[k] * rcp } else { 0.0 };
        y[k] = if ok { y[k] * rcp } else { 0.0 };
        z[k] = if ok { z[k] * rcp } else { 0.0 };
    }
}

/// `lighting::pow01` on eight lanes without branches: every lane computes
/// the same operations as the scalar function, and selects replace its
/// early returns (so the compiler can vectorize it).
#[inline(always)]
fn pow01_lanes(x: &L, f: f32) -> L {
    if f == 0.0 {
        return splat(1.0);
    }
    let mut out = splat(0.0);
    for k in 0..LANES {
        let xk = x[k].clamp(0.0, 1.0);
        // log2, as lighting::log2 (on a safe input where xk is 0).
        let safe = if xk == 0.0 { 1.0 } else { xk };
        let bits = safe.to_bits();
        let e0 = ((bits >> 23) & 0xff) as i32 - 127;
        let m0 = f32::from_bits((bits & 0x007f_ffff) | 0x3f80_0000);
        let big = m0 > std::f32::consts::SQRT_2;
        let m = if big { m0 * 0.5 } else { m0 };
        let e = if big { e0 + 1 } else { e0 };
        let z = (m - 1.0) / (m + 1.0);
        let z2 = z * z;
        let series =
            z * (2.0 + z2 * (2.0 / 3.0 + z2 * (2.0 / 5.0 + z2 * (2.0 / 7.0 + z2 * (2.0 / 9.0)))));
        let log = e as f32 + series * std::f32::consts::LOG2_E;
        // exp2, as lighting::exp2.
        let y = f * log;
        let under = y < -126.0;
        let ys = if under { 0.0 } else { y };
        // floor(ys) for ys in [−126, 0] without a float→int conversion:
        // round through 1.5·2^23, step down, read the integer off the bits.
        const BIG: f32 = 12_582_912.0;
        let rn = (ys + BIG) - BIG;
        let fl = if rn > ys { rn - 1.0 } else { rn };
        let kf = ((fl + BIG).to_bits() as i32) - 0x4b40_0000;
        let t = ys - fl;
        let u = t * std::f32::consts::LN_2;
        let p = 1.0
            + u * (1.0
                + u * (0.5
                    + u * (1.0 / 6.0
                        + u * (1.0 / 24.0
                            + u * (1.0 / 120.0 + u * (1.0 / 720.0 + u * (1.0 / 5040.0)))))));
        let r = p * f32::from_bits(((kf + 127) as u32) << 23);
        let r = if under { 0.0 } else { r };
        let r = if xk == 1.0 { 1.0 } else { r };
        out[k] = if xk == 0.0 { 0.0 } else { r };
    }
    out
}

/// The unclamped equation at eight finite eye-space points `pos` with unit
/// normals `m` — `lighting::shade` lane by lane. Compiled for AVX2 and
/// AVX-512 as well as the baseline, chosen at run time (`simd`); no FMA,
/// so every variant rounds alike and gives the same bits.
pub fn shade_lanes(
    state: &LightingState,
    material: &Material,
    pos: &[Vec4; LANES],
    m: &[Vec3; LANES],
) -> [Vec3; LANES] {
    shade_lanes_parts(state, material, pos, m, false).0
}

/// `texture::shade_separate` lane by lane: the primary (emission + ambient
/// + diffuse) and secondary (specular) colors, unclamped.
pub fn shade_separate_lanes(
    state: &LightingState,
    material: &Material,
    pos: &[Vec4; LANES],
    m: &[Vec3; LANES],
) -> ([Vec3; LANES], [Vec3; LANES]) {
    shade_lanes_parts(state, material, pos, m, true)
}

crate::simd::dispatch! {
    /// The equation on eight lanes: with `separate`, (primary, secondary);
    /// without, (the whole sum, zero); compiled for each `simd` variant.
    fn shade_lanes_parts(
        state: &LightingState,
        material: &Material,
        pos: &[Vec4; LANES],
        m: &[Vec3; LANES],
        separate: bool,
    ) -> ([Vec3; LANES], [Vec3; LANES]) = shade_lanes_body;
}

#[inline(always)]
fn shade_lanes_body(
    state: &LightingState,
    material: &Material,
    pos: &[Vec4; LANES],
    m: &[Vec3; LANES],
    separate: bool,
) -> ([Vec3; LANES], [Vec3; LANES]) {
    let base = base_color(state, material);
    let (mut cr, mut cg, mut cb) = (splat(base.x), splat(base.y), splat(base.z));
    let (mut sr, mut sg, mut sb) = (splat(0.0), splat(0.0), splat(0.0));
    let (mut px, mut py, mut pz) = (splat(0.0), splat(0.0), splat(0.0));
    let (mut mx, mut my, mut mz) = (splat(0.0), splat(0.0), splat(0.0));
    for k in 0..LANES {
        px[k] = pos[k].x / pos[k].w;
        py[k] = pos[k].y / pos[k].w;
        pz[k] = pos[k].z / pos[k].w;
        mx[k] = m[k].x;
        my[k] = m[k].y;
        mz[k] = m[k].z;
    }
    // The viewer direction: (0, 0, 1), or normalize(−p) for a local viewer.
    let (mut vx, mut vy, mut vz) = (splat(0.0), splat(0.0), splat(1.0));
    if state.local_viewer {
        for k in 0..LANES {
            vx[k] = -px[k];
            vy[k] = -py[k];
            vz[k] = -pz[k];
        }
        normalize_or_zero(&mut vx, &mut vy, &mut vz);
    }
    let f = material.shininess;
    for light in &state.lights {
        let ([sx, sy, sz], kk) = light_vector(light, &px, &py, &pz);
        let mut ndotl = splat(0.0);
        for k in 0..LANES {
            ndotl[k] = (mx[k] * sx[k]) + (my[k] * sy[k]) + (mz[k] * sz[k]);
        }
        let mut cos = splat(0.0);
        match state.specular_model {
            SpecularModel::Blinn => {
                let (mut hx, mut hy, mut hz) = (splat(0.0), splat(0.0), splat(0.0));
                for k in 0..LANES {
                    hx[k] = sx[k] + vx[k];
                    hy[k] = sy[k] + vy[k];
                    hz[k] = sz[k] + vz[k];
                }
                normalize_or_zero(&mut hx, &mut hy, &mut hz);
                for k in 0..LANES {
                    cos[k] = (mx[k] * hx[k]) + (my[k] * hy[k]) + (mz[k] * hz[k]);
                }
            }
            SpecularModel::Mirror => {
                for k in 0..LANES {
                    let t = 2.0 * ndotl[k];
                    let (rx, ry, rz) = (-sx[k] + t * mx[k], -sy[k] + t * my[k], -sz[k] + t * mz[k]);
                    cos[k] = (rx * vx[k]) + (ry * vy[k]) + (rz * vz[k]);
                }
            }
        }
        let amb = material.ambient;
        let dif = material.diffuse;
        let spe = material.specular;
        let power = pow01_lanes(&cos, f);
        let (la, ld, ls) = (light.ambient, light.diffuse, light.specular);
        for k in 0..LANES {
            let lambert = ndotl[k].max(0.0);
            let sp = if ndotl[k] > 0.0 { power[k] } else { 0.0 };
            let (kd, ks) = (kk[k] * lambert, kk[k] * sp);
            // Per channel: (k·ρa)·Ia + ((k·lambert)·ρd)·Id + ((k·phong^f)·ρs)·Is.
            let ad = [
                ((kk[k] * amb.x) * la.x) + ((kd * dif.x) * ld.x),
                ((kk[k] * amb.y) * la.y) + ((kd * dif.y) * ld.y),
                ((kk[k] * amb.z) * la.z) + ((kd * dif.z) * ld.z),
            ];
            let sp = [
                (ks * spe.x) * ls.x,
                (ks * spe.y) * ls.y,
                (ks * spe.z) * ls.z,
            ];
            if separate {
                cr[k] += ad[0];
                cg[k] += ad[1];
                cb[k] += ad[2];
                sr[k] += sp[0];
                sg[k] += sp[1];
                sb[k] += sp[2];
            } else {
                cr[k] += ad[0] + sp[0];
                cg[k] += ad[1] + sp[1];
                cb[k] += ad[2] + sp[2];
            }
        }
    }
    (
        std::array::from_fn(|k| Vec3::new(cr[k], cg[k], cb[k])),
        std::array::from_fn(|k| Vec3::new(sr[k], sg[k], sb[k])),
    )
}

/// The unit vector s to `light` from each point, and its attenuation times
/// its spotlight factor (`lighting::light_terms`' k), lane by lane.
#[inline(always)]
fn light_vector(light: &EyeLight, px: &L, py: &L, pz: &L) -> ([L; 3], L) {
    let (mut sx, mut sy, mut sz) = (splat(0.0), splat(0.0), splat(0.0));
    let mut att = splat(1.0);
    if light.position.w == 0.0 {
        sx = splat(light.direction_unit.x);
        sy = splat(light.direction_unit.y);
        sz = splat(light.direction_unit.z);
    } else {
        let lp = light.position.truncate() / light.position.w;
        let [kc, kl, kq] = light.attenuation;
        for k in 0..LANES {
            let (dx, dy, dz) = (lp.x - px[k], lp.y - py[k], lp.z - pz[k]);
            let dist = ((dx * dx) + (dy * dy) + (dz * dz)).sqrt();
            let pos_dist = dist > 0.0;
            sx[k] = if pos_dist { dx / dist } else { 0.0 };
            sy[k] = if pos_dist { dy / dist } else { 0.0 };
            sz[k] = if pos_dist { dz / dist } else { 0.0 };
            att[k] = 1.0 / (kc + kl * dist + kq * dist * dist);
        }
    }
    let mut kk = att;
    if let Some(cos_cutoff) = light.spot_cos_cutoff {
        let sd = light.spot_direction;
        let mut c = splat(0.0);
        for k in 0..LANES {
            c[k] = ((-sx[k]) * sd.x) + ((-sy[k]) * sd.y) + ((-sz[k]) * sd.z);
        }
        let power = pow01_lanes(&c, light.spot_exponent);
        for k in 0..LANES {
            let spot = if c[k] < cos_cutoff { 0.0 } else { power[k] };
            kk[k] = att[k] * spot;
        }
    }
    ([sx, sy, sz], kk)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lighting::{pow01, shade};
    use crate::state::EyeLight;
    use crate::texture::shade_separate;

    fn lights() -> Vec<EyeLight> {
        let l = |position: Vec4, cut: Option<f32>, att: [f32; 3]| EyeLight {
            position,
            direction_unit: position.truncate().normalize_or_zero(),
            ambient: Vec3::new(0.05, 0.1, 0.02),
            diffuse: Vec3::new(0.7, 0.6, 0.5),
            specular: Vec3::new(0.9, 0.8, 1.0),
            spot_direction: Vec3::new(0.2, -0.3, -1.0).normalize(),
            spot_cos_cutoff: cut,
            spot_exponent: 6.0,
            attenuation: att,
        };
        vec![
            l(Vec4::new(1.0, 2.0, 3.0, 1.0), None, [1.0, 0.1, 0.02]),
            l(Vec4::new(-1.0, 0.5, 1.0, 0.0), None, [1.0, 0.0, 0.0]),
            l(Vec4::new(0.5, 1.5, 0.0, 1.0), Some(0.8), [1.0, 0.0, 0.0]),
            l(Vec4::new(0.0, 0.0, -2.0, 2.0), Some(0.95), [0.5, 0.2, 0.0]),
        ]
    }

    #[test]
    fn pow01_lanes_equals_scalar() {
        for f in [0.0f32, 0.5, 1.0, 7.0, 20.0, 128.0, 1000.0] {
            for i in 0..=400 {
                let x: L = std::array::from_fn(|k| {
                    (i * LANES + k) as f32 / (400 * LANES) as f32 * 1.2 - 0.1
                });
                let got = pow01_lanes(&x, f);
                for k in 0..LANES {
                    assert_eq!(got[k].to_bits(), pow01(x[k], f).to_bits(), "{}^{f}", x[k]);
                }
            }
        }
    }

    #[test]
    fn lanes_equal_scalar() {
        let material = Material {
            ambient: Vec3::new(0.2, 0.1, 0.3),
            diffuse: Vec3::new(0.8, 0.5, 0.2),
            specular: Vec3::new(0.6, 0.6, 0.6),
            emission: Vec3::new(0.01, 0.02, 0.03),
            shininess: 23.0,
        };
        let mut seed = 7u32;
        let mut rnd = || {
            seed = seed.wrapping_mul(1664525).wrapping_add(1013904223);
            (seed >> 8) as f32 / (1u32 << 24) as f32 * 2.0 - 1.0
        };
        // Every variant of `simd` this CPU has (the kernel is dispatched).
        for (isa, local_viewer) in crate::simd::available()
            .into_iter()
            .flat_map(|i| [(i, false), (i, true)])
        {
            assert!(crate::simd::force(isa));
            for specular_model in [SpecularModel::Blinn, SpecularModel::Mirror] {
                let state = LightingState {
                    lights: lights(),
                    global_ambient: Vec3::new(0.1, 0.2, 0.1),
                    local_viewer,
                    specular_model,
                };
                for _ in 0..200 {
                    let pos: [Vec4; LANES] = std::array::from_fn(|_| {
                        Vec4::new(rnd(), rnd(), rnd() - 3.0, 1.0 + 0.5 * rnd().abs())
                    });
                    let m: [Vec3; LANES] =
                        std::array::from_fn(|_| Vec3::new(rnd(), rnd(), rnd()).normalize_or_zero());
                    let got = shade_lanes(&state, &material, &pos, &m);
                    let (p, s) = shade_separate_lanes(&state, &material, &pos, &m);
                    for k in 0..LANES {
                        let want = shade(&state, &material, pos[k], m[k]);
                        assert_eq!(got[k], want, "lane {k}: {:?} {:?}", pos[k], m[k]);
                        let (wp, ws) = shade_separate(&state, &material, pos[k], m[k]);
                        assert_eq!((p[k], s[k]), (wp, ws), "separate, lane {k}");
                    }
                }
            }
        }
    }
}
