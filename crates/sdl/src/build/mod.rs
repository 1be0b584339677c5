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
//!
//! This file holds the reader's state, the reading of tokens and of the
//! fixed arguments the statement table declares (their integer ranges
//! checked once all are read), the errors, and [`Reader::execute`], which
//! hands each statement to its group's file, one per section of
//! scene-format.md: `camera`, `settings`, `lights`, `materials`,
//! `transforms`, `shapes`, `macros` (def and use), `textures`, `shadows`.
//!
//! Read leniently, [`Reader::run`] turns a skippable error (an unknown
//! word, a statement cut off by the end of the file or definition, a
//! boolean it cannot draw) into a warning and goes on at the next statement
//! keyword; a missing mesh or picture file is handled where it is read (the
//! shape is drawn without it); `lenient.rs` holds the warnings.

use std::collections::{HashMap, HashSet};
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::{DMat4, DVec3, Vec3};
use tiler_scene::{Image, MaterialPair, Mesh, RayTraceFields, Scene, TextureSource, Texturing};

use crate::lex::{parse_number, source_line, tokenize_at_most, Token};
use crate::limits::{describe_io_error, describe_kind, Limits};
use crate::polymesh::PolyMesh;
use crate::statements::{self, Arg, ArgRange, MacroOp, Op, Statement};
use crate::{Note, ReadOptions, SdlError, Warning};

mod camera;
mod csg;
mod lenient;
mod lights;
mod macros;
mod materials;
mod settings;
mod shadows;
mod shapes;
mod textures;
mod transforms;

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
    /// Booleans being read (`csg`).
    booleans: csg::Booleans,
    scene: Scene,
    /// Shapes whose mesh is finished at the end: (shape index, file contents).
    unfinished: Vec<(usize, Arc<PolyMesh>)>,
    /// Skip what Hill's reader skips, with a warning (`lenient.rs`).
    lenient: bool,
    warnings: Vec<Warning>,
    /// The warnings given so far: one a place (a macro used many times
    /// warns once).
    warned: HashSet<Warning>,
    /// Whether the ray-tracer fields were mentioned (once, when lenient).
    ray_tracer_mentioned: bool,
    /// `makePixmap` slots whose picture a lenient read could not open:
    /// `texture N` of one draws untextured without a second warning.
    missing_pixmaps: HashSet<i64>,
}

/// Reads a whole scene.
pub fn read_scene(
    src: &[u8],
    file: &str,
    stem: &str,
    base_dir: &Path,
    options: &ReadOptions,
) -> Result<crate::Loaded> {
    let limits = &options.limits;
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
        booleans: csg::Booleans::default(),
        scene: Scene {
            name: stem.to_string(),
            ..Scene::default()
        },
        unfinished: Vec::new(),
        lenient: options.lenient,
        warnings: Vec::new(),
        warned: HashSet::new(),
        ray_tracer_mentioned: false,
        missing_pixmaps: HashSet::new(),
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
    if let Some(tok) = r.booleans.last_open() {
        let kw = r.toks[tok].text.clone();
        return Err(r.error(
            tok,
            format!("'{kw}' needs two objects (shapes or booleans) after it; the file ended first"),
            "two objects",
            "end of file",
        ));
    }
    r.finish_meshes();
    r.check_booleans()?;
    r.warn_if_unlit();
    Ok(crate::Loaded {
        scene: r.scene,
        warnings: r.warnings,
    })
}

/// `e`, marked as a fault a lenient read skips.
fn skippable(mut e: Box<SdlError>) -> Box<SdlError> {
    e.skippable = true;
    e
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
    // --------------------------------------------------------- errors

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

    // --------------------------------------------------------- tokens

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
            return Err(skippable(self.error(
                stmt,
                format!("'{kw}': missing {what} at {place}"),
                what,
                place,
            )));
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

    // ----------------------------------------------------- statements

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
            let statement = match self.statement(t) {
                Ok(statement) => statement,
                Err(e) => {
                    self.skip_or_fail(t, e)?;
                    continue;
                }
            };
            if self.lenient {
                self.mention_ray_tracer(t, statement);
            }
            let done = self
                .read_args(t, statement)
                .and_then(|args| self.execute(statement, args));
            if let Err(e) = done {
                self.skip_or_fail(t, e)?;
            }
        }
        (self.pos, self.end) = saved;
        Ok(())
    }

    /// The statement keyword at `t`, or a skippable error (Hill's reader
    /// skips a word that is no statement).
    fn statement(&self, t: usize) -> Result<&'static Statement> {
        let text = &self.toks[t].text;
        if let Some(s) = statements::lookup(text) {
            return Ok(s);
        }
        let expected = "a statement keyword";
        if parse_number(text).is_some() {
            return Err(skippable(self.bad(
                t,
                format!(
                    "expected a statement keyword, got the number '{text}' (too many arguments?)"
                ),
                expected,
            )));
        }
        if text == "{" || text == "}" {
            return Err(skippable(self.bad(
                t,
                format!("unexpected '{text}' (braces belong to 'def NAME {{ ... }}')"),
                expected,
            )));
        }
        let message = match statements::nearest_statement(text) {
            Some(s) => format!("unknown statement '{text}' (did you mean '{s}'?)"),
            None => format!("unknown statement '{text}'"),
        };
        Err(skippable(self.bad(t, message, expected)))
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

    // ---------------------------------------------------------- files

    fn resolve(&self, tok: usize, kind: &str) -> Result<PathBuf> {
        let name = &self.toks[tok].text;
        resolve(self.base_dir, name).map_err(|why| {
            skippable(self.bad(
                tok,
                format!("cannot open {kind} '{name}': {why}"),
                format!("an existing {kind}"),
            ))
        })
    }
}
