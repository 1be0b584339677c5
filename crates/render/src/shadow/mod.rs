//! Shadows (the unit's §4.4; scene-format.md, "Shadows"): projected
//! polygons on receivers (`projected`) and shadow buffers (`buffer`), plus
//! the gates ([`Gate`]) that scale each light's diffuse and specular in the
//! lighting equation by its shadow test.
//!
//! What does not depend on the camera — the projected polygons, the depth
//! maps of the lights fixed in the world — is built once in
//! [`SceneShadows::new`] (from `Renderer::new`) and reused by every frame.
//! A light that moves with the camera (`cameraLight`) casts from its world
//! place for the frame's camera ([`LightPlace::for_camera`]): its maps and
//! polygons ([`CameraShadows`]) are made when that place changes and kept
//! for the frames after ([`CameraCache`]).

pub mod buffer;
pub mod projected;

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use glam::{DMat4, DVec3, DVec4, Vec3, Vec4};
use rayon::prelude::*;
use tiler_scene::{Camera, Light, MaterialPair, Scene, Shadows};

use crate::csg::SceneCsg;
use crate::framebuffer::TilePool;
use crate::lighting::{clamp_color, point, sum, Gate, LightTerms};
use crate::state::LightingState;
use crate::vertex::EyeVertex;

pub use buffer::{FrameShadows, ShadowBuffers, ShadowMap};
pub use projected::{ProjectedShadow, ReceiverParts};

/// Where a light shines from in world coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightPlace {
    /// (x, y, z, 1) a local source, (x, y, z, 0) the direction the light
    /// arrives from.
    pub position: DVec4,
    /// `GL_SPOT_DIRECTION`.
    pub spot_direction: DVec3,
}

impl LightPlace {
    /// A light fixed in the world: where the scene puts it. None for a
    /// light that moves with the camera.
    pub fn fixed(light: &Light) -> Option<LightPlace> {
        (!light.moves_with_camera).then(|| LightPlace {
            position: light.position.as_dvec4(),
            spot_direction: light.spot_direction.as_dvec3(),
        })
    }

    /// A light that moves with the camera, for a frame through `camera`:
    /// its eye coordinates carried to the world by the camera's frame, a
    /// point (x, y, z) to eye + x·u + y·v + z·n (so that the light at the
    /// eye is exactly at the eye). A light fixed in the world stays put.
    pub fn for_camera(light: &Light, camera: &Camera) -> LightPlace {
        if let Some(place) = LightPlace::fixed(light) {
            return place;
        }
        let world_from_eye = DMat4::from_cols(
            camera.u.extend(0.0),
            camera.v.extend(0.0),
            camera.n.extend(0.0),
            camera.eye.extend(1.0),
        );
        LightPlace {
            position: world_from_eye * light.position.as_dvec4(),
            spot_direction: world_from_eye.transform_vector3(light.spot_direction.as_dvec3()),
        }
    }
}

/// The shadows of the lights that move with the camera for one camera.
#[derive(Clone, Debug)]
pub struct CameraShadows {
    /// Per light of the scene: the world place of a light that moves with
    /// the camera (None for the others), what these were made for.
    pub places: Vec<Option<LightPlace>>,
    /// `shadows buffer`: per light, the maps of a light that moves with the
    /// camera (None for the others).
    pub maps: Vec<Option<Vec<ShadowMap>>>,
    /// `shadows projected`: every receiver's polygons, every light's (in
    /// the scene's order: the lights fixed in the world made once,
    /// [`ReceiverParts`]).
    pub projected: Vec<ProjectedShadow>,
}

impl CameraShadows {
    /// The world places of the lights that move with the camera, for a
    /// frame through `camera` (None for the others).
    pub fn places(scene: &Scene, camera: &Camera) -> Vec<Option<LightPlace>> {
        scene
            .lights
            .iter()
            .map(|l| {
                l.moves_with_camera
                    .then(|| LightPlace::for_camera(l, camera))
            })
            .collect()
    }

    /// Makes the maps or polygons of the lights at `places` (from
    /// [`CameraShadows::places`]). Must run inside the renderer's pool.
    pub fn new(
        scene: &Scene,
        shadows: &SceneShadows,
        csg: &SceneCsg,
        places: Vec<Option<LightPlace>>,
    ) -> CameraShadows {
        let maps = match scene.settings.shadows {
            Shadows::Buffer => {
                let size = buffer::map_size(scene);
                let mut chunks = crate::tiles::WaveChunks::default();
                let tiles = TilePool::default();
                scene
                    .lights
                    .iter()
                    .zip(&places)
                    .map(|(light, place)| {
                        place.map(|place| {
                            buffer::light_maps(scene, csg, light, place, size, &mut chunks, &tiles)
                        })
                    })
                    .collect()
            }
            _ => Vec::new(),
        };
        let projected = shadows
            .parts
            .iter()
            .filter_map(|p| p.for_places(scene, &places))
            .collect();
        CameraShadows {
            places,
            maps,
            projected,
        }
    }
}

