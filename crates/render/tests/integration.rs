//! tiler-render's integration tests as one test binary: each file
//! `tests/NAME.rs` listed here is a module, its tests named `NAME::…`
//! (`cargo test -p tiler-render --release --test integration NAME::`), one
//! link of the crate instead of one per file. With `autotests = false` a
//! new file under `tests/` must be listed here; the root crate's
//! `every_test_file_is_built` checks that.

mod common;

#[path = "camera_light.rs"]
mod camera_light;
#[path = "lighting_closed_form.rs"]
mod lighting_closed_form;
#[path = "raster_rules.rs"]
mod raster_rules;
#[path = "shadow_buffer.rs"]
mod shadow_buffer;
#[path = "texture_closed_form.rs"]
mod texture_closed_form;
