//! The one table of SDL statements: each keyword with its argument
//! signature and usage text, and the nearest-keyword suggestion for a word
//! that is none of them.
//!
//! Takes a word; gives its [`Statement`] (what the reader's `build` module executes) or
//! a suggestion. Argument errors ("expected a number (argument 2 of
//! 'translate dx dy dz')") are written from this table, so a new statement
//! is one line here and one handler in `build.rs`. The suggestion rule is
//! scene-format.md's: the same word in another case, else a keyword
//! containing it, else one it starts with, else the closest by edit
//! distance (at most a third of the word).

/// What a statement does; `build.rs` matches on it exhaustively.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    Camera,
    CameraShape,
    CameraOrtho,
    Slide,
    Roll,
    Pitch,
    Yaw,
    CameraMove,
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
    Light,
    DirectionalLight,
    CameraLight,
    LightAmbient,
    LightDiffuse,
    LightSpecular,
    Spot,
    Attenuation,
    Ambient,
    Diffuse,
    Specular,
    Emissive,
    SpecularExponent,
    MaterialFace,
    DefaultMaterials,
    Reflectivity,
    Transparency,
    SpeedOfLight,
    SpecularFraction,
    SurfaceRoughness,
    Translate,
    Rotate,
    Scale,
    Push,
    Pop,
    IdentityAffine,
    Cube,
    Sphere,
    Cylinder,
    Cone,
    TaperedCylinder,
    Torus,
    Teapot,
    Square,
    Plane,
    Tetrahedron,
    Octahedron,
    Dodecahedron,
    Icosahedron,
    Buckyball,
    Diamond,
    Mesh,
    Union,
    Intersection,
    Difference,
    Def,
    Use,
    MakePixmap,
    Texture,
    Parameters,
    TextureMode,
    TextureFilter,
    TextureWrap,
    PerspectiveCorrect,
    EnvMap,
    BumpMap,
    Shadows,
    ShadowReceiver,
    ShadowBufferSize,
    ShadowBias,
    ShadowSoftness,
}

/// One argument of a fixed signature.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Arg {
    /// A number.
    Num,
    /// `T` or `F`.
    Bool,
    /// One of these words (case-sensitive); its index is the value.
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

use std::collections::HashMap;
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

pub const SHADING: &[&str] = &["flat", "gouraud", "phong"];
pub const SPECULAR_MODEL: &[&str] = &["blinn", "mirror"];
pub const DRAW_MODE: &[&str] = &["solid", "wire"];
pub const MATERIAL_FACE: &[&str] = &["front", "back", "both"];
pub const TEXTURE_MODE: &[&str] = &["replace", "modulate"];
pub const TEXTURE_FILTER: &[&str] = &["nearest", "linear", "mipmap"];
pub const TEXTURE_WRAP: &[&str] = &["repeat", "clamp"];
pub const SHADOWS: &[&str] = &["none", "projected", "buffer"];
pub const TEXTURE_FORMS: &[&str] = &["none", "image", "checker", "fakesphere"];

const F3: &[Arg] = &[F, F, F];
const F6: &[Arg] = &[F, F, F, F, F, F];

