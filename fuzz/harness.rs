//! The fuzz targets' bodies, shared by the libFuzzer targets of `fuzz/`
//! (`cargo +nightly fuzz run NAME`) and the bounded mutation loop that runs
//! on the stable toolchain in CI (`tests/fuzz.rs`). Each takes any bytes and
//! must return without panicking; the reader's answer is an error with a
//! place, or a scene within small budgets.
#![allow(dead_code)]

use std::path::Path;

use tiler_sdl::Limits;

/// Budgets small enough that one input takes milliseconds.
pub fn small_limits() -> Limits {
    Limits {
        statements: 100_000,
        tokens: 100_000,
        triangles: 200_000,
        shapes: 10_000,
        texels: 1 << 20,
        shadow_texels: 1 << 18,
        file_bytes: 1 << 20,
    }
}

/// An SDL scene's bytes; files it names are looked for in `assets`. Read
/// strictly and leniently: a lenient read fails only where a strict one
/// fails too, gives the same scene where the strict one reads, and its
/// warnings have a place in the input and a short message.
pub fn sdl(data: &[u8], assets: &Path) {
    let options = tiler_sdl::ReadOptions {
        limits: small_limits(),
        lenient: true,
    };
    let strict = tiler_sdl::parse_bytes_with(data, "fuzz.sdl", assets, &small_limits());
    let lines = data.iter().filter(|&&b| b == b'\n').count() as u32 + 1;
    match tiler_sdl::read_bytes(data, "fuzz.sdl", assets, &options) {
        Ok(read) => {
            if let Ok(scene) = &strict {
                assert!(*scene == read.scene, "a lenient read changed the scene");
            }
            for w in &read.warnings {
                assert!(
                    w.line <= lines,
                    "warning at line {} of {lines}: {w}",
                    w.line
                );
                assert!(
                    w.message.len() < 64 * 1024,
                    "{} bytes of warning",
                    w.message.len()
                );
            }
        }
        Err(e) => assert!(strict.is_err(), "only the lenient read failed: {e}"),
    }
    match strict {
        Ok(scene) => {
            let triangles: usize = scene.shapes.iter().map(|s| s.mesh.triangle_count()).sum();
            assert!(triangles as u64 <= small_limits().triangles);
        }
        Err(e) => {
            // an error has a place in the input and a short message
            let lines = data.iter().filter(|&&b| b == b'\n').count() as u32 + 1;
            assert!(e.line <= lines, "line {} of {lines}: {e}", e.line);
            assert!(
                e.render().len() < 64 * 1024,
                "{} bytes of message",
                e.render().len()
            );
        }
    }
}

/// The scene read and rendered at 16x16 on one thread.
pub fn render(data: &[u8], assets: &Path) {
    if let Ok(scene) = tiler_sdl::parse_bytes_with(data, "fuzz.sdl", assets, &small_limits()) {
        let options = tiler_render::RenderOptions {
            width: 16,
            height: 16,
            threads: 1,
        };
        if let Ok(picture) = tiler_render::render(&scene, options) {
            assert_eq!(picture.rgb.len(), 16 * 16 * 3);
        }
    }
}

/// An OBJ file's bytes.
pub fn obj(data: &[u8]) {
    let _ = tiler_sdl::read_mesh_text(&String::from_utf8_lossy(data), true);
}

/// A `.3vn` file's bytes.
pub fn mesh3vn(data: &[u8]) {
    let _ = tiler_sdl::read_mesh_text(&String::from_utf8_lossy(data), false);
}

/// A picture file's bytes (PNG, JPEG, BMP, PPM).
pub fn picture(data: &[u8]) {
    if let Ok(image) = tiler_sdl::decode_picture(data, 1 << 20) {
        assert!(image.width > 0 && image.height > 0);
        assert_eq!(
            image.texels.len(),
            image.width as usize * image.height as usize
        );
    }
}

/// A camera path file's bytes.
pub fn camera_path(data: &[u8]) {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(path) = tiler_scene::camera_path::CameraPath::parse(text) {
            for t in [0.0, 0.25, 0.5, 1.0] {
                let _ = path.sample(t);
            }
        }
    }
}
