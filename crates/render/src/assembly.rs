//! Stage 3, assembly: triangles in submission order, in chunks of
//! [`MIN_CHUNK`] to [`CHUNK`] triangles, sized from the frame's triangle
//! count (so the work split never depends on the thread count), a unit
//! of work (`tiles`, `waves`) → first, from the screen vertices alone, the
//! rejections (outside one clip plane, or a box that holds no pixel
//! center), then facing from det[x y w] of the clip-space corners (CCW =
//! front), culling, the face side's varyings, Sutherland–Hodgman clipping
//! (`clip`), division by w, the viewport (image space, y down), triangle
//! setup (`raster::setup`) or wire edges — and each chunk bins its own
//! primitives (`binning`), so no serial merge follows.
//!
//! The color pass (draw.rs) and the depth-only pass of shadow maps
//! (`shadow::buffer`) both assemble through [`assemble_job`]; a draw says what
//! it is through [`Primitives`].

use std::ops::Range;

use glam::{Vec3, Vec4};
use rayon::prelude::*;

use crate::binning::{Bins, Grid};
use crate::clip::{clip_line, clip_triangle, outcode, ClipVertex, MAX_POLY};
use crate::raster::line::RasterLine;
use crate::raster::setup::{
    bound_screen, setup_colors_at, setup_snapped_at, snap_i32, Snapped, BOUND_LANES,
};
use crate::raster::{setup_triangle, Plane, PrimInfo, RasterTri, TriRecord, WinVertex};
use crate::varyings::Layout;

/// Kept triangles ahead of the one being finished whose corners the
/// second pass of assembly asks the CPU to fetch (`Primitives::prefetch`:
/// the vertices assembly reads, far apart in memory for a dense mesh's
/// kept triangles). Interleaved, 1 thread, 7 and 9 repetitions (session
/// 23): tiny_2m −9 and −11 %, gouraud_1m −3.5 and −2.5 %, the 1080p OBJ
/// +1.3 and −4.7 %, for +0.8 to +2.1 % instructions.
const PREFETCH_KEPT: usize = 8;

/// Triangles per unit of parallel work, at most: a big frame's chunks.
pub const CHUNK: usize = 4096;

/// Triangles per unit of parallel work, at least.
pub const MIN_CHUNK: usize = 256;

/// A frame of `n` triangles is cut into about this many chunks (of
/// [`MIN_CHUNK`] to [`CHUNK`] triangles): a small scene's few draws would
/// otherwise be one or two chunks, one thread's work.
const CHUNKS_PER_FRAME: usize = 16;

/// The chunk size for a frame of `n` triangles: from the scene alone,
/// never from the thread count (the picture does not depend on it either:
/// tiles visit the chunks in order).
pub fn chunk_size(n: usize) -> usize {
    n.div_ceil(CHUNKS_PER_FRAME).clamp(MIN_CHUNK, CHUNK)
}

/// How a draw's triangles face.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Facing {
    /// Not computed: every triangle is drawn as a front face (depth maps).
    Ignored,
    /// Front and back faces drawn (`back` tells which).
    Both,
    /// Back faces culled.
    CullBack,
}