/// The [`CameraShadows`] of the last camera a renderer drew through, kept
/// for the frames after while the lights that move with the camera stay
/// where they are (a fixed camera, a resize).
#[derive(Debug, Default)]
pub struct CameraCache {
    kept: Mutex<Option<Arc<CameraShadows>>>,
    builds: AtomicUsize,
}

impl CameraCache {
    /// The shadows of the lights that move with the camera for a frame
    /// through `camera`: the kept ones when made for the same places, else
    /// new ones (kept in their stead). None when the scene has no such
    /// light or no shadows. Must run inside the renderer's pool.
    pub fn get(
        &self,
        scene: &Scene,
        shadows: &SceneShadows,
        csg: &SceneCsg,
        camera: &Camera,
    ) -> Option<Arc<CameraShadows>> {
        if !shadows.camera_lights {
            return None;
        }
        let places = CameraShadows::places(scene, camera);
        if let Some(kept) = self.kept().filter(|k| k.places == places) {
            return Some(kept);
        }
        // Made with the lock released: frames drawn at once from two
        // threads wait for no one (at worst both make them).
        let made = Arc::new(CameraShadows::new(scene, shadows, csg, places));
        self.builds.fetch_add(1, Ordering::Relaxed);
        if let Ok(mut kept) = self.kept.lock() {
            *kept = Some(made.clone());
        }
        Some(made)
    }

    /// The shadows last made or used, if any.
    pub fn kept(&self) -> Option<Arc<CameraShadows>> {
        self.kept.lock().ok().and_then(|k| k.clone())
    }

    /// How many times [`CameraCache::get`] made new ones.
    pub fn builds(&self) -> usize {
        self.builds.load(Ordering::Relaxed)
    }

    /// Forgets the kept ones (a new scene).
    pub fn clear(&self) {
        if let Ok(mut kept) = self.kept.lock() {
            *kept = None;
        }
    }
}

/// A scene's camera-independent shadow data.
#[derive(Clone, Debug, Default)]
pub struct SceneShadows {
    /// `shadows projected`: every receiver's shadow polygons (empty when a
    /// light moves with the camera: [`SceneShadows::parts`] instead).
    pub projected: Vec<ProjectedShadow>,
    /// `shadows projected` with a light that moves with the camera: the
    /// polygons of the others, per receiver and light.
    pub parts: Vec<ReceiverParts>,
    /// Shadows on, and a light that moves with the camera: each frame
    /// takes that light's maps or polygons from a [`CameraCache`].
    pub camera_lights: bool,
    /// `shadows projected`: the stencil value each shape writes (receivers
    /// 1, 2, …; others 0); empty otherwise.
    pub receiver_ids: Vec<u32>,
    /// `shadows buffer`: every light's depth maps.
    pub buffers: Option<ShadowBuffers>,
    /// How many times the depth maps were rendered (once per renderer).
    pub map_builds: usize,
}

impl SceneShadows {
    /// Builds what the scene's `shadows` statement asks for. Must run inside
    /// the renderer's thread pool.
    pub fn new(scene: &Scene) -> SceneShadows {
        let camera_lights = scene.settings.shadows != Shadows::None
            && scene.lights.iter().any(|l| l.moves_with_camera);
        match scene.settings.shadows {
            Shadows::None => SceneShadows::default(),
            Shadows::Projected if camera_lights => SceneShadows {
                parts: ReceiverParts::build(scene),
                receiver_ids: projected::receiver_ids(scene),
                camera_lights,
                ..SceneShadows::default()
            },
            Shadows::Projected => SceneShadows {
                projected: projected::build(scene),
                receiver_ids: projected::receiver_ids(scene),
                ..SceneShadows::default()
            },
            Shadows::Buffer => SceneShadows {
                buffers: Some(ShadowBuffers::build(scene)),
                map_builds: 1,
                camera_lights,
                ..SceneShadows::default()
            },
        }
    }

    /// How many depth maps a frame tests: those of the lights fixed in the
    /// world and those of the lights that move with the camera.
    pub fn map_count(&self, scene: &Scene) -> usize {
        self.buffers.as_ref().map_or(0, |b| {
            b.map_count()
                + scene
                    .lights
                    .iter()
                    .filter(|l| l.moves_with_camera)
                    .map(buffer::light_map_count)
                    .sum::<usize>()
        })
    }
}

