//! The same scene written with the GL calls (`tiler-gl`) and as SDL renders
//! to byte-identical pictures: the unit's sphere of §4.1.10, a spotlit
//! teapot, and the textured quad of §4.3.1. Both paths end in the same
//! `tiler_render::Renderer`; the GL one carries everything to eye space at
//! the call (lights after `gluLookAt`), the SDL one at render time.

use std::path::Path;

use tiler_gl::*;
use tiler_render::{render, Picture, RenderOptions};

const W: u32 = 160;
const H: u32 = 120;

fn sdl(src: &str, dir: &Path) -> Picture {
    let scene = tiler_sdl::parse_str(src, "test", dir).expect("scene parses");
    render(
        &scene,
        RenderOptions {
            width: W,
            height: H,
            threads: 2,
        },
    )
    .expect("renders")
}

/// Fails with the first differing pixel.
fn assert_same(gl: &Picture, sdl: &Picture) {
    assert_eq!((gl.width, gl.height), (sdl.width, sdl.height));
    let diff = (0..gl.height)
        .flat_map(|y| (0..gl.width).map(move |x| (x, y)))
        .filter(|&(x, y)| gl.pixel(x, y) != sdl.pixel(x, y))
        .collect::<Vec<_>>();
    if let Some(&(x, y)) = diff.first() {
        panic!(
            "{} pixels differ; first at ({x}, {y}): gl {:?}, sdl {:?}",
            diff.len(),
            gl.pixel(x, y),
            sdl.pixel(x, y)
        );
    }
}

/// Distinct colors in a picture (to check it is not blank).
fn colors(p: &Picture) -> usize {
    let mut c: Vec<&[u8]> = p.rgb.chunks(3).collect();
    c.sort();
    c.dedup();
    c.len()
}

fn start(gl: &mut Gl, eye: [f64; 3], look: [f64; 3]) {
    gl.clear(COLOR_BUFFER_BIT | DEPTH_BUFFER_BIT);
    gl.enable(Cap::DepthTest);
    gl.matrix_mode(MatrixMode::Projection);
    gl.load_identity();
    gl.perspective(30.0, W as f64 / H as f64, 0.5, 50.0);
    gl.matrix_mode(MatrixMode::Modelview);
    gl.load_identity();
    let [ex, ey, ez] = eye;
    let [lx, ly, lz] = look;
    gl.look_at(ex, ey, ez, lx, ly, lz, 0.0, 1.0, 0.0);
}

#[test]
fn sdl_sphere_of_4_1_10() {
    let src = "camera 12 9 15  0 0 0  0 1 0\n\
        light 3 4 5 .8 .8 .8 ! bright white light at (3,4,5)\n\
        background 1 1 1 ! white background\n\
        globalAmbient .2 .2 .2 ! a dark gray global ambient light\n\
        ambient .2 .6 0\n\
        diffuse .8 .2 1 ! red material\n\
        specular 1 1 1 ! bright specular spots - the color of the source\n\
        specularExponent 20 ! set the phong exponent\n\
        scale 4 4 4 sphere\n";
    let mut gl = Gl::new(W, H);
    gl.clear_color(1.0, 1.0, 1.0, 1.0);
    start(&mut gl, [12.0, 9.0, 15.0], [0.0; 3]);
    gl.light_fv(LIGHT0, LightParam::Position, &[3.0, 4.0, 5.0, 1.0]);
    gl.light_fv(LIGHT0, LightParam::Diffuse, &[0.8, 0.8, 0.8, 1.0]);
    gl.light_fv(LIGHT0, LightParam::Specular, &[0.8, 0.8, 0.8, 1.0]);
    gl.light_model(LightModelParam::Ambient, &[0.2, 0.2, 0.2, 1.0]);
    gl.enable(Cap::Lighting);
    gl.enable(Cap::Light(LIGHT0));
    let f = Face::FrontAndBack;
    gl.material_fv(f, MaterialParam::Ambient, &[0.2, 0.6, 0.0, 1.0]);
    gl.material_fv(f, MaterialParam::Diffuse, &[0.8, 0.2, 1.0, 1.0]);
    gl.material_fv(f, MaterialParam::Specular, &[1.0, 1.0, 1.0, 1.0]);
    gl.material_f(f, MaterialParam::Shininess, 20.0);
    gl.scale(4.0, 4.0, 4.0);
    gl.solid_sphere(1.0, 32, 16);
    let pic = gl.finish();
    assert_eq!(gl.get_error(), None);
    assert!(colors(&pic) > 100, "the sphere is shaded");
    assert_same(&pic, &sdl(src, Path::new(".")));
}

