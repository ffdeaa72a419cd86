//! What the survey tests of `wivi-sim` and of the `wivi` command line share (the latter
//! includes this file by path).
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// The repository root.
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// `scenarios/quick.toml` made smaller still (every sixth point of Corridor A: 7 points; 40
/// scans and 8 photos each), written into `dir` as `small.toml` with its scene path made
/// absolute. Fails when an edit no longer matches quick.toml, so a change there cannot make
/// the tests quietly record something else.
pub fn small_scenario(dir: &Path) -> PathBuf {
    let scene = repo().join("scenes/teaching-building.toml");
    let scene_line = format!("scene = {:?}", scene.display().to_string());
    let edits = [
        (
            "scene = \"../scenes/teaching-building.toml\"",
            scene_line.as_str(),
        ),
        ("every = 3", "every = 6"),
        ("scans_per_point = 200", "scans_per_point = 40"),
        ("photos_per_point = 100", "photos_per_point = 8"),
    ];
    let mut text = std::fs::read_to_string(repo().join("scenarios/quick.toml")).unwrap();
    for (from, to) in edits {
        assert!(
            text.contains(from),
            "scenarios/quick.toml no longer has «{from}»: update the small scenario's edits"
        );
        text = text.replacen(from, to, 1);
    }
    let path = dir.join("small.toml");
    std::fs::write(&path, text).unwrap();
    path
}
