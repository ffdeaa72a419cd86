//! Sharded `wivi sweep` on `scenarios/quick.toml`, as a user (or a cluster) runs it: the same
//! sweep (a share sweep and a kind sweep, 8 points) unsharded and as 3 shards, two of them
//! started at once on a run directory without a model (one trains, the other waits and keeps
//! its model), then `wivi sweep merge`: the same `sweep.json` and figures, byte for byte. A
//! shard killed part way resumes with what it finished; bad `--shard` values, shards of
//! another sweep and missing shards are refused in one sentence.

mod cli;

use cli::{one_line_error, repo, succeed, wivi};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Output;
use std::sync::OnceLock;

/// The sweep's flags: 2 shares and 2 levels of removed APs, 2 seeds each (8 points), in
/// `out`, with `more` after them.
fn sweep_args(out: &Path, more: &[&str]) -> Vec<String> {
    sweep_args_seeds(out, "2", more)
}

/// The same with `seeds` seeds.
fn sweep_args_seeds(out: &Path, seeds: &str, more: &[&str]) -> Vec<String> {
    let out = out.to_string_lossy();
    let flags = [
        "sweep",
        "--quick",
        "--ap-change",
        "0,1",
        "--remove",
        "0,2",
        "--max-move-m",
        "8",
        "--seeds",
        seeds,
        "--out",
        &out,
    ];
    flags.iter().chain(more).map(|s| s.to_string()).collect()
}

/// A fresh directory under the target directory (kept after the test, to look at).
fn fresh(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// The unsharded run's directory and the sharded run's, merged; the two first shards'
/// stderr. Run once for the tests of this file.
struct Runs {
    unsharded: PathBuf,
    sharded: PathBuf,
    first_two: [String; 2],
}

fn runs() -> &'static Runs {
    static RUNS: OnceLock<Runs> = OnceLock::new();
    RUNS.get_or_init(|| {
        let unsharded = fresh("sweep-shards-whole");
        let sharded = fresh("sweep-shards-parts");
        succeed(
            wivi()
                .current_dir(repo())
                .args(["--threads", "2"])
                .args(sweep_args(&unsharded, &["--quiet"])),
        );
        // Shards 1 and 2 at once on a run directory with no survey or model yet.
        let spawn = |i: usize| {
            wivi()
                .current_dir(repo())
                .args(["--threads", "1"])
                .args(sweep_args(&sharded, &["--shard", &format!("{i}/3")]))
                .stdout(std::process::Stdio::piped())
                .stderr(std::process::Stdio::piped())
                .spawn()
                .unwrap()
        };
        let (a, b) = (spawn(1), spawn(2));
        let outs: Vec<Output> = [a, b]
            .into_iter()
            .map(|c| c.wait_with_output().unwrap())
            .collect();
        for o in &outs {
            assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        }
        succeed(
            wivi()
                .current_dir(repo())
                .args(sweep_args(&sharded, &["--quiet", "--shard", "3/3"])),
        );
        succeed(wivi().args(["sweep", "merge", &sharded.join("sweep").to_string_lossy()]));
        let err = |o: &Output| String::from_utf8_lossy(&o.stderr).into_owned();
        Runs {
            unsharded,
            sharded,
            first_two: [err(&outs[0]), err(&outs[1])],
        }
    })
}

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn json(path: &Path) -> Value {
    serde_json::from_slice(&read(path)).unwrap()
}

/// A copy of the sharded run's sweep directory (its shard files and sweep.json only), for a
/// test that edits it.
fn copy_of_shards(name: &str) -> PathBuf {
    let dir = fresh(name);
    std::fs::create_dir_all(&dir).unwrap();
    for e in std::fs::read_dir(runs().sharded.join("sweep")).unwrap() {
        let e = e.unwrap();
        if e.file_type().unwrap().is_file() {
            std::fs::copy(e.path(), dir.join(e.file_name())).unwrap();
        }
    }
    dir
}

#[test]
fn the_merge_of_three_shards_is_the_unsharded_sweep_byte_for_byte() {
    let r = runs();
    for f in ["sweep.json", "sweep.png", "sweep-kinds.png"] {
        let (a, b) = (
            r.unsharded.join("sweep").join(f),
            r.sharded.join("sweep").join(f),
        );
        assert!(
            read(&a) == read(&b),
            "{} differs from {}",
            b.display(),
            a.display()
        );
    }
    let s = json(&r.sharded.join("sweep").join("sweep.json"));
    assert_eq!(s["points"].as_array().unwrap().len(), 4);
    assert_eq!(s["kinds"][0]["points"].as_array().unwrap().len(), 4);
    assert!(s.get("partial").is_none());
    // The points are split 3, 3, 2, each shard every third one from its own.
    for (i, jobs) in [(1, vec![0, 3, 6]), (2, vec![1, 4, 7]), (3, vec![2, 5])] {
        let f = json(&r.sharded.join("sweep").join(format!("shard-{i}-of-3.json")));
        assert_eq!(f["finished"], true);
        let got: Vec<u64> = f["points"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p["job"].as_u64().unwrap())
            .collect();
        assert_eq!(got, jobs, "shard {i}");
    }
}

