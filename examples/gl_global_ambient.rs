//! §4.1.8 the light model: the global ambient (0.2, 0.3, 0.1), a local
//! viewer, and two-sided lighting of a box with a face removed (whose
//! inside faces are back faces).

#[path = "gl_common/mod.rs"]
mod common;

use tiler_gl::*;

/// A unit box without its +z face, faces counter-clockwise from outside.
fn open_box(gl: &mut Gl) {
    #[rustfmt::skip]
    let faces: [([f32; 3], [[f32; 3]; 4]); 5] = [
        ([1.0, 0.0, 0.0],
         [[1.0, -1.0, 1.0], [1.0, -1.0, -1.0], [1.0, 1.0, -1.0], [1.0, 1.0, 1.0]]),
        ([-1.0, 0.0, 0.0],
         [[-1.0, -1.0, -1.0], [-1.0, -1.0, 1.0], [-1.0, 1.0, 1.0], [-1.0, 1.0, -1.0]]),
        ([0.0, 1.0, 0.0],
         [[-1.0, 1.0, 1.0], [1.0, 1.0, 1.0], [1.0, 1.0, -1.0], [-1.0, 1.0, -1.0]]),
        ([0.0, -1.0, 0.0],
         [[-1.0, -1.0, -1.0], [1.0, -1.0, -1.0], [1.0, -1.0, 1.0], [-1.0, -1.0, 1.0]]),
        ([0.0, 0.0, -1.0],
         [[1.0, -1.0, -1.0], [-1.0, -1.0, -1.0], [-1.0, 1.0, -1.0], [1.0, 1.0, -1.0]]),
    ];
    gl.begin(Primitive::Quads);
    for (n, corners) in faces {
        gl.normal3f(n[0], n[1], n[2]);
        for c in corners {
            gl.vertex3f(c[0], c[1], c[2]);
        }
    }
    gl.end();
}

fn frame(gl: &mut Gl, two_side: bool, local_viewer: bool) -> tiler_render::Picture {
    gl.clear(COLOR_BUFFER_BIT | DEPTH_BUFFER_BIT);
    gl.matrix_mode(MatrixMode::Modelview);
    gl.load_identity();
    gl.look_at(2.5, 3.0, 5.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    gl.light_fv(LIGHT0, LightParam::Position, &[2.0, 4.0, 6.0, 1.0]);
    let amb = [0.2, 0.3, 0.1, 1.0];
    gl.light_model(LightModelParam::Ambient, &amb);
    gl.light_model(
        LightModelParam::LocalViewer,
        &[f32::from(u8::from(local_viewer))],
    );
    gl.light_model(LightModelParam::TwoSide, &[f32::from(u8::from(two_side))]);
    gl.enable(Cap::Lighting);
    gl.enable(Cap::Light(LIGHT0));
    gl.material_fv(
        Face::Front,
        MaterialParam::AmbientAndDiffuse,
        &[0.8, 0.5, 0.3, 1.0],
    );
    gl.material_fv(
        Face::Back,
        MaterialParam::AmbientAndDiffuse,
        &[0.3, 0.5, 0.8, 1.0],
    );
    gl.material_fv(
        Face::FrontAndBack,
        MaterialParam::Specular,
        &[0.5, 0.5, 0.5, 1.0],
    );
    gl.material_f(Face::FrontAndBack, MaterialParam::Shininess, 20.0);
    open_box(gl);
    gl.finish()
}

fn main() {
    let mut gl = Gl::new(400, 300);
    gl.set_threads(2);
    gl.clear_color(0.0, 0.0, 0.0, 1.0);
    gl.enable(Cap::DepthTest);
    gl.matrix_mode(MatrixMode::Projection);
    gl.load_identity();
    gl.perspective(35.0, 400.0 / 300.0, 0.5, 50.0);
    common::save(&frame(&mut gl, false, false), "global_ambient_one_sided");
    common::save(&frame(&mut gl, true, false), "global_ambient_two_sided");
    common::save(&frame(&mut gl, true, true), "global_ambient_local_viewer");
    common::report(&mut gl);
}
