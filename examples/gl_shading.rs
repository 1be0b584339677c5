//! §4.1.7 and §4.2: vertices sent with their normals in a `GL_POLYGON`
//! (the current normal is applied to every vertex after it), and a sphere
//! drawn with `glShadeModel(GL_FLAT)` and `GL_SMOOTH`.

#[path = "gl_common/mod.rs"]
mod common;

use tiler_gl::*;

fn frame(gl: &mut Gl, model: ShadeModel) -> tiler_render::Picture {
    gl.clear(COLOR_BUFFER_BIT | DEPTH_BUFFER_BIT);
    gl.shade_model(model);
    gl.matrix_mode(MatrixMode::Modelview);
    gl.load_identity();
    gl.look_at(0.0, 0.0, 8.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    gl.light_fv(LIGHT0, LightParam::Position, &[-3.0, 2.0, 5.0, 1.0]);
    gl.enable(Cap::Lighting);
    gl.enable(Cap::Light(LIGHT0));
    gl.material_fv(
        Face::FrontAndBack,
        MaterialParam::Specular,
        &[0.6, 0.6, 0.6, 1.0],
    );
    gl.material_f(Face::FrontAndBack, MaterialParam::Shininess, 30.0);

    // The unit's triangle v0 v1 v2 with normals m0 m1 m2.
    let v = [[-2.8, -1.0, 0.0], [-0.4, -1.0, 0.0], [-1.6, 1.2, 0.0]];
    let m = [[-0.6, -0.4, 0.7], [0.6, -0.4, 0.7], [0.0, 0.7, 0.7]];
    gl.begin(Primitive::Polygon);
    for i in 0..3 {
        gl.normal3f(m[i][0], m[i][1], m[i][2]);
        gl.vertex3f(v[i][0], v[i][1], v[i][2]);
    }
    gl.end();

    gl.translate(1.6, 0.0, 0.0);
    gl.solid_sphere(1.2, 16, 8);
    gl.finish()
}

fn main() {
    let mut gl = Gl::new(400, 240);
    gl.set_threads(2);
    gl.clear_color(1.0, 1.0, 1.0, 1.0);
    gl.enable(Cap::DepthTest);
    gl.matrix_mode(MatrixMode::Projection);
    gl.load_identity();
    gl.perspective(40.0, 400.0 / 240.0, 0.5, 50.0);
    common::save(&frame(&mut gl, ShadeModel::Flat), "shading_flat");
    common::save(&frame(&mut gl, ShadeModel::Smooth), "shading_smooth");
    common::report(&mut gl);
}
