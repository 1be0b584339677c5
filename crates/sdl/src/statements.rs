//! The one table of SDL statements: each keyword with what it does, its
//! argument signature (with the ranges of integer arguments and the words a
//! word argument may be, each beside the value it means) and usage text;
//! the ranges of the numbers the handlers check; and the nearest-keyword
//! suggestion for a word that is none of them.
//!
//! Takes a word; gives its [`Statement`] (what the reader's `build` module executes) or
//! a suggestion. Argument errors ("expected a number (argument 2 of
//! 'translate dx dy dz')") are written from this table, so a new statement
//! is one line here and one handler in `build`, in the function of its
//! group ([`Op`]). The suggestion rule is
//! scene-format.md's: the same word in another case, else a keyword
//! containing it, else one it starts with, else the closest by edit
//! distance (at most a third of the word).

use std::collections::HashMap;
use std::fmt;

use tiler_scene::shapes::GenericShape;
use tiler_scene::TextureWrap;
use tiler_scene::{DrawMode, ShadeModel, Shadows, SpecularModel, TextureFilter, TextureMode};

/// What a statement does, by group (the sections of scene-format.md);
/// `build` executes each group in one function, matching exhaustively.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Op {
    Camera(CameraOp),
    Setting(SettingOp),
    Light(LightOp),
    Material(MaterialOp),
    Transform(TransformOp),
    Shape(ShapeOp),
    Macro(MacroOp),
    Texture(TextureOp),
    Shadow(ShadowOp),
}

/// The camera: `camera`, `cameraShape`, `cameraOrtho` and the moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CameraOp {
    Set,
    Shape,
    Ortho,
    Slide,
    Roll,
    Pitch,
    Yaw,
    /// `cameraMove`, retired: an error naming its replacements.
    Move,
}

/// Scene-wide state (last one wins), and `tessellation` (current state).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SettingOp {
    Background,
    GlobalAmbient,
    LocalViewer,
    TwoSided,
    Shading,
    SpecularModel,
    DrawMode,
    CullBackFaces,
    Tessellation,
    MaxRecursionDepth,
    MinReflectivity,
    MinTransparency,
}

/// Lights: the three kinds, and the statements that change the most recent one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightOp {
    Point,
    Directional,
    AtCamera,
    Ambient,
    Diffuse,
    Specular,
    Spot,
    Attenuation,
}

/// The current material, `materialFace` and Hill's ray-tracer fields.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MaterialOp {
    Ambient,
    Diffuse,
    Specular,
    Emissive,
    SpecularExponent,
    Face,
    Defaults,
    Reflectivity,
    Transparency,
    SpeedOfLight,
    SpecularFraction,
    SurfaceRoughness,
}

/// The CT and its stack.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TransformOp {
    Translate,
    Rotate,
    Scale,
    Push,
    Pop,
    Identity,
}

/// Shapes and booleans.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ShapeOp {
    /// A generic shape without arguments (`cube`, `sphere`, …).
    Generic(GenericShape),
    TaperedCylinder,
    Mesh,
    Union,
    Intersection,
    Difference,
}

/// `def` and `use`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MacroOp {
    Def,
    Use,
}

/// The texture state of the current material.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TextureOp {
    MakePixmap,
    Select,
    Parameters,
    Mode,
    Filter,
    Wrap,
    PerspectiveCorrect,
    EnvMap,
    BumpMap,
}

/// Shadows: scene-wide, but `shadowReceiver` marks the next shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShadowOp {
    Shadows,
    Receiver,
    BufferSize,
    Bias,
    Softness,
}

/// One argument of a fixed signature.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Arg {
    /// A number.
    Num,
    /// An integer in `lo..=hi`: read as a number, checked once all the
    /// statement's arguments are read ("must be an integer in [lo, hi]").
    Int(i64, i64),
    /// `T` or `F`.
    Bool,
    /// One of these words (case-sensitive); its index is the value
    /// (`Words::words` of a map below).
    Word(&'static [&'static str]),
    /// One token naming a file (or a macro, for `use`).
    Name,
}

/// A statement: its keyword, what it does, its arguments and usage text.
/// `args` is None when the handler reads its own (variable forms).
#[derive(Clone, Copy, Debug)]
pub struct Statement {
    pub keyword: &'static str,
    pub op: Op,
    pub args: Option<&'static [Arg]>,
    pub usage: &'static str,
}

