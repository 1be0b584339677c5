//! Light sources as OpenGL holds them (`glLightfv`), in world coordinates
//! as written in the scene, or in eye coordinates for a light that moves
//! with the camera.

use glam::{Vec3, Vec4};

/// One OpenGL light source (`GL_LIGHTi`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    /// `GL_POSITION`: (x, y, z, 1) a local source, (x, y, z, 0) a direction
    /// the light arrives from. World coordinates, or eye coordinates when
    /// `moves_with_camera`.
    pub position: Vec4,
    /// `GL_AMBIENT`.
    pub ambient: Vec3,
    /// `GL_DIFFUSE`.
    pub diffuse: Vec3,
    /// `GL_SPECULAR`.
    pub specular: Vec3,
    /// `GL_SPOT_DIRECTION` (same space as `position`).
    pub spot_direction: Vec3,
    /// `GL_SPOT_CUTOFF` in degrees: 0–90, or 180 for no spotlight.
    pub spot_cutoff: f32,
    /// `GL_SPOT_EXPONENT`.
    pub spot_exponent: f32,
    /// `GL_CONSTANT_ATTENUATION`, `GL_LINEAR_ATTENUATION`, `GL_QUADRATIC_ATTENUATION`.
    pub attenuation: [f32; 3],
    /// The unit's "light moves with the camera" (`cameraLight`): position and
    /// spot direction are in eye coordinates.
    pub moves_with_camera: bool,
}

impl Light {
    /// Hill's `light x y z r g b`: a point source whose diffuse and specular
    /// are (r, g, b) and whose ambient is black.
    pub fn point(position: Vec3, color: Vec3) -> Light {
        Light {
            position: position.extend(1.0),
            ambient: Vec3::ZERO,
            diffuse: color,
            specular: color,
            spot_direction: Vec3::new(0.0, 0.0, -1.0),
            spot_cutoff: 180.0,
            spot_exponent: 0.0,
            attenuation: [1.0, 0.0, 0.0],
            moves_with_camera: false,
        }
    }

    /// `directionalLight dx dy dz r g b`: light arriving from (dx, dy, dz).
    pub fn directional(direction: Vec3, color: Vec3) -> Light {
        Light {
            position: direction.extend(0.0),
            ..Light::point(Vec3::ZERO, color)
        }
    }

    /// `cameraLight r g b`: a point source at the eye.
    pub fn at_camera(color: Vec3) -> Light {
        Light {
            moves_with_camera: true,
            ..Light::point(Vec3::ZERO, color)
        }
    }

    pub fn is_directional(&self) -> bool {
        self.position.w == 0.0
    }

    pub fn is_spot(&self) -> bool {
        self.spot_cutoff != 180.0
    }
}
