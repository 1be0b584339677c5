//! The instruction sets the lane kernels are compiled for, and the one
//! place with `unsafe` in the renderer.
//!
//! Every kernel is written once in plain Rust over `[f32; 8]` lanes; the
//! compiler vectorizes it for the baseline (x86-64-v2, SSE4.2), and the
//! same body is compiled again under `#[target_feature]` for AVX2 and for
//! AVX-512 (F, BW, DQ, VL). No variant uses FMA (not enabled: Rust never
//! contracts a·b + c on its own) nor approximate reciprocals (only written
//! divisions and square roots, which IEEE 754 rounds exactly), and no
//! kernel reduces across lanes, so every variant gives the same bits.
//! A few kernels are written in intrinsics instead, each against a plain
//! definition it is tested to equal: in SSE4.1, which every variant has,
//! [`depth_test8`] (the loop vectorizer made a branchy scalar test of it)
//! and [`narrow_covers`]; per variant, the 3-byte packing of the picture
//! ([`unpack_rgb_rows`]); and, taken only when AVX2 is the variant in use,
//! the fill's span kernels, [`walk_spans`] (the queue's walk),
//! [`gouraud_spans`] (the in-place Gouraud fill of wide triangles) and
//! [`gouraud_narrow`] (of narrow ones, a group a row), which the compiled
//! walk spilled its state around every group of, the bilinear filters'
//! [`load_quads`] (a 4×4 transpose of eight fragments' texel records),
//! and assembly's first pass, [`bound_lanes`] (eight triangles' screen
//! vertices gathered, their boxes and small boxes' centers; taken under
//! AVX-512 too, and not at all in the baseline, which bounds one
//! triangle at a time).
//!
//! The variant is chosen once per process: AVX2 where the CPU has it (else
//! the baseline), or the one `TILER_SIMD` names (`v2`, `avx2`, `avx512`;
//! one the CPU lacks falls back to the default), so that tests can run
//! every variant on any machine. AVX-512 is there when asked for, not by
//! default: on the Xeons this was measured on, its build of the same
//! kernels (512-bit registers, LLVM's gathers) was slower than AVX2's on
//! every scene tried (interleaved, 1 thread, fastest frames: small 5.3 vs
//! 6.8 ms, photo_shapes 9.1 vs 10.3, bump_env 12.6 vs 15.0, phong_8lights
//! 153 vs 202); on the AMD EPYC of session 16 the two were within ±3 %
//! of each other on every scene tried, and on the Sapphire Rapids Xeon of
//! session 18 AVX-512 was 18 % slower (hill_pixmap, photo_shapes), so
//! AVX2 stays the default.
//! AVX2 masked loads and stores are microcoded on AMD cores (session 17:
//! trilinear's conditional mix and the vertex stage's eight-point batches
//! were compiled to them, −7 % and up to −20 % once gone), so a kernel
//! blends instead ([`select_lanes`]) and no loop gives the compiler cause
//! to make them (ARCHITECTURE.md, "Rules for a kernel").
//! [`force`] changes it inside a process (for tests that compare the
//! variants; a library test does it through `Variants`, which keeps the
//! others that force one from running beside it).

#![allow(unsafe_code)]

use std::sync::atomic::{AtomicBool, AtomicU8, Ordering};

use crate::assembly::ScreenVertex;
use crate::raster::setup::{LaneBounds, BOUND_LANES};

/// An instruction-set variant of the lane kernels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Isa {
    /// x86-64-v2 (the build's baseline), or any other architecture.
    Baseline,
    Avx2,
    Avx512,
}

impl Isa {
    /// The name `TILER_SIMD` takes.
    pub fn name(self) -> &'static str {
        match self {
            Isa::Baseline => "v2",
            Isa::Avx2 => "avx2",
            Isa::Avx512 => "avx512",
        }
    }

    fn from_name(s: &str) -> Option<Isa> {
        match s.trim().to_ascii_lowercase().as_str() {
            "v2" | "baseline" | "sse" => Some(Isa::Baseline),
            "avx2" => Some(Isa::Avx2),
            "avx512" | "avx-512" => Some(Isa::Avx512),
            _ => None,
        }
    }

    fn code(self) -> u8 {
        match self {
            Isa::Baseline => 1,
            Isa::Avx2 => 2,
            Isa::Avx512 => 3,
        }
    }
}

/// Whether this CPU can run `isa`.
pub fn supported(isa: Isa) -> bool {
    match isa {
        Isa::Baseline => true,
        #[cfg(target_arch = "x86_64")]
        Isa::Avx2 => std::arch::is_x86_feature_detected!("avx2"),
        #[cfg(target_arch = "x86_64")]
        Isa::Avx512 => {
            std::arch::is_x86_feature_detected!("avx512f")
                && std::arch::is_x86_feature_detected!("avx512bw")
                && std::arch::is_x86_feature_detected!("avx512dq")
                && std::arch::is_x86_feature_detected!("avx512vl")
        }
        #[cfg(not(target_arch = "x86_64"))]
        _ => false,
    }
}

/// Every variant this CPU can run, baseline first.
pub fn available() -> Vec<Isa> {
    [Isa::Baseline, Isa::Avx2, Isa::Avx512]
        .into_iter()
        .filter(|&i| supported(i))
        .collect()
}

/// The default variant: AVX2 if the CPU has it (see the module's note on
/// AVX-512), else the baseline.
fn best() -> Isa {
    if supported(Isa::Avx2) {
        Isa::Avx2
    } else {
        Isa::Baseline
    }
}

/// 0: not chosen yet.
static CHOSEN: AtomicU8 = AtomicU8::new(0);

/// The variant in use (a load and a compare, inlined: the fills ask per
/// triangle).
#[inline(always)]
pub fn isa() -> Isa {
    match CHOSEN.load(Ordering::Relaxed) {
        1 => Isa::Baseline,
        2 => Isa::Avx2,
        3 => Isa::Avx512,
        _ => choose(),
    }
}

/// The first [`isa`]: `TILER_SIMD`'s variant if the CPU has it, else the
/// default, kept from now on.
#[cold]
#[inline(never)]
fn choose() -> Isa {
    let wanted = std::env::var("TILER_SIMD")
        .ok()
        .and_then(|s| Isa::from_name(&s));
    let isa = match wanted {
        Some(i) if supported(i) => i,
        _ => best(),
    };
    CHOSEN.store(isa.code(), Ordering::Relaxed);
    isa
}

/// Uses `isa` from now on in this process (if the CPU has it; returns
/// whether it does).
pub fn force(isa: Isa) -> bool {
    if !supported(isa) {
        return false;
    }
    CHOSEN.store(isa.code(), Ordering::Relaxed);
    true
}

/// A test's hold on the process's variant: while it lives no other test
/// that holds one runs, so the variants it forces stay forced (the tests
/// of one binary run in parallel and [`force`] is process-wide); dropped,
/// it puts back the variant in use before it. Tests that only compare
/// results need none: every variant gives the same bits, whichever runs.
#[cfg(test)]
pub(crate) struct Variants {
    _lock: std::sync::MutexGuard<'static, ()>,
    before: Isa,
}

#[cfg(test)]
impl Variants {
    /// Waits for the other tests' holds to end (a panicked test's too).
    pub(crate) fn hold() -> Self {
        static LOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());
        let lock = LOCK.lock().unwrap_or_else(|e| e.into_inner());
        Self {
            _lock: lock,
            before: isa(),
        }
    }

    /// Uses `isa` until the next `force` or the drop (whether the CPU has
    /// it, as [`force`]).
    pub(crate) fn force(&self, isa: Isa) -> bool {
        force(isa)
    }
}

#[cfg(test)]
impl Drop for Variants {
    fn drop(&mut self) {
        force(self.before);
    }
}

/// Set: the fragment programs shade pixel by pixel, never a queue or a
/// group of lanes at a time (`per_pixel_only`).
static PER_PIXEL: AtomicBool = AtomicBool::new(false);

/// From now on in this process, shade every fragment with the scalar
/// per-pixel programs (`on`) or, as by default, with the queued and lane
/// programs where a draw allows them. Both give the same bytes: the tests
/// render every scene both ways under every variant.
pub fn force_per_pixel(on: bool) {
    PER_PIXEL.store(on, Ordering::Relaxed);
}

/// Whether [`force_per_pixel`] is on.
#[inline]
pub(crate) fn per_pixel_only() -> bool {
    PER_PIXEL.load(Ordering::Relaxed)
}

/// `f` as an `i32` after clamping it to ±2³⁰ (NaN to −2³⁰) with
/// comparisons: the plain truncating conversion (`cvttps2dq`), which loops
/// vectorize, where `as i32` adds saturation and NaN fix-ups.
#[inline(always)]
pub fn to_i32_clamped(f: f32) -> i32 {
    const LIMIT: f32 = (1 << 30) as f32;
    let f = if f >= -LIMIT { f } else { -LIMIT };
    let f = if f <= LIMIT { f } else { LIMIT };
    // SAFETY: f is finite and within ±2³⁰ here, so it is representable
    // as an i32 after truncation.
    unsafe { f.to_int_unchecked::<i32>() }
}

/// `out[k] = data[idx[k]]` as a little-endian `u32`, each index first
/// clamped to the last element (in place: `idx[k]` becomes the index
/// read). The clamp is a loop of its own, which vectorizes (`vpminud`),
/// and the loads then need no bounds check. `data` must not be empty;
/// `idx` and `out` have the same length.
#[inline(always)]
pub fn load_clamped(data: &[[u8; 4]], idx: &mut [u32], out: &mut [u32]) {
    assert!(!data.is_empty() && idx.len() == out.len());
    let last = (data.len() - 1).min(u32::MAX as usize) as u32;
    for i in idx.iter_mut() {
        *i = if *i < last { *i } else { last };
    }
    for (o, &i) in out.iter_mut().zip(idx.iter()) {
        // SAFETY: i ≤ last = data.len() − 1 (clamped just above), so the
        // index is in bounds.
        *o = u32::from_le_bytes(*unsafe { data.get_unchecked(i as usize) });
    }
}

/// `(lo[k], hi[k]) = (data[idx[k]], data[idx[k] + 1])` as little-endian
/// `u32`s, read as one 8-byte load, each index first clamped to the last
/// pair (in place, as [`load_clamped`]). `data` must hold at least two
/// elements; `idx`, `lo` and `hi` have the same length.
#[inline(always)]
pub fn load_pairs(data: &[[u8; 4]], idx: &mut [u32], (lo, hi): (&mut [u32], &mut [u32])) {
    assert!(data.len() >= 2 && idx.len() == lo.len() && idx.len() == hi.len());
    let last = (data.len() - 2).min(u32::MAX as usize) as u32;
    for i in idx.iter_mut() {
        *i = if *i < last { *i } else { last };
    }
    let base = data.as_ptr();
    for ((l, h), &i) in lo.iter_mut().zip(hi.iter_mut()).zip(idx.iter()) {
        // SAFETY: i ≤ last = data.len() − 2 (clamped just above), so the
        // 8 bytes of elements i and i + 1 are in bounds; `read_unaligned`
        // asks no alignment.
        let v = unsafe { base.add(i as usize).cast::<u64>().read_unaligned() };
        let v = u64::from_le(v);
        (*l, *h) = (v as u32, (v >> 32) as u32);
    }
}