impl Statement {
    /// Whether the statement is scene-wide, so that its last occurrence
    /// wins wherever it stands (scene-format.md): the settings but
    /// `tessellation`, `camera`, `cameraShape`, `cameraOrtho`, and the
    /// shadows' statements but `shadowReceiver`. The others act in file
    /// order on the state the shapes after them take.
    pub fn last_wins(&self) -> bool {
        match self.op {
            Op::Setting(op) => op != SettingOp::Tessellation,
            Op::Camera(op) => matches!(op, CameraOp::Set | CameraOp::Shape | CameraOp::Ortho),
            Op::Shadow(op) => op != ShadowOp::Receiver,
            _ => false,
        }
    }
}

/// The part of the unit a statement belongs to; the first three are the
/// sets of scenes compared with Mesa (`tests/scenes/<part>/`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    /// Camera, scene-wide state, lights, materials, the CT, shapes, macros.
    Foundation,
    /// Textures, `reflectivity` (the environment map's strength) included.
    Textures,
    Shadows,
    /// Hill's ray-tracer fields and settings: read and kept, no effect on
    /// the picture.
    RayTracer,
    /// `union`, `intersection`, `difference`.
    Booleans,
    /// `cameraMove`: an error that names its replacements.
    Retired,
}

impl Statement {
    /// The part of the unit the statement belongs to; a statement of no
    /// other part is the foundation's.
    pub fn part(&self) -> Part {
        use MaterialOp as M;
        use SettingOp as Set;
        match self.op {
            Op::Camera(CameraOp::Move) => Part::Retired,
            Op::Setting(Set::MaxRecursionDepth | Set::MinReflectivity | Set::MinTransparency)
            | Op::Material(
                M::Transparency | M::SpeedOfLight | M::SpecularFraction | M::SurfaceRoughness,
            ) => Part::RayTracer,
            Op::Material(M::Reflectivity) | Op::Texture(_) => Part::Textures,
            Op::Shape(ShapeOp::Union | ShapeOp::Intersection | ShapeOp::Difference) => {
                Part::Booleans
            }
            Op::Shadow(_) => Part::Shadows,
            _ => Part::Foundation,
        }
    }
}

/// The words a word argument may be, each with the value it means, in
/// the order the usage text lists them.
#[derive(Debug)]
pub struct Words<T: 'static, const N: usize> {
    pub words: [&'static str; N],
    pub values: [T; N],
}

