//! The only file that knows the stage order of a frame:
//!
//! 1. state      — matrices, lights in eye space (`state`)
//! 2. vertex     — each mesh vertex transformed and lit once (`vertex`),
//!    each shape's fragment program chosen once (`prepare_draw`)
//! 3. assembly   — triangles in submission order, in parallel chunks
//!    (`assembly`): facing, culling, clipping, the viewport, setup
//! 4. binning    — each chunk lists its primitives per tile (`binning`)
//! 5. tiles      — in parallel, each tile filled and shaded (`tiles`,
//!    `raster::tile`, `fragment`, `texture::program`, `frame`)
//! 6. picture    — the tiles put together (`framebuffer`)
//!
//! The depth-only pass of shadow maps (`shadow::buffer`) runs stages 3–6
//! through the same functions with a depth-only draw.

use std::sync::Arc;

use glam::{Mat4, Vec4};
use rayon::prelude::*;
use tiler_scene::{Camera, DrawMode, Scene, ShadeModel, Shape};

use crate::assembly::{Chunk, Facing, Primitives, ScreenVertex};
use crate::clip::ClipVertex;
use crate::csg::{mirrors, resolve::tri_id, CsgTile, Leaf, SceneCsg};
use crate::fragment::{FragmentShadow, FragmentState, Program};
use crate::frame::StencilTile;
use crate::framebuffer::{to_unorm8, TileBuffer, TilePool};
use crate::probe::Captured;
use crate::raster::line::{draw_line, RasterLine};
use crate::raster::{Plane, PrimInfo, RasterTri};
use crate::shadow::{
    ambient_only, CameraCache, CameraShadows, FrameShadows, ProjectedShadow, SceneShadows,
    VertexTerms,
};
use crate::state::{FrameState, LightingState};
use crate::texture::{SceneTextures, ShapeTextures, TexDraw};
use crate::tiles::{draw_waves_into, for_each_tri, lines_of, tris_of, WaveChunks};
use crate::varyings::{Layout, MAX_VARYINGS};
use crate::vertex::{transform_vertices_into, EyeVertex, HotVertex, RunOwners, VertexLighting};

/// One shape's draw: its state and its transformed vertices.
struct Draw<'a> {
    shape: &'a Shape,
    /// The whole vertices, when something after the vertex stage reads
    /// more of them than `hot` holds (else empty).
    vertices: Vec<EyeVertex>,
    /// What assembly reads of each vertex.
    hot: Vec<HotVertex>,
    /// Each vertex's outcode and snapped window position.
    screen: Vec<ScreenVertex>,
    fragment: FragmentState<'a>,
    /// The untextured fragment program, chosen once.
    program: Program,
    /// The textured fragment program, when the shape needs one (`texture`).
    texturing: Option<TexDraw<'a>>,
    /// Its triangles' `PrimInfo`s are kept (`Primitives::keep_info`).
    keep_info: bool,
    cull_back: bool,
    two_sided: bool,
    wire: bool,
    /// `shadows projected`: the stencil value the main pass writes where
    /// this draw is the visible surface (a receiver's id, else 0).
    stencil_id: u32,
    /// A projected-shadow draw: the polygons of the receiver with this id,
    /// filled only where it is the visible surface (`frame`).
    shadow_of: Option<u32>,
    /// A leaf of a boolean: filled where it is the boolean's surface (`csg`).
    csg: Option<Leaf>,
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

/// Buffers a frame fills and the next frame reuses: no allocation (and no
/// page fault) per frame once the first frame has grown them.
#[derive(Default)]
pub struct FrameMemory {
    chunks: WaveChunks,
    vertices: Vec<Vec<EyeVertex>>,
    hots: Vec<Vec<HotVertex>>,
    screens: Vec<Vec<ScreenVertex>>,
}

/// What every draw of a frame is prepared from, besides its shape.
struct DrawInput<'a> {
    scene: &'a Scene,
    frame: &'a FrameState,
    size: (u32, u32),
    textures: &'a ShapeTextures,
    lighting: &'a LightingState,
    shadows: Option<&'a FrameShadows<'a>>,
    /// The frame is a probe's (whose observer reads every `PrimInfo`).
    probing: bool,
}

