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

use crate::lighting::{base_color, exp2_poly, exponent_mantissa, log2_series};
use crate::state::{EyeLight, LightingState};

/// Points per batch.
pub const LANES: usize = 8;

type L = [f32; LANES];

#[inline(always)]
fn splat(v: f32) -> L {
    [v; LANES]
}

/// `lighting::pow01` on eight lanes without branches: every lane computes
/// the same operations as the scalar function, and selects replace its
/// early returns (so the compiler can vectorize it).
#[inline(always)]
#[cfg(test)]
fn pow01_lanes(x: &L, f: f32) -> L {
    if f == 0.0 {
        return splat(1.0);
    }
    let mut out = splat(0.0);
    for k in 0..LANES {
        out[k] = pow01_one(x[k], f);
    }
    out
}

/// `lighting::pow01` (f ≠ 0) without branches: the same operations as the
/// scalar function, with selects in place of its early returns (so that a
/// loop of it vectorizes).
#[inline(always)]
fn pow01_one(x: f32, f: f32) -> f32 {
    let xk = x.clamp(0.0, 1.0);
    // log2, as lighting::log2 (on a safe input where xk is 0).
    let safe = if xk == 0.0 { 1.0 } else { xk };
    let (e0, m0) = exponent_mantissa(safe);
    let big = m0 > std::f32::consts::SQRT_2;
    let m = if big { m0 * 0.5 } else { m0 };
    let e = if big { e0 + 1 } else { e0 };
    let log = log2_series(e, m);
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
    let r = exp2_poly(kf, ys - fl);
    let r = if under { 0.0 } else { r };
    let r = if xk == 1.0 { 1.0 } else { r };
    if xk == 0.0 {
        0.0
    } else {
        r
    }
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

/// `lighting::shade_separate` lane by lane: the primary (emission + ambient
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
    let mut pts = SoaPoints {
        // Opaque to the optimizer: a loop of a known eight iterations is
        // unrolled before the vectorizer sees it, and then only partly
        // vectorized; a loop of n iterations becomes one of eight lanes.
        n: std::hint::black_box(LANES),
        p: [splat(0.0); 3],
        m: [splat(0.0); 3],
    };
    for k in 0..LANES {
        pts.p[0][k] = pos[k].x / pos[k].w;
        pts.p[1][k] = pos[k].y / pos[k].w;
        pts.p[2][k] = pos[k].z / pos[k].w;
        pts.m[0][k] = m[k].x;
        pts.m[1][k] = m[k].y;
        pts.m[2][k] = m[k].z;
    }
    let mut out = SoaLight::new();
    shade_soa_body(state, material, &pts, &mut out, separate);
    let (c, s) = (&out.primary, &out.secondary);
    (
        std::array::from_fn(|k| Vec3::new(c[0][k], c[1][k], c[2][k])),
        std::array::from_fn(|k| Vec3::new(s[0][k], s[1][k], s[2][k])),
    )
}

/// `n` points of the equation in structure-of-arrays form: eye-space
/// positions (divided by w) and unit normals (the side lit).
pub struct SoaPoints<const N: usize> {
    pub n: usize,
    pub p: [[f32; N]; 3],
    pub m: [[f32; N]; 3],
}

/// What [`shade_soa_body`] computes at each point, and its working space.
pub struct SoaLight<const N: usize> {
    /// The whole sum (or without `separate`, emission + ambient + diffuse).
    pub primary: [[f32; N]; 3],
    /// With `separate`: the specular sum.
    pub secondary: [[f32; N]; 3],
    view: [[f32; N]; 3],
}

impl<const N: usize> SoaLight<N> {
    pub fn new() -> SoaLight<N> {
        SoaLight {
            primary: [[0.0; N]; 3],
            secondary: [[0.0; N]; 3],
            view: [[0.0; N]; 3],
        }
    }
}

impl<const N: usize> Default for SoaLight<N> {
    fn default() -> Self {
        SoaLight::new()
    }
}

/// The unclamped equation at `pts` — `lighting::shade`, or with
/// `separate` `lighting::shade_separate` (primary and secondary apart) —
/// as one loop over the points per light, whose body is the scalar
/// equation of one point without a branch (the light's kind and the
/// specular model are fixed per loop): the compiler vectorizes it at the
/// width of the `simd` variant it is compiled for. The same operations in
/// the same order as the scalar code, so the same bits.
#[inline(always)]
pub fn shade_soa_body<const N: usize>(
    state: &LightingState,
    material: &Material,
    pts: &SoaPoints<N>,
    out: &mut SoaLight<N>,
    separate: bool,
) {
    let n = pts.n.min(N);
    let base = base_color(state, material);
    for (c, b) in out.primary.iter_mut().zip(base.to_array()) {
        c[..n].fill(b);
    }
    for c in out.secondary.iter_mut() {
        c[..n].fill(0.0);
    }
    // The viewer direction: (0, 0, 1), or normalize(−p) for a local viewer.
    let [px, py, pz] = &pts.p;
    let [vx, vy, vz] = &mut out.view;
    if state.local_viewer {
        for k in 0..n {
            (vx[k], vy[k], vz[k]) = normalize_or_zero1(-px[k], -py[k], -pz[k]);
        }
    } else {
        vx[..n].fill(0.0);
        vy[..n].fill(0.0);
        vz[..n].fill(1.0);
    }
    let blinn = state.specular_model == SpecularModel::Blinn;
    for light in &state.lights {
        let l = LightConsts::new(light, material);
        let directional = light.position.w == 0.0;
        let spot = light.spot_cos_cutoff.is_some();
        match (separate, directional, spot, blinn) {
            (false, false, false, false) => {
                light_loop::<N, false, false, false, false>(&l, pts, out)
            }
            (false, false, false, true) => light_loop::<N, false, false, false, true>(&l, pts, out),
            (false, false, true, false) => light_loop::<N, false, false, true, false>(&l, pts, out),
            (false, false, true, true) => light_loop::<N, false, false, true, true>(&l, pts, out),
            (false, true, false, false) => light_loop::<N, false, true, false, false>(&l, pts, out),
            (false, true, false, true) => light_loop::<N, false, true, false, true>(&l, pts, out),
            (false, true, true, false) => light_loop::<N, false, true, true, false>(&l, pts, out),
            (false, true, true, true) => light_loop::<N, false, true, true, true>(&l, pts, out),
            (true, false, false, false) => light_loop::<N, true, false, false, false>(&l, pts, out),
            (true, false, false, true) => light_loop::<N, true, false, false, true>(&l, pts, out),
            (true, false, true, false) => light_loop::<N, true, false, true, false>(&l, pts, out),
            (true, false, true, true) => light_loop::<N, true, false, true, true>(&l, pts, out),
            (true, true, false, false) => light_loop::<N, true, true, false, false>(&l, pts, out),
            (true, true, false, true) => light_loop::<N, true, true, false, true>(&l, pts, out),
            (true, true, true, false) => light_loop::<N, true, true, true, false>(&l, pts, out),
            (true, true, true, true) => light_loop::<N, true, true, true, true>(&l, pts, out),
        }
    }
}

