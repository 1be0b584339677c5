//! The fragment program of a textured draw: a shape with a texture, an env
//! map, a bump map or `perspectiveCorrect F` (scene-format.md "Textures").
//!
//! Per vertex (flat, Gouraud): the clamped vertex colors — under
//! `textureMode modulate` with a texture, primary (emission + ambient +
//! diffuse) and secondary (specular) separately, as
//! `GL_SEPARATE_SPECULAR_COLOR` — the texture coordinates (s, t, q) and the
//! sphere-map coordinates are varyings; under flat shading the provoking
//! vertex's colors are given to all three corners. Per pixel (Phong, and
//! any bump-mapped shape): normal, position, (s, t, q) and the triangle's
//! p_u, p_v are varyings, and the normal is perturbed, the sphere map
//! evaluated and the lighting equation split per pixel.
//!
//! The color: modulate: texture·primary + secondary; replace: texture; no
//! texture: primary + secondary; clamped; then (1 − k)·c + k·env.
//! `perspectiveCorrect F` makes colors, texture and sphere-map coordinates
//! screen-linear varyings. λ for `mipmap` comes from differences across the
//! pixel's 2×2 quad (its top-left pixel's right and lower neighbours), as
//! OpenGL implementations compute derivatives.
//!
//! Under `shadows buffer` (scene-format.md "Shadows") each light's diffuse
//! and specular are gated by its shadow test: per pixel with
//! [`crate::lighting::sum`] gated by the frame's shadows (a queue at a
//! time: `lanes::shade_soa_body` with the shadows); per vertex (flat, Gouraud) the colors are
//! replaced by [`VertexTerms`] — each light's terms per vertex, primary and
//! secondary apart under `modulate` — read at the pixel's barycentrics (the
//! `layout.shadow` varyings, plus screen-linear weights under
//! `perspectiveCorrect F`). Under `replace` a texture hides the lighting, so
//! no shadow shows and none is tested.

use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};
use tiler_scene::{MaterialPair, Mesh, ShadeModel, Shape, TextureFilter, TextureMode, TextureWrap};

use super::bump::{gradient, perturb, tangents, PLANE_TANGENTS};
use super::envmap::{blend_weight, sphere_map};
use super::sample::{
    lambda, linear_queue, log2, Clamp, Linear, Mipmap, Nearest, Repeat, SampleScratch, Sampler,
    Wrap, Q,
};
use super::{ShapeTextures, Texture};
use crate::clip::ClipVertex;
use crate::fragment::{with_scratch, Scratch, Work};
use crate::framebuffer::{pack, to_unorm8, Rgbx, TileBuffer};
use crate::lanes::{shade_separate_lanes, shade_soa_body, SoaLight, SoaPoints};
use crate::lighting::normalize_or_zero1;
use crate::lighting::{clamp_channel, clamp_color, shade_separate, sum};
use crate::raster::line::{draw_line, RasterLine};
use crate::raster::tile::{
    fill_triangle, fill_triangle_batched, fill_triangle_queued, interpolate, Frags, BATCH, LANES,
    QUEUE, TILE_SIZE,
};
use crate::raster::{Plane, PrimInfo, RasterTri};
use crate::shadow::{FrameShadows, VertexTerms};
use crate::state::LightingState;
use crate::varyings::{Layout, Varyings, MAX_VARYINGS};
use crate::vertex::EyeVertex;
use crate::wide::F32x8;

/// What a textured draw's fragment program found at one fragment.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FragParts {
    /// Texture coordinates (after the division by q).
    pub st: Vec2,
    /// The texture's level of detail (0 unless `mipmap`).
    pub lambda: f32,
    /// The filtered texture color, when the shape has a texture.
    pub texel: Option<Vec3>,
    pub mode: TextureMode,
    /// The clamped primary (emission + ambient + diffuse) and secondary
    /// (specular) colors; without `modulate` and a texture, all in primary.
    pub primary: Vec3,
    pub secondary: Vec3,
    /// Per pixel: the unit normal used (perturbed by a bump map), before
    /// two-sided flipping.
    pub normal: Vec3,
    /// The sphere-map coordinates, the env map's color and its weight k.
    pub env: Option<(Vec2, Vec3, f32)>,
    /// The final color, clamped.
    pub color: Vec3,
}

/// Per-draw state of a textured shape's fragments.
pub struct TexDraw<'a> {
    pub layout: Layout,
    /// Lit per pixel (Phong or bump-mapped).
    pub per_pixel: bool,
    /// Flat shading: the provoking vertex's colors on every corner.
    pub flat: bool,
    /// Vertex colors split into primary and secondary (modulate with a texture).
    pub separate_specular: bool,
    texture: Option<&'a Texture>,
    mode: TextureMode,
    env: Option<(&'a Texture, f32)>,
    bump: Option<(&'a Texture, f32)>,
    filter: TextureFilter,
    wrap: TextureWrap,
    tangent_from_object: Mat3,
    plane: bool,
    lighting: &'a LightingState,
    material: MaterialPair,
    two_sided: bool,
    /// `shadows buffer`, where the lighting shows.
    shadow: Option<TexShadow<'a>>,
}

/// What a textured draw needs for shadow buffers.
struct TexShadow<'a> {
    maps: &'a FrameShadows<'a>,
    /// Flat/Gouraud: the per-vertex per-light terms (from
    /// [`TexDraw::light_vertices`]).
    terms: Option<VertexTerms>,
    triangles: &'a [[u32; 3]],
    /// Flat/Gouraud under `perspectiveCorrect F`: screen-linear
    /// barycentrics (3 values) weighing the colors.
    linear_weights: Option<usize>,
}

/// The pixel a fragment is at, for derivatives across its quad.
#[derive(Clone, Copy)]
struct Quad<'t> {
    tri: &'t RasterTri<'t>,
    planes: &'t [Plane],
    px: u32,
    py: u32,
}

/// What the texture lookups of a fragment need.
#[derive(Clone, Copy, Default)]
struct Coords {
    st: Vec2,
    env: Vec2,
    /// The (perturbed) unit normal, before two-sided flipping (per pixel).
    m: Vec3,
}

/// Quads in a row of a tile.
const ROW_QUADS: usize = TILE_SIZE as usize / 2;
const _: () = assert!(ROW_QUADS <= 64, "QuadLods::valid has a bit per quad");

/// λ belongs to a 2×2 quad: computed once per quad and kept for the quad's
/// other pixels. The row below comes after the whole row, so one row of a
/// tile's quads is kept.
struct QuadLods {
    x0: u32,
    row_qy: u32,
    valid: u64,
    row: [(f32, f32); ROW_QUADS],
}

impl QuadLods {
    fn new(x0: u32) -> QuadLods {
        QuadLods {
            x0,
            row_qy: u32::MAX,
            valid: 0,
            row: [(0.0, 0.0); ROW_QUADS],
        }
    }