/// A draw's vertex buffers, kept from frame to frame.
type VertexBuffers = (Vec<EyeVertex>, Vec<HotVertex>, Vec<ScreenVertex>);

fn prepare_draw<'a>(
    spec: DrawSpec<'a>,
    (mut vertices, mut hot, mut screen): VertexBuffers,
    owners: RunOwners,
) -> Draw<'a> {
    let DrawSpec {
        input:
            DrawInput {
                scene,
                frame,
                size,
                textures,
                lighting: lighting_state,
                shadows,
                probing,
            },
        shape,
        stencil_id,
        csg,
        shadow_of,
    } = spec;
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
    // The whole vertices are kept for what reads more than assembly's
    // part: textures, Phong's varyings, the shadow buffers' per-vertex terms.
    let full = texturing.is_some() || shade_model == ShadeModel::Phong || shadow_terms;
    transform_vertices_into(
        &shape.mesh,
        (eye_from_object, frame.clip_from_eye),
        per_vertex.then_some(&lighting),
        (&mut vertices, full),
        &mut hot,
        (&mut screen, size),
        owners,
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
    let fragment = FragmentState {
        shade_model,
        layout,
        material: shape.material,
        lighting: lighting_state,
        two_sided: settings.two_sided,
        shadow,
    };
    let program = fragment.program();
    Draw {
        shape,
        vertices,
        hot,
        screen,
        // Only the Gouraud program's fill reads nothing of a triangle's
        // `PrimInfo` (flat reads its color, the others its facing, a
        // boolean's leaves their facing, a probe all of it).
        keep_info: program != Program::Gouraud || texturing.is_some() || csg.is_some() || probing,
        program,
        fragment,
        texturing,
        cull_back: settings.cull_back_faces,
        two_sided: settings.two_sided,
        wire: settings.draw_mode == DrawMode::Wire,
        stencil_id,
        shadow_of,
        csg,
    }
}

impl Primitives for Draw<'_> {
    fn triangles(&self) -> &[[u32; 3]] {
        &self.shape.mesh.triangles
    }

    #[inline(always)]
    fn position(&self, vertex: u32) -> Vec4 {
        Vec4::from_array(self.hot[vertex as usize].pos_clip)
    }

    #[inline(always)]
    fn screen(&self, vertex: u32) -> ScreenVertex {
        self.screen[vertex as usize]
    }

    fn screens(&self) -> &[ScreenVertex] {
        &self.screen
    }

    #[inline(always)]
    fn prefetch(&self, tri: [u32; 3]) {
        for v in tri {
            if let Some(h) = self.hot.get(v as usize) {
                crate::simd::prefetch(h);
            }
        }
    }

    fn facing(&self) -> Facing {
        // A boolean needs the back faces of its leaves.
        if self.cull_back && self.csg.is_none() {
            Facing::CullBack
        } else {
            Facing::Both
        }
    }

    fn wire(&self) -> bool {
        self.wire && self.shadow_of.is_none()
    }

    fn keep_info(&self) -> bool {
        self.keep_info
    }

    fn layout(&self) -> &Layout {
        &self.fragment.layout
    }

    fn colors_only(&self) -> bool {
        let layout = &self.fragment.layout;
        layout.color == Some(0) && layout.count == 3 && self.texturing.is_none()
    }

    #[inline(always)]
    fn colors(&self, tri: [u32; 3], back: bool) -> [[f32; 3]; 3] {
        // Not `map`: its closure stayed a call in the SIMD variants.
        let hot = &self.hot;
        let h = [
            &hot[tri[0] as usize],
            &hot[tri[1] as usize],
            &hot[tri[2] as usize],
        ];
        // The face side's colors, as `corners` picks them.
        if back && self.two_sided {
            [h[0].back, h[1].back, h[2].back]
        } else {
            [h[0].front, h[1].front, h[2].front]
        }
    }

    #[inline(always)]
    fn corners(
        &self,
        draw: u32,
        triangle: u32,
        tri: [u32; 3],
        back: bool,
        cv: &mut [ClipVertex; 3],
    ) -> PrimInfo {
        let h = tri.map(|i| &self.hot[i as usize]);
        // The face side's colors: back ones only for a back face lit on both sides.
        let side_back = back && self.two_sided;
        let provoking = h[2];
        let flat = if side_back {
            provoking.back
        } else {
            provoking.front
        };
        let info = PrimInfo {
            draw,
            triangle,
            back,
            flat,
        };
        let layout = &self.fragment.layout;
        // Written in place, corner by corner, not with `map` (whose
        // closure stayed a call in the SIMD variants of assembly).
        #[inline(always)]
        fn corner(h: &HotVertex, layout: &Layout, side_back: bool, c: &mut ClipVertex) {
            c.pos = Vec4::from_array(h.pos_clip);
            let var = &mut c.var;
            *var = [0.0; MAX_VARYINGS];
            if let Some(at) = layout.color {
                let col = if side_back { h.back } else { h.front };
                var[at..at + 3].copy_from_slice(&col);
            }
        }
        for (c, h) in cv.iter_mut().zip(h) {
            corner(h, layout, side_back, c);
        }
        // What only the whole vertices hold (kept for these draws).
        if layout.normal.is_some() || layout.pos_eye.is_some() || self.texturing.is_some() {
            let v = tri.map(|i| &self.vertices[i as usize]);
            for (c, e) in cv.iter_mut().zip(v) {
                if let Some(at) = layout.normal {
                    c.var[at..at + 3].copy_from_slice(&e.normal_eye.to_array());
                }
                if let Some(at) = layout.pos_eye {
                    c.var[at..at + 4].copy_from_slice(&e.pos_eye.to_array());
                }
            }
            if let Some(t) = &self.texturing {
                t.corners(cv, v, tri, &self.shape.mesh, back);
            }
        }
        if let Some(at) = layout.shadow {
            for (k, c) in cv.iter_mut().enumerate() {
                c.var[at..at + 3].fill(0.0);
                c.var[at + k] = 1.0;
                c.var[at + 3] = triangle as f32;
            }
        }
        info
    }
}

