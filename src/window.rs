//! `tiler view`: fly the unit's camera through a scene in a window (§4.5.1).
//!
//! Two halves. The [`Viewer`] is the program without the window: the scene,
//! one `Renderer` that owns it, kept while only the camera or the window's
//! size changes (its shadow buffers are made once per scene), the camera, the keys' actions (`keys.rs`), snapshots, the
//! recorded path and the reload of a changed scene file; it is compiled and
//! tested in every build. The window (`winit` + `softbuffer`, feature
//! `window`) only turns events into `Viewer` calls and presents its
//! pictures: softbuffer's `present` swaps a finished frame in whole, the
//! double buffering of the unit's `glutSwapBuffers`.
//!
//! The scene file is polled for a new modification time every half second
//! rather than watched: no dependency, and it sees editors that save by
//! writing a new file and renaming it over the old one. A reload that fails
//! keeps the last good scene and picture and shows the message.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant, SystemTime};

use anyhow::{anyhow, Context, Result};
use clap::Args;
use tiler_render::{check_size, Picture, RenderOptions, Renderer, Threads};
use tiler_scene::camera_path::{automatic_depth_range, fit_depth_range, key_line, KeyFrame};
use tiler_scene::{Camera, DVec3, Scene};

use crate::args::{parse_size, ReadArgs, Size, ThreadArgs};
use crate::keys::{self, Action, Move};
use crate::output;

/// How often the scene file's modification time is checked.
pub const RELOAD_POLL: Duration = Duration::from_millis(500);

#[derive(Debug, Args)]
pub struct ViewArgs {
    /// The scene file (.sdl or .dat); without it, the built-in lit teapot.
    pub scene: Option<PathBuf>,
    /// Window size, WIDTHxHEIGHT.
    #[arg(long, value_name = "WxH", default_value = "640x480", value_parser = parse_size)]
    pub size: Size,
    #[command(flatten)]
    pub threads: ThreadArgs,
    #[command(flatten)]
    pub read: ReadArgs,
}

/// The program of `tiler view` without its window.
pub struct Viewer {
    scene_file: Option<PathBuf>,
    /// `--lenient`: the scene (and every reload) read as Hill's reader does.
    lenient: bool,
    /// Names snapshots (`NAME-001.png`) and the path file (`NAME.path`).
    name: String,
    /// The scene, prepared; a reload replaces it.
    renderer: Renderer<Scene>,
    /// The picture's (the window's) size.
    size: (u32, u32),
    /// How many scenes were prepared (the first and every reload).
    #[cfg(test)]
    preparations: usize,
    camera: Camera,
    /// Whether the camera has left the scene's own (a reload then keeps it).
    flown: bool,
    /// The sphere near and far follow when the scene leaves them automatic.
    depth_sphere: Option<(DVec3, f64)>,
    picture: Option<Picture>,
    /// The camera or scene changed since the last render attempt.
    stale: bool,
    /// The picture shows the current camera and scene.
    current: bool,
    frame_time: Option<Duration>,
    /// The last load or render error, shown until the next success.
    error: Option<String>,
    mtime: Option<SystemTime>,
    /// Where snapshots and the path file go.
    folder: PathBuf,
}

fn load(path: Option<&Path>, lenient: bool) -> Result<Scene, String> {
    crate::scene_input::read_scene(path, lenient).map_err(|e| e.message)
}

fn modified(path: Option<&Path>) -> Option<SystemTime> {
    std::fs::metadata(path?).and_then(|m| m.modified()).ok()
}

