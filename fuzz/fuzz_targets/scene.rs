//! Scene files: any text through the parser, the checks and `prepare`, then one small frame.
//!
//! Paths in the text are relative to `assets/scenes/`, so the seeds' meshes and environments
//! load. What the fuzzer asks for is capped before anything is built ([`prism_fuzz::shrink`]),
//! so that every input takes milliseconds; the limits themselves have their own tests. Oracles:
//! no panic, every error is one line, and every pixel in range.

#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use prism_fuzz::{draw_small, names_a_device, one_line};
use prism_scene::Scene;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if names_a_device(text) {
        return;
    }
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/scenes");
    match Scene::from_toml(text, "fuzz.toml", &base) {
        Ok(scene) => draw_small(scene),
        Err(e) => one_line(&e),
    }
});
