#![no_main]

#[path = "../harness.rs"]
mod harness;

/// Files the scenes name are looked for beside the texture scenes.
fn assets() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/scenes/textures")
}

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::render(data, &assets()));