/// What a renderer made once, for all of its frames.
pub struct Prepared<'a> {
    pub textures: &'a SceneTextures,
    pub shadows: &'a SceneShadows,
    /// The maps or polygons of the lights that move with the camera, kept
    /// for the last camera.
    pub camera: &'a CameraCache,
    pub csg: &'a SceneCsg,
    pub tiles: &'a TilePool,
    /// The frame's buffers, kept from frame to frame.
    pub memory: &'a std::sync::Mutex<FrameMemory>,
    /// Assembly chunks per wave (`tiles::draw_waves`; None: the frame's
    /// own, `tiles::wave_for`).
    pub wave: Option<usize>,
}

impl Prepared<'_> {
    /// The shadows of the lights that move with the camera for a frame
    /// through `camera` (the kept ones while they stay where they are),
    /// for [`Frame::new`]. Must run inside the renderer's thread pool.
    pub fn camera_shadows(&self, scene: &Scene, camera: &Camera) -> Option<Arc<CameraShadows>> {
        self.camera.get(scene, self.shadows, self.csg, camera)
    }
}

/// What a frame derives from its camera before its first draw, once: the
/// state every draw shares, the shadow maps carried into the frame's eye
/// space and the projected-shadow polygons. A render draws with it and the
/// probe explains its pixel with the same one.
pub struct Frame<'a> {
    pub state: FrameState,
    /// `shadows buffer`: every light's maps as this frame sees them.
    pub shadows: Option<FrameShadows<'a>>,
    /// `shadows projected`: the polygons drawn after everything else.
    pub projected: &'a [ProjectedShadow],
}

impl<'a> Frame<'a> {
    /// The frame through `camera`; `camera_shadows` are what
    /// [`Prepared::camera_shadows`] gave for it.
    pub fn new(
        scene: &Scene,
        prepared: &Prepared<'a>,
        camera: &Camera,
        camera_shadows: Option<&'a CameraShadows>,
    ) -> Frame<'a> {
        let shadows = prepared.shadows;
        Frame {
            state: FrameState::new(scene, camera),
            shadows: (shadows.buffers.as_ref())
                .map(|b| b.for_frame(camera_shadows, camera.eye_from_world().inverse())),
            projected: camera_shadows.map_or(&shadows.projected, |c| &c.projected),
        }
    }
}