#[test]
fn spotlit_teapot() {
    // glutSolidTeapot has 7 cells a patch side: SDL's tessellation 28.
    let src = "camera 3 2.5 4  0 0.25 0  0 1 0\n\
        background 0 0 0\n\
        globalAmbient .1 .1 .1\n\
        light 1 4 2  1 .9 .8\n\
        lightAmbient .05 .05 .05\n\
        spot -1 -4 -2  25 6\n\
        attenuation 1 .05 .01\n\
        ambient .2 .2 .2 diffuse .8 .5 .2 specular .7 .7 .7 specularExponent 40\n\
        tessellation 28 16\n\
        translate 0 0.25 0 rotate 30 0 1 0 teapot\n";
    let mut gl = Gl::new(W, H);
    start(&mut gl, [3.0, 2.5, 4.0], [0.0, 0.25, 0.0]);
    gl.light_fv(LIGHT1, LightParam::Position, &[1.0, 4.0, 2.0, 1.0]);
    gl.light_fv(LIGHT1, LightParam::Ambient, &[0.05, 0.05, 0.05, 1.0]);
    gl.light_fv(LIGHT1, LightParam::Diffuse, &[1.0, 0.9, 0.8, 1.0]);
    gl.light_fv(LIGHT1, LightParam::Specular, &[1.0, 0.9, 0.8, 1.0]);
    gl.light_fv(LIGHT1, LightParam::SpotDirection, &[-1.0, -4.0, -2.0]);
    gl.light_f(LIGHT1, LightParam::SpotCutoff, 25.0);
    gl.light_f(LIGHT1, LightParam::SpotExponent, 6.0);
    gl.light_f(LIGHT1, LightParam::LinearAttenuation, 0.05);
    gl.light_f(LIGHT1, LightParam::QuadraticAttenuation, 0.01);
    gl.light_model(LightModelParam::Ambient, &[0.1, 0.1, 0.1, 1.0]);
    gl.enable(Cap::Lighting);
    gl.enable(Cap::Light(LIGHT1));
    let f = Face::FrontAndBack;
    gl.material_fv(f, MaterialParam::Ambient, &[0.2, 0.2, 0.2, 1.0]);
    gl.material_fv(f, MaterialParam::Diffuse, &[0.8, 0.5, 0.2, 1.0]);
    gl.material_fv(f, MaterialParam::Specular, &[0.7, 0.7, 0.7, 1.0]);
    gl.material_f(f, MaterialParam::Shininess, 40.0);
    gl.translate(0.0, 0.25, 0.0);
    gl.rotate(30.0, 0.0, 1.0, 0.0);
    gl.solid_teapot(1.0);
    let pic = gl.finish();
    assert_eq!(gl.get_error(), None);
    assert!(colors(&pic) > 50, "the teapot is lit");
    // The spot's cone: the picture's corners are outside it and black.
    assert_eq!(pic.pixel(0, 0), [0, 0, 0]);
    assert_same(&pic, &sdl(src, Path::new(".")));
}

/// A 4×2 picture: rows bottom first (GL's and the Image's order).
const TEXELS: [[u8; 3]; 8] = [
    [255, 0, 0],
    [0, 255, 0],
    [0, 0, 255],
    [255, 255, 0],
    [255, 255, 255],
    [0, 0, 0],
    [255, 0, 255],
    [0, 255, 255],
];