/// Every statement of scene-format.md.
pub const STATEMENTS: &[Statement] = &[
    // camera
    st(
        "camera",
        Op::Camera,
        &[F, F, F, F, F, F, F, F, F],
        "ex ey ez lx ly lz ux uy uz",
    ),
    st(
        "cameraShape",
        Op::CameraShape,
        F3,
        "viewAngle nearDist farDist",
    ),
    st(
        "cameraOrtho",
        Op::CameraOrtho,
        F6,
        "left right bottom top near far",
    ),
    st("slide", Op::Slide, F3, "du dv dn"),
    st("roll", Op::Roll, &[F], "degrees"),
    st("pitch", Op::Pitch, &[F], "degrees"),
    st("yaw", Op::Yaw, &[F], "degrees"),
    own("cameraMove", Op::CameraMove, ""),
    // scene-wide state
    st("background", Op::Background, F3, "r g b"),
    st("globalAmbient", Op::GlobalAmbient, F3, "r g b"),
    st("localViewer", Op::LocalViewer, &[B], "T|F"),
    st("twoSided", Op::TwoSided, &[B], "T|F"),
    st(
        "shading",
        Op::Shading,
        &[Arg::Word(SHADING)],
        "flat|gouraud|phong",
    ),
    st(
        "specularModel",
        Op::SpecularModel,
        &[Arg::Word(SPECULAR_MODEL)],
        "blinn|mirror",
    ),
    st(
        "drawMode",
        Op::DrawMode,
        &[Arg::Word(DRAW_MODE)],
        "solid|wire",
    ),
    st("cullBackFaces", Op::CullBackFaces, &[B], "T|F"),
    st("tessellation", Op::Tessellation, &[F, F], "slices stacks"),
    st("maxRecursionDepth", Op::MaxRecursionDepth, &[F], "n"),
    st("minReflectivity", Op::MinReflectivity, &[F], "f"),
    st("minTransparency", Op::MinTransparency, &[F], "f"),
    // lights
    st("light", Op::Light, F6, "x y z r g b"),
    st(
        "directionalLight",
        Op::DirectionalLight,
        F6,
        "dx dy dz r g b",
    ),
    st("cameraLight", Op::CameraLight, F3, "r g b"),
    st("lightAmbient", Op::LightAmbient, F3, "r g b"),
    st("lightDiffuse", Op::LightDiffuse, F3, "r g b"),
    st("lightSpecular", Op::LightSpecular, F3, "r g b"),
    st(
        "spot",
        Op::Spot,
        &[F, F, F, F, F],
        "dx dy dz cutoff exponent",
    ),
    st("attenuation", Op::Attenuation, F3, "kc kl kq"),
    // materials
    st("ambient", Op::Ambient, F3, "r g b"),
    st("diffuse", Op::Diffuse, F3, "r g b"),
    st("specular", Op::Specular, F3, "r g b"),
    st("emissive", Op::Emissive, F3, "r g b"),
    st("specularExponent", Op::SpecularExponent, &[F], "f"),
    st(
        "materialFace",
        Op::MaterialFace,
        &[Arg::Word(MATERIAL_FACE)],
        "front|back|both",
    ),
    st("defaultMaterials", Op::DefaultMaterials, &[], ""),
    st("reflectivity", Op::Reflectivity, &[F], "f"),
    st("transparency", Op::Transparency, &[F], "f"),
    st("speedOfLight", Op::SpeedOfLight, &[F], "f"),
    st("specularFraction", Op::SpecularFraction, &[F], "f"),
    st("surfaceRoughness", Op::SurfaceRoughness, &[F], "f"),
    // transformations
    st("translate", Op::Translate, F3, "dx dy dz"),
    st("rotate", Op::Rotate, &[F, F, F, F], "angle ux uy uz"),
    st("scale", Op::Scale, F3, "sx sy sz"),
    st("push", Op::Push, &[], ""),
    st("pop", Op::Pop, &[], ""),
    st("identityAffine", Op::IdentityAffine, &[], ""),
    // shapes
    st("cube", Op::Cube, &[], ""),
    st("sphere", Op::Sphere, &[], ""),
    st("cylinder", Op::Cylinder, &[], ""),
    st("cone", Op::Cone, &[], ""),
    st("taperedCylinder", Op::TaperedCylinder, &[F], "s"),
    st("torus", Op::Torus, &[], ""),
    st("teapot", Op::Teapot, &[], ""),
    st("square", Op::Square, &[], ""),
    st("plane", Op::Plane, &[], ""),
    st("tetrahedron", Op::Tetrahedron, &[], ""),
    st("octahedron", Op::Octahedron, &[], ""),
    st("dodecahedron", Op::Dodecahedron, &[], ""),
    st("icosahedron", Op::Icosahedron, &[], ""),
    st("buckyball", Op::Buckyball, &[], ""),
    st("diamond", Op::Diamond, &[], ""),
    st("mesh", Op::Mesh, &[S], "FILE"),
    st("union", Op::Union, &[], "A B"),
    st("intersection", Op::Intersection, &[], "A B"),
    st("difference", Op::Difference, &[], "A B"),
    own("def", Op::Def, "NAME { ... }"),
    st("use", Op::Use, &[S], "NAME"),
    // textures
    st("makePixmap", Op::MakePixmap, &[F, S], "i FILE"),
    own(
        "texture",
        Op::Texture,
        "none | image FILE | checker N r1 g1 b1 r2 g2 b2 | fakesphere | n",
    ),
    own("parameters", Op::Parameters, "k p1 ... pk"),
    st(
        "textureMode",
        Op::TextureMode,
        &[Arg::Word(TEXTURE_MODE)],
        "replace|modulate",
    ),
    st(
        "textureFilter",
        Op::TextureFilter,
        &[Arg::Word(TEXTURE_FILTER)],
        "nearest|linear|mipmap",
    ),
    st(
        "textureWrap",
        Op::TextureWrap,
        &[Arg::Word(TEXTURE_WRAP)],
        "repeat|clamp",
    ),
    st("perspectiveCorrect", Op::PerspectiveCorrect, &[B], "T|F"),
    st("envMap", Op::EnvMap, &[S], "FILE|none"),
    own("bumpMap", Op::BumpMap, "FILE strength | none"),
    // shadows
    st(
        "shadows",
        Op::Shadows,
        &[Arg::Word(SHADOWS)],
        "none|projected|buffer",
    ),
    st("shadowReceiver", Op::ShadowReceiver, &[], ""),
    st("shadowBufferSize", Op::ShadowBufferSize, &[F], "N"),
    st("shadowBias", Op::ShadowBias, &[F], "b"),
    st("shadowSoftness", Op::ShadowSoftness, &[F], "k"),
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