/// `out[k] = c[k]` for each lane k of `pass` (bit k), the others left as
/// they were: under AVX2 a load, a blend and a store. (Written as a select
/// in plain code, the compiler made it an AVX2 masked store, microcoded on
/// AMD cores.)
#[inline(always)]
pub fn select_lanes(out: &mut [u32; 8], c: &[u32; 8], pass: u32) {
    #[cfg(target_arch = "x86_64")]
    if isa() == Isa::Avx2 {
        // SAFETY: `isa()` is `Avx2` only where the CPU has AVX2.
        unsafe { select_lanes_avx2(out, c, pass) };
        return;
    }
    for (k, (o, &c)) in out.iter_mut().zip(c).enumerate() {
        if pass & (1 << k) != 0 {
            *o = c;
        }
    }
}

/// The AVX2 [`select_lanes`].
///
/// # Safety
/// AVX2 must be available.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn select_lanes_avx2(out: &mut [u32; 8], c: &[u32; 8], pass: u32) {
    use std::arch::x86_64::*;
    let bits = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
    let lanes = _mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32(pass as i32), bits), bits);
    let (op, cp) = (
        out.as_mut_ptr() as *mut __m256i,
        c.as_ptr() as *const __m256i,
    );
    // SAFETY: both arrays hold eight u32s (32 bytes); unaligned loads and
    // stores.
    unsafe {
        let v = _mm256_blendv_epi8(_mm256_loadu_si256(op), _mm256_loadu_si256(cp), lanes);
        _mm256_storeu_si256(op, v);
    }
}

/// `(t0[k], t1[k], t2[k], t3[k]) = data[idx[k]]`, each index first
/// clamped to the last record (in place, as [`load_pairs`]). `data` must
/// not be empty; `idx` and the four rows have the same length.
#[inline(always)]
pub fn load_quads(data: &[[u32; 4]], idx: &mut [u32], out: [&mut [u32]; 4]) {
    assert!(!data.is_empty() && out.iter().all(|o| o.len() == idx.len()));
    let last = (data.len() - 1).min(u32::MAX as usize) as u32;
    for i in idx.iter_mut() {
        *i = if *i < last { *i } else { last };
    }
    #[cfg(target_arch = "x86_64")]
    if isa() == Isa::Avx2 {
        // SAFETY: `isa()` is `Avx2` only where the CPU has AVX2; every
        // index is at most `last` (clamped above), the rows as long as
        // `idx` (asserted).
        unsafe { load_quads_avx2(data, idx, out) };
        return;
    }
    load_quads_rows(data, idx, out);
}

/// The loop of [`load_quads`] (its definition), on indices already
/// clamped to `data`.
#[inline(always)]
fn load_quads_rows(data: &[[u32; 4]], idx: &[u32], [t0, t1, t2, t3]: [&mut [u32]; 4]) {
    let rows = t0
        .iter_mut()
        .zip(t1.iter_mut())
        .zip(t2.iter_mut())
        .zip(t3.iter_mut());
    for ((((a, b), c), d), &i) in rows.zip(idx.iter()) {
        let q = data[(i as usize).min(data.len() - 1)];
        (*a, *b, *c, *d) = (q[0], q[1], q[2], q[3]);
    }
}

/// The AVX2 [`load_quads`]: eight records a step, two to a register,
/// turned into the four rows by a 4×4 transpose in each half.
///
/// # Safety
/// AVX2 must be available; every index below `data.len()`; the four rows
/// as long as `idx`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline(never)]
unsafe fn load_quads_avx2(data: &[[u32; 4]], idx: &[u32], out: [&mut [u32]; 4]) {
    use std::arch::x86_64::*;
    let n = idx.len();
    let whole = n / 8 * 8;
    let base = data.as_ptr() as *const __m128i;
    let [t0, t1, t2, t3] = out;
    // SAFETY: each record read is at an index below data.len(); the rows'
    // stores are of [k..k + 8] with k + 8 <= whole <= n.
    unsafe {
        let mut k = 0;
        while k < whole {
            let i = idx.as_ptr().add(k);
            // Records k + j and k + j + 4 in the halves of register j.
            let mut r = [_mm256_setzero_si256(); 4];
            for (j, r) in r.iter_mut().enumerate() {
                let lo = _mm_loadu_si128(base.add(*i.add(j) as usize));
                let hi = _mm_loadu_si128(base.add(*i.add(j + 4) as usize));
                *r = _mm256_inserti128_si256::<1>(_mm256_castsi128_si256(lo), hi);
            }
            // A 4×4 transpose of 32-bit values in each half.
            let a = _mm256_unpacklo_epi32(r[0], r[1]);
            let b = _mm256_unpackhi_epi32(r[0], r[1]);
            let c = _mm256_unpacklo_epi32(r[2], r[3]);
            let d = _mm256_unpackhi_epi32(r[2], r[3]);
            let rows = [
                _mm256_unpacklo_epi64(a, c),
                _mm256_unpackhi_epi64(a, c),
                _mm256_unpacklo_epi64(b, d),
                _mm256_unpackhi_epi64(b, d),
            ];
            for (t, v) in [&mut *t0, &mut *t1, &mut *t2, &mut *t3]
                .into_iter()
                .zip(rows)
            {
                _mm256_storeu_si256(t.as_mut_ptr().add(k) as *mut __m256i, v);
            }
            k += 8;
        }
    }
    let tail = [
        &mut t0[whole..],
        &mut t1[whole..],
        &mut t2[whole..],
        &mut t3[whole..],
    ];
    load_quads_rows(data, &idx[whole..], tail);
}

/// A triangle in a tile as the fill kernels place and test it: the
/// tile's first pixel (`x0`, `ty0`) and width, which place a pixel in the
/// depth row; the triangle's reference point and depth plane (`za` +
/// `zdx`·fx + `zdy`·fy, as `Plane::at_lanes`).
#[derive(Clone, Copy, Debug)]
pub struct TileTri {
    pub tile: (u32, u32, u32),
    pub ref_x: f32,
    pub ref_y: f32,
    pub za: f32,
    pub zdx: f32,
    pub zdy: f32,
}

/// A triangle's rows for [`walk_spans`]: row `y0 + r` covers pixels
/// `spans[r].0..=spans[r].1` (empty when the first is past the second).
#[derive(Clone, Copy, Debug)]
pub struct Spans<'s> {
    pub spans: &'s [(i32, i32)],
    pub y0: i32,
    pub tri: TileTri,
}

impl Spans<'_> {
    /// Row `row`'s span clipped to the tile (as every span already is:
    /// this keeps a kernel's loads in bounds whatever the spans), its
    /// pixel row and its center's offset fy, as `walk_groups` computes it.
    #[inline(always)]
    fn row(&self, row: usize) -> ((i32, i32), i32, f32) {
        let (x0, _, width) = self.tri.tile;
        let (sx0, sx1) = self.spans[row];
        let py = self.y0 + row as i32;
        let fy = py as f32 + 0.5 - self.tri.ref_y;
        (
            (sx0.max(x0 as i32), sx1.min((x0 + width) as i32 - 1)),
            py,
            fy,
        )
    }
}

/// Where [`walk_spans`] is: the row (index in `spans`) and pixel it goes
/// on from, and the queue's count.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SpanAt {
    pub row: usize,
    pub px: i32,
    pub n: usize,
}

impl SpanAt {
    /// A walk's start: the first row, from its first pixel, the queue
    /// empty.
    pub const START: SpanAt = SpanAt {
        row: 0,
        px: i32::MIN,
        n: 0,
    };
}

/// Why [`walk_spans`] stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpanStop {
    /// Every row walked.
    Done,
    /// The queue holds more than `limit` entries: to be shaded, then the
    /// walk goes on from where it is.
    Full,
    /// At a row's last, partial group, which the depth row cannot hold as
    /// a whole group: for the caller to test lane by lane (then go on from
    /// the next row).
    Tail,
}

/// The rows of a fragment queue [`walk_spans`] appends to (tile index,
/// pixel x | y << 16, offsets), all of one length.
pub struct QueueRows<'a> {
    pub at: &'a mut [u32],
    pub pxy: &'a mut [u32],
    pub fx: &'a mut [f32],
    pub fy: &'a mut [f32],
}

/// The tiler's walk over a triangle's row spans, eight pixels at a time,
/// in AVX2 intrinsics where AVX2 is the variant in use (else None: the
/// caller walks the rows itself): each group's depth evaluated, tested
/// (`GL_LESS`) and written as `depth_test8` does, and its passing pixels
/// appended to the queue, in order — the same depths and the same queue,
/// entry for entry, as the walk of `raster::tile` with `Frags::push`.
/// It goes on from `at` (and leaves there where it stops: see
/// [`SpanStop`]). `limit + 8` must not exceed the rows' length.
#[inline(always)]
pub fn walk_spans(
    s: &Spans<'_>,
    depth: &mut [f32],
    rows: &mut QueueRows<'_>,
    at: &mut SpanAt,
    limit: usize,
) -> Option<SpanStop> {
    #[cfg(target_arch = "x86_64")]
    if isa() == Isa::Avx2 {
        let len = rows.at.len();
        assert!(rows.pxy.len() == len && rows.fx.len() == len && rows.fy.len() == len);
        assert!(limit + 8 <= len && at.n <= len);
        let (x0, ty0, width) = s.tri.tile;
        // Every span's pixels inside the tile's depth rows, every pixel
        // within 16 bits.
        assert!(s.y0 >= ty0 as i32 && (x0 + width) as usize <= 1 << 16);
        assert!((s.y0 as usize + s.spans.len()) <= 1 << 16);
        assert!(
            (s.y0 - ty0 as i32) as usize * width as usize + s.spans.len() * width as usize
                <= depth.len()
        );
        // SAFETY: `isa()` is `Avx2` only where the CPU has AVX2; the
        // asserts are what `walk_spans_avx2` asks.
        return Some(unsafe { walk_spans_avx2(s, depth, rows, at, limit) });
    }
    let _ = (s, depth, rows, at, limit);
    None
}

/// For each 8-bit mask, the lanes of its set bits in order (then zeros):
/// the permutation that packs a group's passing lanes to its front.
#[cfg(target_arch = "x86_64")]
const COMPRESS: [[u8; 8]; 256] = {
    let mut t = [[0u8; 8]; 256];
    let mut m = 0;
    while m < 256 {
        let (mut k, mut j) = (0, 0);
        while k < 8 {
            if m & (1 << k) != 0 {
                t[m][j] = k as u8;
                j += 1;
            }
            k += 1;
        }
        m += 1;
    }
    t
};

