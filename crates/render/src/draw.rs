//! The only file that knows the stage order of a frame:
//!
//! 1. state      — matrices, lights in eye space (`state`)
//! 2. vertex     — each mesh vertex transformed and lit once (`vertex`)
//! 3. assembly   — triangles in submission order, in parallel chunks: facing
//!    from the signed area in clip space, back-face culling, the varyings
//!    of the face's side, clipping (`clip`), perspective division, the
//!    viewport, triangle setup (`raster::setup`) or wire edges
//! 4. binning    — primitives listed per screen tile, in submission order
//! 5. tiles      — in parallel, each tile filled and shaded (`raster::tile`,
//!    `fragment`)
//! 6. assembly of the tiles into the picture (`framebuffer`)

use std::time::Instant;

use glam::Mat4;
use rayon::prelude::*;
use tiler_scene::{Camera, DrawMode, Scene, ShadeModel, Shape};

use crate::clip::{clip_line, clip_triangle, outcode, ClipVertex};
use crate::fragment::{FragmentShadow, FragmentState};
use crate::frame::StencilTile;
use crate::framebuffer::{assemble, to_unorm8, TileBuffer, TilePool};
use crate::probe::Captured;
use crate::raster::line::{draw_line, RasterLine};
use crate::raster::setup::snap_and_bound;
use crate::raster::tile::{fill_triangle, fill_triangle_batched};
use crate::raster::{setup_triangle, Bins, Plane, PrimInfo, RasterTri, WinVertex, TILE_SIZE};
use crate::shadow::{ambient_only, FrameShadows, SceneShadows, VertexTerms};
use crate::state::{FrameState, LightingState};
use crate::texture::{SceneTextures, ShapeTextures, TexDraw};
use crate::varyings::{Layout, MAX_VARYINGS};
use crate::vertex::{transform_vertices, EyeVertex, VertexLighting};
use crate::FrameStats;

/// Triangles per unit of parallel work in the assembly stage (a fixed
/// number, so that the work split does not depend on the thread count).
const CHUNK: usize = 4096;

/// One shape's draw: its state and its transformed vertices.
struct Draw<'a> {
    shape: &'a Shape,
    vertices: Vec<EyeVertex>,
    fragment: FragmentState<'a>,
    /// The textured fragment program, when the shape needs one (`texture`).
    texturing: Option<TexDraw<'a>>,
    cull_back: bool,
    two_sided: bool,
    /// `shadows projected`: the stencil value the main pass writes where
    /// this draw is the visible surface (a receiver's id, else 0).
    stencil_id: u32,
    /// A projected-shadow draw: the polygons of the receiver with this id,
    /// filled only where it is the visible surface (`frame`).
    shadow_of: Option<u32>,
}

fn layout_for(shade_model: ShadeModel) -> Layout {
    let mut layout = Layout::default();
    match shade_model {
        ShadeModel::Flat => {}
        ShadeModel::Gouraud => layout.color = Some(layout.reserve(3, false)),
        ShadeModel::Phong => {
            layout.normal = Some(layout.reserve(3, false));
            layout.pos_eye = Some(layout.reserve(4, false));
        }
    }
    layout
}

