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

use super::{Level, Texture};

/// A wrap mode: what a texel index outside [0, n) becomes.
pub trait Wrap: Copy + Send + Sync + 'static {
    /// s (or t) prepared for index computation.
    fn coord(s: f32) -> f32;
    fn index(i: i32, n: i32) -> i32;
}

/// `GL_REPEAT`.
#[derive(Clone, Copy, Debug, Default)]
pub struct Repeat;
/// `GL_CLAMP_TO_EDGE`.
#[derive(Clone, Copy, Debug, Default)]
pub struct Clamp;

impl Wrap for Repeat {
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
}

impl Wrap for Clamp {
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
}

/// Texel (i, j) as c·(1/255) (the product glam's `Vec3 * f32` would give,
/// lane by lane).
#[inline(always)]
fn fetch(level: &Level, i: i32, j: i32) -> Vec3A {
    let c = level.rgba[(j as u32 * level.width + i as u32) as usize];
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
    rho.log2()
}

/// A texture filter, with its wrap mode, fixed for a draw.
pub trait Sampler: Copy + Send + Sync + 'static {
    type W: Wrap;
    /// Whether [`Sampler::sample`] reads `lambda` (derivatives are computed only then).
    const NEEDS_LOD: bool;
    fn sample(tex: &Texture, st: Vec2, lambda: f32) -> Vec3;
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
}

impl<W: Wrap> Sampler for Linear<W> {
    type W = W;
    const NEEDS_LOD: bool = false;
    #[inline]
    fn sample(tex: &Texture, st: Vec2, _: f32) -> Vec3 {
        bilinear::<W>(&tex.levels[0], st)
    }
}

impl<W: Wrap> Sampler for Mipmap<W> {
    type W = W;
    const NEEDS_LOD: bool = true;
    #[inline]
    fn sample(tex: &Texture, st: Vec2, lambda: f32) -> Vec3 {
        trilinear::<W>(tex, st, lambda)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::texture::mipmap::build_chain;

    fn two_by_one() -> Level {
        Level::new(2, 1, vec![[0, 0, 0], [255, 255, 255]])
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
