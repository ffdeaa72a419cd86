//! The scene and scenario fuzz targets' bodies, shared by `fuzz/fuzz_targets/` and
//! `sim/tests/fuzz_readers.rs` (included with `#[path]`): each feeds bytes to the reader the
//! CLI uses (`wivi scene check` → [`Scene::parse`] then [`World::checked`], `wivi scenario
//! check` and `wivi run` → [`Scenario::parse`], its scene kept between inputs) and returns
//! the error's sentence; a panic is the finding.
#![allow(dead_code)]

use std::cell::RefCell;
use std::path::Path;
use wivi_sim::scenario::{Scenario, SceneCache};
use wivi_sim::{Scene, World};

/// Parses and validates `data` as the scene file `scene.toml`, then builds its world with
/// the checks that need it. Bytes that are not UTF-8 are refused before the parser, as
/// `Scene::load` refuses them.
pub fn scene(data: &[u8]) -> Result<(), String> {
    let Ok(text) = std::str::from_utf8(data) else {
        return Ok(());
    };
    let path = Path::new("scene.toml");
    Scene::parse(text, path)
        .and_then(|scene| World::checked(&scene, path))
        .map(|_| ())
        .map_err(|e| e.to_string())
}

thread_local! {
    /// The scenes the scenario target has parsed, so that an input costs its own checks and
    /// not the scene's again (the `scene` target fuzzes those).
    static SCENES: RefCell<SceneCache> = RefCell::new(SceneCache::default());
}

/// Parses and validates `data` as the scenario file `dir/fuzzed.toml` (so its `scene`
/// resolves against `dir`, as the scenarios in `scenarios/` do), with
/// [`Scenario::parse_cached`]: the same result as [`Scenario::parse`].
pub fn scenario(dir: &Path, data: &[u8]) -> Result<(), String> {
    let Ok(text) = std::str::from_utf8(data) else {
        return Ok(());
    };
    SCENES.with_borrow_mut(|scenes| {
        Scenario::parse_cached(text, &dir.join("fuzzed.toml"), scenes)
            .map(|_| ())
            .map_err(|e| e.to_string())
    })
}
