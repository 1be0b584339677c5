//! Texture sampling as OpenGL defines it (the 1.x specification, §3.8.8):
//!
//! - wrap: `GL_REPEAT` takes the fractional part of s (indices modulo the
//!   size), `GL_CLAMP_TO_EDGE` clamps texel indices to [0, size − 1];
//! - `GL_NEAREST`: texel (⌊s·W⌋, ⌊t·H⌋);
//! - `GL_LINEAR`: u = s·W − ½, i0 = ⌊u⌋, α = frac(u) (likewise v, j0, β),
//!   the four texels (i0..i0+1) × (j0..j0+1) weighted bilinearly;
//! - `GL_LINEAR_MIPMAP_LINEAR`: λ = log2 ρ with
//!   ρ = max(√((∂u/∂x)² + (∂v/∂x)²), √((∂u/∂y)² + (∂v/∂y)²)) (u = s·W,
//!   v = t·H of level 0); λ ≤ 0 magnifies (`GL_LINEAR` on level 0), else
//!   the levels ⌊λ⌋ and ⌊λ⌋ + 1 (clamped to the last) are each sampled
//!   bilinearly and mixed by frac(λ).
//!
//! Filter and wrap are fixed for a draw, so they are type parameters
//! ([`Sampler`], [`Wrap`]): the fragment loop is monomorphized per
//! combination and matches on them once per triangle, never per pixel.

use std::marker::PhantomData;

use glam::{Vec2, Vec3, Vec3A};

use super::{Level, Texture, PAD_CLAMP, PAD_REPEAT};
use crate::raster::tile::QUEUE;

/// One value per queued fragment (`raster::tile::Frags`).
pub type Q = [f32; QUEUE];

/// A wrap mode: what a texel index outside [0, n) becomes.
pub trait Wrap: Copy + Send + Sync + 'static {
    /// s (or t) prepared for index computation.
    fn coord(s: f32) -> f32;
    fn index(i: i32, n: i32) -> i32;
    /// [`Wrap::index`] without a branch, for the indices a coordinate
    /// prepared by [`Wrap::coord`] gives (for `GL_REPEAT`: i in [−1, n],
    /// where one step of n either way is i mod n).
    fn index_near(i: i32, n: i32) -> i32;
    /// [`Wrap::index_near`] for i in [−1, n − 1] (the first tap of a
    /// bilinear pair: ⌊u⌋ with u ≥ −½).
    #[inline(always)]
    fn index_low(i: i32, n: i32) -> i32 {
        Self::index_near(i, n)
    }
    /// [`Wrap::index_near`] for i in [0, n] (the second tap: ⌊u⌋ + 1 with
    /// u ≤ n − ½).
    #[inline(always)]
    fn index_high(i: i32, n: i32) -> i32 {
        Self::index_near(i, n)
    }
    /// The row pair ([`crate::texture::quad_rows`]) of a bilinear tap
    /// whose lower row is ⌊v⌋ = i (for the i a prepared coordinate gives).
    fn row_pair(i: i32, n: i32) -> i32;
    /// Which of [`Level::padded`]'s rows this mode reads.
    const PAD: usize;
    /// The column, in a row of [`Level::padded`], of the first of a
    /// bilinear pair's two texels, ⌊u⌋ = i and i + 1 wrapped (for the i a
    /// prepared coordinate gives): the two are that column and the next.
    fn pair(i: i32, n: i32) -> i32;
}

/// `GL_REPEAT`.
#[derive(Clone, Copy, Debug, Default)]
pub struct Repeat;
/// `GL_CLAMP_TO_EDGE`.
#[derive(Clone, Copy, Debug, Default)]
pub struct Clamp;

impl Wrap for Repeat {
    const PAD: usize = PAD_REPEAT;
    /// i in [−1, n − 1].
    #[inline(always)]
    fn row_pair(i: i32, _: i32) -> i32 {
        i + 1
    }
    /// i in [−1, n − 1]: column i + 1 holds texel i (column 0 the last
    /// texel), column i + 2 texel i + 1 (column n + 1 the first).
    #[inline(always)]
    fn pair(i: i32, _: i32) -> i32 {
        i + 1
    }
    #[inline]
    fn coord(s: f32) -> f32 {
        let f = s - s.floor();
        if f.is_finite() {
            f
        } else {
            0.0
        }
    }
    #[inline]
    fn index(i: i32, n: i32) -> i32 {
        // Almost always in range already (the coordinate is fractional):
        // no division then.
        if (i as u32) < (n as u32) {
            i
        } else {
            i.rem_euclid(n)
        }
    }
    #[inline(always)]
    fn index_near(i: i32, n: i32) -> i32 {
        let i = if i < 0 { i + n } else { i };
        if i >= n {
            i - n
        } else {
            i
        }
    }
    /// Only −1 is outside [0, n).
    #[inline(always)]
    fn index_low(i: i32, n: i32) -> i32 {
        if i < 0 {
            i + n
        } else {
            i
        }
    }
    /// Only n is outside [0, n).
    #[inline(always)]
    fn index_high(i: i32, n: i32) -> i32 {
        if i >= n {
            i - n
        } else {
            i
        }
    }
}