/// A light's and the material's values, read once before a loop (so that
/// no load in the loop can alias its stores).
struct LightConsts {
    lp: Vec3,
    du: Vec3,
    att: [f32; 3],
    cos_cutoff: f32,
    spot_exponent: f32,
    sd: Vec3,
    la: Vec3,
    ld: Vec3,
    ls: Vec3,
    amb: Vec3,
    dif: Vec3,
    spe: Vec3,
    f: f32,
}

impl LightConsts {
    #[inline(always)]
    fn new(light: &EyeLight, material: &Material) -> LightConsts {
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

/// One light's terms added at every point, its kind (`DIR` directional,
/// `SPOT`), the specular model (`BLINN`) and `SEP` fixed.
#[inline(always)]
fn light_loop<
    const N: usize,
    const SEP: bool,
    const DIR: bool,
    const SPOT: bool,
    const BLINN: bool,
>(
    l: &LightConsts,
    pts: &SoaPoints<N>,
    out: &mut SoaLight<N>,
) {
    let n = pts.n.min(N);
    let LightConsts {
        lp,
        du,
        att: [kc, kl, kq],
        cos_cutoff,
        spot_exponent,
        sd,
        la,
        ld,
        ls,
        amb,
        dif,
        spe,
        f,
    } = *l;
    let [px, py, pz] = &pts.p;
    let [mx, my, mz] = &pts.m;
    let SoaLight {
        primary: [cr, cg, cb],
        secondary: [sr, sg, sb],
        view: [vx, vy, vz],
    } = out;
    for k in 0..n {
        // The unit vector s to the light, and its attenuation.
        let (sx, sy, sz, att) = if DIR {
            (du.x, du.y, du.z, 1.0)
        } else {
            let (dx, dy, dz) = (lp.x - px[k], lp.y - py[k], lp.z - pz[k]);
            let dist = ((dx * dx) + (dy * dy) + (dz * dz)).sqrt();
            let pos_dist = dist > 0.0;
            (
                if pos_dist { dx / dist } else { 0.0 },
                if pos_dist { dy / dist } else { 0.0 },
                if pos_dist { dz / dist } else { 0.0 },
                1.0 / (kc + kl * dist + kq * dist * dist),
            )
        };
        let kk = if SPOT {
            let c = ((-sx) * sd.x) + ((-sy) * sd.y) + ((-sz) * sd.z);
            let power = pow01_1(c, spot_exponent);
            att * if c < cos_cutoff { 0.0 } else { power }
        } else {
            att
        };
        let (nx, ny, nz) = (mx[k], my[k], mz[k]);
        let ndotl = (nx * sx) + (ny * sy) + (nz * sz);
        let cos = if BLINN {
            let (hx, hy, hz) = normalize_or_zero1(sx + vx[k], sy + vy[k], sz + vz[k]);
            (nx * hx) + (ny * hy) + (nz * hz)
        } else {
            let t = 2.0 * ndotl;
            let (rx, ry, rz) = (-sx + t * nx, -sy + t * ny, -sz + t * nz);
            (rx * vx[k]) + (ry * vy[k]) + (rz * vz[k])
        };
        let power = pow01_1(cos, f);
        let lambert = ndotl.max(0.0);
        let sp = if ndotl > 0.0 { power } else { 0.0 };
        let (kd, ks) = (kk * lambert, kk * sp);
        // Per channel: (k·ρa)·Ia + ((k·lambert)·ρd)·Id + ((k·phong^f)·ρs)·Is.
        let ad = [
            ((kk * amb.x) * la.x) + ((kd * dif.x) * ld.x),
            ((kk * amb.y) * la.y) + ((kd * dif.y) * ld.y),
            ((kk * amb.z) * la.z) + ((kd * dif.z) * ld.z),
        ];
        let sp = [
            (ks * spe.x) * ls.x,
            (ks * spe.y) * ls.y,
            (ks * spe.z) * ls.z,
        ];
        if SEP {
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

/// 1/|v| then v·(1/|v|) where that is finite and positive, else 0 (glam's
/// `normalize_or_zero`).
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

/// `lighting::pow01`, vectorizable (the same bits).
#[inline(always)]
fn pow01_1(x: f32, f: f32) -> f32 {
    if f == 0.0 {
        1.0
    } else {
        pow01_one(x, f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lighting::shade_separate;
    use crate::lighting::{pow01, shade};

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
