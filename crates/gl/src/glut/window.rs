//! GLUT's window and its callbacks, so that the unit's programs port call
//! for call (feature `window`, in the default build; re-exported as
//! `tiler_gl::glut::*`):
//!
//! | GLUT | here |
//! |---|---|
//! | `glutInitWindowSize(w, h)`, `glutCreateWindow(title)` | [`Glut::new`]`(title, w, h, state)` |
//! | `glutDisplayFunc(myDisplay)` | [`Glut::display_func`]: `fn(&mut S, &mut Gl) -> Picture`, ending in `gl.swap_buffers()` |
//! | `glutKeyboardFunc(myKeyboard)` | [`Glut::keyboard_func`]: `fn(&mut S, &mut Gl, key: u8, x: i32, y: i32)` |
//! | `glutPostRedisplay()` | after every key (the unit's `myKeyboard` always ends with it), and when the window is uncovered or resized |
//! | `glutMainLoop()` | [`Glut::main_loop`]: returns (with the state) when the window is closed; a callback may end the program with `std::process::exit`, as GLUT programs do |
//!
//! What C keeps in globals (the unit's `Camera cam`) is the state `S` the
//! callbacks share. Keys reach `myKeyboard` as GLUT gives them: the
//! character typed (`f`, `F` with Shift), with Ctrl the control character
//! (`'F' - 64`, 6, which the unit's code tests for), Escape as 27, Return
//! 13, Space 32; the mouse position is in window pixels from the top left.
//! The window is winit's on X11 (XWayland under Wayland), its pictures
//! presented by softbuffer, whole, as `glutSwapBuffers` does.

use std::num::NonZeroU32;
use std::rc::Rc;