/// What assembly asks of one draw.
pub trait Primitives: Sync {
    /// The draw's triangles, in submission order.
    fn triangles(&self) -> &[[u32; 3]];
    /// A vertex's clip-space position.
    fn position(&self, vertex: u32) -> Vec4;
    /// The vertex's outcode and snapped window position ([`screen_vertices`]).
    fn screen(&self, vertex: u32) -> ScreenVertex;
    /// Every vertex's [`Primitives::screen`], in order.
    fn screens(&self) -> &[ScreenVertex];
    fn facing(&self) -> Facing;
    /// Drawn as wire edges (`drawMode wire`).
    fn wire(&self) -> bool;
    /// Whether its fills read the triangles' [`PrimInfo`]s: when not, a
    /// chunk does not write them (24 bytes a triangle to memory), and its
    /// triangles all show [`PrimInfo::NONE`].
    fn keep_info(&self) -> bool {
        true
    }
    fn layout(&self) -> &Layout;
    /// Mesh triangle `triangle` (vertices `tri`) seen from its `back` or
    /// front: what the fragment stage keeps of it; its corners with their
    /// varyings written into `cv` (in place: a returned array would be
    /// copied, its fresh narrow stores read back as wide loads).
    fn corners(
        &self,
        draw: u32,
        triangle: u32,
        tri: [u32; 3],
        back: bool,
        cv: &mut [ClipVertex; 3],
    ) -> PrimInfo;
    /// Whether the draw's varyings are its corners' lit colors and nothing
    /// else (the layout's first three: the Gouraud program, untextured).
    /// Then a filled triangle that needs no clipping is set up from
    /// [`Primitives::position`] and [`Primitives::colors`], read where
    /// they are, without [`Primitives::corners`]'s copies.
    fn colors_only(&self) -> bool {
        false
    }
    /// The lit colors of `tri`'s corners seen from its `back` or front,
    /// as [`Primitives::corners`] writes them, for a draw whose varyings
    /// are [`Primitives::colors_only`] (black for any other).
    fn colors(&self, _tri: [u32; 3], _back: bool) -> [[f32; 3]; 3] {
        [[0.0; 3]; 3]
    }
    /// Asks the CPU to fetch what the second pass of assembly will read of
    /// `tri`'s corners (a hint: no effect on any result).
    fn prefetch(&self, _tri: [u32; 3]) {}
}

/// The primitives one chunk of triangles produced, binned per tile. Its
/// buffers are kept from frame to frame (cleared, never shrunk).
#[derive(Default)]
pub struct Chunk {
    pub tris: Vec<TriRecord>,
    /// What the fragment stage knows of each of `tris`' primitives, in
    /// the same order (apart: the fill of a Gouraud triangle, most of a
    /// big frame's, never reads it); empty when the draw does not keep
    /// them ([`Primitives::keep_info`]).
    pub infos: Vec<PrimInfo>,
    /// The varyings' planes of `tris`: `nvar` a triangle, in order.
    pub planes: Vec<Plane>,
    /// Varyings a triangle (its draw's `Layout::count`).
    pub nvar: u32,
    /// The draw the chunk's primitives come from.
    pub draw: u32,
    pub lines: Vec<RasterLine>,
    pub tri_bins: Bins,
    pub line_bins: Bins,
    /// The triangles the first pass of assembly kept ([`Kept`]).
    kept: Vec<Kept>,
}

/// A triangle the screen vertices did not reject: its index in the chunk,
/// the union of its corners' outcodes, and (drawn filled, needing no
/// clipping) its snapped corners and box.
#[derive(Clone, Copy)]
struct Kept {
    triangle: u32,
    any: u8,
    snapped: Option<Snapped>,
}

impl Chunk {
    /// Triangle `i` as a fill sees it.
    #[inline(always)]
    pub fn tri(&self, i: u32) -> RasterTri<'_> {
        RasterTri {
            record: &self.tris[i as usize],
            info: self.infos.get(i as usize).unwrap_or(&PrimInfo::NONE),
            planes: i * self.nvar,
            draw: self.draw,
        }
    }

    fn clear(&mut self, grid: Grid) {
        self.tris.clear();
        self.infos.clear();
        self.planes.clear();
        self.lines.clear();
        self.tri_bins.reset(grid);
        self.line_bins.reset(grid);
    }
}

/// A vertex's clipping outcode and, inside the view volume, its window
/// position snapped to the sub-pixel grid: computed once per vertex, not
/// once per triangle corner. Three 32-bit words and no padding (the
/// first pass of assembly gathers them: `simd::bound_lanes`).
#[derive(Clone, Copy, Debug, Default)]
#[repr(C)]
pub struct ScreenVertex {
    pub x: i32,
    pub y: i32,
    /// The outcode ([`outcode`]), widened.
    pub code: u32,
}

