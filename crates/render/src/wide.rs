//! The lane type: [`F32x8`], eight `f32` computed together, with the
//! operators of `f32` applied lane by lane (after tiny-skia's `wide`).
//!
//! Every operation is the scalar one on each lane, in plain Rust over an
//! array, so a lane gives exactly the bits the scalar expression gives; the
//! compiler turns each into one vector instruction of the `simd` variant
//! the caller is compiled for (the kernels of `simd::dispatch!`). No FMA
//! (`a * b + c` is a product then a sum, each rounded), no approximate
//! reciprocal, no reduction across lanes: the same bits on every variant.
//! No `unsafe` here.
//!
//! Plain loops of eight are vectorized by LLVM's SLP pass, which gives up
//! on bodies that look tables up (`log2`, `pow01`, texel fetches): such
//! kernels stay loops over a whole queue row, which the loop vectorizer
//! takes (ARCHITECTURE.md, where it describes `wide.rs`).

use std::ops::{Add, Div, Index, Mul, Neg, Sub};

/// Lanes of an [`F32x8`].
pub const WIDTH: usize = 8;

/// Eight `f32` lanes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(transparent)]
pub struct F32x8(pub [f32; WIDTH]);

impl F32x8 {
    /// Every lane `v`.
    #[inline(always)]
    pub fn splat(v: f32) -> F32x8 {
        F32x8([v; WIDTH])
    }

    /// Lane k = `f(k)`.
    #[inline(always)]
    pub fn from_fn(mut f: impl FnMut(usize) -> f32) -> F32x8 {
        // A plain loop (`std::array::from_fn` leaves a call in some
        // kernels, which then do not vectorize).
        let mut out = [0.0; WIDTH];
        for (k, o) in out.iter_mut().enumerate() {
            *o = f(k);
        }
        F32x8(out)
    }

    /// `f` on each lane.
    #[inline(always)]
    pub fn map(self, mut f: impl FnMut(f32) -> f32) -> F32x8 {
        let mut out = self.0;
        for o in out.iter_mut() {
            *o = f(*o);
        }
        F32x8(out)
    }

    /// `f` on each pair of lanes.
    #[inline(always)]
    pub fn map2(self, b: F32x8, mut f: impl FnMut(f32, f32) -> f32) -> F32x8 {
        let mut out = self.0;
        for (o, b) in out.iter_mut().zip(b.0) {
            *o = f(*o, b);
        }
        F32x8(out)
    }

    /// Group `g` of a row of lanes: its entries `g·WIDTH..(g + 1)·WIDTH`
    /// (a queue row is a run of groups).
    #[inline(always)]
    pub fn load(row: &[f32], g: usize) -> F32x8 {
        let mut out = [0.0; WIDTH];
        out.copy_from_slice(&row[g * WIDTH..(g + 1) * WIDTH]);
        F32x8(out)
    }

    /// Writes the lanes as group `g` of `row` ([`F32x8::load`]).
    #[inline(always)]
    pub fn store(self, row: &mut [f32], g: usize) {
        row[g * WIDTH..(g + 1) * WIDTH].copy_from_slice(&self.0);
    }

    /// The lanes as an array.
    #[inline(always)]
    pub fn to_array(self) -> [f32; WIDTH] {
        self.0
    }

    /// √x on each lane (rounded exactly, as `f32::sqrt`).
    #[inline(always)]
    pub fn sqrt(self) -> F32x8 {
        self.map(f32::sqrt)
    }

    /// 1/x on each lane: a division (never an approximate reciprocal).
    #[inline(always)]
    pub fn recip(self) -> F32x8 {
        F32x8::splat(1.0) / self
    }
}