impl Viewer {
    /// Loads the scene; snapshots and the path file go to `folder`.
    pub fn new(
        scene_file: Option<PathBuf>,
        lenient: bool,
        options: RenderOptions,
        folder: PathBuf,
    ) -> Result<Viewer> {
        let mtime = modified(scene_file.as_deref());
        let scene = crate::scene_input::read_scene(scene_file.as_deref(), lenient)
            .map_err(anyhow::Error::new)?;
        let name = scene_file
            .as_deref()
            .and_then(Path::file_stem)
            .map(|s| s.to_string_lossy().into_owned())
            .filter(|s| !s.is_empty())
            .map(|s| if s == "-" { "stdin".into() } else { s })
            .unwrap_or_else(|| crate::scene_input::DEFAULT_SCENE_NAME.into());
        let size = (options.width, options.height);
        check_size(size.0, size.1).context("cannot prepare the scene")?;
        let threads = Threads::new(options.threads).context("cannot prepare the scene")?;
        let renderer = Renderer::new(scene, threads);
        let camera = renderer.scene_camera(size);
        let depth_sphere = automatic_depth_range(renderer.scene());
        Ok(Viewer {
            scene_file,
            lenient,
            name,
            renderer,
            size,
            #[cfg(test)]
            preparations: 1,
            camera,
            flown: false,
            depth_sphere,
            picture: None,
            stale: true,
            current: false,
            frame_time: None,
            error: None,
            mtime,
            folder,
        })
    }

    pub fn camera(&self) -> &Camera {
        &self.camera
    }

    pub fn name(&self) -> &str {
        &self.name
    }

