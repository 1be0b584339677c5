//! What the renderer's closed-form tests share: a camera whose pixels map
//! to world units simply, and shapes built without the SDL reader.

#![allow(dead_code)]

use std::sync::Arc;

use tiler_scene::shapes::{tessellate, GenericShape};
use tiler_scene::{CameraSpec, DVec3, Mat4, Material, ProjectionSpec, Shape};

/// From (0, 0, 10) looking down −z, `glOrtho(−4, 4, −3, 3, 1, 20)`: at
/// W×H pixels, pixel (x, y) sees world (−4 + 8(x + ½)/W, 3 − 6(y + ½)/H).
pub fn ortho_camera_over_xy() -> CameraSpec {
    CameraSpec {
        set: Some((DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO, DVec3::Y)),
        moves: vec![],
        projection: ProjectionSpec::Ortho {
            left: -4.0,
            right: 4.0,
            bottom: -3.0,
            top: 3.0,
            near: 1.0,
            far: 20.0,
        },
    }
}

/// A generic shape at the given tessellation, one material on both faces.
pub fn shape(
    kind: GenericShape,
    (slices, stacks): (u32, u32),
    world_from_object: Mat4,
    material: Material,
) -> Shape {
    let mesh = Arc::new(tessellate(kind, slices, stacks));
    Shape::new(kind.keyword(), mesh, world_from_object, material)
}
