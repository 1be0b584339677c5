//! The world as plain data: what a scene *is*, independent of how it was
//! read (the `tiler-sdl` crate) or how it is drawn (the `tiler-render` crate).
//!
//! Everything here is passive data plus the few pure computations the unit
//! defines on that data: the `Camera` class of §4.5 and the tessellation of
//! the generic shapes (`shapes`, exactly as `shared/shapes.md` says).
//! Dependency direction: `scene ← sdl`, `scene ← render`.

pub mod camera;
pub mod camera_path;
pub mod csg;
pub mod light;
pub mod material;
pub mod mesh;
pub mod scene;
pub mod shapes;
pub mod texture;

pub use camera::{Camera, Projection};
pub use csg::{CsgExpr, CsgOp};
pub use light::Light;
pub use material::{Material, MaterialPair};
pub use mesh::Mesh;
pub use scene::{
    BumpMap, CameraMove, CameraSpec, DrawMode, ProjectionSpec, RayTraceFields, Scene, Settings,
    ShadeModel, Shadows, Shape, SpecularModel, Texturing,
};
pub use texture::{Image, ProceduralKind, TextureFilter, TextureMode, TextureSource, TextureWrap};

pub use glam::{DMat4, DVec3, Mat3, Mat4, Vec2, Vec3, Vec4};
