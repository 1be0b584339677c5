//! §4.3.1 painting a texture onto a flat face: the unit's `GL_QUADS` with
//! four `glTexCoord2f`s, textured with the unit's procedural `fakesphere`
//! (§4.3) sampled into a picture, drawn `GL_REPLACE` (a glowing object) and
//! `GL_MODULATE` (the texture paints the reflection coefficients), and a
//! face whose coordinates run past 1 so the texture repeats.

#[path = "gl_common/mod.rs"]
mod common;

use tiler_gl::*;

/// The unit's `fakesphere(s, t)`.
fn fakesphere(s: f32, t: f32) -> f32 {
    let r = ((s - 0.5) * (s - 0.5) + (t - 0.5) * (t - 0.5)).sqrt();
    if r < 0.3 {
        1.0 - r / 0.3 // sphere intensity
    } else {
        0.2 // dark background
    }
}

fn frame(gl: &mut Gl, mode: TexEnvMode, repeat: f32) -> tiler_render::Picture {
    gl.clear(COLOR_BUFFER_BIT | DEPTH_BUFFER_BIT);
    gl.matrix_mode(MatrixMode::Modelview);
    gl.load_identity();
    gl.look_at(1.5, 3.1, 4.0, 1.5, 3.1, 1.5, 0.0, 1.0, 0.0);
    gl.light_fv(LIGHT0, LightParam::Position, &[0.5, 4.0, 3.0, 1.0]);
    gl.light_fv(LIGHT0, LightParam::Diffuse, &[1.0, 0.9, 0.6, 1.0]);
    gl.enable(Cap::Lighting);
    gl.enable(Cap::Light(LIGHT0));
    gl.tex_env(mode);
    gl.enable(Cap::Texture2D);
    gl.normal3f(0.0, 0.0, 1.0);
    let (s, t) = (0.8 * repeat, 0.6 * repeat);
    gl.begin(Primitive::Quads); // defines a quadrilateral face
    gl.tex_coord2f(0.0, 0.0);
    gl.vertex3f(1.0, 2.5, 1.5);
    gl.tex_coord2f(0.0, t);
    gl.vertex3f(1.0, 3.7, 1.5);
    gl.tex_coord2f(s, t);
    gl.vertex3f(2.0, 3.7, 1.5);
    gl.tex_coord2f(s, 0.0);
    gl.vertex3f(2.0, 2.5, 1.5);
    gl.end();
    gl.finish()
}

fn main() {
    let (tw, th) = (256u32, 256u32);
    let mut texels = Vec::with_capacity((tw * th * 3) as usize);
    for j in 0..th {
        for i in 0..tw {
            let g = fakesphere((i as f32 + 0.5) / tw as f32, (j as f32 + 0.5) / th as f32);
            let g = (g * 255.0).round() as u8;
            texels.extend_from_slice(&[g, g, g]);
        }
    }
    let mut gl = Gl::new(400, 300);
    gl.set_threads(2);
    gl.clear_color(0.2, 0.25, 0.3, 1.0);
    gl.enable(Cap::DepthTest);
    gl.matrix_mode(MatrixMode::Projection);
    gl.load_identity();
    gl.perspective(30.0, 400.0 / 300.0, 0.5, 50.0);
    gl.tex_image_2d(0, tw, th, PixelFormat::Rgb, &texels);
    // Level 0 only: a non-mipmap minification filter, or GL finds the
    // texture incomplete and draws it untextured.
    gl.tex_parameter(TexParam::MinFilter, TexValue::Linear);
    gl.tex_parameter(TexParam::WrapS, TexValue::Repeat);
    gl.tex_parameter(TexParam::WrapT, TexValue::Repeat);
    common::save(
        &frame(&mut gl, TexEnvMode::Replace, 1.0),
        "textured_quad_replace",
    );
    common::save(
        &frame(&mut gl, TexEnvMode::Modulate, 1.0),
        "textured_quad_modulate",
    );
    common::save(
        &frame(&mut gl, TexEnvMode::Modulate, 3.0),
        "textured_quad_repeat",
    );
    common::report(&mut gl);
}
