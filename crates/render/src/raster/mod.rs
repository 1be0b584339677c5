//! The tiler (§4.2: "a polygon fill routine is sometimes called a tiler").
//!
//! Triangles arrive in image coordinates (x right, y down, pixel centers at
//! half-integers). `setup` snaps them to 1/256 pixel, orients them, and
//! turns depth, 1/w and every varying into plane equations; `tile` walks
//! the pixels of one screen tile with integer edge functions (a pixel is
//! covered when its center is inside; centers exactly on an edge belong to
//! top and left edges only, so two triangles sharing an edge never both
//! cover a pixel, nor leave it uncovered). `line` draws `drawMode wire`.

pub mod line;
pub mod setup;
pub mod tile;

pub use setup::{setup_triangle, Plane, PrimInfo, RasterTri, TriRecord, WinVertex};
pub use tile::TILE_SIZE;