use tiler_render::Picture;
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::{ElementState, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::keyboard::{Key, ModifiersState, NamedKey};
use winit::window::{Window, WindowId};

use crate::Gl;

/// `myDisplay`: draws the frame and returns `gl.swap_buffers()`.
pub type DisplayFunc<S> = fn(&mut S, &mut Gl) -> Picture;
/// `myKeyboard(key, x, y)`.
pub type KeyboardFunc<S> = fn(&mut S, &mut Gl, u8, i32, i32);

/// Why the main loop could not run.
#[derive(Debug)]
pub struct GlutError(pub String);

impl std::fmt::Display for GlutError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for GlutError {}

/// A GLUT window: its GL context, the callbacks and the state they share.
pub struct Glut<S> {
    title: String,
    gl: Gl,
    state: S,
    display: Option<DisplayFunc<S>>,
    keyboard: Option<KeyboardFunc<S>>,
}

impl<S> Glut<S> {
    /// `glutInitWindowSize(width, height)` and `glutCreateWindow(title)`:
    /// the window opens when [`Glut::main_loop`] starts.
    pub fn new(title: &str, width: u32, height: u32, state: S) -> Glut<S> {
        Glut {
            title: title.to_string(),
            gl: Gl::new(width, height),
            state,
            display: None,
            keyboard: None,
        }
    }

    /// The GL context, to set state before the loop (the unit's `main`
    /// calls `glClearColor`, `glColor3f`, `glViewport` there).
    pub fn gl(&mut self) -> &mut Gl {
        &mut self.gl
    }

    /// The shared state.
    pub fn state(&mut self) -> &mut S {
        &mut self.state
    }

    /// `glutDisplayFunc`.
    pub fn display_func(&mut self, f: DisplayFunc<S>) {
        self.display = Some(f);
    }

    /// `glutKeyboardFunc`.
    pub fn keyboard_func(&mut self, f: KeyboardFunc<S>) {
        self.keyboard = Some(f);
    }

    /// `glutMainLoop`: opens the window, shows what the display function
    /// draws and calls the keyboard function on every key pressed, until
    /// the window is closed; gives back the state. Without a display (no
    /// `DISPLAY`), an error saying so.
    pub fn main_loop(self) -> Result<S, GlutError> {
        let display_var = std::env::var("DISPLAY").unwrap_or_default();
        if display_var.is_empty() {
            return Err(GlutError(
                "no display: DISPLAY is not set (a GLUT window needs X11 or XWayland)".into(),
            ));
        }
        let event_loop = EventLoop::new().map_err(|_| {
            GlutError(format!(
                "cannot open the X display '{display_var}' (a GLUT window needs X11 or XWayland)"
            ))
        })?;
        let mut app = App {
            glut: self,
            window: None,
            mods: ModifiersState::empty(),
            cursor: (0, 0),
            picture: None,
            failure: None,
        };
        event_loop
            .run_app(&mut app)
            .map_err(|e| GlutError(format!("the window failed: {e}")))?;
        match app.failure {
            Some(e) => Err(e),
            None => Ok(app.glut.state),
        }
    }
}

/// The byte GLUT passes to the keyboard function for a key, if any.
pub fn key_byte(key: &Key, ctrl: bool) -> Option<u8> {
    let byte = match key {
        Key::Named(NamedKey::Escape) => 27,
        Key::Named(NamedKey::Enter) => 13,
        Key::Named(NamedKey::Space) => b' ',
        Key::Named(NamedKey::Tab) => 9,
        Key::Named(NamedKey::Backspace) => 8,
        Key::Character(text) => {
            let mut bytes = text.bytes();
            match (bytes.next(), bytes.next()) {
                (Some(b), None) if b.is_ascii() => b,
                _ => return None,
            }
        }
        _ => return None,
    };
    // With Ctrl a letter becomes its control character, as X11 gives it.
    Some(if ctrl && byte.is_ascii_alphabetic() {
        byte.to_ascii_uppercase() - 64
    } else {
        byte
    })
}

struct Shown {
    window: Rc<Window>,
    surface: softbuffer::Surface<Rc<Window>, Rc<Window>>,
}

struct App<S> {
    glut: Glut<S>,
    window: Option<Shown>,
    mods: ModifiersState,
    cursor: (i32, i32),
    picture: Option<Picture>,
    failure: Option<GlutError>,
}

impl<S> App<S> {
    /// Calls the display function (glutPostRedisplay) and asks for a redraw.
    fn redisplay(&mut self) {
        if let Some(display) = self.glut.display {
            self.picture = Some(display(&mut self.glut.state, &mut self.glut.gl));
        }
        if let Some(shown) = &self.window {
            shown.window.request_redraw();
        }
    }

    fn present(&mut self) {
        let (Some(shown), Some(p)) = (&mut self.window, &self.picture) else {
            return;
        };
        let size = shown.window.inner_size();
        let (Some(w), Some(h)) = (NonZeroU32::new(size.width), NonZeroU32::new(size.height)) else {
            return;
        };
        if shown.surface.resize(w, h).is_err() {
            return;
        }
        let Ok(mut buffer) = shown.surface.buffer_mut() else {
            return;
        };
        let (bw, bh) = (size.width as usize, size.height as usize);
        buffer.fill(0);
        let (pw, ph) = (p.width as usize, p.height as usize);
        for y in 0..ph.min(bh) {
            let row = &p.rgb[y * pw * 3..(y + 1) * pw * 3];
            let out = &mut buffer[y * bw..y * bw + pw.min(bw)];
            for (o, px) in out.iter_mut().zip(row.chunks_exact(3)) {
                *o = (px[0] as u32) << 16 | (px[1] as u32) << 8 | px[2] as u32;
            }
        }
        let _ = buffer.present();
    }
}

impl<S> ApplicationHandler for App<S> {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.window.is_some() {
            return;
        }
        let (w, h) = self.glut.gl.window_size();
        let attrs = Window::default_attributes()
            .with_title(self.glut.title.clone())
            .with_inner_size(PhysicalSize::new(w, h))
            .with_resizable(false);
        let made = (|| -> Result<Shown, String> {
            let window = Rc::new(event_loop.create_window(attrs).map_err(|e| e.to_string())?);
            let context = softbuffer::Context::new(window.clone()).map_err(|e| e.to_string())?;
            let surface =
                softbuffer::Surface::new(&context, window.clone()).map_err(|e| e.to_string())?;
            Ok(Shown { window, surface })
        })();
        match made {
            Ok(shown) => {
                self.window = Some(shown);
                self.redisplay();
            }
            Err(e) => {
                self.failure = Some(GlutError(format!("cannot open the window: {e}")));
                event_loop.exit();
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::RedrawRequested => self.present(),
            WindowEvent::ModifiersChanged(m) => self.mods = m.state(),
            WindowEvent::CursorMoved { position, .. } => {
                self.cursor = (position.x as i32, position.y as i32);
            }
            WindowEvent::KeyboardInput { event, .. } if event.state == ElementState::Pressed => {
                let ctrl = self.mods.control_key();
                let (Some(keyboard), Some(key)) =
                    (self.glut.keyboard, key_byte(&event.logical_key, ctrl))
                else {
                    return;
                };
                let (x, y) = self.cursor;
                keyboard(&mut self.glut.state, &mut self.glut.gl, key, x, y);
                self.redisplay();
            }
            _ => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_as_glut_gives_them() {
        let ch = |s: &str| Key::Character(s.into());
        assert_eq!(key_byte(&ch("f"), false), Some(b'f'));
        assert_eq!(key_byte(&ch("F"), false), Some(b'F'));
        assert_eq!(key_byte(&ch("f"), true), Some(b'F' - 64));
        assert_eq!(key_byte(&ch("F"), true), Some(6));
        assert_eq!(key_byte(&ch("1"), true), Some(b'1'));
        assert_eq!(key_byte(&Key::Named(NamedKey::Escape), false), Some(27));
        assert_eq!(key_byte(&ch("é"), false), None);
        assert_eq!(key_byte(&Key::Named(NamedKey::ArrowUp), false), None);
    }
}
