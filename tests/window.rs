//! `tiler view` in a real window on a virtual X server: keys fly the camera
//! exactly as the unit's moves, `S` saves snapshots that show the moves, the
//! window shows the same picture, Space records a key frame, the scene
//! reloads when its file changes (and keeps the last good one when the new
//! one is broken), Esc quits.
//!
//! Needs `Xvfb`, `xdotool`, `xdpyinfo` and ImageMagick's `import`
//! (`apt-get install -y --no-install-recommends xvfb xdotool imagemagick
//! x11-utils`); run with `cargo test --release --test integration window::`. Where they
//! are missing the flight is skipped with a message, unless
//! `TILER_WINDOW_TEST=required` (`.ci/run` sets it), which fails instead.
//! Without a display at all, `tiler view` says so in one line (tested
//! everywhere).
#![cfg(feature = "window")]

use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::{channel, Receiver};
use std::time::{Duration, Instant};

const TILER: &str = env!("CARGO_BIN_EXE_tiler");

/// Kills what the test started, whatever happens.
struct Started(Vec<Child>);

impl Drop for Started {
    fn drop(&mut self) {
        for child in self.0.iter_mut().rev() {
            let _ = child.kill();
            let _ = child.wait();
        }
    }
}

fn start_xvfb(started: &mut Started) -> String {
    // -displayfd 1: Xvfb picks a free display and prints its number.
    let mut xvfb = Command::new("Xvfb")
        .args([
            "-displayfd",
            "1",
            "-screen",
            "0",
            "1024x768x24",
            "-nolisten",
            "tcp",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("cannot start Xvfb (apt-get install xvfb)");
    let mut out = xvfb.stdout.take().unwrap();
    started.0.push(xvfb);
    let mut number = String::new();
    let mut byte = [0u8; 1];
    while out.read(&mut byte).unwrap_or(0) == 1 && byte[0] != b'\n' {
        number.push(byte[0] as char);
    }
    let display = format!(":{}", number.trim());
    assert!(display.len() > 1, "Xvfb printed no display number");
    let deadline = Instant::now() + Duration::from_secs(20);
    loop {
        let ok = Command::new("xdpyinfo")
            .args(["-display", &display])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .map(|s| s.success())
            .unwrap_or(false);
        if ok {
            return display;
        }
        assert!(
            Instant::now() < deadline,
            "Xvfb on {display} does not answer"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
}

fn lines_of(stream: impl Read + Send + 'static) -> Receiver<String> {
    let (tx, rx) = channel();
    std::thread::spawn(move || {
        for line in BufReader::new(stream).lines() {
            let Ok(line) = line else { break };
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    rx
}

struct View {
    display: String,
    window: String,
    stdout: Receiver<String>,
    stderr: Receiver<String>,
}

impl View {
    fn xdotool(&self, args: &[&str]) -> String {
        let out = Command::new("xdotool")
            .args(args)
            .env("DISPLAY", &self.display)
            .output()
            .expect("cannot run xdotool (apt-get install xdotool)");
        assert!(out.status.success(), "xdotool {args:?} failed");
        String::from_utf8_lossy(&out.stdout).trim().to_string()
    }

    /// Presses and releases a key (xdotool's names: `f`, `ctrl+f`, `space`).
    fn key(&self, name: &str) {
        self.xdotool(&["keydown", name]);
        std::thread::sleep(Duration::from_millis(40));
        self.xdotool(&["keyup", name]);
        std::thread::sleep(Duration::from_millis(40));
    }

    /// The next stdout line that starts with `prefix`.
    fn expect_out(&self, prefix: &str) -> String {
        expect_line(&self.stdout, prefix, "stdout")
    }

    fn expect_err(&self, prefix: &str) -> String {
        expect_line(&self.stderr, prefix, "stderr")
    }

    /// Presses a key and returns the camera it printed.
    fn camera_after(&self, key: &str) -> Cam {
        self.key(key);
        Cam::parse(&self.expect_out("camera eye"))
    }

    fn title(&self) -> String {
        self.xdotool(&["getwindowname", &self.window])
    }
}

fn expect_line(rx: &Receiver<String>, prefix: &str, what: &str) -> String {
    let deadline = Instant::now() + Duration::from_secs(20);
    let mut seen = Vec::new();
    while let Some(left) = deadline.checked_duration_since(Instant::now()) {
        match rx.recv_timeout(left) {
            Ok(line) if line.starts_with(prefix) => return line,
            Ok(line) => seen.push(line),
            Err(_) => break,
        }
    }
    panic!("no {what} line starting with {prefix:?}; saw {seen:#?}");
}

/// A printed camera: `camera eye X Y Z u … v … n …`.
#[derive(Clone, Copy, Debug)]
struct Cam {
    eye: [f64; 3],
    u: [f64; 3],
    v: [f64; 3],
    n: [f64; 3],
}

impl Cam {
    fn parse(line: &str) -> Cam {
        let x: Vec<f64> = line
            .split_whitespace()
            .filter_map(|w| w.parse().ok())
            .collect();
        assert_eq!(x.len(), 12, "{line}");
        let t = |i: usize| [x[i], x[i + 1], x[i + 2]];
        Cam {
            eye: t(0),
            u: t(3),
            v: t(6),
            n: t(9),
        }
    }
}

fn close(a: [f64; 3], b: [f64; 3], tol: f64) -> bool {
    (0..3).all(|i| (a[i] - b[i]).abs() <= tol)
}

fn add(a: [f64; 3], s: f64, d: [f64; 3]) -> [f64; 3] {
    [a[0] + s * d[0], a[1] + s * d[1], a[2] + s * d[2]]
}

fn decode(path: &Path) -> (u32, u32, Vec<u8>) {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut decoder = png::Decoder::new(BufReader::new(file));
    decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    let channels = info.color_type.samples();
    let rgb = buf
        .chunks_exact(channels)
        .flat_map(|p| match channels {
            1 | 2 => [p[0], p[0], p[0]],
            _ => [p[0], p[1], p[2]],
        })
        .collect();
    (info.width, info.height, rgb)
}

const SCENE: &str = "camera 4 4 4  0 0 0  0 1 0\ncameraShape 30 0.5 50\n\
background 1 1 1\ndrawMode wire\nglobalAmbient 0 0 0\n\
ambient 0 0 0\ndiffuse 0 0 0\nteapot\n";

/// Whether the programs the flight needs are installed; when they are not
/// and `TILER_WINDOW_TEST=required`, a failure.
fn tools_present() -> bool {
    let missing: Vec<&str> = ["Xvfb", "xdotool", "xdpyinfo", "import"]
        .into_iter()
        .filter(|tool| {
            !std::env::var_os("PATH")
                .is_some_and(|path| std::env::split_paths(&path).any(|d| d.join(tool).is_file()))
        })
        .collect();
    if missing.is_empty() {
        return true;
    }
    let required = std::env::var("TILER_WINDOW_TEST").is_ok_and(|v| v == "required");
    assert!(
        !required,
        "TILER_WINDOW_TEST=required, but {missing:?} are not installed"
    );
    eprintln!(
        "window test SKIPPED: {missing:?} not installed \
         (apt-get install xvfb xdotool x11-utils imagemagick)"
    );
    false
}

#[test]
fn no_display_is_one_line() {
    let out = Command::new(TILER)
        .args(["view", "--size", "32x24"])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("no display") && err.contains("X11 or XWayland"),
        "{err}"
    );
    // A display that is named but does not answer: one line too.
    let out = Command::new(TILER)
        .args(["view", "--size", "32x24"])
        .env("DISPLAY", ":9999")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("cannot open the X display ':9999'"), "{err}");
}

#[test]
fn flying_the_teapot_in_a_window() {
    if !tools_present() {
        return;
    }
    let dir = std::env::temp_dir().join(format!("tiler-window-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("fly.sdl");
    std::fs::write(&scene, SCENE).unwrap();

    let mut started = Started(Vec::new());
    let display = start_xvfb(&mut started);
    let mut child = Command::new(TILER)
        .args(["view", "fly.sdl", "--size", "320x240", "--threads", "1"])
        .current_dir(&dir)
        .env("DISPLAY", &display)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("cannot start tiler view");
    let stdout = lines_of(child.stdout.take().unwrap());
    let stderr = lines_of(child.stderr.take().unwrap());
    started.0.push(child);

    let mut view = View {
        display,
        window: String::new(),
        stdout,
        stderr,
    };
    let found = view.xdotool(&["search", "--sync", "--name", "tiler view"]);
    view.window = found.lines().next().unwrap().to_string();
    let window = view.window.clone();
    view.xdotool(&["windowfocus", "--sync", &window]);
    let start = Cam::parse(&view.expect_out("camera eye"));
    assert!(close(start.eye, [4.0, 4.0, 4.0], 1e-6), "{start:?}");
    let s = 1.0 / 3f64.sqrt();
    assert!(close(start.n, [s, s, s], 1e-6));

    // S: a snapshot of the first view.
    view.key("s");
    let saved = view.expect_out("saved ");
    assert!(saved.ends_with("fly-001.png"), "{saved}");
    view.expect_out("camera eye");

    // F five times: the eye slides 5 × 0.2 toward what it sees (−n).
    let mut cam = start;
    for _ in 0..5 {
        cam = view.camera_after("f");
    }
    assert!(
        close(cam.eye, add(start.eye, -1.0, start.n), 1e-5),
        "{cam:?}"
    );
    assert!(close(cam.n, start.n, 1e-9) && close(cam.u, start.u, 1e-9));
    // Shift does not matter, Ctrl reverses: F then Ctrl-F is no move.
    let there = view.camera_after("shift+f");
    assert!(close(there.eye, add(cam.eye, -0.2, start.n), 1e-5));
    let back = view.camera_after("ctrl+f");
    assert!(close(back.eye, cam.eye, 1e-5), "{back:?} vs {cam:?}");

    view.key("s");
    assert!(view.expect_out("saved ").ends_with("fly-002.png"));
    view.expect_out("camera eye");
    let (w1, h1, first) = decode(&dir.join("fly-001.png"));
    let (w2, h2, second) = decode(&dir.join("fly-002.png"));
    assert_eq!((w1, h1, w2, h2), (320, 240, 320, 240));
    assert_ne!(first, second, "sliding forward changed nothing");
    // Nearer, the teapot covers more of the picture.
    let ink = |p: &[u8]| p.iter().filter(|&&b| b < 128).count();
    assert!(
        ink(&second) > ink(&first),
        "{} vs {}",
        ink(&second),
        ink(&first)
    );

    // The window shows that picture (double buffered: presented whole).
    let shot = dir.join("shot.png");
    let status = Command::new("import")
        .args(["-window", &window, shot.to_str().unwrap()])
        .env("DISPLAY", &view.display)
        .status()
        .expect("cannot run import (apt-get install imagemagick)");
    assert!(status.success());
    let (ws, hs, screen) = decode(&shot);
    assert_eq!((ws, hs), (320, 240));
    assert_eq!(screen, second, "the window does not show the snapshot");

    // P pitches up by 1°: v' = cos·v + sin·n, n' = −sin·v + cos·n.
    let before = view.camera_after("h");
    let after = view.camera_after("p");
    let (sn, cs) = 1f64.to_radians().sin_cos();
    let want_n = [0, 1, 2].map(|i| -sn * before.v[i] + cs * before.n[i]);
    assert!(close(after.n, want_n, 1e-5), "{after:?}");
    assert!(close(after.eye, before.eye, 1e-9));

    // Y yaws left, R rolls, U slides up; each undone by its Ctrl key.
    for k in ["y", "r", "u"] {
        let a = view.camera_after(k);
        assert!(
            !close(a.eye, after.eye, 1e-9) || !close(a.u, after.u, 1e-9),
            "{k}"
        );
        let b = view.camera_after(&format!("ctrl+{k}"));
        assert!(
            close(b.eye, after.eye, 1e-5) && close(b.u, after.u, 1e-5),
            "{k}"
        );
    }

    // A mouse drag to the right turns the view right, the eye stays.
    let before = after;
    view.xdotool(&["mousemove", "--window", &window, "100", "100"]);
    view.xdotool(&["mousedown", "1"]);
    std::thread::sleep(Duration::from_millis(50));
    view.xdotool(&["mousemove", "--window", &window, "150", "100"]);
    std::thread::sleep(Duration::from_millis(50));
    view.xdotool(&["mouseup", "1"]);
    let mut dragged = Cam::parse(&view.expect_out("camera eye"));
    // The motion may come in pieces: take the camera once it has settled.
    while let Ok(line) = view.stdout.recv_timeout(Duration::from_millis(500)) {
        if line.starts_with("camera eye") {
            dragged = Cam::parse(&line);
        }
    }
    assert!(close(dragged.eye, before.eye, 1e-9));
    let look_right: f64 = (0..3).map(|i| -dragged.n[i] * before.u[i]).sum();
    assert!(look_right > 0.1, "{dragged:?}");

    // Space records the camera as a key frame of fly.path.
    view.key("space");
    let rec = view.expect_out("recorded ");
    let cam = Cam::parse(&view.expect_out("camera eye"));
    let text = std::fs::read_to_string(dir.join("fly.path")).unwrap();
    assert!(rec.ends_with(text.lines().last().unwrap()), "{rec}");
    let path = tiler_scene::camera_path::CameraPath::parse(&text).unwrap();
    let key = path.sample(0.0);
    assert!(close(key.eye.to_array(), cam.eye, 1e-5));
    assert!(close(key.n.to_array(), cam.n, 1e-5));

    // The file changes: the scene reloads (a red background) and keeps the
    // flown camera.
    std::fs::write(
        &scene,
        SCENE.replace("background 1 1 1", "background 1 0 0"),
    )
    .unwrap();
    view.expect_err("tiler view: reloaded");
    view.key("s");
    let saved = view.expect_out("saved ");
    assert!(saved.ends_with("fly-003.png"), "{saved}");
    let after_reload = Cam::parse(&view.expect_out("camera eye"));
    assert!(close(after_reload.eye, cam.eye, 1e-9));
    let (_, _, red) = decode(&dir.join("fly-003.png"));
    assert_eq!(&red[..3], &[255, 0, 0]);

    // A broken file: the message shows, the last good scene stays.
    std::fs::write(&scene, "teapot\nnotAKeyword 1\n").unwrap();
    view.expect_err("tiler view: reload failed");
    view.expect_err("fly.sdl:2:1");
    let deadline = Instant::now() + Duration::from_secs(10);
    while !view.title().contains("ERROR") {
        assert!(Instant::now() < deadline, "title: {}", view.title());
        std::thread::sleep(Duration::from_millis(100));
    }
    view.key("s");
    assert!(view.expect_out("saved ").ends_with("fly-004.png"));
    view.expect_out("camera eye");
    let (_, _, still_red) = decode(&dir.join("fly-004.png"));
    assert_eq!(still_red, red);

    // Esc quits.
    view.key("Escape");
    let child = &mut started.0[1];
    let deadline = Instant::now() + Duration::from_secs(10);
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        assert!(Instant::now() < deadline, "tiler view did not quit on Esc");
        std::thread::sleep(Duration::from_millis(50));
    };
    assert!(status.success());
    drop(started);
    let _ = std::fs::remove_dir_all(PathBuf::from(&dir));
}

/// `examples/gl_fly_teapot` (built beside the tests by `cargo test`, not
/// by `cargo test --test integration window::` alone), flown in its GLUT window
/// (`tiler_gl::glut`): each key is the unit's `myKeyboard`, the window
/// shows `myDisplay`'s picture, Escape quits.
#[test]
fn the_gl_example_flies_in_a_glut_window() {
    if !tools_present() {
        return;
    }
    let exe = std::env::current_exe().unwrap();
    let example = exe
        .parent()
        .and_then(Path::parent)
        .map(|d| d.join("examples/gl_fly_teapot"))
        .filter(|p| p.is_file());
    let Some(example) = example else {
        let required = std::env::var("TILER_WINDOW_TEST").is_ok_and(|v| v == "required");
        assert!(
            !required,
            "examples/gl_fly_teapot is not built (cargo test builds it)"
        );
        eprintln!(
            "GLUT window test SKIPPED: examples/gl_fly_teapot is not built \
             (cargo test --release builds it)"
        );
        return;
    };
    let mut started = Started(Vec::new());
    let display = start_xvfb(&mut started);
    let mut child = Command::new(&example)
        .env("DISPLAY", &display)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("cannot start the example");
    let stdout = lines_of(child.stdout.take().unwrap());
    let stderr = lines_of(child.stderr.take().unwrap());
    started.0.push(child);
    let mut view = View {
        display,
        window: String::new(),
        stdout,
        stderr,
    };
    let found = view.xdotool(&["search", "--sync", "--name", "fly a teapot"]);
    view.window = found.lines().next().unwrap().to_string();
    let window = view.window.clone();
    view.xdotool(&["windowfocus", "--sync", &window]);
    // The unit's camera (4, 4, 4) looking at the origin; F slides it by
    // +0.2 n, the unit's sign, Ctrl-F back.
    let s = 1.0 / 3f64.sqrt();
    let eye = |line: &str| -> ([f64; 3], [f64; 3]) {
        let x: Vec<f64> = line
            .split_whitespace()
            .filter_map(|w| w.parse().ok())
            .collect();
        assert_eq!(x.len(), 6, "{line}");
        ([x[0], x[1], x[2]], [x[3], x[4], x[5]])
    };
    let mut last = ([0.0; 3], [0.0; 3]);
    for _ in 0..3 {
        view.key("f");
        last = eye(&view.expect_out("eye "));
    }
    assert!(
        close(last.0, add([4.0; 3], 0.6, [s, s, s]), 1e-5),
        "{last:?}"
    );
    view.key("ctrl+f");
    let back = eye(&view.expect_out("eye "));
    assert!(
        close(back.0, add([4.0; 3], 0.4, [s, s, s]), 1e-5),
        "{back:?}"
    );
    view.key("y");
    let turned = eye(&view.expect_out("eye "));
    assert!(!close(turned.1, [s, s, s], 1e-3), "Y yaws: {turned:?}");
    // The window shows the wire teapot: black lines on white.
    std::thread::sleep(Duration::from_millis(300));
    let shot = Command::new("import")
        .args(["-display", &view.display, "-window", &window, "rgb:-"])
        .output()
        .expect("cannot run import (apt-get install imagemagick)");
    assert!(shot.status.success());
    let px = &shot.stdout;
    let white = px.chunks(3).filter(|p| p == &[255, 255, 255]).count();
    let dark = px.chunks(3).filter(|p| p.iter().all(|&c| c < 100)).count();
    assert!(
        white > px.len() / 6 && dark > 100,
        "white {white}, dark {dark}"
    );
    view.key("Escape");
    let child = &mut started.0[1];
    let deadline = Instant::now() + Duration::from_secs(10);
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        assert!(
            Instant::now() < deadline,
            "the example did not quit on Escape"
        );
        std::thread::sleep(Duration::from_millis(50));
    };
    assert!(status.success());
    let _ = view.stderr.try_recv();
}