    #[inline]
    fn get(&mut self, px: u32, py: u32, compute: impl FnOnce() -> (f32, f32)) -> (f32, f32) {
        let (qy, k) = (py / 2, ((px - self.x0) / 2) as usize % ROW_QUADS);
        if qy != self.row_qy {
            self.row_qy = qy;
            self.valid = 0;
        }
        if self.valid & (1 << k) == 0 {
            self.row[k] = compute();
            self.valid |= 1 << k;
        }
        self.row[k]
    }
}

/// Quads a queue's λ cache keeps: one per column of quads of a tile (a
/// key miss only costs a computation, so any width is correct).
const CACHED_QUADS: usize = TILE_SIZE as usize / 2;

/// λ per 2×2 quad for the queue (`TexDraw::lods_queue`): every pixel of a
/// quad has its quad's λ, so a queue computes it once for each quad it
/// holds that the queues before it (of the same triangle in the same
/// tile) did not, and the rest copy it — the same bits as computing it at
/// every fragment. Direct-mapped by quad column; a quad's key is exact,
/// so a collision only recomputes.
#[repr(C, align(64))]
pub struct QuadLambdas {
    /// The quad (x/2 | y/2 << 16) each column holds, or `u32::MAX`.
    key: [u32; CACHED_QUADS],
    /// Where in `vals` each column's λ is.
    slot: [u32; CACHED_QUADS],
    /// The columns' λ carried from the last queue (`..CACHED_QUADS`),
    /// then this queue's computed ones.
    vals: [f32; CACHED_QUADS + QUEUE],
    /// Each fragment's λ in `vals`.
    src: [u32; QUEUE],
    /// The top-left pixels of the quads to compute.
    qx: [u32; QUEUE],
    qy: [u32; QUEUE],
    rho: Q,
    /// The walk ([`Frags::walk`]) the keys are of.
    walk: u64,
}

impl Default for QuadLambdas {
    fn default() -> Self {
        QuadLambdas::new()
    }
}

impl QuadLambdas {
    pub fn new() -> QuadLambdas {
        QuadLambdas {
            key: [u32::MAX; CACHED_QUADS],
            slot: [0; CACHED_QUADS],
            vals: [0.0; CACHED_QUADS + QUEUE],
            src: [0; QUEUE],
            qx: [0; QUEUE],
            qy: [0; QUEUE],
            rho: [0.0; QUEUE],
            walk: 0,
        }
    }
}

/// The picture coordinates of a tile's pixel index.
#[inline]
fn pixel_of(i: usize, x0: u32, y0: u32, width: u32) -> (u32, u32) {
    (x0 + i as u32 % width, y0 + i as u32 / width)
}

/// (s, t) = (s·q, t·q)/q at a pixel from the texture coordinates' planes
/// alone — the same arithmetic as `interpolate` followed by `coords`.
#[inline]
fn interpolate_st(
    tri: &RasterTri,
    planes: &[Plane],
    layout: &Layout,
    at: usize,
    fx: f32,
    fy: f32,
) -> Vec2 {
    let w = 1.0 / tri.inv_w.at(fx, fy);
    let p = &planes[tri.planes as usize + at..tri.planes as usize + at + 3];
    let mut v = [0.0f32; 3];
    for (k, plane) in p.iter().enumerate() {
        let x = plane.at(fx, fy);
        v[k] = if layout.screen_linear & (1 << (at + k)) != 0 {
            x
        } else {
            x * w
        };
    }
    if v[2] != 0.0 {
        Vec2::new(v[0] / v[2], v[1] / v[2])
    } else {
        Vec2::ZERO
    }
}

/// a/q, or 0 where q = 0 — as `if q != 0.0 { a / q } else { 0.0 }`,
/// written so that the division is not a branch (it vectorizes): a/q
/// where q ≠ 0, +0 (the bits masked off) where q = 0.
#[inline(always)]
fn div_or_zero(a: f32, q: f32) -> f32 {
    let ok = q != 0.0;
    let x = a / if ok { q } else { 1.0 };
    f32::from_bits(x.to_bits() & if ok { u32::MAX } else { 0 })
}

/// (s, t) = (s·q, t·q)/q at every queued fragment straight from the
/// three planes (`w`: the perspective factors, None when screen-linear):
/// each value as [`Frags::plane`] gives it, then [`div_or_zero`], as the
/// rows of [`Frags::varyings`] divided.
#[inline(always)]
fn st_from_planes(
    f: &Frags,
    (ps, pt, pq): (&Plane, &Plane, &Plane),
    w: Option<&Q>,
    (s, t): (&mut Q, &mut Q),
) {
    match w {
        Some(w) => {
            for g in 0..f.groups() {
                let ((x, y), w) = (f.xy(g), F32x8::load(w, g));
                let q = pq.at_points(x, y) * w;
                (ps.at_points(x, y) * w).map2(q, div_or_zero).store(s, g);
                (pt.at_points(x, y) * w).map2(q, div_or_zero).store(t, g);
            }
        }
        None => {
            for g in 0..f.groups() {
                let (x, y) = f.xy(g);
                let q = pq.at_points(x, y);
                ps.at_points(x, y).map2(q, div_or_zero).store(s, g);
                pt.at_points(x, y).map2(q, div_or_zero).store(t, g);
            }
        }
    }
}

/// `o·p + q` at every queued fragment (`*o *= p` without `ps`), p and q
/// the varyings of planes `pc` and `ps` as [`Frags::plane`] gives them
/// (`w`: the perspective factors, None when screen-linear): the texture
/// modulated by the vertex colors without rows of them.
#[inline(always)]
fn modulate_from_planes(f: &Frags, pc: &Plane, ps: Option<&Plane>, w: Option<&Q>, o: &mut Q) {
    match (w, ps) {
        (Some(w), Some(ps)) => {
            for g in 0..f.groups() {
                let ((x, y), w, v) = (f.xy(g), F32x8::load(w, g), F32x8::load(o, g));
                (v * (pc.at_points(x, y) * w) + ps.at_points(x, y) * w).store(o, g);
            }
        }
        (Some(w), None) => {
            for g in 0..f.groups() {
                let ((x, y), w, v) = (f.xy(g), F32x8::load(w, g), F32x8::load(o, g));
                (v * (pc.at_points(x, y) * w)).store(o, g);
            }
        }
        (None, Some(ps)) => {
            for g in 0..f.groups() {
                let ((x, y), v) = (f.xy(g), F32x8::load(o, g));
                (v * pc.at_points(x, y) + ps.at_points(x, y)).store(o, g);
            }
        }
        (None, None) => {
            for g in 0..f.groups() {
                let ((x, y), v) = (f.xy(g), F32x8::load(o, g));
                (v * pc.at_points(x, y)).store(o, g);
            }
        }
    }
}

/// (s, t) = (s·q, t·q)/q at every queued fragment from the texture
/// coordinates' rows `at..at + 3`, as [`TexDraw::coords`] divides them.
#[inline(always)]
fn st_from_rows(var: &[Q; MAX_VARYINGS], at: usize, n: usize, (s, t): (&mut Q, &mut Q)) {
    let (vs, vt, vq) = (&var[at], &var[at + 1], &var[at + 2]);
    for g in 0..n / LANES {
        let q = F32x8::load(vq, g);
        F32x8::load(vs, g).map2(q, div_or_zero).store(s, g);
        F32x8::load(vt, g).map2(q, div_or_zero).store(t, g);
    }
}