const _: () = assert!(std::mem::size_of::<ScreenVertex>() == 12);

/// The screen vertex of clip position `pos` for a `width`×`height` target.
#[inline]
pub fn screen_vertex(pos: Vec4, (width, height): (u32, u32)) -> ScreenVertex {
    let code = u32::from(outcode(pos));
    if code != 0 {
        return ScreenVertex { x: 0, y: 0, code };
    }
    // Inside the view volume |x/w|, |y/w| ≤ 1: the window position is in
    // the picture, and its fixed-point value fits in 32 bits.
    let (x, y, _, _) = window_position(pos, width, height);
    ScreenVertex {
        x: snap_i32(x),
        y: snap_i32(y),
        code,
    }
}

/// Vertices per unit of parallel work in [`screen_vertices`].
const SCREEN_RUN: usize = 8192;

/// Every vertex's screen vertex into `out` (its memory reused), in
/// parallel for big meshes.
pub fn screen_vertices(
    n: usize,
    position: impl Fn(usize) -> Vec4 + Sync,
    size: (u32, u32),
    out: &mut Vec<ScreenVertex>,
) {
    // Every entry is written below: last frame's are not cleared first
    // (`resize` keeps them, and only fills what it adds).
    out.resize(n, ScreenVertex::default());
    let run = |start: usize, part: &mut [ScreenVertex]| {
        for (k, s) in part.iter_mut().enumerate() {
            *s = screen_vertex(position(start + k), size);
        }
    };
    if n > SCREEN_RUN {
        out.par_chunks_mut(SCREEN_RUN)
            .enumerate()
            .with_max_len(1)
            .for_each(|(c, part)| run(c * SCREEN_RUN, part));
    } else {
        run(0, out);
    }
}

/// Perspective division and the viewport: image x, y (y down), window z, 1/w.
#[inline(always)]
pub fn window_position(pos_clip: Vec4, width: u32, height: u32) -> (f32, f32, f32, f32) {
    let inv_w = 1.0 / pos_clip.w;
    let ndc = pos_clip.truncate() * inv_w;
    (
        (ndc.x + 1.0) * 0.5 * width as f32,
        (1.0 - ndc.y) * 0.5 * height as f32,
        (ndc.z + 1.0) * 0.5,
        inv_w,
    )
}

#[inline(always)]
fn to_window(v: &ClipVertex, width: u32, height: u32) -> WinVertex {
    let (x, y, z, inv_w) = window_position(v.pos, width, height);
    WinVertex {
        x,
        y,
        z,
        inv_w,
        var: v.var,
    }
}

/// The chunks of every draw, in submission order: (draw, triangle range).
pub fn jobs<P: Primitives>(draws: &[P]) -> Vec<(usize, Range<usize>)> {
    let total = draws.iter().map(|d| d.triangles().len()).sum();
    let chunk = chunk_size(total);
    let mut jobs = Vec::new();
    for (d, draw) in draws.iter().enumerate() {
        let n = draw.triangles().len();
        let mut start = 0;
        while start < n {
            let end = (start + chunk).min(n);
            jobs.push((d, start..end));
            start = end;
        }
    }
    jobs
}

/// Assembles chunk `range` of draw `d` of `draws` (a job of [`jobs`])
/// into `chunk` (its buffers reused), binned, for a `width`×`height`
/// target.
pub fn assemble_job<P: Primitives>(
    draws: &[P],
    d: usize,
    range: Range<usize>,
    (width, height): (u32, u32),
    chunk: &mut Chunk,
) {
    chunk.clear(Grid::new(width, height));
    assemble_chunk_isa(d as u32, &draws[d], range, (width, height), chunk);
    debug_assert_eq!(chunk.planes.len(), chunk.tris.len() * chunk.nvar as usize);
    debug_assert!(chunk.infos.is_empty() || chunk.infos.len() == chunk.tris.len());
    for (i, t) in chunk.tris.iter().enumerate() {
        chunk.tri_bins.insert(i as u32, t.bbox());
    }
    for (i, l) in chunk.lines.iter().enumerate() {
        chunk.line_bins.insert(i as u32, l.bbox);
    }
    chunk.tri_bins.finish();
    chunk.line_bins.finish();
}

