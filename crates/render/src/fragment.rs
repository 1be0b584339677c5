//! The fragment stage: the color of one covered pixel from its interpolated
//! varyings — the provoking vertex's color (flat), the interpolated vertex
//! color (Gouraud), or the lighting equation evaluated with the interpolated,
//! renormalized normal (the unit's Phong shading, §4.2.2) — then clamped
//! and converted to 8 bits.

use glam::{Vec3, Vec4};
use tiler_scene::{MaterialPair, ShadeModel};

use crate::framebuffer::to_unorm8;
use crate::framebuffer::{pack, Rgbx, TileBuffer};
use crate::lanes::LANES;
use crate::lanes::{shade_soa_body, SoaLight, SoaPoints};
use crate::lighting::normalize_or_zero1;
use crate::lighting::{clamp_color, shade, sum};
use crate::raster::tile::{
    fill_gouraud_spans, fill_triangle, fill_triangle_flat, fill_triangle_in_place,
    fill_triangle_queued, group_plane, group_w, pack_unorm8, Frags, Group, QUEUE,
};
use crate::raster::{Plane, PrimInfo, RasterTri};
use crate::shadow::{FrameShadows, VertexTerms};
use crate::state::LightingState;
use crate::texture::program::QuadLambdas;
use crate::texture::sample::{SampleScratch, Q};
use crate::varyings::{Layout, Varyings, MAX_VARYINGS};
use crate::wide::F32x8;

/// Per-draw state of the fragment stage, fixed for the whole draw.
pub struct FragmentState<'a> {
    pub shade_model: ShadeModel,
    pub layout: Layout,
    pub material: MaterialPair,
    pub lighting: &'a LightingState,
    pub two_sided: bool,
    /// `shadows buffer`: the frame's maps, and under flat/Gouraud the
    /// per-vertex terms of the draw's mesh (`layout.shadow` carries the
    /// barycentrics and the triangle).
    pub shadow: Option<FragmentShadow<'a>>,
}

/// What the fragment stage needs for shadow buffers.
pub struct FragmentShadow<'a> {
    pub maps: &'a FrameShadows<'a>,
    pub vertex_terms: Option<VertexTerms>,
    pub triangles: &'a [[u32; 3]],
}

fn vec3_at(var: &Varyings, at: usize) -> Vec3 {
    Vec3::new(var[at], var[at + 1], var[at + 2])
}

crate::simd::dispatch! {
    /// [`Program::Gouraud`]: the interpolated vertex colors, a group at a
    /// time where it lies, compiled for each `simd` variant.
    fn fill_gouraud(
        tile: &mut TileBuffer,
        t: &RasterTri,
        planes: &[Plane],
        layout: &Layout,
    ) -> () = fill_gouraud_body;
}

/// The working arrays of every fragment program that shades a queue at a
/// time (Phong, the textured ones): one set per thread, taken
/// outside the function compiled per variant (`LocalKey::with`'s closure
/// would be compiled for the baseline) and reused by every queue (nothing
/// cleared: a queue reads only the entries it wrote).
#[repr(C, align(64))]
pub struct Scratch {
    pub frags: Frags,
    pub work: Work,
}

/// The per-queue arrays of [`Scratch`]: each program uses those it needs.
/// Every row starts on a 32-byte boundary (the rows first, each
/// `QUEUE` × 4 = 288 bytes, then structs aligned alike): a group's
/// 32-byte loads and stores never straddle two cache lines.
#[repr(C, align(64))]
pub struct Work {
    pub w: Q,
    pub var: [Q; MAX_VARYINGS],
    pub s: Q,
    pub t: Q,
    pub primary: [Q; 3],
    pub secondary: [Q; 3],
    pub color: [Q; 3],
    pub lambda: Q,
    pub bytes: [Rgbx; QUEUE],
    pub m: [Q; 3],
    pub env_st: [Q; 2],
    pub tmp: [Q; 3],
    pub sample: SampleScratch,
    pub pts: SoaPoints<QUEUE>,
    pub light: SoaLight<QUEUE>,
    pub quads: QuadLambdas,
}