impl Wrap for Clamp {
    const PAD: usize = PAD_CLAMP;
    #[inline(always)]
    fn row_pair(i: i32, n: i32) -> i32 {
        (i + 1).clamp(0, n)
    }
    /// Left of the row both taps are texel 0 (columns 0 and 1), right of
    /// it both texel n − 1 (columns n and n + 1).
    #[inline(always)]
    fn pair(i: i32, n: i32) -> i32 {
        i.clamp(-1, n - 1) + 1
    }
    #[inline]
    fn coord(s: f32) -> f32 {
        if s.is_nan() {
            0.0
        } else {
            s.clamp(-1.0, 2.0)
        }
    }
    #[inline]
    fn index(i: i32, n: i32) -> i32 {
        i.clamp(0, n - 1)
    }
    #[inline(always)]
    fn index_near(i: i32, n: i32) -> i32 {
        i.clamp(0, n - 1)
    }
}

/// Texel (i, j) as c·(1/255) (the product glam's `Vec3 * f32` would give,
/// lane by lane).
#[inline(always)]
fn fetch(level: &Level, i: i32, j: i32) -> Vec3A {
    let c = level.padded[PAD_REPEAT][level.at(i as u32, j as u32)];
    Vec3A::new(c[0] as f32, c[1] as f32, c[2] as f32) * (1.0 / 255.0)
}

/// `GL_NEAREST` on one level.
#[inline]
pub fn nearest<W: Wrap>(level: &Level, st: Vec2) -> Vec3 {
    let (w, h) = (level.width as i32, level.height as i32);
    let i = W::index((W::coord(st.x) * w as f32).floor() as i32, w);
    let j = W::index((W::coord(st.y) * h as f32).floor() as i32, h);
    fetch(level, i, j).into()
}

/// `GL_LINEAR` on one level.
#[inline]
pub fn bilinear<W: Wrap>(level: &Level, st: Vec2) -> Vec3 {
    let (w, h) = (level.width as i32, level.height as i32);
    let u = W::coord(st.x) * w as f32 - 0.5;
    let v = W::coord(st.y) * h as f32 - 0.5;
    let (fu, fv) = (u.floor(), v.floor());
    let (a, b) = (u - fu, v - fv);
    let (i0, j0) = (fu as i32, fv as i32);
    let (i1, j1) = (W::index(i0 + 1, w), W::index(j0 + 1, h));
    let (i0, j0) = (W::index(i0, w), W::index(j0, h));
    let bottom = fetch(level, i0, j0).lerp(fetch(level, i1, j0), a);
    let top = fetch(level, i0, j1).lerp(fetch(level, i1, j1), a);
    bottom.lerp(top, b).into()
}

/// A floored texel coordinate as an index, clamped first (every index of
/// a prepared coordinate is far inside these bounds; the clamp keeps the
/// conversion exact whatever the variant).
#[inline(always)]
fn to_index(f: f32) -> i32 {
    crate::simd::to_i32_clamped(f)
}

/// What bilinear filtering reads at each queued fragment: the indices in
/// [`Level::padded`] of its two pairs of taps (the lower row's, the upper
/// row's) and its two weights.
#[repr(C, align(64))]
struct Taps {
    idx: [[u32; QUEUE]; 2],
    a: Q,
    b: Q,
}

/// The sampling kernels' working arrays, kept by the caller across queues
/// (so nothing is cleared per queue: only the first `n` entries are read,
/// after they are written).
#[repr(C, align(64))]
pub struct SampleScratch {
    taps: Taps,
    texels: [[u32; QUEUE]; 4],
    w: [i32; QUEUE],
    h: [i32; QUEUE],
    lo: [u32; QUEUE],
    hi: [u32; QUEUE],
    frac: Q,
    next: [Q; 3],
    mix: [bool; QUEUE],
}

impl SampleScratch {
    pub fn new() -> SampleScratch {
        SampleScratch {
            taps: Taps {
                idx: [[0; QUEUE]; 2],
                a: [0.0; QUEUE],
                b: [0.0; QUEUE],
            },
            texels: [[0; QUEUE]; 4],
            w: [0; QUEUE],
            h: [0; QUEUE],
            lo: [0; QUEUE],
            hi: [0; QUEUE],
            frac: [0.0; QUEUE],
            mix: [false; QUEUE],
            next: [[0.0; QUEUE]; 3],
        }
    }
}

impl Default for SampleScratch {
    fn default() -> Self {
        SampleScratch::new()
    }
}

