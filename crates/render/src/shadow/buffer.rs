//! Shadow buffers (the unit's §4.4.2), as scene-format.md defines them.
//!
//! Each light gets depth maps rendered from it with the same rasterizer as
//! the picture (`raster::setup`, `raster::tile`: the same coverage rules,
//! depth test `GL_LESS`, no culling, every shape casting):
//!
//! * a spotlight with cutoff ≤ 80°: one perspective map of field 2·cutoff
//!   along its direction;
//! * a point light (or a wider spotlight): six 90° maps along +x, −x, +y,
//!   −y, +z, −z; a point is tested in the map of the major axis of its
//!   direction from the light (the map where max(|x|, |y|)/w is least);
//! * a directional light: one orthographic map along its direction,
//!   covering the scene's bounding sphere (c, r of the automatic framing,
//!   with glref's 1.01 margin).
//!
//! Near and far enclose the sphere. The maps hold window depth; the test
//! compares linear depths along the map's view axis: a point is in shadow
//! when its distance exceeds the stored one by more than `shadowBias`.
//! Lookups are nearest; beside a map or beyond its far plane is lit. With
//! `shadowSoftness k` the test is done on the (2k+1)² texels around the
//! nearest one (percentage-closer filtering; neighbours beyond the map's
//! edge read the edge texel, `GL_CLAMP_TO_EDGE`, so that the seams of a
//! point light's six maps do not leak light) and the visibility is the lit
//! fraction. A neighbour d texels
//! away (Chebyshev distance) is tested with the bias grown by
//! [`PCF_SLOPE`]·d texel widths (the texel's size in world units at the
//! point's depth), so that a surface tilted up to ~63° from the light does
//! not shadow itself through the wider kernel.
//!
//! The maps of a light fixed in the world depend on the scene only, never on
//! the camera: [`ShadowBuffers`] is built once per [`crate::Renderer`]. A
//! light that moves with the camera (`cameraLight`) is mapped from its
//! world place for the frame's camera, the same way; its maps
//! ([`CameraShadows`]) are made again only when that place changes.
//! [`FrameShadows`] carries both into one frame's eye space.

use glam::{DMat4, DVec3, Mat4, Vec3, Vec4};
use tiler_scene::{Camera, Light, Projection, Scene, Shape};

use crate::assembly::{screen_vertices, Facing, Primitives, ScreenVertex};
use crate::clip::ClipVertex;
use crate::csg::depth::render_booleans_depth;
use crate::csg::SceneCsg;
use crate::framebuffer::TilePool;
use crate::raster::tile::fill_triangle;
use crate::raster::PrimInfo;
use crate::tiles::{draw_waves, tris_of, WaveChunks, WAVE};
use crate::varyings::{Layout, MAX_VARYINGS};

use super::{CameraShadows, LightPlace};

/// A spotlight wider than this gets six maps.
pub const MAX_SPOT_CUTOFF: f32 = 80.0;

/// Bias growth of a PCF sample per texel of offset, in texel widths.
pub const PCF_SLOPE: f32 = 2.0;

/// One depth map and the light camera it was rendered through.
#[derive(Clone, Debug)]
pub struct ShadowMap {
    /// Light clip coordinates from world coordinates (projection × view).
    pub clip_from_world: DMat4,
    pub ortho: bool,
    pub near: f64,
    pub far: f64,
    /// A texel's width in world units: orthographic, everywhere; perspective,
    /// at unit distance along the view axis.
    pub texel: f64,
    pub size: u32,
    /// Window depth in [0, 1] (1 where nothing was drawn), top row first.
    pub depth: Vec<f32>,
}

/// The maps of every light fixed in the world (None: a light that moves
/// with the camera, whose maps [`CameraShadows`] makes per camera).
#[derive(Clone, Debug)]
pub struct ShadowBuffers {
    pub lights: Vec<Option<Vec<ShadowMap>>>,
    pub bias: f32,
    pub softness: u32,
}

/// glref's up vector for a light camera looking along `d`.
fn any_up(d: DVec3) -> DVec3 {
    if d.y.abs() > 0.9 * d.length() {
        DVec3::X
    } else {
        DVec3::Y
    }
}

