//! GL-like state derived once per frame: the matrices of the camera and the
//! lights carried into eye coordinates, as `glLightfv` does with the
//! modelview matrix in effect at the call (the view matrix for lights given
//! in world coordinates, the identity for lights that move with the camera).

use glam::{Mat4, Vec3, Vec4};
use tiler_scene::{Camera, Scene, Settings, SpecularModel};

/// One light in eye coordinates, ready for the lighting equation.
#[derive(Clone, Copy, Debug)]
pub struct EyeLight {
    /// (x, y, z, 1) a local source, (x, y, z, 0) a direction.
    pub position: Vec4,
    /// For a directional light, the unit vector towards it.
    pub direction_unit: Vec3,
    pub ambient: Vec3,
    pub diffuse: Vec3,
    pub specular: Vec3,
    /// Unit `GL_SPOT_DIRECTION`.
    pub spot_direction: Vec3,
    /// cos(`GL_SPOT_CUTOFF`); None when the cutoff is 180 (no spotlight).
    pub spot_cos_cutoff: Option<f32>,
    pub spot_exponent: f32,
    pub attenuation: [f32; 3],
}

/// The lighting model's state (`glLightModel`) and the lights.
#[derive(Clone, Debug)]
pub struct LightingState {
    pub lights: Vec<EyeLight>,
    pub global_ambient: Vec3,
    /// `GL_LIGHT_MODEL_LOCAL_VIEWER`.
    pub local_viewer: bool,
    pub specular_model: SpecularModel,
}

/// Everything about a frame that every draw shares.
#[derive(Clone, Debug)]
pub struct FrameState {
    pub eye_from_world: Mat4,
    pub clip_from_eye: Mat4,
    pub lighting: LightingState,
}

impl FrameState {
    pub fn new(scene: &Scene, camera: &Camera) -> FrameState {
        let eye_from_world_d = camera.eye_from_world();
        let eye_from_world = eye_from_world_d.as_mat4();
        let settings: &Settings = &scene.settings;
        let lights = scene
            .lights
            .iter()
            .map(|l| {
                let (position, spot) = if l.moves_with_camera {
                    (l.position, l.spot_direction)
                } else {
                    let p = eye_from_world_d * l.position.as_dvec4();
                    let d = eye_from_world_d.transform_vector3(l.spot_direction.as_dvec3());
                    (p.as_vec4(), d.as_vec3())
                };
                EyeLight {
                    position,
                    direction_unit: position.truncate().normalize_or_zero(),
                    ambient: l.ambient,
                    diffuse: l.diffuse,
                    specular: l.specular,
                    spot_direction: spot.normalize_or_zero(),
                    spot_cos_cutoff: l
                        .is_spot()
                        .then(|| (l.spot_cutoff as f64).to_radians().cos() as f32),
                    spot_exponent: l.spot_exponent,
                    attenuation: l.attenuation,
                }
            })
            .collect();
        FrameState {
            eye_from_world,
            clip_from_eye: camera.clip_from_eye().as_mat4(),
            lighting: LightingState {
                lights,
                global_ambient: settings.global_ambient,
                local_viewer: settings.local_viewer,
                specular_model: settings.specular_model,
            },
        }
    }
}
