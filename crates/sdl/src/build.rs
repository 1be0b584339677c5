//! The interpreter: tokens → [`Scene`], executing statements in file order.
//!
//! Takes the tokens of one scene file; gives the scene or the first error.
//! State, as scene-format.md defines it:
//! - the CT and its stack (`push`/`pop` save only the CT; post-multiplied,
//!   as `glTranslate/glRotate/glScale`), kept in f64;
//! - the current material (front and back, `materialFace` chooses which
//!   the material statements change), `parameters`, the ray-tracer fields
//!   and the texture state, copied into each shape when it is read;
//! - `tessellation` (current state, used when a shape is read);
//! - scene-wide statements (settings, camera, shadows): last one wins;
//! - `def NAME { … }` stores a token range, `use NAME` executes it there
//!   (at most 64 deep); an error inside names every `use` that led to it.
//!
//! Mesh files are read when their statement is, but their computed normals
//! depend on the scene-wide `shading`, so meshes are finished after the
//! last statement.

use std::collections::HashMap;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::{DMat4, DVec3, Vec2, Vec3};
use tiler_scene::shapes::{tessellate, GenericShape};
use tiler_scene::{
    BumpMap, CameraMove, Image, Light, Material, MaterialPair, Mesh, ProceduralKind,
    ProjectionSpec, RayTraceFields, Scene, ShadeModel, Shadows, Shape, TextureSource, Texturing,
};

use crate::lex::{parse_number, source_line, tokenize_at_most, Token};
use crate::limits::{describe_io_error, describe_kind, read_bounded, Limits};
use crate::mesh3vn::parse_3vn;
use crate::obj::parse_obj;
use crate::picture::load_picture;
use crate::polymesh::PolyMesh;
use crate::statements::{
    self, Arg, ArgRange, CameraOp, LightOp, MacroOp, MaterialOp, Op, SettingOp, ShadowOp, ShapeOp,
    Statement, TextureForm, TextureOp, TransformOp, TEXTURE_FORMS,
};
use crate::{Note, SdlError};

/// How deep `use` may nest.
pub const MAX_USE_DEPTH: usize = 64;

/// Errors are boxed inside the reader (they are rare and large).
type Result<T> = std::result::Result<T, Box<SdlError>>;

/// A generic shape's cached mesh: its keyword, the taper's bits and the
/// tessellation it really uses.
type MeshKey = (&'static str, u32, (u32, u32));

struct Def {
    name_tok: usize,
    body: Range<usize>,
}

/// A statement's fixed arguments: one value per argument (numbers; T = 1,
/// F = 0; a keyword's index; 0 for names) and the token it came from.
struct Args {
    stmt: usize,
    f: Vec<f64>,
    tok: Vec<usize>,
}

impl Args {
    /// A `T|F` argument.
    fn flag(&self, i: usize) -> bool {
        self.f[i] != 0.0
    }

    /// The index of a word argument's word in its list.
    fn word(&self, i: usize) -> usize {
        self.f[i] as usize
    }
}

/// The current texture: Hill's `texture -1` is resolved per shape, from
/// the `parameters` in effect then.
#[derive(Clone)]
enum TexSel {
    None,
    Source(TextureSource),
    HillChecker,
}

struct Reader<'a> {
    src: &'a [u8],
    file: &'a str,
    base_dir: &'a Path,
    toks: Vec<Token>,
    pos: usize,
    end: usize,
    uses: Vec<usize>,
    defs: HashMap<String, Def>,
    ct: DMat4,
    stack: Vec<DMat4>,
    material: MaterialPair,
    front: bool,
    back: bool,
    ray: RayTraceFields,
    params: Vec<f64>,
    texture: TexSel,
    texturing: Texturing,
    slices: u32,
    stacks: u32,
    receiver_next: bool,
    pixmaps: HashMap<i64, Arc<Image>>,
    images: HashMap<PathBuf, Arc<Image>>,
    polys: HashMap<PathBuf, Arc<PolyMesh>>,
    generic: HashMap<MeshKey, Arc<Mesh>>,
    limits: Limits,
    /// What the budgets count so far: statements executed, triangles,
    /// texels of pictures, bytes of files read.
    statements: u64,
    triangles: u64,
    texels: u64,
    file_bytes: u64,
    /// The last `shadows` and `shadowBufferSize` statements (for the
    /// shadow-map budget, checked after the last statement).
    shadow_stmt: Option<usize>,
    /// Each definition's expansion: words executed by one `use` of it, and
    /// whether every name it uses was defined when it was counted.
    expansion: HashMap<String, (u64, bool)>,
    /// Open booleans: the `union` token and how many objects it still needs.
    booleans: Vec<(usize, u32)>,
    scene: Scene,
    /// Shapes whose mesh is finished at the end: (shape index, file contents).
    unfinished: Vec<(usize, Arc<PolyMesh>)>,
}

/// Reads a whole scene.
pub fn read_scene(
    src: &[u8],
    file: &str,
    stem: &str,
    base_dir: &Path,
    limits: &Limits,
) -> Result<Scene> {
    let toks = tokenize_at_most(src, limits.tokens);
    let end = toks.len();
    let mut r = Reader {
        src,
        file,
        base_dir,
        toks,
        pos: 0,
        end,
        uses: Vec::new(),
        defs: HashMap::new(),
        ct: DMat4::IDENTITY,
        stack: Vec::new(),
        material: MaterialPair::default(),
        front: true,
        back: true,
        ray: RayTraceFields::default(),
        params: Vec::new(),
        texture: TexSel::None,
        texturing: Texturing::default(),
        slices: 32,
        stacks: 16,
        receiver_next: false,
        pixmaps: HashMap::new(),
        images: HashMap::new(),
        polys: HashMap::new(),
        generic: HashMap::new(),
        limits: *limits,
        statements: 0,
        triangles: 0,
        texels: 0,
        file_bytes: src.len() as u64,
        shadow_stmt: None,
        expansion: HashMap::new(),
        booleans: Vec::new(),
        scene: Scene {
            name: stem.to_string(),
            ..Scene::default()
        },
        unfinished: Vec::new(),
    };
    if end as u64 > limits.tokens {
        return Err(r.error(
            end - 1,
            format!(
                "the scene has more than {} words (the budget of tokens in a scene file)",
                limits.tokens
            ),
            "a smaller scene",
            "more words",
        ));
    }
    r.run(0..end)?;
    r.check_shadow_maps()?;
    if let Some(&(tok, _)) = r.booleans.last() {
        let kw = r.toks[tok].text.clone();
        return Err(r.error(
            tok,
            format!("'{kw}' needs two objects (shapes or booleans) after it; the file ended first"),
            "two objects",
            "end of file",
        ));
    }
    r.finish_meshes();
    Ok(r.scene)
}