impl<T: Copy, const N: usize> Words<T, N> {
    /// The map of these pairs, word and value side by side.
    pub const fn new(pairs: [(&'static str, T); N]) -> Self {
        let mut words = [""; N];
        let mut values = [pairs[0].1; N];
        let mut i = 0;
        while i < N {
            words[i] = pairs[i].0;
            values[i] = pairs[i].1;
            i += 1;
        }
        Words { words, values }
    }

    /// The value of the word at `index` (an [`Arg::Word`]'s value).
    pub fn nth(&self, index: usize) -> T {
        self.values[index]
    }

    /// The value of `word`, if it is one of the words.
    pub fn find(&self, word: &str) -> Option<T> {
        let i = self.words.iter().position(|w| *w == word)?;
        Some(self.values[i])
    }
}

/// `shading`: `glShadeModel`, and Phong.
pub const SHADING: Words<ShadeModel, 3> = Words::new([
    ("flat", ShadeModel::Flat),
    ("gouraud", ShadeModel::Gouraud),
    ("phong", ShadeModel::Phong),
]);
/// `specularModel`.
pub const SPECULAR_MODEL: Words<SpecularModel, 2> = Words::new([
    ("blinn", SpecularModel::Blinn),
    ("mirror", SpecularModel::Mirror),
]);
/// `drawMode`: `glPolygonMode`.
pub const DRAW_MODE: Words<DrawMode, 2> =
    Words::new([("solid", DrawMode::Solid), ("wire", DrawMode::Wire)]);
/// `materialFace`: which faces the material statements change, (front, back).
pub const MATERIAL_FACE: Words<(bool, bool), 3> = Words::new([
    ("front", (true, false)),
    ("back", (false, true)),
    ("both", (true, true)),
]);
/// `textureMode`: `GL_TEXTURE_ENV_MODE`.
pub const TEXTURE_MODE: Words<TextureMode, 2> = Words::new([
    ("replace", TextureMode::Replace),
    ("modulate", TextureMode::Modulate),
]);
/// `textureFilter`.
pub const TEXTURE_FILTER: Words<TextureFilter, 3> = Words::new([
    ("nearest", TextureFilter::Nearest),
    ("linear", TextureFilter::Linear),
    ("mipmap", TextureFilter::Mipmap),
]);
/// `textureWrap`: `GL_TEXTURE_WRAP_S/T`.
pub const TEXTURE_WRAP: Words<TextureWrap, 2> = Words::new([
    ("repeat", TextureWrap::Repeat),
    ("clamp", TextureWrap::Clamp),
]);
/// `shadows`.
pub const SHADOWS: Words<Shadows, 3> = Words::new([
    ("none", Shadows::None),
    ("projected", Shadows::Projected),
    ("buffer", Shadows::Buffer),
]);

/// The forms of `texture` that start with a word.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TextureForm {
    None,
    Image,
    Checker,
    FakeSphere,
}

/// `texture none | image FILE | checker N … | fakesphere`.
pub const TEXTURE_FORMS: Words<TextureForm, 4> = Words::new([
    ("none", TextureForm::None),
    ("image", TextureForm::Image),
    ("checker", TextureForm::Checker),
    ("fakesphere", TextureForm::FakeSphere),
]);

/// `parameters k p1 … pk`: the range of k.
pub const PARAMETER_COUNT: (i64, i64) = (0, 64);
/// `texture checker N …` (and Hill's `parameters 7 N …` of `texture -1`): the range of N.
pub const CHECKER_SIZE: (i64, i64) = (1, 4096);

/// Where a number argument must lie.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bound {
    /// `>= lo`.
    AtLeast(f64),
    /// `[lo, hi]`.
    Closed(f64, f64),
    /// `(lo, hi)`.
    Open(f64, f64),
    /// `[lo, hi]` or one more value.
    ClosedOr(f64, f64, f64),
}

impl Bound {
    pub fn contains(self, x: f64) -> bool {
        match self {
            Bound::AtLeast(lo) => x >= lo,
            Bound::Closed(lo, hi) => (lo..=hi).contains(&x),
            Bound::Open(lo, hi) => x > lo && x < hi,
            Bound::ClosedOr(lo, hi, or) => (lo..=hi).contains(&x) || x == or,
        }
    }
}

impl fmt::Display for Bound {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Bound::AtLeast(lo) => write!(f, ">= {lo}"),
            Bound::Closed(lo, hi) => write!(f, "in [{lo}, {hi}]"),
            Bound::Open(lo, hi) => write!(f, "in ({lo}, {hi})"),
            Bound::ClosedOr(lo, hi, or) => write!(f, "in [{lo}, {hi}] or {or}"),
        }
    }
}

/// The range of a number argument that a handler checks (in its own
/// order among the statement's other checks), and the words of its error:
/// "{subject} must be {bound}{note}, got '…'", expecting "{noun} {bound}".
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArgRange {
    pub subject: &'static str,
    pub noun: &'static str,
    pub bound: Bound,
    pub note: &'static str,
}

const fn range(subject: &'static str, noun: &'static str, bound: Bound) -> ArgRange {
    ArgRange {
        subject,
        noun,
        bound,
        note: "",
    }
}

/// `cameraShape`'s first argument (`gluPerspective`'s fovy).
pub const VIEW_ANGLE: ArgRange = ArgRange {
    note: " degrees",
    ..range(
        "cameraShape: viewAngle",
        "a viewAngle",
        Bound::Open(0.0, 180.0),
    )
};
/// `spot`'s cutoff (`GL_SPOT_CUTOFF`).
pub const SPOT_CUTOFF: ArgRange = ArgRange {
    note: " (GL_SPOT_CUTOFF)",
    ..range(
        "spot: cutoff",
        "a cutoff",
        Bound::ClosedOr(0.0, 90.0, 180.0),
    )
};
/// `spot`'s exponent (`GL_SPOT_EXPONENT`).
pub const SPOT_EXPONENT: ArgRange = ArgRange {
    note: " (GL_SPOT_EXPONENT)",
    ..range("spot: exponent", "an exponent", Bound::Closed(0.0, 128.0))
};
/// Each of `attenuation kc kl kq`.
pub const ATTENUATION: ArgRange = range(
    "attenuation: coefficients",
    "a coefficient",
    Bound::AtLeast(0.0),
);
/// `specularExponent` (any f ≥ 0; OpenGL stops at 128).
pub const SPECULAR_EXPONENT: ArgRange =
    range("specularExponent", "an exponent", Bound::AtLeast(0.0));
