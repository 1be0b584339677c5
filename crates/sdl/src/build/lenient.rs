//! The lenient read and the warnings: what Hill's own reader skips, tiler
//! skips too when asked, and says so once per place.
//!
//! A skippable error (marked by `skippable` where it is made) becomes a
//! warning with the error's place and message, and the reader goes on at
//! the next statement keyword, as Hill's `getObject` loop does with a word
//! it does not know. Files that cannot be opened are handled where they are
//! read (the shape drawn without its mesh, the shape untextured), so that a
//! boolean keeps its two objects. The same place and message warn once,
//! however often a macro runs them. Hill's ray-tracer fields are mentioned
//! once (they are read and kept, and draw nothing here). In both modes a
//! scene with shapes and no light source gets a warning for the whole
//! file: OpenGL lighting with no light leaves emission and global ambient.

use super::{Reader, Result};
use crate::statements::{self, Part, Statement, STATEMENTS};
use crate::{SdlError, Warning};

impl Reader<'_> {
    /// Gives a warning for `e`'s place: its message, then `then` (what the
    /// reader did about it).
    pub(super) fn warn(&mut self, e: &SdlError, then: &str) {
        let warning = Warning {
            file: e.file.clone(),
            line: e.line,
            column: e.column,
            message: format!("{}; {then}", e.message),
        };
        if self.warned.insert(warning.clone()) {
            self.warnings.push(warning);
        }
    }

    /// `e` itself, unless the read is lenient and `e` is skippable: then a
    /// warning, and the statement at `stmt` is skipped up to the next
    /// statement keyword.
    pub(super) fn skip_or_fail(&mut self, stmt: usize, e: Box<SdlError>) -> Result<()> {
        if !(self.lenient && e.skippable) {
            return Err(e);
        }
        while self.pos < self.end && statements::lookup(&self.toks[self.pos].text).is_none() {
            self.pos += 1;
        }
        let then = match self.pos.saturating_sub(stmt + 1) {
            0 => "skipped".to_string(),
            1 => "skipped with the word after it".to_string(),
            n => format!("skipped with the {n} words after it"),
        };
        self.warn(&e, &then);
        Ok(())
    }

    /// Under a lenient read, a file that cannot be opened (`e`) is skipped
    /// with a warning (`None`); otherwise it is the error.
    pub(super) fn skip_file<T>(&mut self, found: Result<T>, without: &str) -> Result<Option<T>> {
        match found {
            Ok(x) => Ok(Some(x)),
            Err(e) if self.lenient && e.skippable => {
                self.warn(&e, without);
                Ok(None)
            }
            Err(e) => Err(e),
        }
    }

    /// The first of Hill's ray-tracer fields a lenient read meets is
    /// mentioned, once for them all.
    pub(super) fn mention_ray_tracer(&mut self, stmt: usize, st: &Statement) {
        if self.ray_tracer_mentioned || st.part() != Part::RayTracer {
            return;
        }
        self.ray_tracer_mentioned = true;
        let fields: Vec<&str> = STATEMENTS
            .iter()
            .filter(|s| s.part() == Part::RayTracer)
            .map(|s| s.keyword)
            .collect();
        let t = &self.toks[stmt];
        let e = SdlError::new(
            self.file,
            t.line,
            t.col,
            format!(
                "'{}' is one of Hill's ray-tracer fields ({})",
                t.text,
                fields.join(", ")
            ),
        );
        self.warn(
            &e,
            "read and ignored, as by Hill's OpenGL reader (said once for them all)",
        );
    }

    /// A scene with shapes and no light source: lit surfaces show only
    /// their emission and the global ambient (a warning in both modes).
    pub(super) fn warn_if_unlit(&mut self) {
        if !self.scene.lights.is_empty() || self.scene.shapes.is_empty() {
            return;
        }
        let e = SdlError::new(
            self.file,
            0,
            0,
            "the scene has no light source, so its shapes show only their emissive color \
             and the global ambient (often black)",
        );
        self.warn(
            &e,
            "add one with 'light x y z r g b', 'directionalLight dx dy dz r g b' or \
             'cameraLight r g b'",
        );
    }
}