/// The lights as the projected-shadow pass sees them: diffuse and specular
/// zero, ambient kept (glref's `set_lights(1)`).
pub fn ambient_only(state: &LightingState) -> LightingState {
    let mut s = state.clone();
    for l in &mut s.lights {
        l.diffuse = Vec3::ZERO;
        l.specular = Vec3::ZERO;
    }
    s
}

/// Shadow buffers gate each light by its shadow test at the point (the
/// lighting equation's [`Gate`]): [`crate::lighting::sum`] with a
/// `&FrameShadows` is the equation with every light's diffuse and specular
/// scaled by its visibility.
impl Gate for &FrameShadows<'_> {
    const GATED: bool = true;
    #[inline]
    fn gate(&mut self, i: usize, p: Vec3, _: &LightTerms) -> Option<f32> {
        Some(self.visibility(i, p))
    }
}

/// The gate of [`VertexTerms`]: every light's diffuse and specular left
/// out of the sum (which keeps the part no shadow changes) and kept in its
/// slot, to be added per pixel where the light is found unshadowed.
struct Deferred<'a> {
    /// ds_0, …, ds_{L−1}; separate: d_0, …, d_{L−1}, s_0, …, s_{L−1}
    /// (zero where the light gives nothing).
    slots: &'a mut [Vec3],
    separate: bool,
}

impl Gate for Deferred<'_> {
    const GATED: bool = true;
    #[inline]
    fn gate(&mut self, i: usize, _: Vec3, t: &LightTerms) -> Option<f32> {
        if self.separate {
            let lights = self.slots.len() / 2;
            self.slots[i] = t.diffuse;
            self.slots[lights + i] = t.specular;
        } else {
            self.slots[i] = t.diffuse + t.specular;
        }
        None
    }
}

/// Flat and Gouraud shading under shadow buffers: per vertex and per face
/// side, the part no shadow changes (emission, global ambient, every
/// light's ambient) and each light's diffuse + specular, kept apart so that
/// each pixel can add those of the lights it finds unshadowed and clamp per
/// vertex (the interpolation of the per-vertex clamped colors of that set
/// of lights, as scene-format.md says).
///
/// [`VertexTerms::separate`] keeps each light's diffuse and specular apart
/// too, for `GL_SEPARATE_SPECULAR_COLOR` (a texture under `modulate`): the
/// primary (fixed + diffuse) and secondary (specular) colors of a set of
/// lights are clamped per vertex separately and interpolated separately.
#[derive(Clone, Debug, Default)]
pub struct VertexTerms {
    lights: usize,
    sides: usize,
    separate: bool,
    /// Per vertex, per side: [fixed, ds_0, …, ds_{L−1}]; separate:
    /// [fixed, d_0, …, d_{L−1}, s_0, …, s_{L−1}].
    terms: Vec<Vec3>,
    /// Eye-space positions (for the shadow test at a pixel).
    pos: Vec<Vec4>,
}

/// Most lights whose visibility is fractional at one pixel that are
/// weighed exactly (2^n subsets); the others are rounded.
const MAX_SOFT_LIGHTS: usize = 6;

impl VertexTerms {
    /// One color per set of lights (no texture, or `replace`).
    pub fn new(
        vertices: &[EyeVertex],
        state: &LightingState,
        material: &MaterialPair,
        two_sided: bool,
    ) -> VertexTerms {
        Self::build(vertices, state, material, two_sided, false)
    }

    /// Primary and secondary colors apart (a texture under `modulate`):
    /// read with [`VertexTerms::colors`].
    pub fn separate(
        vertices: &[EyeVertex],
        state: &LightingState,
        material: &MaterialPair,
        two_sided: bool,
    ) -> VertexTerms {
        Self::build(vertices, state, material, two_sided, true)
    }

    fn build(
        vertices: &[EyeVertex],
        state: &LightingState,
        material: &MaterialPair,
        two_sided: bool,
        separate: bool,
    ) -> VertexTerms {
        let lights = state.lights.len();
        let sides = if two_sided { 2 } else { 1 };
        let per_light = if separate { 2 } else { 1 };
        let stride = sides * (1 + per_light * lights);
        let one = |v: &EyeVertex| {
            let mut out = Vec::with_capacity(stride);
            for side in 0..sides {
                let (mat, m) = if side == 0 {
                    (&material.front, v.normal_eye)
                } else {
                    (&material.back, -v.normal_eye)
                };
                let at = out.len();
                out.resize(at + 1 + per_light * lights, Vec3::ZERO);
                let (head, slots) = out[at..].split_at_mut(1);
                let gate = Deferred { slots, separate };
                head[0] = if separate {
                    sum::<true, _>(state, mat, v.pos_eye, m, gate).0
                } else {
                    sum::<false, _>(state, mat, v.pos_eye, m, gate).0
                };
            }
            out
        };
        let terms: Vec<Vec3> = if vertices.len() >= 8192 {
            vertices
                .par_iter()
                .with_min_len(1024)
                .flat_map_iter(one)
                .collect()
        } else {
            vertices.iter().flat_map(one).collect()
        };
        VertexTerms {
            lights,
            sides,
            separate,
            terms,
            pos: vertices.iter().map(|v| v.pos_eye).collect(),
        }
    }