/// The constants of a triangle's depth test for the span kernels: lane
/// k's pixel-center offset past a group's first pixel, the reference x,
/// the depth plane's `a` and `dx`, +∞ and the lane numbers.
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy)]
struct DepthLanes {
    centers: std::arch::x86_64::__m256,
    ref_x: std::arch::x86_64::__m256,
    za: std::arch::x86_64::__m256,
    zdx: std::arch::x86_64::__m256,
    inf: std::arch::x86_64::__m256,
    iota: std::arch::x86_64::__m256i,
}

#[cfg(target_arch = "x86_64")]
impl DepthLanes {
    #[target_feature(enable = "avx2")]
    #[inline]
    fn new(t: &TileTri) -> DepthLanes {
        use std::arch::x86_64::*;
        DepthLanes {
            // Exact (px + k + ½ < 2²³), so `(px as f32 + k + ½) − ref_x`
            // is `walk_groups`' `((px + k) as f32 + 0.5) − ref_x`.
            centers: _mm256_setr_ps(0.5, 1.5, 2.5, 3.5, 4.5, 5.5, 6.5, 7.5),
            ref_x: _mm256_set1_ps(t.ref_x),
            za: _mm256_set1_ps(t.za),
            zdx: _mm256_set1_ps(t.zdx),
            inf: _mm256_set1_ps(f32::INFINITY),
            iota: _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7),
        }
    }

    /// The group of `m` pixels (at most 8) from `px`, whose depths are at
    /// `dp`: its offsets fx, and the lanes that pass `GL_LESS` (all ones),
    /// their depths written — `depth_test8`, masked when `m < 8` (lanes
    /// past the span compare +∞), on `Plane::at_lanes`' (a + dx·fx) + dy·fy.
    ///
    /// # Safety
    /// `dp` must point at 8 depths to read and write.
    #[target_feature(enable = "avx2")]
    #[inline]
    unsafe fn test(
        &self,
        px: i32,
        m: i32,
        zdy_fy: std::arch::x86_64::__m256,
        dp: *mut f32,
    ) -> (std::arch::x86_64::__m256, std::arch::x86_64::__m256) {
        use std::arch::x86_64::*;
        let fx = _mm256_sub_ps(
            _mm256_add_ps(_mm256_cvtepi32_ps(_mm256_set1_epi32(px)), self.centers),
            self.ref_x,
        );
        let mut z = _mm256_add_ps(_mm256_add_ps(self.za, _mm256_mul_ps(self.zdx, fx)), zdy_fy);
        if m < 8 {
            let cover = _mm256_cmpgt_epi32(_mm256_set1_epi32(m), self.iota);
            z = _mm256_blendv_ps(self.inf, z, _mm256_castsi256_ps(cover));
        }
        // SAFETY: the caller's 8 depths at `dp`.
        unsafe {
            let d = _mm256_loadu_ps(dp);
            let lt = _mm256_cmp_ps::<_CMP_LT_OS>(z, d);
            _mm256_storeu_ps(dp, _mm256_min_ps(z, d));
            (fx, lt)
        }
    }
}

/// The AVX2 [`walk_spans`].
///
/// # Safety
/// AVX2 must be available; the queue rows of one length, at least
/// `limit + 8`, and `at.n` within it; the spans' rows' depths inside
/// `depth` and every pixel's x and y below 2¹⁶ (the spans are clipped to
/// the tile's columns here).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline(never)]
unsafe fn walk_spans_avx2(
    s: &Spans<'_>,
    depth: &mut [f32],
    rows: &mut QueueRows<'_>,
    at: &mut SpanAt,
    limit: usize,
) -> SpanStop {
    use std::arch::x86_64::*;
    let (x0, ty0, width) = s.tri.tile;
    let lanes = DepthLanes::new(&s.tri);
    let iota = lanes.iota;
    let SpanAt {
        mut row,
        mut px,
        mut n,
    } = *at;
    let mut stop = SpanStop::Done;
    // SAFETY (the whole loop): a group's depth loads and stores are of
    // depth[i..i + 8], in bounds (a whole group lies inside its span, in
    // its row of the tile, and a partial one is taken only where
    // i + 8 <= depth.len()); the queue stores are of rows[n..n + 8] with
    // n <= limit, limit + 8 <= len.
    unsafe {
        'rows: while row < s.spans.len() {
            let ((sx0, sx1), py, fy) = s.row(row);
            px = px.max(sx0);
            let zdy_fy = _mm256_set1_ps(s.tri.zdy * fy);
            let fy = _mm256_set1_ps(fy);
            let row_y = (py as u32) << 16;
            let first = ((py as u32 - ty0) * width) as usize;
            while px <= sx1 {
                if n > limit {
                    stop = SpanStop::Full;
                    break 'rows;
                }
                let m = (sx1 - px + 1).min(8);
                let i = first + (px as u32 - x0) as usize;
                if m < 8 && i + 8 > depth.len() {
                    stop = SpanStop::Tail;
                    break 'rows;
                }
                let (fx, lt) = lanes.test(px, m, zdy_fy, depth.as_mut_ptr().add(i));
                let pass = _mm256_movemask_ps(lt) as u32;
                if pass != 0 {
                    let ati = _mm256_add_epi32(_mm256_set1_epi32(i as i32), iota);
                    let pxy = _mm256_add_epi32(_mm256_set1_epi32((px as u32 | row_y) as i32), iota);
                    let (ati, pxy, fx) = if pass == 0xff {
                        (ati, pxy, fx)
                    } else {
                        let perm = _mm256_cvtepu8_epi32(_mm_loadl_epi64(
                            COMPRESS[pass as usize].as_ptr() as *const __m128i,
                        ));
                        (
                            _mm256_permutevar8x32_epi32(ati, perm),
                            _mm256_permutevar8x32_epi32(pxy, perm),
                            _mm256_permutevar8x32_ps(fx, perm),
                        )
                    };
                    _mm256_storeu_si256(rows.at.as_mut_ptr().add(n) as *mut __m256i, ati);
                    _mm256_storeu_si256(rows.pxy.as_mut_ptr().add(n) as *mut __m256i, pxy);
                    _mm256_storeu_ps(rows.fx.as_mut_ptr().add(n), fx);
                    _mm256_storeu_ps(rows.fy.as_mut_ptr().add(n), fy);
                    n += pass.count_ones() as usize;
                }
                px += m;
            }
            row += 1;
            px = i32::MIN;
        }
    }
    *at = SpanAt { row, px, n };
    stop
}

/// A plane's coefficients for the span kernels: `a + dx·fx + dy·fy`.
pub type PlaneCoefs = (f32, f32, f32);

/// The Gouraud kernels' planes: 1/w, the three colors, and which colors
/// are screen-linear (not multiplied by w).
pub type GouraudPlanes = (PlaneCoefs, [PlaneCoefs; 3], [bool; 3]);

/// [`walk_spans`] for the interpolated vertex colors, written in place
/// (no queue), in AVX2 intrinsics where AVX2 is the variant in use (else
/// None): each group's depth tested and written as `depth_test8` does,
/// the stencil's `id` written where it passed (`ids` empty: none), its
/// colors `colors[c]` (times w = 1/(1/w), `inv_w`, unless `linear[c]`)
/// converted as `framebuffer::to_unorm8_fast` (as `max(c, 0)` then
/// `min(·, 1)`: `maxps` returns its second operand, 0, for a NaN, which
/// the comparisons of `to_unorm8_fast` also map to 0, and ±0 give the
/// same byte; then the same product, sum, floor and bits) and packed, and
/// written where the group passed
/// — the same depths, ids and colors as `fill_triangle_in_place` with the
/// Gouraud program. Stops at the end ([`SpanStop::Done`]) or at a row's
/// last, partial group past the depth row ([`SpanStop::Tail`]).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn gouraud_spans(
    s: &Spans<'_>,
    (inv_w, colors, linear): GouraudPlanes,
    depth: &mut [f32],
    color: &mut [u32],
    (ids, id): (&mut [u32], u32),
    at: &mut SpanAt,
) -> Option<SpanStop> {
    #[cfg(target_arch = "x86_64")]
    if isa() == Isa::Avx2 {
        let (x0, ty0, width) = s.tri.tile;
        assert!(color.len() == depth.len() && (ids.is_empty() || ids.len() == depth.len()));
        assert!(s.y0 >= ty0 as i32 && (x0 + width) as usize <= 1 << 16);
        assert!(
            (s.y0 - ty0 as i32) as usize * width as usize + s.spans.len() * width as usize
                <= depth.len()
        );
        // SAFETY: `isa()` is `Avx2` only where the CPU has AVX2; the
        // asserts are what `gouraud_spans_avx2` asks.
        return Some(unsafe {
            gouraud_spans_avx2(s, (inv_w, colors, linear), depth, color, (ids, id), at)
        });
    }
    let _ = (s, inv_w, colors, linear, depth, color, ids, id, at);
    None
}

/// The AVX2 [`gouraud_spans`].
///
/// # Safety
/// AVX2 must be available; `color` (and `ids` unless empty) as long as
/// `depth`; the spans' rows' depths inside `depth` (their columns are
/// clipped to the tile here).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline(never)]
#[allow(clippy::too_many_arguments)]
unsafe fn gouraud_spans_avx2(
    s: &Spans<'_>,
    (inv_w, colors, linear): GouraudPlanes,
    depth: &mut [f32],
    color: &mut [u32],
    (ids, id): (&mut [u32], u32),
    at: &mut SpanAt,
) -> SpanStop {
    use std::arch::x86_64::*;
    let (x0, ty0, width) = s.tri.tile;
    let depth_lanes = DepthLanes::new(&s.tri);
    let (wa, wdx) = (_mm256_set1_ps(inv_w.0), _mm256_set1_ps(inv_w.1));
    let ca = colors.map(|c| _mm256_set1_ps(c.0));
    let cdx = colors.map(|c| _mm256_set1_ps(c.1));
    let id = _mm256_set1_epi32(id as i32);
    let SpanAt { mut row, mut px, n } = *at;
    let mut stop = SpanStop::Done;
    // SAFETY (the whole loop): a group's loads and stores are of
    // depth, color and ids [i..i + 8], in bounds (a whole group lies inside
    // its span, in its row of the tile, and a partial one is taken only
    // where i + 8 <= depth.len(), which the others' lengths equal).
    unsafe {
        'rows: while row < s.spans.len() {
            let ((sx0, sx1), py, fy) = s.row(row);
            px = px.max(sx0);
            // The row's terms, as `Plane::at_lanes` computes them.
            let zdy_fy = _mm256_set1_ps(s.tri.zdy * fy);
            let wdy_fy = _mm256_set1_ps(inv_w.2 * fy);
            let cdy_fy = colors.map(|c| _mm256_set1_ps(c.2 * fy));
            let first = ((py as u32 - ty0) * width) as usize;
            while px <= sx1 {
                let m = (sx1 - px + 1).min(8);
                let i = first + (px as u32 - x0) as usize;
                if m < 8 && i + 8 > depth.len() {
                    stop = SpanStop::Tail;
                    break 'rows;
                }
                let (fx, lt) = depth_lanes.test(px, m, zdy_fy, depth.as_mut_ptr().add(i));
                let pass = _mm256_movemask_ps(lt);
                if pass != 0 {
                    let wx = _mm256_add_ps(wa, _mm256_mul_ps(wdx, fx));
                    let cx = [0, 1, 2].map(|c| _mm256_add_ps(ca[c], _mm256_mul_ps(cdx[c], fx)));
                    let packed = gouraud_colors((wx, wdy_fy), (cx, cdy_fy), linear);
                    let ids = (!ids.is_empty()).then(|| (ids.as_mut_ptr().add(i), id));
                    write_group(color.as_mut_ptr().add(i), ids, lt, pass, packed);
                }
                px += m;
            }
            row += 1;
            px = i32::MIN;
        }
    }
    *at = SpanAt { row, px, n };
    stop
}