/// The light cameras of one light at its world `place`: (clip_from_world,
/// ortho, near, far, width of the view at unit distance (perspective) or in
/// all (ortho)).
pub fn light_cameras(
    scene: &Scene,
    light: &Light,
    place: LightPlace,
) -> Vec<(DMat4, bool, f64, f64, f64)> {
    let (c, r) = scene.bounding_sphere();
    let r = r * 1.01 + 1e-6;
    let p = place.position;
    // Hill's Camera::set (gluLookAt) and gluPerspective / glOrtho.
    let matrix = |eye: DVec3, dir: DVec3, projection: Projection| {
        let cam = Camera::looking_at(eye, eye + dir, any_up(dir), projection);
        cam.clip_from_eye() * cam.eye_from_world()
    };
    if p.w == 0.0 {
        let d = p.truncate().normalize_or_zero();
        let eye = c + d * (r + 1.0);
        let (near, far) = (0.5, 2.0 * r + 1.5);
        let ortho = Projection::Ortho {
            left: -r,
            right: r,
            bottom: -r,
            top: r,
            near,
            far,
        };
        return vec![(matrix(eye, -d, ortho), true, near, far, 2.0 * r)];
    }
    let eye = p.truncate() / p.w;
    let dc = (c - eye).length();
    let far = dc + r;
    let near = (dc - r).max(far / 500.0);
    let omni = !light.is_spot() || light.spot_cutoff > MAX_SPOT_CUTOFF;
    let dirs: Vec<(DVec3, f64)> = if omni {
        [
            DVec3::X,
            DVec3::NEG_X,
            DVec3::Y,
            DVec3::NEG_Y,
            DVec3::Z,
            DVec3::NEG_Z,
        ]
        .into_iter()
        .map(|d| (d, 90.0))
        .collect()
    } else {
        vec![(
            place.spot_direction.normalize_or_zero(),
            2.0 * light.spot_cutoff as f64,
        )]
    };
    dirs.into_iter()
        .map(|(d, fov)| {
            let persp = Projection::Perspective {
                view_angle: fov,
                aspect: 1.0,
                near,
                far,
            };
            let width = 2.0 * (fov.to_radians() / 2.0).tan();
            (matrix(eye, d, persp), false, near, far, width)
        })
        .collect()
}

/// One shape as a depth-only pass draws it: positions in the light's clip
/// space, no varyings; `facing` [`Facing::Ignored`] for a plain shape
/// (every face casts), [`Facing::Both`] for a leaf of a boolean (whose
/// resolve needs to know which faces enter the solid, `csg::depth`).
pub(crate) struct DepthDraw<'a> {
    positions: Vec<Vec4>,
    screen: Vec<ScreenVertex>,
    triangles: &'a [[u32; 3]],
    facing: Facing,
    /// No varyings.
    layout: Layout,
}

impl<'a> DepthDraw<'a> {
    /// `shape` seen through `clip_from_world` in a `size`×`size` map.
    pub(crate) fn new(
        shape: &'a Shape,
        clip_from_world: DMat4,
        size: u32,
        facing: Facing,
    ) -> DepthDraw<'a> {
        let m = (clip_from_world * shape.world_from_object.as_dmat4()).as_mat4();
        let positions: Vec<Vec4> = shape.mesh.positions.iter().map(|&p| m * p).collect();
        let mut screen = Vec::new();
        screen_vertices(positions.len(), |i| positions[i], (size, size), &mut screen);
        DepthDraw {
            positions,
            screen,
            triangles: &shape.mesh.triangles,
            facing,
            layout: Layout::default(),
        }
    }
}

impl Primitives for DepthDraw<'_> {
    fn triangles(&self) -> &[[u32; 3]] {
        self.triangles
    }

    #[inline]
    fn position(&self, vertex: u32) -> Vec4 {
        self.positions[vertex as usize]
    }

    #[inline]
    fn screen(&self, vertex: u32) -> ScreenVertex {
        self.screen[vertex as usize]
    }

    fn screens(&self) -> &[ScreenVertex] {
        &self.screen
    }

    fn facing(&self) -> Facing {
        self.facing
    }

    fn wire(&self) -> bool {
        false
    }

    fn layout(&self) -> &Layout {
        &self.layout
    }

    #[inline]
    fn corners(
        &self,
        draw: u32,
        triangle: u32,
        tri: [u32; 3],
        back: bool,
        cv: &mut [ClipVertex; 3],
    ) -> PrimInfo {
        for (c, &i) in cv.iter_mut().zip(&tri) {
            c.pos = self.positions[i as usize];
            c.var = [0.0; MAX_VARYINGS];
        }
        PrimInfo {
            draw,
            triangle,
            back,
            flat: [0.0; 3],
        }
    }
}

