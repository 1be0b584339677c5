//! Materials: the nine reflection coefficients of §4.1.6 plus emission and
//! the Phong exponent, as `glMaterialfv` holds them, for front and back faces.

use glam::Vec3;

/// One face's material (`glMaterialfv(GL_FRONT | GL_BACK, …)`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// `GL_AMBIENT`: ρ_a per channel.
    pub ambient: Vec3,
    /// `GL_DIFFUSE`: ρ_d per channel.
    pub diffuse: Vec3,
    /// `GL_SPECULAR`: ρ_s per channel.
    pub specular: Vec3,
    /// `GL_EMISSION`.
    pub emission: Vec3,
    /// `GL_SHININESS`: the unit's exponent f.
    pub shininess: f32,
}

impl Default for Material {
    /// Hill's `setDefault`: ambient 0.1, diffuse 0.8, specular 0, emission 0, f = 1.
    fn default() -> Self {
        Material {
            ambient: Vec3::splat(0.1),
            diffuse: Vec3::splat(0.8),
            specular: Vec3::ZERO,
            emission: Vec3::ZERO,
            shininess: 1.0,
        }
    }
}

/// Front and back materials of a shape (two-sided lighting uses the back one).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct MaterialPair {
    pub front: Material,
    pub back: Material,
}