/// `reflectivity`: the strength of the environment map.
pub const REFLECTIVITY: ArgRange = range("reflectivity", "a reflectivity", Bound::Closed(0.0, 1.0));
/// `taperedCylinder s`.
pub const TOP_RADIUS: ArgRange = range(
    "taperedCylinder: the top radius",
    "a radius",
    Bound::AtLeast(0.0),
);
/// `shadowBias`.
pub const SHADOW_BIAS: ArgRange = range("shadowBias", "a bias", Bound::AtLeast(0.0));

use Arg::{Bool as B, Name as S, Num as F};

const fn st(keyword: &'static str, op: Op, args: &'static [Arg], usage: &'static str) -> Statement {
    Statement {
        keyword,
        op,
        args: Some(args),
        usage,
    }
}

const fn own(keyword: &'static str, op: Op, usage: &'static str) -> Statement {
    Statement {
        keyword,
        op,
        args: None,
        usage,
    }
}

const F3: &[Arg] = &[F, F, F];
const F6: &[Arg] = &[F, F, F, F, F, F];
/// Integers up to `i32::MAX`, from `lo`.
const fn int32(lo: i64) -> Arg {
    Arg::Int(lo, i32::MAX as i64)
}

use CameraOp as Cam;
use GenericShape as G;
use LightOp as L;
use MaterialOp as M;
use SettingOp as Set;
use ShadowOp as Sh;
use TextureOp as Tex;
use TransformOp as T;

const fn shape(keyword: &'static str, generic: GenericShape) -> Statement {
    st(keyword, Op::Shape(ShapeOp::Generic(generic)), &[], "")
}