/// [`bilinear`]'s first tap ⌊u⌋, ⌊v⌋ at (s, t) on a level of `w` × `h`
/// texels, and its weights u − ⌊u⌋, v − ⌊v⌋ (written to `a`, `b`).
/// W::coord puts s and t in [0, 1] (repeat) or [−1, 2] (clamp): under
/// repeat ⌊u⌋ is in [−1, w − 1], the taps' narrower ranges.
#[inline(always)]
fn tap_at<W: Wrap>(s: f32, t: f32, (w, h): (i32, i32), (a, b): (&mut f32, &mut f32)) -> (i32, i32) {
    let u = W::coord(s) * w as f32 - 0.5;
    let v = W::coord(t) * h as f32 - 0.5;
    let (fu, fv) = (u.floor(), v.floor());
    (*a, *b) = (u - fu, v - fv);
    (to_index(fu), to_index(fv))
}

/// The taps of [`bilinear`] at `n` fragments, fragment k on a level of
/// `w[k]` × `h[k]` texels: one loop of arithmetic only.
#[inline(always)]
fn taps<W: Wrap>(n: usize, s: &Q, t: &Q, w: &[i32; QUEUE], h: &[i32; QUEUE], out: &mut Taps) {
    for k in 0..n {
        let (w, h) = (w[k], h[k]);
        let (i0, j0) = tap_at::<W>(s[k], t[k], (w, h), (&mut out.a[k], &mut out.b[k]));
        let j1 = W::index_high(j0 + 1, h);
        let j0 = W::index_low(j0, h);
        // Rows of w + 2 texels; the pair's first column.
        let (stride, p) = ((w + 2) as u32, W::pair(i0, w) as u32);
        out.idx[0][k] = (j0 as u32).wrapping_mul(stride).wrapping_add(p);
        out.idx[1][k] = (j1 as u32).wrapping_mul(stride).wrapping_add(p);
    }
}

/// [`taps`] on one level of `w` × `h` texels whose [`Level::quads`] it
/// reads: `idx[0]` the record of each fragment's four texels.
#[inline(always)]
fn quad_taps<W: Wrap>(n: usize, s: &Q, t: &Q, (w, h): (i32, i32), out: &mut Taps) {
    for k in 0..n {
        let (i0, j0) = tap_at::<W>(s[k], t[k], (w, h), (&mut out.a[k], &mut out.b[k]));
        let (r, p) = (W::row_pair(j0, h) as u32, W::pair(i0, w) as u32);
        out.idx[0][k] = r.wrapping_mul((w + 1) as u32).wrapping_add(p);
    }
}

/// The packed texels at index `i` and `i + 1` of `rows` (always in range:
/// the clamp only spares a bounds check).
#[inline(always)]
fn texel_pair(rows: &[[u8; 4]], i: u32) -> (u32, u32) {
    let i = (i as usize).min(rows.len() - 2);
    (u32::from_le_bytes(rows[i]), u32::from_le_bytes(rows[i + 1]))
}

/// Channel `c` of a packed texel as c·(1/255), as [`fetch`].
#[inline(always)]
fn channel(t: u32, c: u32) -> f32 {
    ((t >> (8 * c)) & 0xff) as f32 * (1.0 / 255.0)
}

/// The level each queued fragment samples.
#[derive(Clone, Copy)]
enum Levels<'t> {
    /// The same level for all.
    One(&'t Level),
    /// Fragment k on `levels[lv[k]]`.
    PerFrag(&'t [Level], &'t [u32; QUEUE]),
}

impl<'t> Levels<'t> {
    /// Fragment k (k < n) on `levels[lv[k]]`: [`Levels::One`] when that is
    /// the same level for all.
    #[inline(always)]
    fn of(levels: &'t [Level], lv: &'t [u32; QUEUE], n: usize) -> Levels<'t> {
        let first = lv[0];
        let mut same = true;
        for &l in &lv[..n] {
            same &= l == first;
        }
        if same {
            Levels::One(&levels[first as usize])
        } else {
            Levels::PerFrag(levels, lv)
        }
    }
}