fn prepare_draw<'a>(
    scene: &'a Scene,
    frame: &'a FrameState,
    shape: &'a Shape,
    textures: &'a ShapeTextures,
    lighting_state: &'a LightingState,
    shadows: Option<&'a FrameShadows<'a>>,
) -> Draw<'a> {
    let settings = &scene.settings;
    let eye_from_object: Mat4 =
        (frame.eye_from_world.as_dmat4() * shape.world_from_object.as_dmat4()).as_mat4();
    let shade_model = settings.shade_model;
    let mut texturing = TexDraw::new(
        shape,
        textures,
        shade_model,
        lighting_state,
        settings.two_sided,
        eye_from_object,
        shadows,
    );
    // Shadow buffers under flat/Gouraud: per-light terms per vertex instead
    // of one color (`shadow::VertexTerms`).
    let shadow_terms = shadows.is_some() && texturing.is_none() && shade_model != ShadeModel::Phong;
    let lighting = VertexLighting {
        state: lighting_state,
        material: &shape.material,
        two_sided: settings.two_sided,
        separate_specular: texturing.as_ref().is_some_and(|t| t.separate_specular),
    };
    let per_vertex = match &texturing {
        Some(t) => t.lit_per_vertex(),
        None => shade_model != ShadeModel::Phong && !shadow_terms,
    };
    let vertices = transform_vertices(
        &shape.mesh,
        eye_from_object,
        frame.clip_from_eye,
        per_vertex.then_some(&lighting),
    );
    if let Some(t) = &mut texturing {
        t.light_vertices(&vertices);
    }
    let mut layout = texturing
        .as_ref()
        .map_or_else(|| layout_for(shade_model), |t| t.layout);
    if shadow_terms {
        layout.shadow = Some(layout.reserve(3, false));
        layout.reserve(1, true);
    }
    let shadow = shadows.map(|maps| FragmentShadow {
        maps,
        vertex_terms: shadow_terms.then(|| {
            VertexTerms::new(
                &vertices,
                lighting_state,
                &shape.material,
                settings.two_sided,
            )
        }),
        triangles: &shape.mesh.triangles,
    });
    Draw {
        shape,
        vertices,
        fragment: FragmentState {
            shade_model,
            layout,
            material: shape.material,
            lighting: lighting_state,
            two_sided: settings.two_sided,
            shadow,
        },
        texturing,
        cull_back: settings.cull_back_faces,
        two_sided: settings.two_sided,
        stencil_id: 0,
        shadow_of: None,
    }
}

/// The primitives one chunk of triangles produced.
#[derive(Default)]
struct Assembled {
    tris: Vec<RasterTri>,
    planes: Vec<Plane>,
    lines: Vec<RasterLine>,
}

fn clip_vertex(v: &EyeVertex, layout: &Layout, back: bool, two_sided: bool) -> ClipVertex {
    let mut var = [0.0; MAX_VARYINGS];
    if let Some(at) = layout.color {
        let c = if back && two_sided { v.back } else { v.front };
        var[at..at + 3].copy_from_slice(&c.to_array());
    }
    if let Some(at) = layout.normal {
        var[at..at + 3].copy_from_slice(&v.normal_eye.to_array());
    }
    if let Some(at) = layout.pos_eye {
        var[at..at + 4].copy_from_slice(&v.pos_eye.to_array());
    }
    ClipVertex {
        pos: v.pos_clip,
        var,
    }
}

/// Perspective division and the viewport: image x, y (y down), window z, 1/w.
fn window_position(pos_clip: glam::Vec4, width: u32, height: u32) -> (f32, f32, f32, f32) {
    let inv_w = 1.0 / pos_clip.w;
    let ndc = pos_clip.truncate() * inv_w;
    (
        (ndc.x + 1.0) * 0.5 * width as f32,
        (1.0 - ndc.y) * 0.5 * height as f32,
        (ndc.z + 1.0) * 0.5,
        inv_w,
    )
}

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

