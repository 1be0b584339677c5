//! The GL enumerants the unit's calls take, as Rust enums. Each variant's doc
//! line names the GL constant it stands for. A call given an argument that
//! GL would reject records [`GlError::InvalidEnum`] or
//! [`GlError::InvalidValue`] instead (there is no way to pass an unknown
//! enumerant, so most `GL_INVALID_ENUM`s come from a valid enumerant used
//! with the wrong call, e.g. `GL_SPOT_CUTOFF` given to `glMaterialfv`).

use std::fmt;

/// `glBegin`'s primitive.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Primitive {
    /// `GL_POINTS` (not drawn: the renderer has no points; recorded as unsupported).
    Points,
    /// `GL_LINES`.
    Lines,
    /// `GL_LINE_STRIP`.
    LineStrip,
    /// `GL_LINE_LOOP`.
    LineLoop,
    /// `GL_TRIANGLES`.
    Triangles,
    /// `GL_TRIANGLE_STRIP`.
    TriangleStrip,
    /// `GL_TRIANGLE_FAN`.
    TriangleFan,
    /// `GL_QUADS`.
    Quads,
    /// `GL_QUAD_STRIP`.
    QuadStrip,
    /// `GL_POLYGON`.
    Polygon,
}

impl Primitive {
    /// The GL name, for shape names and messages.
    pub fn gl_name(self) -> &'static str {
        match self {
            Primitive::Points => "GL_POINTS",
            Primitive::Lines => "GL_LINES",
            Primitive::LineStrip => "GL_LINE_STRIP",
            Primitive::LineLoop => "GL_LINE_LOOP",
            Primitive::Triangles => "GL_TRIANGLES",
            Primitive::TriangleStrip => "GL_TRIANGLE_STRIP",
            Primitive::TriangleFan => "GL_TRIANGLE_FAN",
            Primitive::Quads => "GL_QUADS",
            Primitive::QuadStrip => "GL_QUAD_STRIP",
            Primitive::Polygon => "GL_POLYGON",
        }
    }
}

/// `glMatrixMode`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MatrixMode {
    /// `GL_MODELVIEW`.
    Modelview,
    /// `GL_PROJECTION`.
    Projection,
    /// `GL_TEXTURE`: applied to each `glTexCoord` when its vertex is sent.
    Texture,
}

/// A light source: `GL_LIGHT0 + i`. GL guarantees 8; so does this.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Light(pub u32);

/// `GL_LIGHT0`.
pub const LIGHT0: Light = Light(0);
/// `GL_LIGHT1`.
pub const LIGHT1: Light = Light(1);
/// `GL_LIGHT2`.
pub const LIGHT2: Light = Light(2);
/// `GL_MAX_LIGHTS`.
pub const MAX_LIGHTS: u32 = 8;

/// `glLight`'s parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightParam {
    /// `GL_AMBIENT` (r, g, b, a).
    Ambient,
    /// `GL_DIFFUSE` (r, g, b, a).
    Diffuse,
    /// `GL_SPECULAR` (r, g, b, a).
    Specular,
    /// `GL_POSITION` (x, y, z, w), transformed by the modelview matrix at the call.
    Position,
    /// `GL_SPOT_DIRECTION` (x, y, z), transformed by the modelview's upper 3×3 at the call.
    SpotDirection,
    /// `GL_SPOT_EXPONENT`, 0–128.
    SpotExponent,
    /// `GL_SPOT_CUTOFF`, 0–90 or 180.
    SpotCutoff,
    /// `GL_CONSTANT_ATTENUATION`, ≥ 0.
    ConstantAttenuation,
    /// `GL_LINEAR_ATTENUATION`, ≥ 0.
    LinearAttenuation,
    /// `GL_QUADRATIC_ATTENUATION`, ≥ 0.
    QuadraticAttenuation,
}

/// `glLightModel`'s parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightModelParam {
    /// `GL_LIGHT_MODEL_AMBIENT` (r, g, b, a).
    Ambient,
    /// `GL_LIGHT_MODEL_LOCAL_VIEWER` (0 or 1).
    LocalViewer,
    /// `GL_LIGHT_MODEL_TWO_SIDE` (0 or 1).
    TwoSide,
}

/// `glMaterial`'s and `glCullFace`'s face.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Face {
    /// `GL_FRONT`.
    Front,
    /// `GL_BACK`.
    Back,
    /// `GL_FRONT_AND_BACK`.
    FrontAndBack,
}

/// `glMaterial`'s parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MaterialParam {
    /// `GL_AMBIENT`.
    Ambient,
    /// `GL_DIFFUSE`.
    Diffuse,
    /// `GL_SPECULAR`.
    Specular,
    /// `GL_EMISSION`.
    Emission,
    /// `GL_AMBIENT_AND_DIFFUSE`.
    AmbientAndDiffuse,
    /// `GL_SHININESS`, 0–128.
    Shininess,
}