/// One draw of a frame before its vertex stage.
struct DrawSpec<'a> {
    input: DrawInput<'a>,
    shape: &'a Shape,
    /// `Draw::stencil_id`.
    stencil_id: u32,
    /// `Draw::csg`.
    csg: Option<Leaf>,
    /// `Draw::shadow_of`.
    shadow_of: Option<u32>,
}

/// Renders `frame` into `rgb` (`width × height` RGB bytes, top row first,
/// every byte written); with `probe`, also records which fragment finally
/// colored that pixel. Must run inside the renderer's thread pool.
pub fn draw_frame(
    scene: &Scene,
    prepared: &Prepared,
    frame: &Frame,
    (width, height): (u32, u32),
    probe: Option<(u32, u32)>,
    rgb: &mut [u8],
) -> Option<Captured> {
    let Prepared {
        textures,
        shadows,
        csg,
        ..
    } = *prepared;
    let Frame {
        state: ref frame_state,
        shadows: ref frame_shadows,
        projected,
    } = *frame;
    let none = ShapeTextures::default();
    let ambient = ambient_only(&frame_state.lighting);
    let tex = |i: usize| textures.shapes.get(i).unwrap_or(&none);
    let mut memory = prepared
        .memory
        .lock()
        .map(|mut m| std::mem::take(&mut *m))
        .unwrap_or_default();
    let size = (width, height);
    // The draws in submission order: the scene's shapes, then (projected
    // shadows) each receiver's polygons, drawn with the receiver's state
    // under the lights' ambient terms only, after everything else.
    let input = |textures, lighting, shadows| DrawInput {
        scene,
        frame: frame_state,
        size,
        textures,
        lighting,
        shadows,
        probing: probe.is_some(),
    };
    let mut specs = Vec::with_capacity(scene.shapes.len() + projected.len());
    for (i, s) in scene.shapes.iter().enumerate() {
        specs.push(DrawSpec {
            input: input(tex(i), &frame_state.lighting, frame_shadows.as_ref()),
            shape: csg.shape(i, s),
            stencil_id: shadows.receiver_ids.get(i).copied().unwrap_or(0),
            csg: csg.leaf(i),
            shadow_of: None,
        });
    }
    for p in projected {
        specs.push(DrawSpec {
            input: input(tex(p.receiver), &ambient, None),
            shape: &p.shape,
            stencil_id: 0,
            csg: None,
            shadow_of: Some(p.id),
        });
    }
    // Each draw gets the buffers it had last frame (kept in reverse).
    let buffers: Vec<VertexBuffers> = (0..specs.len())
        .map(|_| {
            let v = memory.vertices.pop().unwrap_or_default();
            let h = memory.hots.pop().unwrap_or_default();
            (v, h, memory.screens.pop().unwrap_or_default())
        })
        .collect();
    // A boolean's tile needs all of its leaves at once.
    let triangles: usize = specs.iter().map(|s| s.shape.mesh.triangles.len()).sum();
    let wave = match (csg.any(), prepared.wave) {
        (true, _) => usize::MAX,
        (false, Some(wave)) => wave,
        (false, None) => crate::tiles::wave_for(triangles),
    };
    // Each draw's vertex runs for the threads that will assemble the
    // triangles using them (`vertex::RunOwners`).
    let workers = rayon::current_num_threads();
    let wave_triangles = wave.saturating_mul(crate::assembly::chunk_size(triangles));
    let owners: Vec<RunOwners> = specs
        .iter()
        .scan(0, |first, s| {
            let n = s.shape.mesh.triangles.len();
            let owners = RunOwners {
                first_triangle: *first,
                triangles: n,
                wave_triangles,
                workers,
            };
            *first += n;
            Some(owners)
        })
        .collect();
    // The vertex stages of all draws at once (a big draw's own vertices
    // are split further, `vertex`): the same work as one by one.
    let draws: Vec<Draw> = specs
        .into_par_iter()
        .zip(buffers)
        .zip(owners)
        .with_max_len(1)
        .map(|((spec, buffers), owners)| prepare_draw(spec, buffers, owners))
        .collect();
    let bg = scene.settings.background;
    let pass = ColorPass {
        draws: &draws,
        stencil: !projected.is_empty(),
        clear: [to_unorm8(bg.x), to_unorm8(bg.y), to_unorm8(bg.z)],
        tile_pool: prepared.tiles,
        size: (width, height),
        wave,
        csg: csg.any().then(|| {
            let clip_from_world =
                frame_state.clip_from_eye.as_dmat4() * frame_state.eye_from_world.as_dmat4();
            (csg, mirrors(clip_from_world))
        }),
    };
    let mut chunks = std::mem::take(&mut memory.chunks);
    let captured = match probe {
        None => {
            pass.run(&mut chunks, |_| NoProbe, rgb);
            None
        }
        Some(pixel) => pass.probed(&mut chunks, pixel, rgb),
    };
    memory.chunks = chunks;
    // Kept in reverse, so that the next frame's `pop`s give each draw the
    // buffer it had (the same size: no regrowth, no page faults).
    for d in draws.into_iter().rev() {
        memory.vertices.push(d.vertices);
        memory.hots.push(d.hot);
        memory.screens.push(d.screen);
    }
    if let Ok(mut kept) = prepared.memory.lock() {
        *kept = memory;
    }
    captured
}

