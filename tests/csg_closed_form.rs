//! Booleans whose pictures are known in closed form: orthographic views
//! along −z of a cube (±1) and spheres, each leaf glowing in its own color
//! (emission only, no light), so each pixel's color says which surface —
//! which leaf, or none — the boolean shows there. The expected class of a
//! pixel is computed from the ray x, y = const through its center; pixels
//! within [`MARGIN`] of a boundary of the classes (where the tessellation's
//! chords and the pixel grid decide) are not checked.

use tiler_render::{render, RenderOptions};

/// Picture side (square), the view ±2 wide.
const SIDE: u32 = 200;
/// World units a pixel is wide.
const PIXEL: f64 = 4.0 / SIDE as f64;
/// Unchecked band around every class boundary: three pixels.
const MARGIN: f64 = 3.0 * PIXEL;

const RED: [u8; 3] = [255, 0, 0];
const GREEN: [u8; 3] = [0, 255, 0];
const BLUE: [u8; 3] = [0, 0, 255];
const NONE: [u8; 3] = [0, 0, 0];

/// The scene: an orthographic camera on the z axis (near plane at
/// z = 10 − near), no light, black background; `body` the boolean.
fn scene(near: f64, body: &str) -> String {
    format!(
        "camera 0 0 10 0 0 0 0 1 0\ncameraOrtho -2 2 -2 2 {near} 30\nbackground 0 0 0\n\
         globalAmbient 0 0 0\nambient 0 0 0\ndiffuse 0 0 0\ntessellation 64 32\n{body}\n"
    )
}

/// What a class function gives at (x, y): the expected color, or None
/// where the pixel is too near a boundary to say.
type Classes = dyn Fn(f64, f64) -> Option<[u8; 3]>;

fn check(name: &str, text: &str, classes: &Classes) {
    let scene = tiler_sdl::parse_str(text, name, std::path::Path::new("."))
        .unwrap_or_else(|e| panic!("{}", e.render()));
    let options = |threads| RenderOptions {
        width: SIDE,
        height: SIDE,
        threads,
    };
    let picture = render(&scene, options(2)).expect("render");
    for threads in [1, 3] {
        assert_eq!(
            render(&scene, options(threads)).expect("render"),
            picture,
            "{name}: {threads} threads differ from 2"
        );
    }
    let (mut checked, mut wrong) = (0, Vec::new());
    for py in 0..SIDE {
        for px in 0..SIDE {
            let x = -2.0 + (px as f64 + 0.5) * PIXEL;
            let y = 2.0 - (py as f64 + 0.5) * PIXEL;
            let Some(want) = classes(x, y) else { continue };
            checked += 1;
            let got = picture.pixel(px, py);
            if got != want {
                wrong.push(format!(
                    "({px}, {py}) = ({x:.3}, {y:.3}): {got:?}, want {want:?}"
                ));
            }
        }
    }
    assert!(checked > 20_000, "{name}: only {checked} pixels checked");
    assert!(
        wrong.is_empty(),
        "{name}: {} of {checked} pixels wrong, e.g. {:?}",
        wrong.len(),
        &wrong[..wrong.len().min(5)]
    );
}

/// None when |a − b| is within the margin (a boundary at a = b).
fn side(a: f64, b: f64) -> Option<bool> {
    ((a - b).abs() > MARGIN).then_some(a < b)
}

/// Inside the cube's square |x|, |y| < 1 (None near its edges).
fn in_square(x: f64, y: f64) -> Option<bool> {
    Some(side(x.abs(), 1.0)? && side(y.abs(), 1.0)?)
}

#[test]
fn intersection_of_cube_and_sphere() {
    // The cube's face z = 1 where the sphere (r 1.3) holds it: r² < 0.69;
    // the sphere's surface where it lies inside the cube: 0.69 < r² < 1.69.
    let text = scene(
        1.0,
        "intersection emissive 1 0 0 cube emissive 0 1 0 push scale 1.3 1.3 1.3 sphere pop",
    );
    check("intersection", &text, &|x, y| {
        let r = (x * x + y * y).sqrt();
        if !in_square(x, y)? {
            return Some(NONE);
        }
        Some(if side(r, 0.69f64.sqrt())? {
            RED
        } else if side(r, 1.3)? {
            GREEN
        } else {
            NONE
        })
    });
}

#[test]
fn difference_carves_a_bowl_seen_from_inside() {
    // A sphere of radius 1.2 centered on the top face z = 1: inside
    // r < 1.2 the ray meets the sphere's far side (seen from inside, in
    // the sphere's color), elsewhere on the square the cube's face.
    let text = scene(
        1.0,
        "difference emissive 1 0 0 cube emissive 0 1 0 \
         push translate 0 0 1 scale 1.2 1.2 1.2 sphere pop",
    );
    check("difference", &text, &|x, y| {
        let r = (x * x + y * y).sqrt();
        if !in_square(x, y)? {
            // beside the cube only the background (the bowl's sphere
            // alone is never drawn)
            return Some(NONE);
        }
        Some(if side(r, 1.2)? { GREEN } else { RED })
    });
}

#[test]
fn difference_through_a_cube_leaves_a_hole() {
    // A sphere of radius 1.3 at the center: where r² < 0.69 the ray leaves
    // the cube while still inside the sphere, so nothing of the boolean is
    // there: the background shows through.
    let text = scene(
        1.0,
        "difference emissive 1 0 0 cube emissive 0 1 0 push scale 1.3 1.3 1.3 sphere pop",
    );
    check("hole", &text, &|x, y| {
        let r = (x * x + y * y).sqrt();
        if !in_square(x, y)? {
            return Some(NONE);
        }
        Some(if side(r, 0.69f64.sqrt())? { NONE } else { RED })
    });
}

