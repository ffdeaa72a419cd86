//! What the command-line tests share: the built `wivi`, the quick run made with it, and the
//! two outcomes a user sees — success, or one clear sentence and exit status 1. The
//! repository's files come from `wivi-test-support`.
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};
use std::sync::OnceLock;
// Not every test binary uses each.
#[allow(unused_imports)]
pub use wivi_test_support::{quick_text_with_absolute_scene, repo, QuickRun};

/// The `wivi` binary of this package, with Mesa's `XDG_RUNTIME_DIR` warning silenced.
pub fn wivi() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_wivi"));
    c.env("XDG_RUNTIME_DIR", std::env::temp_dir());
    c
}

/// `wivi --threads 2 run --quick --quiet` of this package's `wivi`, made once for all the
/// test binaries that read it (`wivi_test_support::quick_run`): read it, do not write there.
pub fn quick_run() -> &'static QuickRun {
    static RUN: OnceLock<QuickRun> = OnceLock::new();
    RUN.get_or_init(|| {
        wivi_test_support::quick_run(
            Path::new(env!("CARGO_BIN_EXE_wivi")),
            Path::new(env!("CARGO_TARGET_TMPDIR")),
        )
    })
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