/// The sphere-map coordinates at every queued fragment from its position
/// (rows `p_at..p_at + 4`, divided by w) and unit normal `m`, as
/// [`TexDraw::coords`].
#[inline(always)]
fn env_coords_queue(
    var: &[Q; MAX_VARYINGS],
    p_at: usize,
    n: usize,
    m: &[Q; 3],
    env_st: &mut [Q; 2],
) {
    for k in 0..n {
        let pos = Vec3::new(var[p_at][k], var[p_at + 1][k], var[p_at + 2][k]);
        let pos = pos / var[p_at + 3][k];
        let st = sphere_map(pos, Vec3::new(m[0][k], m[1][k], m[2][k]));
        (env_st[0][k], env_st[1][k]) = (st.x, st.y);
    }
}

/// texture·primary + secondary at every queued fragment (texture·primary
/// without a secondary), the texture in `color`: `modulate`.
#[inline(always)]
fn modulate_rows(n: usize, (prim, sec): ([&Q; 3], Option<[&Q; 3]>), color: &mut [Q; 3]) {
    for c in 0..3 {
        let (o, p) = (&mut color[c], prim[c]);
        match sec {
            Some(sec) => {
                for g in 0..n / LANES {
                    let v = F32x8::load(o, g) * F32x8::load(p, g) + F32x8::load(sec[c], g);
                    v.store(o, g);
                }
            }
            None => {
                for g in 0..n / LANES {
                    (F32x8::load(o, g) * F32x8::load(p, g)).store(o, g);
                }
            }
        }
    }
}

/// clamp_color, then Vec3::lerp toward the env map's color `env` by
/// `k_env`, at every queued fragment.
#[inline(always)]
fn blend_env(n: usize, k_env: f32, env: &[Q; 3], color: &mut [Q; 3]) {
    for (o, e) in color.iter_mut().zip(env) {
        for g in 0..n / LANES {
            let v = F32x8::load(o, g).map(clamp_channel);
            (v * (1.0 - k_env) + F32x8::load(e, g) * k_env).store(o, g);
        }
    }
}

/// (x, y, z)/w with w = 1, or the point at infinity (w = 0) as it is.
#[inline]
fn dehomogenize(p: Vec4) -> Vec4 {
    if p.w != 0.0 {
        (p.truncate() / p.w).extend(1.0)
    } else {
        p
    }
}

/// Varyings `at..at + 3` of queued fragment `k`.
#[inline(always)]
fn vec3_at_lane(var: &[Q; MAX_VARYINGS], at: usize, k: usize) -> Vec3 {
    Vec3::new(var[at][k], var[at + 1][k], var[at + 2][k])
}

#[inline]
fn vec3_at(var: &Varyings, at: usize) -> Vec3 {
    Vec3::new(var[at], var[at + 1], var[at + 2])
}

crate::simd::dispatch_generic! {
    /// [`fill_queued_body`] compiled for the `simd` variant in use.
    fn fill_queued_isa<S: Sampler>(
        draw: &TexDraw<'_>,
        tile: &mut TileBuffer,
        tri: &RasterTri,
        planes: &[Plane],
        scratch: &mut Scratch,
    ) = fill_queued_body;
}

/// The queued fill ([`TexDraw::fill_lanes`]): walk, depth and
/// [`TexDraw::shade_queue`], all inlined into one function per `simd`
/// variant.
#[inline(always)]
fn fill_queued_body<S: Sampler>(
    draw: &TexDraw<'_>,
    tile: &mut TileBuffer,
    tri: &RasterTri,
    planes: &[Plane],
    Scratch { frags, work }: &mut Scratch,
) {
    fill_triangle_queued(
        tile,
        tri,
        frags,
        #[inline(always)]
        |f, colors| shade_queue_isa::<S>(draw, tri, planes, f, work, colors),
    );
}

crate::simd::dispatch_generic! {
    /// [`TexDraw::shade_queue`] compiled for the `simd` variant in use, and
    /// called, not inlined, from the walk of [`fill_queued_body`]: inlined,
    /// its registers crowded the walk's loop (values of the walk spilled
    /// and reloaded around every group).
    #[inline(never)]
    fn shade_queue_isa<S: Sampler>(
        draw: &TexDraw<'_>,
        tri: &RasterTri,
        planes: &[Plane],
        f: &Frags,
        work: &mut Work,
        colors: &mut [Rgbx],
    ) = shade_queue_body;
}

#[inline(always)]
fn shade_queue_body<S: Sampler>(
    draw: &TexDraw<'_>,
    tri: &RasterTri,
    planes: &[Plane],
    f: &Frags,
    work: &mut Work,
    colors: &mut [Rgbx],
) {
    draw.shade_queue::<S>(tri, planes, f, work, colors)
}

