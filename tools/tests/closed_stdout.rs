//! `wivi … | head -1`: when the reader of its output has gone, wivi ends as Unix tools do,
//! killed quietly by SIGPIPE, not with a panic ("failed printing to stdout") and status 101.
#![cfg(unix)]

mod cli;

use cli::wivi;
use std::os::fd::{FromRawFd, OwnedFd};
use std::os::unix::process::ExitStatusExt;
use std::process::{Command, Stdio};
use wivi_test_support::building_toml;
use wivi_test_support::synthetic::{self, Synth};

/// The write end of a pipe whose read end is already closed.
fn closed_pipe() -> Stdio {
    let mut fds = [0; 2];
    // SAFETY: `fds` has room for the two descriptors; each is owned exactly once below.
    unsafe {
        assert_eq!(libc::pipe(fds.as_mut_ptr()), 0);
        libc::close(fds[0]);
        Stdio::from(OwnedFd::from_raw_fd(fds[1]))
    }
}

/// Runs `cmd` with its stdout closed: no panic, and the end a closed pipe gives.
fn ends_quietly(mut cmd: Command) {
    let out = cmd
        .stdout(closed_pipe())
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{cmd:?}: {stderr}");
    assert_eq!(
        out.status.signal(),
        Some(libc::SIGPIPE),
        "{cmd:?}: {:?}, {stderr}",
        out.status
    );
}

#[test]
fn commands_whose_stdout_is_closed_end_by_sigpipe_without_a_panic() {
    let mut scene = wivi();
    scene.args(["scene", "check"]).arg(building_toml());
    ends_quietly(scene);

    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("survey");
    synthetic::dataset(&Synth::default()).write(&data).unwrap();
    let mut check = wivi();
    check.args(["dataset", "check"]).arg(&data);
    ends_quietly(check);

    // `train` prints the survey's summary before it trains: it ends there, writing nothing.
    let model = tmp.path().join("model");
    let mut train = wivi();
    train
        .args(["train", "--wifi-only", "--epochs", "1", "--data"])
        .arg(&data)
        .arg("--out")
        .arg(&model);
    ends_quietly(train);
    assert!(!model.join("model.json").exists());
}