/// [`bilinear`] at `n` fragments, fragment k on the level `level` names; `dims`
/// holds each fragment's level size. The same bits as [`bilinear`].
#[inline(always)]
fn bilinear_queue<'t, W: Wrap>(
    n: usize,
    s: &Q,
    t: &Q,
    dims: (&[i32; QUEUE], &[i32; QUEUE]),
    level: Levels<'t>,
    (tp, texels): (&mut Taps, &mut [[u32; QUEUE]; 4]),
    out: &mut [Q; 3],
) {
    match level {
        Levels::One(l) if !l.quads[W::PAD].is_empty() => {
            quad_taps::<W>(n, s, t, (l.width as i32, l.height as i32), tp);
            let [t0, t1, t2, t3] = texels;
            let quads = &l.quads[W::PAD];
            crate::simd::load_quads(
                quads,
                &mut tp.idx[0][..n],
                [&mut t0[..n], &mut t1[..n], &mut t2[..n], &mut t3[..n]],
            );
        }
        Levels::One(l) => {
            taps::<W>(n, s, t, dims.0, dims.1, tp);
            // One level: each row's pairs read by `load_pairs` (the same
            // clamp as `texel_pair`, vectorized, and no bounds check).
            let [t0, t1, t2, t3] = texels;
            let rows = &l.padded[W::PAD];
            let [i0, i1] = &mut tp.idx;
            crate::simd::load_pairs(rows, &mut i0[..n], (&mut t0[..n], &mut t1[..n]));
            crate::simd::load_pairs(rows, &mut i1[..n], (&mut t2[..n], &mut t3[..n]));
        }
        Levels::PerFrag(levels, lv) => {
            taps::<W>(n, s, t, dims.0, dims.1, tp);
            for k in 0..n {
                let rows = &levels[lv[k] as usize].padded[W::PAD];
                (texels[0][k], texels[1][k]) = texel_pair(rows, tp.idx[0][k]);
                (texels[2][k], texels[3][k]) = texel_pair(rows, tp.idx[1][k]);
            }
        }
    }
    for k in 0..n {
        let (a, b) = (tp.a[k], tp.b[k]);
        let (a1, b1) = (1.0 - a, 1.0 - b);
        for c in 0..3 {
            let ch = |tap: usize| channel(texels[tap][k], c as u32);
            // Vec3A::lerp: x·(1 − s) + y·s.
            let bottom = ch(0) * a1 + ch(1) * a;
            let top = ch(2) * a1 + ch(3) * a;
            out[c][k] = bottom * b1 + top * b;
        }
    }
}

/// [`nearest`] at `n` fragments: the same bits.
#[inline(always)]
pub fn nearest_queue<W: Wrap>(
    level: &Level,
    n: usize,
    s: &Q,
    t: &Q,
    sc: &mut SampleScratch,
    out: &mut [Q; 3],
) {
    let (w, h) = (level.width as i32, level.height as i32);
    let [idx, texels, ..] = &mut sc.texels;
    for k in 0..n {
        let i = W::index_near(to_index((W::coord(s[k]) * w as f32).floor()), w);
        let j = W::index_near(to_index((W::coord(t[k]) * h as f32).floor()), h);
        idx[k] = level.at(i as u32, j as u32) as u32;
    }
    let rows = &level.padded[PAD_REPEAT];
    crate::simd::load_clamped(rows, &mut idx[..n], &mut texels[..n]);
    for k in 0..n {
        for c in 0..3 {
            out[c][k] = channel(texels[k], c as u32);
        }
    }
}

/// [`bilinear`] on one level at `n` fragments: the same bits.
#[inline(always)]
pub fn linear_queue<W: Wrap>(
    level: &Level,
    n: usize,
    s: &Q,
    t: &Q,
    sc: &mut SampleScratch,
    out: &mut [Q; 3],
) {
    sc.w[..n].fill(level.width as i32);
    sc.h[..n].fill(level.height as i32);
    let bufs = (&mut sc.taps, &mut sc.texels);
    bilinear_queue::<W>(n, s, t, (&sc.w, &sc.h), Levels::One(level), bufs, out);
}

