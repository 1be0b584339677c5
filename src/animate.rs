//! `tiler animate`: the unit's "snapshots stored and then played back"
//! (§4.5.1). A camera path file (as `tiler view` records it with Space) is
//! sampled at a fixed frame rate, or, without one, the camera orbits the
//! scene's bounding sphere; every frame goes to a numbered PNG or PPM
//! (`frames/%04d.png`) or into one animated GIF.
//!
//! Frame k of N depends on k and N only (path: t = k / (N − 1), so the last
//! frame is the last key; orbit: t = k / N, so the loop does not repeat its
//! first frame), so `--frames A..B` renders exactly the frames of a full run.
//! One `Renderer` serves every frame: its camera-independent work (shadow
//! buffers) is done once.

use std::path::{Path, PathBuf};

use anyhow::{anyhow, bail, Context, Result};
use clap::Args;
use tiler_render::{Picture, Renderer, Threads};
use tiler_scene::camera_path::{
    automatic_depth_range, fit_depth_range, view_angle_of, CameraPath, Orbit, Pose,
};
use tiler_scene::Scene;

use crate::args::{parse_size, ReadArgs, Size, ThreadArgs};
use crate::output;

/// Seconds of flight per path segment when `--duration` is not given.
pub const SECONDS_PER_KEY: f64 = 1.0;
/// Seconds of one orbit when `--duration` is not given.
pub const ORBIT_SECONDS: f64 = 4.0;

#[derive(Debug, Args)]
pub struct AnimateArgs {
    /// The scene file (.sdl or .dat); without it, the built-in lit teapot.
    pub scene: Option<PathBuf>,
    /// A camera path file (one `ex ey ez lx ly lz ux uy uz viewAngle` a
    /// line); without it, the camera orbits the scene.
    #[arg(long, value_name = "PATH")]
    pub path: Option<PathBuf>,
    /// Frames to write: a pattern with a frame number (`frames/%04d.png`,
    /// `.png` or `.ppm`; folders are created) or an animated `.gif`.
    #[arg(short, long, value_name = "OUT")]
    pub output: PathBuf,
    /// Frames per second.
    #[arg(long, value_name = "F", default_value_t = 24.0, value_parser = parse_fps)]
    pub fps: f64,
    /// Length in seconds [default: 1 per path segment, or 4 for an orbit].
    #[arg(long, value_name = "SECONDS", value_parser = parse_duration)]
    pub duration: Option<f64>,
    /// Only frames A to B (inclusive, numbered as in the whole animation).
    #[arg(long, value_name = "A..B", value_parser = parse_range)]
    pub frames: Option<FrameRange>,
    /// Picture size, WIDTHxHEIGHT.
    #[arg(long, value_name = "WxH", default_value = "640x480", value_parser = parse_size)]
    pub size: Size,
    #[command(flatten)]
    pub threads: ThreadArgs,
    #[command(flatten)]
    pub read: ReadArgs,
}

/// An inclusive range of frame numbers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FrameRange {
    pub first: usize,
    pub last: usize,
}

/// The slowest frame rate: one frame in 100 s (a GIF frame lasts at most
/// 655.35 s).
pub const MIN_FPS: f64 = 0.01;

fn parse_fps(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(f) if f.is_finite() && (MIN_FPS..=1000.0).contains(&f) => Ok(f),
        _ => Err(format!(
            "expected frames per second from {MIN_FPS} to 1000, found '{text}'"
        )),
    }
}

fn parse_duration(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(d) if d.is_finite() && d > 0.0 && d <= 86_400.0 => Ok(d),
        _ => Err(format!(
            "expected a duration in seconds above 0, at most 86400, found '{text}'"
        )),
    }
}

/// Parses `A..B` (inclusive, A ≤ B).
pub fn parse_range(text: &str) -> Result<FrameRange, String> {
    let bad = || format!("expected a frame range A..B such as 10..19, found '{text}'");
    let (a, b) = text.split_once("..").ok_or_else(bad)?;
    let num = |s: &str| s.trim().parse::<usize>().map_err(|_| bad());
    let (first, last) = (num(a)?, num(b)?);
    if first > last {
        return Err(format!(
            "the frame range {text} is empty: the first frame is after the last"
        ));
    }
    Ok(FrameRange { first, last })
}

/// Where frames go.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Sink {
    /// One file a frame: the pattern's `%d` / `%0Nd` replaced by the number.
    Pattern(String),
    Gif(PathBuf),
}