    #[cfg(test)]
    pub fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }

    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// The last good picture (`None` before the first).
    pub fn picture(&self) -> Option<&Picture> {
        self.picture.as_ref()
    }

    /// Whether the camera moved since the last picture.
    pub fn needs_render(&self) -> bool {
        self.stale
    }

    /// Applies one camera move.
    pub fn apply(&mut self, m: Move) {
        m.apply(&mut self.camera);
        self.camera.orthonormalize();
        if let Some((center, radius)) = self.depth_sphere {
            fit_depth_range(&mut self.camera, center, radius);
        }
        self.flown = true;
        self.changed();
    }

    fn changed(&mut self) {
        self.stale = true;
        self.current = false;
    }

    /// The scene's own camera at the current size.
    fn scene_camera(&self) -> Camera {
        self.renderer.scene_camera(self.size)
    }

    /// A new window size: the next frame is drawn at it by the same
    /// renderer (nothing of the scene is prepared again).
    pub fn resize(&mut self, width: u32, height: u32) {
        if (width, height) == self.size() || width == 0 || height == 0 {
            return;
        }
        match check_size(width, height) {
            Ok(()) => {
                self.size = (width, height);
                self.camera = self.camera.with_aspect(width as f64 / height as f64);
                self.changed();
            }
            // Too large, say: keep drawing at the old size.
            Err(e) => self.error = Some(format!("cannot draw at {width}x{height}: {e}")),
        }
    }

    /// Renders the current view if the camera moved; a failure keeps the
    /// last good picture and is kept in `error`.
    pub fn render(&mut self) -> Result<(), String> {
        if !self.stale {
            return Ok(());
        }
        self.stale = false;
        let start = Instant::now();
        let camera = self.camera;
        // Into the last picture's memory (a failed frame leaves it as it
        // was: `render_into` checks before it draws).
        let picture = self.picture.get_or_insert_with(Picture::empty);
        let result = self
            .renderer
            .render_into(&camera, self.size, picture)
            .map_err(|e| e.to_string());
        if picture.rgb.is_empty() {
            self.picture = None;
        }
        match result {
            Ok(()) => {
                self.frame_time = Some(start.elapsed());
                self.current = true;
                self.error = None;
                Ok(())
            }
            Err(e) => {
                let msg = format!("cannot render: {e}");
                self.error = Some(msg.clone());
                Err(msg)
            }
        }
    }

    /// Reloads the scene if its file has a new modification time. Returns
    /// `Some(Ok)` after a reload, `Some(Err(message))` after a failed one.
    pub fn poll_reload(&mut self) -> Option<Result<(), String>> {
        let file = self.scene_file.clone()?;
        let now = modified(Some(&file));
        if now.is_none() || now == self.mtime {
            return None;
        }
        self.mtime = now;
        Some(match load(Some(&file), self.lenient) {
            Ok(scene) => {
                self.depth_sphere = automatic_depth_range(&scene);
                self.renderer.set_scene(scene);
                #[cfg(test)]
                {
                    self.preparations += 1;
                }
                if !self.flown {
                    self.camera = self.scene_camera();
                }
                self.error = None;
                self.changed();
                Ok(())
            }
            Err(e) => {
                self.error = Some(e.clone());
                Err(e)
            }
        })
    }

    /// Back to the scene's own camera.
    pub fn reset(&mut self) {
        self.camera = self.scene_camera();
        self.flown = false;
        self.changed();
    }

    /// Saves the current view as `NAME-NNN.png` (the first number not taken)
    /// and returns its path.
    pub fn snapshot(&mut self) -> Result<PathBuf> {
        let _ = self.render();
        let picture = match &self.picture {
            Some(p) if self.current => p,
            _ => {
                let why = self.error.as_deref().unwrap_or("nothing rendered yet");
                return Err(anyhow!("the current view could not be rendered: {why}"));
            }
        };
        let path = next_free(&self.folder, &self.name);
        output::write_picture(&path, picture)?;
        Ok(path)
    }

    /// Appends the camera as a key frame to `NAME.path` and returns the
    /// file and the line.
    pub fn record(&self) -> Result<(PathBuf, String)> {
        use std::io::Write;
        let path = self.folder.join(format!("{}.path", self.name));
        let line = key_line(&KeyFrame::from_camera(&self.camera));
        let new = !path.exists();
        let mut file = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(&path)
            .with_context(|| format!("cannot open '{}'", path.display()))?;
        let mut text = String::new();
        if new {
            text.push_str(&format!(
                "# camera path of {} (tiler view): ex ey ez  lx ly lz  ux uy uz  viewAngle\n",
                self.name
            ));
        }
        text.push_str(&line);
        text.push('\n');
        file.write_all(text.as_bytes())
            .with_context(|| format!("cannot write '{}'", path.display()))?;
        Ok((path, line))
    }

    /// The window title: scene, frame time, camera, and an error if any.
    pub fn title(&self) -> String {
        let c = &self.camera;
        let ms = self
            .frame_time
            .map(|t| format!("{:.1} ms", t.as_secs_f64() * 1e3))
            .unwrap_or_else(|| "-".into());
        let mut t = format!(
            "tiler view - {} - {ms} - eye ({:.2}, {:.2}, {:.2}) look ({:.2}, {:.2}, {:.2})",
            self.name, c.eye.x, c.eye.y, c.eye.z, -c.n.x, -c.n.y, -c.n.z
        );
        if let Some(e) = &self.error {
            let first = e.lines().next().unwrap_or("");
            t.push_str(&format!(" - ERROR: {first}"));
        }
        t
    }

    /// Does what a key asks; returns false for Quit. Prints what happened
    /// (the camera after every key, for tests and for the record).
    pub fn act(&mut self, action: Action) -> bool {
        match action {
            Action::Camera(m) => self.apply(m),
            Action::Reset => self.reset(),
            Action::Snapshot => match self.snapshot() {
                Ok(p) => println!("saved {}", p.display()),
                Err(e) => eprintln!("tiler view: cannot save a snapshot: {e:#}"),
            },
            Action::Record => match self.record() {
                Ok((p, line)) => println!("recorded {}: {line}", p.display()),
                Err(e) => eprintln!("tiler view: cannot record: {e:#}"),
            },
            Action::Help => println!("{}", keys::HELP),
            Action::Quit => return false,
        }
        println!("{}", keys::camera_line(&self.camera));
        true
    }
}

/// `folder/NAME-NNN.png` with the smallest NNN ≥ 1 not taken.
pub fn next_free(folder: &Path, name: &str) -> PathBuf {
    (1u64..)
        .map(|i| folder.join(format!("{name}-{i:03}.png")))
        .find(|p| !p.exists())
        .unwrap_or_else(|| folder.join(format!("{name}.png")))
}

/// Runs `tiler view`.
pub fn run(args: ViewArgs) -> Result<()> {
    #[cfg(feature = "window")]
    {
        shell::run(args)
    }
    #[cfg(not(feature = "window"))]
    {
        let _ = args;
        anyhow::bail!(
            "this tiler was built without its window (--no-default-features): \
             install it with `cargo install --locked --path .` for `tiler view`"
        )
    }
}

