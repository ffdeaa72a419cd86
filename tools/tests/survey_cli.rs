//! `wivi survey` and `wivi collect` as a user runs them: a survey killed half-way and started
//! again ends with the same bytes as one never interrupted; bad scenarios get one line.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Stdio;
use std::time::{Duration, Instant};

mod cli;
#[path = "../../sim/tests/common/mod.rs"]
mod survey_common;

use cli::{one_line_error, succeed, wivi};
use survey_common::small_scenario;

/// Every file under `dir`, relative path → bytes.
fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).unwrap().display().to_string();
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    out
}

fn finished_records(dir: &Path) -> usize {
    std::fs::read_dir(dir.join(".partial"))
        .map(|r| {
            r.flatten()
                .filter(|e| {
                    let n = e.file_name().to_string_lossy().to_string();
                    n.ends_with(".json") && n != "manifest.json" && !n.starts_with('.')
                })
                .count()
        })
        .unwrap_or(0)
}

#[test]
fn a_killed_survey_resumes_to_the_same_bytes_as_an_uninterrupted_one() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = small_scenario(tmp.path());
    let whole = tmp.path().join("whole");
    let cut = tmp.path().join("cut");

    succeed(
        wivi()
            .args(["survey", "--quiet", "--scenario"])
            .arg(&scenario)
            .arg("--out")
            .arg(&whole),
    );
    let reference = files(&whole);
    let records = reference.keys().filter(|k| k.starts_with("rssi/")).count();
    assert_eq!(records, 7);

    // Start again elsewhere, kill it once some records are written but not all.
    let mut child = wivi()
        .args(["survey", "--quiet", "--scenario"])
        .arg(&scenario)
        .arg("--out")
        .arg(&cut)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while finished_records(&cut) < 2 {
        assert!(
            child.try_wait().unwrap().is_none(),
            "finished before it could be killed"
        );
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "no record written"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let left = finished_records(&cut);
    assert!(left < records, "killed too late ({left} records)");
    assert!(!cut.join("manifest.json").exists());
    // An interrupted dataset is refused by readers.
    let check = wivi()
        .args(["dataset", "check"])
        .arg(&cut)
        .output()
        .unwrap();
    assert!(!check.status.success());

    let out = succeed(
        wivi()
            .args(["survey", "--quiet", "--scenario"])
            .arg(&scenario)
            .arg("--out")
            .arg(&cut),
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("resumed from an earlier run"), "{stdout}");
    let resumed = files(&cut);
    assert_eq!(
        reference.keys().collect::<Vec<_>>(),
        resumed.keys().collect::<Vec<_>>()
    );
    for (name, bytes) in &reference {
        assert!(resumed[name] == *bytes, "{name} differs after the resume");
    }

    // A finished dataset is not written over.
    let again = wivi()
        .args(["survey", "--quiet", "--scenario"])
        .arg(&scenario)
        .arg("--out")
        .arg(&cut)
        .output()
        .unwrap();
    assert_eq!(again.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&again.stderr);
    assert!(
        stderr.contains("already holds a finished dataset"),
        "{stderr}"
    );
}

#[test]
fn collect_writes_queries_on_the_survey_cells_and_check_summarizes_it() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = small_scenario(tmp.path());
    let q = tmp.path().join("day90");
    succeed(
        wivi()
            .args(["collect", "--quiet", "--day", "day90", "--scenario"])
            .arg(&scenario)
            .arg("--out")
            .arg(&q),
    );
    let check = wivi().args(["dataset", "check"]).arg(&q).output().unwrap();
    let text = String::from_utf8_lossy(&check.stdout);
    assert!(check.status.success(), "{text}");
    assert!(text.contains("Query dataset"), "{text}");
    assert!(text.contains("7 cells"), "{text}");
    assert!(text.contains("day \"day90\""), "{text}");
    // Day 90 lost AP-07's three BSSIDs; its requests start at 17:30.
    assert!(
        text.contains("queries, K = 55, day 90 of the epoch, 17:30"),
        "{text}"
    );
    assert!(text.contains(" kB on disk"), "{text}");
}

#[test]
fn bad_scenarios_and_days_get_one_line_naming_the_file() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = small_scenario(tmp.path());
    let out = wivi()
        .args(["collect", "--quiet", "--day", "day7", "--scenario"])
        .arg(&scenario)
        .arg("--out")
        .arg(tmp.path().join("x"))
        .output()
        .unwrap();
    let line = one_line_error(&out);
    assert!(
        line.contains("small.toml: days: has no day \"day7\" (days: day0, day90)"),
        "{line}"
    );
    let bad = tmp.path().join("bad.toml");
    std::fs::write(&bad, "name = \"x\"\nscene = \"none.toml\"\n").unwrap();
    let out = wivi()
        .args(["survey", "--quiet", "--scenario"])
        .arg(&bad)
        .arg("--out")
        .arg(tmp.path().join("y"))
        .output()
        .unwrap();
    let line = one_line_error(&out);
    assert!(
        line.contains("bad.toml: line 1: missing field `days`"),
        "{line}"
    );
}

#[test]
fn run_refuses_scenario_and_day_names_that_would_leave_the_run_directory() {
    let tmp = tempfile::tempdir().unwrap();
    let small = small_scenario(tmp.path());
    let text = std::fs::read_to_string(&small).unwrap();
    // `work/` is the current directory; `runs/NAME-SEED` and `OUT/test/DAY` climb from there.
    let work = tmp.path().join("work");
    std::fs::create_dir(&work).unwrap();
    for (from, to, field) in [
        ("name = \"quick\"", "name = \"../../escape\"", "name"),
        ("name = \"quick\"", "name = \"/tmp/wivi-escape\"", "name"),
        (
            "name = \"day90\"",
            "name = \"../../../dayescape\"",
            "days[1].name",
        ),
    ] {
        assert!(text.contains(from), "{from}");
        let bad = tmp.path().join("bad.toml");
        std::fs::write(&bad, text.replacen(from, to, 1)).unwrap();
        for out in [None, Some(work.join("out"))] {
            let mut cmd = wivi();
            cmd.current_dir(&work)
                .args(["run", "--quiet", "--scenario"])
                .arg(&bad);
            if let Some(out) = &out {
                cmd.arg("--out").arg(out);
            }
            let line = one_line_error(&cmd.output().unwrap());
            let name = to.trim_start_matches("name = ");
            assert!(
                line.contains(&format!("bad.toml: {field}: {name} is not a plain name")),
                "{line}"
            );
            // Nothing written: not in the work directory (`runs/`, `OUT`), not beside it
            // (where `../../escape` and `../../../dayescape` lead), not in /tmp.
            let entries = |d: &Path| -> Vec<String> {
                std::fs::read_dir(d)
                    .unwrap()
                    .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
                    .collect()
            };
            assert!(entries(&work).is_empty(), "{:?}", entries(&work));
            let mut beside = entries(tmp.path());
            beside.sort();
            assert_eq!(beside, ["bad.toml", "small.toml", "work"]);
            assert!(!Path::new("/tmp/wivi-escape-20240917").exists());
        }
    }
}
