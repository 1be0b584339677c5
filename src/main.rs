//! `tiler`: renders F. S. Hill's SDL scenes on the CPU through a software
//! OpenGL 1.x fixed-function pipeline. main → cli::run → ExitCode.

mod animate;
mod args;
mod cli;
mod compare;
mod export;
mod font;
// Without the window feature (`--no-default-features`, a server build),
// `tiler view` only reports that it is missing: the viewer and its keys are
// then compiled for their tests alone.
#[cfg_attr(not(feature = "window"), allow(dead_code))]
mod keys;
mod output;
mod scene_input;
mod session;
#[cfg_attr(not(feature = "window"), allow(dead_code))]
mod window;

fn main() -> std::process::ExitCode {
    cli::run()
}
