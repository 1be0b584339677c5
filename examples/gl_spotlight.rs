//! §4.1.8 "Spotlights": GL_SPOT_CUTOFF 45°, GL_SPOT_EXPONENT 4 and the
//! direction (2, 1, −4), on a floor made of many small quads — OpenGL
//! lights vertices, so the cone shows only where there are vertices inside
//! it — and a teapot.

#[path = "gl_common/mod.rs"]
mod common;

use tiler_gl::*;

/// A floor of n × n quads at y = 0 over [−s, s]², normal +y.
fn floor(gl: &mut Gl, n: i32, s: f32) {
    gl.normal3f(0.0, 1.0, 0.0);
    gl.begin(Primitive::Quads);
    let step = 2.0 * s / n as f32;
    for i in 0..n {
        for j in 0..n {
            let (x, z) = (-s + i as f32 * step, -s + j as f32 * step);
            gl.vertex3f(x, 0.0, z);
            gl.vertex3f(x, 0.0, z + step);
            gl.vertex3f(x + step, 0.0, z + step);
            gl.vertex3f(x + step, 0.0, z);
        }
    }
    gl.end();
}

fn main() {
    let mut gl = Gl::new(480, 360);
    gl.set_threads(2);
    gl.clear_color(0.0, 0.0, 0.0, 1.0);
    gl.clear(COLOR_BUFFER_BIT | DEPTH_BUFFER_BIT);
    gl.enable(Cap::DepthTest);
    gl.matrix_mode(MatrixMode::Projection);
    gl.load_identity();
    gl.perspective(40.0, 480.0 / 360.0, 0.5, 50.0);
    gl.matrix_mode(MatrixMode::Modelview);
    gl.load_identity();
    gl.look_at(0.0, 6.0, 9.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0);

    // The source sits up and to the left, so that (2, 1, −4)… reaches the
    // floor: the unit gives only the direction; aim it down as well.
    gl.light_fv(LIGHT0, LightParam::Position, &[-3.0, 5.0, 4.0, 1.0]);
    gl.light_f(LIGHT0, LightParam::SpotCutoff, 45.0); // a cutoff angle 45 degree
    gl.light_f(LIGHT0, LightParam::SpotExponent, 4.0); // ε = 4.0
    let dir = [2.0, -3.0, -4.0]; // the unit's (2, 1, −4), turned down to the floor
    gl.light_fv(LIGHT0, LightParam::SpotDirection, &dir);
    gl.enable(Cap::Lighting);
    gl.enable(Cap::Light(LIGHT0));
    gl.light_model(LightModelParam::Ambient, &[0.05, 0.05, 0.05, 1.0]);

    floor(&mut gl, 60, 5.0);
    gl.material_fv(Face::Front, MaterialParam::Diffuse, &[0.9, 0.6, 0.2, 1.0]);
    gl.material_fv(Face::Front, MaterialParam::Specular, &[0.8, 0.8, 0.8, 1.0]);
    gl.material_f(Face::Front, MaterialParam::Shininess, 30.0);
    gl.translate(0.0, 0.75, 0.0);
    gl.solid_teapot(1.0);
    common::save(&gl.finish(), "spotlight");
    common::report(&mut gl);
}
