//! §4.5.1 "Application to fly a camera around a teapot": the unit's
//! program with its `Camera` class (`tiler_scene::Camera`), the keyboard
//! replaced by a fixed list of key presses (`F` forward, `F`−64 = Ctrl-F
//! back, `P` pitch, and the roll and yaw the unit leaves to add), each
//! frame `myDisplay`'s: clear, `glutWireTeapot(1.0)`, swap — written as
//! `target/gl-examples/fly_teapot_NNN.png`.

#[path = "gl_common/mod.rs"]
mod common;

use tiler_gl::*;
use tiler_scene::{Camera, DVec3};

/// `myKeyboard`: the camera is slid or rotated by the key pressed.
fn my_keyboard(cam: &mut Camera, key: u8) {
    const CTRL: u8 = 64;
    match key {
        b'F' => cam.slide(0.0, 0.0, 0.2), // slide camera forward
        k if k == b'F' - CTRL => cam.slide(0.0, 0.0, -0.2), // slide camera back
        b'P' => cam.pitch(-1.0),
        k if k == b'P' - CTRL => cam.pitch(1.0),
        // add roll and yaw controls
        b'R' => cam.roll(5.0),
        k if k == b'R' - CTRL => cam.roll(-5.0),
        b'Y' => cam.yaw(5.0),
        k if k == b'Y' - CTRL => cam.yaw(-5.0),
        _ => {}
    }
}

/// `setModelViewMatrix` and `setShape`: tell "OpenGL" where the camera is.
fn tell_gl(gl: &mut Gl, cam: &Camera) {
    if let tiler_scene::Projection::Perspective {
        view_angle,
        aspect,
        near,
        far,
    } = cam.projection
    {
        gl.matrix_mode(MatrixMode::Projection);
        gl.load_identity();
        gl.perspective(view_angle, aspect, near, far);
    }
    gl.load_camera(cam); // glMatrixMode(GL_MODELVIEW); glLoadMatrixf(m)
}

/// `myDisplay`.
fn my_display(gl: &mut Gl) -> tiler_render::Picture {
    gl.clear(COLOR_BUFFER_BIT | DEPTH_BUFFER_BIT);
    gl.wire_teapot(1.0); // draw the teapot
    gl.swap_buffers() // display the screen just made
}

fn main() {
    let mut gl = Gl::new(640, 480); // glutInitWindowSize(640, 480)
    gl.set_threads(2);
    gl.clear_color(1.0, 1.0, 1.0, 1.0); // background is white
    gl.color3f(0.0, 0.0, 0.0); // set color of stuff
    gl.viewport(0, 0, 640, 480);
    let mut cam = Camera::default();
    cam.set(DVec3::new(4.0, 4.0, 4.0), DVec3::ZERO, DVec3::Y); // make the initial camera
    cam.set_shape(30.0, 64.0 / 48.0, 0.5, 50.0);

    // A flight: forward, pitch, roll, yaw left and right, back off.
    let mut keys = Vec::new();
    keys.extend([b'F'; 8]);
    keys.extend([b'P'; 6]);
    keys.extend([b'R'; 6]);
    keys.extend([b'Y'; 3]);
    keys.extend([b'Y' - 64; 6]);
    keys.extend([b'F' - 64; 10]);
    tell_gl(&mut gl, &cam);
    common::save(&my_display(&mut gl), "fly_teapot_000");
    for (k, key) in keys.into_iter().enumerate() {
        my_keyboard(&mut cam, key);
        tell_gl(&mut gl, &cam); // glutPostRedisplay(): draw it again
        common::save(&my_display(&mut gl), &format!("fly_teapot_{:03}", k + 1));
    }
    common::report(&mut gl);
}
