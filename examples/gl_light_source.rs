//! §4.1.8 "Create a light source": a source at (3, 6, 5) in world
//! coordinates, and the two kinds OpenGL makes from homogeneous
//! coordinates — a local source at (0, 3, 3, 1) and an infinitely remote
//! one in the direction (3, 3, 0, 0).

#[path = "gl_common/mod.rs"]
mod common;

use tiler_gl::*;

fn frame(gl: &mut Gl, position: [f32; 4]) -> tiler_render::Picture {
    gl.clear(COLOR_BUFFER_BIT | DEPTH_BUFFER_BIT);
    gl.matrix_mode(MatrixMode::Modelview);
    gl.load_identity();
    gl.look_at(6.0, 5.0, 8.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    // World coordinates: the position goes through the view matrix now.
    gl.light_fv(LIGHT0, LightParam::Position, &position);
    gl.enable(Cap::Lighting); // enable lighting in general
    gl.enable(Cap::Light(LIGHT0)); // enable source GL_LIGHT0
    gl.solid_sphere(1.0, 48, 24);
    gl.translate(0.0, -1.0, 0.0);
    gl.scale(4.0, 0.05, 4.0);
    gl.solid_cube(1.0);
    gl.finish()
}

fn main() {
    let mut gl = Gl::new(480, 360);
    gl.set_threads(2);
    gl.clear_color(0.1, 0.1, 0.2, 1.0);
    gl.enable(Cap::DepthTest);
    gl.matrix_mode(MatrixMode::Projection);
    gl.load_identity();
    gl.perspective(30.0, 480.0 / 360.0, 0.5, 50.0);

    let my_light_position = [3.0, 6.0, 5.0, 1.0];
    common::save(&frame(&mut gl, my_light_position), "light_source");
    common::save(&frame(&mut gl, [0.0, 3.0, 3.0, 1.0]), "light_source_local");
    common::save(&frame(&mut gl, [3.0, 3.0, 0.0, 0.0]), "light_source_remote");
    common::report(&mut gl);
}