#[test]
fn union_shows_the_nearer_solid() {
    let text = scene(
        1.0,
        "union emissive 1 0 0 cube emissive 0 1 0 push scale 1.3 1.3 1.3 sphere pop",
    );
    check("union", &text, &|x, y| {
        let r = (x * x + y * y).sqrt();
        if side(r, 0.69f64.sqrt())? {
            return Some(GREEN);
        }
        if in_square(x, y)? {
            return Some(RED);
        }
        Some(if side(r, 1.3)? { GREEN } else { NONE })
    });
}

#[test]
fn nested_boolean_with_a_drilled_hole() {
    // (cube ∩ sphere 1.3) − a cylinder of radius 0.5 from z = 0 up: a
    // well whose floor (the cylinder's base, z = 0) is seen from inside.
    let text = scene(
        1.0,
        "difference intersection emissive 1 0 0 cube emissive 0 1 0 \
         push scale 1.3 1.3 1.3 sphere pop emissive 0 0 1 \
         push scale .5 .5 2 cylinder pop",
    );
    check("nested", &text, &|x, y| {
        let r = (x * x + y * y).sqrt();
        if side(r, 0.5)? {
            return Some(BLUE);
        }
        if !in_square(x, y)? {
            return Some(NONE);
        }
        Some(if side(r, 0.69f64.sqrt())? {
            RED
        } else if side(r, 1.3)? {
            GREEN
        } else {
            NONE
        })
    });
}

#[test]
fn a_boolean_cut_by_the_near_plane_is_seen_from_inside() {
    // The near plane at z = 0.5 cuts the cube ∩ sphere 1.3: where
    // r² < 1.44 the ray starts inside both, so the first change of the
    // boolean is where it leaves: the cube's back face z = −1 within the
    // sphere (r² < 0.69: red, seen only because the count started inside),
    // else the sphere's far side; where 1.44 < r² < 1.69 it starts outside
    // the sphere and enters it (green too).
    let text = scene(
        9.5,
        "intersection emissive 1 0 0 cube emissive 0 1 0 push scale 1.3 1.3 1.3 sphere pop",
    );
    check("near", &text, &|x, y| {
        let r = (x * x + y * y).sqrt();
        if !in_square(x, y)? {
            return Some(NONE);
        }
        Some(if side(r, 0.69f64.sqrt())? {
            RED
        } else if side(r, 1.3)? {
            GREEN
        } else {
            NONE
        })
    });
}

#[test]
fn probe_names_the_leaf_and_its_boolean() {
    let text = scene(
        1.0,
        "difference emissive 1 0 0 cube emissive 0 1 0 \
         push translate 0 0 1 scale 1.2 1.2 1.2 sphere pop",
    );
    let scene = tiler_sdl::parse_str(&text, "bowl.sdl", std::path::Path::new(".")).expect("scene");
    let size = (SIDE, SIDE);
    let threads = tiler_render::Threads::new(1).expect("threads");
    let renderer = tiler_render::Renderer::new(&scene, threads);
    let camera = renderer.scene_camera(size);
    // The bowl's floor, at the center: the sphere, subtracted, from inside.
    let p = renderer
        .probe(&camera, size, (SIDE / 2, SIDE / 2))
        .expect("probe");
    let text_report = p.to_text();
    let hit = p.hit.expect("a surface");
    assert_eq!(hit.shape_name, "sphere");
    assert!(
        !hit.back_face,
        "drawn as the front of the inside-out sphere"
    );
    let b = hit.boolean.expect("a leaf of a boolean");
    assert!(
        b.contains("difference(cube (bowl.sdl:8), sphere (bowl.sdl:8))"),
        "{b}"
    );
    assert!(
        b.contains("the right operand of `difference` (bowl.sdl:8)"),
        "{b}"
    );
    assert!(b.contains("subtracted: seen from inside"), "{b}");
    assert!(
        text_report.contains("a leaf of a boolean, of `difference("),
        "{text_report}"
    );
    // The cube's face at (0.91, 0.89), outside the bowl: the left operand.
    let p = renderer.probe(&camera, size, (145, 55)).expect("probe");
    let b = p.hit.expect("a surface").boolean.expect("a leaf");
    assert!(
        b.contains("the left operand") && !b.contains("subtracted"),
        "{b}"
    );
}

#[test]
fn mirrors_in_the_ct_or_the_projection_keep_inside_and_outside() {
    // A sphere mirrored by its CT (its triangles then run clockwise seen
    // from outside), and the whole view mirrored by glOrtho with
    // left > right: the classes are symmetric in x, so they are the same.
    let classes = |x: f64, y: f64| {
        let r = (x * x + y * y).sqrt();
        if !in_square(x, y)? {
            return Some(NONE);
        }
        Some(if side(r, 0.69f64.sqrt())? { NONE } else { RED })
    };
    let body = "difference emissive 1 0 0 cube emissive 0 1 0 \
                push scale -1.3 1.3 1.3 sphere pop";
    check("mirrored CT", &scene(1.0, body), &classes);
    let mirrored_view = scene(1.0, body).replace("cameraOrtho -2 2", "cameraOrtho 2 -2");
    check("mirrored view", &mirrored_view, &classes);
}
