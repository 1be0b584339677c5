//! §4.1.9 material properties: `glMaterialfv` for front faces, back faces
//! and both; diffuse, ambient-and-diffuse, specular and emission, on four
//! spheres in one frame.

#[path = "gl_common/mod.rs"]
mod common;

use tiler_gl::*;

fn main() {
    let mut gl = Gl::new(640, 240);
    gl.set_threads(2);
    gl.clear_color(0.15, 0.15, 0.15, 1.0);
    gl.clear(COLOR_BUFFER_BIT | DEPTH_BUFFER_BIT);
    gl.enable(Cap::DepthTest);
    gl.matrix_mode(MatrixMode::Projection);
    gl.load_identity();
    gl.perspective(30.0, 640.0 / 240.0, 0.5, 50.0);
    gl.matrix_mode(MatrixMode::Modelview);
    gl.load_identity();
    gl.look_at(0.0, 0.0, 12.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    gl.light_fv(LIGHT0, LightParam::Position, &[-3.0, 4.0, 6.0, 1.0]);
    gl.enable(Cap::Lighting);
    gl.enable(Cap::Light(LIGHT0));
    let sphere_at = |gl: &mut Gl, x: f64| {
        gl.push_matrix();
        gl.translate(x, 0.0, 0.0);
        gl.solid_sphere(1.0, 40, 20);
        gl.pop_matrix();
    };

    let my_diffuse = [0.8, 0.2, 0.0, 1.0];
    gl.material_fv(Face::Front, MaterialParam::Diffuse, &my_diffuse);
    sphere_at(&mut gl, -4.5);

    gl.material_fv(
        Face::FrontAndBack,
        MaterialParam::AmbientAndDiffuse,
        &[0.2, 0.5, 0.9, 1.0],
    );
    sphere_at(&mut gl, -1.5);

    gl.material_fv(Face::Front, MaterialParam::Specular, &[1.0, 1.0, 1.0, 1.0]);
    gl.material_f(Face::Front, MaterialParam::Shininess, 60.0);
    sphere_at(&mut gl, 1.5);

    // The emissive color glows "independently of any light source".
    gl.material_fv(Face::Front, MaterialParam::Emission, &[0.4, 0.3, 0.0, 1.0]);
    sphere_at(&mut gl, 4.5);

    common::save(&gl.finish(), "materials");
    common::report(&mut gl);
}