#[test]
fn textured_quad_of_4_3_1() {
    let dir = std::env::temp_dir().join(format!("tiler-gl-api-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // The picture, top row first in the PNG.
    let mut png_bytes = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut png_bytes, 4, 2);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut w = enc.write_header().unwrap();
        let rows: Vec<u8> = TEXELS[4..]
            .iter()
            .chain(&TEXELS[..4])
            .flatten()
            .copied()
            .collect();
        w.write_image_data(&rows).unwrap();
    }
    std::fs::write(dir.join("tex.png"), png_bytes).unwrap();
    // GL_QUADS splits (v0 v1 v3) (v1 v2 v3): the same two triangles in OBJ.
    std::fs::write(
        dir.join("quad.obj"),
        "v 1.0 2.5 1.5\nv 1.0 3.7 1.5\nv 2.0 3.7 1.5\nv 2.0 2.5 1.5\n\
         vt 0.0 0.0\nvt 0.0 0.6\nvt 0.8 0.6\nvt 0.8 0.0\nvn 0 0 1\n\
         f 1/1/1 2/2/1 4/4/1\nf 2/2/1 3/3/1 4/4/1\n",
    )
    .unwrap();
    let src = "camera 1.5 3.1 5  1.5 3.1 1.5  0 1 0\n\
        background 0.3 0.3 0.3\n\
        light 1.5 3.1 4 1 1 1\n\
        ambient .2 .2 .2 diffuse .8 .8 .8\n\
        texture image tex.png\n\
        textureFilter nearest\n\
        mesh quad.obj\n";
    let mut gl = Gl::new(W, H);
    gl.clear_color(0.3, 0.3, 0.3, 1.0);
    start(&mut gl, [1.5, 3.1, 5.0], [1.5, 3.1, 1.5]);
    gl.light_fv(LIGHT0, LightParam::Position, &[1.5, 3.1, 4.0, 1.0]);
    gl.light_model(LightModelParam::Ambient, &[0.1, 0.1, 0.1, 1.0]);
    gl.enable(Cap::Lighting);
    gl.enable(Cap::Light(LIGHT0));
    gl.material_fv(
        Face::FrontAndBack,
        MaterialParam::Ambient,
        &[0.2, 0.2, 0.2, 1.0],
    );
    gl.material_fv(
        Face::FrontAndBack,
        MaterialParam::Specular,
        &[0.0, 0.0, 0.0, 1.0],
    );
    gl.material_f(Face::FrontAndBack, MaterialParam::Shininess, 1.0);
    let bytes: Vec<u8> = TEXELS.iter().flatten().copied().collect();
    gl.tex_image_2d(0, 4, 2, PixelFormat::Rgb, &bytes);
    gl.tex_parameter(TexParam::MinFilter, TexValue::Nearest);
    gl.tex_parameter(TexParam::MagFilter, TexValue::Nearest);
    gl.tex_env(TexEnvMode::Modulate);
    gl.enable(Cap::Texture2D);
    gl.normal3f(0.0, 0.0, 1.0);
    gl.begin(Primitive::Quads); // defines a quadrilateral face
    gl.tex_coord2f(0.0, 0.0);
    gl.vertex3f(1.0, 2.5, 1.5);
    gl.tex_coord2f(0.0, 0.6);
    gl.vertex3f(1.0, 3.7, 1.5);
    gl.tex_coord2f(0.8, 0.6);
    gl.vertex3f(2.0, 3.7, 1.5);
    gl.tex_coord2f(0.8, 0.0);
    gl.vertex3f(2.0, 2.5, 1.5);
    gl.end();
    let pic = gl.finish();
    assert_eq!(gl.get_error(), None);
    let want = sdl(src, &dir);
    std::fs::remove_dir_all(&dir).ok();
    assert!(colors(&pic) > 4, "the quad is drawn");
    assert_same(&pic, &want);
}