/// Every statement of scene-format.md, by group.
pub const STATEMENTS: &[Statement] = &[
    // camera
    st(
        "camera",
        Op::Camera(Cam::Set),
        &[F, F, F, F, F, F, F, F, F],
        "ex ey ez lx ly lz ux uy uz",
    ),
    st(
        "cameraShape",
        Op::Camera(Cam::Shape),
        F3,
        "viewAngle nearDist farDist",
    ),
    st(
        "cameraOrtho",
        Op::Camera(Cam::Ortho),
        F6,
        "left right bottom top near far",
    ),
    st("slide", Op::Camera(Cam::Slide), F3, "du dv dn"),
    st("roll", Op::Camera(Cam::Roll), &[F], "degrees"),
    st("pitch", Op::Camera(Cam::Pitch), &[F], "degrees"),
    st("yaw", Op::Camera(Cam::Yaw), &[F], "degrees"),
    own("cameraMove", Op::Camera(Cam::Move), ""),
    // scene-wide state
    st("background", Op::Setting(Set::Background), F3, "r g b"),
    st(
        "globalAmbient",
        Op::Setting(Set::GlobalAmbient),
        F3,
        "r g b",
    ),
    st("localViewer", Op::Setting(Set::LocalViewer), &[B], "T|F"),
    st("twoSided", Op::Setting(Set::TwoSided), &[B], "T|F"),
    st(
        "shading",
        Op::Setting(Set::Shading),
        &[Arg::Word(&SHADING.words)],
        "flat|gouraud|phong",
    ),
    st(
        "specularModel",
        Op::Setting(Set::SpecularModel),
        &[Arg::Word(&SPECULAR_MODEL.words)],
        "blinn|mirror",
    ),
    st(
        "drawMode",
        Op::Setting(Set::DrawMode),
        &[Arg::Word(&DRAW_MODE.words)],
        "solid|wire",
    ),
    st(
        "cullBackFaces",
        Op::Setting(Set::CullBackFaces),
        &[B],
        "T|F",
    ),
    st(
        "tessellation",
        Op::Setting(Set::Tessellation),
        &[Arg::Int(3, 4096), Arg::Int(2, 4096)],
        "slices stacks",
    ),
    st(
        "maxRecursionDepth",
        Op::Setting(Set::MaxRecursionDepth),
        &[int32(0)],
        "n",
    ),
    st(
        "minReflectivity",
        Op::Setting(Set::MinReflectivity),
        &[F],
        "f",
    ),
    st(
        "minTransparency",
        Op::Setting(Set::MinTransparency),
        &[F],
        "f",
    ),
    // lights
    st("light", Op::Light(L::Point), F6, "x y z r g b"),
    st(
        "directionalLight",
        Op::Light(L::Directional),
        F6,
        "dx dy dz r g b",
    ),
    st("cameraLight", Op::Light(L::AtCamera), F3, "r g b"),
    st("lightAmbient", Op::Light(L::Ambient), F3, "r g b"),
    st("lightDiffuse", Op::Light(L::Diffuse), F3, "r g b"),
    st("lightSpecular", Op::Light(L::Specular), F3, "r g b"),
    st(
        "spot",
        Op::Light(L::Spot),
        &[F, F, F, F, F],
        "dx dy dz cutoff exponent",
    ),
    st("attenuation", Op::Light(L::Attenuation), F3, "kc kl kq"),
    // materials
    st("ambient", Op::Material(M::Ambient), F3, "r g b"),
    st("diffuse", Op::Material(M::Diffuse), F3, "r g b"),
    st("specular", Op::Material(M::Specular), F3, "r g b"),
    st("emissive", Op::Material(M::Emissive), F3, "r g b"),
    st(
        "specularExponent",
        Op::Material(M::SpecularExponent),
        &[F],
        "f",
    ),
    st(
        "materialFace",
        Op::Material(M::Face),
        &[Arg::Word(&MATERIAL_FACE.words)],
        "front|back|both",
    ),
    st("defaultMaterials", Op::Material(M::Defaults), &[], ""),
    st("reflectivity", Op::Material(M::Reflectivity), &[F], "f"),
    st("transparency", Op::Material(M::Transparency), &[F], "f"),
    st("speedOfLight", Op::Material(M::SpeedOfLight), &[F], "f"),
    st(
        "specularFraction",
        Op::Material(M::SpecularFraction),
        &[F],
        "f",
    ),
    st(
        "surfaceRoughness",
        Op::Material(M::SurfaceRoughness),
        &[F],
        "f",
    ),
    // transformations
    st("translate", Op::Transform(T::Translate), F3, "dx dy dz"),
    st(
        "rotate",
        Op::Transform(T::Rotate),
        &[F, F, F, F],
        "angle ux uy uz",
    ),
    st("scale", Op::Transform(T::Scale), F3, "sx sy sz"),
    st("push", Op::Transform(T::Push), &[], ""),
    st("pop", Op::Transform(T::Pop), &[], ""),
    st("identityAffine", Op::Transform(T::Identity), &[], ""),
    // shapes
    shape("cube", G::Cube),
    shape("sphere", G::Sphere),
    shape("cylinder", G::Cylinder),
    shape("cone", G::Cone),
    st(
        "taperedCylinder",
        Op::Shape(ShapeOp::TaperedCylinder),
        &[F],
        "s",
    ),
    shape("torus", G::Torus),
    shape("teapot", G::Teapot),
    shape("square", G::Square),
    shape("plane", G::Plane),
    shape("tetrahedron", G::Tetrahedron),
    shape("octahedron", G::Octahedron),
    shape("dodecahedron", G::Dodecahedron),
    shape("icosahedron", G::Icosahedron),
    shape("buckyball", G::Buckyball),
    shape("diamond", G::Diamond),
    st("mesh", Op::Shape(ShapeOp::Mesh), &[S], "FILE"),
    st("union", Op::Shape(ShapeOp::Union), &[], "A B"),
    st("intersection", Op::Shape(ShapeOp::Intersection), &[], "A B"),
    st("difference", Op::Shape(ShapeOp::Difference), &[], "A B"),
    own("def", Op::Macro(MacroOp::Def), "NAME { ... }"),
    st("use", Op::Macro(MacroOp::Use), &[S], "NAME"),
    // textures
    st(
        "makePixmap",
        Op::Texture(Tex::MakePixmap),
        &[int32(1), S],
        "i FILE",
    ),
    own(
        "texture",
        Op::Texture(Tex::Select),
        "none | image FILE | checker N r1 g1 b1 r2 g2 b2 | fakesphere | n",
    ),
    own("parameters", Op::Texture(Tex::Parameters), "k p1 ... pk"),
    st(
        "textureMode",
        Op::Texture(Tex::Mode),
        &[Arg::Word(&TEXTURE_MODE.words)],
        "replace|modulate",
    ),
    st(
        "textureFilter",
        Op::Texture(Tex::Filter),
        &[Arg::Word(&TEXTURE_FILTER.words)],
        "nearest|linear|mipmap",
    ),
    st(
        "textureWrap",
        Op::Texture(Tex::Wrap),
        &[Arg::Word(&TEXTURE_WRAP.words)],
        "repeat|clamp",
    ),
    st(
        "perspectiveCorrect",
        Op::Texture(Tex::PerspectiveCorrect),
        &[B],
        "T|F",
    ),
    st("envMap", Op::Texture(Tex::EnvMap), &[S], "FILE|none"),
    own("bumpMap", Op::Texture(Tex::BumpMap), "FILE strength | none"),
    // shadows
    st(
        "shadows",
        Op::Shadow(Sh::Shadows),
        &[Arg::Word(&SHADOWS.words)],
        "none|projected|buffer",
    ),
    st("shadowReceiver", Op::Shadow(Sh::Receiver), &[], ""),
    st(
        "shadowBufferSize",
        Op::Shadow(Sh::BufferSize),
        &[Arg::Int(16, 8192)],
        "N",
    ),
    st("shadowBias", Op::Shadow(Sh::Bias), &[F], "b"),
    st(
        "shadowSoftness",
        Op::Shadow(Sh::Softness),
        &[Arg::Int(0, 16)],
        "k",
    ),
];

