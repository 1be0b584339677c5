//! §4.1.8 "colors of a light": GL_LIGHT0 given ambient, diffuse and
//! specular colors of its own, on a shiny teapot.

#[path = "gl_common/mod.rs"]
mod common;

use tiler_gl::*;

fn main() {
    let mut gl = Gl::new(480, 360);
    gl.set_threads(2);
    gl.clear_color(0.0, 0.0, 0.0, 1.0);
    gl.clear(COLOR_BUFFER_BIT | DEPTH_BUFFER_BIT);
    gl.enable(Cap::DepthTest);
    gl.shade_model(ShadeModel::Smooth);
    gl.matrix_mode(MatrixMode::Projection);
    gl.load_identity();
    gl.perspective(30.0, 480.0 / 360.0, 0.5, 50.0);
    gl.matrix_mode(MatrixMode::Modelview);
    gl.load_identity();
    gl.look_at(3.0, 2.0, 4.0, 0.0, 0.1, 0.0, 0.0, 1.0, 0.0);

    let amb0 = [0.2, 0.4, 0.6, 1.0]; // define some colors
    let diff0 = [0.8, 0.9, 0.5, 1.0];
    let spec0 = [1.0, 0.8, 1.0, 1.0];
    gl.light_fv(LIGHT0, LightParam::Ambient, &amb0); // attach them to LIGHT0
    gl.light_fv(LIGHT0, LightParam::Diffuse, &diff0);
    gl.light_fv(LIGHT0, LightParam::Specular, &spec0);
    gl.light_fv(LIGHT0, LightParam::Position, &[3.0, 6.0, 5.0, 1.0]);
    gl.enable(Cap::Lighting);
    gl.enable(Cap::Light(LIGHT0));

    gl.material_fv(Face::Front, MaterialParam::Specular, &[1.0, 1.0, 1.0, 1.0]);
    gl.material_f(Face::Front, MaterialParam::Shininess, 50.0);
    gl.solid_teapot(1.0);
    common::save(&gl.finish(), "light_colors");
    common::report(&mut gl);
}