#[test]
fn errors_are_recorded_not_panics() {
    let mut gl = Gl::new(8, 8);
    gl.pop_matrix();
    assert_eq!(gl.get_error(), Some(GlError::StackUnderflow));
    assert_eq!(gl.get_error(), None, "glGetError clears the flag");
    gl.begin(Primitive::Triangles);
    gl.translate(1.0, 0.0, 0.0); // not allowed inside glBegin/glEnd
    gl.end();
    assert_eq!(gl.get_error(), Some(GlError::InvalidOperation));
    gl.end(); // glEnd without glBegin
    assert_eq!(gl.get_error(), Some(GlError::InvalidOperation));
    gl.light_f(Light(8), LightParam::SpotCutoff, 45.0);
    assert_eq!(gl.get_error(), Some(GlError::InvalidEnum));
    gl.light_f(LIGHT0, LightParam::SpotCutoff, 120.0);
    assert_eq!(gl.get_error(), Some(GlError::InvalidValue));
    gl.material_f(Face::Front, MaterialParam::Shininess, 200.0);
    assert_eq!(gl.get_error(), Some(GlError::InvalidValue));
    gl.tex_image_2d(0, 4, 4, PixelFormat::Rgb, &[0; 10]);
    assert_eq!(gl.get_error(), Some(GlError::InvalidValue));
    for _ in 0..40 {
        gl.push_matrix();
    }
    assert_eq!(gl.get_error(), Some(GlError::StackOverflow));
    gl.viewport(0, 0, -1, 4);
    assert_eq!(gl.get_error(), Some(GlError::InvalidValue));
    let pic = gl.finish();
    assert_eq!((pic.width, pic.height), (8, 8));
}