/// `framebuffer::to_unorm8_fast` on 8 lanes: max(c, 0) (0 for a NaN),
/// min(·, 1), then the same product, sum, floor and bits.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
fn unorm8(c: std::arch::x86_64::__m256) -> std::arch::x86_64::__m256i {
    use std::arch::x86_64::*;
    let x = _mm256_min_ps(_mm256_max_ps(c, _mm256_setzero_ps()), _mm256_set1_ps(1.0));
    let y = _mm256_add_ps(_mm256_mul_ps(x, _mm256_set1_ps(255.0)), _mm256_set1_ps(0.5));
    let y = _mm256_round_ps::<{ _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC }>(y);
    let bits = _mm256_castps_si256(_mm256_add_ps(y, _mm256_set1_ps(8_388_608.0)));
    _mm256_and_si256(bits, _mm256_set1_epi32(0xff))
}

/// A group's packed Gouraud colors from its planes' terms, `Plane::at`'s
/// (a + dx·fx) + dy·fy: `wx` + `wdy_fy` the 1/w plane's, `cx[c]` +
/// `cdy_fy[c]` color c's; w = 1/(1/w) as `group_w`, each color times w
/// unless `linear[c]` (`group_plane`), then [`unorm8`] and packed as
/// `pack_unorm8`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
fn gouraud_colors(
    (wx, wdy_fy): (std::arch::x86_64::__m256, std::arch::x86_64::__m256),
    (cx, cdy_fy): (
        [std::arch::x86_64::__m256; 3],
        [std::arch::x86_64::__m256; 3],
    ),
    linear: [bool; 3],
) -> std::arch::x86_64::__m256i {
    use std::arch::x86_64::*;
    let w = _mm256_div_ps(_mm256_set1_ps(1.0), _mm256_add_ps(wx, wdy_fy));
    let mut packed = _mm256_setzero_si256();
    for c in 0..3 {
        let v = _mm256_add_ps(cx[c], cdy_fy[c]);
        let v = if linear[c] { v } else { _mm256_mul_ps(v, w) };
        let b = unorm8(v);
        packed = _mm256_or_si256(
            packed,
            match c {
                0 => b,
                1 => _mm256_slli_epi32::<8>(b),
                _ => _mm256_slli_epi32::<16>(b),
            },
        );
    }
    packed
}

/// Writes a group's `packed` colors at `cp` where it passed (`lt`: all
/// ones there; `pass`: its bits), and the stencil's id at `ids` (if any)
/// there too.
///
/// # Safety
/// `cp` (and the ids' pointer) must point at 8 values to read and write.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn write_group(
    cp: *mut u32,
    ids: Option<(*mut u32, std::arch::x86_64::__m256i)>,
    lt: std::arch::x86_64::__m256,
    pass: i32,
    packed: std::arch::x86_64::__m256i,
) {
    use std::arch::x86_64::*;
    let lanes = _mm256_castps_si256(lt);
    // SAFETY: the caller's 8 values at `cp` and at the ids' pointer.
    unsafe {
        // Loaded, blended and stored (a masked store is microcoded on AMD
        // cores; nothing else writes these values meanwhile).
        if let Some((ip, id)) = ids {
            let ip = ip as *mut __m256i;
            _mm256_storeu_si256(ip, _mm256_blendv_epi8(_mm256_loadu_si256(ip), id, lanes));
        }
        let cp = cp as *mut __m256i;
        let out = if pass == 0xff {
            packed
        } else {
            _mm256_blendv_epi8(_mm256_loadu_si256(cp), packed, lanes)
        };
        _mm256_storeu_si256(cp, out);
    }
}

/// A narrow triangle's rows for [`gouraud_narrow`]: row `y0 + r` covers
/// the lanes of `covers[r]` (bit k: pixel `x0 + k`, already masked to the
/// tile).
#[derive(Clone, Copy, Debug)]
pub struct NarrowRows<'c> {
    pub covers: &'c [u8],
    pub x0: i32,
    pub y0: i32,
    pub tri: TileTri,
}

/// [`gouraud_spans`] for a narrow triangle (its pixels in the tile in one
/// group a row, from `x0`): one group a row, its lanes those of the row's
/// cover, the planes' x terms computed once for all rows — the same
/// depths, ids and colors as `fill_triangle_in_place` (`walk_narrow`)
/// with the Gouraud program. False, with nothing done, where AVX2 is not
/// the variant in use; every row's group must lie in the depth buffer
/// (the caller checks the last).
#[inline(always)]
pub fn gouraud_narrow(
    r: &NarrowRows<'_>,
    planes: GouraudPlanes,
    depth: &mut [f32],
    color: &mut [u32],
    (ids, id): (&mut [u32], u32),
) -> bool {
    #[cfg(target_arch = "x86_64")]
    if isa() == Isa::Avx2 {
        let (x0, ty0, width) = r.tri.tile;
        assert!(color.len() == depth.len() && (ids.is_empty() || ids.len() == depth.len()));
        assert!(r.y0 >= ty0 as i32 && r.x0 >= x0 as i32);
        let last = (r.y0 as u32 - ty0 + r.covers.len() as u32).saturating_sub(1);
        assert!((last * width + (r.x0 as u32 - x0)) as usize + 8 <= depth.len());
        // SAFETY: `isa()` is `Avx2` only where the CPU has AVX2; the
        // asserts are what `gouraud_narrow_avx2` asks.
        unsafe { gouraud_narrow_avx2(r, planes, depth, color, (ids, id)) };
        return true;
    }
    let _ = (r, planes, depth, color, ids, id);
    false
}

/// The AVX2 [`gouraud_narrow`].
///
/// # Safety
/// AVX2 must be available; `color` (and `ids` unless empty) as long as
/// `depth`; every row's group of 8 from `x0` inside `depth`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline(never)]
unsafe fn gouraud_narrow_avx2(
    r: &NarrowRows<'_>,
    (inv_w, colors, linear): GouraudPlanes,
    depth: &mut [f32],
    color: &mut [u32],
    (ids, id): (&mut [u32], u32),
) {
    use std::arch::x86_64::*;
    let (tx0, ty0, width) = r.tri.tile;
    let lanes = DepthLanes::new(&r.tri);
    // The x terms, a + dx·fx, of every plane: the same in every row.
    let fx = _mm256_sub_ps(
        _mm256_add_ps(_mm256_cvtepi32_ps(_mm256_set1_epi32(r.x0)), lanes.centers),
        lanes.ref_x,
    );
    let zx = _mm256_add_ps(lanes.za, _mm256_mul_ps(lanes.zdx, fx));
    let term =
        |p: PlaneCoefs| _mm256_add_ps(_mm256_set1_ps(p.0), _mm256_mul_ps(_mm256_set1_ps(p.1), fx));
    let (wx, cx) = (term(inv_w), colors.map(term));
    let id = _mm256_set1_epi32(id as i32);
    let bits = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
    let column = (r.x0 as u32 - tx0) as usize;
    for (row, &c) in r.covers.iter().enumerate() {
        if c == 0 {
            continue;
        }
        let py = r.y0 + row as i32;
        let fy = py as f32 + 0.5 - r.tri.ref_y;
        let z = _mm256_add_ps(zx, _mm256_set1_ps(r.tri.zdy * fy));
        // Lanes not covered compare +∞ (`depth_test8`, masked).
        let cover = _mm256_and_si256(_mm256_set1_epi32(c as i32), bits);
        let cover = _mm256_cmpeq_epi32(cover, bits);
        let z = _mm256_blendv_ps(lanes.inf, z, _mm256_castsi256_ps(cover));
        let i = ((py as u32 - ty0) * width) as usize + column;
        // SAFETY: depth, color and ids [i..i + 8] lie in the buffers (the
        // caller's rows, all of one length).
        unsafe {
            let dp = depth.as_mut_ptr().add(i);
            let d = _mm256_loadu_ps(dp);
            let lt = _mm256_cmp_ps::<_CMP_LT_OS>(z, d);
            _mm256_storeu_ps(dp, _mm256_min_ps(z, d));
            let pass = _mm256_movemask_ps(lt);
            if pass != 0 {
                let wdy_fy = _mm256_set1_ps(inv_w.2 * fy);
                let cdy_fy = colors.map(|p| _mm256_set1_ps(p.2 * fy));
                let packed = gouraud_colors((wx, wdy_fy), (cx, cdy_fy), linear);
                let ids = (!ids.is_empty()).then(|| (ids.as_mut_ptr().add(i), id));
                write_group(color.as_mut_ptr().add(i), ids, lt, pass, packed);
            }
        }
    }
}

/// Asks the CPU to bring the cache lines of `*value` (up to its first
/// 128 bytes) toward the core, for a read soon after: a hint with no
/// effect on any result (a no-op off x86-64).
#[inline(always)]
pub fn prefetch<T>(value: &T) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        let p = value as *const T as *const i8;
        let lines = std::mem::size_of::<T>().min(128).div_ceil(64);
        for l in 0..lines {
            // SAFETY: a prefetch never faults and reads nothing the program
            // sees; the address is within (or one line past the start of)
            // a live reference. SSE is part of the x86-64 baseline.
            unsafe { _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(64 * l)) };
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = value;
}

