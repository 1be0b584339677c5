//! The lighting equation of `lighting` for many points at once, in
//! structure-of-arrays form so that the compiler vectorizes it: the vertex
//! stage lights a mesh [`BATCH`] vertices at a time, the per-pixel
//! programs a queue of fragments at a time (and the per-pixel fallback of
//! a mipmapped env map eight fragments at a time).
//!
//! The terms of each light are `lighting::point_terms`, the one writing of
//! the equation, evaluated with `lighting::Lanes` (selects where the
//! scalar `lighting::OnePoint` branches): the same operations in the same
//! order, so a lane gives the same bits as the scalar code;
//! `tests::lanes_equal_scalar` checks it. Points at infinity (w = 0) are
//! not handled here: callers use the scalar path for them.

use glam::{Vec3, Vec4};
use tiler_scene::{Material, SpecularModel};

use crate::lighting::{base_color, normalize_or_zero1, point_terms, toward, Lanes, LightConsts};
use crate::shadow::FrameShadows;
use crate::state::{EyeLight, LightingState};

/// Points per batch: the width of the lane type.
pub const LANES: usize = crate::wide::WIDTH;

#[cfg(test)]
type L = [f32; LANES];

/// The lanes' `pow01` (`lighting::Lanes`) on eight lanes, for the test
/// against the scalar `lighting::pow01`.
#[cfg(test)]
fn pow01_lanes(x: &L, f: f32) -> L {
    use crate::lighting::Eval;
    x.map(|x| Lanes::pow01(x, f))
}

/// The unclamped equation at eight finite eye-space points `pos` with unit
/// normals `m` — `lighting::shade` lane by lane. Compiled for AVX2 and
/// AVX-512 as well as the baseline, chosen at run time (`simd`); no FMA,
/// so every variant rounds alike and gives the same bits. (Used by the
/// tests only: the renderer lights eight points with a separate specular.)
#[cfg(test)]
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
    // n opaque to the optimizer: a loop of a known eight iterations is
    // unrolled before the vectorizer sees it, and then only partly
    // vectorized; a loop of n iterations becomes one of eight lanes.
    let pts = soa_points(pos, m, std::hint::black_box(LANES));
    let mut out = SoaLight::new();
    shade_soa_body(state, material, &pts, &mut out, (None, separate));
    let (c, s) = (&out.primary, &out.secondary);
    (
        std::array::from_fn(|k| Vec3::new(c[0][k], c[1][k], c[2][k])),
        std::array::from_fn(|k| Vec3::new(s[0][k], s[1][k], s[2][k])),
    )
}

/// Points per batch of the vertex stage's lighting ([`shade_batch_parts`]):
/// a multiple of [`LANES`] known to the compiler, so its loops are whole
/// vector steps. (`shade_lanes_parts`' loops run over an opaque n ≤ 8,
/// lest a loop of a known eight iterations be unrolled; the compiler folds
/// their tail into AVX2 masked loads and stores, microcoded on AMD cores.)
pub const BATCH: usize = 8 * LANES;

crate::simd::dispatch! {
    /// The equation at [`BATCH`] finite eye-space points `pos` with unit
    /// normals `m`, into `out`: with `separate`, primary and secondary;
    /// without, the whole sum in `out.primary` — lane by lane the bits of
    /// `shade_lanes_parts` (and of the scalar equation).
    pub fn shade_batch_parts(
        state: &LightingState,
        material: &Material,
        points: (&[Vec4; BATCH], &[Vec3; BATCH]),
        separate: bool,
        out: &mut SoaLight<BATCH>,
    ) -> () = shade_batch_body;
}

#[inline(always)]
fn shade_batch_body(
    state: &LightingState,
    material: &Material,
    (pos, m): (&[Vec4; BATCH], &[Vec3; BATCH]),
    separate: bool,
    out: &mut SoaLight<BATCH>,
) {
    shade_soa_body(
        state,
        material,
        &soa_points(pos, m, BATCH),
        out,
        (None, separate),
    );
}