/// `$trait` lane by lane, for two lane values and for a lane value with a
/// scalar on either side. (clippy's `assign_op_pattern` would have the
/// lanes' operator written through the assigning form, which is defined
/// from it.)
macro_rules! lanewise {
    ($trait:ident, $f:ident, $op:tt) => {
        impl $trait for F32x8 {
            type Output = F32x8;
            #[inline(always)]
            #[allow(clippy::assign_op_pattern)]
            fn $f(self, rhs: F32x8) -> F32x8 {
                let mut out = self.0;
                for (o, r) in out.iter_mut().zip(rhs.0) {
                    *o = *o $op r;
                }
                F32x8(out)
            }
        }
        impl $trait<f32> for F32x8 {
            type Output = F32x8;
            #[inline(always)]
            #[allow(clippy::assign_op_pattern)]
            fn $f(self, rhs: f32) -> F32x8 {
                let mut out = self.0;
                for o in out.iter_mut() {
                    *o = *o $op rhs;
                }
                F32x8(out)
            }
        }
        impl $trait<F32x8> for f32 {
            type Output = F32x8;
            #[inline(always)]
            #[allow(clippy::assign_op_pattern)]
            fn $f(self, rhs: F32x8) -> F32x8 {
                let mut out = rhs.0;
                for o in out.iter_mut() {
                    *o = self $op *o;
                }
                F32x8(out)
            }
        }
    };
}

lanewise!(Add, add, +);
lanewise!(Sub, sub, -);
lanewise!(Mul, mul, *);
lanewise!(Div, div, /);

impl Neg for F32x8 {
    type Output = F32x8;
    #[inline(always)]
    fn neg(self) -> F32x8 {
        self.map(|x| -x)
    }
}

impl Index<usize> for F32x8 {
    type Output = f32;
    #[inline(always)]
    fn index(&self, k: usize) -> &f32 {
        &self.0[k]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Values of every kind: signed zeros, tiny and huge, infinities, NaN.
    fn values() -> Vec<f32> {
        let mut v = vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.5,
            3.0,
            1e-38,
            1e-45,
            3.4e38,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
        ];
        let mut x = 0x1234_5678u32;
        for _ in 0..116 {
            x ^= x << 13;
            x ^= x >> 17;
            x ^= x << 5;
            v.push(f32::from_bits(x));
        }
        v
    }

    type Op = fn(f32, f32) -> f32;

    fn same(a: f32, b: f32) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
    }

    #[test]
    fn groups_are_loaded_and_stored_at_their_entries() {
        let row: Vec<f32> = (0..3 * WIDTH).map(|i| i as f32).collect();
        let mut out = vec![-1.0; 3 * WIDTH];
        let g = F32x8::load(&row, 1);
        assert_eq!(g[0], WIDTH as f32);
        g.store(&mut out, 2);
        assert_eq!(&out[2 * WIDTH..], &row[WIDTH..2 * WIDTH]);
        assert!(out[..2 * WIDTH].iter().all(|&x| x == -1.0));
    }

    #[test]
    fn operators_equal_the_scalar_ones_on_every_lane() {
        let v = values();
        for (i, chunk) in v.chunks_exact(WIDTH).enumerate() {
            let a = F32x8::from_fn(|k| chunk[k]);
            let b = F32x8::from_fn(|k| v[(i * 7 + k * 3) % v.len()]);
            let s = v[i % v.len()];
            let cases: [(&str, F32x8, Op); 4] = [
                ("+", a + b, |x, y| x + y),
                ("-", a - b, |x, y| x - y),
                ("*", a * b, |x, y| x * y),
                ("/", a / b, |x, y| x / y),
            ];
            for (name, got, f) in cases {
                for k in 0..WIDTH {
                    assert!(same(got[k], f(a[k], b[k])), "{} {name} {}", a[k], b[k]);
                }
            }
            for k in 0..WIDTH {
                assert!(same((a * s)[k], a[k] * s));
                assert!(same((s - a)[k], s - a[k]));
                assert!(same((-a)[k], -a[k]));
                assert!(same(a.sqrt()[k], a[k].sqrt()));
                assert!(same(a.recip()[k], 1.0 / a[k]));
                assert!(same(a.map2(b, f32::max)[k], a[k].max(b[k])));
            }
        }
    }
}
