//! Determinism: the pictures are byte-identical for any thread count
//! (tiles own disjoint pixels; within a tile triangles keep submission
//! order). Runs the built binary, as a user would.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::Command;

fn render(scene: Option<&Path>, size: &str, threads: usize, out: &Path) -> Vec<u8> {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_tiler"));
    cmd.arg("render");
    if let Some(scene) = scene {
        cmd.arg(scene);
    }
    let status = cmd
        .args([
            "--quiet",
            "--size",
            size,
            "--threads",
            &threads.to_string(),
            "-o",
        ])
        .arg(out)
        .status()
        .expect("run tiler");
    assert!(
        status.success(),
        "tiler render {scene:?} --threads {threads} failed: {status}"
    );
    std::fs::read(out).expect("read the picture")
}

fn check(label: &str, scene: Option<PathBuf>, size: &str, thread_counts: &[usize]) {
    let dir = common::output_dir("threads");
    let first = render(
        scene.as_deref(),
        size,
        thread_counts[0],
        &dir.join(format!("{label}.t{}.png", thread_counts[0])),
    );
    for &n in &thread_counts[1..] {
        let other = render(
            scene.as_deref(),
            size,
            n,
            &dir.join(format!("{label}.t{n}.png")),
        );
        assert!(
            first == other,
            "{label}: --threads {} and --threads {n} give different PNGs (see {})",
            thread_counts[0],
            dir.display()
        );
    }
}

#[test]
fn default_scene_is_identical_on_1_2_and_3_threads() {
    check("teapot", None, "640x480", &[1, 2, 3]);
}

#[test]
fn fixture_scenes_are_identical_on_1_and_2_threads() {
    let scenes = common::tests_dir().join("scenes").join("foundation");
    for name in [
        "eight_lights",
        "shading_phong",
        "meshes",
        "plane",
        "wire",
        "behind_eye",
    ] {
        check(
            name,
            Some(scenes.join(format!("{name}.sdl"))),
            "320x240",
            &[1, 2],
        );
    }
}

#[test]
fn texture_and_shadow_scenes_are_identical_on_1_2_and_3_threads() {
    for (set, name) in [
        ("textures", "plane_mipmap"),
        ("textures", "bump"),
        ("textures", "envmap_phong"),
        ("textures", "perspective_F"),
        ("shadows", "projected_textured"),
        ("shadows", "buffer_point_gouraud"),
        ("shadows", "buffer_textured_phong"),
    ] {
        let scene = common::tests_dir()
            .join("scenes")
            .join(set)
            .join(format!("{name}.sdl"));
        check(name, Some(scene), "320x240", &[1, 2, 3]);
    }
}

/// An odd size whose tiles do not divide it evenly, on many threads.
#[test]
fn odd_size_is_identical_on_1_and_7_threads() {
    let scene = common::tests_dir().join("scenes/foundation/shapes_curved.sdl");
    check("shapes_curved_odd", Some(scene), "333x217", &[1, 7]);
}