/// Stages 3 to 6 of the color pass.
struct ColorPass<'a> {
    draws: &'a [Draw<'a>],
    stencil: bool,
    clear: [u8; 3],
    tile_pool: &'a TilePool,
    size: (u32, u32),
    /// Assembly chunks per wave.
    wave: usize,
    /// The scene's booleans and whether the projection mirrors.
    csg: Option<(&'a SceneCsg, bool)>,
}

/// What a tile keeps from wave to wave besides its buffers.
struct TileState<O> {
    stencil: Option<StencilTile>,
    observer: O,
}

impl ColorPass<'_> {
    /// The picture, drawn in waves (`tiles::draw_waves_into`) into
    /// `chunks` and written into `rgb`, and what each tile's observer saw.
    fn run<O: Observer>(
        &self,
        chunks: &mut WaveChunks,
        observer: impl Fn(&TileBuffer) -> O + Sync,
        rgb: &mut [u8],
    ) -> Vec<Option<O>> {
        let open = |tile: &mut TileBuffer| TileState {
            stencil: self.stencil.then(|| StencilTile::new(tile)),
            observer: observer(tile),
        };
        let body = |k, tile: &mut TileBuffer, state: &mut TileState<O>, chunks: &[Chunk]| {
            self.tile(k, tile, state, chunks)
        };
        // Each tile is written into the picture as its last wave ends, and
        // its buffer goes back to the pool: the tiles that come back are
        // blank (closing their stencils below changes nothing that is
        // kept), with their states.
        let tiles = draw_waves_into(
            self.draws,
            self.size,
            chunks,
            self.tile_pool,
            self.clear,
            self.wave,
            open,
            body,
            Some(rgb),
        );
        let (mut buffers, states): (Vec<TileBuffer>, Vec<Option<TileState<O>>>) =
            tiles.into_iter().unzip();
        let observed = buffers
            .iter_mut()
            .zip(states)
            .map(|(tile, state)| {
                state.map(|s| {
                    if let Some(stencil) = s.stencil {
                        stencil.close(tile);
                    }
                    s.observer
                })
            })
            .collect();
        self.tile_pool.give_back(buffers);
        observed
    }

    /// The frame with the fragment that finally colored `(px, py)`, and
    /// for a textured one what its fragment program computed there.
    fn probed(
        &self,
        chunks: &mut WaveChunks,
        (px, py): (u32, u32),
        rgb: &mut [u8],
    ) -> Option<Captured> {
        let watches = self.run(
            chunks,
            |tile| Watch {
                at: (px >= tile.x0
                    && py >= tile.y0
                    && px < tile.x0 + tile.width
                    && py < tile.y0 + tile.height)
                    .then(|| ((py - tile.y0) * tile.width + (px - tile.x0)) as usize),
                pixel: (px, py),
                draws: self.draws,
                captured: None,
            },
            rgb,
        );
        watches.into_iter().flatten().find_map(|w| w.captured)
    }

    /// Tile `k` in one wave (`chunks`): its triangles, then its wire edges,
    /// in submission order; under projected shadows, the shadow polygons
    /// last through the stencil (they are the frame's last draws).
    fn tile<O: Observer>(
        &self,
        k: usize,
        tile: &mut TileBuffer,
        state: &mut TileState<O>,
        chunks: &[Chunk],
    ) {
        let TileState {
            stencil,
            observer: o,
        } = state;
        let mut csg = self.csg.map(|(csg, mirror)| {
            let leaves = tris_of(chunks, k).filter_map(|(at, t, _)| {
                let leaf = self.draws[t.draw as usize].csg?;
                Some((tri_id(at), t, leaf))
            });
            CsgTile::new(tile, leaves, &csg.booleans, mirror)
        });
        if csg.is_none() {
            // The common case, compiled per SIMD variant as one loop: the
            // variant is chosen once a tile, not once a triangle (a dense
            // mesh's triangles cover a few pixels each, and the choice and
            // the two calls cost about 60 instructions a fill).
            let s = stencil.as_mut();
            fill_tris_isa(self.draws, tile, s, o, chunks, k, TriPass::Main);
        } else {
            self.fill_tris_gated(tile, stencil, o, csg.as_mut(), chunks, k);
        }
        for l in lines_of(chunks, k) {
            let d = &self.draws[l.info.draw as usize];
            let fill = |tile: &mut TileBuffer| line_one(tile, l, d);
            match &mut *stencil {
                None => o.fill(tile, &l.info, None, fill),
                Some(s) => s.record(tile, d.stencil_id, |tile| o.fill(tile, &l.info, None, fill)),
            }
        }
        if let Some(s) = stencil {
            fill_tris_isa(self.draws, tile, Some(s), o, chunks, k, TriPass::Shadows);
        }
    }

    /// Tile `k`'s triangles in one wave, each through the booleans' depth
    /// gate (`csg`) or recorded in the projected shadows' `stencil`.
    fn fill_tris_gated<O: Observer>(
        &self,
        tile: &mut TileBuffer,
        stencil: &mut Option<StencilTile>,
        o: &mut O,
        mut csg: Option<&mut CsgTile>,
        chunks: &[Chunk],
        k: usize,
    ) {
        // `for_each`, not a `for` loop: the chunks' lists are walked by
        // internal iteration (nested loops), not by the flattening
        // iterator's `next` once a triangle.
        tris_of(chunks, k).for_each(|(at, t, planes)| {
            let t = &t;
            let d = &self.draws[t.draw as usize];
            let gate = csg.as_deref_mut().filter(|_| d.csg.is_some());
            let fill = |tile: &mut TileBuffer| match gate {
                None => fill_one(tile, t, d, planes, false),
                Some(g) => g.gated(tile, tri_id(at), |tile| fill_one(tile, t, d, planes, false)),
            };
            match (&mut *stencil, d.shadow_of) {
                (None, _) => o.fill(tile, t.info, Some((t, planes)), fill),
                (Some(s), None) => s.record(tile, d.stencil_id, |tile| {
                    o.fill(tile, t.info, Some((t, planes)), fill)
                }),
                (Some(_), Some(_)) => {} // after the lines
            }
        });
    }
}

