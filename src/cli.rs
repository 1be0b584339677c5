//! The command line: `tiler render` and `tiler bench`.
//!
//! Exit codes: 0 success, 1 a scene or render error (the message names
//! file, line and column), 2 a usage error (clap's own code, kept for the
//! checks made here and in every command: size, thread count, output
//! extension, an output that is an input; `output::UsageError`), 130
//! interrupted by SIGINT or SIGTERM.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

use anyhow::{anyhow, Context, Result};
use clap::{Args, Parser, Subcommand};
use tiler_render::{RenderOptions, Renderer, MAX_SIZE};
use tiler_scene::Scene;
use tiler_sdl::Limits;

use crate::output;
use crate::scene_input::{self, Extra, SceneError};

/// The built-in scene `tiler render` draws when given no file.
pub const DEFAULT_SCENE: &str = include_str!("default_scene.sdl");
/// The name the built-in scene's picture takes by default (`teapot.png`).
pub const DEFAULT_SCENE_NAME: &str = "teapot";

#[derive(Debug, Parser)]
#[command(
    name = "tiler",
    version,
    about = "Renders F. S. Hill's SDL scenes on the CPU, as OpenGL 1.x fixed function would",
    propagate_version = true
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
    #[command(flatten)]
    pub budgets: BudgetArgs,
    /// Print nothing on success (errors are still printed).
    #[arg(short, long, global = true)]
    pub quiet: bool,
}

/// The statements a command adds to its scene: `--set` and `--camera`
/// (`scene_input`).
#[derive(Debug, Args)]
pub struct SceneEdits {
    /// A statement added at the end of the scene, such as "shading flat"
    /// (scene-wide ones win over the scene's own); repeatable.
    #[arg(long = "set", value_name = "STATEMENT", value_parser = scene_input::parse_statement)]
    pub set: Vec<String>,
    /// Look from elsewhere: "ex ey ez lx ly lz ux uy uz", the eye, the point
    /// looked at and up (a `camera` statement added at the end).
    #[arg(long, value_name = "EYE LOOK UP", allow_hyphen_values = true, value_parser = scene_input::parse_camera)]
    pub camera: Option<String>,
}

impl SceneEdits {
    /// The added statements, `--set`s first, then `--camera`.
    pub fn extras(&self) -> Vec<Extra> {
        let sets = self.set.iter().map(|text| Extra {
            option: "--set",
            text: text.clone(),
        });
        let camera = self.camera.iter().map(|text| Extra {
            option: "--camera",
            text: text.clone(),
        });
        sets.chain(camera).collect()
    }
}

/// The scene budgets (docs/scene-format.md, "Budgets"), for every command.
#[derive(Debug, Args)]
pub struct BudgetArgs {
    /// Most statements a scene executes, `use` expansions included.
    #[arg(long, global = true, value_name = "N", default_value_t = Limits::default().statements)]
    pub max_statements: u64,
    /// Most triangles in a scene (counted before tessellating).
    #[arg(long, global = true, value_name = "N", default_value_t = Limits::default().triangles)]
    pub max_triangles: u64,
    /// Most shapes in a scene.
    #[arg(long, global = true, value_name = "N", default_value_t = Limits::default().shapes)]
    pub max_shapes: u64,
    /// Most texels of all the pictures a scene reads.
    #[arg(long, global = true, value_name = "N", default_value_t = Limits::default().texels)]
    pub max_texels: u64,
    /// Most texels of all the shadow-buffer depth maps.
    #[arg(long, global = true, value_name = "N", default_value_t = Limits::default().shadow_texels)]
    pub max_shadow_texels: u64,
    /// Most bytes of the scene file and the mesh files it reads.
    #[arg(long, global = true, value_name = "N", default_value_t = Limits::default().file_bytes)]
    pub max_file_bytes: u64,
}

impl BudgetArgs {
    pub fn limits(&self) -> Limits {
        Limits {
            statements: self.max_statements,
            triangles: self.max_triangles,
            shapes: self.max_shapes,
            texels: self.max_texels,
            shadow_texels: self.max_shadow_texels,
            file_bytes: self.max_file_bytes,
            ..Limits::default()
        }
    }
}

/// The budgets of this run (the options', set once by [`run`]).
static LIMITS: std::sync::OnceLock<Limits> = std::sync::OnceLock::new();

/// The budgets every scene of this run is read within.
pub fn limits() -> Limits {
    LIMITS.get().copied().unwrap_or_default()
}