#[test]
fn light_position_is_taken_through_the_modelview_at_the_call() {
    // The unit's "move the light with the camera": a light at (0,0,0)
    // given under the identity stays at the eye whatever gluLookAt follows.
    let mut gl = Gl::new(8, 8);
    gl.matrix_mode(MatrixMode::Modelview);
    gl.load_identity();
    gl.light_fv(LIGHT0, LightParam::Position, &[0.0, 0.0, 0.0, 1.0]);
    gl.look_at(4.0, 4.0, 4.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    // And a light given after gluLookAt lands where the view puts it.
    gl.light_fv(LIGHT1, LightParam::Position, &[4.0, 4.0, 4.0, 1.0]);
    gl.light_fv(LIGHT1, LightParam::SpotDirection, &[-1.0, -1.0, -1.0]);
    gl.enable(Cap::Lighting);
    gl.enable(Cap::Light(LIGHT0));
    gl.enable(Cap::Light(LIGHT1));
    gl.solid_cube(1.0);
    let scene = gl.scene();
    assert_eq!(scene.lights.len(), 2);
    assert!(scene.lights.iter().all(|l| l.moves_with_camera));
    assert_eq!(
        scene.lights[0].position,
        tiler_scene::Vec4::new(0.0, 0.0, 0.0, 1.0)
    );
    let p = scene.lights[1].position;
    assert!(p.truncate().length() < 1e-5 && p.w == 1.0, "{p}");
    let d = scene.lights[1].spot_direction.normalize();
    assert!((d - tiler_scene::Vec3::NEG_Z).length() < 1e-5, "{d}");
    // The light defaults: LIGHT0 white, the others black.
    assert_eq!(scene.lights[0].diffuse, tiler_scene::Vec3::ONE);
    assert_eq!(scene.lights[1].diffuse, tiler_scene::Vec3::ZERO);
}

#[test]
fn unlit_geometry_is_its_color() {
    // Lighting disabled: glColor3f paints; a red triangle over the view.
    let mut gl = Gl::new(16, 16);
    gl.clear_color(0.0, 0.0, 1.0, 1.0);
    gl.clear(COLOR_BUFFER_BIT);
    gl.color3f(1.0, 0.0, 0.0);
    gl.begin(Primitive::Polygon);
    gl.vertex2f(-1.0, -1.0);
    gl.vertex2f(1.0, -1.0);
    gl.vertex2f(1.0, 1.0);
    gl.vertex2f(-1.0, 1.0);
    gl.end();
    let pic = gl.finish();
    assert!(pic.rgb.chunks(3).all(|c| c == [255, 0, 0]));
    // A viewport of the lower-left quarter: the rest is the clear color.
    gl.viewport(0, 0, 8, 8);
    let pic = gl.finish();
    assert_eq!(pic.pixel(0, 15), [255, 0, 0]);
    assert_eq!(pic.pixel(0, 0), [0, 0, 255]);
    assert_eq!(pic.pixel(15, 15), [0, 0, 255]);
}

/// A lit sphere seen through the projection `project` sets.
fn lit_sphere(project: impl Fn(&mut Gl)) -> (Picture, Gl) {
    let mut gl = Gl::new(W, H);
    gl.clear(COLOR_BUFFER_BIT | DEPTH_BUFFER_BIT);
    gl.enable(Cap::DepthTest);
    gl.matrix_mode(MatrixMode::Projection);
    gl.load_identity();
    project(&mut gl);
    gl.matrix_mode(MatrixMode::Modelview);
    gl.load_identity();
    gl.look_at(3.0, 2.0, 4.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    gl.light_fv(LIGHT0, LightParam::Position, &[3.0, 4.0, 5.0, 1.0]);
    gl.enable(Cap::Lighting);
    gl.enable(Cap::Light(LIGHT0));
    gl.solid_sphere(1.0, 24, 12);
    let picture = gl.finish();
    (picture, gl)
}

/// One frame of a lit sphere, drawn from a clear in `gl`.
fn sphere_frame(gl: &mut Gl) -> Picture {
    start(gl, [3.0, 2.0, 4.0], [0.0; 3]);
    gl.light_fv(LIGHT0, LightParam::Position, &[3.0, 4.0, 5.0, 1.0]);
    gl.enable(Cap::Lighting);
    gl.enable(Cap::Light(LIGHT0));
    gl.solid_sphere(1.0, 24, 12);
    gl.finish()
}

#[test]
fn a_context_draws_frame_after_frame_with_one_renderer() {
    // One context keeps its renderer (threads, buffers) across frames, a
    // viewport change and a new thread count: every frame is the picture a
    // fresh context draws.
    let fresh = sphere_frame(&mut Gl::new(W, H));
    let mut quarter = Gl::new(W, H);
    quarter.viewport(0, 0, W as i32 / 2, H as i32 / 2);
    let fresh_quarter = sphere_frame(&mut quarter);
    let mut gl = Gl::new(W, H);
    assert_same(&sphere_frame(&mut gl), &fresh);
    gl.viewport(0, 0, W as i32 / 2, H as i32 / 2);
    assert_same(&sphere_frame(&mut gl), &fresh_quarter);
    gl.viewport(0, 0, W as i32, H as i32);
    assert_same(&sphere_frame(&mut gl), &fresh);
    gl.set_threads(3);
    assert_same(&sphere_frame(&mut gl), &fresh);
    assert!(colors(&fresh) > 10 && fresh != fresh_quarter);
}

#[test]
fn a_centered_frustum_is_the_perspective_of_the_same_matrix() {
    let (n, f, t) = (0.5, 20.0, 0.2);
    let aspect = W as f64 / H as f64;
    let (frustum, mut gl) = lit_sphere(|gl| gl.frustum(-t * aspect, t * aspect, -t, t, n, f));
    assert_eq!(gl.get_error(), None);
    let fovy = 2.0 * (t / n).atan().to_degrees();
    let (persp, _) = lit_sphere(|gl| gl.perspective(fovy, aspect, n, f));
    assert!(colors(&frustum) > 10, "the sphere is drawn");
    assert_same(&frustum, &persp);
    // The matrix is glFrustum's (OpenGL's definition), to rounding.
    let m = gl.camera().clip_from_eye();
    let (r, l, b) = (t * aspect, -t * aspect, -t);
    assert!((m.x_axis.x - 2.0 * n / (r - l)).abs() < 1e-12);
    assert!((m.y_axis.y - 2.0 * n / (t - b)).abs() < 1e-12);
    assert!((m.z_axis.z + (f + n) / (f - n)).abs() < 1e-12);
    assert!((m.w_axis.z + 2.0 * f * n / (f - n)).abs() < 1e-12);
    // Bad frusta are GL_INVALID_VALUE, an off-center one a warning.
    let mut gl = Gl::new(8, 8);
    gl.matrix_mode(MatrixMode::Projection);
    gl.frustum(-1.0, 1.0, -1.0, 1.0, 0.0, 10.0);
    assert_eq!(gl.get_error(), Some(GlError::InvalidValue));
    gl.frustum(1.0, 1.0, -1.0, 1.0, 1.0, 10.0);
    assert_eq!(gl.get_error(), Some(GlError::InvalidValue));
    let (_, gl) = lit_sphere(|gl| gl.frustum(-0.1, 0.3, -0.2, 0.2, 0.5, 20.0));
    assert!(
        !gl.warnings().is_empty(),
        "an off-center frustum is reported"
    );
}

#[test]
fn texture_objects_keep_their_own_pictures_and_parameters() {
    let quad = |gl: &mut Gl| {
        gl.clear(COLOR_BUFFER_BIT | DEPTH_BUFFER_BIT);
        gl.matrix_mode(MatrixMode::Projection);
        gl.load_identity();
        gl.ortho(-1.0, 1.0, -1.0, 1.0, -1.0, 1.0);
        gl.matrix_mode(MatrixMode::Modelview);
        gl.load_identity();
        gl.enable(Cap::Texture2D);
        gl.tex_env(TexEnvMode::Replace);
        gl.begin(Primitive::Quads);
        for (s, t) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
            gl.tex_coord2f(s, t);
            gl.vertex2f(2.0 * s - 1.0, 2.0 * t - 1.0);
        }
        gl.end();
        gl.finish()
    };
    let mut gl = Gl::new(16, 16);
    let names = gl.gen_textures(2);
    assert_eq!(names.len(), 2);
    assert!(names.iter().all(|&n| n != 0 && !gl.is_texture(n)));
    let (red, blue) = (names[0], names[1]);
    gl.bind_texture(red);
    gl.tex_image_2d(0, 1, 1, PixelFormat::Rgb, &[255, 0, 0]);
    gl.tex_parameter(TexParam::MinFilter, TexValue::Nearest);
    gl.bind_texture(blue);
    gl.tex_image_2d(0, 1, 1, PixelFormat::Rgb, &[0, 0, 255]);
    // blue keeps the initial mipmap filter: incomplete, so not applied
    gl.bind_texture(red);
    assert!(gl.is_texture(red) && gl.is_texture(blue));
    let p = quad(&mut gl);
    assert_eq!(p.pixel(8, 8), [255, 0, 0]);
    gl.bind_texture(blue);
    let p = quad(&mut gl);
    assert_ne!(
        p.pixel(8, 8),
        [0, 0, 255],
        "blue's own filter is a mipmap one"
    );
    gl.tex_parameter(TexParam::MinFilter, TexValue::Linear);
    assert_eq!(quad(&mut gl).pixel(8, 8), [0, 0, 255]);
    gl.bind_texture(red);
    assert_eq!(
        quad(&mut gl).pixel(8, 8),
        [255, 0, 0],
        "red kept its picture"
    );
    // New names skip the ones in use; a deleted bound texture leaves 0 bound.
    let more = gl.gen_textures(1);
    assert!(!names.contains(&more[0]));
    gl.delete_textures(&[red]);
    assert!(!gl.is_texture(red));
    assert_ne!(
        quad(&mut gl).pixel(8, 8),
        [255, 0, 0],
        "the default texture has no picture"
    );
    assert_eq!(gl.get_error(), None);
    gl.gen_textures(usize::MAX);
    assert_eq!(gl.get_error(), Some(GlError::InvalidValue));
}

#[test]
fn color_material_makes_gl_color_the_material() {
    let draw = |tracking: bool| {
        let mut gl = Gl::new(W, H);
        start(&mut gl, [3.0, 2.0, 4.0], [0.0; 3]);
        gl.light_fv(LIGHT0, LightParam::Position, &[3.0, 4.0, 5.0, 1.0]);
        gl.enable(Cap::Lighting);
        gl.enable(Cap::Light(LIGHT0));
        if tracking {
            gl.color_material(Face::FrontAndBack, MaterialParam::Diffuse);
            gl.enable(Cap::ColorMaterial);
            gl.color3f(0.9, 0.3, 0.1);
        } else {
            gl.material_fv(
                Face::FrontAndBack,
                MaterialParam::Diffuse,
                &[0.9, 0.3, 0.1, 1.0],
            );
        }
        gl.solid_sphere(1.0, 24, 12);
        let p = gl.finish();
        assert_eq!(gl.get_error(), None);
        p
    };
    let tracked = draw(true);
    assert_same(&tracked, &draw(false));
    assert!(colors(&tracked) > 10);
    let mut gl = Gl::new(8, 8);
    gl.color_material(Face::Front, MaterialParam::Shininess);
    assert_eq!(gl.get_error(), Some(GlError::InvalidEnum));
    assert!(!gl.is_enabled(Cap::ColorMaterial));
}
