//! What every command of one run shares: the scene budgets and `--quiet`
//! (global options, set once by `cli::run` before the command starts) and
//! the one line a command prints on success.

use std::path::Path;
use std::time::Duration;

use tiler_sdl::Limits;

use crate::output;

/// The budgets of this run (the options', set once by `cli::run`).
pub static LIMITS: std::sync::OnceLock<Limits> = std::sync::OnceLock::new();

/// The budgets every scene of this run is read within.
pub fn limits() -> Limits {
    LIMITS.get().copied().unwrap_or_default()
}

/// `--quiet`, set once by `cli::run`.
pub static QUIET: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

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