/// `--quiet`, set once by [`run`].
static QUIET: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Whether `--quiet` was given.
pub fn quiet() -> bool {
    QUIET.load(std::sync::atomic::Ordering::Relaxed)
}

/// Prints a command's one line of success (`wrote teapot.png (640x480,
/// 12.3 ms)`) on standard error, unless `--quiet`: standard output carries
/// only what a command makes (a picture for `-o -`, probe's report, bench's
/// JSON).
pub fn report(line: &str) {
    if !quiet() {
        eprintln!("{line}");
    }
}

/// `12.3 ms` under a second, `4.56 s` above.
pub fn duration_text(d: Duration) -> String {
    let ms = d.as_secs_f64() * 1e3;
    if ms < 1000.0 {
        format!("{ms:.1} ms")
    } else {
        format!("{:.2} s", ms / 1e3)
    }
}

/// How a written picture is named in the success line.
pub fn destination_text(path: &Path, format: output::Format) -> String {
    if path.as_os_str() == "-" {
        format!("{} to standard output", format.name())
    } else {
        path.display().to_string()
    }
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Render a scene to a PNG or PPM picture.
    Render(RenderArgs),
    /// Time whole frames of a scene and print one JSON line.
    Bench(BenchArgs),
    /// Fly the camera through a scene in a window (feature "window").
    View(crate::window::ViewArgs),
    /// Render a camera path (or an orbit) as numbered frames or a GIF.
    Animate(crate::animate::AnimateArgs),
    /// Render a scene once per value of a statement, as a captioned grid.
    Compare(crate::compare::CompareArgs),
    /// Take the lighting equation apart at one pixel of a rendered scene.
    Probe(ProbeArgs),
    /// Write the scene's tessellated triangles as an OBJ in world coordinates.
    Export(crate::export::ExportArgs),
}

#[derive(Debug, Args)]
pub struct ProbeArgs {
    /// The scene file (.sdl or .dat), - for standard input; without it, the
    /// built-in lit teapot.
    pub scene: Option<PathBuf>,
    #[command(flatten)]
    pub edits: SceneEdits,
    /// The pixel, X,Y from the top-left corner of the picture.
    #[arg(long, value_name = "X,Y", value_parser = parse_pixel)]
    pub pixel: (u32, u32),
    /// Picture size, WIDTHxHEIGHT (1 to 16384 a side).
    #[arg(long, value_name = "WxH", default_value = "640x480", value_parser = parse_size)]
    pub size: Size,
    /// Worker threads [default: the number of CPUs].
    #[arg(long, value_name = "N", value_parser = parse_threads)]
    pub threads: Option<usize>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

fn parse_pixel(text: &str) -> Result<(u32, u32), String> {
    let bad = || format!("expected a pixel X,Y such as 320,240, found '{text}'");
    let (x, y) = text.split_once(',').ok_or_else(bad)?;
    Ok((
        x.trim().parse().map_err(|_| bad())?,
        y.trim().parse().map_err(|_| bad())?,
    ))
}

#[derive(Debug, Args)]
pub struct RenderArgs {
    /// The scene file (.sdl or .dat), - for standard input; without it, the
    /// built-in lit teapot.
    pub scene: Option<PathBuf>,
    /// The picture to write: .png or .ppm, a device or FIFO, or - for
    /// standard output [default: the scene's stem + .png].
    #[arg(short, long, value_name = "OUT")]
    pub output: Option<PathBuf>,
    /// The format where OUT has no extension (-, a device): png or ppm
    /// [default: png]; for a file it must agree with the extension.
    #[arg(long, value_name = "png|ppm", value_parser = parse_format)]
    pub format: Option<output::Format>,
    #[command(flatten)]
    pub edits: SceneEdits,
    /// Picture size, WIDTHxHEIGHT (1 to 16384 a side).
    #[arg(long, value_name = "WxH", default_value = "640x480", value_parser = parse_size)]
    pub size: Size,
    /// Worker threads [default: the number of CPUs].
    #[arg(long, value_name = "N", value_parser = parse_threads)]
    pub threads: Option<usize>,
}

#[derive(Debug, Args)]
pub struct BenchArgs {
    /// The scene file (.sdl or .dat).
    pub scene: PathBuf,
    /// Picture size, WIDTHxHEIGHT (1 to 16384 a side).
    #[arg(long, value_name = "WxH", default_value = "640x480", value_parser = parse_size)]
    pub size: Size,
    /// Timed frames (after one warm-up frame).
    #[arg(long, value_name = "N", default_value_t = 30, value_parser = parse_frames)]
    pub frames: usize,
    /// Worker threads [default: the number of CPUs].
    #[arg(long, value_name = "N", value_parser = parse_threads)]
    pub threads: Option<usize>,
}

/// A picture size in pixels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Size {
    pub width: u32,
    pub height: u32,
}

