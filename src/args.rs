//! The argument types the commands share, each a clap group a command
//! takes with `#[command(flatten)]` (or a value parser): the picture size,
//! the thread count, the output format, the statements `--set` and
//! `--camera` add, the scene budgets. Every command module imports these
//! from here, and `cli` only assembles the commands, so no command module
//! imports another.

use clap::Args;
use tiler_render::MAX_SIZE;
use tiler_sdl::Limits;

use crate::output;
use crate::scene_input::{self, Extra};

/// `--threads N`: the worker threads of a command that renders.
#[derive(Clone, Copy, Debug, Args)]
pub struct ThreadArgs {
    /// Worker threads [default: the number of CPUs].
    #[arg(long = "threads", value_name = "N", value_parser = parse_threads)]
    pub threads: Option<usize>,
}

impl ThreadArgs {
    /// The number given, else the number of CPUs.
    pub fn count(&self) -> usize {
        self.threads.unwrap_or_else(default_threads)
    }
}

/// How a command reads its scene: `--lenient`.
#[derive(Clone, Copy, Debug, Args)]
pub struct ReadArgs {
    /// Read as Hill's reader does: skip a mesh or picture file that cannot
    /// be opened (the shape drawn without it), an unknown statement (to the
    /// next statement keyword), a statement cut off by the end of the file,
    /// with a warning each, and draw the rest.
    #[arg(long)]
    pub lenient: bool,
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
    #[arg(
        long,
        value_name = "EYE LOOK UP",
        allow_hyphen_values = true,
        value_parser = scene_input::parse_camera
    )]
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

/// `--threads N`: 1 to 1024 (every command's)./// `--threads N`: 1 to 1024 (every command's).
pub fn parse_threads(text: &str) -> Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(n) if (1..=1024).contains(&n) => Ok(n),
        _ => Err(format!(
            "expected a number of threads from 1 to 1024, found '{text}'"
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
    fn threads_and_formats() {
        assert_eq!(parse_threads("2"), Ok(2));
        assert!(parse_threads("0").is_err());
        assert!(parse_threads("two").is_err());
        assert_eq!(parse_format("PPM"), Ok(output::Format::Ppm));
        assert!(parse_format("jpg").is_err());
    }
}