/// The depth test of a group of 8 pixels: lane k (where bit k of `cover`
/// is set, every lane unless `MASKED`) passes when `zs[k] < depth[k]`, and
/// then `depth[k] = zs[k]`; returns the lanes that passed as bits. The
/// same result as the scalar [`depth_test8_scalar`], bit for bit: lanes
/// not covered compare +∞ (never less), and `minps(z, d)` is exactly
/// `if z < d { z } else { d }` (NaN and equal values give d). In SSE4.1
/// (the build's baseline), so every variant compiles the same
/// instructions' results (AVX2 and AVX-512 fuse the two halves).
#[inline(always)]
pub fn depth_test8<const MASKED: bool>(depth: &mut [f32; 8], zs: &[f32; 8], cover: u32) -> u32 {
    #[cfg(all(target_arch = "x86_64", target_feature = "sse4.1"))]
    {
        use std::arch::x86_64::*;
        // SAFETY: SSE4.1 is enabled for the whole build (the cfg above);
        // the loads and stores are unaligned ones within the two arrays.
        unsafe {
            let dp = depth.as_mut_ptr();
            let (d0, d1) = (_mm_loadu_ps(dp), _mm_loadu_ps(dp.add(4)));
            let (mut z0, mut z1) = (_mm_loadu_ps(zs.as_ptr()), _mm_loadu_ps(zs.as_ptr().add(4)));
            if MASKED {
                let bits0 = _mm_setr_epi32(1, 2, 4, 8);
                let bits1 = _mm_setr_epi32(16, 32, 64, 128);
                let c = _mm_set1_epi32(cover as i32);
                let m0 = _mm_castsi128_ps(_mm_cmpeq_epi32(_mm_and_si128(c, bits0), bits0));
                let m1 = _mm_castsi128_ps(_mm_cmpeq_epi32(_mm_and_si128(c, bits1), bits1));
                let inf = _mm_set1_ps(f32::INFINITY);
                z0 = _mm_blendv_ps(inf, z0, m0);
                z1 = _mm_blendv_ps(inf, z1, m1);
            }
            let p0 = _mm_movemask_ps(_mm_cmplt_ps(z0, d0)) as u32;
            let p1 = _mm_movemask_ps(_mm_cmplt_ps(z1, d1)) as u32;
            _mm_storeu_ps(dp, _mm_min_ps(z0, d0));
            _mm_storeu_ps(dp.add(4), _mm_min_ps(z1, d1));
            p0 | p1 << 4
        }
    }
    #[cfg(not(all(target_arch = "x86_64", target_feature = "sse4.1")))]
    depth_test8_scalar::<MASKED>(depth, zs, cover)
}

/// [`depth_test8`] lane by lane: the definition.
#[inline(always)]
pub fn depth_test8_scalar<const MASKED: bool>(
    depth: &mut [f32; 8],
    zs: &[f32; 8],
    cover: u32,
) -> u32 {
    let mut pass = 0u32;
    for k in 0..8 {
        if (!MASKED || (cover >> k) & 1 != 0) && zs[k] < depth[k] {
            depth[k] = zs[k];
            pass |= 1 << k;
        }
    }
    pass
}

/// Whether [`bound_lanes`] runs in AVX2 (AVX2 or AVX-512 is the variant
/// in use): where it does not, assembly bounds one triangle at a time
/// (its plain definition is slower than that).
#[inline(always)]
pub fn bound_lanes_fast() -> bool {
    matches!(isa(), Isa::Avx2 | Isa::Avx512)
}

/// [`bound_screen_lanes`](crate::raster::setup::bound_screen_lanes), its
/// definition, on the triangles `tris` of vertices `screen`: in AVX2
/// intrinsics when AVX2 or AVX-512 is the variant in use (the corners
/// gathered from `screen`: the plain loops, fed by scalar stores that
/// their wide loads then waited on, took more time than one triangle at
/// a time), else the screen vertices read one by one into lanes.
/// Integers only, the same values in every lane: the same bits on every
/// variant. Panics, as indexing does, on a vertex index past `screen`.
#[inline(always)]
pub fn bound_lanes(
    tris: &[[u32; 3]; BOUND_LANES],
    screen: &[ScreenVertex],
    width: u32,
    height: u32,
) -> LaneBounds {
    #[cfg(target_arch = "x86_64")]
    if bound_lanes_fast() && screen.len() <= (i32::MAX / 3) as usize {
        let last = tris.iter().flatten().copied().max().unwrap_or(0);
        if (last as usize) < screen.len() {
            // SAFETY: `isa()` names these only where the CPU has AVX2;
            // every index is below `screen.len()`, whose words are
            // addressed in i32 (checked above).
            return unsafe { bound_lanes_avx2(tris, screen, width, height) };
        }
    }
    let mut codes = [[0; BOUND_LANES]; 3];
    let mut x = [[0; BOUND_LANES]; 3];
    let mut y = [[0; BOUND_LANES]; 3];
    for (k, tri) in tris.iter().enumerate() {
        for c in 0..3 {
            let s = screen[tri[c] as usize];
            (codes[c][k], x[c][k], y[c][k]) = (s.code as i32, s.x, s.y);
        }
    }
    crate::raster::setup::bound_screen_lanes(&codes, &x, &y, width, height)
}

/// The AVX2 [`bound_lanes`]: the steps of `bound_screen_lanes` on all
/// eight lanes at once, the small boxes' part skipped when no lane has
/// one and their centers tested only as far as the biggest box needs
/// (which changes no lane's result).
///
/// # Safety
/// AVX2 must be available, every index of `tris` below `screen.len()`,
/// and `3 · screen.len()` within i32.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn bound_lanes_avx2(
    tris: &[[u32; 3]; BOUND_LANES],
    screen: &[ScreenVertex],
    width: u32,
    height: u32,
) -> LaneBounds {
    use crate::raster::setup::{LANE_EXTENT, LANE_REACH, SMALL_BOX, SUBPIXEL_BITS, SUBPIXEL_ONE};
    use std::arch::x86_64::*;
    // Macros, not closures: a closure is compiled without this function's
    // target features, and called.
    macro_rules! load {
        ($a:expr) => {
            // SAFETY: eight i32s (32 bytes), an unaligned load.
            unsafe { _mm256_loadu_si256($a.as_ptr() as *const __m256i) }
        };
    }
    macro_rules! store {
        ($a:expr, $v:expr) => {
            // SAFETY: as `load`, a store.
            unsafe { _mm256_storeu_si256($a.as_mut_ptr() as *mut __m256i, $v) }
        };
    }
    macro_rules! set {
        ($v:expr) => {
            _mm256_set1_epi32($v)
        };
    }
    macro_rules! bits {
        ($m:expr) => {
            _mm256_movemask_ps(_mm256_castsi256_ps($m)) as u32
        };
    }
    // The shifts below are by SUBPIXEL_BITS.
    const _: () = assert!(SUBPIXEL_BITS == 8);
    let half = (SUBPIXEL_ONE / 2) as i32;
    let zero = _mm256_setzero_si256();
    let ones = set!(-1);
    // Corner c of the eight triangles is word 3k + c of `tris`: lanes from
    // its three 8-word rows by a permutation each and two blends.
    let flat_tris = tris.as_flattened();
    let rows = [
        load!(flat_tris[0..8]),
        load!(flat_tris[8..16]),
        load!(flat_tris[16..24]),
    ];
    macro_rules! corner {
        ($p0:expr, $p1:expr, $p2:expr, $from1:literal, $from2:literal) => {{
            let a = _mm256_permutevar8x32_epi32(rows[0], $p0);
            let b = _mm256_permutevar8x32_epi32(rows[1], $p1);
            let c = _mm256_permutevar8x32_epi32(rows[2], $p2);
            _mm256_blend_epi32::<$from2>(_mm256_blend_epi32::<$from1>(a, b), c)
        }};
    }
    let index = [
        // Words 0 3 6 | 9 12 15 | 18 21.
        corner!(
            _mm256_setr_epi32(0, 3, 6, 0, 0, 0, 0, 0),
            _mm256_setr_epi32(0, 0, 0, 1, 4, 7, 0, 0),
            _mm256_setr_epi32(0, 0, 0, 0, 0, 0, 2, 5),
            0b0011_1000,
            0b1100_0000
        ),
        // Words 1 4 7 | 10 13 | 16 19 22.
        corner!(
            _mm256_setr_epi32(1, 4, 7, 0, 0, 0, 0, 0),
            _mm256_setr_epi32(0, 0, 0, 2, 5, 0, 0, 0),
            _mm256_setr_epi32(0, 0, 0, 0, 0, 0, 3, 6),
            0b0001_1000,
            0b1110_0000
        ),
        // Words 2 5 | 8 11 14 | 17 20 23.
        corner!(
            _mm256_setr_epi32(2, 5, 0, 0, 0, 0, 0, 0),
            _mm256_setr_epi32(0, 0, 0, 3, 6, 0, 0, 0),
            _mm256_setr_epi32(0, 0, 0, 0, 0, 1, 4, 7),
            0b0001_1100,
            0b1110_0000
        ),
    ];
    // Each corner's screen vertex, three words (x, y, code) at word 3i.
    let base = screen.as_ptr() as *const i32;
    let mut sx = [zero; 3];
    let mut sy = [zero; 3];
    let mut sc = [zero; 3];
    for c in 0..3 {
        let w = _mm256_add_epi32(_mm256_slli_epi32::<1>(index[c]), index[c]);
        // SAFETY: every index is below `screen.len()` (the caller's
        // contract), so words 3i, 3i + 1 and 3i + 2 are in `screen`.
        unsafe {
            sx[c] = _mm256_i32gather_epi32::<4>(base, w);
            sy[c] = _mm256_i32gather_epi32::<4>(base, _mm256_add_epi32(w, set!(1)));
            sc[c] = _mm256_i32gather_epi32::<4>(base, _mm256_add_epi32(w, set!(2)));
        }
    }
    let (c0, c1, c2) = (sc[0], sc[1], sc[2]);
    let outside = _mm256_xor_si256(
        _mm256_cmpeq_epi32(_mm256_and_si256(_mm256_and_si256(c0, c1), c2), zero),
        ones,
    );
    let any = _mm256_or_si256(_mm256_or_si256(c0, c1), c2);
    let inside = _mm256_cmpeq_epi32(any, zero);
    let [x0, x1, x2] = sx;
    let [y0, y1, y2] = sy;
    let lo_x = _mm256_min_epi32(_mm256_min_epi32(x0, x1), x2);
    let hi_x = _mm256_max_epi32(_mm256_max_epi32(x0, x1), x2);
    let lo_y = _mm256_min_epi32(_mm256_min_epi32(y0, y1), y2);
    let hi_y = _mm256_max_epi32(_mm256_max_epi32(y0, y1), y2);
    let reach = _mm256_and_si256(
        _mm256_cmpgt_epi32(_mm256_min_epi32(lo_x, lo_y), set!(-LANE_REACH - 1)),
        _mm256_cmpgt_epi32(set!(LANE_REACH + 1), _mm256_max_epi32(hi_x, hi_y)),
    );
    let (lo_x, hi_x) = (
        _mm256_max_epi32(lo_x, set!(-LANE_REACH)),
        _mm256_min_epi32(hi_x, set!(LANE_REACH)),
    );
    let (lo_y, hi_y) = (
        _mm256_max_epi32(lo_y, set!(-LANE_REACH)),
        _mm256_min_epi32(hi_y, set!(LANE_REACH)),
    );
    let min_x = _mm256_max_epi32(
        _mm256_srai_epi32::<8>(_mm256_add_epi32(lo_x, set!(half - 1))),
        zero,
    );
    let max_x = _mm256_min_epi32(
        _mm256_srai_epi32::<8>(_mm256_sub_epi32(hi_x, set!(half))),
        set!(width as i32 - 1),
    );
    let min_y = _mm256_max_epi32(
        _mm256_srai_epi32::<8>(_mm256_add_epi32(lo_y, set!(half - 1))),
        zero,
    );
    let max_y = _mm256_min_epi32(
        _mm256_srai_epi32::<8>(_mm256_sub_epi32(hi_y, set!(half))),
        set!(height as i32 - 1),
    );
    let none = _mm256_or_si256(
        _mm256_cmpgt_epi32(min_x, max_x),
        _mm256_cmpgt_epi32(min_y, max_y),
    );
    let bw = _mm256_add_epi32(_mm256_sub_epi32(max_x, min_x), set!(1));
    let bw = _mm256_min_epi32(_mm256_max_epi32(bw, zero), set!(5));
    let bh = _mm256_add_epi32(_mm256_sub_epi32(max_y, min_y), set!(1));
    let bh = _mm256_min_epi32(_mm256_max_epi32(bh, zero), set!(5));
    let near = _mm256_and_si256(
        _mm256_cmpgt_epi32(set!(LANE_EXTENT), _mm256_sub_epi32(hi_x, lo_x)),
        _mm256_cmpgt_epi32(set!(LANE_EXTENT), _mm256_sub_epi32(hi_y, lo_y)),
    );
    let count = _mm256_mullo_epi32(bw, bh);
    let empty = _mm256_and_si256(reach, none);
    let small = _mm256_and_si256(
        _mm256_and_si256(
            _mm256_andnot_si256(none, _mm256_and_si256(reach, near)),
            _mm256_cmpgt_epi32(set!(SMALL_BOX as i32 + 1), count),
        ),
        inside,
    );
    let mut out = LaneBounds::default();
    for (b, v) in out.bbox.iter_mut().zip([min_x, min_y, max_x, max_y]) {
        store!(b, v);
    }
    store!(out.any, any);
    let ask = _mm256_andnot_si256(
        outside,
        _mm256_andnot_si256(_mm256_or_si256(empty, small), inside),
    );
    out.ask = bits!(ask);
    let mut covered = zero;
    if bits!(small) != 0 {
        let row = _mm256_cmpeq_epi32(bh, set!(1));
        let column = _mm256_cmpeq_epi32(bw, set!(1));
        // Orientation.
        let (x0, y0) = (_mm256_and_si256(x0, small), _mm256_and_si256(y0, small));
        let (x1, y1) = (_mm256_and_si256(x1, small), _mm256_and_si256(y1, small));
        let (x2, y2) = (_mm256_and_si256(x2, small), _mm256_and_si256(y2, small));
        let area = _mm256_sub_epi32(
            _mm256_mullo_epi32(_mm256_sub_epi32(x1, x0), _mm256_sub_epi32(y2, y0)),
            _mm256_mullo_epi32(_mm256_sub_epi32(x2, x0), _mm256_sub_epi32(y1, y0)),
        );
        let f = _mm256_cmpgt_epi32(zero, area);
        let flat = _mm256_cmpeq_epi32(area, zero);
        let ox = [
            x0,
            _mm256_blendv_epi8(x1, x2, f),
            _mm256_blendv_epi8(x2, x1, f),
        ];
        let oy = [
            y0,
            _mm256_blendv_epi8(y1, y2, f),
            _mm256_blendv_epi8(y2, y1, f),
        ];
        // Edges (a, a + 1 mod 3); bias −1 unless left or top.
        let mut dx = [zero; 3];
        let mut dy = [zero; 3];
        let mut bias = [zero; 3];
        for a in 0..3 {
            let b = (a + 1) % 3;
            dx[a] = _mm256_sub_epi32(ox[b], ox[a]);
            dy[a] = _mm256_sub_epi32(oy[b], oy[a]);
            let top_left = _mm256_or_si256(
                _mm256_cmpgt_epi32(zero, dy[a]),
                _mm256_and_si256(
                    _mm256_cmpeq_epi32(dy[a], zero),
                    _mm256_cmpgt_epi32(dx[a], zero),
                ),
            );
            bias[a] = _mm256_xor_si256(top_left, ones);
        }
        // Centers, as far as the biggest small box has them.
        let either = _mm256_or_si256(row, column);
        let only_column = _mm256_andnot_si256(row, column);
        let count = _mm256_and_si256(count, small);
        let mut hit = zero;
        for c in 0..SMALL_BOX as i32 {
            let valid = _mm256_cmpgt_epi32(count, set!(c));
            if bits!(valid) == 0 {
                break;
            }
            let cx = _mm256_or_si256(
                _mm256_and_si256(set!(c), row),
                _mm256_andnot_si256(either, set!(c & 1)),
            );
            let cy = _mm256_or_si256(
                _mm256_and_si256(set!(c), only_column),
                _mm256_andnot_si256(either, set!(c >> 1)),
            );
            let px = _mm256_add_epi32(
                _mm256_slli_epi32::<8>(_mm256_add_epi32(min_x, cx)),
                set!(half),
            );
            let py = _mm256_add_epi32(
                _mm256_slli_epi32::<8>(_mm256_add_epi32(min_y, cy)),
                set!(half),
            );
            let mut v = zero;
            for a in 0..3 {
                let ry = _mm256_and_si256(_mm256_sub_epi32(py, oy[a]), small);
                let rx = _mm256_and_si256(_mm256_sub_epi32(px, ox[a]), small);
                let value = _mm256_add_epi32(
                    _mm256_sub_epi32(_mm256_mullo_epi32(dx[a], ry), _mm256_mullo_epi32(dy[a], rx)),
                    bias[a],
                );
                v = _mm256_or_si256(v, value);
            }
            hit = _mm256_or_si256(hit, _mm256_andnot_si256(_mm256_srai_epi32::<31>(v), valid));
        }
        covered = _mm256_andnot_si256(flat, _mm256_and_si256(small, hit));
        for c in 0..3 {
            store!(out.x[c], ox[c]);
            store!(out.y[c], oy[c]);
        }
    }
    let keep = _mm256_andnot_si256(
        outside,
        _mm256_or_si256(_mm256_xor_si256(inside, ones), covered),
    );
    out.keep = bits!(keep);
    out.covered = bits!(covered);
    out
}