/// Parses `WxH` (also `WXH`), each side 1 to [`MAX_SIZE`].
pub fn parse_size(text: &str) -> Result<Size, String> {
    let (w, h) = text
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("expected WIDTHxHEIGHT such as 640x480, found '{text}'"))?;
    let side = |s: &str, what: &str| -> Result<u32, String> {
        let s = s.trim();
        if s.is_empty() || !s.bytes().all(|b| b.is_ascii_digit()) {
            return Err(format!(
                "the {what} '{s}' is not a whole number (expected WIDTHxHEIGHT such as 640x480)"
            ));
        }
        match s.parse::<u64>() {
            Ok(v) if (1..=MAX_SIZE as u64).contains(&v) => Ok(v as u32),
            _ => Err(format!(
                "the {what} {s} is out of range: each side must be 1 to {MAX_SIZE} pixels"
            )),
        }
    };
    Ok(Size {
        width: side(w, "width")?,
        height: side(h, "height")?,
    })
}

/// `--threads N`: 1 to 1024 (every command's).
pub fn parse_threads(text: &str) -> Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(n) if (1..=1024).contains(&n) => Ok(n),
        _ => Err(format!(
            "expected a number of threads from 1 to 1024, found '{text}'"
        )),
    }
}

fn parse_frames(text: &str) -> Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(n) if (1..=1_000_000).contains(&n) => Ok(n),
        _ => Err(format!(
            "expected a number of frames from 1 to 1000000, found '{text}'"
        )),
    }
}

/// `--format png|ppm` (every command that writes one picture).
pub fn parse_format(text: &str) -> Result<output::Format, String> {
    match text.trim().to_ascii_lowercase().as_str() {
        "png" => Ok(output::Format::Png),
        "ppm" => Ok(output::Format::Ppm),
        _ => Err(format!("expected png or ppm, found '{text}'")),
    }
}

/// The default of `--threads`: the number of CPUs.
pub fn default_threads() -> usize {
    std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
}

/// An error to report with exit code 1 (or 2 for a usage error).
enum Failure {
    /// A scene's error, already formatted with its place.
    Scene(SceneError),
    Other(anyhow::Error),
}

impl From<anyhow::Error> for Failure {
    fn from(err: anyhow::Error) -> Self {
        Failure::Other(err)
    }
}

/// Parses the command line, runs the command and maps errors to exit codes.
pub fn run() -> ExitCode {
    output::install_signal_handler();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(err) => {
            // --help and --version print to stdout and exit 0; usage errors exit 2.
            let _ = err.print();
            return ExitCode::from(err.exit_code().clamp(0, 255) as u8);
        }
    };
    let _ = LIMITS.set(cli.budgets.limits());
    QUIET.store(cli.quiet, std::sync::atomic::Ordering::Relaxed);
    let result = match cli.command {
        Command::Render(args) => render(args),
        Command::Bench(args) => bench(args),
        Command::View(args) => crate::window::run(args).map_err(Failure::from),
        Command::Animate(args) => crate::animate::run(args).map_err(Failure::from),
        Command::Compare(args) => crate::compare::run(args).map_err(Failure::from),
        Command::Probe(args) => probe(args),
        Command::Export(args) => crate::export::run(args).map_err(Failure::from),
    };
    let code = |usage: bool| ExitCode::from(if usage { 2 } else { 1 });
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Scene(err)) => {
            eprintln!("{}", err.message);
            code(err.usage)
        }
        Err(Failure::Other(err)) => {
            // A scene's error passed up by another command is printed as
            // it is: it names its own place.
            if let (Some(scene), 1) = (err.downcast_ref::<SceneError>(), err.chain().count()) {
                eprintln!("{}", scene.message);
                return code(scene.usage);
            }
            eprintln!("tiler: error: {err:#}");
            code(err.downcast_ref::<output::UsageError>().is_some())
        }
    }
}