/// [`trilinear`] at `n` fragments: each fragment's two levels sampled
/// bilinearly and mixed by frac(λ): the same bits.
#[inline(always)]
pub fn trilinear_queue<W: Wrap>(
    tex: &Texture,
    n: usize,
    s: &Q,
    t: &Q,
    lambda: &Q,
    sc: &mut SampleScratch,
    out: &mut [Q; 3],
) {
    let levels = &tex.levels;
    let last = levels.len() - 1;
    let SampleScratch {
        taps,
        texels,
        w,
        h,
        lo,
        hi,
        frac,
        mix,
        next,
    } = sc;
    // Without a branch (it vectorizes), as [`trilinear`]: λ ≤ 0 or NaN
    // level 0; ⌊λ⌋ at or past the last level the last; else ⌊λ⌋ and
    // ⌊λ⌋ + 1 mixed by λ − ⌊λ⌋. ⌊λ⌋ ≥ 0 is exact as an index up to 2³⁰
    // (clamped there: still past the last level, as `as usize` saturates).
    for k in 0..n {
        let l = lambda[k];
        let minified = l > 0.0;
        let d = l.floor();
        let di = to_index(d) as u32;
        let inside = minified && (di as usize) < last;
        lo[k] = if inside {
            di
        } else if minified {
            last as u32
        } else {
            0
        };
        frac[k] = if inside { l - d } else { 0.0 };
        mix[k] = inside;
    }
    // The levels' sizes in a table a level index (≤ last) reads without
    // a bounds check (a u32 size halves at most 32 times: ≤ 33 levels).
    debug_assert!(levels.len() <= 64);
    let (mut lw, mut lh) = ([1i32; 64], [1i32; 64]);
    for (i, l) in levels.iter().take(64).enumerate() {
        (lw[i], lh[i]) = (l.width as i32, l.height as i32);
    }
    // Each fragment's level size: one fill when the queue is on one
    // level, else read from the table.
    #[inline(always)]
    fn dims_of<'t>(
        levels: &'t [Level],
        (lv, n): (&'t [u32; QUEUE], usize),
        (lw, lh): (&[i32; 64], &[i32; 64]),
        (w, h): (&mut [i32; QUEUE], &mut [i32; QUEUE]),
    ) -> Levels<'t> {
        let of = Levels::of(levels, lv, n);
        match of {
            Levels::One(l) => {
                w[..n].fill(l.width as i32);
                h[..n].fill(l.height as i32);
            }
            Levels::PerFrag(..) => {
                for k in 0..n {
                    let i = lv[k] as usize % 64;
                    (w[k], h[k]) = (lw[i], lh[i]);
                }
            }
        }
        of
    }
    let lo = &*lo;
    let of = dims_of(levels, (lo, n), (&lw, &lh), (w, h));
    bilinear_queue::<W>(n, s, t, (w, h), of, (taps, texels), out);
    if !mix[..n].contains(&true) {
        return;
    }
    for k in 0..n {
        hi[k] = (lo[k] + mix[k] as u32).min(last as u32);
    }
    let hi = &*hi;
    let of = dims_of(levels, (hi, n), (&lw, &lh), (w, h));
    bilinear_queue::<W>(n, s, t, (w, h), of, (taps, texels), next);
    // Every lane mixed, without a condition (a conditional store compiled
    // to masked moves, microcoded on AMD cores): an unmixed lane has
    // frac 0 and hi = lo, so next = out, and out·1 + out·0 = out + 0 is
    // out — out is never −0 (a sum of products of channels and weights
    // in [0, 1]), and a NaN stays a NaN.
    for k in 0..n {
        let f = frac[k];
        for c in 0..3 {
            // Vec3::lerp: a·(1 − f) + b·f.
            out[c][k] = out[c][k] * (1.0 - f) + next[c][k] * f;
        }
    }
}

/// `GL_LINEAR_MIPMAP_LINEAR` with level of detail `lambda`.
#[inline]
pub fn trilinear<W: Wrap>(tex: &Texture, st: Vec2, lambda: f32) -> Vec3 {
    let levels = &tex.levels;
    if lambda.is_nan() || lambda <= 0.0 {
        return bilinear::<W>(&levels[0], st);
    }
    let last = levels.len() - 1;
    let d = lambda.floor();
    if d as usize >= last {
        return bilinear::<W>(&levels[last], st);
    }
    let d1 = d as usize;
    let a = bilinear::<W>(&levels[d1], st);
    let b = bilinear::<W>(&levels[d1 + 1], st);
    a.lerp(b, lambda - d)
}

/// λ from the screen-space derivatives of (s, t), scaled to level 0.
#[inline]
pub fn lambda(level0: &Level, dst_dx: Vec2, dst_dy: Vec2) -> f32 {
    let size = Vec2::new(level0.width as f32, level0.height as f32);
    let rho = (dst_dx * size).length().max((dst_dy * size).length());
    log2(rho)
}

/// The table of [`log2`]: for each of 16 subintervals of [0x1.66p-1,
/// 0x1.66p0], 1/c and log2(c) for c near its centre (as f64 bits).
const LOG2_INVC: [u64; 16] = [
    0x3ff661ec79f8f3be,
    0x3ff571ed4aaf883d,
    0x3ff49539f0f010b0,
    0x3ff3c995b0b80385,
    0x3ff30d190c8864a5,
    0x3ff25e227b0b8ea0,
    0x3ff1bb4a4a1a343f,
    0x3ff12358f08ae5ba,
    0x3ff0953f419900a7,
    0x3ff0000000000000,
    0x3fee608cfd9a47ac,
    0x3feca4b31f026aa0,
    0x3feb2036576afce6,
    0x3fe9c2d163a1aa2d,
    0x3fe886e6037841ed,
    0x3fe767dcf5534862,
];
const LOG2_LOGC: [u64; 16] = [
    0xbfdefec65b963019,
    0xbfdb0b6832d4fca4,
    0xbfd7418b0a1fb77b,
    0xbfd39de91a6dcf7b,
    0xbfd01d9bf3f2b631,
    0xbfc97c1d1b3b7af0,
    0xbfc2f9e393af3c9f,
    0xbfb960cbbf788d5c,
    0xbfaa6f9db6475fce,
    0x0000000000000000,
    0x3fb338ca9f24f53d,
    0x3fc476a9543891ba,
    0x3fce840b4ac4e4d2,
    0x3fd40645f0c6651c,
    0x3fd88e9c2c1b9ff8,
    0x3fdce0a44eb17bcc,
];
/// The polynomial of [`log2`]: log2(1 + r) ≈ A0·r⁴ + A1·r³ + A2·r² + A3·r.
const LOG2_POLY: [u64; 4] = [
    0xbfd712b6f70a7e4d,
    0x3fdecabf496832e0,
    0xbfe715479ffae3de,
    0x3ff715475f35c8b8,
];