    /// The color at a pixel of mesh triangle `tri` with barycentric
    /// coordinates `bary` (perspective-correct, relative to the unclipped
    /// triangle); `flat`: the provoking (last) vertex's color only.
    pub fn color(
        &self,
        tri: [u32; 3],
        bary: Vec3,
        back: bool,
        flat: bool,
        shadows: &FrameShadows,
    ) -> Vec3 {
        self.colors(tri, bary, bary, back, flat, shadows).0
    }

    /// The (primary, secondary) colors at a pixel of mesh triangle `tri`:
    /// the shadow test at the point of perspective-correct barycentrics
    /// `bary`, the per-vertex clamped colors weighed by `weights` (`bary`
    /// itself, or screen-linear ones under `perspectiveCorrect F`).
    /// Secondary is zero unless [`VertexTerms::separate`] built them.
    pub fn colors(
        &self,
        tri: [u32; 3],
        bary: Vec3,
        weights: Vec3,
        back: bool,
        flat: bool,
        shadows: &FrameShadows,
    ) -> (Vec3, Vec3) {
        let (Some(&p0), Some(&p1), Some(&p2)) = (
            self.pos.get(tri[0] as usize),
            self.pos.get(tri[1] as usize),
            self.pos.get(tri[2] as usize),
        ) else {
            return (Vec3::ZERO, Vec3::ZERO);
        };
        let p = point(p0 * bary.x + p1 * bary.y + p2 * bary.z);
        let side = usize::from(back && self.sides == 2);
        let lights = self.lights;
        let n = 1 + if self.separate { 2 * lights } else { lights };
        let stride = self.sides * n;
        let at = |k: usize| (tri[k] as usize) * stride + side * n;
        // Whether light i gives anything at corner base `b`.
        let gives_at = |b: usize, i: usize| {
            self.terms[b + 1 + i] != Vec3::ZERO
                || (self.separate && self.terms[b + 1 + lights + i] != Vec3::ZERO)
        };
        // Visibility of each light that gives anything at these vertices.
        let mut lit = 0u64;
        let mut soft: [(usize, f32); MAX_SOFT_LIGHTS] = [(0, 0.0); MAX_SOFT_LIGHTS];
        let mut nsoft = 0;
        let corners: &[usize] = if flat { &[2] } else { &[0, 1, 2] };
        for i in 0..lights.min(64) {
            let gives = corners.iter().any(|&k| gives_at(at(k), i));
            if !gives {
                continue;
            }
            let v = shadows.visibility(i, p);
            if v >= 1.0 || (v > 0.0 && nsoft == MAX_SOFT_LIGHTS && v >= 0.5) {
                lit |= 1 << i;
            } else if v > 0.0 && nsoft < MAX_SOFT_LIGHTS {
                soft[nsoft] = (i, v);
                nsoft += 1;
            }
        }
        let weights = if flat {
            [0.0, 0.0, 1.0]
        } else {
            weights.to_array()
        };
        let mut c = Vec3::ZERO;
        let mut s = Vec3::ZERO;
        for subset in 0u32..(1 << nsoft) {
            let mut mask = lit;
            let mut w = 1.0;
            for (b, &(i, v)) in soft[..nsoft].iter().enumerate() {
                if subset & (1 << b) != 0 {
                    mask |= 1 << i;
                    w *= v;
                } else {
                    w *= 1.0 - v;
                }
            }
            for (k, &bk) in weights.iter().enumerate() {
                if bk == 0.0 {
                    continue;
                }
                let base = at(k);
                let mut sum = self.terms[base];
                let mut spec = Vec3::ZERO;
                for i in 0..lights {
                    // Lights past the 64th are never tested: always lit.
                    if i >= 64 || mask & (1 << i) != 0 {
                        sum += self.terms[base + 1 + i];
                        if self.separate {
                            spec += self.terms[base + 1 + lights + i];
                        }
                    }
                }
                c += clamp_color(sum) * (bk * w);
                if self.separate {
                    s += clamp_color(spec) * (bk * w);
                }
            }
        }
        (c, s)
    }
}