impl Sink {
    pub fn from_output(out: &Path) -> Result<Sink> {
        let text = out.to_string_lossy().into_owned();
        let ext = out
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase());
        if ext.as_deref() == Some("gif") {
            return Ok(Sink::Gif(out.to_path_buf()));
        }
        if output::Format::from_path(out).is_none() {
            return output::usage(format!(
                "'{text}' must be a frame pattern ending in .png or .ppm (frames/%04d.png) \
                 or a .gif"
            ));
        }
        // Check the pattern once: exactly one frame number.
        let a = frame_name(&text, 0)?;
        let b = frame_name(&text, 1)?;
        if a == b {
            return output::usage(format!(
                "'{text}' has no frame number: write %d or %04d where it goes (frames/%04d.png)"
            ));
        }
        Ok(Sink::Pattern(text))
    }
}

/// `pattern` with its one `%d`, `%Nd` or `%0Nd` replaced by `frame` as printf
/// would (`%%` is `%`).
pub fn frame_name(pattern: &str, frame: usize) -> Result<String> {
    let mut out = String::new();
    let mut chars = pattern.chars().peekable();
    let mut used = false;
    while let Some(c) = chars.next() {
        if c != '%' {
            out.push(c);
            continue;
        }
        if chars.peek() == Some(&'%') {
            chars.next();
            out.push('%');
            continue;
        }
        let mut width = String::new();
        while let Some(d) = chars.peek().copied().filter(char::is_ascii_digit) {
            width.push(d);
            chars.next();
        }
        if chars.next() != Some('d') || used || width.len() > 2 {
            return output::usage(format!(
                "'{pattern}': a frame pattern takes one %d or %0Nd (such as frames/%04d.png)"
            ));
        }
        used = true;
        // As printf: %04d pads with zeros, %4d with spaces.
        let w: usize = width.parse().unwrap_or(0);
        if width.starts_with('0') {
            out.push_str(&format!("{frame:0w$}"));
        } else {
            out.push_str(&format!("{frame:w$}"));
        }
    }
    Ok(out)
}

/// What the camera follows.
pub enum Flight {
    Path(CameraPath),
    Orbit(Orbit),
}

impl Flight {
    /// Frames for this flight at `fps` over `duration` (or the default one).
    pub fn frame_count(&self, fps: f64, duration: Option<f64>) -> usize {
        let seconds = duration.unwrap_or(match self {
            Flight::Path(p) => (p.keys().len().saturating_sub(1) as f64 * SECONDS_PER_KEY).max(1.0),
            Flight::Orbit(_) => ORBIT_SECONDS,
        });
        ((fps * seconds).round() as usize).max(1)
    }

    /// The pose of frame `k` of `count`.
    pub fn pose(&self, k: usize, count: usize) -> Pose {
        match self {
            Flight::Path(p) => p.sample(if count > 1 {
                k as f64 / (count - 1) as f64
            } else {
                0.0
            }),
            Flight::Orbit(o) => o.sample(k as f64 / count as f64),
        }
    }
}

fn load_scene(path: Option<&Path>, lenient: bool) -> Result<Scene> {
    crate::scene_input::read_scene(path, lenient).map_err(anyhow::Error::new)
}

/// Reads a camera path file.
pub fn load_path(path: &Path) -> Result<CameraPath> {
    // A camera path is a few lines a key: bounded like a scene file.
    let max = crate::session::limits().file_bytes;
    let bytes = tiler_sdl::limits::read_bounded(path, max, false)
        .map_err(|why| anyhow!("cannot read the camera path '{}': {why}", path.display()))?;
    let text = String::from_utf8(bytes).map_err(|_| {
        anyhow!(
            "cannot read the camera path '{}': it is not UTF-8 text",
            path.display()
        )
    })?;
    CameraPath::parse(&text).map_err(|e| {
        let message = tiler_sdl::limits::shorten(&e.message);
        match e.line {
            0 => anyhow!("{}: {message}", path.display()),
            n => anyhow!("{}:{n}: {message}", path.display()),
        }
    })
}