/// `glShadeModel`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShadeModel {
    /// `GL_FLAT`: each triangle takes its provoking vertex's color.
    Flat,
    /// `GL_SMOOTH`: Gouraud shading.
    Smooth,
    /// Not OpenGL (the unit's Phong shading, which "OpenGL does not
    /// support"): normals interpolated and lighting per pixel.
    PhongExt,
}

/// `glEnable` / `glDisable` capabilities.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cap {
    /// `GL_LIGHTING`.
    Lighting,
    /// `GL_LIGHTi`.
    Light(Light),
    /// `GL_DEPTH_TEST`.
    DepthTest,
    /// `GL_CULL_FACE`.
    CullFace,
    /// `GL_TEXTURE_2D`.
    Texture2D,
    /// `GL_NORMALIZE` (the renderer always renormalizes normals).
    Normalize,
    /// `GL_COLOR_MATERIAL`: `glColor` sets the material's components that
    /// `glColorMaterial` names.
    ColorMaterial,
}

/// `glPolygonMode`'s mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PolygonMode {
    /// `GL_FILL`.
    Fill,
    /// `GL_LINE`.
    Line,
}

/// `glTexEnv`'s `GL_TEXTURE_ENV_MODE`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TexEnvMode {
    /// `GL_REPLACE`: the object glows with the texture.
    Replace,
    /// `GL_MODULATE`: the texture paints the reflection coefficients.
    Modulate,
    /// `GL_DECAL` (drawn as `GL_REPLACE`, which it equals for RGB textures).
    Decal,
}

/// `glTexParameter`'s parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TexParam {
    /// `GL_TEXTURE_MIN_FILTER`.
    MinFilter,
    /// `GL_TEXTURE_MAG_FILTER`.
    MagFilter,
    /// `GL_TEXTURE_WRAP_S`.
    WrapS,
    /// `GL_TEXTURE_WRAP_T`.
    WrapT,
}

/// `glTexParameter`'s value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TexValue {
    /// `GL_NEAREST`.
    Nearest,
    /// `GL_LINEAR`.
    Linear,
    /// `GL_NEAREST_MIPMAP_NEAREST`.
    NearestMipmapNearest,
    /// `GL_LINEAR_MIPMAP_NEAREST`.
    LinearMipmapNearest,
    /// `GL_NEAREST_MIPMAP_LINEAR` (the default minification filter).
    NearestMipmapLinear,
    /// `GL_LINEAR_MIPMAP_LINEAR`.
    LinearMipmapLinear,
    /// `GL_REPEAT`.
    Repeat,
    /// `GL_CLAMP_TO_EDGE`.
    ClampToEdge,
    /// `GL_CLAMP` (drawn as `GL_CLAMP_TO_EDGE`: there are no borders).
    Clamp,
}

impl TexValue {
    pub(crate) fn is_mipmap(self) -> bool {
        matches!(
            self,
            TexValue::NearestMipmapNearest
                | TexValue::LinearMipmapNearest
                | TexValue::NearestMipmapLinear
                | TexValue::LinearMipmapLinear
        )
    }
}

/// `glTexImage2D`'s format (the type is always `GL_UNSIGNED_BYTE`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PixelFormat {
    /// `GL_RGB`: 3 bytes a texel.
    Rgb,
    /// `GL_RGBA`: 4 bytes a texel (alpha is dropped: there is no blending).
    Rgba,
    /// `GL_LUMINANCE`: 1 byte a texel.
    Luminance,
}

impl PixelFormat {
    pub(crate) fn bytes(self) -> usize {
        match self {
            PixelFormat::Rgb => 3,
            PixelFormat::Rgba => 4,
            PixelFormat::Luminance => 1,
        }
    }
}

/// `glClear`'s mask bits.
pub const COLOR_BUFFER_BIT: u32 = 0x4000;
/// `GL_DEPTH_BUFFER_BIT`.
pub const DEPTH_BUFFER_BIT: u32 = 0x0100;

/// What `glGetError` returns.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GlError {
    /// `GL_INVALID_ENUM`.
    InvalidEnum,
    /// `GL_INVALID_VALUE`.
    InvalidValue,
    /// `GL_INVALID_OPERATION`.
    InvalidOperation,
    /// `GL_STACK_OVERFLOW`.
    StackOverflow,
    /// `GL_STACK_UNDERFLOW`.
    StackUnderflow,
}

impl fmt::Display for GlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            GlError::InvalidEnum => "GL_INVALID_ENUM",
            GlError::InvalidValue => "GL_INVALID_VALUE",
            GlError::InvalidOperation => "GL_INVALID_OPERATION",
            GlError::StackOverflow => "GL_STACK_OVERFLOW",
            GlError::StackUnderflow => "GL_STACK_UNDERFLOW",
        })
    }
}

impl std::error::Error for GlError {}