impl<'a> TexDraw<'a> {
    /// The program for `shape`, or None when it needs none of this (the
    /// plain fragment stage then draws it).
    pub fn new(
        shape: &'a Shape,
        textures: &'a ShapeTextures,
        shade_model: ShadeModel,
        lighting: &'a LightingState,
        two_sided: bool,
        eye_from_object: Mat4,
        shadows: Option<&'a FrameShadows<'a>>,
    ) -> Option<TexDraw<'a>> {
        let tx = &shape.texturing;
        let texture = textures.texture.as_deref();
        let env = textures
            .env
            .as_deref()
            .map(|t| (t, blend_weight(shape.ray_trace.reflectivity)));
        let bump = textures
            .bump
            .as_deref()
            .zip(tx.bump_map.as_ref())
            .map(|(t, b)| (t, b.strength));
        if texture.is_none() && env.is_none() && bump.is_none() && tx.perspective_correct {
            return None;
        }
        let per_pixel = shade_model == ShadeModel::Phong || bump.is_some();
        let separate_specular = !per_pixel && texture.is_some() && tx.mode == TextureMode::Modulate;
        let sl = !tx.perspective_correct;
        // `replace` with a texture: the color is the texture's alone.
        let shadows = shadows.filter(|_| !(texture.is_some() && tx.mode == TextureMode::Replace));
        let vertex_shadows = shadows.is_some() && !per_pixel;
        let mut layout = Layout::default();
        let mut linear_weights = None;
        if per_pixel {
            layout.normal = Some(layout.reserve(3, false));
            layout.pos_eye = Some(layout.reserve(4, false));
            if texture.is_some() || bump.is_some() {
                layout.texcoord = Some(layout.reserve(3, sl));
            }
            if bump.is_some() {
                layout.tangents = Some(layout.reserve(6, false));
            }
        } else {
            if !vertex_shadows {
                layout.color = Some(layout.reserve(3, sl));
                if separate_specular {
                    layout.specular = Some(layout.reserve(3, sl));
                }
            }
            if texture.is_some() {
                layout.texcoord = Some(layout.reserve(3, sl));
            }
            if env.is_some() {
                layout.env = Some(layout.reserve(2, sl));
            }
            if vertex_shadows {
                // As draw.rs lays them out for untextured shapes: the
                // barycentrics, then the triangle's index.
                layout.shadow = Some(layout.reserve(3, false));
                layout.reserve(1, true);
                if sl {
                    linear_weights = Some(layout.reserve(3, true));
                }
            }
        }
        Some(TexDraw {
            layout,
            per_pixel,
            flat: !per_pixel && shade_model == ShadeModel::Flat,
            separate_specular,
            texture,
            mode: tx.mode,
            env,
            bump,
            filter: tx.filter,
            wrap: tx.wrap,
            tangent_from_object: Mat3::from_mat4(eye_from_object),
            plane: shape.is_plane,
            lighting,
            material: shape.material,
            two_sided,
            shadow: shadows.map(|maps| TexShadow {
                maps,
                terms: None,
                triangles: &shape.mesh.triangles,
                linear_weights,
            }),
        })
    }

    /// Whether the vertex stage must light the vertices (flat/Gouraud
    /// without shadow buffers: the vertex colors are varyings).
    pub fn lit_per_vertex(&self) -> bool {
        !self.per_pixel && self.layout.color.is_some()
    }

    /// Flat/Gouraud under shadow buffers: computes the per-vertex per-light
    /// terms of the draw's transformed vertices.
    pub fn light_vertices(&mut self, vertices: &[EyeVertex]) {
        if self.per_pixel {
            return;
        }
        if let Some(sh) = &mut self.shadow {
            let build = if self.separate_specular {
                VertexTerms::separate
            } else {
                VertexTerms::new
            };
            sh.terms = Some(build(
                vertices,
                self.lighting,
                &self.material,
                self.two_sided,
            ));
        }
    }

    /// Fills this program's varyings of a triangle's three corners (after
    /// the common ones: colors, normal, position).
    pub fn corners(
        &self,
        cv: &mut [ClipVertex; 3],
        v: [&EyeVertex; 3],
        tri: [u32; 3],
        mesh: &Mesh,
        back: bool,
    ) {
        let layout = &self.layout;
        for k in 0..3 {
            let var = &mut cv[k].var;
            if let Some(at) = layout.texcoord {
                var[at] = v[k].texcoord.x;
                var[at + 1] = v[k].texcoord.y;
                var[at + 2] = v[k].pos_eye.w;
            }
            if let Some(at) = layout.specular {
                let c = if back && self.two_sided {
                    v[k].back_specular
                } else {
                    v[k].front_specular
                };
                var[at..at + 3].copy_from_slice(&c.to_array());
            }
            if let Some(at) = layout.env {
                let st = sphere_map(v[k].pos_eye.truncate(), v[k].normal_eye);
                var[at] = st.x;
                var[at + 1] = st.y;
            }
            if let Some(at) = self.shadow.as_ref().and_then(|s| s.linear_weights) {
                var[at..at + 3].fill(0.0);
                var[at + k] = 1.0;
            }
        }
        if self.flat {
            for at in [layout.color, layout.specular].into_iter().flatten() {
                for k in 0..2 {
                    for c in 0..3 {
                        cv[k].var[at + c] = cv[2].var[at + c];
                    }
                }
            }
        }
        if let Some(at) = layout.tangents {
            let (pu, pv) = if self.plane {
                PLANE_TANGENTS
            } else {
                let p = tri.map(|i| mesh.positions[i as usize].truncate());
                let st = tri.map(|i| mesh.texcoords[i as usize]);
                tangents(p, st)
            };
            let (pu, pv) = (self.tangent_from_object * pu, self.tangent_from_object * pv);
            for c in cv.iter_mut() {
                c.var[at..at + 3].copy_from_slice(&pu.to_array());
                c.var[at + 3..at + 6].copy_from_slice(&pv.to_array());
            }
        }
    }

    /// Fills `tri` into `tile`, the sampler chosen once for the triangle.
    pub fn fill(&self, tile: &mut TileBuffer, tri: &RasterTri, planes: &[Plane]) {
        use TextureFilter as F;
        use TextureWrap as W;
        match (self.filter, self.wrap) {
            (F::Nearest, W::Repeat) => self.fill_with::<Nearest<Repeat>>(tile, tri, planes),
            (F::Nearest, W::Clamp) => self.fill_with::<Nearest<Clamp>>(tile, tri, planes),
            (F::Linear, W::Repeat) => self.fill_with::<Linear<Repeat>>(tile, tri, planes),
            (F::Linear, W::Clamp) => self.fill_with::<Linear<Clamp>>(tile, tri, planes),
            (F::Mipmap, W::Repeat) => self.fill_with::<Mipmap<Repeat>>(tile, tri, planes),
            (F::Mipmap, W::Clamp) => self.fill_with::<Mipmap<Clamp>>(tile, tri, planes),
        }
    }

    fn fill_with<S: Sampler>(&self, tile: &mut TileBuffer, tri: &RasterTri, planes: &[Plane]) {
        // The queue: everything but an env map's λ and shadow buffers
        // under flat and Gouraud (their per-vertex terms).
        let queued = !crate::simd::per_pixel_only();
        let shadows_ok = self.shadow.is_none() || self.per_pixel;
        if queued && shadows_ok && (self.env.is_none() || !S::NEEDS_LOD) {
            return self.fill_lanes::<S>(tile, tri, planes);
        }
        if queued && self.per_pixel && self.shadow.is_none() {
            return self.fill_batched::<S>(tile, tri, planes);
        }
        let mut quads = QuadLods::new(tile.x0);
        fill_triangle(tile, tri, planes, &self.layout, |prim, var, px, py| {
            let lods = self.quad_lods::<S>(&mut quads, tri, planes, px, py);
            self.shade::<S>(prim, var, lods)
        });
    }

    /// Every draw but an env map with `mipmap` and flat or Gouraud shapes
    /// under shadow buffers: the whole triangle compiled for the `simd`
    /// variant in use, its fragments shaded a queue at a time
    /// ([`Self::shade_queue`]; under shadow buffers the per-pixel
    /// lighting of Phong and bump maps, each light gated by its shadow
    /// test).
    fn fill_lanes<S: Sampler>(&self, tile: &mut TileBuffer, tri: &RasterTri, planes: &[Plane]) {
        with_scratch(|scratch| fill_queued_isa::<S>(self, tile, tri, planes, scratch));
    }

    /// The colors of a queue of fragments: varyings, texture coordinates,
    /// per pixel the normal, the position and the equation
    /// (`lanes::shade_separate_lanes`), λ from each fragment's quad, the
    /// texture sampled and applied — each a loop over the queue. The same
    /// arithmetic as [`Self::parts`] on each pixel, so the same bits.
    #[inline(always)]
    fn shade_queue<S: Sampler>(
        &self,
        tri: &RasterTri,
        planes: &[Plane],
        f: &Frags,
        sc: &mut Work,
        colors: &mut [Rgbx],
    ) {
        let layout = &self.layout;
        // Computed on whole groups; written for the real fragments.
        let n = f.lanes();
        let Work {
            w,
            var,
            s,
            t,
            primary,
            secondary,
            color,
            lambda,
            quads,
            bytes,
            sample,
            pts,
            light,
            m,
            env_st,
            tmp,
        } = sc;
        f.w(tri, w);
        // A secondary color zero at every corner (no specular in the
        // material or the lights) has planes of zeros: ±0 at every
        // fragment where w is finite, and adding ±0 changes no byte (see
        // below): then not interpolated, and not added.
        let base = tri.planes as usize;
        let zero_specular = layout.specular.is_some_and(|at| {
            planes[base + at..base + at + 3]
                .iter()
                .all(|p| p.a == 0.0 && p.dx == 0.0 && p.dy == 0.0)
        }) && w[..n].iter().fold(true, |ok, w| ok & w.is_finite());
        let skip = match layout.specular {
            Some(at) if zero_specular => 0b111 << at,
            _ => 0,
        };
        // Flat and Gouraud: the texture coordinates are read only for
        // (s, t), so their planes are evaluated where s and t are
        // computed, without rows of their own (per pixel, the queue's
        // fallback to fragment-by-fragment shading reads the rows).
        let fuse_st = !self.per_pixel && layout.texcoord.is_some();
        let mut skip = match layout.texcoord {
            Some(at) if fuse_st => skip | 0b111 << at,
            _ => skip,
        };
        // Likewise the vertex colors under a texture: evaluated where
        // `modulate` multiplies (and `replace` does not read them).
        let fuse_colors = !self.per_pixel && self.texture.is_some();
        if fuse_colors {
            for at in [layout.color, layout.specular].into_iter().flatten() {
                skip |= 0b111 << at;
            }
        }
        f.planes_except(tri, planes, layout, skip, w, var);
        if let (Some(at), true) = (layout.texcoord, fuse_st) {
            let p = &planes[base + at..base + at + 3];
            let linear = layout.screen_linear & (1 << at) != 0;
            st_from_planes(f, (&p[0], &p[1], &p[2]), (!linear).then_some(&*w), (s, t));
        } else if let Some(at) = layout.texcoord {
            st_from_rows(var, at, n, (s, t));
        }
        if self.per_pixel {
            let p_at = layout.pos_eye.unwrap_or(0);
            if var[p_at + 3][..n].contains(&0.0) {
                return self.shade_queue_scalar::<S>(tri, planes, f, var, colors);
            }
            self.normals_queue::<S::W>(var, n, (s, t), m, (sample, tmp));
            if self.env.is_some() {
                env_coords_queue(var, p_at, n, m, env_st);
            }
            self.light_queue(
                tri,
                var,
                n,
                m,
                (&mut *pts, &mut *light),
                (primary, secondary),
            );
        }
        let (prim, sec, env_rows) =
            self.color_rows(var, (primary, secondary, env_st), zero_specular);
        match self.texture {
            None => {
                // primary + secondary, as `modulate_rows` of a white
                // texture: 1·p is p exactly.
                for c in color.iter_mut() {
                    c[..n].fill(1.0);
                }
                modulate_rows(n, (prim, sec), color);
            }
            Some(tex) => {
                if S::NEEDS_LOD {
                    self.lods_queue(tex, tri, planes, f, (quads, lambda));
                }
                S::sample_queue(tex, n, (s, t), lambda, sample, color);
                if self.mode == TextureMode::Modulate && fuse_colors {
                    let c_at = layout.color.unwrap_or(0);
                    let s_at = layout.specular.filter(|_| !zero_specular);
                    let linear = layout.screen_linear & (1 << c_at) != 0;
                    let w = (!linear).then_some(&*w);
                    for (c, o) in color.iter_mut().enumerate() {
                        let pc = &planes[base + c_at + c];
                        let ps = s_at.map(|at| &planes[base + at + c]);
                        modulate_from_planes(f, pc, ps, w, o);
                    }
                } else if self.mode == TextureMode::Modulate {
                    modulate_rows(n, (prim, sec), color);
                }
            }
        }
        if let Some((env, k_env)) = self.env {
            S::sample_queue(env, n, (env_rows[0], env_rows[1]), lambda, sample, tmp);
            blend_env(n, k_env, tmp, color);
        }
        // clamp_color then to_unorm8 is to_unorm8 (which clamps, NaN to 0).
        f.write_colors(color, bytes, colors);
    }

    /// The rows of a queue's primary and secondary colors and env map
    /// coordinates: read where they are (the varyings' rows, or per pixel
    /// what the equation wrote), not copied. Without a secondary color (or
    /// with `zero_specular`) none: nothing is added, and x + 0 differs from
    /// x only for x = −0, which gives the same byte.
    #[inline(always)]
    #[allow(clippy::type_complexity)]
    fn color_rows<'q>(
        &self,
        var: &'q [Q; MAX_VARYINGS],
        (primary, secondary, env_st): (&'q [Q; 3], &'q [Q; 3], &'q [Q; 2]),
        zero_specular: bool,
    ) -> ([&'q Q; 3], Option<[&'q Q; 3]>, [&'q Q; 2]) {
        if self.per_pixel {
            return (
                [&primary[0], &primary[1], &primary[2]],
                Some([&secondary[0], &secondary[1], &secondary[2]]),
                [&env_st[0], &env_st[1]],
            );
        }
        let layout = &self.layout;
        let c_at = layout.color.unwrap_or(0);
        let e_at = layout.env.unwrap_or(0);
        (
            [&var[c_at], &var[c_at + 1], &var[c_at + 2]],
            layout
                .specular
                .filter(|_| !zero_specular)
                .map(|at| [&var[at], &var[at + 1], &var[at + 2]]),
            [&var[e_at], &var[e_at + 1]],
        )
    }

    /// The unit normals of a queue, before two-sided flipping, as
    /// [`Self::coords`] computes them: the interpolated normal renormalized
    /// (`normalize_or_zero`), then under a bump map perturbed by the
    /// gradient of its gray levels (four bilinear taps a fragment, taken as
    /// loops over the queue).
    #[inline(always)]
    fn normals_queue<W: Wrap>(
        &self,
        var: &[Q; MAX_VARYINGS],
        n: usize,
        (s, t): (&Q, &Q),
        m: &mut [Q; 3],
        (sample, tmp): (&mut SampleScratch, &mut [Q; 3]),
    ) {
        let n_at = self.layout.normal.unwrap_or(0);
        {
            // Slices of the queue's length: no bounds check in the loop.
            let (x, y, z) = (&var[n_at][..n], &var[n_at + 1][..n], &var[n_at + 2][..n]);
            let [m0, m1, m2] = m;
            let (m0, m1, m2) = (&mut m0[..n], &mut m1[..n], &mut m2[..n]);
            for k in 0..n {
                (m0[k], m1[k], m2[k]) = normalize_or_zero1(x[k], y[k], z[k]);
            }
        }
        let (Some((bump, strength)), Some(at)) = (self.bump, self.layout.tangents) else {
            return;
        };
        // bump::gradient: the gray level at st ± (1/w, 0) and st ± (0, 1/h).
        let level = &bump.levels[0];
        let (w, h) = (level.width as f32, level.height as f32);
        let (du, dv) = (1.0 / w, 1.0 / h);
        // A function, inlined: a closure is compiled for the features of
        // the function it is written in, not the dispatched variant's.
        #[inline(always)]
        #[allow(clippy::too_many_arguments)]
        fn gray_at<W: Wrap>(
            level: &super::Level,
            n: usize,
            (s, t): (&Q, &Q),
            (ds, dt): (f32, f32),
            (sample, tmp): (&mut SampleScratch, &mut [Q; 3]),
            out: &mut Q,
        ) {
            let (mut ss, mut ts) = ([0.0; QUEUE], [0.0; QUEUE]);
            for g in 0..n / LANES {
                (F32x8::load(s, g) + ds).store(&mut ss, g);
                (F32x8::load(t, g) + dt).store(&mut ts, g);
            }
            linear_queue::<W>(level, n, &ss, &ts, sample, tmp);
            let [r, gr, b] = &*tmp;
            for g in 0..n / LANES {
                let sum = F32x8::load(r, g) + F32x8::load(gr, g) + F32x8::load(b, g);
                (sum / 3.0).store(out, g);
            }
        }
        let (mut g0, mut g1) = ([0.0; QUEUE], [0.0; QUEUE]);
        gray_at::<W>(level, n, (s, t), (du, 0.0), (sample, tmp), &mut g0);
        gray_at::<W>(level, n, (s, t), (-du, -0.0), (sample, tmp), &mut g1);
        let mut tu = [0.0f32; QUEUE];
        for g in 0..n / LANES {
            (strength * (F32x8::load(&g0, g) - F32x8::load(&g1, g)) * 0.5 * w).store(&mut tu, g);
        }
        gray_at::<W>(level, n, (s, t), (0.0, dv), (sample, tmp), &mut g0);
        gray_at::<W>(level, n, (s, t), (-0.0, -dv), (sample, tmp), &mut g1);
        for k in 0..n {
            let tv = strength * (g0[k] - g1[k]) * 0.5 * h;
            let mk = Vec3::new(m[0][k], m[1][k], m[2][k]);
            let pu = vec3_at_lane(var, at, k);
            let pv = vec3_at_lane(var, at + 3, k);
            let p = perturb(mk, pu, pv, tu[k], tv);
            (m[0][k], m[1][k], m[2][k]) = (p.x, p.y, p.z);
        }
    }

    /// Per-pixel lighting of a queue with unit normals `m`
    /// (`lanes::shade_soa_body`, one loop per light over the queue),
    /// clamped. No position may be at infinity.
    #[inline(always)]
    fn light_queue(
        &self,
        tri: &RasterTri,
        var: &[Q; MAX_VARYINGS],
        n: usize,
        m: &[Q; 3],
        (pts, light): (&mut SoaPoints<QUEUE>, &mut SoaLight<QUEUE>),
        (primary, secondary): (&mut [Q; 3], &mut [Q; 3]),
    ) {
        let p_at = self.layout.pos_eye.unwrap_or(0);
        let back = tri.info.back && self.two_sided;
        let material = if back {
            &self.material.back
        } else {
            &self.material.front
        };
        pts.n = n;
        // dehomogenize (w ≠ 0 here), and the side lit: a loop a row, over
        // slices of the queue's length (no bounds check, vectorized).
        let w = &var[p_at + 3];
        for c in 0..3 {
            let (v, i) = (&var[p_at + c], &m[c]);
            for g in 0..n / LANES {
                (F32x8::load(v, g) / F32x8::load(w, g)).store(&mut pts.p[c], g);
                let m = F32x8::load(i, g);
                if back { -m } else { m }.store(&mut pts.m[c], g);
            }
        }
        let shadows = self.shadow.as_ref().map(|sh| sh.maps);
        shade_soa_body(self.lighting, material, pts, light, (shadows, true));
        for c in 0..3 {
            for g in 0..n / LANES {
                F32x8::load(&light.primary[c], g)
                    .map(clamp_channel)
                    .store(&mut primary[c], g);
                F32x8::load(&light.secondary[c], g)
                    .map(clamp_channel)
                    .store(&mut secondary[c], g);
            }
        }
    }

    /// A queue with a point at infinity: the scalar equation's homogeneous
    /// rules, fragment by fragment.
    #[cold]
    fn shade_queue_scalar<S: Sampler>(
        &self,
        tri: &RasterTri,
        planes: &[Plane],
        f: &Frags,
        var: &[[f32; QUEUE]; MAX_VARYINGS],
        colors: &mut [Rgbx],
    ) {
        for k in 0..f.n {
            let v: Varyings = std::array::from_fn(|j| var[j][k]);
            let (px, py) = (f.px(k), f.py(k));
            let lods = if S::NEEDS_LOD {
                self.lods::<S::W>(Quad {
                    tri,
                    planes,
                    px,
                    py,
                })
            } else {
                (0.0, 0.0)
            };
            colors[f.at[k] as usize] = pack(self.shade::<S>(tri.info, &v, lods));
        }
    }

    /// λ of each queued fragment's quad (its top-left pixel's right and
    /// lower neighbours), as [`Self::lods`] computes it for one pixel.
    #[inline(always)]
    fn lods_queue(
        &self,
        tex: &Texture,
        tri: &RasterTri,
        planes: &[Plane],
        f: &Frags,
        (quads, out): (&mut QuadLambdas, &mut Q),
    ) {
        let at = self.layout.texcoord.unwrap_or(0);
        let p = &planes[tri.planes as usize + at..tri.planes as usize + at + 3];
        let (p0, p1, p2) = (p[0], p[1], p[2]);
        let linear = |j: usize| self.layout.screen_linear & (1 << (at + j)) != 0;
        let (l0, l1, l2) = (linear(0), linear(1), linear(2));
        let iw = tri.inv_w;
        let (ref_x, ref_y) = (tri.ref_x, tri.ref_y);
        let st = |fx: f32, fy: f32| {
            let w = 1.0 / iw.at(fx, fy);
            let v0 = if l0 { p0.at(fx, fy) } else { p0.at(fx, fy) * w };
            let v1 = if l1 { p1.at(fx, fy) } else { p1.at(fx, fy) * w };
            let v2 = if l2 { p2.at(fx, fy) } else { p2.at(fx, fy) * w };
            (div_or_zero(v0, v2), div_or_zero(v1, v2))
        };
        let level = &tex.levels[0];
        let (sw, sh) = (level.width as f32, level.height as f32);
        let QuadLambdas {
            key,
            slot,
            vals,
            src,
            qx,
            qy,
            rho,
            walk,
        } = quads;
        if *walk != f.walk {
            *walk = f.walk;
            key.fill(u32::MAX);
        }
        // The last queue's λ of each column, where the columns' slots
        // still point (a slot is the column itself or past CACHED_QUADS).
        for c in 0..CACHED_QUADS {
            vals[c] = vals[(slot[c] as usize).min(CACHED_QUADS + QUEUE - 1)];
            slot[c] = c as u32;
        }
        // The quads to compute, each once. A quad's pixels of one row are
        // side by side in the queue: the cache is looked up once a run.
        let (mut m, mut run, mut at) = (0, u32::MAX, 0);
        for k in 0..f.n {
            let (x, y) = (f.px(k) / 2, f.py(k) / 2);
            let q = x | y << 16;
            if q != run {
                run = q;
                let c = x as usize % CACHED_QUADS;
                if key[c] != q {
                    key[c] = q;
                    slot[c] = (CACHED_QUADS + m) as u32;
                    (qx[m], qy[m]) = (2 * x, 2 * y);
                    m += 1;
                }
                at = slot[c];
            }
            src[k] = at;
        }
        let (n, lanes) = (f.n, f.lanes());
        for k in n..lanes {
            src[k] = src[n.max(1) - 1];
        }
        let todo = m.div_ceil(LANES) * LANES;
        for i in m..todo {
            (qx[i], qy[i]) = (qx[m.max(1) - 1], qy[m.max(1) - 1]);
        }
        for i in 0..todo {
            let (qx, qy) = (qx[i], qy[i]);
            let fx0 = qx as f32 + 0.5 - ref_x;
            let fx1 = (qx + 1) as f32 + 0.5 - ref_x;
            let fy0 = qy as f32 + 0.5 - ref_y;
            let fy1 = (qy + 1) as f32 + 0.5 - ref_y;
            let (s00, t00) = st(fx0, fy0);
            let (s10, t10) = st(fx1, fy0);
            let (s01, t01) = st(fx0, fy1);
            // sample::lambda: ρ = max(|∂/∂x · size|, |∂/∂y · size|).
            let (ux, vx) = ((s10 - s00) * sw, (t10 - t00) * sh);
            let (uy, vy) = ((s01 - s00) * sw, (t01 - t00) * sh);
            rho[i] = (ux * ux + vx * vx).sqrt().max((uy * uy + vy * vy).sqrt());
        }
        // sample::lambda's log2 (no libm call: a loop that vectorizes).
        for (o, &r) in vals[CACHED_QUADS..CACHED_QUADS + todo]
            .iter_mut()
            .zip(&rho[..todo])
        {
            *o = log2(r);
        }
        for (o, &i) in out[..lanes].iter_mut().zip(&src[..lanes]) {
            *o = vals[(i as usize).min(CACHED_QUADS + QUEUE - 1)];
        }
    }

    /// λ of the quad of pixel (px, py), computed once per quad (when the
    /// sampler reads it).
    #[inline]
    fn quad_lods<S: Sampler>(
        &self,
        quads: &mut QuadLods,
        tri: &RasterTri,
        planes: &[Plane],
        px: u32,
        py: u32,
    ) -> (f32, f32) {
        if !S::NEEDS_LOD {
            return (0.0, 0.0);
        }
        quads.get(px, py, || {
            self.lods::<S::W>(Quad {
                tri,
                planes,
                px,
                py,
            })
        })
    }

    /// Per-pixel lighting without shadow buffers: fragments lit eight at a
    /// time (`lanes::shade_separate_lanes`, the same bits as
    /// `shade_separate`), textured one by one.
    fn fill_batched<S: Sampler>(&self, tile: &mut TileBuffer, tri: &RasterTri, planes: &[Plane]) {
        let x0 = tile.x0;
        let back = tri.info.back && self.two_sided;
        let material = if back {
            &self.material.back
        } else {
            &self.material.front
        };
        let mut quads = QuadLods::new(x0);
        let mut lods = |px: u32, py: u32| self.quad_lods::<S>(&mut quads, tri, planes, px, py);
        let tile_width = tile.width;
        let tile_y0 = tile.y0;
        fill_triangle_batched(tile, tri, planes, &self.layout, |prim, vars, n, at, out| {
            let coords: [Coords; BATCH] =
                std::array::from_fn(|k| self.coords::<S::W>(&vars[k.min(n - 1)]));
            let pos: [Vec4; BATCH] = std::array::from_fn(|k| self.position(&vars[k.min(n - 1)]));
            if pos.iter().any(|p| p.w == 0.0) {
                for k in 0..n {
                    let (px, py) = pixel_of(at[k], x0, tile_y0, tile_width);
                    let c = self.parts::<S>(prim, &vars[k], lods(px, py)).color;
                    out[k] = [to_unorm8(c.x), to_unorm8(c.y), to_unorm8(c.z)];
                }
                return;
            }
            let m: [Vec3; BATCH] =
                std::array::from_fn(|k| if back { -coords[k].m } else { coords[k].m });
            let (p, s) = shade_separate_lanes(self.lighting, material, &pos, &m);
            for k in 0..n {
                let (px, py) = pixel_of(at[k], x0, tile_y0, tile_width);
                let c = self
                    .finish::<S>(
                        &coords[k],
                        lods(px, py),
                        clamp_color(p[k]),
                        clamp_color(s[k]),
                    )
                    .color;
                out[k] = [to_unorm8(c.x), to_unorm8(c.y), to_unorm8(c.z)];
            }
        });
    }

    /// Draws the part of a wire edge in `tile` (λ = 0: no quad to differentiate).
    pub fn line(&self, tile: &mut TileBuffer, line: &RasterLine) {
        use TextureFilter as F;
        use TextureWrap as W;
        let layout = &self.layout;
        match (self.filter, self.wrap) {
            (F::Nearest, W::Repeat) => draw_line(tile, line, layout, |p, v, _, _| {
                self.shade::<Nearest<Repeat>>(p, v, (0.0, 0.0))
            }),
            (F::Nearest, W::Clamp) => draw_line(tile, line, layout, |p, v, _, _| {
                self.shade::<Nearest<Clamp>>(p, v, (0.0, 0.0))
            }),
            (F::Linear | F::Mipmap, W::Repeat) => draw_line(tile, line, layout, |p, v, _, _| {
                self.shade::<Linear<Repeat>>(p, v, (0.0, 0.0))
            }),
            (F::Linear | F::Mipmap, W::Clamp) => draw_line(tile, line, layout, |p, v, _, _| {
                self.shade::<Linear<Clamp>>(p, v, (0.0, 0.0))
            }),
        }
    }

    /// Texture coordinates, sphere-map coordinates and normal of a fragment.
    #[inline]
    fn coords<W: Wrap>(&self, var: &Varyings) -> Coords {
        let mut c = Coords::default();
        if let Some(at) = self.layout.texcoord {
            let q = var[at + 2];
            if q != 0.0 {
                c.st = Vec2::new(var[at] / q, var[at + 1] / q);
            }
        }
        if self.per_pixel {
            let n_at = self.layout.normal.unwrap_or(0);
            let mut m = vec3_at(var, n_at).normalize_or_zero();
            if let (Some((bump, strength)), Some(at)) = (self.bump, self.layout.tangents) {
                let (tu, tv) = gradient::<W>(&bump.levels[0], c.st, strength);
                m = perturb(m, vec3_at(var, at), vec3_at(var, at + 3), tu, tv);
            }
            c.m = m;
            if self.env.is_some() {
                c.env = sphere_map(self.position(var).truncate(), m);
            }
        } else if let Some(at) = self.layout.env {
            c.env = Vec2::new(var[at], var[at + 1]);
        }
        c
    }

    /// The interpolated eye-space position, divided by its w.
    #[inline]
    fn position(&self, var: &Varyings) -> Vec4 {
        let at = self.layout.pos_eye.unwrap_or(0);
        dehomogenize(Vec4::new(var[at], var[at + 1], var[at + 2], var[at + 3]))
    }

    /// λ of the texture and of the env map across the fragment's quad.
    fn lods<W: Wrap>(&self, q: Quad) -> (f32, f32) {
        let (qx, qy) = (q.px & !1, q.py & !1);
        let at = |x: u32, y: u32| {
            let fx = x as f32 + 0.5 - q.tri.ref_x;
            let fy = y as f32 + 0.5 - q.tri.ref_y;
            // Only the texture coordinates, unless the env map's (per
            // pixel: from the normal and position) are needed too.
            if self.env.is_none() {
                if let Some(at) = self.layout.texcoord {
                    let mut c = Coords::default();
                    let st = interpolate_st(q.tri, q.planes, &self.layout, at, fx, fy);
                    c.st = st;
                    return c;
                }
            }
            let mut var = [0.0f32; MAX_VARYINGS];
            interpolate(q.tri, q.planes, &self.layout, fx, fy, &mut var);
            self.coords::<W>(&var)
        };
        let (c00, c10, c01) = (at(qx, qy), at(qx + 1, qy), at(qx, qy + 1));
        let lt = self.texture.map_or(0.0, |t| {
            lambda(&t.levels[0], c10.st - c00.st, c01.st - c00.st)
        });
        let le = self.env.map_or(0.0, |(t, _)| {
            lambda(&t.levels[0], c10.env - c00.env, c01.env - c00.env)
        });
        (lt, le)
    }

    #[inline]
    fn shade<S: Sampler>(&self, prim: &PrimInfo, var: &Varyings, lods: (f32, f32)) -> [u8; 3] {
        let col = self.parts::<S>(prim, var, lods).color;
        [to_unorm8(col.x), to_unorm8(col.y), to_unorm8(col.z)]
    }

    /// What this program computes at the fragment of `tri` at pixel
    /// (px, py): the same code as the tile's fill, its intermediate values
    /// kept (for `probe`).
    pub fn explain(
        &self,
        prim: &PrimInfo,
        tri: &RasterTri,
        planes: &[Plane],
        px: u32,
        py: u32,
    ) -> FragParts {
        use TextureFilter as F;
        use TextureWrap as W;
        let mut var = [0.0f32; MAX_VARYINGS];
        let fx = px as f32 + 0.5 - tri.ref_x;
        let fy = py as f32 + 0.5 - tri.ref_y;
        interpolate(tri, planes, &self.layout, fx, fy, &mut var);
        let q = Quad {
            tri,
            planes,
            px,
            py,
        };
        match (self.filter, self.wrap) {
            (F::Nearest, W::Repeat) => self.explain_with::<Nearest<Repeat>>(prim, &var, q),
            (F::Nearest, W::Clamp) => self.explain_with::<Nearest<Clamp>>(prim, &var, q),
            (F::Linear, W::Repeat) => self.explain_with::<Linear<Repeat>>(prim, &var, q),
            (F::Linear, W::Clamp) => self.explain_with::<Linear<Clamp>>(prim, &var, q),
            (F::Mipmap, W::Repeat) => self.explain_with::<Mipmap<Repeat>>(prim, &var, q),
            (F::Mipmap, W::Clamp) => self.explain_with::<Mipmap<Clamp>>(prim, &var, q),
        }
    }

    fn explain_with<S: Sampler>(&self, prim: &PrimInfo, var: &Varyings, q: Quad) -> FragParts {
        let lods = if S::NEEDS_LOD {
            self.lods::<S::W>(q)
        } else {
            (0.0, 0.0)
        };
        self.parts::<S>(prim, var, lods)
    }

    #[inline]
    fn parts<S: Sampler>(&self, prim: &PrimInfo, var: &Varyings, lods: (f32, f32)) -> FragParts {
        let c = self.coords::<S::W>(var);
        let (primary, secondary) = if self.per_pixel {
            let (m, material) = if prim.back && self.two_sided {
                (-c.m, &self.material.back)
            } else {
                (c.m, &self.material.front)
            };
            let pos = self.position(var);
            let (p, s) = match &self.shadow {
                Some(sh) => sum::<true, _>(self.lighting, material, pos, m, sh.maps),
                None => shade_separate(self.lighting, material, pos, m),
            };
            (clamp_color(p), clamp_color(s))
        } else if let Some((sh, terms, at)) = self
            .shadow
            .as_ref()
            .and_then(|sh| Some((sh, sh.terms.as_ref()?, self.layout.shadow?)))
        {
            let bary = vec3_at(var, at);
            let weights = sh.linear_weights.map_or(bary, |w| vec3_at(var, w));
            let back = prim.back && self.two_sided;
            match sh.triangles.get(var[at + 3].round() as usize) {
                Some(&tri) => terms.colors(tri, bary, weights, back, self.flat, sh.maps),
                None => (Vec3::ZERO, Vec3::ZERO),
            }
        } else {
            let p = vec3_at(var, self.layout.color.unwrap_or(0));
            let s = self
                .layout
                .specular
                .map_or(Vec3::ZERO, |at| vec3_at(var, at));
            (p, s)
        };
        self.finish::<S>(&c, lods, primary, secondary)
    }

    /// The texture and env map applied to the clamped primary and
    /// secondary colors of a fragment with coordinates `c`.
    #[inline]
    fn finish<S: Sampler>(
        &self,
        c: &Coords,
        (lt, le): (f32, f32),
        primary: Vec3,
        secondary: Vec3,
    ) -> FragParts {
        let texel = self.texture.map(|t| S::sample(t, c.st, lt));
        let mut col = match texel {
            None => primary + secondary,
            Some(tc) => match self.mode {
                TextureMode::Modulate => tc * primary + secondary,
                TextureMode::Replace => tc,
            },
        };
        col = clamp_color(col);
        let env = self
            .env
            .map(|(env, k)| (c.env, S::sample(env, c.env, le), k));
        if let Some((_, e, k)) = env {
            col = col.lerp(e, k);
        }
        FragParts {
            st: c.st,
            lambda: lt,
            texel,
            mode: self.mode,
            primary,
            secondary,
            normal: c.m,
            env,
            color: col,
        }
    }
}