// Every row of the queue's arrays on a 32-byte boundary (`Work`'s doc).
const _: () = {
    use std::mem::offset_of;
    assert!(std::mem::align_of::<Scratch>() >= 32 && (QUEUE * 4).is_multiple_of(32));
    let rows = [
        offset_of!(Scratch, frags) + offset_of!(Frags, at),
        offset_of!(Scratch, frags) + offset_of!(Frags, pxy),
        offset_of!(Scratch, frags) + offset_of!(Frags, fx),
        offset_of!(Scratch, frags) + offset_of!(Frags, fy),
        offset_of!(Scratch, work) + offset_of!(Work, w),
        offset_of!(Scratch, work) + offset_of!(Work, var),
        offset_of!(Scratch, work) + offset_of!(Work, tmp),
        offset_of!(Scratch, work) + offset_of!(Work, sample),
        offset_of!(Scratch, work) + offset_of!(Work, pts),
        offset_of!(Scratch, work) + offset_of!(Work, light),
        offset_of!(Scratch, work) + offset_of!(Work, quads),
    ];
    let mut k = 0;
    while k < rows.len() {
        assert!(rows[k].is_multiple_of(32));
        k += 1;
    }
};

impl Scratch {
    fn new() -> Scratch {
        Scratch {
            frags: Frags::new(),
            work: Work {
                w: [0.0; QUEUE],
                var: [[0.0; QUEUE]; MAX_VARYINGS],
                s: [0.0; QUEUE],
                t: [0.0; QUEUE],
                primary: [[0.0; QUEUE]; 3],
                secondary: [[0.0; QUEUE]; 3],
                color: [[0.0; QUEUE]; 3],
                lambda: [0.0; QUEUE],
                bytes: [0; QUEUE],
                sample: SampleScratch::new(),
                pts: SoaPoints {
                    n: 0,
                    p: [[0.0; QUEUE]; 3],
                    m: [[0.0; QUEUE]; 3],
                },
                light: SoaLight::new(),
                m: [[0.0; QUEUE]; 3],
                env_st: [[0.0; QUEUE]; 2],
                tmp: [[0.0; QUEUE]; 3],
                quads: QuadLambdas::new(),
            },
        }
    }
}

thread_local! {
    static SCRATCH: std::cell::RefCell<Box<Scratch>> =
        std::cell::RefCell::new(Box::new(Scratch::new()));
}

/// `f` with this thread's [`Scratch`] (a fill never runs inside another).
pub fn with_scratch<R>(f: impl FnOnce(&mut Scratch) -> R) -> R {
    SCRATCH.with(|cell| f(&mut cell.borrow_mut()))
}

/// The colors as `interpolate` gives them, converted as `to_unorm8`.
#[inline(always)]
fn fill_gouraud_body(tile: &mut TileBuffer, t: &RasterTri, planes: &[Plane], layout: &Layout) {
    let at = layout.color.unwrap_or(0);
    let base = t.planes as usize + at;
    let linear = |c: usize| layout.screen_linear & (1 << (at + c)) != 0;
    let colors = [&planes[base], &planes[base + 1], &planes[base + 2]];
    if fill_gouraud_spans(tile, t, colors, [linear(0), linear(1), linear(2)]) {
        return;
    }
    fill_triangle_in_place(
        tile,
        t,
        #[inline(always)]
        |g: &Group, out: &mut [Rgbx; LANES]| {
            let w = group_w(t, g);
            let mut c = [F32x8::default(); 3];
            for (ch, c) in c.iter_mut().enumerate() {
                *c = group_plane(&planes[base + ch], g, (!linear(ch)).then_some(w));
            }
            let [r, gr, b] = &c;
            for (k, o) in out.iter_mut().enumerate() {
                *o = pack_unorm8(r[k], gr[k], b[k]);
            }
        },
    );
}