/// Why `tiler view` cannot open a window here, from the display variables
/// (`DISPLAY`, `WAYLAND_DISPLAY`), in one line; `None` when an X display is
/// named. The window speaks X11 only (winit's X11 backend, the X libraries
/// loaded at run time), so a Wayland session needs XWayland.
pub fn missing_display(display: Option<&str>, wayland: Option<&str>) -> Option<String> {
    let set = |v: Option<&str>| v.is_some_and(|v| !v.is_empty());
    if set(display) {
        return None;
    }
    Some(if set(wayland) {
        "no X display: DISPLAY is not set in this Wayland session \
         (tiler view needs X11 or XWayland)"
            .to_string()
    } else {
        "no display: DISPLAY is not set (tiler view needs X11 or XWayland; \
         without a screen, `tiler render` and `tiler animate` write pictures)"
            .to_string()
    })
}

#[cfg(feature = "window")]
mod shell {
    //! The window: winit events in, softbuffer frames out.

    use std::num::NonZeroU32;
    use std::rc::Rc;
    use std::time::Instant;

    use anyhow::{anyhow, Result};
    use winit::application::ApplicationHandler;
    use winit::dpi::PhysicalSize;
    use winit::event::{ElementState, MouseButton, StartCause, WindowEvent};
    use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
    use winit::keyboard::{KeyCode, ModifiersState, PhysicalKey};
    use winit::window::{Window, WindowId};

    use super::{ViewArgs, Viewer, RELOAD_POLL};
    use crate::keys::{self, Key, Modifiers};
    use tiler_render::RenderOptions;

    struct Gfx {
        window: Rc<Window>,
        surface: softbuffer::Surface<Rc<Window>, Rc<Window>>,
    }

    struct App {
        viewer: Viewer,
        gfx: Option<Gfx>,
        mods: ModifiersState,
        drag: Option<(f64, f64)>,
        cursor: (f64, f64),
        next_poll: Instant,
        shown_title: String,
        failure: Option<anyhow::Error>,
    }

    fn key_of(code: KeyCode) -> Option<Key> {
        use KeyCode as K;
        let c = match code {
            K::ArrowUp => return Some(Key::Up),
            K::ArrowDown => return Some(Key::Down),
            K::ArrowLeft => return Some(Key::Left),
            K::ArrowRight => return Some(Key::Right),
            K::Space => return Some(Key::Space),
            K::Escape => return Some(Key::Escape),
            K::Home => return Some(Key::Home),
            K::Digit0 | K::Numpad0 => '0',
            K::KeyA => 'a',
            K::KeyD => 'd',
            K::KeyF => 'f',
            K::KeyH => 'h',
            K::KeyP => 'p',
            K::KeyR => 'r',
            K::KeyS => 's',
            K::KeyU => 'u',
            K::KeyW => 'w',
            K::KeyY => 'y',
            _ => return None,
        };
        Some(Key::Char(c))
    }

    impl App {
        fn present(&mut self) {
            let Some(gfx) = &mut self.gfx else { return };
            let size = gfx.window.inner_size();
            let (Some(w), Some(h)) = (NonZeroU32::new(size.width), NonZeroU32::new(size.height))
            else {
                return;
            };
            if let Err(e) = gfx.surface.resize(w, h) {
                eprintln!("tiler view: {e}");
                return;
            }
            let mut buffer = match gfx.surface.buffer_mut() {
                Ok(b) => b,
                Err(e) => {
                    eprintln!("tiler view: {e}");
                    return;
                }
            };
            let (bw, bh) = (size.width as usize, size.height as usize);
            buffer.fill(0x0040_4040);
            if let Some(p) = self.viewer.picture() {
                let (pw, ph) = (p.width as usize, p.height as usize);
                for y in 0..ph.min(bh) {
                    let row = &p.rgb[y * pw * 3..(y + 1) * pw * 3];
                    let out = &mut buffer[y * bw..y * bw + pw.min(bw)];
                    for (o, px) in out.iter_mut().zip(row.chunks_exact(3)) {
                        *o = (px[0] as u32) << 16 | (px[1] as u32) << 8 | px[2] as u32;
                    }
                }
            }
            if let Err(e) = buffer.present() {
                eprintln!("tiler view: {e}");
            }
        }