#[test]
fn shards_started_together_train_once_and_share_the_model() {
    let r = runs();
    let trained: Vec<&String> = r
        .first_two
        .iter()
        .filter(|e| e.contains("training: f_w (2 members), f_v"))
        .collect();
    assert_eq!(
        trained.len(),
        1,
        "exactly one shard trains:\n{:?}",
        r.first_two
    );
    let other = r
        .first_two
        .iter()
        .find(|e| !e.contains("training: f_w"))
        .unwrap();
    assert!(other.contains("training: kept"), "{other}");
    assert!(other.contains("survey: kept"), "{other}");
}

#[test]
fn a_shard_killed_part_way_resumes_with_what_it_finished() {
    let r = runs();
    let dir = fresh("sweep-shards-resume");
    // The run directory as shard 3 leaves it when killed after its first point (its file
    // with that point and not finished), but for the test runs, which it records again.
    for d in ["survey", "model"] {
        copy_dir(&r.sharded.join(d), &dir.join(d));
    }
    let sweep = dir.join("sweep");
    std::fs::create_dir_all(&sweep).unwrap();
    let whole = read(&r.sharded.join("sweep").join("shard-3-of-3.json"));
    let mut part: Value = serde_json::from_slice(&whole).unwrap();
    part["finished"] = false.into();
    part["points"].as_array_mut().unwrap().truncate(1);
    // A figure no rerun would compute: proof the finished point is kept, not redone.
    part["points"][0]["result"]["share"]["methods"]["wifi"]["rmse_m"] = 123.25.into();
    let path = sweep.join("shard-3-of-3.json");
    std::fs::write(&path, serde_json::to_vec_pretty(&part).unwrap()).unwrap();
    let out = succeed(
        wivi()
            .current_dir(repo())
            .args(sweep_args(&dir, &["--quiet", "--shard", "3/3"])),
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("shard 3/3: 2 of the sweep's 8 points (1 kept from an earlier run)"),
        "{stdout}"
    );
    let got = json(&path);
    assert_eq!(got["finished"], true);
    assert_eq!(
        got["points"][0]["result"]["share"]["methods"]["wifi"]["rmse_m"],
        123.25
    );
    // With the kept figure put back, the file is the uninterrupted shard's, byte for byte.
    let kept = &json(&r.sharded.join("sweep").join("shard-3-of-3.json"))["points"][0]["result"]
        ["share"]["methods"]["wifi"]["rmse_m"];
    let text = String::from_utf8(read(&path)).unwrap().replacen(
        "\"rmse_m\": 123.25",
        &format!("\"rmse_m\": {kept}"),
        1,
    );
    assert!(
        text.as_bytes() == whole.as_slice(),
        "the resumed shard file differs from the uninterrupted one"
    );
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &to.join(e.file_name()));
        } else {
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
}

/// `wivi sweep merge DIR ARGS`, which must fail with one sentence.
fn merge_refused(dir: &Path, args: &[&str]) -> String {
    let out = wivi()
        .args(["sweep", "merge", &dir.to_string_lossy()])
        .args(args)
        .output()
        .unwrap();
    one_line_error(&out)
}

#[test]
fn a_merge_with_shards_missing_lists_them_and_writes_nothing_unless_partial() {
    let dir = copy_of_shards("sweep-shards-missing");
    std::fs::remove_file(dir.join("sweep.json")).unwrap();
    std::fs::remove_file(dir.join("shard-2-of-3.json")).unwrap();
    let mut three: Value = json(&dir.join("shard-3-of-3.json"));
    three["finished"] = false.into();
    three["points"].as_array_mut().unwrap().truncate(1);
    std::fs::write(dir.join("shard-3-of-3.json"), three.to_string()).unwrap();
    let line = merge_refused(&dir, &[]);
    assert!(
        line.contains("shard(s) 2, 3 of 3 missing (3 started but unfinished)")
            && line.contains("--partial"),
        "{line}"
    );
    assert!(
        !dir.join("sweep.json").exists(),
        "no partial sweep.json without --partial"
    );
    let out = succeed(wivi().args(["sweep", "merge", &dir.to_string_lossy(), "--partial"]));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("PARTIAL: 4 of 8 points, shard(s) 2, 3 of 3 missing"),
        "{stdout}"
    );
    let s = json(&dir.join("sweep.json"));
    assert_eq!(s["partial"]["missing_shards"], serde_json::json!([2, 3]));
    assert_eq!(s["partial"]["missing_points"], 4);
    // Shard 1's points (jobs 0, 3, 6) and shard 3's first (job 2): shares 0 and 1 at seed 0
    // and 1, removal level 2 at seed 0.
    let shares: Vec<(f64, u64)> = s["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            (
                p["fraction"].as_f64().unwrap(),
                p["seed_index"].as_u64().unwrap(),
            )
        })
        .collect();
    assert_eq!(shares, [(0.0, 0), (1.0, 0), (1.0, 1)]);
    assert_eq!(s["kinds"][0]["points"].as_array().unwrap().len(), 1);
    assert!(dir.join("sweep.png").exists() && dir.join("sweep-kinds.png").exists());
}