crate::simd::dispatch! {
    /// [`Program::PhongBatched`]: the equation over a queue of fragments
    /// at a time (`lanes::shade_soa_body`), compiled for each `simd`
    /// variant.
    fn fill_phong_isa(
        state: &FragmentState<'_>,
        tile: &mut TileBuffer,
        t: &RasterTri,
        planes: &[Plane],
        scratch: &mut Scratch,
    ) -> () = fill_phong_body;
}

/// [`Program::PhongBatched`] on one triangle, with this thread's working
/// arrays.
fn fill_phong(state: &FragmentState<'_>, tile: &mut TileBuffer, t: &RasterTri, planes: &[Plane]) {
    with_scratch(|scratch| fill_phong_isa(state, tile, t, planes, scratch));
}

/// The walk of [`Program::PhongBatched`], its queues shaded by
/// [`shade_phong_isa`].
#[inline(always)]
fn fill_phong_body(
    state: &FragmentState<'_>,
    tile: &mut TileBuffer,
    t: &RasterTri,
    planes: &[Plane],
    Scratch { frags, work }: &mut Scratch,
) {
    fill_triangle_queued(
        tile,
        t,
        frags,
        #[inline(always)]
        |f: &Frags, colors: &mut [Rgbx]| shade_phong_isa(state, t, planes, f, work, colors),
    );
}

crate::simd::dispatch! {
    /// [`shade_phong_body`] compiled for the `simd` variant in use, and
    /// called, not inlined, from the walk: inlined, its registers crowded
    /// the walk's loop.
    #[inline(never)]
    fn shade_phong_isa(
        state: &FragmentState<'_>,
        t: &RasterTri,
        planes: &[Plane],
        f: &Frags,
        work: &mut Work,
        colors: &mut [Rgbx],
    ) -> () = shade_phong_body;
}

/// The equation at each fragment of a queue as
/// [`FragmentState::shade_pixel`] gives it: the interpolated position and
/// renormalized normal (flipped for a back face under two-sided
/// lighting), clamped and converted.
#[inline(always)]
fn shade_phong_body(
    state: &FragmentState<'_>,
    t: &RasterTri,
    planes: &[Plane],
    f: &Frags,
    work: &mut Work,
    colors: &mut [Rgbx],
) {
    let layout = &state.layout;
    let (n_at, p_at) = (layout.normal.unwrap_or(0), layout.pos_eye.unwrap_or(0));
    let back = t.info.back && state.two_sided;
    let material = if back {
        &state.material.back
    } else {
        &state.material.front
    };
    let Work {
        w,
        var,
        pts,
        light,
        bytes,
        ..
    } = work;
    let n = f.lanes();
    f.varyings(t, planes, layout, w, var);
    if var[p_at + 3][..n].contains(&0.0) {
        // A point at infinity: the scalar equation's homogeneous rules.
        for k in 0..f.n {
            let v: Varyings = std::array::from_fn(|j| var[j][k]);
            colors[f.at[k] as usize] = pack(state.shade_pixel(t.info, &v));
        }
        return;
    }
    pts.n = n;
    for k in 0..n {
        let w = var[p_at + 3][k];
        for c in 0..3 {
            pts.p[c][k] = var[p_at + c][k] / w;
        }
        // normalize_or_zero, then the side lit.
        let (x, y, z) = normalize_or_zero1(var[n_at][k], var[n_at + 1][k], var[n_at + 2][k]);
        let m = [x, y, z];
        for c in 0..3 {
            pts.m[c][k] = if back { -m[c] } else { m[c] };
        }
    }
    let shadows = state.shadow.as_ref().map(|sh| sh.maps);
    shade_soa_body(state.lighting, material, pts, light, (shadows, false));
    // clamp_color then to_unorm8 is to_unorm8 (which clamps, NaN to 0).
    f.write_colors(&light.primary, bytes, colors);
}