/// Runs `tiler animate`.
pub fn run(args: AnimateArgs) -> Result<()> {
    let sink = Sink::from_output(&args.output)?;
    let flight_path = match &args.path {
        Some(p) => Some(load_path(p)?),
        None => None,
    };
    let scene = load_scene(args.scene.as_deref(), args.read.lenient)?;
    let mut inputs: Vec<PathBuf> = args.scene.iter().chain(&args.path).cloned().collect();
    inputs.extend(scene.files_read.iter().cloned());
    let threads = args.threads.count();
    let size = (args.size.width, args.size.height);
    let pool = Threads::new(threads).context("cannot prepare the scene")?;
    let renderer = Renderer::new(&scene, pool);
    let scene_camera = renderer.scene_camera(size);
    let aspect = args.size.width as f64 / args.size.height as f64;
    // Near and far follow the eye where the scene leaves them automatic,
    // and always on an orbit (it is not the scene's camera).
    let (flight, depth) = match flight_path {
        Some(p) => (Flight::Path(p), automatic_depth_range(&scene)),
        None => {
            let (center, radius) = scene.bounding_sphere();
            let orbit = Orbit::around(center, radius, view_angle_of(&scene_camera), aspect);
            (Flight::Orbit(orbit), Some((center, radius)))
        }
    };
    let count = flight.frame_count(args.fps, args.duration);
    let range = args.frames.unwrap_or(FrameRange {
        first: 0,
        last: count - 1,
    });
    if range.last >= count {
        return output::usage(format!(
            "--frames {}..{} is outside the animation's {count} frames (0..{})",
            range.first,
            range.last,
            count - 1
        ));
    }
    // No frame may be written over a file this command reads.
    match &sink {
        Sink::Pattern(pattern) => {
            for k in range.first..=range.last {
                output::check_not_input(Path::new(&frame_name(pattern, k)?), &inputs)?;
            }
        }
        Sink::Gif(out) => output::check_not_input(out, &inputs)?,
    }

    let todo = (range.last - range.first + 1) as u64;
    let start = std::time::Instant::now();
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(todo),
        if crate::session::quiet() {
            indicatif::ProgressDrawTarget::hidden()
        } else {
            indicatif::ProgressDrawTarget::stderr()
        },
    );
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "{bar:40} {pos}/{len} frames, {elapsed} elapsed, ETA {eta}",
    ) {
        bar.set_style(style);
    }
    // Every frame into the one picture (its memory reused).
    let mut picture = Picture::empty();
    let render = |k: usize, picture: &mut Picture| -> Result<()> {
        let mut camera = flight.pose(k, count).apply(&scene_camera);
        if let Some((center, radius)) = depth {
            fit_depth_range(&mut camera, center, radius);
        }
        renderer
            .render_into(&camera, size, picture)
            .with_context(|| format!("cannot render frame {k}"))
    };
    match &sink {
        Sink::Pattern(pattern) => {
            for k in range.first..=range.last {
                render(k, &mut picture)?;
                let name = PathBuf::from(frame_name(pattern, k)?);
                output::write_picture(&name, &picture)?;
                bar.inc(1);
            }
            bar.finish_and_clear();
            crate::session::report(&format!(
                "wrote {todo} frames: {} to {} ({}x{}, {})",
                frame_name(pattern, range.first)?,
                frame_name(pattern, range.last)?,
                args.size.width,
                args.size.height,
                crate::session::duration_text(start.elapsed())
            ));
        }
        Sink::Gif(out) => {
            let mut gif = GifWriter::new(args.size, args.fps)?;
            for k in range.first..=range.last {
                render(k, &mut picture)?;
                gif.add(&picture)?;
                bar.inc(1);
            }
            let bytes = gif.finish()?;
            output::write_bytes(out, &bytes)?;
            bar.finish_and_clear();
            crate::session::report(&format!(
                "wrote {todo} frames to {} ({}x{}, {})",
                out.display(),
                args.size.width,
                args.size.height,
                crate::session::duration_text(start.elapsed())
            ));
        }
    }
    Ok(())
}

/// An animated GIF built in memory (written at the end, through a
/// temporary file, so that an error leaves no half-written GIF).
struct GifWriter {
    encoder: gif::Encoder<Vec<u8>>,
    width: u16,
    height: u16,
    /// Hundredths of a second per frame.
    delay: u16,
}

impl GifWriter {
    fn new(size: Size, fps: f64) -> Result<GifWriter> {
        let (width, height) = match (u16::try_from(size.width), u16::try_from(size.height)) {
            (Ok(w), Ok(h)) => (w, h),
            _ => return output::usage("a GIF is at most 65535 pixels a side (--size)"),
        };
        let mut encoder =
            gif::Encoder::new(Vec::new(), width, height, &[]).context("cannot start the GIF")?;
        encoder
            .set_repeat(gif::Repeat::Infinite)
            .context("cannot start the GIF")?;
        let delay = (100.0 / fps).round().clamp(1.0, 65535.0) as u16;
        Ok(GifWriter {
            encoder,
            width,
            height,
            delay,
        })
    }

