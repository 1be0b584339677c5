//! Reads scene files and prints, per file, its shape and triangle counts or
//! its error as the reader renders it: `cargo run -p tiler-sdl --example
//! sdlcheck -- FILE...` (for comparing with glref's `triangles`).

use std::process::ExitCode;

fn main() -> ExitCode {
    let mut ok = true;
    for arg in std::env::args().skip(1) {
        match tiler_sdl::load_file(std::path::Path::new(&arg)) {
            Ok(s) => println!(
                "{arg}: {} shapes, {} triangles, {} lights",
                s.shapes.len(),
                s.triangle_count(),
                s.lights.len()
            ),
            Err(e) => {
                ok = false;
                print!("{}", e.render());
            }
        }
    }
    if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
