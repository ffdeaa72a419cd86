//! Shared helpers for wivi's end-to-end tests: running the `wivi` command line as a child
//! process and reading what a run leaves behind.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Files every report holds besides the figures: the metrics, the estimates, the text, the
/// page.
pub const REPORT_FILES: [&str; 4] = ["metrics.json", "estimates.json", "report.md", "report.html"];

/// What one `wivi` invocation did.
#[derive(Debug)]
pub struct Run {
    /// Its exit status was success.
    pub ok: bool,
    /// Its standard output.
    pub stdout: String,
    /// Its standard error.
    pub stderr: String,
}

/// Runs the `wivi` command line `exe` with `args` in the workspace root (where the scenario
/// paths resolve), with `RAYON_NUM_THREADS` removed so that only `--threads` decides.
pub fn wivi(exe: &Path, args: &[&str]) -> Run {
    let root = workspace_root();
    let out: Output = Command::new(exe)
        .args(args)
        .current_dir(&root)
        .env_remove("RAYON_NUM_THREADS")
        .env_remove("CANDLE_NUM_THREADS")
        .env_remove("LP_NUM_THREADS")
        .env(
            "XDG_RUNTIME_DIR",
            std::env::var_os("XDG_RUNTIME_DIR").unwrap_or_else(|| "/tmp".into()),
        )
        .output()
        .unwrap_or_else(|e| panic!("cannot start {}: {e}", exe.display()));
    Run {
        ok: out.status.success(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// The workspace root (the parent of this crate's directory).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
}

/// The bytes of `dir/name`, or a panic naming the missing file.
pub fn read(dir: &Path, name: &str) -> Vec<u8> {
    std::fs::read(dir.join(name)).unwrap_or_else(|e| panic!("{}: {e}", dir.join(name).display()))
}

/// `dir/name` parsed as JSON.
pub fn json(dir: &Path, name: &str) -> serde_json::Value {
    serde_json::from_slice(&read(dir, name))
        .unwrap_or_else(|e| panic!("{}: not JSON ({e})", dir.join(name).display()))
}