fn assemble_chunk(
    draw_index: u32,
    draw: &Draw,
    range: std::ops::Range<usize>,
    wire: bool,
    width: u32,
    height: u32,
) -> Assembled {
    let mut out = Assembled::default();
    let layout = draw.fragment.layout;
    let nvar = layout.count;
    let first = range.start;
    let wire = wire && draw.shadow_of.is_none();
    for (ti, tri) in draw.shape.mesh.triangles[range].iter().enumerate() {
        let v = tri.map(|i| &draw.vertices[i as usize]);
        let (p0, p1, p2) = (v[0].pos_clip, v[1].pos_clip, v[2].pos_clip);
        // Orientation of the projected triangle: det[x y w] (front = CCW).
        let det = glam::Vec3::new(p0.x, p0.y, p0.w)
            .dot(glam::Vec3::new(p1.x, p1.y, p1.w).cross(glam::Vec3::new(p2.x, p2.y, p2.w)));
        if det == 0.0 || !det.is_finite() {
            continue;
        }
        let back = det < 0.0;
        if back && draw.cull_back {
            continue;
        }
        let codes = [outcode(p0), outcode(p1), outcode(p2)];
        if codes[0] & codes[1] & codes[2] != 0 {
            continue;
        }
        let provoking = v[2];
        let flat = if back && draw.two_sided {
            provoking.back
        } else {
            provoking.front
        };
        let info = PrimInfo {
            draw: draw_index,
            triangle: (first + ti) as u32,
            back,
            flat: flat.to_array(),
        };
        let any = codes[0] | codes[1] | codes[2];
        if !wire && any == 0 {
            // Most triangles of a dense mesh cover no pixel center: find out
            // before computing any varying.
            let xy = v.map(|e| {
                let (x, y, _, _) = window_position(e.pos_clip, width, height);
                (x, y)
            });
            if snap_and_bound(xy, width, height).is_none() {
                continue;
            }
        }
        let mut cv = v.map(|e| clip_vertex(e, &layout, back, draw.two_sided));
        if let Some(t) = &draw.texturing {
            t.corners(&mut cv, v, *tri, &draw.shape.mesh, back);
        }
        if let Some(at) = layout.shadow {
            for (k, c) in cv.iter_mut().enumerate() {
                c.var[at..at + 3].fill(0.0);
                c.var[at + k] = 1.0;
                c.var[at + 3] = (first + ti) as f32;
            }
        }
        if wire {
            for k in 0..3 {
                let (a, b) = (cv[k], cv[(k + 1) % 3]);
                if let Some((a, b)) = clip_line(a, b, nvar) {
                    let (a, b) = (to_window(&a, width, height), to_window(&b, width, height));
                    out.lines.extend(RasterLine::new(a, b, width, height, info));
                }
            }
            continue;
        }
        if any == 0 {
            let win = cv.map(|c| to_window(&c, width, height));
            out.tris.extend(setup_triangle(
                [&win[0], &win[1], &win[2]],
                &layout,
                width,
                height,
                info,
                &mut out.planes,
            ));
            continue;
        }
        let poly = clip_triangle(cv, any, nvar);
        if poly.len < 3
            || poly.v[..poly.len]
                .iter()
                .any(|v| v.pos.w.is_nan() || v.pos.w <= 0.0)
        {
            continue;
        }
        let mut win = [to_window(&poly.v[0], width, height); crate::clip::MAX_POLY];
        for k in 1..poly.len {
            win[k] = to_window(&poly.v[k], width, height);
        }
        for k in 1..poly.len - 1 {
            if let Some(t) = setup_triangle(
                [&win[0], &win[k], &win[k + 1]],
                &layout,
                width,
                height,
                info,
                &mut out.planes,
            ) {
                out.tris.push(t);
            }
        }
    }
    out
}

/// What a renderer made once, for all of its frames.
pub struct Prepared<'a> {
    pub textures: &'a SceneTextures,
    pub shadows: &'a SceneShadows,
    pub tiles: &'a TilePool,
}

