//! Texture descriptions: which picture or procedure a shape is painted with
//! and the OpenGL texture state that goes with it. Sampling lives in the
//! renderer (`tiler_render::texture`); this is only data.

use std::sync::Arc;

use glam::Vec3;

/// An 8-bit RGB picture. Row 0 is the *bottom* row as displayed, so texel
/// (i, j) sits at (s, t) = ((i + ½)/width, (j + ½)/height).
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    /// `width * height` texels, bottom row first.
    pub texels: Vec<[u8; 3]>,
    /// Where the picture came from (a file name or a procedure), for messages.
    pub name: String,
}

impl Image {
    pub fn texel(&self, i: u32, j: u32) -> [u8; 3] {
        self.texels[(j * self.width + i) as usize]
    }
}

/// The procedural textures of the unit and of Hill's `texture n`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ProceduralKind {
    /// `texture checker N r1 g1 b1 r2 g2 b2` (Hill's `texture -1`).
    Checker { n: u32, color1: Vec3, color2: Vec3 },
    /// The unit's `fakesphere(s, t)` (Hill's `texture -2`).
    FakeSphere,
    /// Wood rings from noise (Hill's `texture -3`).
    Wood,
    /// Marble from noise (Hill's `texture -4`).
    Marble,
}

/// What a shape is textured with.
#[derive(Clone, Debug, PartialEq)]
pub enum TextureSource {
    /// A picture read from a file (shared by every shape that uses it).
    Image(Arc<Image>),
    Procedural(ProceduralKind),
}

/// `textureMode`: `GL_REPLACE` or `GL_MODULATE` (with `GL_SEPARATE_SPECULAR_COLOR`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum TextureMode {
    Replace,
    #[default]
    Modulate,
}

/// `textureFilter`: `GL_NEAREST`, `GL_LINEAR`, `GL_LINEAR_MIPMAP_LINEAR`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum TextureFilter {
    Nearest,
    #[default]
    Linear,
    Mipmap,
}

/// `textureWrap`: `GL_REPEAT` or `GL_CLAMP_TO_EDGE`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum TextureWrap {
    #[default]
    Repeat,
    Clamp,
}
