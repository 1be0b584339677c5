//! §4.1.8 "Moving light sources": the light's position goes through the
//! modelview matrix in effect at `glLightfv`. First the light is rotated
//! around the scene inside push/pop, independently of the camera; then it
//! is given at (0, 0, 0) under the identity, before `gluLookAt`, so it
//! rides with the camera.

#[path = "gl_common/mod.rs"]
mod common;

use tiler_gl::*;

fn draw_the_object(gl: &mut Gl) {
    gl.material_fv(Face::Front, MaterialParam::Specular, &[0.7, 0.7, 0.7, 1.0]);
    gl.material_f(Face::Front, MaterialParam::Shininess, 40.0);
    gl.solid_torus(0.35, 1.0, 24, 48);
    gl.solid_sphere(0.5, 32, 16);
}

fn display_moved_light(gl: &mut Gl, angle: f64) -> tiler_render::Picture {
    let position = [2.0, 1.0, 3.0, 1.0]; // initial light position
    gl.clear(COLOR_BUFFER_BIT | DEPTH_BUFFER_BIT);
    gl.matrix_mode(MatrixMode::Modelview);
    gl.load_identity();
    gl.push_matrix();
    gl.rotate(angle, 0.0, 1.0, 0.0); // move the light
    gl.translate(0.0, 1.0, 0.0);
    gl.light_fv(LIGHT0, LightParam::Position, &position);
    gl.pop_matrix();
    // gluLookAt after the light: here the identity stays the view too, as
    // in the unit's fragment (the light and camera are independent).
    gl.look_at(0.0, 3.0, 5.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    draw_the_object(gl);
    gl.swap_buffers()
}

fn display_camera_light(gl: &mut Gl, eye: [f64; 3]) -> tiler_render::Picture {
    let pos = [0.0, 0.0, 0.0, 1.0];
    gl.clear(COLOR_BUFFER_BIT | DEPTH_BUFFER_BIT);
    gl.matrix_mode(MatrixMode::Modelview);
    gl.load_identity();
    gl.light_fv(LIGHT0, LightParam::Position, &pos); // light at (0,0,0)
    gl.look_at(eye[0], eye[1], eye[2], 0.0, 0.0, 0.0, 0.0, 1.0, 0.0); // moves light and camera
    draw_the_object(gl);
    gl.swap_buffers()
}

fn main() {
    let mut gl = Gl::new(320, 240);
    gl.set_threads(2);
    gl.enable(Cap::DepthTest);
    gl.enable(Cap::Lighting);
    gl.enable(Cap::Light(LIGHT0));
    gl.matrix_mode(MatrixMode::Projection);
    gl.load_identity();
    gl.perspective(40.0, 320.0 / 240.0, 0.5, 50.0);
    for (k, angle) in [0.0, 90.0, 180.0, 270.0].into_iter().enumerate() {
        let pic = display_moved_light(&mut gl, angle);
        common::save(&pic, &format!("moving_light_{k}"));
    }
    for (k, eye) in [[0.0, 3.0, 5.0], [5.0, 1.0, 0.0], [-3.0, 4.0, -3.0]]
        .into_iter()
        .enumerate()
    {
        let pic = display_camera_light(&mut gl, eye);
        common::save(&pic, &format!("camera_light_{k}"));
    }
    common::report(&mut gl);
}
