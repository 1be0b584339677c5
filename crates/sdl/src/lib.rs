//! Hill's Scene Description Language: text → `tiler_scene::Scene`.
//!
//! The only crate that reads files (scenes, meshes, pictures).

use std::path::Path;

use tiler_scene::Scene;

/// An error in a scene, with where it happened.
#[derive(Debug, Clone, PartialEq)]
pub struct SdlError {
    pub file: String,
    pub line: u32,
    pub column: u32,
    pub message: String,
}

impl std::fmt::Display for SdlError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}:{}:{}: error: {}",
            self.file, self.line, self.column, self.message
        )
    }
}

impl std::error::Error for SdlError {}

/// Reads a scene file (and the meshes and pictures it names).
pub fn load_file(path: &Path) -> Result<Scene, SdlError> {
    let _ = path;
    Err(SdlError {
        file: path.display().to_string(),
        line: 0,
        column: 0,
        message: "the SDL reader is not written yet".into(),
    })
}

/// Reads a scene from text; `name` is used in messages, files are resolved
/// against `base_dir`, then the working directory.
pub fn parse_str(source: &str, name: &str, base_dir: &Path) -> Result<Scene, SdlError> {
    let _ = (source, base_dir);
    Err(SdlError {
        file: name.into(),
        line: 0,
        column: 0,
        message: "the SDL reader is not written yet".into(),
    })
}
