//! What the tests of wivi's crates share, so that no test file copies another's helpers or
//! includes another crate's test files by path: the repository's files (the default
//! building, the small scenario), one quick run shared by every test binary that only reads
//! it, synthetic datasets (feature `synthetic`) and the UJI long-term data.
//!
//! It depends on no wivi crate but for the dataset types (`wivi-dataset`) of `synthetic`, so that a crate's
//! tests can use it without building the others: helpers that need a scene or a world live
//! in the tests of `wivi-sim`, which get the building's file from here.

mod quick;
#[cfg(feature = "synthetic")]
pub mod synthetic;
mod uji;

pub use quick::{copy_dir, quick_run, QuickRun};
pub use uji::{require_uji_dir, uji_dir, uji_dir_or_skip, UJI_DIR_VAR};

use std::path::{Path, PathBuf};

/// The repository root (the workspace's directory).
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("the test-support crate lives in the repository root")
        .to_path_buf()
}

/// The default building, `scenes/teaching-building.toml`.
pub fn building_toml() -> PathBuf {
    repo().join("scenes/teaching-building.toml")
}

/// The small scenario the tests run, `scenarios/quick.toml`.
pub fn quick_toml() -> PathBuf {
    repo().join("scenarios/quick.toml")
}

/// The scene line of `scenarios/quick.toml`, relative to the scenario's folder.
const QUICK_SCENE_LINE: &str = "scene = \"../scenes/teaching-building.toml\"";

/// `scenarios/quick.toml`'s text with its scene path made absolute, for a copy written
/// outside the repository.
pub fn quick_text_with_absolute_scene() -> String {
    quick_text_edited(&[])
}

/// `scenarios/quick.toml` made smaller still (every sixth point of Corridor A: 7 points; 40
/// scans and 8 photos each), written into `dir` as `small.toml` with its scene path made
/// absolute. Fails when an edit no longer matches quick.toml, so a change there cannot make
/// the tests quietly record something else.
pub fn small_scenario(dir: &Path) -> PathBuf {
    let text = quick_text_edited(&[
        ("every = 3", "every = 6"),
        ("scans_per_point = 200", "scans_per_point = 40"),
        ("photos_per_point = 100", "photos_per_point = 8"),
    ]);
    let path = dir.join("small.toml");
    std::fs::write(&path, text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    path
}

/// `scenarios/quick.toml`'s text with its scene path made absolute and each `(from, to)`
/// replaced once; panics when the scene line or a `from` is no longer there.
fn quick_text_edited(edits: &[(&str, &str)]) -> String {
    let path = quick_toml();
    let mut text =
        std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let scene_line = format!("scene = {:?}", building_toml().display().to_string());
    for &(from, to) in [(QUICK_SCENE_LINE, scene_line.as_str())]
        .iter()
        .chain(edits)
    {
        assert!(
            text.contains(from),
            "scenarios/quick.toml no longer has «{from}»: update the tests' edits"
        );
        text = text.replacen(from, to, 1);
    }
    text
}