        fn update_title(&mut self) {
            let Some(gfx) = &self.gfx else { return };
            let title = self.viewer.title();
            if title != self.shown_title {
                gfx.window.set_title(&title);
                self.shown_title = title;
            }
        }

        fn redraw_if_needed(&mut self) {
            if self.viewer.needs_render() {
                if let Err(e) = self.viewer.render() {
                    eprintln!("tiler view: {e}");
                }
                if let Some(gfx) = &self.gfx {
                    gfx.window.request_redraw();
                }
            }
            self.update_title();
        }
    }

    impl ApplicationHandler for App {
        fn resumed(&mut self, event_loop: &ActiveEventLoop) {
            if self.gfx.is_some() {
                return;
            }
            let (w, h) = self.viewer.size();
            let attrs = Window::default_attributes()
                .with_title(self.viewer.title())
                .with_inner_size(PhysicalSize::new(w, h));
            let made = (|| -> Result<Gfx> {
                let window = Rc::new(event_loop.create_window(attrs)?);
                let context =
                    softbuffer::Context::new(window.clone()).map_err(|e| anyhow!("{e}"))?;
                let surface = softbuffer::Surface::new(&context, window.clone())
                    .map_err(|e| anyhow!("{e}"))?;
                Ok(Gfx { window, surface })
            })();
            match made {
                Ok(gfx) => {
                    self.gfx = Some(gfx);
                    self.redraw_if_needed();
                }
                Err(e) => {
                    self.failure = Some(e.context("cannot open the window"));
                    event_loop.exit();
                }
            }
        }

        fn new_events(&mut self, _event_loop: &ActiveEventLoop, cause: StartCause) {
            if matches!(cause, StartCause::ResumeTimeReached { .. })
                || Instant::now() >= self.next_poll
            {
                self.next_poll = Instant::now() + RELOAD_POLL;
                match self.viewer.poll_reload() {
                    Some(Ok(())) => eprintln!("tiler view: reloaded {}", self.viewer.name()),
                    Some(Err(e)) => {
                        eprintln!("tiler view: reload failed, keeping the last good scene:\n{e}")
                    }
                    None => {}
                }
            }
        }

        fn window_event(
            &mut self,
            event_loop: &ActiveEventLoop,
            _id: WindowId,
            event: WindowEvent,
        ) {
            match event {
                WindowEvent::CloseRequested => event_loop.exit(),
                WindowEvent::Resized(size) => {
                    self.viewer.resize(size.width, size.height);
                    if let Some(gfx) = &self.gfx {
                        gfx.window.request_redraw();
                    }
                }
                WindowEvent::RedrawRequested => self.present(),
                WindowEvent::ModifiersChanged(m) => self.mods = m.state(),
                WindowEvent::KeyboardInput { event, .. } => {
                    if event.state != ElementState::Pressed {
                        return;
                    }
                    let PhysicalKey::Code(code) = event.physical_key else {
                        return;
                    };
                    let Some(key) = key_of(code) else { return };
                    let mods = Modifiers {
                        ctrl: self.mods.control_key(),
                        shift: self.mods.shift_key(),
                    };
                    if let Some(action) = keys::action(key, mods) {
                        if !self.viewer.act(action) {
                            event_loop.exit();
                        }
                    }
                }
                WindowEvent::MouseInput {
                    state,
                    button: MouseButton::Left,
                    ..
                } => {
                    self.drag = (state == ElementState::Pressed).then_some(self.cursor);
                }
                WindowEvent::CursorMoved { position, .. } => {
                    self.cursor = (position.x, position.y);
                    if let Some((x0, y0)) = self.drag {
                        let (dx, dy) = (position.x - x0, position.y - y0);
                        if dx != 0.0 || dy != 0.0 {
                            for m in keys::drag(dx, dy) {
                                self.viewer.apply(m);
                            }
                            self.drag = Some(self.cursor);
                            println!("{}", keys::camera_line(self.viewer.camera()));
                        }
                    }
                }
                _ => {}
            }
        }

        fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
            self.redraw_if_needed();
            event_loop.set_control_flow(ControlFlow::WaitUntil(self.next_poll));
        }
    }

    pub fn run(args: ViewArgs) -> Result<()> {
        let threads = args.threads.count();
        let options = RenderOptions {
            width: args.size.width,
            height: args.size.height,
            threads,
        };
        let folder = std::env::current_dir().unwrap_or_else(|_| ".".into());
        let display = std::env::var("DISPLAY").ok();
        let wayland = std::env::var("WAYLAND_DISPLAY").ok();
        if let Some(why) = super::missing_display(display.as_deref(), wayland.as_deref()) {
            return Err(anyhow!(why));
        }
        let viewer = Viewer::new(args.scene, args.read.lenient, options, folder)?;
        // winit's own message names its source file: say it in one line.
        let event_loop = EventLoop::new().map_err(|_| {
            anyhow!(
                "cannot open the X display '{}' (tiler view needs X11 or XWayland)",
                display.unwrap_or_default()
            )
        })?;
        eprintln!(
            "tiler view: {} - press H for the keys, Esc to quit",
            viewer.name()
        );
        println!("{}", keys::camera_line(viewer.camera()));
        let mut app = App {
            viewer,
            gfx: None,
            mods: ModifiersState::empty(),
            drag: None,
            cursor: (0.0, 0.0),
            next_poll: Instant::now() + RELOAD_POLL,
            shown_title: String::new(),
            failure: None,
        };
        event_loop
            .run_app(&mut app)
            .map_err(|e| anyhow!("the window failed: {e}"))?;
        match app.failure {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("tiler-view-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    const SCENE: &str = "camera 4 4 4 0 0 0 0 1 0\nbackground 1 1 1\ncube\n";

    fn viewer(dir: &Path) -> Viewer {
        let file = dir.join("box.sdl");
        std::fs::write(&file, SCENE).unwrap();
        let options = RenderOptions {
            width: 32,
            height: 24,
            threads: 1,
        };
        Viewer::new(Some(file), false, options, dir.to_path_buf()).unwrap()
    }

    #[test]
    fn keys_move_the_camera_and_record_a_path() {
        let dir = temp("record");
        let mut v = viewer(&dir);
        assert_eq!(v.name(), "box");
        let start = v.camera().eye;
        assert!(v.act(Action::Camera(Move::Slide(0.0, 0.0, -0.2))));
        assert!(((start - v.camera().eye).length() - 0.2).abs() < 1e-12);
        v.record().unwrap();
        v.act(Action::Camera(Move::Yaw(10.0)));
        let (file, line) = v.record().unwrap();
        assert_eq!(file, dir.join("box.path"));
        let text = std::fs::read_to_string(&file).unwrap();
        assert!(text.ends_with(&format!("{line}\n")));
        let path = tiler_scene::camera_path::CameraPath::parse(&text).unwrap();
        assert_eq!(path.keys().len(), 2);
        let back = path.sample(1.0).apply(v.camera());
        assert!((back.n - v.camera().n).length() < 1e-12);
        assert!((back.eye - v.camera().eye).length() < 1e-12);
        assert!(!v.act(Action::Quit));
        v.reset();
        assert_eq!(v.camera().eye, start);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn near_and_far_follow_an_automatic_camera() {
        let dir = temp("depth");
        let file = dir.join("auto.sdl");
        std::fs::write(&file, "cube\n").unwrap();
        let options = RenderOptions {
            width: 32,
            height: 24,
            threads: 1,
        };
        let mut v = Viewer::new(Some(file), false, options, dir.clone()).unwrap();
        let near = |v: &Viewer| match v.camera().projection {
            tiler_scene::Projection::Perspective { near, .. } => near,
            _ => panic!("perspective expected"),
        };
        let before = near(&v);
        v.apply(Move::Slide(0.0, 0.0, -1.0));
        assert!((near(&v) - (before - 1.0)).abs() < 1e-9);
        // A scene with its own camera keeps its near and far.
        let mut w = viewer(&dir);
        let before = near(&w);
        w.apply(Move::Slide(0.0, 0.0, -1.0));
        assert_eq!(near(&w), before);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn snapshot_names_never_overwrite() {
        let dir = temp("names");
        assert_eq!(next_free(&dir, "s"), dir.join("s-001.png"));
        std::fs::write(dir.join("s-001.png"), b"x").unwrap();
        std::fs::write(dir.join("s-003.png"), b"x").unwrap();
        assert_eq!(next_free(&dir, "s"), dir.join("s-002.png"));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn reload_keeps_the_last_good_scene() {
        let dir = temp("reload");
        let mut v = viewer(&dir);
        assert!(v.poll_reload().is_none(), "nothing changed yet");
        let file = dir.join("box.sdl");
        // A broken scene, with a different modification time.
        std::fs::write(&file, "cube\nnotAKeyword\n").unwrap();
        let f = std::fs::File::options().write(true).open(&file).unwrap();
        f.set_modified(SystemTime::now() + Duration::from_secs(5))
            .unwrap();
        drop(f);
        let err = v.poll_reload().unwrap().unwrap_err();
        assert!(err.contains("box.sdl:2:1"), "{err}");
        assert!(v.title().contains("ERROR"), "{}", v.title());
        assert_eq!(v.camera().eye, tiler_scene::DVec3::new(4.0, 4.0, 4.0));
        // Fixed: reloads, and the scene's new camera is taken (not flown yet).
        std::fs::write(&file, "camera 0 0 9 0 0 0 0 1 0\ncube\n").unwrap();
        let f = std::fs::File::options().write(true).open(&file).unwrap();
        f.set_modified(SystemTime::now() + Duration::from_secs(10))
            .unwrap();
        drop(f);
        v.poll_reload().unwrap().unwrap();
        assert!(v.error().is_none());
        assert_eq!(v.camera().eye, tiler_scene::DVec3::new(0.0, 0.0, 9.0));
        assert!(v.needs_render());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_missing_display_is_one_line() {
        assert_eq!(missing_display(Some(":0"), None), None);
        assert_eq!(missing_display(Some(":1"), Some("wayland-0")), None);
        for (d, w) in [(None, None), (Some(""), None), (None, Some("wayland-0"))] {
            let why = missing_display(d, w).unwrap();
            assert!(
                !why.contains('\n') && why.contains("X11 or XWayland"),
                "{why}"
            );
        }
        assert!(missing_display(None, Some("wayland-0"))
            .unwrap()
            .contains("Wayland session"));
    }

    #[test]
    fn resize_keeps_the_prepared_scene() {
        let dir = temp("resize");
        let mut v = viewer(&dir);
        v.render().unwrap();
        v.resize(64, 32);
        assert_eq!(v.size(), (64, 32));
        v.render().unwrap();
        assert_eq!(v.picture().map(|p| (p.width, p.height)), Some((64, 32)));
        assert_eq!(v.preparations, 1);
        // Shadow maps are the scene's, not the window's: made once.
        let file = dir.join("shadowed.sdl");
        let text = "shadows buffer\nlight 2 3 1 1 1 1\ncamera 4 4 4 0 0 0 0 1 0\ncube\n";
        std::fs::write(&file, text).unwrap();
        let options = RenderOptions {
            width: 32,
            height: 24,
            threads: 1,
        };
        let mut w = Viewer::new(Some(file), false, options, dir.clone()).unwrap();
        assert_eq!(w.renderer.shadow_map_builds(), 1);
        for (width, height) in [(40, 30), (33, 17)] {
            w.resize(width, height);
            w.render().unwrap();
        }
        assert_eq!(w.renderer.shadow_map_builds(), 1);
        assert_eq!(w.renderer.shadow_maps(), 6);
        match v.camera().projection {
            tiler_scene::Projection::Perspective { aspect, .. } => assert_eq!(aspect, 2.0),
            _ => panic!("perspective expected"),
        }
        v.resize(100_000, 10);
        assert_eq!(v.size(), (64, 32));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
