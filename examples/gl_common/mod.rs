//! What the GL examples share: where their pictures go and how they are
//! written (PNG, with the `png` crate), and the report of GL errors and
//! the renderer's deviations.

use std::path::PathBuf;

use tiler_gl::Gl;
use tiler_render::Picture;

/// `target/gl-examples/NAME.png`.
pub fn out_path(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/gl-examples");
    std::fs::create_dir_all(&dir).expect("can create target/gl-examples");
    dir.join(format!("{name}.png"))
}

/// Writes a picture as an 8-bit RGB PNG and prints where.
pub fn save(picture: &Picture, name: &str) {
    let path = out_path(name);
    let file = std::fs::File::create(&path).expect("can create the picture");
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), picture.width, picture.height);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let mut w = enc.write_header().expect("PNG header");
    w.write_image_data(&picture.rgb).expect("PNG data");
    println!("wrote {}", path.display());
}

/// Prints `glGetError` and the deviations the calls ran into.
pub fn report(gl: &mut Gl) {
    if let Some(e) = gl.get_error() {
        println!("glGetError: {e}");
    }
    for w in gl.warnings() {
        println!("note: {w}");
    }
}
