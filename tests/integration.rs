//! The root crate's integration tests as one test binary: each file
//! `tests/NAME.rs` listed here is a module, its tests named `NAME::…`
//! (`cargo test --release --test integration NAME::`). One binary links the
//! workspace once where a binary per file linked it some twenty times, the
//! bulk of a cold `cargo test --release`.
//!
//! `tests/same_bytes.rs` stays a binary of its own: it forces each SIMD
//! variant for the whole process (`tiler_render::simd::force`), which must
//! not leak into tests running beside it. A new file under `tests/` must be
//! listed here or be a `[[test]]` of its own in `Cargo.toml`
//! (`autotests = false`): `every_test_file_is_built` below fails otherwise.

mod common;

#[path = "animate.rs"]
mod animate;
#[path = "cli.rs"]
mod cli;
#[path = "compare.rs"]
mod compare;
#[path = "corpus.rs"]
mod corpus;
#[path = "csg_closed_form.rs"]
mod csg_closed_form;
#[path = "doc_commands.rs"]
mod doc_commands;
#[path = "export.rs"]
mod export;
#[path = "fuzz.rs"]
mod fuzz;
#[path = "gallery.rs"]
mod gallery;
#[path = "gl_api.rs"]
mod gl_api;
#[path = "mesa_csg.rs"]
mod mesa_csg;
#[path = "mesa_foundation.rs"]
mod mesa_foundation;
#[path = "mesa_shadows.rs"]
mod mesa_shadows;
#[path = "mesa_textures.rs"]
mod mesa_textures;
#[path = "newcomer.rs"]
mod newcomer;
#[path = "probe.rs"]
mod probe;
#[path = "reliability.rs"]
mod reliability;
#[path = "threads.rs"]
mod threads;
#[path = "window.rs"]
mod window;

/// Every `tests/*.rs` of the workspace's packages that set
/// `autotests = false` is compiled: a module of the package's
/// `tests/integration.rs` or a `[[test]]` target of its own (cargo no longer
/// finds them by itself).
#[test]
fn every_test_file_is_built() {
    let root = common::root();
    let mut packages = vec![root.clone()];
    for entry in std::fs::read_dir(root.join("crates")).unwrap() {
        packages.push(entry.unwrap().path());
    }
    let mut missing = Vec::new();
    for package in packages {
        let Ok(manifest) = std::fs::read_to_string(package.join("Cargo.toml")) else {
            continue;
        };
        if !manifest.contains("autotests = false") {
            continue;
        }
        let tests = package.join("tests");
        let modules = std::fs::read_to_string(tests.join("integration.rs")).unwrap_or_default();
        for entry in std::fs::read_dir(&tests).unwrap() {
            let name = entry.unwrap().file_name().into_string().unwrap();
            if !name.ends_with(".rs") || name == "integration.rs" {
                continue;
            }
            let module = format!("#[path = \"{name}\"]");
            let target = format!("path = \"tests/{name}\"");
            if !modules.contains(&module) && !manifest.contains(&target) {
                missing.push(tests.join(name));
            }
        }
    }
    assert!(missing.is_empty(), "not built by cargo test: {missing:?}");
}
