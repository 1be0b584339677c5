//! `probe`'s account of a pixel adds up to the pixel tiler rendered there:
//! the sum of the equation's terms (Phong), the weighted vertex colors
//! (Gouraud) or the provoking vertex's color (flat), each light gated by
//! its shadow, within 1/255 per channel.

use std::path::Path;

use tiler_render::{Renderer, Threads};

const LIT: &str = "
camera 3 2.5 4 0 0 0 0 1 0
cameraShape 35 1 20
background .1 .1 .1
globalAmbient .15 .1 .1
light 4 5 3 .8 .8 .7
light -3 2 -1 .2 .3 .6
lightAmbient .05 .05 .1
spot 3 -2 1 25 8
attenuation 1 .05 .01
materialFace front
ambient .3 .1 .1 diffuse .8 .3 .2 specular .7 .7 .7 specularExponent 30
materialFace back
diffuse .2 .7 .3
materialFace both
push translate -0.8 0 0 sphere pop
push translate 0.9 -0.2 0.2 scale .6 .6 .6 teapot pop
push translate 0 -1 0 rotate -90 1 0 0 scale 3 3 1 square pop
";

/// Checks every `step`-th pixel; returns how many showed a surface and how
/// many of those went through a texture program.
fn check_all(source: &str, extra: &str, (w, h): (u32, u32), step: usize) -> (usize, usize) {
    let text = format!("{source}\n{extra}\n");
    let scene = tiler_sdl::parse_str(&text, "probe-test.sdl", Path::new(".")).unwrap();
    let size = (w, h);
    let renderer = Renderer::new(&scene, Threads::new(2).unwrap());
    let camera = renderer.scene_camera(size);
    let picture = renderer.render(&camera, size).unwrap();
    let (mut hits, mut textured) = (0, 0);
    for y in (0..h).step_by(step) {
        for x in (0..w).step_by(step) {
            let p = renderer.probe(&camera, size, (x, y)).unwrap();
            assert_eq!(
                p.rendered,
                picture.pixel(x, y),
                "probe frame differs at {x},{y}"
            );
            let Some(hit) = &p.hit else { continue };
            hits += 1;
            textured += usize::from(hit.texture.is_some());
            let predicted = hit
                .predicted
                .to_array()
                .map(|c| (c.clamp(0.0, 1.0) * 255.0 + 0.5) as i32);
            for c in 0..3 {
                assert!(
                    (predicted[c] - p.rendered[c] as i32).abs() <= 1,
                    "{extra}: pixel {x},{y}: predicted {predicted:?}, rendered {:?}\n{}",
                    p.rendered,
                    p.to_text()
                );
            }
        }
    }
    (hits, textured)
}

fn check(source: &str, extra: &str, size: (u32, u32), step: usize) -> usize {
    check_all(source, extra, size, step).0
}

#[test]
fn probe_adds_up_under_flat_gouraud_and_phong() {
    for shading in ["flat", "gouraud", "phong"] {
        for two in ["F", "T"] {
            let hits = check(
                LIT,
                &format!("shading {shading}\ntwoSided {two}"),
                (96, 72),
                3,
            );
            assert!(hits > 300, "{shading}: only {hits} pixels hit");
        }
    }
}

#[test]
fn probe_adds_up_with_local_viewer_and_mirror_specular() {
    let hits = check(
        LIT,
        "shading phong\nlocalViewer T\nspecularModel mirror",
        (96, 72),
        3,
    );
    assert!(hits > 300);
    let hits = check(
        LIT,
        "shading gouraud\nlocalViewer T\nspecularModel mirror",
        (96, 72),
        3,
    );
    assert!(hits > 300);
}

#[test]
fn probe_adds_up_with_shadow_buffers() {
    for shading in ["phong", "gouraud", "flat"] {
        let hits = check(
            LIT,
            &format!("shading {shading}\nshadows buffer\nshadowBufferSize 512"),
            (96, 72),
            3,
        );
        assert!(hits > 300, "{shading}: only {hits} pixels hit");
    }
}

/// A `cameraLight` under shadow buffers: the probe tests it in the maps the
/// frame made from the eye (made once for the one camera) and adds up to
/// the pixel; it reports the light's visibility at every point.
#[test]
fn probe_adds_up_with_a_camera_light_under_shadow_buffers() {
    let source = format!("{LIT}\ncameraLight .4 .4 .3\n");
    for shading in ["phong", "gouraud", "flat"] {
        let extra = format!("shading {shading}\nshadows buffer\nshadowBufferSize 512");
        let hits = check(&source, &extra, (96, 72), 3);
        assert!(hits > 300, "{shading}: only {hits} pixels hit");
        let text = format!("{source}\n{extra}\n");
        let scene = tiler_sdl::parse_str(&text, "t.sdl", Path::new(".")).unwrap();
        let r = Renderer::new(&scene, Threads::new(1).unwrap());
        let camera = r.scene_camera((96, 72));
        for (x, y) in [(48, 36), (20, 60), (70, 50)] {
            let p = r.probe(&camera, (96, 72), (x, y)).unwrap();
            let hit = p.hit.expect("a surface");
            let light = hit.lit[0].lights.iter().find(|l| l.index == 2);
            assert!(light.is_some_and(|l| l.visibility.is_some()), "{x},{y}");
        }
        assert_eq!(
            r.camera_shadow_builds(),
            1,
            "one camera: its maps made once"
        );
        assert_eq!(
            r.shadow_maps(),
            6 + 1 + 6,
            "a point light, a narrow spotlight, the camera light"
        );
    }
}