/// log2 of a float without libm (kernels may not call it), branch-free
/// so that a loop of it vectorizes: the algorithm of glibc's `log2f`
/// (Arm's optimized routines, MIT licence): x = 2^k·z with z in
/// [0x1.66p-1, 0x1.66p0], log2(x) = k + log2(c) + p(z/c − 1), in f64.
/// In glibc's variant for CPUs with FMA (the one it picks here),
/// z·(1/c) − 1 is a fused operation: it is computed exactly the same here
/// without one, from 1/c split in two parts whose products
/// with z are exact (29 and 24 significant bits), P1 − 1 exact (Sterbenz)
/// and one rounding of the sum. Compared with glibc 2.36's `log2f` (its
/// FMA variant) at every non-negative f32 (2³¹ values): the same bits
/// at every one (NaN as NaN). Zero gives −∞, +∞ itself, a negative or
/// NaN argument NaN, a subnormal is first scaled by 2²³.
#[inline(always)]
// glibc's order of operations written as it is (`y = A0·r2 + y`).
#[allow(clippy::assign_op_pattern)]
pub fn log2(x: f32) -> f32 {
    let bits = x.to_bits();
    let subnormal = bits.wrapping_sub(1) < 0x007f_ffff;
    // A subnormal is scaled to a normal one (then 23 is taken from k).
    let ix = if subnormal {
        (x * f32::from_bits(0x4b00_0000))
            .to_bits()
            .wrapping_sub(23 << 23)
    } else {
        bits
    };
    let tmp = ix.wrapping_sub(0x3f33_0000);
    let i = ((tmp >> 19) % 16) as usize;
    let iz = ix.wrapping_sub(tmp & 0xff80_0000);
    let k = (tmp as i32) >> 23;
    let invc_bits = LOG2_INVC[i];
    let invc = f64::from_bits(invc_bits);
    let logc = f64::from_bits(LOG2_LOGC[i]);
    let z = f32::from_bits(iz) as f64;
    // z·invc − 1 as one fused rounding: z·hi and z·lo are exact.
    let hi = f64::from_bits(invc_bits & !((1u64 << 24) - 1));
    let lo = invc - hi;
    let r = (z * hi - 1.0) + z * lo;
    let y0 = logc + k as f64;
    let a = LOG2_POLY.map(f64::from_bits);
    let r2 = r * r;
    let mut y = a[1] * r + a[2];
    y = a[0] * r2 + y;
    let p = a[3] * r + y0;
    y = y * r2 + p;
    let y = y as f32;
    // The special arguments: 0 (either sign) −∞, +∞ itself, negative
    // and NaN NaN.
    if bits & 0x7fff_ffff == 0 {
        f32::NEG_INFINITY
    } else if bits == 0x7f80_0000 {
        x
    } else if bits > 0x7f80_0000 {
        f32::NAN
    } else {
        y
    }
}

/// A texture filter, with its wrap mode, fixed for a draw.
pub trait Sampler: Copy + Send + Sync + 'static {
    type W: Wrap;
    /// Whether [`Sampler::sample`] reads `lambda` (derivatives are computed only then).
    const NEEDS_LOD: bool;
    fn sample(tex: &Texture, st: Vec2, lambda: f32) -> Vec3;
    /// [`Sampler::sample`] at `n` queued fragments (the same bits).
    fn sample_queue(
        tex: &Texture,
        n: usize,
        st: (&Q, &Q),
        lambda: &Q,
        sc: &mut SampleScratch,
        out: &mut [Q; 3],
    );
}

/// `GL_NEAREST`.
#[derive(Clone, Copy, Debug, Default)]
pub struct Nearest<W>(PhantomData<W>);
/// `GL_LINEAR`.
#[derive(Clone, Copy, Debug, Default)]
pub struct Linear<W>(PhantomData<W>);
/// `GL_LINEAR_MIPMAP_LINEAR`, magnification `GL_LINEAR`.
#[derive(Clone, Copy, Debug, Default)]
pub struct Mipmap<W>(PhantomData<W>);

impl<W: Wrap> Sampler for Nearest<W> {
    type W = W;
    const NEEDS_LOD: bool = false;
    #[inline]
    fn sample(tex: &Texture, st: Vec2, _: f32) -> Vec3 {
        nearest::<W>(&tex.levels[0], st)
    }
    #[inline(always)]
    fn sample_queue(
        tex: &Texture,
        n: usize,
        (s, t): (&Q, &Q),
        _: &Q,
        sc: &mut SampleScratch,
        out: &mut [Q; 3],
    ) {
        nearest_queue::<W>(&tex.levels[0], n, s, t, sc, out)
    }
}

