//! tiler-sdl's integration tests as one test binary: each file
//! `tests/NAME.rs` listed here is a module, its tests named `NAME::…`
//! (`cargo test -p tiler-sdl --release --test integration NAME::`), one
//! link of the crate instead of one per file. With `autotests = false` a
//! new file under `tests/` must be listed here; the root crate's
//! `every_test_file_is_built` checks that.

#[path = "budgets.rs"]
mod budgets;
#[path = "corpus.rs"]
mod corpus;
#[path = "csg.rs"]
mod csg;
#[path = "errors.rs"]
mod errors;
#[path = "lenient.rs"]
mod lenient;
#[path = "state.rs"]
mod state;