/// Which of a tile's triangles [`fill_tris`] draws: the frame's main
/// pass (everything but the projected shadows' polygons, each recorded in
/// the stencil when there is one), or those polygons, through it.
#[derive(Clone, Copy, PartialEq, Eq)]
enum TriPass {
    Main,
    Shadows,
}

crate::simd::dispatch_generic! {
    /// Tile `k`'s triangles of `pass` in one wave, not gated by booleans,
    /// compiled for the `simd` variant in use (with the Gouraud fill,
    /// `fragment::fill_gouraud_body`, and the stencil's steps inlined).
    fn fill_tris_isa<O: Observer>(
        draws: &[Draw],
        tile: &mut TileBuffer,
        stencil: Option<&mut StencilTile>,
        o: &mut O,
        chunks: &[Chunk],
        k: usize,
        pass: TriPass,
    ) = fill_tris;
}

#[inline(always)]
fn fill_tris<O: Observer>(
    draws: &[Draw],
    tile: &mut TileBuffer,
    mut stencil: Option<&mut StencilTile>,
    o: &mut O,
    chunks: &[Chunk],
    k: usize,
    pass: TriPass,
) {
    // The closures inlined: one compiled apart would be compiled for the
    // baseline, not for the variant.
    for_each_tri(
        chunks,
        k,
        #[inline(always)]
        |t, planes| {
            let d = &draws[t.draw as usize];
            match (stencil.as_deref_mut(), pass, d.shadow_of) {
                (None, TriPass::Main, _) => observed_fill(o, tile, t, planes, d),
                (Some(s), TriPass::Main, None) => s.record(
                    tile,
                    d.stencil_id,
                    #[inline(always)]
                    |tile| observed_fill(o, tile, t, planes, d),
                ),
                (Some(s), TriPass::Shadows, Some(id)) => s.stenciled(
                    tile,
                    t.bbox(),
                    id,
                    #[inline(always)]
                    |tile| observed_fill(o, tile, t, planes, d),
                ),
                _ => {}
            }
        },
    );
}

