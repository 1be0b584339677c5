//! §4.5.1 "Application to fly a camera around a teapot": the unit's
//! program with its `Camera` class (`tiler_scene::Camera`) and GLUT's
//! window (`tiler_gl::glut`): `main` sets the window up, `myDisplay` clears,
//! draws `glutWireTeapot(1.0)` and swaps, `myKeyboard` slides or turns the
//! camera (F forward, Ctrl-F back, P pitch, and the roll R and yaw Y the
//! unit leaves to add; Ctrl reverses; Escape quits) and GLUT redisplays.
//! Each key prints the camera (`eye X Y Z n X Y Z`).
//!
//!     cargo run --release --example gl_fly_teapot
//!
//! With `--frames` (or without a display) it presses a fixed list of keys
//! itself and writes each frame as `target/gl-examples/fly_teapot_NNN.png`.

#[path = "gl_common/mod.rs"]
mod common;

use tiler_gl::glut::Glut;
use tiler_gl::*;
use tiler_scene::{Camera, DVec3};

const CTRL: u8 = 64;

/// `myKeyboard`: the camera is slid or rotated by the key pressed.
fn my_keyboard(cam: &mut Camera, gl: &mut Gl, key: u8, _x: i32, _y: i32) {
    match key.to_ascii_uppercase() {
        b'F' => cam.slide(0.0, 0.0, 0.2), // slide camera forward (the unit's sign: +n)
        k if k == b'F' - CTRL => cam.slide(0.0, 0.0, -0.2), // slide camera back
        b'P' => cam.pitch(-1.0),
        k if k == b'P' - CTRL => cam.pitch(1.0),
        // add roll and yaw controls
        b'R' => cam.roll(5.0),
        k if k == b'R' - CTRL => cam.roll(-5.0),
        b'Y' => cam.yaw(5.0),
        k if k == b'Y' - CTRL => cam.yaw(-5.0),
        27 => std::process::exit(0), // Escape, as GLUT programs quit
        _ => {}
    }
    tell_gl(gl, cam);
    let (e, n) = (cam.eye, cam.n);
    println!(
        "eye {:.6} {:.6} {:.6} n {:.6} {:.6} {:.6}",
        e.x, e.y, e.z, n.x, n.y, n.z
    );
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
fn my_display(_cam: &mut Camera, gl: &mut Gl) -> tiler_render::Picture {
    gl.clear(COLOR_BUFFER_BIT | DEPTH_BUFFER_BIT);
    gl.wire_teapot(1.0); // draw the teapot
    gl.swap_buffers() // display the screen just made
}

fn main() {
    let mut cam = Camera::default();
    cam.set(DVec3::new(4.0, 4.0, 4.0), DVec3::ZERO, DVec3::Y); // make the initial camera
    cam.set_shape(30.0, 64.0 / 48.0, 0.5, 50.0);
    // glutInitWindowSize(640, 480); glutCreateWindow("fly a teapot")
    let mut glut = Glut::new("fly a teapot", 640, 480, cam);
    let gl = glut.gl();
    gl.set_threads(2);
    gl.clear_color(1.0, 1.0, 1.0, 1.0); // background is white
    gl.color3f(0.0, 0.0, 0.0); // set color of stuff
    gl.viewport(0, 0, 640, 480);
    tell_gl(gl, &cam);
    glut.display_func(my_display);
    glut.keyboard_func(my_keyboard);

    let headless = std::env::args().any(|a| a == "--frames")
        || std::env::var("DISPLAY").map_or(true, |d| d.is_empty());
    if !headless {
        match glut.main_loop() {
            Ok(_) => return,
            Err(e) => {
                eprintln!("gl_fly_teapot: {e}");
                std::process::exit(1);
            }
        }
    }
    // No window: press the keys ourselves, a frame each.
    let mut keys = Vec::new();
    keys.extend([b'F'; 8]);
    keys.extend([b'P'; 6]);
    keys.extend([b'R'; 6]);
    keys.extend([b'Y'; 3]);
    keys.extend([b'Y' - CTRL; 6]);
    keys.extend([b'F' - CTRL; 10]);
    let mut cam = *glut.state();
    let mut gl = std::mem::replace(glut.gl(), Gl::new(1, 1));
    common::save(&my_display(&mut cam, &mut gl), "fly_teapot_000");
    for (k, key) in keys.into_iter().enumerate() {
        my_keyboard(&mut cam, &mut gl, key, 0, 0); // then glutPostRedisplay()
        common::save(
            &my_display(&mut cam, &mut gl),
            &format!("fly_teapot_{:03}", k + 1),
        );
    }
    common::report(&mut gl);
}
