//! The sharded sweep on a real one-node Slurm: `deploy/slurm/test-local.sh` starts munged,
//! slurmctld and slurmd on localhost from a generated slurm.conf, runs a small sweep of
//! `scenarios/quick.toml` unsharded, submits it through `deploy/slurm/sweep.sbatch` as a
//! training job, an array of 2 shards and a dependent merge, waits, checks the merge equals
//! the unsharded sweep byte for byte, and stops every daemon it started by PID.
//!
//! Ignored by default: it needs root and Debian's `slurm-wlm` and `munge`
//! (`scripts/setup-system.sh`). `.ci/run` runs it:
//! `cargo test --release -p wivi --test sweep_slurm -- --ignored`.

mod cli;

use cli::repo;
use std::process::Command;

#[test]
#[ignore = "starts Slurm daemons as root: cargo test --release -p wivi --test sweep_slurm -- --ignored"]
fn a_sweep_sharded_on_slurm_merges_to_the_unsharded_sweep() {
    let out = Command::new("bash")
        .current_dir(repo())
        .env("WIVI", env!("CARGO_BIN_EXE_wivi"))
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .args([
            "deploy/slurm/test-local.sh",
            "--shards",
            "2",
            "--reuse-model",
            "--",
            "--scenario",
            "scenarios/quick.toml",
            "--ap-change",
            "0,1",
            "--remove",
            "2",
            "--seeds",
            "2",
        ])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stdout}\n{stderr}");
    assert!(
        stdout.contains("the merge of 2 shards equals the unsharded sweep byte for byte"),
        "{stdout}\n{stderr}"
    );
    // Every daemon it started is gone: none is left listening on its slurm.conf.
    let dir = stderr
        .lines()
        .find_map(|l| l.strip_prefix("test-local.sh: in "))
        .expect("the script names its directory");
    let ps = Command::new("ps").args(["-eo", "args"]).output().unwrap();
    let ps = String::from_utf8_lossy(&ps.stdout);
    assert!(!ps.contains(dir), "daemons of {dir} still run:\n{ps}");
}