/// Renders one frame. Must run inside the renderer's thread pool.
pub fn draw_frame(
    scene: &Scene,
    prepared: &Prepared,
    camera: &Camera,
    (width, height): (u32, u32),
    probe: Option<(u32, u32)>,
) -> (Vec<u8>, FrameStats, Option<Captured>) {
    let Prepared {
        textures,
        shadows,
        tiles: tile_pool,
    } = *prepared;
    let mut stats = FrameStats::default();
    let clock = Instant::now();
    let frame = FrameState::new(scene, camera, width, height);
    let none = ShapeTextures::default();
    let ambient = ambient_only(&frame.lighting);
    let frame_shadows = shadows
        .buffers
        .as_ref()
        .map(|b| b.for_frame(camera.eye_from_world().inverse()));
    let tex = |i: usize| textures.shapes.get(i).unwrap_or(&none);
    let mut draws: Vec<Draw> = scene
        .shapes
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let mut d = prepare_draw(
                scene,
                &frame,
                s,
                tex(i),
                &frame.lighting,
                frame_shadows.as_ref(),
            );
            d.stencil_id = shadows.receiver_ids.get(i).copied().unwrap_or(0);
            d
        })
        .collect();
    // Projected shadows: each receiver's polygons, drawn with the receiver's
    // state under the lights' ambient terms only, after everything else.
    for p in &shadows.projected {
        let mut d = prepare_draw(scene, &frame, &p.shape, tex(p.receiver), &ambient, None);
        d.shadow_of = Some(p.id);
        draws.push(d);
    }
    let wire = scene.settings.draw_mode == DrawMode::Wire;
    stats.vertex_ms = ms_since(clock);

    // Assembly, in fixed chunks of triangles, results kept in submission order.
    let mut jobs = Vec::new();
    for (d, draw) in draws.iter().enumerate() {
        let n = draw.shape.mesh.triangles.len();
        let mut start = 0;
        while start < n {
            let end = (start + CHUNK).min(n);
            jobs.push((d, start..end));
            start = end;
        }
    }
    let parts: Vec<Assembled> = jobs
        .into_par_iter()
        .map(|(d, range)| assemble_chunk(d as u32, &draws[d], range, wire, width, height))
        .collect();

    stats.assembly_ms = ms_since(clock) - stats.vertex_ms;

    // Merge and bin.
    let mut tris = Vec::with_capacity(parts.iter().map(|p| p.tris.len()).sum());
    let mut planes = Vec::with_capacity(parts.iter().map(|p| p.planes.len()).sum());
    let mut lines = Vec::new();
    for mut p in parts {
        let base = planes.len() as u32;
        for t in &mut p.tris {
            t.planes += base;
        }
        tris.append(&mut p.tris);
        planes.append(&mut p.planes);
        lines.append(&mut p.lines);
    }
    let mut tri_bins = Bins::new(width, height);
    for (i, t) in tris.iter().enumerate() {
        tri_bins.insert(i as u32, t.bbox);
    }
    let mut line_bins = Bins::new(width, height);
    for (i, l) in lines.iter().enumerate() {
        line_bins.insert(i as u32, l.bbox);
    }

    stats.triangles_rasterized = tris.len();
    stats.lines_rasterized = lines.len();
    stats.binning_ms = ms_since(clock) - stats.vertex_ms - stats.assembly_ms;

    // Tiles.
    let bg = scene.settings.background;
    let clear = [to_unorm8(bg.x), to_unorm8(bg.y), to_unorm8(bg.z)];
    let tiles_x = tri_bins.tiles_x;
    let tiles: Vec<(TileBuffer, Option<Captured>)> = (0..tri_bins.bins.len())
        .into_par_iter()
        .map(|k| {
            let (tx, ty) = (k as u32 % tiles_x, k as u32 / tiles_x);
            let (x0, y0) = (tx * TILE_SIZE, ty * TILE_SIZE);
            let mut tile = tile_pool.take(
                x0,
                y0,
                TILE_SIZE.min(width - x0),
                TILE_SIZE.min(height - y0),
                clear,
            );
            let mut stencil = shadows.stencil().then(|| StencilTile::new(&tile));
            // The probed pixel, if in this tile: a primitive is the visible
            // one there when it lowered the depth (it passed GL_LESS).
            let probe_at = probe
                .filter(|&(px, py)| {
                    px >= x0 && py >= y0 && px < x0 + tile.width && py < y0 + tile.height
                })
                .map(|(px, py)| ((py - y0) * tile.width + (px - x0)) as usize);
            let mut captured: Option<Captured> = None;
            let mut watch = |tile: &mut TileBuffer,
                             info: &PrimInfo,
                             raster_tri: Option<u32>,
                             fill: &mut dyn FnMut(&mut TileBuffer)| {
                let before = probe_at.map(|i| tile.depth[i]);
                fill(tile);
                if let (Some(i), Some(b)) = (probe_at, before) {
                    if tile.depth[i] != b {
                        match &mut captured {
                            Some(c) if draws[info.draw as usize].shadow_of.is_some() => {
                                c.projected_shadow = true;
                                c.shown_by = Some((info.draw, raster_tri));
                            }
                            _ => {
                                captured = Some(Captured {
                                    draw: info.draw,
                                    triangle: info.triangle,
                                    back: info.back,
                                    projected_shadow: false,
                                    shown_by: Some((info.draw, raster_tri)),
                                    texture: None,
                                })
                            }
                        }
                    }
                }
            };
            for &i in &tri_bins.bins[k] {
                let t = &tris[i as usize];
                let d = &draws[t.info.draw as usize];
                match (&mut stencil, d.shadow_of) {
                    (None, _) => watch(&mut tile, &t.info, Some(i), &mut |tile| {
                        fill_one(tile, t, d, &planes)
                    }),
                    (Some(s), None) => {
                        s.record(&mut tile, t.bbox, d.stencil_id, |tile| {
                            watch(tile, &t.info, Some(i), &mut |tile| {
                                fill_one(tile, t, d, &planes)
                            })
                        });
                    }
                    (Some(_), Some(_)) => {} // after the lines
                }
            }
            for &i in &line_bins.bins[k] {
                let l = &lines[i as usize];
                let d = &draws[l.info.draw as usize];
                match &mut stencil {
                    None => watch(&mut tile, &l.info, None, &mut |tile| line_one(tile, l, d)),
                    Some(s) => s.record(&mut tile, l.bbox, d.stencil_id, |tile| {
                        watch(tile, &l.info, None, &mut |tile| line_one(tile, l, d))
                    }),
                }
            }
            if let Some(s) = &mut stencil {
                for &i in &tri_bins.bins[k] {
                    let t = &tris[i as usize];
                    let d = &draws[t.info.draw as usize];
                    if let Some(id) = d.shadow_of {
                        s.stenciled(&mut tile, t.bbox, id, |tile| {
                            watch(tile, &t.info, Some(i), &mut |tile| {
                                fill_one(tile, t, d, &planes)
                            })
                        });
                    }
                }
                s.finish(&mut tile);
            }
            (tile, captured)
        })
        .collect();
    let mut captured = tiles.iter().find_map(|(_, c)| *c);
    // A textured fragment: what its fragment program computed there.
    if let (Some(c), Some((px, py))) = (&mut captured, probe) {
        if let Some((d, Some(ti))) = c.shown_by {
            let t = &tris[ti as usize];
            if let Some(tx) = &draws[d as usize].texturing {
                c.texture = Some(tx.explain(&t.info, t, &planes, px, py));
            }
        }
    }
    let tiles: Vec<TileBuffer> = tiles.into_iter().map(|(t, _)| t).collect();
    let rgb = assemble(width, height, &tiles);
    tile_pool.give_back(tiles);
    stats.raster_ms = ms_since(clock) - stats.vertex_ms - stats.assembly_ms - stats.binning_ms;
    (rgb, stats, captured)
}

/// Fills one triangle of a draw into a tile (textured or not).
fn fill_one(tile: &mut TileBuffer, t: &RasterTri, d: &Draw, planes: &[Plane]) {
    if let Some(tx) = &d.texturing {
        tx.fill(tile, t, planes);
        return;
    }
    let fs = &d.fragment;
    if fs.batched() {
        fill_triangle_batched(tile, t, planes, &fs.layout, |prim, vars, n, _, out| {
            fs.shade_batch(prim, vars, n, out)
        });
        return;
    }
    fill_triangle(tile, t, planes, &fs.layout, |prim, var, _, _| {
        fs.shade_pixel(prim, var)
    });
}

/// Draws one wire edge of a draw into a tile (textured or not).
fn line_one(tile: &mut TileBuffer, l: &RasterLine, d: &Draw) {
    if let Some(tx) = &d.texturing {
        tx.line(tile, l);
        return;
    }
    let fs = &d.fragment;
    draw_line(tile, l, &fs.layout, |prim, var, _, _| {
        fs.shade_pixel(prim, var)
    });
}

fn ms_since(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1000.0
}