#[test]
fn probe_sees_projected_shadows() {
    let scene = "
camera 0 4 6 0 0 0 0 1 0
background 0 0 0
globalAmbient .2 .2 .2
light 1 6 2 1 1 1
lightAmbient .1 .1 .1
shadows projected
diffuse .9 .9 .9
shadowReceiver
push rotate -90 1 0 0 scale 4 4 1 square pop
push translate 0 1 0 scale .6 .6 .6 cube pop
";
    for shading in ["gouraud", "phong"] {
        let hits = check(scene, &format!("shading {shading}"), (96, 72), 2);
        assert!(hits > 500, "{shading}: only {hits} pixels hit");
    }
    // The point under the cube is reported as in a projected shadow.
    let text = format!("{scene}\nshading phong\n");
    let s = tiler_sdl::parse_str(&text, "p.sdl", Path::new(".")).unwrap();
    let size = (96, 72);
    let r = Renderer::new(&s, Threads::new(1).unwrap());
    let cam = r.scene_camera(size);
    let mut shadowed = 0;
    for y in (0..72).step_by(2) {
        for x in (0..96).step_by(2) {
            if let Some(h) = r.probe(&cam, size, (x, y)).unwrap().hit {
                shadowed += usize::from(h.projected_shadow);
            }
        }
    }
    assert!(shadowed > 10, "no pixel reported in a projected shadow");
}

#[test]
fn probe_reports_background_and_json() {
    let scene = tiler_sdl::parse_str(LIT, "p.sdl", Path::new(".")).unwrap();
    let size = (64, 48);
    let r = Renderer::new(&scene, Threads::new(1).unwrap());
    let cam = r.scene_camera(size);
    let corner = r.probe(&cam, size, (0, 0)).unwrap();
    assert!(corner.hit.is_none());
    assert!(corner.to_text().contains("background"));
    let center = r.probe(&cam, size, (40, 24)).unwrap();
    let json = center.to_json();
    let v: serde_json::Value = serde_json::from_str(&json).expect("valid JSON");
    assert!(v["hit"]["lit"][0]["lights"].as_array().unwrap().len() == 2);
    assert!(r.probe(&cam, size, (64, 0)).is_err());
}

fn assets() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/scenes/textures/assets")
        .display()
        .to_string()
}

#[test]
fn probe_adds_up_with_textures() {
    let a = assets();
    let textured = format!(
        "{LIT}\ntexture image {a}/checker8.png\npush translate 0 0 -1.2 scale .7 .7 .7 cube pop\n"
    );
    for shading in ["flat", "gouraud", "phong"] {
        for mode in ["modulate", "replace"] {
            for filter in ["nearest", "linear", "mipmap"] {
                let extra =
                    format!("shading {shading}\ntextureMode {mode}\ntextureFilter {filter}");
                let (hits, tex) = check_all(&textured, &extra, (96, 72), 3);
                assert!(
                    hits > 300 && tex > 40,
                    "{extra}: only {hits} pixels hit, {tex} textured"
                );
            }
        }
    }
}

#[test]
fn probe_adds_up_with_env_and_bump_maps_and_textured_shadows() {
    let a = assets();
    let scene = format!(
        "{LIT}\nreflectivity .5\nenvMap {a}/envmap_sphere.png\n\
         push translate 0 1.2 0 scale .5 .5 .5 sphere pop\n\
         envMap none\nreflectivity 0\nbumpMap {a}/bumps.png 0.02\ntexture image {a}/brick.png\n\
         push translate 0 0 -1.2 scale .7 .7 .7 cube pop\n"
    );
    for extra in [
        "shading gouraud",
        "shading phong",
        "shading gouraud\nshadows buffer",
        "shading phong\nshadows buffer",
    ] {
        let (hits, tex) = check_all(&scene, extra, (96, 72), 3);
        assert!(
            hits > 300 && tex > 40,
            "{extra}: only {hits} pixels hit, {tex} textured"
        );
    }
}

/// The probe sees the same fragment whatever the waves of the frame: a
/// scene of many assembly chunks with projected shadows (the stencil kept
/// from wave to wave), probed at pixels across the picture with waves of
/// one chunk and with the default.
#[test]
fn probe_is_the_same_whatever_the_waves() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/bench/projected.sdl");
    let text = std::fs::read_to_string(&path).unwrap();
    let scene = tiler_sdl::parse_str(&text, "projected.sdl", path.parent().unwrap()).unwrap();
    let size = (160, 120);
    let whole = Renderer::new(&scene, Threads::new(2).unwrap());
    let mut waved = Renderer::new(&scene, Threads::new(2).unwrap());
    waved.set_wave(1);
    let camera = whole.scene_camera(size);
    let mut surfaces = 0;
    for y in (3..size.1).step_by(13) {
        for x in (5..size.0).step_by(17) {
            let a = whole.probe(&camera, size, (x, y)).unwrap();
            let b = waved.probe(&camera, size, (x, y)).unwrap();
            assert_eq!(a, b, "pixel ({x}, {y})");
            surfaces += a.hit.is_some() as usize;
        }
    }
    assert!(surfaces > 20, "only {surfaces} pixels showed a surface");
}
