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
//!
//! The variant is chosen once per process: the best the CPU has, or the
//! one `TILER_SIMD` names (`v2`, `avx2`, `avx512`; one the CPU lacks falls
//! back to the best it has), so that tests can run every variant on any
//! machine. [`force`] changes it inside a process (for tests that compare
//! the variants).

#![allow(unsafe_code)]

use std::sync::atomic::{AtomicU8, Ordering};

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

fn best() -> Isa {
    *available().last().unwrap_or(&Isa::Baseline)
}

/// 0: not chosen yet.
static CHOSEN: AtomicU8 = AtomicU8::new(0);

/// The variant in use.
#[inline]
pub fn isa() -> Isa {
    match CHOSEN.load(Ordering::Relaxed) {
        1 => Isa::Baseline,
        2 => Isa::Avx2,
        3 => Isa::Avx512,
        _ => {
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
    }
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

/// Defines `$name` calling `$body` (an `#[inline(always)]` function with
/// the same parameters) compiled for the variant [`isa`] names.
macro_rules! dispatch {
    ($(#[$m:meta])* $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(,)?) -> $ret:ty = $body:path;) => {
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
    ($(#[$m:meta])* $vis:vis fn $name:ident<$($g:ident: $b:path),*>($($arg:ident: $ty:ty),* $(,)?) = $body:ident;) => {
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
}