/// `N` finite eye-space points (divided by their w) and their normals in
/// structure-of-arrays form, the first `n` of them to be lit.
#[inline(always)]
fn soa_points<const N: usize>(pos: &[Vec4; N], m: &[Vec3; N], n: usize) -> SoaPoints<N> {
    let mut pts = SoaPoints {
        n,
        p: [[0.0; N]; 3],
        m: [[0.0; N]; 3],
    };
    for k in 0..N {
        pts.p[0][k] = pos[k].x / pos[k].w;
        pts.p[1][k] = pos[k].y / pos[k].w;
        pts.p[2][k] = pos[k].z / pos[k].w;
        pts.m[0][k] = m[k].x;
        pts.m[1][k] = m[k].y;
        pts.m[2][k] = m[k].z;
    }
    pts
}

/// `n` points of the equation in structure-of-arrays form: eye-space
/// positions (divided by w) and unit normals (the side lit).
#[repr(C, align(64))]
pub struct SoaPoints<const N: usize> {
    pub p: [[f32; N]; 3],
    pub m: [[f32; N]; 3],
    pub n: usize,
}

/// What [`shade_soa_body`] computes at each point, and its working space.
#[repr(C, align(64))]
pub struct SoaLight<const N: usize> {
    /// The whole sum (or without `separate`, emission + ambient + diffuse).
    pub primary: [[f32; N]; 3],
    /// With `separate`: the specular sum.
    pub secondary: [[f32; N]; 3],
    view: [[f32; N]; 3],
    /// [`gate_light`]: a light's gated terms at each point
    /// (diffuse + specular, or with `separate` the diffuse and the
    /// specular apart) and its visibility.
    ds: [[f32; N]; 3],
    sp: [[f32; N]; 3],
    gate: [f32; N],
}

impl<const N: usize> SoaLight<N> {
    pub fn new() -> SoaLight<N> {
        SoaLight {
            primary: [[0.0; N]; 3],
            secondary: [[0.0; N]; 3],
            view: [[0.0; N]; 3],
            ds: [[0.0; N]; 3],
            sp: [[0.0; N]; 3],
            gate: [0.0; N],
        }
    }
}

impl<const N: usize> SoaLight<N> {
    /// Point k's primary color.
    #[inline(always)]
    pub fn primary_at(&self, k: usize) -> Vec3 {
        let [r, g, b] = &self.primary;
        Vec3::new(r[k], g[k], b[k])
    }

    /// Point k's secondary color.
    #[inline(always)]
    pub fn secondary_at(&self, k: usize) -> Vec3 {
        let [r, g, b] = &self.secondary;
        Vec3::new(r[k], g[k], b[k])
    }
}

impl<const N: usize> Default for SoaLight<N> {
    fn default() -> Self {
        SoaLight::new()
    }
}

/// How [`light_loop`] adds a light's terms at a point.
const SUM: u8 = 0;
/// Primary (emission + ambient + diffuse) and secondary (specular) apart.
const SEPARATE: u8 = 1;
/// The ambient term into primary, diffuse + specular into `ds`, to be
/// gated by the light's shadow test ([`gate_light`]).
const GATED: u8 = 2;
/// As [`GATED`], the diffuse into `ds` and the specular into `sp` apart.
const GATED_SEPARATE: u8 = 3;

