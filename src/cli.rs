//! The command line: the commands assembled (each module's own
//! arguments, the shared ones from `args`), `tiler render`, `probe` and
//! `bench`, and the mapping of errors to exit codes.
//!
//! Exit codes: 0 success, 1 a scene or render error (the message names
//! file, line and column), 2 a usage error (clap's own code, kept for the
//! checks made here and in every command: size, thread count, output
//! extension, an output that is an input; `output::UsageError`), 130
//! interrupted by SIGINT or SIGTERM.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand};
use tiler_render::{RenderOptions, Renderer, Threads};
use tiler_scene::Scene;

use crate::args::{parse_format, parse_size, BudgetArgs, ReadArgs, SceneEdits, Size, ThreadArgs};
use crate::output;
use crate::scene_input::{self, read_scene, read_scene_with, SceneError, DEFAULT_SCENE_NAME};
use crate::session::{destination_text, duration_text, report};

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
    #[command(flatten)]
    pub read: ReadArgs,
    /// The pixel, X,Y from the top-left corner of the picture.
    #[arg(long, value_name = "X,Y", value_parser = parse_pixel)]
    pub pixel: (u32, u32),
    /// Picture size, WIDTHxHEIGHT (1 to 16384 a side).
    #[arg(long, value_name = "WxH", default_value = "640x480", value_parser = parse_size)]
    pub size: Size,
    #[command(flatten)]
    pub threads: ThreadArgs,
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
    #[command(flatten)]
    pub read: ReadArgs,
    /// Picture size, WIDTHxHEIGHT (1 to 16384 a side).
    #[arg(long, value_name = "WxH", default_value = "640x480", value_parser = parse_size)]
    pub size: Size,
    #[command(flatten)]
    pub threads: ThreadArgs,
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
    #[command(flatten)]
    pub threads: ThreadArgs,
}

fn parse_frames(text: &str) -> Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(n) if (1..=1_000_000).contains(&n) => Ok(n),
        _ => Err(format!(
            "expected a number of frames from 1 to 1000000, found '{text}'"
        )),
    }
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
    let _ = crate::session::LIMITS.set(cli.budgets.limits());
    crate::session::QUIET.store(cli.quiet, std::sync::atomic::Ordering::Relaxed);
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

fn load_scene(path: Option<&Path>, edits: &SceneEdits, read: ReadArgs) -> Result<Scene, Failure> {
    read_scene_with(path, &edits.extras(), read.lenient).map_err(Failure::Scene)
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
    let scene = load_scene(args.scene.as_deref(), &args.edits, args.read)?;
    output::check_not_input(&out, &scene.files_read)?;
    let options = RenderOptions {
        width: args.size.width,
        height: args.size.height,
        threads: args.threads.count(),
    };
    let start = Instant::now();
    let picture = tiler_render::render(&scene, options).context("cannot render the scene")?;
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
    let scene = load_scene(args.scene.as_deref(), &args.edits, args.read)?;
    let size = (args.size.width, args.size.height);
    let threads = Threads::new(args.threads.count()).context("cannot prepare the scene")?;
    let renderer = Renderer::new(&scene, threads);
    let report = renderer
        .probe(&renderer.scene_camera(size), size, (x, y))
        .context("cannot probe the scene")?;
    if args.json {
        println!("{}", report.to_json());
    } else {
        print!("{}", report.to_text());
    }
    Ok(())
}

fn bench(args: BenchArgs) -> Result<(), Failure> {
    let scene = read_scene(Some(&args.scene), false).map_err(Failure::Scene)?;
    let threads = args.threads.count();
    let size = (args.size.width, args.size.height);
    let pool = Threads::new(threads).context("cannot prepare the scene")?;
    let renderer = Renderer::new(&scene, pool);
    let camera = renderer.scene_camera(size);
    // Every frame into the same picture, as a window or an animation
    // draws: its memory is reused, not allocated and faulted in again.
    let mut picture = tiler_render::Picture::empty();
    renderer
        .render_into(&camera, size, &mut picture)
        .context("cannot render the scene")?;

    let cpu_before = process_cpu_time();
    let mut times = Vec::with_capacity(args.frames);
    for _ in 0..args.frames {
        let start = Instant::now();
        renderer
            .render_into(&camera, size, &mut picture)
            .context("cannot render the scene")?;
        times.push(start.elapsed());
        std::hint::black_box(&picture);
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
            r#""ms_per_frame_median":{},"ms_per_frame_min":{},"#,
            r#""cpu_ms_per_frame":{},"triangles":{}}}"#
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
    fn frames() {
        assert!(parse_frames("0").is_err());
        assert_eq!(parse_frames("30"), Ok(30));
    }

    #[test]
    fn output_names() {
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