/// Three edge functions over up to [`TILE_ROWS`] rows of eight pixel
/// centers: bit k of `out[r]` is set when the three values
/// `first[j] + step[j]·k + down[j]·r` (j = 0, 1, 2) are all ≥ 0, for
/// r < `out.len()`. The caller has checked that the values of the lanes it
/// reads fit in i32; the others wrap and are to be masked off. In SSE4.1
/// (the build's baseline), so every variant computes the same bits;
/// [`narrow_covers_scalar`] is the definition.
#[inline(always)]
pub fn narrow_covers(first: [i32; 3], step: [i32; 3], down: [i32; 3], out: &mut [u8]) {
    #[cfg(all(target_arch = "x86_64", target_feature = "sse4.1"))]
    {
        use std::arch::x86_64::*;
        // SAFETY: SSE4.1 is enabled for the whole build (the cfg above); no
        // memory is touched but `out`'s, through its safe indexing.
        unsafe {
            let k = _mm_setr_epi32(0, 1, 2, 3);
            let mut v: [__m128i; 6] = std::array::from_fn(|h| {
                let j = h / 2;
                let lo = _mm_add_epi32(
                    _mm_set1_epi32(first[j]),
                    _mm_mullo_epi32(_mm_set1_epi32(step[j]), k),
                );
                if h % 2 == 0 {
                    lo
                } else {
                    _mm_add_epi32(lo, _mm_set1_epi32(step[j].wrapping_mul(4)))
                }
            });
            let d = down.map(|d| _mm_set1_epi32(d));
            for o in out.iter_mut() {
                let lo = _mm_or_si128(_mm_or_si128(v[0], v[2]), v[4]);
                let hi = _mm_or_si128(_mm_or_si128(v[1], v[3]), v[5]);
                // The sign bits: the lanes where some edge is negative.
                let neg = _mm_movemask_ps(_mm_castsi128_ps(lo))
                    | _mm_movemask_ps(_mm_castsi128_ps(hi)) << 4;
                *o = !neg as u8;
                for (h, x) in v.iter_mut().enumerate() {
                    *x = _mm_add_epi32(*x, d[h / 2]);
                }
            }
        }
    }
    #[cfg(not(all(target_arch = "x86_64", target_feature = "sse4.1")))]
    narrow_covers_scalar(first, step, down, out)
}

/// Rows of a tile: the most [`narrow_covers`] is asked for.
pub const TILE_ROWS: usize = crate::raster::tile::TILE_SIZE as usize;

/// [`narrow_covers`] lane by lane, in i64: the definition.
pub fn narrow_covers_scalar(first: [i32; 3], step: [i32; 3], down: [i32; 3], out: &mut [u8]) {
    for (r, o) in out.iter_mut().enumerate() {
        let mut bits = 0u8;
        for k in 0..8 {
            let inside = (0..3).all(|j| {
                let v = first[j] as i64 + step[j] as i64 * k + down[j] as i64 * r as i64;
                v as i32 >= 0
            });
            bits |= (inside as u8) << k;
        }
        *o = bits;
    }
}

/// Writes the low three bytes of each pixel of `src` (red, green, blue:
/// [`crate::framebuffer::Rgbx`]) to `out`, three bytes a pixel, one by one:
/// the reference the shuffles of `unpack_rgb` are tested against, and
/// their tails.
#[inline]
pub fn unpack_rgb_scalar(out: &mut [u8], src: &[u32]) {
    for (o, p) in out.chunks_exact_mut(3).zip(src) {
        o.copy_from_slice(&p.to_le_bytes()[..3]);
    }
}

/// [`unpack_rgb_scalar`] by byte shuffles (`pshufb`), for the variant
/// [`isa`] names: sixteen pixels to three 16-byte stores under the
/// baseline (SSSE3 is part of x86-64-v2), eight pixels to 24 bytes under
/// AVX2 (a shuffle within each half, a permutation of the halves' 12-byte
/// pieces together) and AVX-512 (the same in 256-bit registers, written
/// and, for the last pixels, read under a byte mask). Off x86-64, or in a
/// build without SSSE3, the scalar loop. `out` holds 3·`src.len()` bytes
/// (a shorter one gets that many pixels). One row: what the tests
/// compare; the frame writes whole tiles with [`unpack_rgb_rows`].
#[cfg(test)]
pub fn unpack_rgb(out: &mut [u8], src: &[u32]) {
    unpack_rgb_rows(std::iter::once((out, src)))
}