/// Reads a scene file (`-`: standard input), or the built-in teapot for
/// `None`, with the statements `extras` adds; an error comes back as the
/// user sees it (rustc-style, with the source line and caret). Every
/// command reads its scene through this.
pub fn read_scene_with(path: Option<&Path>, extras: &[Extra]) -> Result<Scene, SceneError> {
    let read = scene_input::read(path, (DEFAULT_SCENE, "<built-in teapot>"), extras);
    read.map(|mut scene| {
        if path.is_none() {
            scene.name = DEFAULT_SCENE_NAME.into();
        }
        scene
    })
}

/// [`read_scene_with`] without added statements.
pub fn read_scene(path: Option<&Path>) -> Result<Scene, SceneError> {
    read_scene_with(path, &[])
}

fn load_scene(path: Option<&Path>, edits: &SceneEdits) -> Result<Scene, Failure> {
    read_scene_with(path, &edits.extras()).map_err(Failure::Scene)
}

/// The picture's default name: the scene file's stem + `.png`, in the
/// working directory (`teapot.png` for the built-in scene, `stdin.png` for
/// a scene read from standard input).
pub fn default_output(scene: Option<&Path>) -> PathBuf {
    if scene.is_some_and(scene_input::is_stdin) {
        return PathBuf::from("stdin.png");
    }
    let stem = scene
        .and_then(|p| p.file_stem())
        .map(|s| s.to_string_lossy().into_owned())
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| DEFAULT_SCENE_NAME.into());
    PathBuf::from(format!("{stem}.png"))
}

fn render(args: RenderArgs) -> Result<(), Failure> {
    let out = args
        .output
        .clone()
        .unwrap_or_else(|| default_output(args.scene.as_deref()));
    let scene_file: Vec<PathBuf> = args.scene.iter().cloned().collect();
    let format = output::check_output(&out, &scene_file, args.format)?;
    let scene = load_scene(args.scene.as_deref(), &args.edits)?;
    output::check_not_input(&out, &scene.files_read)?;
    let options = RenderOptions {
        width: args.size.width,
        height: args.size.height,
        threads: args.threads.unwrap_or_else(default_threads),
    };
    let start = Instant::now();
    let picture = tiler_render::render(&scene, options)
        .map_err(|e| anyhow!(e))
        .context("cannot render the scene")?;
    let took = start.elapsed();
    output::write_picture_as(&out, &picture, format)?;
    report(&format!(
        "wrote {} ({}x{}, {})",
        destination_text(&out, format),
        picture.width,
        picture.height,
        duration_text(took)
    ));
    Ok(())
}

fn probe(args: ProbeArgs) -> Result<(), Failure> {
    let (x, y) = args.pixel;
    if x >= args.size.width || y >= args.size.height {
        let message = format!(
            "--pixel {x},{y} is outside the {}x{} picture (X from 0 to {}, Y from 0 to {})",
            args.size.width,
            args.size.height,
            args.size.width - 1,
            args.size.height - 1
        );
        return Err(Failure::Other(output::UsageError(message).into()));
    }
    let scene = load_scene(args.scene.as_deref(), &args.edits)?;
    let options = RenderOptions {
        width: args.size.width,
        height: args.size.height,
        threads: args.threads.unwrap_or_else(default_threads),
    };
    let renderer = Renderer::new(&scene, options)
        .map_err(|e| anyhow!(e))
        .context("cannot prepare the scene")?;
    let report = renderer
        .probe(&renderer.scene_camera(), x, y)
        .map_err(|e| anyhow!(e))
        .context("cannot probe the scene")?;
    if args.json {
        println!("{}", report.to_json());
    } else {
        print!("{}", report.to_text());
    }
    Ok(())
}