/// How an untextured draw's fragments are colored, chosen once per draw
/// ([`FragmentState::program`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Program {
    /// Flat shading: one color per triangle, no varying.
    Flat,
    /// Gouraud: the interpolated vertex color, lane by lane.
    Gouraud,
    /// Phong: the equation on a queue of fragments at a time, under
    /// shadow buffers each light gated by its shadow test.
    PhongBatched,
    /// Flat and Gouraud under shadow buffers: the per-light vertex terms
    /// gated per pixel (and every draw under `simd::force_per_pixel`).
    PerPixel,
}

impl FragmentState<'_> {
    /// The draw's fragment program.
    pub fn program(&self) -> Program {
        if crate::simd::per_pixel_only() {
            return Program::PerPixel;
        }
        match (self.shade_model, self.shadow.is_some()) {
            (ShadeModel::Phong, _) => Program::PhongBatched,
            (_, true) => Program::PerPixel,
            (ShadeModel::Flat, false) => Program::Flat,
            (ShadeModel::Gouraud, false) => Program::Gouraud,
        }
    }

    /// [`Self::fill`] with the Gouraud fill inlined (not chosen per SIMD
    /// variant here): for a caller compiled per variant itself.
    #[inline(always)]
    pub fn fill_inline(
        &self,
        program: Program,
        tile: &mut TileBuffer,
        t: &RasterTri,
        planes: &[Plane],
    ) {
        match program {
            Program::Gouraud => fill_gouraud_body(tile, t, planes, &self.layout),
            _ => self.fill(program, tile, t, planes),
        }
    }

    /// Fills one triangle with `program` (this draw's [`Self::program`]).
    pub fn fill(&self, program: Program, tile: &mut TileBuffer, t: &RasterTri, planes: &[Plane]) {
        match program {
            Program::Flat => {
                let c = Vec3::from(t.info.flat);
                let c = [to_unorm8(c.x), to_unorm8(c.y), to_unorm8(c.z)];
                fill_triangle_flat(tile, t, c);
            }
            Program::Gouraud => fill_gouraud(tile, t, planes, &self.layout),
            Program::PhongBatched => fill_phong(self, tile, t, planes),
            Program::PerPixel => fill_triangle(tile, t, planes, &self.layout, |prim, var, _, _| {
                self.shade_pixel(prim, var)
            }),
        }
    }

    /// The final, clamped color of a fragment.
    #[inline]
    pub fn color(&self, prim: &PrimInfo, var: &Varyings) -> Vec3 {
        if let (Some(sh), Some(at)) = (&self.shadow, self.layout.shadow) {
            if let Some(terms) = &sh.vertex_terms {
                let tri = sh.triangles.get(var[at + 3] as usize).copied();
                let bary = vec3_at(var, at);
                let back = prim.back && self.two_sided;
                let flat = self.shade_model == ShadeModel::Flat;
                return tri.map_or(Vec3::ZERO, |t| terms.color(t, bary, back, flat, sh.maps));
            }
        }
        match self.shade_model {
            ShadeModel::Flat => Vec3::from(prim.flat),
            ShadeModel::Gouraud => vec3_at(var, self.layout.color.unwrap_or(0)),
            ShadeModel::Phong => {
                let n_at = self.layout.normal.unwrap_or(0);
                let p_at = self.layout.pos_eye.unwrap_or(0);
                let mut m = vec3_at(var, n_at).normalize_or_zero();
                let pos = Vec4::new(var[p_at], var[p_at + 1], var[p_at + 2], var[p_at + 3]);
                let material = if prim.back && self.two_sided {
                    m = -m;
                    &self.material.back
                } else {
                    &self.material.front
                };
                match &self.shadow {
                    Some(sh) => {
                        clamp_color(sum::<false, _>(self.lighting, material, pos, m, sh.maps).0)
                    }
                    None => clamp_color(shade(self.lighting, material, pos, m)),
                }
            }
        }
    }

    #[inline]
    pub fn shade_pixel(&self, prim: &PrimInfo, var: &Varyings) -> [u8; 3] {
        let c = self.color(prim, var);
        [to_unorm8(c.x), to_unorm8(c.y), to_unorm8(c.z)]
    }
}
