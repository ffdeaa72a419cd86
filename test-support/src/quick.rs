//! One `wivi --threads 2 run --quick --quiet` for every test binary that only reads a quick
//! run (the explain, report page, MCAP and end-to-end tests), made once under the target
//! directory instead of once per binary.
//!
//! `cargo test` runs test binaries one after another, but two `cargo test`s, or a runner
//! that starts binaries side by side, may ask at once: a file lock makes the second wait for
//! the first's run. The run is made again when its key changes: the `wivi` binary's path,
//! size and modification time and the bytes of `scenarios/quick.toml` and the default
//! building, so that a test never reads an older build's output. A run cut off half-way has
//! no key file and is made again.

use std::collections::hash_map::DefaultHasher;
use std::fs::{self, File};
use std::hash::{Hash, Hasher};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::UNIX_EPOCH;

/// A finished quick run: read it, do not write into it (copy it with [`copy_dir`] first).
#[derive(Debug, Clone)]
pub struct QuickRun {
    /// The run directory (`survey/`, `model/`, `test/`, `results/`, `report/`).
    pub dir: PathBuf,
    /// What `wivi run` printed on its standard output: each day's table, the report's path.
    pub stdout: String,
}

/// The quick run of the `wivi` binary `exe` on two threads, in the folder `shared-quick-run`
/// of `tmp` (an integration test's `CARGO_TARGET_TMPDIR`): the one there when its key
/// matches, else made now (under the lock) with `WIVI_THREADS`, `RAYON_NUM_THREADS`,
/// `CANDLE_NUM_THREADS` and `LP_NUM_THREADS` removed so that only `--threads` decides. Panics with `wivi`'s
/// standard error when the run fails.
pub fn quick_run(exe: &Path, tmp: &Path) -> QuickRun {
    let base = tmp.join("shared-quick-run");
    let (dir, stdout_file, key_file) = (base.join("run"), base.join("stdout"), base.join("key"));
    fs::create_dir_all(tmp).unwrap_or_else(|e| panic!("{}: {e}", tmp.display()));
    let lock_path = tmp.join("shared-quick-run.lock");
    let lock = File::create(&lock_path).unwrap_or_else(|e| panic!("{}: {e}", lock_path.display()));
    lock.lock()
        .unwrap_or_else(|e| panic!("{}: cannot lock: {e}", lock_path.display()));
    let key = key(exe);
    if fs::read_to_string(&key_file).is_ok_and(|k| k == key) {
        let stdout = fs::read_to_string(&stdout_file)
            .unwrap_or_else(|e| panic!("{}: {e}", stdout_file.display()));
        return QuickRun { dir, stdout };
    }
    if base.exists() {
        fs::remove_dir_all(&base).unwrap_or_else(|e| panic!("{}: {e}", base.display()));
    }
    fs::create_dir_all(&base).unwrap_or_else(|e| panic!("{}: {e}", base.display()));
    let out = Command::new(exe)
        .args(["--threads", "2", "run", "--quick", "--quiet", "--out"])
        .arg(&dir)
        .current_dir(crate::repo())
        .env_remove("WIVI_THREADS")
        .env_remove("RAYON_NUM_THREADS")
        .env_remove("CANDLE_NUM_THREADS")
        .env_remove("LP_NUM_THREADS")
        .env(
            "XDG_RUNTIME_DIR",
            std::env::var_os("XDG_RUNTIME_DIR").unwrap_or_else(|| std::env::temp_dir().into()),
        )
        .output()
        .unwrap_or_else(|e| panic!("cannot start {}: {e}", exe.display()));
    assert!(
        out.status.success(),
        "wivi run --quick failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    fs::write(&stdout_file, &stdout).unwrap_or_else(|e| panic!("{}: {e}", stdout_file.display()));
    // Last: the key marks the run finished.
    fs::write(&key_file, &key).unwrap_or_else(|e| panic!("{}: {e}", key_file.display()));
    QuickRun { dir, stdout }
}

/// The run's key: what it was made from, hashed.
fn key(exe: &Path) -> String {
    let meta = fs::metadata(exe).unwrap_or_else(|e| panic!("{}: {e}", exe.display()));
    let modified = meta
        .modified()
        .ok()
        .and_then(|t| t.duration_since(UNIX_EPOCH).ok())
        .map_or(0, |d| d.as_nanos());
    let mut h = DefaultHasher::new();
    (exe, meta.len(), modified).hash(&mut h);
    for f in [crate::quick_toml(), crate::building_toml()] {
        fs::read(&f)
            .unwrap_or_else(|e| panic!("{}: {e}", f.display()))
            .hash(&mut h);
    }
    format!("{:016x}\n", h.finish())
}

/// Copies the directory `from` to `to` (made, with its parents), files and folders.
pub fn copy_dir(from: &Path, to: &Path) {
    fs::create_dir_all(to).unwrap_or_else(|e| panic!("{}: {e}", to.display()));
    for e in fs::read_dir(from).unwrap_or_else(|e| panic!("{}: {e}", from.display())) {
        let e = e.unwrap_or_else(|e| panic!("{}: {e}", from.display()));
        let (src, dst) = (e.path(), to.join(e.file_name()));
        if e.file_type().is_ok_and(|t| t.is_dir()) {
            copy_dir(&src, &dst);
        } else {
            fs::copy(&src, &dst).unwrap_or_else(|e| panic!("{}: {e}", src.display()));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::os::unix::fs::PermissionsExt;

    /// A stand-in for `wivi`: it counts its calls in `calls`, writes `report/metrics.json`
    /// under its last argument (`--out DIR`) and prints a table line.
    fn fake_wivi(dir: &Path, version: &str) -> PathBuf {
        let exe = dir.join("wivi");
        let calls = dir.join("calls");
        fs::write(
            &exe,
            format!(
                "#!/bin/sh\n# {version}\nfor a; do out=$a; done\nmkdir -p \"$out/report\"\n\
                 echo '{{}}' > \"$out/report/metrics.json\"\necho \"$*\" >> {calls:?}\n\
                 echo 'double_layer 1.0'\n"
            ),
        )
        .unwrap();
        fs::set_permissions(&exe, fs::Permissions::from_mode(0o755)).unwrap();
        exe
    }

    fn calls(dir: &Path) -> Vec<String> {
        fs::read_to_string(dir.join("calls"))
            .unwrap_or_default()
            .lines()
            .map(str::to_string)
            .collect()
    }

    #[test]
    fn the_run_is_made_once_and_again_when_the_binary_changes_or_it_was_cut_off_or_failed() {
        let bin = tempfile::tempdir().unwrap();
        let tmp = tempfile::tempdir().unwrap();
        let exe = fake_wivi(bin.path(), "one");
        let run = quick_run(&exe, tmp.path());
        assert_eq!(run.dir, tmp.path().join("shared-quick-run/run"));
        assert_eq!(run.stdout, "double_layer 1.0\n");
        assert!(run.dir.join("report/metrics.json").is_file());
        let args = format!(
            "--threads 2 run --quick --quiet --out {}",
            run.dir.display()
        );
        assert_eq!(calls(bin.path()), [args.as_str()]);
        // Asked again, from another thread as from another binary: the same run, not made.
        let again = std::thread::scope(|s| s.spawn(|| quick_run(&exe, tmp.path())).join());
        assert_eq!(again.unwrap().stdout, run.stdout);
        assert_eq!(calls(bin.path()).len(), 1);
        // A rebuilt binary (another size) makes it again, in a clean folder.
        fs::write(run.dir.join("stale"), "").unwrap();
        let exe = fake_wivi(bin.path(), "two, rebuilt");
        quick_run(&exe, tmp.path());
        assert_eq!(calls(bin.path()).len(), 2);
        assert!(!run.dir.join("stale").exists());
        // A run cut off before its key was written is made again.
        fs::remove_file(tmp.path().join("shared-quick-run/key")).unwrap();
        quick_run(&exe, tmp.path());
        assert_eq!(calls(bin.path()).len(), 3);
        quick_run(&exe, tmp.path());
        assert_eq!(calls(bin.path()).len(), 3);

        // A failed run: a panic with its standard error, and no key. (In the same test as
        // the rest: a script written while another test forks may fail with ETXTBSY.)
        let tmp = tempfile::tempdir().unwrap();
        let exe = bin.path().join("failing-wivi");
        fs::write(&exe, "#!/bin/sh\necho 'wivi: no lavapipe' >&2\nexit 1\n").unwrap();
        fs::set_permissions(&exe, fs::Permissions::from_mode(0o755)).unwrap();
        let e = std::panic::catch_unwind(|| quick_run(&exe, tmp.path())).unwrap_err();
        let msg = e.downcast_ref::<String>().unwrap();
        assert_eq!(msg, "wivi run --quick failed:\nwivi: no lavapipe\n");
        assert!(!tmp.path().join("shared-quick-run/key").exists());
    }
}