/// The statement spelled exactly `word`.
pub fn lookup(word: &str) -> Option<&'static Statement> {
    static BY_KEYWORD: std::sync::OnceLock<HashMap<&'static str, &'static Statement>> =
        std::sync::OnceLock::new();
    BY_KEYWORD
        .get_or_init(|| STATEMENTS.iter().map(|s| (s.keyword, s)).collect())
        .get(word)
        .copied()
}

/// The nearest statement keyword to `word`, if any is near.
pub fn nearest_statement(word: &str) -> Option<&'static str> {
    let keywords: Vec<&'static str> = STATEMENTS.iter().map(|s| s.keyword).collect();
    nearest_word(word, &keywords)
}

fn lower(s: &str) -> String {
    s.to_ascii_lowercase()
}

/// Levenshtein distance ignoring ASCII case.
fn edit_distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (lower(a).chars().collect(), lower(b).chars().collect());
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// The suggestion rule of scene-format.md over `candidates`: the same word
/// in another case; else the shortest candidate containing the word (words
/// of at least 4 letters: `exponent` → `specularExponent`); else the longest
/// candidate of at least 4 letters the word starts with (`spherepop` →
/// `sphere`); else the closest by edit distance, at most max(1, len/3).
pub fn nearest_word<'a>(word: &str, candidates: &[&'a str]) -> Option<&'a str> {
    let w = lower(word);
    let len = word.chars().count();
    if let Some(c) = candidates.iter().find(|c| lower(c) == w) {
        return Some(c);
    }
    if len >= 4 {
        let best = candidates
            .iter()
            .filter(|c| lower(c).contains(&w))
            .min_by_key(|c| c.len());
        if let Some(c) = best {
            return Some(c);
        }
    }
    let best = candidates
        .iter()
        .filter(|c| c.len() >= 4 && c.len() < word.len() && w.starts_with(&lower(c)))
        .max_by_key(|c| c.len());
    if let Some(c) = best {
        return Some(c);
    }
    let limit = (len / 3).max(1);
    let mut best: Option<(&'a str, usize)> = None;
    for c in candidates {
        // The distance is at least the difference of the lengths: a huge
        // word is never compared letter by letter.
        if c.chars().count().abs_diff(len) > limit {
            continue;
        }
        let d = edit_distance(word, c);
        if d <= limit && best.is_none_or(|(_, bd)| d < bd) {
            best = Some((c, d));
        }
    }
    best.map(|(c, _)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keywords_are_unique() {
        for (i, a) in STATEMENTS.iter().enumerate() {
            for b in &STATEMENTS[i + 1..] {
                assert_ne!(a.keyword, b.keyword);
                assert_ne!(a.op, b.op);
            }
        }
    }

    #[test]
    fn generic_shapes_are_their_keywords() {
        for s in STATEMENTS {
            if let Op::Shape(ShapeOp::Generic(shape)) = s.op {
                assert_eq!(shape.keyword(), s.keyword);
            }
        }
    }

    #[test]
    fn word_usage_lists_the_words() {
        for s in STATEMENTS {
            if let Some([Arg::Word(words)]) = s.args {
                assert_eq!(s.usage, words.join("|"), "{}", s.keyword);
            }
        }
    }

    #[test]
    fn scene_wide_statements_are_the_formats() {
        let wide: Vec<&str> = STATEMENTS
            .iter()
            .filter(|s| s.last_wins())
            .map(|s| s.keyword)
            .collect();
        for k in [
            "background",
            "shading",
            "camera",
            "cameraOrtho",
            "shadows",
            "shadowBias",
        ] {
            assert!(wide.contains(&k), "{k}");
        }
        for k in [
            "tessellation",
            "slide",
            "shadowReceiver",
            "light",
            "diffuse",
            "texture",
        ] {
            assert!(!wide.contains(&k), "{k}");
        }
    }

    #[test]
    fn parts_of_the_unit() {
        let part = |k: &str| lookup(k).map(Statement::part);
        assert_eq!(part("sphere"), Some(Part::Foundation));
        assert_eq!(part("tessellation"), Some(Part::Foundation));
        assert_eq!(part("reflectivity"), Some(Part::Textures));
        assert_eq!(part("textureWrap"), Some(Part::Textures));
        assert_eq!(part("shadowReceiver"), Some(Part::Shadows));
        assert_eq!(part("transparency"), Some(Part::RayTracer));
        assert_eq!(part("maxRecursionDepth"), Some(Part::RayTracer));
        assert_eq!(part("union"), Some(Part::Booleans));
        assert_eq!(part("cameraMove"), Some(Part::Retired));
    }

    #[test]
    fn bounds_as_the_errors_write_them() {
        assert_eq!(SPOT_CUTOFF.bound.to_string(), "in [0, 90] or 180");
        assert_eq!(VIEW_ANGLE.bound.to_string(), "in (0, 180)");
        assert_eq!(SHADOW_BIAS.bound.to_string(), ">= 0");
        assert!(SPOT_CUTOFF.bound.contains(180.0) && !SPOT_CUTOFF.bound.contains(91.0));
        assert!(!VIEW_ANGLE.bound.contains(0.0) && VIEW_ANGLE.bound.contains(179.9));
        assert!(REFLECTIVITY.bound.contains(1.0) && !REFLECTIVITY.bound.contains(-0.1));
    }

    #[test]
    fn suggestions_follow_the_format_order() {
        assert_eq!(nearest_statement("Sphere"), Some("sphere"));
        assert_eq!(nearest_statement("CUBE"), Some("cube"));
        assert_eq!(nearest_statement("exponent"), Some("specularExponent"));
        assert_eq!(nearest_statement("spherepop"), Some("sphere"));
        assert_eq!(nearest_statement("translat"), Some("translate"));
        assert_eq!(nearest_statement("rotat"), Some("rotate"));
        assert_eq!(nearest_statement("difuse"), Some("diffuse"));
        assert_eq!(nearest_statement("xyzzyplugh"), None);
        // 'extrude' is no keyword, and nothing is near it
        assert_eq!(nearest_statement("extrude"), None);
    }

    #[test]
    fn containment_prefers_the_shortest_keyword() {
        // "light" is itself a keyword; "ight" is contained in several: the shortest wins
        assert_eq!(nearest_statement("ight"), Some("light"));
    }

    #[test]
    fn edit_distance_by_hand() {
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("ABC", "abc"), 0);
        assert_eq!(edit_distance("", "abc"), 3);
    }
}