/// The unclamped equation at `pts` — `lighting::shade`, or with
/// `separate` `lighting::shade_separate` (primary and secondary apart),
/// or with `shadows` `lighting::sum` gated by them — as one loop over the
/// points per light, whose body is the scalar equation of one point
/// without a branch (the light's kind and the specular model are fixed
/// per loop): the compiler vectorizes it at the width of the `simd`
/// variant it is compiled for. The same operations in the same order as
/// the scalar code, so the same bits.
#[inline(always)]
pub fn shade_soa_body<const N: usize>(
    state: &LightingState,
    material: &Material,
    pts: &SoaPoints<N>,
    out: &mut SoaLight<N>,
    (shadows, separate): (Option<&FrameShadows<'_>>, bool),
) {
    start(state, material, pts, out);
    let Some(maps) = shadows else {
        for light in &state.lights {
            let l = LightConsts::new(light, material);
            if separate {
                light_of_kind::<N, SEPARATE>(state, light, &l, pts, out);
            } else {
                light_of_kind::<N, SUM>(state, light, &l, pts, out);
            }
        }
        return;
    };
    for (i, light) in state.lights.iter().enumerate() {
        let l = LightConsts::new(light, material);
        if separate {
            light_of_kind::<N, GATED_SEPARATE>(state, light, &l, pts, out);
        } else {
            light_of_kind::<N, GATED>(state, light, &l, pts, out);
        }
        gate_light(i, maps, separate, pts, out);
    }
}

/// Light `i`'s gated terms (`out.ds`, with `separate` `out.sp`) added as
/// `lighting::sum` adds them: the shadow test where they are not zero (a
/// loop over the points that calls `FrameShadows::visibility`, as the
/// scalar gate does only there), then the terms times the visibility
/// added where they are not zero (selects).
#[inline(always)]
fn gate_light<const N: usize>(
    i: usize,
    maps: &FrameShadows<'_>,
    separate: bool,
    pts: &SoaPoints<N>,
    out: &mut SoaLight<N>,
) {
    let n = pts.n.min(N);
    let SoaLight {
        primary: [cr, cg, cb],
        secondary: [sr, sg, sb],
        ds: [dr, dg, db],
        sp: [pr, pg, pb],
        gate,
        ..
    } = out;
    let [px, py, pz] = &pts.p;
    // A function, inlined: a closure is compiled for the features of the
    // function it is written in, not the dispatched variant's.
    #[inline(always)]
    fn nonzero(r: &[f32], g: &[f32], b: &[f32], k: usize) -> bool {
        r[k] != 0.0 || g[k] != 0.0 || b[k] != 0.0
    }
    // `ds != Vec3::ZERO` (separate: `d != 0 || s != 0`), as the scalar sum
    // tests it.
    let lit = |k| nonzero(dr, dg, db, k) || (separate && nonzero(pr, pg, pb, k));
    for k in 0..n {
        if lit(k) {
            gate[k] = maps.visibility(i, Vec3::new(px[k], py[k], pz[k]));
        }
    }
    for k in 0..n {
        let (lit, v) = (lit(k), gate[k]);
        let (r, g, b) = (cr[k] + dr[k] * v, cg[k] + dg[k] * v, cb[k] + db[k] * v);
        cr[k] = if lit { r } else { cr[k] };
        cg[k] = if lit { g } else { cg[k] };
        cb[k] = if lit { b } else { cb[k] };
        if separate {
            let (r, g, b) = (sr[k] + pr[k] * v, sg[k] + pg[k] * v, sb[k] + pb[k] * v);
            sr[k] = if lit { r } else { sr[k] };
            sg[k] = if lit { g } else { sg[k] };
            sb[k] = if lit { b } else { sb[k] };
        }
    }
}

/// The sums' starting values (the base color, no specular) and the viewer
/// direction at every point: (0, 0, 1), or normalize(−p) for a local viewer.
#[inline(always)]
fn start<const N: usize>(
    state: &LightingState,
    material: &Material,
    pts: &SoaPoints<N>,
    out: &mut SoaLight<N>,
) {
    let n = pts.n.min(N);
    let base = base_color(state, material);
    for (c, b) in out.primary.iter_mut().zip(base.to_array()) {
        c[..n].fill(b);
    }
    for c in out.secondary.iter_mut() {
        c[..n].fill(0.0);
    }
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
}

/// [`light_loop`] for `light`'s kind (directional, spot) and the specular
/// model, each made a constant.
#[inline(always)]
fn light_of_kind<const N: usize, const MODE: u8>(
    state: &LightingState,
    light: &EyeLight,
    l: &LightConsts,
    pts: &SoaPoints<N>,
    out: &mut SoaLight<N>,
) {
    let directional = light.position.w == 0.0;
    let spot = light.spot_cos_cutoff.is_some();
    let blinn = state.specular_model == SpecularModel::Blinn;
    match (directional, spot, blinn) {
        (false, false, false) => light_loop::<N, MODE, false, false, false>(l, pts, out),
        (false, false, true) => light_loop::<N, MODE, false, false, true>(l, pts, out),
        (false, true, false) => light_loop::<N, MODE, false, true, false>(l, pts, out),
        (false, true, true) => light_loop::<N, MODE, false, true, true>(l, pts, out),
        (true, false, false) => light_loop::<N, MODE, true, false, false>(l, pts, out),
        (true, false, true) => light_loop::<N, MODE, true, false, true>(l, pts, out),
        (true, true, false) => light_loop::<N, MODE, true, true, false>(l, pts, out),
        (true, true, true) => light_loop::<N, MODE, true, true, true>(l, pts, out),
    }
}

/// One light's terms at every point, added as `MODE` says ([`SUM`],
/// [`SEPARATE`], [`GATED`], [`GATED_SEPARATE`]), its kind (`DIR` directional, `SPOT`) and the
/// specular model (`BLINN`) fixed.
#[inline(always)]
fn light_loop<
    const N: usize,
    const MODE: u8,
    const DIR: bool,
    const SPOT: bool,
    const BLINN: bool,
>(
    l: &LightConsts,
    pts: &SoaPoints<N>,
    out: &mut SoaLight<N>,
) {
    let n = pts.n.min(N);
    // A copy: read before the loop (no load in it can alias its stores).
    let l = *l;
    let [px, py, pz] = &pts.p;
    let [mx, my, mz] = &pts.m;
    let SoaLight {
        primary: [cr, cg, cb],
        secondary: [sr, sg, sb],
        view: [vx, vy, vz],
        ds: [dr, dg, db],
        sp: [pr, pg, pb],
        ..
    } = out;
    for k in 0..n {
        let to_light = if DIR {
            (l.du.to_array(), 1.0)
        } else {
            toward(l.lp, l.att, [px[k], py[k], pz[k]])
        };
        let m = [mx[k], my[k], mz[k]];
        let t = point_terms::<Lanes>(
            &l,
            (SPOT, BLINN),
            to_light,
            m,
            #[inline(always)]
            || [vx[k], vy[k], vz[k]],
        );
        let (a, d, sp) = (t.ambient, t.diffuse, t.specular);
        match MODE {
            SEPARATE => {
                cr[k] += a[0] + d[0];
                cg[k] += a[1] + d[1];
                cb[k] += a[2] + d[2];
                sr[k] += sp[0];
                sg[k] += sp[1];
                sb[k] += sp[2];
            }
            GATED => {
                cr[k] += a[0];
                cg[k] += a[1];
                cb[k] += a[2];
                dr[k] = d[0] + sp[0];
                dg[k] = d[1] + sp[1];
                db[k] = d[2] + sp[2];
            }
            GATED_SEPARATE => {
                cr[k] += a[0];
                cg[k] += a[1];
                cb[k] += a[2];
                (dr[k], dg[k], db[k]) = (d[0], d[1], d[2]);
                (pr[k], pg[k], pb[k]) = (sp[0], sp[1], sp[2]);
            }
            _ => {
                cr[k] += (a[0] + d[0]) + sp[0];
                cg[k] += (a[1] + d[1]) + sp[1];
                cb[k] += (a[2] + d[2]) + sp[2];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lighting::shade_separate;
    use crate::lighting::{pow01, shade};
    use crate::state::EyeLight;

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
        let variants = crate::simd::Variants::hold();
        for (isa, local_viewer) in crate::simd::available()
            .into_iter()
            .flat_map(|i| [(i, false), (i, true)])
        {
            assert!(variants.force(isa));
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
                // The vertex stage's batches: the scalar equation's bits.
                let bits = |v: Vec3| v.to_array().map(f32::to_bits);
                let mut out = SoaLight::<BATCH>::new();
                for _ in 0..20 {
                    let pos: [Vec4; BATCH] = std::array::from_fn(|_| {
                        Vec4::new(rnd(), rnd(), rnd() - 3.0, 1.0 + 0.5 * rnd().abs())
                    });
                    let m: [Vec3; BATCH] =
                        std::array::from_fn(|_| Vec3::new(rnd(), rnd(), rnd()).normalize_or_zero());
                    shade_batch_parts(&state, &material, (&pos, &m), false, &mut out);
                    for k in 0..BATCH {
                        let want = shade(&state, &material, pos[k], m[k]);
                        assert_eq!(bits(out.primary_at(k)), bits(want), "batch, point {k}");
                    }
                    shade_batch_parts(&state, &material, (&pos, &m), true, &mut out);
                    for k in 0..BATCH {
                        let (wp, ws) = shade_separate(&state, &material, pos[k], m[k]);
                        assert_eq!(bits(out.primary_at(k)), bits(wp), "batch, primary {k}");
                        assert_eq!(bits(out.secondary_at(k)), bits(ws), "batch, secondary {k}");
                    }
                }
            }
        }
    }
}