/// Renders the depth of every shape of the scene through `clip_from_world`
/// into a `size`×`size` map: the frame's stages 3–6 (draw.rs) with a
/// depth-only draw and fill; the leaves of booleans as their booleans'
/// exact solids (`csg::depth`).
pub fn render_depth(
    scene: &Scene,
    csg: &SceneCsg,
    clip_from_world: DMat4,
    size: u32,
    chunks: &mut WaveChunks,
    tiles: &TilePool,
) -> Vec<f32> {
    let draws: Vec<DepthDraw> = scene
        .shapes
        .iter()
        .enumerate()
        .filter(|(i, _)| csg.leaf(*i).is_none())
        .map(|(_, s)| DepthDraw::new(s, clip_from_world, size, Facing::Ignored))
        .collect();
    let layout = Layout::default();
    let filled = draw_waves(
        &draws,
        (size, size),
        chunks,
        tiles,
        [0; 3],
        WAVE,
        |_| (),
        |k, tile, _, chunks| {
            tris_of(chunks, k).for_each(|(_, t, planes)| {
                fill_triangle(tile, &t, planes, &layout, |_, _, _, _| [0; 3]);
            });
        },
    );
    let mut depth = vec![1.0f32; (size * size) as usize];
    for (t, _) in filled.iter().filter(|(t, _)| t.blank.is_none()) {
        for row in 0..t.height {
            let dst = ((t.y0 + row) * size + t.x0) as usize;
            let src = (row * t.width) as usize;
            depth[dst..dst + t.width as usize]
                .copy_from_slice(&t.depth[src..src + t.width as usize]);
        }
    }
    tiles.give_back(filled.into_iter().map(|(t, _)| t).collect());
    render_booleans_depth(scene, csg, clip_from_world, size, &mut depth, tiles);
    depth
}

/// How many maps a light gets (as [`light_cameras`] makes them): one for a
/// directional light or a spotlight of at most [`MAX_SPOT_CUTOFF`], six
/// otherwise.
pub fn light_map_count(light: &Light) -> usize {
    let omni = !light.is_spot() || light.spot_cutoff > MAX_SPOT_CUTOFF;
    if light.is_directional() || !omni {
        1
    } else {
        6
    }
}

/// Renders the maps of one light at its world `place`, `size`×`size`.
pub fn light_maps(
    scene: &Scene,
    csg: &SceneCsg,
    light: &Light,
    place: LightPlace,
    size: u32,
    chunks: &mut WaveChunks,
    tiles: &TilePool,
) -> Vec<ShadowMap> {
    light_cameras(scene, light, place)
        .into_iter()
        .map(|(clip_from_world, ortho, near, far, width)| ShadowMap {
            clip_from_world,
            ortho,
            near,
            far,
            texel: width / size as f64,
            size,
            depth: render_depth(scene, csg, clip_from_world, size, chunks, tiles),
        })
        .collect()
}

/// The size of every map of a scene.
pub fn map_size(scene: &Scene) -> u32 {
    scene.settings.shadow_buffer_size.clamp(1, 8192)
}

impl ShadowBuffers {
    /// Renders the maps of every light fixed in the world (those of a
    /// light that moves with the camera are made per camera,
    /// [`CameraShadows`]). Must run inside the renderer's pool.
    pub fn build(scene: &Scene) -> ShadowBuffers {
        let size = map_size(scene);
        let mut chunks = WaveChunks::default();
        let tiles = TilePool::default();
        let csg = SceneCsg::new(scene);
        let lights = scene
            .lights
            .iter()
            .map(|light| {
                LightPlace::fixed(light)
                    .map(|place| light_maps(scene, &csg, light, place, size, &mut chunks, &tiles))
            })
            .collect();
        ShadowBuffers {
            lights,
            bias: scene.settings.shadow_bias,
            softness: scene.settings.shadow_softness,
        }
    }

    /// How many depth maps there are (those of the lights fixed in the
    /// world).
    pub fn map_count(&self) -> usize {
        self.lights.iter().flatten().map(Vec::len).sum()
    }

