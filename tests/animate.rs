//! `tiler animate`: a recorded flight played back as numbered PNGs and as a
//! GIF; a sub-range of frames is byte-identical to the same frames of the
//! whole run; errors leave nothing behind.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const TILER: &str = env!("CARGO_BIN_EXE_tiler");

/// Four key frames around the wire teapot, the first the scene's own camera.
const FLIGHT: &str = "\
# a flight around the teapot
4 4 4  0 0 0  0 1 0  30
-4 3 4  0 0 0  0 1 0  30
-4 2 -4  0 0.3 0  0 1 0  40
4 4 -4  0 0 0  0 1 0  30
";

fn scene() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/teapot-fly.sdl")
}

fn fresh_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tiler-animate-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn tiler(dir: &Path, args: &[&str]) -> Output {
    Command::new(TILER)
        .current_dir(dir)
        .args(args)
        .output()
        .expect("cannot run tiler")
}

fn ok(out: Output) -> Output {
    assert!(
        out.status.success(),
        "tiler failed: {}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn decode_png(path: &Path) -> Vec<u8> {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (80, 60));
    buf.truncate(info.buffer_size());
    buf
}

#[test]
fn a_thirty_frame_flight_as_pngs_and_gif_and_a_sub_range() {
    let dir = fresh_dir("flight");
    std::fs::write(dir.join("fly.path"), FLIGHT).unwrap();
    let scene = scene();
    let scene = scene.to_str().unwrap();
    let common = [
        "animate",
        scene,
        "--path",
        "fly.path",
        "--fps",
        "10",
        "--duration",
        "3",
        "--size",
        "80x60",
    ];

    // The whole flight: 30 numbered PNGs in a folder that animate creates.
    let mut args = common.to_vec();
    args.extend(["-o", "all/frame-%04d.png", "--threads", "2"]);
    ok(tiler(&dir, &args));
    let all = names(&dir.join("all"));
    let want: Vec<String> = (0..30).map(|k| format!("frame-{k:04}.png")).collect();
    assert_eq!(all, want);

    // The camera moves: no two neighbouring frames are alike, and the first
    // frame is the scene's own camera, as `tiler render` draws it.
    let pictures: Vec<Vec<u8>> = want
        .iter()
        .map(|n| decode_png(&dir.join("all").join(n)))
        .collect();
    for k in 1..30 {
        assert_ne!(pictures[k - 1], pictures[k], "frames {} and {k}", k - 1);
    }
    ok(tiler(
        &dir,
        &["render", scene, "-o", "still.png", "--size", "80x60"],
    ));
    assert_eq!(
        std::fs::read(dir.join("still.png")).unwrap(),
        std::fs::read(dir.join("all/frame-0000.png")).unwrap()
    );
    // Every frame shows some black wire on the white background.
    for (k, p) in pictures.iter().enumerate() {
        assert!(p.iter().any(|&b| b < 64), "frame {k} has no wire");
        assert!(
            p.iter().filter(|&&b| b == 255).count() > p.len() / 2,
            "frame {k}"
        );
    }

    // Frames 10..19 alone (one thread): exactly those ten, the same bytes.
    let mut args = common.to_vec();
    args.extend([
        "-o",
        "part/frame-%04d.png",
        "--frames",
        "10..19",
        "--threads",
        "1",
    ]);
    ok(tiler(&dir, &args));
    let part = names(&dir.join("part"));
    assert_eq!(part, want[10..20].to_vec());
    for n in &part {
        assert_eq!(
            std::fs::read(dir.join("part").join(n)).unwrap(),
            std::fs::read(dir.join("all").join(n)).unwrap(),
            "{n}"
        );
    }

    // The same flight as one animated GIF of 30 frames, 1/10 s each.
    let mut args = common.to_vec();
    args.extend(["-o", "gif/flight.gif"]);
    ok(tiler(&dir, &args));
    let file = std::fs::File::open(dir.join("gif/flight.gif")).unwrap();
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options.read_info(file).unwrap();
    assert_eq!((decoder.width(), decoder.height()), (80, 60));
    let mut frames = 0;
    while let Some(frame) = decoder.read_next_frame().unwrap() {
        assert_eq!(frame.delay, 10);
        assert_eq!((frame.width, frame.height), (80, 60));
        // Palette quantization keeps black and white apart.
        let first_png = &pictures[frames];
        let black_png = first_png.iter().step_by(3).filter(|&&b| b < 128).count();
        let black_gif = frame.buffer.iter().step_by(4).filter(|&&b| b < 128).count();
        assert!(
            black_png.abs_diff(black_gif) <= black_png / 10 + 5,
            "frame {frames}: {black_png} vs {black_gif}"
        );
        frames += 1;
    }
    assert_eq!(frames, 30);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn without_a_path_the_camera_orbits() {
    let dir = fresh_dir("orbit");
    let scene = scene();
    let out = ok(tiler(
        &dir,
        &[
            "animate",
            scene.to_str().unwrap(),
            "-o",
            "%d.png",
            "--fps",
            "4",
            "--duration",
            "2",
            "--size",
            "80x60",
        ],
    ));
    assert!(String::from_utf8_lossy(&out.stderr).contains("wrote 8 frames"));
    let want: Vec<String> = (0..8).map(|k| format!("{k}.png")).collect();
    assert_eq!(names(&dir), want);
    let a = decode_png(&dir.join("0.png"));
    let b = decode_png(&dir.join("4.png"));
    assert_ne!(a, b, "half a turn later the view differs");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn errors_leave_nothing_behind() {
    let dir = fresh_dir("errors");
    let scene = scene();
    let scene = scene.to_str().unwrap();
    std::fs::write(dir.join("fly.path"), FLIGHT).unwrap();
    std::fs::write(dir.join("bad.path"), "4 4 4 0 0 0 0 1 0 30\n1 2 3 oops\n").unwrap();
    // (arguments, a part of the message, exit code: 2 for a usage error)
    let cases: [(&[&str], &str, i32); 6] = [
        (
            &[
                scene,
                "--path",
                "fly.path",
                "-o",
                "out/%04d.png",
                "--fps",
                "10",
                "--duration",
                "3",
                "--frames",
                "25..30",
            ],
            "outside",
            2,
        ),
        (
            &[scene, "--path", "bad.path", "-o", "out/%04d.png"],
            "bad.path:2: expected",
            1,
        ),
        (
            &[scene, "--path", "missing.path", "-o", "out/%04d.png"],
            "missing.path",
            1,
        ),
        (&[scene, "-o", "out/frame.png"], "frame number", 2),
        (&[scene, "-o", "out.mp4"], "must be a frame pattern", 2),
        (
            &[scene, "--path", "/dev", "-o", "out/%d.png"],
            "a directory",
            1,
        ),
    ];
    for (args, message, code) in cases {
        let mut all = vec!["animate"];
        all.extend_from_slice(args);
        let out = tiler(&dir, &all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "{all:?}: {err}");
        assert!(err.contains(message), "{all:?}: {err}");
        assert!(!dir.join("out").exists(), "{all:?} wrote something");
    }
    // A usage error (clap's): exit 2.
    let out = tiler(&dir, &["animate", scene, "-o", "a.gif", "--frames", "9..3"]);
    assert_eq!(out.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).unwrap();
}