/// `unpack_rgb` on each (output, pixels) pair of `rows`: the variant
/// chosen once for all of them (a tile's rows).
#[inline]
pub fn unpack_rgb_rows<'a, 'b>(rows: impl Iterator<Item = (&'a mut [u8], &'b [u32])>) {
    #[cfg(target_arch = "x86_64")]
    match isa() {
        // SAFETY: `isa()` names a variant only when `supported` found its
        // features on this CPU.
        Isa::Avx512 => return unsafe { unpack_rows_avx512(rows) },
        // SAFETY: as above.
        Isa::Avx2 => return unsafe { unpack_rows_avx2(rows) },
        Isa::Baseline => {}
    }
    for (out, src) in rows {
        let n = src.len().min(out.len() / 3);
        unpack_rgb_baseline(&mut out[..3 * n], &src[..n]);
    }
}

/// The AVX2 rows of [`unpack_rgb_rows`].
///
/// # Safety
/// AVX2 must be available.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn unpack_rows_avx2<'a, 'b>(rows: impl Iterator<Item = (&'a mut [u8], &'b [u32])>) {
    for (out, src) in rows {
        let n = src.len().min(out.len() / 3);
        // SAFETY: AVX2 is this function's own requirement.
        unsafe { unpack_rgb_avx2(&mut out[..3 * n], &src[..n]) }
    }
}

/// The AVX-512 rows of [`unpack_rgb_rows`].
///
/// # Safety
/// AVX-512 F, BW and VL must be available.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,avx512f,avx512bw,avx512vl")]
unsafe fn unpack_rows_avx512<'a, 'b>(rows: impl Iterator<Item = (&'a mut [u8], &'b [u32])>) {
    for (out, src) in rows {
        let n = src.len().min(out.len() / 3);
        // SAFETY: the features are this function's own requirement.
        unsafe { unpack_rgb_avx512(&mut out[..3 * n], &src[..n]) }
    }
}

/// The byte shuffle of four pixels (one 128-bit lane) to their twelve
/// color bytes, low first; the last four bytes zero (index with bit 7 set).
#[cfg(target_arch = "x86_64")]
const RGB_OF_4: [i8; 16] = [0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1];

/// The baseline variant: SSSE3 where the build has it (x86-64-v2), else
/// the scalar loop.
#[inline]
fn unpack_rgb_baseline(out: &mut [u8], src: &[u32]) {
    #[cfg(all(target_arch = "x86_64", target_feature = "ssse3"))]
    {
        use std::arch::x86_64::*;
        // Sixteen pixels a, b, c, d (four each) to 48 bytes: each output
        // vector is two shuffles ORed, of the pixels whose bytes it holds.
        //   out0 = a0..a11 b0..b3, out1 = b4..b11 c0..c7, out2 = c8..c11 d0..d11
        // where aK is the K-th color byte of a's four pixels.
        const fn shift(by: i32) -> [i8; 16] {
            // RGB_OF_4's bytes moved `by` places up (negative: down), zero
            // where nothing lands.
            let mut m = [-1i8; 16];
            let mut i = 0;
            while i < 12 {
                let to = i as i32 + by;
                if to >= 0 && to < 16 {
                    m[to as usize] = RGB_OF_4[i];
                }
                i += 1;
            }
            m
        }
        const MASKS: [[i8; 16]; 6] = [
            shift(0),
            shift(12),
            shift(-4),
            shift(8),
            shift(-8),
            shift(4),
        ];
        let mut i = 0;
        let n = src.len();
        // SAFETY: SSSE3 is enabled for the whole build (cfg above). Loads
        // read src[i..i + 16] and stores write out[3i..3i + 48], in bounds
        // since i + 16 <= n and out.len() == 3n; unaligned forms only.
        unsafe {
            let m: [__m128i; 6] = MASKS.map(|k| _mm_loadu_si128(k.as_ptr() as *const __m128i));
            while i + 16 <= n {
                let p = src.as_ptr().add(i) as *const __m128i;
                let (a, b) = (_mm_loadu_si128(p), _mm_loadu_si128(p.add(1)));
                let (c, d) = (_mm_loadu_si128(p.add(2)), _mm_loadu_si128(p.add(3)));
                let o = out.as_mut_ptr().add(3 * i) as *mut __m128i;
                let s = _mm_shuffle_epi8;
                _mm_storeu_si128(o, _mm_or_si128(s(a, m[0]), s(b, m[1])));
                _mm_storeu_si128(o.add(1), _mm_or_si128(s(b, m[2]), s(c, m[3])));
                _mm_storeu_si128(o.add(2), _mm_or_si128(s(c, m[4]), s(d, m[5])));
                i += 16;
            }
            // Four pixels at a time while a 16-byte store stays inside out
            // (3·(n − i) ≥ 16).
            while i + 6 <= n {
                let v = _mm_loadu_si128(src.as_ptr().add(i) as *const __m128i);
                let o = out.as_mut_ptr().add(3 * i) as *mut __m128i;
                _mm_storeu_si128(o, _mm_shuffle_epi8(v, m[0]));
                i += 4;
            }
        }
        unpack_rgb_scalar(&mut out[3 * i..], &src[i..]);
    }
    #[cfg(not(all(target_arch = "x86_64", target_feature = "ssse3")))]
    unpack_rgb_scalar(out, src)
}

/// The permutation of the eight 4-byte words of two shuffled halves that
/// puts their 12-byte pieces together in the low 24 bytes.
#[cfg(target_arch = "x86_64")]
const HALVES_TOGETHER: [i32; 8] = [0, 1, 2, 4, 5, 6, 3, 7];

/// Eight pixels to their 24 color bytes, low in the register.
///
/// # Safety
/// AVX2 must be available.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn rgb_of_8(v: std::arch::x86_64::__m256i) -> std::arch::x86_64::__m256i {
    use std::arch::x86_64::*;
    let shuffle = _mm256_broadcastsi128_si256(_mm_loadu_si128(RGB_OF_4.as_ptr() as *const __m128i));
    let together = _mm256_loadu_si256(HALVES_TOGETHER.as_ptr() as *const __m256i);
    _mm256_permutevar8x32_epi32(_mm256_shuffle_epi8(v, shuffle), together)
}

/// The AVX2 variant of `unpack_rgb` (`out.len() == 3 · src.len()`).
///
/// # Safety
/// AVX2 must be available.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn unpack_rgb_avx2(out: &mut [u8], src: &[u32]) {
    use std::arch::x86_64::*;
    let n = src.len();
    debug_assert_eq!(out.len(), 3 * n);
    let mut i = 0;
    // SAFETY: each load reads src[i..i + 8] (i + 8 <= n); a full store
    // writes out[3i..3i + 32], in bounds while 3i + 32 <= 3n, i.e.
    // i + 11 <= n; the last group's two stores write only out[3i..3i + 24]
    // (the color bytes of eight pixels: the register's first 24). AVX2 is
    // enabled by this function's caller's check.
    unsafe {
        while i + 11 <= n {
            let v = _mm256_loadu_si256(src.as_ptr().add(i) as *const __m256i);
            _mm256_storeu_si256(out.as_mut_ptr().add(3 * i) as *mut __m256i, rgb_of_8(v));
            i += 8;
        }
        if i + 8 <= n {
            // The 24 bytes as a 16-byte and an 8-byte store (not a masked
            // store: microcoded on AMD cores).
            let v = rgb_of_8(_mm256_loadu_si256(src.as_ptr().add(i) as *const __m256i));
            let p = out.as_mut_ptr().add(3 * i);
            _mm_storeu_si128(p as *mut __m128i, _mm256_castsi256_si128(v));
            _mm_storel_epi64(p.add(16) as *mut __m128i, _mm256_extracti128_si256::<1>(v));
            i += 8;
        }
    }
    if i < n {
        unpack_rgb_baseline(&mut out[3 * i..], &src[i..]);
    }
}

/// The AVX-512 variant of `unpack_rgb` (`out.len() == 3 · src.len()`):
/// the AVX2 shuffles in 256-bit registers, every store (and the last
/// pixels' load) under a byte (word) mask, so no tail is left over.
///
/// # Safety
/// AVX-512 F, BW and VL must be available.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,avx512f,avx512bw,avx512vl")]
#[inline]
unsafe fn unpack_rgb_avx512(out: &mut [u8], src: &[u32]) {
    use std::arch::x86_64::*;
    let n = src.len();
    debug_assert_eq!(out.len(), 3 * n);
    let mut i = 0;
    // SAFETY: each full load reads src[i..i + 8] (i + 8 <= n) and its
    // store writes out[3i..3i + 24] under a 24-byte mask; the last load
    // reads only the n − i < 8 pixels left (its mask), its store only
    // their 3(n − i) bytes. Masked-off bytes are neither read nor written
    // (nor fault). The features are the caller's check.
    unsafe {
        while i + 8 <= n {
            let v = _mm256_loadu_si256(src.as_ptr().add(i) as *const __m256i);
            let o = out.as_mut_ptr().add(3 * i) as *mut i8;
            _mm256_mask_storeu_epi8(o, 0x00ff_ffff, rgb_of_8(v));
            i += 8;
        }
        let left = n - i;
        if left > 0 {
            let p = src.as_ptr().add(i) as *const i32;
            let v = _mm256_maskz_loadu_epi32((1u8 << left) - 1, p);
            let o = out.as_mut_ptr().add(3 * i) as *mut i8;
            _mm256_mask_storeu_epi8(o, (1u32 << (3 * left)) - 1, rgb_of_8(v));
        }
    }
}

/// Defines `$name` calling `$body` (an `#[inline(always)]` function with
/// the same parameters) compiled for the variant [`isa`] names.
macro_rules! dispatch {
    (
        $(#[$m:meta])*
        $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(,)?) -> $ret:ty = $body:path;
    ) => {
        $(#[$m])*
        // The `unsafe` below is this module's, written once here.
        #[allow(unsafe_code)]
        $vis fn $name($($arg: $ty),*) -> $ret {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx2")]
                unsafe fn avx2($($arg: $ty),*) -> $ret {
                    $body($($arg),*)
                }
                #[target_feature(enable = "avx2,avx512f,avx512bw,avx512dq,avx512vl")]
                unsafe fn avx512($($arg: $ty),*) -> $ret {
                    $body($($arg),*)
                }
                match $crate::simd::isa() {
                    // SAFETY: `isa()` names a variant only when
                    // `supported` found its features on this CPU.
                    $crate::simd::Isa::Avx2 => return unsafe { avx2($($arg),*) },
                    // SAFETY: as above.
                    $crate::simd::Isa::Avx512 => return unsafe { avx512($($arg),*) },
                    $crate::simd::Isa::Baseline => {}
                }
            }
            $body($($arg),*)
        }
    };
}

pub(crate) use dispatch;