crate::simd::dispatch_generic! {
    /// [`assemble_chunk`] compiled for the `simd` variant in use (with
    /// what it inlines: the facing, the bounds, the setup).
    fn assemble_chunk_isa<P: Primitives>(
        draw_index: u32,
        draw: &P,
        range: Range<usize>,
        size: (u32, u32),
        out: &mut Chunk,
    ) = assemble_chunk;
}

#[inline(always)]
fn assemble_chunk<P: Primitives>(
    draw_index: u32,
    draw: &P,
    range: Range<usize>,
    (width, height): (u32, u32),
    out: &mut Chunk,
) {
    let layout = *draw.layout();
    let nvar = layout.count;
    out.nvar = nvar as u32;
    out.draw = draw_index;
    let first = range.start;
    let wire = draw.wire();
    let keep_info = draw.keep_info();
    let facing = draw.facing();
    // No info to keep and colors alone: such a triangle needing no
    // clipping skips `corners` (the same planes, from the same values).
    let colors_only = !wire && !keep_info && draw.colors_only() && layout.count == 3;
    let triangles = &draw.triangles()[range];
    // Two passes. The first rejects from the screen vertices alone (any
    // order of the rejections gives the same triangles): most triangles
    // of a dense mesh cover no pixel center, found out before the facing
    // and any varying, eight at a time in lanes where the variant has
    // AVX2. The second finishes the others, in order.
    let mut kept = std::mem::take(&mut out.kept);
    kept.clear();
    // Filled triangles [`BOUND_LANES`] at a time: rejected or kept in
    // lanes (`simd::bound_lanes`), the boxes they leave undecided and the
    // chunk's last few one by one (all of them one by one in the baseline
    // variant). Interleaved, 1 thread, against one by one (session 23):
    // the 1080p OBJ 105.0 → 100.3 ms, gouraud_1m 59.0 → 56.1, tiny_2m
    // 64.9 → 63.4 (callgrind, draw_frame: −7.1 %, −14.5 %, −14.3 %
    // instructions).
    let lanes = match wire || !crate::simd::bound_lanes_fast() {
        true => 0,
        false => triangles.len() / BOUND_LANES,
    };
    for (b, block) in triangles[..lanes * BOUND_LANES]
        .chunks_exact(BOUND_LANES)
        .enumerate()
    {
        let block: &[[u32; 3]; BOUND_LANES] = block.try_into().expect("a block of lanes");
        let bounds = crate::simd::bound_lanes(block, draw.screens(), width, height);
        let mut lanes = bounds.keep | bounds.ask;
        while lanes != 0 {
            let k = lanes.trailing_zeros() as usize;
            lanes &= lanes - 1;
            let snapped = if bounds.covered & (1 << k) != 0 {
                Some(bounds.snapped(k))
            } else if bounds.ask & (1 << k) != 0 {
                let sv = block[k].map(|i| draw.screen(i));
                match bound_screen(sv.map(|s| s.x), sv.map(|s| s.y), width, height) {
                    None => continue,
                    s => s,
                }
            } else {
                None
            };
            kept.push(Kept {
                triangle: (b * BOUND_LANES + k) as u32,
                any: bounds.any[k] as u8,
                snapped,
            });
        }
    }
    for (ti, tri) in triangles.iter().enumerate().skip(lanes * BOUND_LANES) {
        let sv = tri.map(|i| draw.screen(i));
        let codes = sv.map(|s| s.code);
        if codes[0] & codes[1] & codes[2] != 0 {
            continue;
        }
        let any = (codes[0] | codes[1] | codes[2]) as u8;
        let mut snapped = None;
        if !wire && any == 0 {
            snapped = bound_screen(sv.map(|s| s.x), sv.map(|s| s.y), width, height);
            if snapped.is_none() {
                continue;
            }
        }
        kept.push(Kept {
            triangle: ti as u32,
            any,
            snapped,
        });
    }
    let mut cv = [ClipVertex::default(); 3];
    for (
        n,
        &Kept {
            triangle: ti,
            any,
            snapped,
        },
    ) in kept.iter().enumerate()
    {
        if let Some(ahead) = kept.get(n + PREFETCH_KEPT) {
            draw.prefetch(triangles[ahead.triangle as usize]);
        }
        let ti = ti as usize;
        let tri = &triangles[ti];
        let p = tri.map(|i| draw.position(i));
        let back = match facing {
            Facing::Ignored => false,
            Facing::Both | Facing::CullBack => {
                // Orientation of the projected triangle: det[x y w] (front = CCW).
                let det = Vec3::new(p[0].x, p[0].y, p[0].w).dot(
                    Vec3::new(p[1].x, p[1].y, p[1].w).cross(Vec3::new(p[2].x, p[2].y, p[2].w)),
                );
                if det == 0.0 || !det.is_finite() {
                    continue;
                }
                if det < 0.0 && facing == Facing::CullBack {
                    continue;
                }
                det < 0.0
            }
        };
        if let (true, Some(snapped)) = (colors_only, snapped) {
            let mut win = [[0.0; 4]; 3];
            for (w, &p) in win.iter_mut().zip(&p) {
                let (x, y, z, inv_w) = window_position(p, width, height);
                *w = [x, y, z, inv_w];
            }
            let colors = draw.colors(*tri, back);
            out.tris.push(TriRecord::default());
            let var = [&colors[0], &colors[1], &colors[2]];
            let kept = match out.tris.last_mut() {
                Some(t) => setup_colors_at(win, var, snapped, &layout, &mut out.planes, t),
                None => false,
            };
            if !kept {
                out.tris.pop();
            }
            continue;
        }
        let info = draw.corners(draw_index, (first + ti) as u32, *tri, back, &mut cv);
        if wire {
            for k in 0..3 {
                if let Some((a, b)) = clip_line(cv[k], cv[(k + 1) % 3], nvar, layout.screen_linear)
                {
                    let (a, b) = (to_window(&a, width, height), to_window(&b, width, height));
                    out.lines.extend(RasterLine::new(a, b, width, height, info));
                }
            }
            continue;
        }
        if let Some(snapped) = snapped {
            // The window positions alone: the varyings are read from `cv`.
            let win = cv.each_ref().map(|c| {
                let (x, y, z, inv_w) = window_position(c.pos, width, height);
                [x, y, z, inv_w]
            });
            // Set up where its record stays (`setup_snapped_at`).
            // No closure here: one would be compiled apart, for the
            // baseline, and called (closures do not inherit the
            // variant's target features).
            out.tris.push(TriRecord::default());
            let var = [&cv[0].var, &cv[1].var, &cv[2].var];
            let kept = match out.tris.last_mut() {
                Some(t) => setup_snapped_at(win, var, snapped, &layout, &mut out.planes, t),
                None => false,
            };
            if !kept {
                out.tris.pop();
            } else if keep_info {
                out.infos.push(info);
            }
            continue;
        }
        let poly = clip_triangle(cv, any, nvar, layout.screen_linear);
        if poly.len < 3
            || poly.v[..poly.len]
                .iter()
                .any(|v| v.pos.w.is_nan() || v.pos.w <= 0.0)
        {
            continue;
        }
        let mut win = [to_window(&poly.v[0], width, height); MAX_POLY];
        for k in 1..poly.len {
            win[k] = to_window(&poly.v[k], width, height);
        }
        for k in 1..poly.len - 1 {
            if let Some(t) = setup_triangle(
                [&win[0], &win[k], &win[k + 1]],
                &layout,
                width,
                height,
                &mut out.planes,
            ) {
                out.tris.push(t);
                if keep_info {
                    out.infos.push(info);
                }
            }
        }
    }
    out.kept = kept;
}
