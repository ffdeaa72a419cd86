//! What the command-line tests share: the built `wivi`, the repository root, and the two
//! outcomes a user sees — success, or one clear sentence and exit status 1.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The `wivi` binary of this package, with Mesa's `XDG_RUNTIME_DIR` warning silenced.
pub fn wivi() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_wivi"));
    c.env("XDG_RUNTIME_DIR", std::env::temp_dir());
    c
}

/// The repository root.
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Runs `cmd`, which must succeed; its output.
pub fn succeed(cmd: &mut Command) -> Output {
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "{:?} failed:\n{}",
        cmd,
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// The one `wivi: ...` line of a failed run, which must have exited with status 1 without a
/// panic. Other stderr lines (a Vulkan loader's complaints) are allowed.
pub fn one_line_error(out: &Output) -> String {
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let lines: Vec<&str> = stderr.lines().filter(|l| l.starts_with("wivi: ")).collect();
    assert_eq!(lines.len(), 1, "{stderr}");
    lines[0].to_string()
}

/// `scenarios/quick.toml`'s text with its scene path made absolute, for a copy written
/// outside the repository.
pub fn quick_text_with_absolute_scene() -> String {
    let text = std::fs::read_to_string(repo().join("scenarios/quick.toml")).unwrap();
    let scene = repo().join("scenes/teaching-building.toml");
    text.replace(
        "scene = \"../scenes/teaching-building.toml\"",
        &format!("scene = {:?}", scene.display().to_string()),
    )
}