fn bench(args: BenchArgs) -> Result<(), Failure> {
    let scene = read_scene(Some(&args.scene)).map_err(Failure::Scene)?;
    let threads = args.threads.unwrap_or_else(default_threads);
    let options = RenderOptions {
        width: args.size.width,
        height: args.size.height,
        threads,
    };
    let renderer = Renderer::new(&scene, options)
        .map_err(|e| anyhow!(e))
        .context("cannot prepare the scene")?;
    let camera = renderer.scene_camera();
    renderer
        .render(&camera)
        .map_err(|e| anyhow!(e))
        .context("cannot render the scene")?;

    let cpu_before = process_cpu_time();
    let mut times = Vec::with_capacity(args.frames);
    for _ in 0..args.frames {
        let start = Instant::now();
        let picture = renderer
            .render(&camera)
            .map_err(|e| anyhow!(e))
            .context("cannot render the scene")?;
        times.push(start.elapsed());
        std::hint::black_box(picture);
    }
    let cpu_after = process_cpu_time();

    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    let round3 = |x: f64| (x * 1e3).round() / 1e3;
    times.sort();
    let median = if times.len() % 2 == 1 {
        ms(times[times.len() / 2])
    } else {
        (ms(times[times.len() / 2 - 1]) + ms(times[times.len() / 2])) / 2.0
    };
    let cpu_ms = match (cpu_before, cpu_after) {
        (Some(a), Some(b)) => format!("{}", round3(ms(b.saturating_sub(a)) / args.frames as f64)),
        _ => "null".into(),
    };
    // In glref's key order (serde_json alone would sort the keys).
    let scene_name = args.scene.display().to_string();
    let line = format!(
        concat!(
            r#"{{"scene":{},"size":[{},{}],"frames":{},"threads":{},"#,
            r#""ms_per_frame_median":{},"ms_per_frame_min":{},"cpu_ms_per_frame":{},"triangles":{}}}"#
        ),
        serde_json::Value::from(scene_name),
        args.size.width,
        args.size.height,
        args.frames,
        threads,
        round3(median),
        round3(ms(times[0])),
        cpu_ms,
        scene.triangle_count(),
    );
    println!("{line}");
    Ok(())
}

/// The CPU time of the whole process (all threads, user + system) from
/// `/proc/self/stat`, in Linux's fixed `USER_HZ` = 100 ticks per second;
/// None where there is no `/proc`.
fn process_cpu_time() -> Option<Duration> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    cpu_time_from_stat(&stat)
}

/// utime + stime (fields 14 and 15) of a `/proc/PID/stat` line. The command
/// name (field 2) is in parentheses and may contain spaces, so fields are
/// counted after its closing parenthesis.
fn cpu_time_from_stat(stat: &str) -> Option<Duration> {
    let rest = &stat[stat.rfind(')')? + 1..];
    let mut fields = rest.split_whitespace();
    // After ')' come field 3 (state) … ; utime is field 14, i.e. the 12th here.
    let utime: u64 = fields.nth(11)?.parse().ok()?;
    let stime: u64 = fields.next()?.parse().ok()?;
    Some(Duration::from_millis((utime + stime) * 10))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes() {
        assert_eq!(
            parse_size("640x480"),
            Ok(Size {
                width: 640,
                height: 480
            })
        );
        assert_eq!(parse_size("1X16384").map(|s| s.height), Ok(16384));
        for bad in [
            "0x10",
            "10x0",
            "16385x1",
            "x",
            "10",
            "10x",
            "-1x5",
            "ax3",
            "1.5x2",
            "",
            "99999999999999999999x1",
        ] {
            assert!(parse_size(bad).is_err(), "{bad}");
        }
        assert!(parse_size("0x10").unwrap_err().contains("out of range"));
    }

    #[test]
    fn threads_and_frames() {
        assert_eq!(parse_threads("2"), Ok(2));
        assert!(parse_threads("0").is_err());
        assert!(parse_threads("two").is_err());
        assert!(parse_frames("0").is_err());
        assert_eq!(parse_frames("30"), Ok(30));
    }

    #[test]
    fn output_names() {
        assert_eq!(parse_format("PPM"), Ok(output::Format::Ppm));
        assert!(parse_format("jpg").is_err());
        assert_eq!(default_output(None), PathBuf::from("teapot.png"));
        assert_eq!(
            default_output(Some(Path::new("-"))),
            PathBuf::from("stdin.png")
        );
        assert_eq!(duration_text(Duration::from_micros(12_345)), "12.3 ms");
        assert_eq!(duration_text(Duration::from_millis(4_560)), "4.56 s");
        assert_eq!(
            default_output(Some(Path::new("dir/room.dat"))),
            PathBuf::from("room.png")
        );
    }

    #[test]
    fn stat_parsing() {
        let line = "1234 (tiler (x) y) R 1 2 3 4 5 6 7 8 9 10 250 37 0 0 20 0 3 0 100 0 0";
        assert_eq!(cpu_time_from_stat(line), Some(Duration::from_millis(2870)));
        assert_eq!(cpu_time_from_stat("garbage"), None);
        assert!(process_cpu_time().is_some());
    }

    #[test]
    fn cli_is_well_formed() {
        use clap::CommandFactory;
        Cli::command().debug_assert();
    }
}