/// [`dispatch!`] for a generic kernel returning nothing: defines
/// `$name::<G..>` calling `$body::<G..>` (an `#[inline(always)]` function
/// of the same module with the same generics and parameters) compiled for
/// the variant [`isa`] names. Everything the body inlines is compiled for
/// that variant too.
macro_rules! dispatch_generic {
    (
        $(#[$m:meta])*
        $vis:vis fn $name:ident<$($g:ident: $b:path),*>($($arg:ident: $ty:ty),* $(,)?)
            = $body:ident;
    ) => {
        $(#[$m])*
        // The `unsafe` below is this module's, written once here.
        #[allow(unsafe_code)]
        $vis fn $name<$($g: $b),*>($($arg: $ty),*) {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx2")]
                unsafe fn avx2<$($g: $b),*>($($arg: $ty),*) {
                    $body::<$($g),*>($($arg),*)
                }
                #[target_feature(enable = "avx2,avx512f,avx512bw,avx512dq,avx512vl")]
                unsafe fn avx512<$($g: $b),*>($($arg: $ty),*) {
                    $body::<$($g),*>($($arg),*)
                }
                match $crate::simd::isa() {
                    // SAFETY: `isa()` names a variant only when
                    // `supported` found its features on this CPU.
                    $crate::simd::Isa::Avx2 => return unsafe { avx2::<$($g),*>($($arg),*) },
                    // SAFETY: as above.
                    $crate::simd::Isa::Avx512 => return unsafe { avx512::<$($g),*>($($arg),*) },
                    $crate::simd::Isa::Baseline => {}
                }
            }
            $body::<$($g),*>($($arg),*)
        }
    };
}

pub(crate) use dispatch_generic;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for i in [Isa::Baseline, Isa::Avx2, Isa::Avx512] {
            assert_eq!(Isa::from_name(i.name()), Some(i));
        }
        assert_eq!(Isa::from_name("mmx"), None);
        assert!(available().contains(&Isa::Baseline));
    }

    /// [`depth_test8`] compiled under AVX2 / AVX-512 (inlined there, as in
    /// the kernels).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn depth_avx2<const M: bool>(d: &mut [f32; 8], z: &[f32; 8], c: u32) -> u32 {
        depth_test8::<M>(d, z, c)
    }
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,avx512f,avx512bw,avx512dq,avx512vl")]
    fn depth_avx512<const M: bool>(d: &mut [f32; 8], z: &[f32; 8], c: u32) -> u32 {
        depth_test8::<M>(d, z, c)
    }

    type DepthTest = fn(&mut [f32; 8], &[f32; 8], u32) -> u32;

    #[test]
    fn depth_test8_equals_the_scalar_test_bit_for_bit() {
        let mut x = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let special = [
            0.0,
            -0.0,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
            0.5,
            1.0,
        ];
        let value = |r: u64| -> f32 {
            match r % 4 {
                0 => special[(r >> 8) as usize % special.len()],
                // Close values, often equal.
                1 => ((r >> 8) % 4) as f32 * 0.25,
                _ => f32::from_bits((r >> 16) as u32 & 0x3fff_ffff),
            }
        };
        let check = |d: [f32; 8], z: [f32; 8], c: u32| {
            let mut want = d;
            let mut want_m = d;
            let p = depth_test8_scalar::<false>(&mut want, &z, c);
            let pm = depth_test8_scalar::<true>(&mut want_m, &z, c);
            let bits = |a: &[f32; 8]| a.map(f32::to_bits);
            let mut runs: Vec<(&str, DepthTest, bool)> = vec![
                ("sse4.1", depth_test8::<false>, false),
                ("sse4.1", depth_test8::<true>, true),
            ];
            #[cfg(target_arch = "x86_64")]
            {
                if supported(Isa::Avx2) {
                    runs.push((
                        "avx2",
                        |d, z, c| unsafe { depth_avx2::<false>(d, z, c) },
                        false,
                    ));
                    runs.push((
                        "avx2",
                        |d, z, c| unsafe { depth_avx2::<true>(d, z, c) },
                        true,
                    ));
                }
                if supported(Isa::Avx512) {
                    runs.push((
                        "avx512",
                        |d, z, c| unsafe { depth_avx512::<false>(d, z, c) },
                        false,
                    ));
                    runs.push((
                        "avx512",
                        |d, z, c| unsafe { depth_avx512::<true>(d, z, c) },
                        true,
                    ));
                }
            }
            for (name, f, masked) in runs {
                let mut got = d;
                let pass = f(&mut got, &z, c);
                let (wp, wd) = if masked { (pm, &want_m) } else { (p, &want) };
                assert_eq!(pass, wp, "{name} masked={masked} {d:?} {z:?} {c:#x}");
                assert_eq!(bits(&got), bits(wd), "{name} masked={masked} {d:?} {z:?}");
            }
        };
        for _ in 0..20_000 {
            let d: [f32; 8] = std::array::from_fn(|_| value(next()));
            let z: [f32; 8] = std::array::from_fn(|_| value(next()));
            check(d, z, next() as u32 & 0xff);
        }
    }

    /// [`narrow_covers`] compiled under AVX2 / AVX-512 (inlined there, as
    /// in the kernels).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn covers_avx2(f: [i32; 3], s: [i32; 3], d: [i32; 3], out: &mut [u8]) {
        narrow_covers(f, s, d, out)
    }
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,avx512f,avx512bw,avx512dq,avx512vl")]
    fn covers_avx512(f: [i32; 3], s: [i32; 3], d: [i32; 3], out: &mut [u8]) {
        narrow_covers(f, s, d, out)
    }

    #[test]
    fn narrow_covers_equal_the_scalar_definition_bit_for_bit() {
        let mut x = 0x853c_49e6_748f_ea9bu64;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        type Covers = fn([i32; 3], [i32; 3], [i32; 3], &mut [u8]);
        let mut runs: Vec<(&str, Covers)> = vec![("sse4.1", narrow_covers)];
        #[cfg(target_arch = "x86_64")]
        {
            if supported(Isa::Avx2) {
                runs.push(("avx2", |f, s, d, o| unsafe { covers_avx2(f, s, d, o) }));
            }
            if supported(Isa::Avx512) {
                runs.push(("avx512", |f, s, d, o| unsafe { covers_avx512(f, s, d, o) }));
            }
        }
        for n in 0..20_000 {
            // Values about zero (edges crossing the row), and at the ends
            // of i32 (lanes that wrap).
            let big = n % 10 == 0;
            let mut value = |m: i64| -> i32 {
                let r = next();
                if big {
                    r as i32
                } else {
                    ((r % (2 * m as u64 + 1)) as i64 - m) as i32
                }
            };
            let first = [0; 3].map(|_| value(4096));
            let step = [0; 3].map(|_| value(1024));
            let down = [0; 3].map(|_| value(1024));
            let rows = n % (TILE_ROWS + 1);
            let mut want = vec![0xa5; rows];
            narrow_covers_scalar(first, step, down, &mut want);
            for (name, f) in &runs {
                let mut got = vec![0x5a; rows];
                f(first, step, down, &mut got);
                assert_eq!(got, want, "{name}: {first:?} {step:?} {down:?}");
            }
        }
    }

    #[test]
    fn clamped_loads_read_the_clamped_index() {
        let data: Vec<[u8; 4]> = (0..37u32)
            .map(|i| (i * 0x0101_0107).to_le_bytes())
            .collect();
        let mut idx: Vec<u32> = (0..80)
            .map(|i| i * 7 % 50)
            .chain([u32::MAX, 36, 37])
            .collect();
        let want: Vec<u32> = idx
            .iter()
            .map(|&i| u32::from_le_bytes(data[(i as usize).min(36)]))
            .collect();
        let mut out = vec![0; idx.len()];
        load_clamped(&data, &mut idx, &mut out);
        assert_eq!(out, want);
        assert!(idx.iter().all(|&i| i <= 36));
    }

    #[test]
    fn bound_lanes_variants_equal_the_definition() {
        use crate::raster::setup::bound_screen_lanes;
        use crate::raster::setup::tests::{lane_corners, xorshift};
        let mut next = xorshift(0x9e37_79b9_7f4a_7c15);
        // 24 distinct vertices a block, shuffled into its triangles.
        let (w, h) = (40u32, 30u32);
        let blocks: Vec<(Vec<ScreenVertex>, [[u32; 3]; BOUND_LANES])> = (0..20_000)
            .map(|n| {
                let mut screen = vec![ScreenVertex::default(); 24 + n % 5];
                let mut tris = [[0u32; 3]; BOUND_LANES];
                for (k, t) in tris.iter_mut().enumerate() {
                    let (codes, x, y) =
                        lane_corners(n * BOUND_LANES + k, &mut next, (w as i64, h as i64));
                    for c in 0..3 {
                        let i = (3 * k + c + 7 * n) % 24 + n % 5;
                        screen[i] = ScreenVertex {
                            x: x[c],
                            y: y[c],
                            code: codes[c] as u32,
                        };
                        t[c] = i as u32;
                    }
                }
                (screen, tris)
            })
            .collect();
        let definition = |screen: &[ScreenVertex], tris: &[[u32; 3]; BOUND_LANES]| {
            let mut codes = [[0; BOUND_LANES]; 3];
            let mut x = [[0; BOUND_LANES]; 3];
            let mut y = [[0; BOUND_LANES]; 3];
            for (k, t) in tris.iter().enumerate() {
                for c in 0..3 {
                    let s = screen[t[c] as usize];
                    (codes[c][k], x[c][k], y[c][k]) = (s.code as i32, s.x, s.y);
                }
            }
            bound_screen_lanes(&codes, &x, &y, w, h)
        };
        let variants = Variants::hold();
        for variant in available() {
            assert!(variants.force(variant));
            for (screen, tris) in &blocks {
                let want = definition(screen, tris);
                let got = bound_lanes(tris, screen, w, h);
                // The oriented corners matter for the covered lanes only.
                assert_eq!(
                    (got.keep, got.covered, got.ask, got.any),
                    (want.keep, want.covered, want.ask, want.any),
                    "{variant:?}"
                );
                assert_eq!(got.bbox, want.bbox, "{variant:?}");
                for k in 0..BOUND_LANES {
                    if want.covered & (1 << k) != 0 {
                        assert_eq!(got.snapped(k), want.snapped(k), "{variant:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn unpack_variants_equal_scalar() {
        // xorshift64: random pixels (the high byte too, which must not
        // show) and random bytes in out (which must all be overwritten).
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let variants = Variants::hold();
        for variant in available() {
            assert!(variants.force(variant));
            for n in 0..=130usize {
                for offset in [0usize, 1, 3, 5] {
                    let src: Vec<u32> = (0..n + offset).map(|_| next() as u32).collect();
                    let fill: Vec<u8> = (0..3 * n + 2 * offset + 7).map(|_| next() as u8).collect();
                    let (mut want, mut got) = (fill.clone(), fill.clone());
                    let range = 2 * offset..2 * offset + 3 * n;
                    unpack_rgb_scalar(&mut want[range.clone()], &src[offset..]);
                    unpack_rgb(&mut got[range.clone()], &src[offset..]);
                    assert_eq!(got, want, "{variant:?}, {n} pixels, offset {offset}");
                    for (k, p) in src[offset..].iter().enumerate() {
                        assert_eq!(want[range.start + 3 * k..][..3], p.to_le_bytes()[..3]);
                    }
                }
            }
        }
    }
}
