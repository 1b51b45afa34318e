//! OBJ bytes through everything: decoding, loading, building, checking, drawing.
//!
//! Any panic is a finding: the loader must refuse bad input with an error, and for
//! everything it accepts [`bspaint::lab::check::audit`] must find the tree well formed, each
//! face covered exactly and every interior pixel the same as the reference's. Save a
//! finding under `tests/fuzz/regressions/` and `tests/fuzz_regressions.rs` replays it.

#![no_main]

use bspaint::SceneOptions;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(scene) = bspaint::scene::load_obj_bytes(data, "fuzz.obj", "fuzz", None, &SceneOptions::default()) else {
        return;
    };
    // Keep each run small: a soup of a few hundred triangles can make a million fragments.
    if let Err(failure) = bspaint::lab::check::audit(&scene, 50_000, (40, 30)) {
        panic!("{failure}");
    }
});