impl<W: Wrap> Sampler for Linear<W> {
    type W = W;
    const NEEDS_LOD: bool = false;
    #[inline]
    fn sample(tex: &Texture, st: Vec2, _: f32) -> Vec3 {
        bilinear::<W>(&tex.levels[0], st)
    }
    #[inline(always)]
    fn sample_queue(
        tex: &Texture,
        n: usize,
        (s, t): (&Q, &Q),
        _: &Q,
        sc: &mut SampleScratch,
        out: &mut [Q; 3],
    ) {
        linear_queue::<W>(&tex.levels[0], n, s, t, sc, out)
    }
}

impl<W: Wrap> Sampler for Mipmap<W> {
    type W = W;
    const NEEDS_LOD: bool = true;
    #[inline]
    fn sample(tex: &Texture, st: Vec2, lambda: f32) -> Vec3 {
        trilinear::<W>(tex, st, lambda)
    }
    #[inline(always)]
    fn sample_queue(
        tex: &Texture,
        n: usize,
        (s, t): (&Q, &Q),
        lambda: &Q,
        sc: &mut SampleScratch,
        out: &mut [Q; 3],
    ) {
        trilinear_queue::<W>(tex, n, s, t, lambda, sc, out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::texture::mipmap::build_chain;

    fn two_by_one() -> Level {
        Level::new(2, 1, vec![[0, 0, 0], [255, 255, 255]])
    }

    /// A padded row's pair at `W::pair(i)` is texels index_low(i) and
    /// index_high(i + 1) of the row, for every ⌊u⌋ a prepared coordinate
    /// gives (repeat: [−1, w − 1]; clamp: [−w − 1, 2w − 1]).
    #[test]
    fn padded_pairs_are_the_wrapped_taps() {
        fn check<W: Wrap>(level: &Level, range: std::ops::RangeInclusive<i32>) {
            let w = level.width as i32;
            let stride = (w + 2) as usize;
            for j in 0..level.height {
                let row = &level.padded[W::PAD][j as usize * stride..][..stride];
                for i in range.clone() {
                    let p = W::pair(i, w) as usize;
                    let (a, b) = (W::index_low(i, w) as u32, W::index_high(i + 1, w) as u32);
                    let texel = |i: u32| {
                        let c = level.texel(i, j);
                        [c[0], c[1], c[2], 0]
                    };
                    assert_eq!((row[p], row[p + 1]), (texel(a), texel(b)), "i = {i}");
                }
            }
        }
        let texels = (0..15u8).map(|k| [k, 100 + k, 200 + k]).collect();
        let level = Level::new(5, 3, texels);
        check::<Repeat>(&level, -1..=4);
        check::<Clamp>(&level, -6..=9);
        let one = Level::new(1, 1, vec![[9, 8, 7]]);
        check::<Repeat>(&one, -1..=0);
        check::<Clamp>(&one, -2..=1);
        // An empty level has empty rows (and no pair to read).
        assert!(Level::new(0, 0, vec![]).padded.iter().all(Vec::is_empty));
    }

    #[test]
    fn linear_blends_between_texel_centers() {
        let l = two_by_one();
        // s = 0.5 is halfway between the centers 0.25 and 0.75.
        let c = bilinear::<Clamp>(&l, Vec2::new(0.5, 0.5));
        assert!((c.x - 0.5).abs() < 1e-6);
        // Clamped: left of the first center is the first texel.
        assert_eq!(bilinear::<Clamp>(&l, Vec2::new(0.1, 0.5)).x, 0.0);
        // Repeated: s = 0 is halfway between texel 1 (wrapped) and texel 0.
        let c = bilinear::<Repeat>(&l, Vec2::new(0.0, 0.5));
        assert!((c.x - 0.5).abs() < 1e-6);
        let c = bilinear::<Repeat>(&l, Vec2::new(3.0, 0.5));
        assert!((c.x - 0.5).abs() < 1e-6);
    }

    #[test]
    fn nearest_picks_the_texel_containing_s() {
        let l = two_by_one();
        assert_eq!(nearest::<Repeat>(&l, Vec2::new(0.49, 0.0)).x, 0.0);
        assert_eq!(nearest::<Repeat>(&l, Vec2::new(0.51, 0.0)).x, 1.0);
        assert_eq!(nearest::<Repeat>(&l, Vec2::new(-0.4, 0.0)).x, 1.0);
        assert_eq!(nearest::<Clamp>(&l, Vec2::new(7.0, 0.0)).x, 1.0);
        assert_eq!(nearest::<Clamp>(&l, Vec2::new(f32::NAN, 0.0)).x, 0.0);
    }

    /// Every sampler's queue kernel gives the bits of its one-fragment
    /// filter: one level for the whole queue, mixed levels (λ spread over
    /// the chain), coordinates far outside [0, 1] and NaN.
    #[test]
    fn queued_samples_equal_single_samples() {
        let mut seed = 3u32;
        let mut rnd = || {
            seed = seed.wrapping_mul(1664525).wrapping_add(1013904223);
            (seed >> 8) as f32 / (1u32 << 24) as f32
        };
        let (w, h) = (13u32, 6u32);
        let texels = (0..w * h)
            .map(|i| [(i * 37) as u8, (i * 91 + 5) as u8, (i * 13 + 200) as u8])
            .collect();
        let tex = Texture {
            levels: build_chain(Level::new(w, h, texels)),
        };
        // The same levels with their four-texel records (`Level::quads`),
        // which the bilinear filters then read instead of the pairs.
        let mut with_quads = tex.clone();
        for level in &mut with_quads.levels {
            level.with_quads(PAD_REPEAT);
            level.with_quads(PAD_CLAMP);
            assert!(level.quads.iter().all(|q| !q.is_empty()));
        }
        fn check<S: Sampler>(tex: &Texture, s: &Q, t: &Q, l: &Q, n: usize) {
            let mut sc = SampleScratch::new();
            let mut out = [[0.0; QUEUE]; 3];
            S::sample_queue(tex, n, (s, t), l, &mut sc, &mut out);
            for k in 0..n {
                let want = S::sample(tex, Vec2::new(s[k], t[k]), l[k]);
                for (c, want) in want.to_array().into_iter().enumerate() {
                    assert_eq!(out[c][k].to_bits(), want.to_bits(), "{k}: {s:?} {t:?}");
                }
            }
        }
        for round in 0..200 {
            let spread = [0.0, 1.0, 4.0, 1e4][round % 4];
            let mut s = [0.0; QUEUE];
            let mut t = [0.0; QUEUE];
            let mut l = [0.0; QUEUE];
            for k in 0..QUEUE {
                s[k] = (rnd() - 0.5) * 2.0 * spread + rnd();
                t[k] = (rnd() - 0.5) * 2.0 * spread + rnd();
                // One λ for the queue on even rounds, else each its own.
                l[k] = if round % 2 == 0 && k > 0 {
                    l[0]
                } else {
                    rnd() * 6.0 - 1.0
                };
            }
            if round % 5 == 0 {
                s[3] = f32::NAN;
                t[4] = f32::INFINITY;
                l[5] = f32::NAN;
            }
            let n = [QUEUE, 8, 1, 40, 13][round % 5];
            for tex in [&tex, &with_quads] {
                check::<Nearest<Repeat>>(tex, &s, &t, &l, n);
                check::<Nearest<Clamp>>(tex, &s, &t, &l, n);
                check::<Linear<Repeat>>(tex, &s, &t, &l, n);
                check::<Linear<Clamp>>(tex, &s, &t, &l, n);
                check::<Mipmap<Repeat>>(tex, &s, &t, &l, n);
                check::<Mipmap<Clamp>>(tex, &s, &t, &l, n);
            }
        }
    }

    /// [`log2`] gives the bits of libm's `log2f` (as this machine's
    /// glibc computes it) on a spread of arguments: every 4099th float
    /// (normal, subnormal, ±0, ∞, NaN, negative).
    #[test]
    fn log2_equals_libm_log2f() {
        let check = |x: f32| {
            let (got, want) = (log2(x), x.log2());
            assert!(
                got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
                "{x:e}: {got:e} vs {want:e}"
            );
        };
        for b in (0..=u32::MAX).step_by(4099) {
            check(f32::from_bits(b));
        }
        for x in [0.0, -0.0, 1.0, 2.0, 0.5, f32::INFINITY, f32::NAN, -1.0] {
            check(x);
        }
        for b in 1..4096 {
            check(f32::from_bits(b));
        }
    }

    #[test]
    fn trilinear_mixes_levels_by_the_fraction_of_lambda() {
        // 2×2: black, white, white, black → level 1 is (510 + 2)/4 = 128.
        let base = Level::new(2, 2, vec![[0; 3], [255; 3], [255; 3], [0; 3]]);
        let tex = Texture {
            levels: build_chain(base),
        };
        let st = Vec2::new(0.25, 0.25);
        assert_eq!(trilinear::<Clamp>(&tex, st, -1.0).x, 0.0);
        let half = trilinear::<Clamp>(&tex, st, 0.5).x;
        assert!((half - 0.5 * 128.0 / 255.0).abs() < 1e-6);
        assert_eq!(trilinear::<Clamp>(&tex, st, 5.0).x, 128.0 / 255.0);
        // ρ = 4 texels per pixel: λ = 2.
        let l = lambda(&tex.levels[0], Vec2::new(2.0, 0.0), Vec2::new(0.0, 1.0));
        assert_eq!(l, 2.0);
    }
}
