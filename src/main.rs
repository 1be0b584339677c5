//! `tiler`: renders F. S. Hill's SDL scenes on the CPU through a software
//! OpenGL 1.x fixed-function pipeline. main → cli::run → ExitCode.

mod cli;
mod output;

fn main() -> std::process::ExitCode {
    cli::run()
}