/// How many shadow-buffer depth maps a light gets (as the renderer makes
/// them): none for a light that moves with the camera, one for a
/// directional light or a spotlight of at most 80°, six otherwise.
fn shadow_map_count(light: &Light) -> u64 {
    if light.moves_with_camera {
        0
    } else if light.is_directional() || (light.is_spot() && light.spot_cutoff <= 80.0) {
        1
    } else {
        6
    }
}

fn v3(f: &[f64]) -> Vec3 {
    Vec3::new(f[0] as f32, f[1] as f32, f[2] as f32)
}

fn d3(f: &[f64]) -> DVec3 {
    DVec3::new(f[0], f[1], f[2])
}

fn is_int(x: f64) -> bool {
    x == x.floor()
}

/// Finds `name` next to the scene, then in the working directory. It must
/// be a regular file (or a link to one); anything else is named.
fn resolve(base_dir: &Path, name: &str) -> std::result::Result<PathBuf, String> {
    let given = Path::new(name);
    let candidates = if given.is_absolute() || base_dir.as_os_str().is_empty() {
        vec![given.to_path_buf()]
    } else {
        vec![base_dir.join(given), given.to_path_buf()]
    };
    for path in &candidates {
        match std::fs::metadata(path) {
            Ok(meta) if meta.is_file() => return Ok(path.clone()),
            Ok(meta) => {
                return Err(format!(
                    "'{}' is {}, not a regular file",
                    path.display(),
                    describe_kind(&meta)
                ))
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(format!("'{}': {}", path.display(), describe_io_error(&e))),
        }
    }
    if candidates.len() == 1 {
        Err("no such file".into())
    } else {
        Err(format!(
            "no such file in '{}' nor in the working directory",
            base_dir.display()
        ))
    }
}

impl Reader<'_> {
    // ----------------------------------------------------------- errors

    fn error(
        &self,
        tok: usize,
        message: impl Into<String>,
        expected: impl Into<String>,
        found: impl Into<String>,
    ) -> Box<SdlError> {
        let t = &self.toks[tok];
        let mut e = SdlError::new(self.file, t.line, t.col, message);
        e.expected = expected.into();
        e.found = crate::limits::shorten(&found.into()).into_owned();
        e.source_line = source_line(self.src, t.line);
        e.width = t.width();
        for &u in self.uses.iter().rev() {
            let ut = &self.toks[u];
            let name = self.toks.get(u + 1).map_or("", |t| t.text.as_str());
            e.notes.push(Note {
                file: self.file.to_string(),
                line: ut.line,
                column: ut.col,
                message: format!("expanded from 'use {name}' here"),
            });
        }
        Box::new(e)
    }

    /// An error about the value of token `tok` (found = its text).
    fn bad(
        &self,
        tok: usize,
        message: impl Into<String>,
        expected: impl Into<String>,
    ) -> Box<SdlError> {
        let found = self.toks[tok].text.clone();
        self.error(tok, message, expected, found)
    }

    fn kw(&self, stmt: usize) -> &str {
        &self.toks[stmt].text
    }

    // ----------------------------------------------------------- tokens

    /// The next token of the statement at `stmt`, or an error naming `what`.
    fn next_tok(&mut self, stmt: usize, what: &str) -> Result<usize> {
        self.next_tok_lazy(stmt, || what.to_string())
    }

    /// As [`Self::next_tok`], with `what` made only for the error (the
    /// statements of a long expansion are read without formatting).
    fn next_tok_lazy(&mut self, stmt: usize, what: impl FnOnce() -> String) -> Result<usize> {
        if self.pos >= self.end {
            let what = what();
            let place = if self.uses.is_empty() {
                "end of file"
            } else {
                "end of the definition"
            };
            let kw = self.kw(stmt).to_string();
            return Err(self.error(
                stmt,
                format!("'{kw}': missing {what} at {place}"),
                what,
                place,
            ));
        }
        self.pos += 1;
        Ok(self.pos - 1)
    }

    fn want_number(&mut self, stmt: usize, usage: &str, argno: usize) -> Result<(f64, usize)> {
        let what = |kw: &str| {
            if usage.is_empty() {
                format!("a number (argument {argno} of '{kw}')")
            } else {
                format!("a number (argument {argno} of '{kw} {usage}')")
            }
        };
        let kw = self.kw(stmt).to_string();
        let t = self.next_tok_lazy(stmt, || what(&kw))?;
        let parsed = parse_number(&self.toks[t].text);
        if let Some(x) = parsed.filter(|x| x.is_finite()) {
            return Ok((x, t));
        }
        let what = what(self.kw(stmt));
        match parsed {
            Some(x) if x.is_finite() => Ok((x, t)),
            Some(_) => {
                let text = self.toks[t].text.clone();
                Err(self.bad(
                    t,
                    format!(
                        "expected {what}, got '{text}', which is too large to be a finite number"
                    ),
                    what,
                ))
            }
            None => {
                let text = self.toks[t].text.clone();
                Err(self.bad(t, format!("expected {what}, got '{text}'"), what))
            }
        }
    }

    fn want_int(
        &mut self,
        stmt: usize,
        usage: &str,
        argno: usize,
        lo: i64,
        hi: i64,
    ) -> Result<i64> {
        let (x, t) = self.want_number(stmt, usage, argno)?;
        self.check_int(stmt, t, x, argno, lo, hi)
    }

    fn check_int(
        &self,
        stmt: usize,
        t: usize,
        x: f64,
        argno: usize,
        lo: i64,
        hi: i64,
    ) -> Result<i64> {
        if !is_int(x) || x < lo as f64 || x > hi as f64 {
            let kw = self.kw(stmt);
            let expected = format!("an integer in [{lo}, {hi}]");
            return Err(self.bad(
                t,
                format!(
                    "'{kw}': argument {argno} must be {expected}, got '{}'",
                    self.toks[t].text
                ),
                expected,
            ));
        }
        Ok(x as i64)
    }

    // ------------------------------------------------------- statements

    fn run(&mut self, range: Range<usize>) -> Result<()> {
        let saved = (self.pos, self.end);
        self.pos = range.start;
        self.end = range.end;
        while self.pos < self.end {
            let t = self.pos;
            self.pos += 1;
            self.statements += 1;
            if self.statements > self.limits.statements {
                return Err(self.error(
                    t,
                    format!(
                        "the scene executes more than {} statements (the budget; each 'use' runs \
                         its definition's statements again)",
                        self.limits.statements
                    ),
                    "fewer statements",
                    "one more statement",
                ));
            }
            let statement = self.statement(t)?;
            let args = self.read_args(t, statement)?;
            self.execute(statement, args)?;
        }
        (self.pos, self.end) = saved;
        Ok(())
    }

    fn statement(&self, t: usize) -> Result<&'static Statement> {
        let text = &self.toks[t].text;
        if let Some(s) = statements::lookup(text) {
            return Ok(s);
        }
        let expected = "a statement keyword";
        if parse_number(text).is_some() {
            return Err(self.bad(
                t,
                format!(
                    "expected a statement keyword, got the number '{text}' (too many arguments?)"
                ),
                expected,
            ));
        }
        if text == "{" || text == "}" {
            return Err(self.bad(
                t,
                format!("unexpected '{text}' (braces belong to 'def NAME {{ ... }}')"),
                expected,
            ));
        }
        let message = match statements::nearest_statement(text) {
            Some(s) => format!("unknown statement '{text}' (did you mean '{s}'?)"),
            None => format!("unknown statement '{text}'"),
        };
        Err(self.bad(t, message, expected))
    }

    fn read_args(&mut self, stmt: usize, st: &Statement) -> Result<Args> {
        let mut args = Args {
            stmt,
            f: Vec::new(),
            tok: Vec::new(),
        };
        let Some(sig) = st.args else {
            return Ok(args);
        };
        args.f.reserve_exact(sig.len());
        args.tok.reserve_exact(sig.len());
        for (i, arg) in sig.iter().enumerate() {
            let argno = i + 1;
            let of = || format!("argument {argno} of '{} {}'", st.keyword, st.usage);
            let (value, tok) = match arg {
                Arg::Num | Arg::Int(..) => self.want_number(stmt, st.usage, argno)?,
                Arg::Bool => {
                    let what = || format!("T or F ({})", of());
                    let t = self.next_tok_lazy(stmt, what)?;
                    match self.toks[t].text.as_str() {
                        "T" => (1.0, t),
                        "F" => (0.0, t),
                        other => {
                            let what = what();
                            let m = format!("expected T or F for '{}', got '{other}'", st.keyword);
                            return Err(self.bad(t, m, what));
                        }
                    }
                }
                Arg::Word(list) => {
                    let what = || format!("one of {} ({})", list.join("|"), of());
                    let t = self.next_tok_lazy(stmt, what)?;
                    let text = &self.toks[t].text;
                    match list.iter().position(|w| w == text) {
                        Some(k) => (k as f64, t),
                        None => {
                            let what = what();
                            let hint = statements::nearest_word(text, list)
                                .map(|s| format!(" (did you mean '{s}'?)"))
                                .unwrap_or_default();
                            let m = format!(
                                "'{}': expected one of {}, got '{text}'{hint}",
                                st.keyword,
                                list.join("|")
                            );
                            return Err(self.bad(t, m, what));
                        }
                    }
                }
                Arg::Name => {
                    let what = || {
                        if st.op == Op::Macro(MacroOp::Use) {
                            format!("a macro name ({})", of())
                        } else {
                            format!("a file name ({})", of())
                        }
                    };
                    let t = self.next_tok_lazy(stmt, what)?;
                    let text = &self.toks[t].text;
                    if text == "{" || text == "}" {
                        let what = what();
                        let m = format!("expected {what}, got '{text}'");
                        return Err(self.bad(t, m, what));
                    }
                    (0.0, t)
                }
            };
            args.f.push(value);
            args.tok.push(tok);
        }
        for (i, arg) in sig.iter().enumerate() {
            if let Arg::Int(lo, hi) = *arg {
                self.check_int(stmt, args.tok[i], args.f[i], i + 1, lo, hi)?;
            }
        }
        Ok(args)
    }

    /// Runs one statement, in the function of its group.
    fn execute(&mut self, st: &Statement, a: Args) -> Result<()> {
        match st.op {
            Op::Camera(op) => self.camera(op, &a),
            Op::Setting(op) => self.setting(op, &a),
            Op::Light(op) => self.light_statement(op, &a),
            Op::Material(op) => self.material_statement(op, &a),
            Op::Transform(op) => self.transform(op, &a),
            Op::Shape(op) => self.shape(op, &a),
            Op::Macro(MacroOp::Def) => self.def(a.stmt),
            Op::Macro(MacroOp::Use) => self.use_macro(&a),
            Op::Texture(op) => self.texture_statement(op, &a),
            Op::Shadow(op) => self.shadow(op, &a),
        }
    }

    /// A number argument within its range of the statement table.
    fn check_range(&self, a: &Args, i: usize, range: &ArgRange) -> Result<()> {
        if range.bound.contains(a.f[i]) {
            return Ok(());
        }
        let ArgRange {
            subject,
            noun,
            bound,
            note,
        } = range;
        let text = &self.toks[a.tok[i]].text;
        Err(self.bad(
            a.tok[i],
            format!("{subject} must be {bound}{note}, got '{text}'"),
            format!("{noun} {bound}"),
        ))
    }

    // ---------------------------------------------------------- camera

    fn camera(&mut self, op: CameraOp, a: &Args) -> Result<()> {
        let f = &a.f;
        match op {
            CameraOp::Set => {
                let (eye, look, up) = (d3(&f[0..3]), d3(&f[3..6]), d3(&f[6..9]));
                if (eye - look).length() == 0.0 || up.cross(eye - look).length() == 0.0 {
                    return Err(self.error(
                        a.stmt,
                        "camera: eye equals look, or up is parallel to the view direction",
                        "eye ≠ look and up not parallel to eye − look",
                        "a degenerate camera",
                    ));
                }
                self.scene.camera.set = Some((eye, look, up));
                self.scene.camera.moves.clear();
            }
            CameraOp::Shape => {
                self.check_range(a, 0, &statements::VIEW_ANGLE)?;
                if !(f[1] > 0.0 && f[2] > f[1]) {
                    return Err(self.bad(
                        a.tok[1],
                        format!(
                            "cameraShape: need 0 < nearDist < farDist, got {} and {}",
                            f[1], f[2]
                        ),
                        "0 < nearDist < farDist",
                    ));
                }
                self.scene.camera.projection = ProjectionSpec::Perspective {
                    view_angle: f[0],
                    near_far: Some((f[1], f[2])),
                };
            }
            CameraOp::Ortho => {
                if f[0] == f[1] || f[2] == f[3] || f[4] == f[5] {
                    return Err(self.error(
                        a.stmt,
                        "cameraOrtho: need left != right, bottom != top, near != far (glOrtho)",
                        "left ≠ right, bottom ≠ top, near ≠ far",
                        "an empty view volume",
                    ));
                }
                self.scene.camera.projection = ProjectionSpec::Ortho {
                    left: f[0],
                    right: f[1],
                    bottom: f[2],
                    top: f[3],
                    near: f[4],
                    far: f[5],
                };
            }
            CameraOp::Slide => self
                .scene
                .camera
                .moves
                .push(CameraMove::Slide(f[0], f[1], f[2])),
            CameraOp::Roll => self.scene.camera.moves.push(CameraMove::Roll(f[0])),
            CameraOp::Pitch => self.scene.camera.moves.push(CameraMove::Pitch(f[0])),
            CameraOp::Yaw => self.scene.camera.moves.push(CameraMove::Yaw(f[0])),
            CameraOp::Move => {
                return Err(self.bad(
                    a.stmt,
                    "'cameraMove' was replaced by the statements 'slide du dv dn', 'roll deg', \
                     'pitch deg' and 'yaw deg'",
                    "slide, roll, pitch or yaw",
                ))
            }
        }
        Ok(())
    }

    // ------------------------------------------------ scene-wide state

    fn setting(&mut self, op: SettingOp, a: &Args) -> Result<()> {
        let f = &a.f;
        let s = &mut self.scene.settings;
        match op {
            SettingOp::Background => s.background = v3(f),
            SettingOp::GlobalAmbient => s.global_ambient = v3(f),
            SettingOp::LocalViewer => s.local_viewer = a.flag(0),
            SettingOp::TwoSided => s.two_sided = a.flag(0),
            SettingOp::Shading => s.shade_model = statements::SHADING.nth(a.word(0)),
            SettingOp::SpecularModel => {
                s.specular_model = statements::SPECULAR_MODEL.nth(a.word(0))
            }
            SettingOp::DrawMode => s.draw_mode = statements::DRAW_MODE.nth(a.word(0)),
            SettingOp::CullBackFaces => s.cull_back_faces = a.flag(0),
            SettingOp::Tessellation => (self.slices, self.stacks) = (f[0] as u32, f[1] as u32),
            SettingOp::MaxRecursionDepth => s.max_recursion_depth = f[0] as i32,
            SettingOp::MinReflectivity => s.min_reflectivity = f[0] as f32,
            SettingOp::MinTransparency => s.min_transparency = f[0] as f32,
        }
        Ok(())
    }

    // ---------------------------------------------------------- lights

    fn light_statement(&mut self, op: LightOp, a: &Args) -> Result<()> {
        let f = &a.f;
        match op {
            LightOp::Point => {
                let light = Light::point(v3(&f[0..3]), v3(&f[3..6]));
                self.scene.lights.push(light);
            }
            LightOp::Directional => {
                if f[0..3].iter().all(|&x| x == 0.0) {
                    return Err(self.bad(
                        a.tok[0],
                        "directionalLight: the direction is the zero vector",
                        "a nonzero direction",
                    ));
                }
                let light = Light::directional(v3(&f[0..3]), v3(&f[3..6]));
                self.scene.lights.push(light);
            }
            LightOp::AtCamera => self.scene.lights.push(Light::at_camera(v3(f))),
            LightOp::Ambient => self.light(a)?.ambient = v3(f),
            LightOp::Diffuse => self.light(a)?.diffuse = v3(f),
            LightOp::Specular => self.light(a)?.specular = v3(f),
            LightOp::Spot => self.spot(a)?,
            LightOp::Attenuation => {
                for i in 0..3 {
                    self.check_range(a, i, &statements::ATTENUATION)?;
                }
                if f.iter().all(|&x| x == 0.0) {
                    return Err(self.error(
                        a.stmt,
                        "attenuation: all coefficients are zero",
                        "kc, kl, kq not all zero",
                        "0 0 0",
                    ));
                }
                self.light(a)?.attenuation = [f[0] as f32, f[1] as f32, f[2] as f32];
            }
        }
        Ok(())
    }

    /// `spot dx dy dz cutoff exponent`: the most recent light, a point
    /// light, becomes a spotlight.
    fn spot(&mut self, a: &Args) -> Result<()> {
        let f = &a.f;
        if self.light(a)?.is_directional() {
            return Err(self.error(
                a.stmt,
                "spot: the most recent light is a directionalLight; spotlights must be point \
                 lights",
                "a preceding light or cameraLight",
                "a directionalLight",
            ));
        }
        self.check_range(a, 3, &statements::SPOT_CUTOFF)?;
        self.check_range(a, 4, &statements::SPOT_EXPONENT)?;
        if f[0..3].iter().all(|&x| x == 0.0) {
            return Err(self.bad(
                a.tok[0],
                "spot: the direction is the zero vector",
                "a nonzero direction",
            ));
        }
        let light = self.light(a)?;
        light.spot_direction = v3(&f[0..3]);
        light.spot_cutoff = f[3] as f32;
        light.spot_exponent = f[4] as f32;
        Ok(())
    }

    // -------------------------------------------------------- materials

    fn material_statement(&mut self, op: MaterialOp, a: &Args) -> Result<()> {
        let f = &a.f;
        match op {
            MaterialOp::Ambient => self.set_material(|m| m.ambient = v3(f)),
            MaterialOp::Diffuse => self.set_material(|m| m.diffuse = v3(f)),
            MaterialOp::Specular => self.set_material(|m| m.specular = v3(f)),
            MaterialOp::Emissive => self.set_material(|m| m.emission = v3(f)),
            MaterialOp::SpecularExponent => {
                self.check_range(a, 0, &statements::SPECULAR_EXPONENT)?;
                self.set_material(|m| m.shininess = f[0] as f32);
            }
            MaterialOp::Face => (self.front, self.back) = statements::MATERIAL_FACE.nth(a.word(0)),
            MaterialOp::Defaults => {
                self.material = MaterialPair::default();
                self.params.clear();
                self.ray = RayTraceFields::default();
            }
            MaterialOp::Reflectivity => {
                self.check_range(a, 0, &statements::REFLECTIVITY)?;
                self.ray.reflectivity = f[0] as f32;
            }
            MaterialOp::Transparency => self.ray.transparency = f[0] as f32,
            MaterialOp::SpeedOfLight => self.ray.speed_of_light = f[0] as f32,
            MaterialOp::SpecularFraction => self.ray.specular_fraction = f[0] as f32,
            MaterialOp::SurfaceRoughness => self.ray.surface_roughness = f[0] as f32,
        }
        Ok(())
    }

    // -------------------------------------------------- transformations

    fn transform(&mut self, op: TransformOp, a: &Args) -> Result<()> {
        let f = &a.f;
        match op {
            TransformOp::Translate => self.ct *= DMat4::from_translation(d3(f)),
            TransformOp::Rotate => {
                let axis = d3(&f[1..4]);
                if axis == DVec3::ZERO {
                    return Err(self.bad(
                        a.tok[1],
                        "rotate: the axis is the zero vector",
                        "a nonzero axis",
                    ));
                }
                self.ct *= DMat4::from_axis_angle(axis.normalize(), f[0].to_radians());
            }
            TransformOp::Scale => {
                if let Some(i) = (0..3).find(|&i| f[i] == 0.0) {
                    return Err(self.bad(
                        a.tok[i],
                        "scale: a zero factor makes the transformation singular",
                        "a nonzero factor",
                    ));
                }
                self.ct *= DMat4::from_scale(d3(f));
            }
            TransformOp::Push => self.stack.push(self.ct),
            TransformOp::Pop => match self.stack.pop() {
                Some(m) => self.ct = m,
                None => {
                    return Err(self.error(
                        a.stmt,
                        "pop without a matching push (the stack holds only the current \
                         transformation)",
                        "a preceding push",
                        "pop",
                    ))
                }
            },
            TransformOp::Identity => self.ct = DMat4::IDENTITY,
        }
        Ok(())
    }

    // ---------------------------------------------------------- shapes

    fn shape(&mut self, op: ShapeOp, a: &Args) -> Result<()> {
        match op {
            ShapeOp::Generic(shape) => self.generic(a, shape),
            ShapeOp::TaperedCylinder => {
                self.check_range(a, 0, &statements::TOP_RADIUS)?;
                self.generic(a, GenericShape::TaperedCylinder(a.f[0] as f32))
            }
            ShapeOp::Mesh => self.mesh(a),
            ShapeOp::Union => {
                self.booleans.push((a.stmt, 2));
                Ok(())
            }
            ShapeOp::Intersection | ShapeOp::Difference => {
                let kw = self.kw(a.stmt).to_string();
                Err(self.bad(
                    a.stmt,
                    format!(
                        "'{kw}' (constructive solid geometry) is not supported yet: only 'union' \
                         is drawn, as both objects"
                    ),
                    "a supported statement",
                ))
            }
        }
    }

    // -------------------------------------------------------- textures

    fn texture_statement(&mut self, op: TextureOp, a: &Args) -> Result<()> {
        let t = &mut self.texturing;
        match op {
            TextureOp::MakePixmap => {
                let image = self.picture(a.tok[1])?;
                self.pixmaps.insert(a.f[0] as i64, image);
            }
            TextureOp::Select => self.texture(a.stmt)?,
            TextureOp::Parameters => {
                let usage = "k p1 ... pk";
                let (lo, hi) = statements::PARAMETER_COUNT;
                let k = self.want_int(a.stmt, usage, 1, lo, hi)?;
                let mut params = Vec::with_capacity(k as usize);
                for i in 0..k as usize {
                    params.push(self.want_number(a.stmt, usage, i + 2)?.0);
                }
                self.params = params;
            }
            TextureOp::Mode => t.mode = statements::TEXTURE_MODE.nth(a.word(0)),
            TextureOp::Filter => t.filter = statements::TEXTURE_FILTER.nth(a.word(0)),
            TextureOp::Wrap => t.wrap = statements::TEXTURE_WRAP.nth(a.word(0)),
            TextureOp::PerspectiveCorrect => t.perspective_correct = a.flag(0),
            TextureOp::EnvMap => {
                self.texturing.env_map = if self.toks[a.tok[0]].text == "none" {
                    None
                } else {
                    Some(self.picture(a.tok[0])?)
                };
            }
            TextureOp::BumpMap => {
                let t = self.next_tok(a.stmt, "a file name or none (bumpMap FILE strength)")?;
                self.texturing.bump_map = if self.toks[t].text == "none" {
                    None
                } else {
                    let image = self.picture(t)?;
                    let strength = self.want_number(a.stmt, "FILE strength", 2)?.0 as f32;
                    Some(BumpMap { image, strength })
                };
            }
        }
        Ok(())
    }

    // --------------------------------------------------------- shadows

    fn shadow(&mut self, op: ShadowOp, a: &Args) -> Result<()> {
        let s = &mut self.scene.settings;
        match op {
            ShadowOp::Shadows => {
                self.shadow_stmt = Some(a.stmt);
                s.shadows = statements::SHADOWS.nth(a.word(0));
            }
            ShadowOp::Receiver => self.receiver_next = true,
            ShadowOp::BufferSize => {
                s.shadow_buffer_size = a.f[0] as u32;
                self.shadow_stmt = Some(a.stmt);
            }
            ShadowOp::Bias => {
                self.check_range(a, 0, &statements::SHADOW_BIAS)?;
                self.scene.settings.shadow_bias = a.f[0] as f32;
            }
            ShadowOp::Softness => s.shadow_softness = a.f[0] as u32,
        }
        Ok(())
    }

    fn light(&mut self, a: &Args) -> Result<&mut Light> {
        if self.scene.lights.is_empty() {
            let kw = self.kw(a.stmt).to_string();
            return Err(self.error(
                a.stmt,
                format!("'{kw}' needs a preceding light, directionalLight or cameraLight"),
                "a preceding light",
                "no light",
            ));
        }
        Ok(self.scene.lights.last_mut().expect("checked above"))
    }

    fn set_material(&mut self, change: impl Fn(&mut Material)) {
        if self.front {
            change(&mut self.material.front);
        }
        if self.back {
            change(&mut self.material.back);
        }
    }

    // ------------------------------------------------------ def and use

    fn def(&mut self, stmt: usize) -> Result<()> {
        let name_tok = self.next_tok(stmt, "a name (def NAME { ... })")?;
        let name = self.toks[name_tok].text.clone();
        let mut chars = name.chars();
        let ok = chars.next().is_some_and(|c| c.is_ascii_alphabetic())
            && chars.all(|c| c.is_ascii_alphanumeric() || c == '.' || c == '_');
        let expected = "a name: a letter, then letters, digits, '.' or '_'";
        if !ok {
            return Err(self.bad(
                name_tok,
                format!("def: '{name}' is not a name (a letter, then letters, digits, '.' or '_')"),
                expected,
            ));
        }
        if statements::lookup(&name).is_some() {
            return Err(self.bad(
                name_tok,
                format!("def: '{name}' is a keyword and cannot be a name"),
                expected,
            ));
        }
        if let Some(old) = self.defs.get(&name) {
            let o = &self.toks[old.name_tok];
            let (line, col) = (o.line, o.col);
            let mut e = self.bad(
                name_tok,
                format!(
                    "def {name}: already defined at {}:{line}:{col} (redefinition is an error)",
                    self.file
                ),
                "a new name",
            );
            e.notes.insert(
                0,
                Note {
                    file: self.file.to_string(),
                    line,
                    column: col,
                    message: format!("'{name}' was first defined here"),
                },
            );
            return Err(e);
        }
        let brace = self.next_tok(stmt, "'{'")?;
        if self.toks[brace].text != "{" {
            let found = self.toks[brace].text.clone();
            return Err(self.bad(
                brace,
                format!("def {name}: expected '{{', got '{found}'"),
                "'{'",
            ));
        }
        let start = self.pos;
        while self.pos < self.end && self.toks[self.pos].text != "}" {
            if self.toks[self.pos].text == "{" {
                return Err(self.bad(
                    self.pos,
                    format!(
                        "def {name}: '{{' inside its body (braces do not nest: the body ends \
                         at the first '}}')"
                    ),
                    "'}'",
                ));
            }
            self.pos += 1;
        }
        if self.pos >= self.end {
            let place = if self.uses.is_empty() {
                "end of file"
            } else {
                "end of the definition"
            };
            return Err(self.error(
                brace,
                format!("def {name}: no '}}' closes this '{{' (the {place} came first)"),
                "'}'",
                place,
            ));
        }
        let body = start..self.pos;
        self.pos += 1; // the '}'
        self.defs.insert(name, Def { name_tok, body });
        Ok(())
    }

    fn use_macro(&mut self, a: &Args) -> Result<()> {
        let name_tok = a.tok[0];
        let name = self.toks[name_tok].text.clone();
        let Some(def) = self.defs.get(&name) else {
            let names: Vec<&str> = self.defs.keys().map(String::as_str).collect();
            let hint = match statements::nearest_word(&name, &names) {
                Some(s) => format!(" (did you mean '{s}'?)"),
                None => String::new(),
            };
            return Err(self.bad(
                name_tok,
                format!("use: no definition named '{name}' before this use{hint}"),
                "the name of a preceding def",
            ));
        };
        if self.uses.len() >= MAX_USE_DEPTH {
            return Err(self.bad(
                a.stmt,
                format!(
                    "use {name}: more than {MAX_USE_DEPTH} nested uses (a definition that uses \
                     itself?)"
                ),
                format!("at most {MAX_USE_DEPTH} nested uses"),
            ));
        }
        let body = def.body.clone();
        let words = self.expansion_words(&name);
        if self.statements.saturating_add(words) > self.limits.statements {
            return Err(self.bad(
                a.stmt,
                format!(
                    "use {name}: its expansion runs {} words, more than the budget of {} \
                     statements a scene executes (each 'use' runs its definition's statements \
                     again)",
                    if words == u64::MAX {
                        "more than 2^64".to_string()
                    } else {
                        words.to_string()
                    },
                    self.limits.statements
                ),
                format!("at most {} statements", self.limits.statements),
            ));
        }
        self.uses.push(a.stmt);
        self.run(body)?;
        self.uses.pop();
        Ok(())
    }

    /// How many words one `use name` runs: the words of its body, each
    /// `use` in it replaced by that definition's expansion (an upper bound
    /// of the statements it executes; every statement has a word).
    /// Counted without recursion (a chain of a million definitions is
    /// fine) and remembered once every name in it is defined; a definition
    /// that uses itself counts once (the nesting limit stops it).
    fn expansion_words(&mut self, name: &str) -> u64 {
        struct Frame {
            name: String,
            at: usize,
            end: usize,
            words: u64,
            complete: bool,
        }
        let frame = |r: &Self, name: &str| {
            let body = &r.defs[name].body;
            Frame {
                name: name.to_string(),
                at: body.start,
                end: body.end,
                words: body.len() as u64,
                complete: true,
            }
        };
        if let Some(&(words, true)) = self.expansion.get(name) {
            return words;
        }
        let mut stack = vec![frame(self, name)];
        loop {
            let top = stack.last_mut().expect("not empty");
            if top.at >= top.end {
                let done = stack.pop().expect("not empty");
                self.expansion
                    .insert(done.name.clone(), (done.words, done.complete));
                match stack.last_mut() {
                    Some(parent) => {
                        parent.words = parent.words.saturating_add(done.words);
                        parent.complete &= done.complete;
                        continue;
                    }
                    None => return done.words,
                }
            }
            let i = top.at;
            top.at += 1;
            if self.toks[i].text != "use" || i + 1 >= top.end {
                continue;
            }
            let child = &self.toks[i + 1].text;
            if stack.iter().any(|f| &f.name == child) || !self.defs.contains_key(child) {
                stack.last_mut().expect("not empty").complete = false;
                continue;
            }
            if let Some(&(words, true)) = self.expansion.get(child) {
                let top = stack.last_mut().expect("not empty");
                top.words = top.words.saturating_add(words);
                continue;
            }
            let child = child.clone();
            let f = frame(self, &child);
            stack.push(f);
        }
    }

    // ----------------------------------------------------------- files

    fn resolve(&self, tok: usize, kind: &str) -> Result<PathBuf> {
        let name = &self.toks[tok].text;
        resolve(self.base_dir, name).map_err(|why| {
            self.bad(
                tok,
                format!("cannot open {kind} '{name}': {why}"),
                format!("an existing {kind}"),
            )
        })
    }

    fn picture(&mut self, tok: usize) -> Result<Arc<Image>> {
        let path = self.resolve(tok, "picture")?;
        if let Some(im) = self.images.get(&path) {
            return Ok(im.clone());
        }
        let name = self.toks[tok].text.clone();
        let left = self.limits.texels - self.texels;
        let image = load_picture(&path, &name, left).map_err(|why| {
            self.bad(
                tok,
                format!("cannot read picture '{}': {why}", path.display()),
                "a PNG, JPEG, BMP or PPM picture",
            )
        })?;
        self.texels += u64::from(image.width) * u64::from(image.height);
        let image = Arc::new(image);
        self.scene.files_read.push(path.clone());
        self.images.insert(path, image.clone());
        Ok(image)
    }

    fn mesh(&mut self, a: &Args) -> Result<()> {
        let tok = a.tok[0];
        let path = self.resolve(tok, "mesh file")?;
        let poly = match self.polys.get(&path) {
            Some(p) => p.clone(),
            None => {
                let cannot = |why: String| {
                    self.bad(
                        tok,
                        format!("cannot read mesh file '{}': {why}", path.display()),
                        "an OBJ or .3vn mesh",
                    )
                };
                let left = self.limits.file_bytes.saturating_sub(self.file_bytes);
                let bytes = read_bounded(&path, left, true).map_err(cannot)?;
                let text = String::from_utf8_lossy(&bytes);
                let is_obj = path
                    .extension()
                    .is_some_and(|e| e.eq_ignore_ascii_case("obj"));
                let parsed = if is_obj {
                    parse_obj(&text)
                } else {
                    parse_3vn(&text)
                };
                let poly = Arc::new(
                    parsed.map_err(|why| cannot(crate::limits::shorten(&why).into_owned()))?,
                );
                self.file_bytes += bytes.len() as u64;
                self.scene.files_read.push(path.clone());
                self.polys.insert(path, poly.clone());
                poly
            }
        };
        self.count_triangles(a.stmt, poly.triangle_count())?;
        let name = format!("mesh {}", self.toks[tok].text);
        self.add_shape(a.stmt, name, Arc::new(Mesh::default()), false, None)?;
        self.unfinished.push((self.scene.shapes.len() - 1, poly));
        Ok(())
    }

    fn finish_meshes(&mut self) {
        let flat = self.scene.settings.shade_model == ShadeModel::Flat;
        let mut done: HashMap<*const PolyMesh, Arc<Mesh>> = HashMap::new();
        for (i, poly) in std::mem::take(&mut self.unfinished) {
            let mesh = done
                .entry(Arc::as_ptr(&poly))
                .or_insert_with(|| Arc::new(poly.to_mesh(flat)))
                .clone();
            self.scene.shapes[i].mesh = mesh;
        }
    }

    // ---------------------------------------------------------- shapes

    fn generic(&mut self, a: &Args, shape: GenericShape) -> Result<()> {
        let taper = match shape {
            GenericShape::TaperedCylinder(s) => s.to_bits(),
            _ => 0,
        };
        self.count_triangles(a.stmt, shape.triangle_bound(self.slices, self.stacks))?;
        let key = (
            shape.keyword(),
            taper,
            shape.tessellation_key(self.slices, self.stacks),
        );
        let mesh = match self.generic.get(&key) {
            Some(m) => m.clone(),
            None => {
                let m = Arc::new(tessellate(shape, self.slices, self.stacks));
                self.generic.insert(key, m.clone());
                m
            }
        };
        let name = match shape {
            GenericShape::TaperedCylinder(_) => {
                format!("taperedCylinder {}", self.toks[a.tok[0]].text)
            }
            _ => shape.keyword().to_string(),
        };
        let square = matches!(shape, GenericShape::Square).then_some(());
        self.add_shape(a.stmt, name, mesh, shape == GenericShape::Plane, square)
    }

    /// Adds a shape's triangles to the budget, or refuses the shape (also
    /// when it is one shape more than the budget of shapes).
    fn count_triangles(&mut self, stmt: usize, triangles: u64) -> Result<()> {
        if self.scene.shapes.len() as u64 >= self.limits.shapes {
            let kw = self.kw(stmt).to_string();
            return Err(self.error(
                stmt,
                format!(
                    "'{kw}' is one shape more than the budget of {} shapes (raise it with \
                     --max-shapes)",
                    self.limits.shapes
                ),
                format!("at most {} shapes", self.limits.shapes),
                "one more shape",
            ));
        }
        let total = self.triangles.saturating_add(triangles);
        if total > self.limits.triangles {
            let kw = self.kw(stmt).to_string();
            return Err(self.error(
                stmt,
                format!(
                    "'{kw}' makes {triangles} triangles, {total} in the scene so far: more than \
                     the budget of {} (lower 'tessellation', or raise the budget with \
                     --max-triangles)",
                    self.limits.triangles
                ),
                format!("at most {} triangles", self.limits.triangles),
                format!("{total} triangles"),
            ));
        }
        self.triangles = total;
        Ok(())
    }

    /// After the last statement: the depth maps of shadow buffers within
    /// their budget (reported at the last `shadows` or `shadowBufferSize`).
    fn check_shadow_maps(&self) -> Result<()> {
        let settings = &self.scene.settings;
        if settings.shadows != Shadows::Buffer {
            return Ok(());
        }
        let maps: u64 = self.scene.lights.iter().map(shadow_map_count).sum();
        let size = u64::from(settings.shadow_buffer_size);
        let texels = maps * size * size;
        if texels > self.limits.shadow_texels {
            let at = self.shadow_stmt.unwrap_or(0);
            return Err(self.error(
                at,
                format!(
                    "shadow buffers of {size}x{size} for {} lights make {maps} depth maps of \
                     {texels} texels in all: more than the budget of {} (lower 'shadowBufferSize' \
                     or use fewer lights)",
                    self.scene.lights.len(),
                    self.limits.shadow_texels
                ),
                format!("at most {} shadow-map texels", self.limits.shadow_texels),
                format!("{texels} texels"),
            ));
        }
        Ok(())
    }

    /// Appends a shape with the current state. `square` asks for Hill's
    /// `parameters 4 x0 y0 x1 y1` texture rectangle.
    fn add_shape(
        &mut self,
        stmt: usize,
        name: String,
        mut mesh: Arc<Mesh>,
        is_plane: bool,
        square: Option<()>,
    ) -> Result<()> {
        let texture = match &self.texture {
            TexSel::None => None,
            TexSel::Source(s) => Some(s.clone()),
            TexSel::HillChecker => Some(TextureSource::Procedural(self.hill_checker())),
        };
        if square.is_some() && texture.is_some() && self.params.len() == 4 {
            let p = &self.params;
            let (x0, y0, x1, y1) = (p[0], p[1], p[2], p[3]);
            if x0 == x1 || y0 == y1 {
                return Err(self.error(
                    stmt,
                    "square: 'parameters 4 x0 y0 x1 y1' has an empty rectangle",
                    "x0 ≠ x1 and y0 ≠ y1",
                    format!("parameters 4 {x0} {y0} {x1} {y1}"),
                ));
            }
            let mut m = (*mesh).clone();
            for (tc, pos) in m.texcoords.iter_mut().zip(&m.positions) {
                let (x, y) = (f64::from(pos.x), f64::from(pos.y));
                *tc = Vec2::new(((x - x0) / (x1 - x0)) as f32, ((y - y0) / (y1 - y0)) as f32);
            }
            mesh = Arc::new(m);
        }
        let t = &self.toks[stmt];
        self.scene.shapes.push(Shape {
            name,
            origin: format!("{}:{}", self.file, t.line),
            mesh,
            world_from_object: self.ct.as_mat4(),
            material: self.material,
            texturing: Texturing {
                texture,
                ..self.texturing.clone()
            },
            ray_trace: self.ray,
            shadow_receiver: std::mem::take(&mut self.receiver_next),
            is_plane,
            parameters: self.params.iter().map(|&x| x as f32).collect(),
        });
        // a finished object completes the open booleans it belongs to
        while let Some(top) = self.booleans.last_mut() {
            top.1 -= 1;
            if top.1 > 0 {
                break;
            }
            self.booleans.pop();
        }
        Ok(())
    }

    /// `texture -1`: `parameters 7 N r1 g1 b1 r2 g2 b2`, else 8 × 8 white and black.
    fn hill_checker(&self) -> ProceduralKind {
        let p = &self.params;
        let (lo, hi) = statements::CHECKER_SIZE;
        if p.len() == 7 && is_int(p[0]) && (lo as f64..=hi as f64).contains(&p[0]) {
            ProceduralKind::Checker {
                n: p[0] as u32,
                color1: v3(&p[1..4]),
                color2: v3(&p[4..7]),
            }
        } else {
            ProceduralKind::Checker {
                n: 8,
                color1: Vec3::ONE,
                color2: Vec3::ZERO,
            }
        }
    }

    // -------------------------------------------------------- textures

    fn texture(&mut self, stmt: usize) -> Result<()> {
        let forms =
            "none, image FILE, checker N r1 g1 b1 r2 g2 b2, fakesphere, or a number n (Hill)";
        let k = self.next_tok(stmt, forms)?;
        let text = self.toks[k].text.clone();
        if let Some(n) = parse_number(&text) {
            if !is_int(n) || !n.is_finite() {
                return Err(self.bad(
                    k,
                    format!("texture: Hill's texture number must be an integer, got '{text}'"),
                    "an integer",
                ));
            }
            self.texture = match n as i64 {
                0 => TexSel::None,
                -1 => TexSel::HillChecker,
                -2 => TexSel::Source(TextureSource::Procedural(ProceduralKind::FakeSphere)),
                -3 => TexSel::Source(TextureSource::Procedural(ProceduralKind::Wood)),
                -4 => TexSel::Source(TextureSource::Procedural(ProceduralKind::Marble)),
                slot if slot > 0 => match self.pixmaps.get(&slot) {
                    Some(im) => TexSel::Source(TextureSource::Image(im.clone())),
                    None => {
                        return Err(self.bad(
                            k,
                            format!(
                                "texture {slot}: slot {slot} holds no picture (load one with \
                                 'makePixmap {slot} FILE')"
                            ),
                            "a slot filled by makePixmap",
                        ))
                    }
                },
                _ => {
                    return Err(self.bad(
                        k,
                        format!(
                            "texture {text}: Hill's procedural textures are -1 checkerboard, \
                             -2 fakesphere, -3 wood, -4 marble"
                        ),
                        "-1, -2, -3 or -4",
                    ))
                }
            };
            return Ok(());
        }
        match TEXTURE_FORMS.find(&text) {
            Some(TextureForm::None) => self.texture = TexSel::None,
            Some(TextureForm::Image) => {
                let f = self.next_tok(stmt, "a file name (texture image FILE)")?;
                self.texture = TexSel::Source(TextureSource::Image(self.picture(f)?));
            }
            Some(TextureForm::Checker) => {
                let usage = "checker N r1 g1 b1 r2 g2 b2";
                let (lo, hi) = statements::CHECKER_SIZE;
                let n = self.want_int(stmt, usage, 2, lo, hi)? as u32;
                let mut c = [0.0; 6];
                for (i, x) in c.iter_mut().enumerate() {
                    *x = self.want_number(stmt, usage, 3 + i)?.0;
                }
                self.texture = TexSel::Source(TextureSource::Procedural(ProceduralKind::Checker {
                    n,
                    color1: v3(&c[0..3]),
                    color2: v3(&c[3..6]),
                }));
            }
            Some(TextureForm::FakeSphere) => {
                self.texture = TexSel::Source(TextureSource::Procedural(ProceduralKind::FakeSphere))
            }
            None => {
                let hint = statements::nearest_word(&text, &TEXTURE_FORMS.words)
                    .map(|s| format!(" (did you mean '{s}'?)"))
                    .unwrap_or_default();
                return Err(self.bad(
                    k,
                    format!("texture: expected {forms}; got '{text}'{hint}"),
                    forms,
                ));
            }
        }
        Ok(())
    }
}
