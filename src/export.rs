//! `tiler export SCENE -o OUT.obj`: the scene's tessellated triangles as a
//! Wavefront OBJ in world coordinates — every shape as the renderer
//! receives it (after its CT; normals by the CT's inverse transpose,
//! renormalized; texture coordinates as drawn), one `o` object per shape,
//! so a scene of Hill's opens in Blender, and a geometry kernel can compute
//! the booleans of the same solids (`scripts/make-csg-refs.sh`).
//!
//! Comments carry what OBJ cannot say, one fact a line, for scripts:
//! `# shading flat|gouraud|phong`, `# shape I ORIGIN KEYWORD` before each
//! object, and `# boolean B EXPR` for each boolean, its leaves named by
//! shape index (`difference(0, union(1, 2))`). The infinite `plane` has
//! points at infinity: it is left out, with a comment.

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use tiler_scene::{Mat3, Scene, ShadeModel};

use crate::args::{ReadArgs, SceneEdits};
use crate::output;
use crate::scene_input::read_scene_with;
use crate::session::report;

#[derive(Debug, Args)]
pub struct ExportArgs {
    /// The scene file (.sdl or .dat), - for standard input; without it, the
    /// built-in lit teapot.
    pub scene: Option<PathBuf>,
    /// The OBJ file to write (- for standard output).
    #[arg(short, long, value_name = "OUT.obj")]
    pub output: PathBuf,
    #[command(flatten)]
    pub edits: SceneEdits,
    #[command(flatten)]
    pub read: ReadArgs,
}

/// Runs `tiler export`.
pub fn run(args: ExportArgs) -> Result<()> {
    let scene = read_scene_with(
        args.scene.as_deref(),
        &args.edits.extras(),
        args.read.lenient,
    )?;
    let scene_file: Vec<PathBuf> = args.scene.iter().cloned().collect();
    output::check_not_input(&args.output, &scene_file)?;
    output::check_not_input(&args.output, &scene.files_read)?;
    let text = to_obj(&scene);
    output::write_bytes(&args.output, text.as_bytes())?;
    let what = if args.output.as_os_str() == "-" {
        "OBJ to standard output".to_string()
    } else {
        args.output.display().to_string()
    };
    report(&format!(
        "wrote {what} ({} shapes, {} triangles)",
        scene.shapes.iter().filter(|s| !s.is_plane).count(),
        scene
            .shapes
            .iter()
            .filter(|s| !s.is_plane)
            .map(|s| s.mesh.triangle_count())
            .sum::<usize>()
    ));
    Ok(())
}

/// An OBJ name: letters, digits, `.`, `_` and `-` kept, others `_`.
fn obj_name(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "._-".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// The scene as OBJ text (see the module's documentation).
pub fn to_obj(scene: &Scene) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "# tiler export of '{}': world coordinates, one object per shape",
        scene.name
    );
    let shading = match scene.settings.shade_model {
        ShadeModel::Flat => "flat",
        ShadeModel::Gouraud => "gouraud",
        ShadeModel::Phong => "phong",
    };
    let _ = writeln!(o, "# shading {shading}");
    for (b, e) in scene.booleans.iter().enumerate() {
        let _ = writeln!(o, "# boolean {b} {}", e.to_text(&|s| s.to_string()));
    }
    // OBJ indices are 1-based and count over the whole file.
    let mut base = 1usize;
    for (i, shape) in scene.shapes.iter().enumerate() {
        let keyword = shape.name.split_whitespace().next().unwrap_or("shape");
        if shape.is_plane {
            let _ = writeln!(
                o,
                "# shape {i} {} {keyword}: left out (the plane's points are at infinity)",
                shape.origin
            );
            continue;
        }
        let _ = writeln!(o, "# shape {i} {} {keyword}", shape.origin);
        let _ = writeln!(o, "o {}_{}", i, obj_name(&shape.name));
        let m = shape.world_from_object.as_dmat4();
        let normal_m = {
            let l = Mat3::from_mat4(shape.world_from_object).as_dmat3();
            if l.determinant() == 0.0 {
                l
            } else {
                l.inverse().transpose()
            }
        };
        let mesh = &shape.mesh;
        for p in &mesh.positions {
            let w = m * p.as_dvec4();
            let v = w.truncate() / w.w;
            let _ = writeln!(o, "v {} {} {}", v.x, v.y, v.z);
        }
        for t in &mesh.texcoords {
            let _ = writeln!(o, "vt {} {}", t.x, t.y);
        }
        for n in &mesh.normals {
            let n = (normal_m * n.as_dvec3()).normalize_or_zero();
            let _ = writeln!(o, "vn {} {} {}", n.x, n.y, n.z);
        }
        for t in &mesh.triangles {
            let [a, b, c] = t.map(|k| k as usize + base);
            let _ = writeln!(o, "f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}");
        }
        base += mesh.positions.len();
    }
    o
}