    /// The maps carried into the eye space of a frame: those of the lights
    /// fixed in the world, and those `camera` made for this frame's camera
    /// of the lights that move with it.
    pub fn for_frame<'a>(
        &'a self,
        camera: Option<&'a CameraShadows>,
        world_from_eye: DMat4,
    ) -> FrameShadows<'a> {
        let frame_map = |m: &'a ShadowMap| FrameMap {
            clip_from_eye: (m.clip_from_world * world_from_eye).as_mat4(),
            ortho: m.ortho,
            near: m.near as f32,
            far: m.far as f32,
            texel: m.texel as f32,
            size: m.size as i32,
            depth: &m.depth,
        };
        FrameShadows {
            lights: self
                .lights
                .iter()
                .enumerate()
                .map(|(i, maps)| {
                    let maps = maps
                        .as_ref()
                        .or_else(|| camera.and_then(|c| c.maps.get(i)?.as_ref()));
                    maps.map(|maps| maps.iter().map(frame_map).collect())
                })
                .collect(),
            bias: self.bias,
            softness: self.softness.min(64) as i32,
        }
    }
}

/// One map as a frame sees it.
#[derive(Clone, Debug)]
pub struct FrameMap<'a> {
    /// Light clip coordinates from this frame's eye coordinates.
    pub clip_from_eye: Mat4,
    pub ortho: bool,
    pub near: f32,
    pub far: f32,
    pub texel: f32,
    pub size: i32,
    pub depth: &'a [f32],
}

/// Every light's maps for one frame.
#[derive(Clone, Debug)]
pub struct FrameShadows<'a> {
    pub lights: Vec<Option<Vec<FrameMap<'a>>>>,
    pub bias: f32,
    pub softness: i32,
}

impl FrameMap<'_> {
    /// The lit fraction at light clip position `lc` (w > 0).
    fn visibility(&self, lc: Vec4, bias: f32, softness: i32) -> f32 {
        let nd = lc.truncate() / lc.w;
        let (u, v) = (nd.x * 0.5 + 0.5, nd.y * 0.5 + 0.5);
        if !(0.0..=1.0).contains(&u) || !(0.0..=1.0).contains(&v) || nd.z > 1.0 {
            return 1.0;
        }
        let (n, f) = (self.near, self.far);
        let zf = if self.ortho {
            n + (nd.z * 0.5 + 0.5) * (f - n)
        } else {
            lc.w
        };
        let size = self.size;
        // GL_NEAREST with GL_CLAMP_TO_EDGE; texel rows from the bottom.
        let i = ((u * size as f32) as i32).min(size - 1);
        let j = ((v * size as f32) as i32).min(size - 1);
        let shadowed = |i: i32, j: i32, bias: f32| -> bool {
            let (i, j) = (i.clamp(0, size - 1), j.clamp(0, size - 1));
            let d = self.depth[((size - 1 - j) * size + i) as usize];
            let zs = if self.ortho {
                n + d * (f - n)
            } else {
                n * f / (f - d * (f - n))
            };
            zf > zs + bias
        };
        if softness == 0 {
            return if shadowed(i, j, bias) { 0.0 } else { 1.0 };
        }
        let texel = if self.ortho {
            self.texel
        } else {
            self.texel * zf
        };
        let mut lit = 0u32;
        for dj in -softness..=softness {
            for di in -softness..=softness {
                let d = di.abs().max(dj.abs()) as f32;
                lit += u32::from(!shadowed(i + di, j + dj, bias + PCF_SLOPE * d * texel));
            }
        }
        let side = (2 * softness + 1) as f32;
        lit as f32 / (side * side)
    }
}

impl FrameShadows<'_> {
    /// How much of light `light` reaches eye-space point `p`: 1 lit, 0 in
    /// shadow (between with `shadowSoftness`).
    pub fn visibility(&self, light: usize, p: Vec3) -> f32 {
        let Some(Some(maps)) = self.lights.get(light) else {
            return 1.0;
        };
        let p = p.extend(1.0);
        if maps.len() == 1 {
            let lc = maps[0].clip_from_eye * p;
            if lc.w <= 0.0 {
                return 1.0;
            }
            return maps[0].visibility(lc, self.bias, self.softness);
        }
        // Six faces: the one whose axis is the major axis of the direction.
        let mut best: Option<(f32, &FrameMap, Vec4)> = None;
        for m in maps {
            let lc = m.clip_from_eye * p;
            if lc.w > 0.0 {
                let k = lc.x.abs().max(lc.y.abs()) / lc.w;
                if best.is_none_or(|(b, _, _)| k < b) {
                    best = Some((k, m, lc));
                }
            }
        }
        match best {
            Some((_, m, lc)) => m.visibility(lc, self.bias, self.softness),
            None => 1.0,
        }
    }
}