    fn add(&mut self, picture: &Picture) -> Result<()> {
        if (picture.width, picture.height) != (self.width as u32, self.height as u32) {
            bail!("a frame of the wrong size for the GIF");
        }
        // NeuQuant palette per frame (speed 10: the gif crate's balance).
        let mut frame = gif::Frame::from_rgb_speed(self.width, self.height, &picture.rgb, 10);
        frame.delay = self.delay;
        self.encoder
            .write_frame(&frame)
            .context("cannot encode a GIF frame")
    }

    fn finish(self) -> Result<Vec<u8>> {
        self.encoder.into_inner().context("cannot finish the GIF")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_patterns() {
        assert_eq!(frame_name("f/%04d.png", 7).unwrap(), "f/0007.png");
        assert_eq!(frame_name("%d.png", 12345).unwrap(), "12345.png");
        assert_eq!(frame_name("a%%b%3d.png", 5).unwrap(), "a%b  5.png");
        assert!(frame_name("%d%d.png", 1).is_err());
        assert!(frame_name("%s.png", 1).is_err());
        assert!(frame_name("%", 1).is_err());
        assert!(Sink::from_output(Path::new("x.png")).is_err());
        assert!(Sink::from_output(Path::new("x%04d.jpg")).is_err());
        assert_eq!(
            Sink::from_output(Path::new("o/x.GIF")).unwrap(),
            Sink::Gif(PathBuf::from("o/x.GIF"))
        );
        assert_eq!(
            Sink::from_output(Path::new("o/%04d.ppm")).unwrap(),
            Sink::Pattern("o/%04d.ppm".into())
        );
    }

    #[test]
    fn ranges() {
        assert_eq!(
            parse_range("10..19"),
            Ok(FrameRange {
                first: 10,
                last: 19
            })
        );
        assert_eq!(parse_range("3..3").map(|r| r.last), Ok(3));
        for bad in ["19..10", "10", "a..b", "-1..3", "..4", "1...4"] {
            assert!(parse_range(bad).is_err(), "{bad}");
        }
        assert!(parse_fps("0").is_err());
        assert!(parse_fps("inf").is_err());
        assert!(parse_duration("-2").is_err());
        assert_eq!(parse_duration("1.5"), Ok(1.5));
    }

    #[test]
    fn frame_counts_and_times() {
        let path = CameraPath::parse(
            "4 4 4 0 0 0 0 1 0 30\n-4 4 4 0 0 0 0 1 0 30\n-4 4 -4 0 0 0 0 1 0 30\n",
        )
        .unwrap();
        let flight = Flight::Path(path.clone());
        assert_eq!(flight.frame_count(10.0, Some(3.0)), 30);
        assert_eq!(flight.frame_count(24.0, None), 48);
        // The last frame is the last key frame.
        let last = flight.pose(29, 30);
        assert!((last.eye - path.keys()[2].eye).length() < 1e-9);
        assert_eq!(flight.pose(0, 1), path.sample(0.0));
        let orbit = Flight::Orbit(Orbit::around(tiler_scene::DVec3::ZERO, 1.0, 30.0, 1.0));
        assert_eq!(orbit.frame_count(24.0, None), 96);
        // The orbit loops: frame N would be frame 0 again.
        let p0 = orbit.pose(0, 96);
        let p95 = orbit.pose(95, 96);
        assert!((p0.eye - p95.eye).length() > 1e-3);
        assert!((orbit.pose(96, 96).eye - p0.eye).length() < 1e-9);
    }

    #[test]
    fn gif_frames() {
        let size = Size {
            width: 4,
            height: 2,
        };
        let mut gif = GifWriter::new(size, 25.0).unwrap();
        let pic = Picture {
            width: 4,
            height: 2,
            rgb: (0..24).map(|i| (i * 10) as u8).collect(),
        };
        gif.add(&pic).unwrap();
        gif.add(&pic).unwrap();
        let bad = Picture {
            width: 2,
            height: 2,
            rgb: vec![0; 12],
        };
        assert!(gif.add(&bad).is_err());
        let bytes = gif.finish().unwrap();
        assert_eq!(&bytes[..6], b"GIF89a");
        let mut decoder = gif::DecodeOptions::new()
            .read_info(std::io::Cursor::new(bytes))
            .unwrap();
        let mut frames = 0;
        while let Some(f) = decoder.read_next_frame().unwrap() {
            assert_eq!(f.delay, 4);
            frames += 1;
        }
        assert_eq!(frames, 2);
    }
}