/// One triangle of [`fill_tris`] through the tile's observer.
#[inline(always)]
fn observed_fill<O: Observer>(
    o: &mut O,
    tile: &mut TileBuffer,
    t: &RasterTri,
    planes: &[Plane],
    d: &Draw,
) {
    o.fill(
        tile,
        t.info,
        Some((t, planes)),
        #[inline(always)]
        |tile| fill_one(tile, t, d, planes, true),
    )
}

/// Watches every fill of a tile: the plain frame's observer does nothing
/// (and compiles to nothing); the probe's notes the fragment that lowered
/// the depth at its pixel.
trait Observer: Send {
    /// Runs `fill` (primitive `info`; `tri` the rasterized triangle and
    /// its chunk's planes, None for a wire edge) on `tile`.
    fn fill<F: FnOnce(&mut TileBuffer)>(
        &mut self,
        tile: &mut TileBuffer,
        info: &PrimInfo,
        tri: Option<(&RasterTri, &[Plane])>,
        fill: F,
    );
}

struct NoProbe;

impl Observer for NoProbe {
    #[inline(always)]
    fn fill<F: FnOnce(&mut TileBuffer)>(
        &mut self,
        tile: &mut TileBuffer,
        _: &PrimInfo,
        _: Option<(&RasterTri, &[Plane])>,
        fill: F,
    ) {
        fill(tile)
    }
}

/// The probed pixel, if in this tile: a primitive is the visible one there
/// when it lowered the depth (it passed `GL_LESS`).
struct Watch<'a> {
    at: Option<usize>,
    pixel: (u32, u32),
    draws: &'a [Draw<'a>],
    captured: Option<Captured>,
}

impl Observer for Watch<'_> {
    fn fill<F: FnOnce(&mut TileBuffer)>(
        &mut self,
        tile: &mut TileBuffer,
        info: &PrimInfo,
        tri: Option<(&RasterTri, &[Plane])>,
        fill: F,
    ) {
        let before = self.at.map(|i| tile.depth[i]);
        fill(tile);
        let (Some(i), Some(b)) = (self.at, before) else {
            return;
        };
        if tile.depth[i] == b {
            return;
        }
        // What a textured fragment program computed here, while the
        // triangle's wave is at hand.
        let d = &self.draws[info.draw as usize];
        let (px, py) = self.pixel;
        let texture = tri.and_then(|(t, planes)| {
            let tx = d.texturing.as_ref()?;
            Some(tx.explain(t.info, t, planes, px, py))
        });
        match &mut self.captured {
            Some(c) if d.shadow_of.is_some() => {
                c.projected_shadow = true;
                c.texture = texture;
            }
            _ => {
                self.captured = Some(Captured {
                    draw: info.draw,
                    triangle: info.triangle,
                    back: info.back,
                    projected_shadow: false,
                    texture,
                })
            }
        }
    }
}

/// Fills one triangle of a draw into a tile (textured or not); `inline`:
/// with the Gouraud fill inlined ([`FragmentState::fill_inline`]), for a
/// caller compiled per SIMD variant ([`fill_tris_isa`]).
#[inline(always)]
fn fill_one(tile: &mut TileBuffer, t: &RasterTri, d: &Draw, planes: &[Plane], inline: bool) {
    match &d.texturing {
        Some(tx) => tx.fill(tile, t, planes),
        None if inline => d.fragment.fill_inline(d.program, tile, t, planes),
        None => d.fragment.fill(d.program, tile, t, planes),
    }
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