#[test]
fn shards_of_two_sweeps_or_another_wivi_are_refused() {
    // Another --seeds in shard 2's file.
    let dir = copy_of_shards("sweep-shards-two-sweeps");
    let mut two = json(&dir.join("shard-2-of-3.json"));
    two["sweep"]["seeds"] = 3.into();
    std::fs::write(dir.join("shard-2-of-3.json"), two.to_string()).unwrap();
    let line = merge_refused(&dir, &["--partial"]);
    assert!(
        line.contains("holds shards of two different sweeps: shard-2-of-3.json differs from shard-1-of-3.json (--seeds 3, not 2)"),
        "{line}"
    );
    // A shard of a sweep in 2 shards beside the 3.
    let dir = copy_of_shards("sweep-shards-two-counts");
    let mut one = json(&dir.join("shard-1-of-3.json"));
    one["shards"] = 2.into();
    std::fs::write(dir.join("shard-1-of-2.json"), one.to_string()).unwrap();
    let line = merge_refused(&dir, &[]);
    assert!(
        line.contains("two different sweeps") && line.contains("(3 shards, not 2)"),
        "{line}"
    );
    // Shards of another wivi version.
    let dir = copy_of_shards("sweep-shards-version");
    for i in 1..=3 {
        let p = dir.join(format!("shard-{i}-of-3.json"));
        let mut f = json(&p);
        f["sweep"]["wivi"] = "0.0.1".into();
        std::fs::write(&p, f.to_string()).unwrap();
    }
    let line = merge_refused(&dir, &[]);
    assert!(
        line.contains("was made by wivi 0.0.1, this is wivi"),
        "{line}"
    );
    // A shard started with other flags where these shards are: refused before it records.
    let line = one_line_error(
        &wivi()
            .current_dir(repo())
            .args(sweep_args_seeds(
                &runs().sharded,
                "3",
                &["--quiet", "--shard", "1/3"],
            ))
            .output()
            .unwrap(),
    );
    assert!(
        line.contains("shard-1-of-3.json is a shard of another sweep (--seeds 2, not 3)"),
        "{line}"
    );
    let line = one_line_error(
        &wivi()
            .current_dir(repo())
            .args(sweep_args(&runs().sharded, &["--quiet", "--shard", "1/4"]))
            .output()
            .unwrap(),
    );
    assert!(
        line.contains("a shard of a sweep in 3 shards, not 4"),
        "{line}"
    );
    let line = merge_refused(&fresh("sweep-shards-none"), &[]);
    assert!(line.contains("holds no shard of a sweep"), "{line}");
}

#[test]
fn bad_shards_are_refused_in_one_sentence_before_anything_is_recorded() {
    let dir = fresh("sweep-shards-bad");
    for (shard, expected) in [
        (
            "0/4",
            "--shard: there is no shard 0 of 4; shards are numbered 1 to 4",
        ),
        (
            "5/4",
            "--shard: there is no shard 5 of 4; shards are numbered 1 to 4",
        ),
        (
            "x",
            "--shard: \"x\" is not I/N, the I-th of N shards (e.g. 1/4)",
        ),
    ] {
        let out = wivi()
            .current_dir(repo())
            .args(sweep_args(&dir, &["--quiet", "--shard", shard]))
            .output()
            .unwrap();
        let line = one_line_error(&out);
        assert!(line.contains(expected), "{shard}: {line}");
        assert!(!dir.exists(), "--shard {shard} made {}", dir.display());
    }
}

#[test]
fn help_documents_shards_and_merge() {
    let out = succeed(wivi().args(["sweep", "--help"]));
    let help = String::from_utf8_lossy(&out.stdout);
    for s in [
        "--shard <I/N>",
        "[default: the whole sweep]",
        "--train-only",
        "merge",
    ] {
        assert!(help.contains(s), "no \"{s}\" in:\n{help}");
    }
    let out = succeed(wivi().args(["sweep", "merge", "--help"]));
    let help = String::from_utf8_lossy(&out.stdout);
    assert!(
        help.contains("--partial") && help.contains("byte for byte"),
        "{help}"
    );
}
