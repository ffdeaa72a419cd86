//! `wivi survey` and `wivi collect` as a user runs them: a survey killed half-way and started
//! again ends with the same bytes as one never interrupted; bad scenarios get one line.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Stdio;
use std::time::{Duration, Instant};

mod cli;

use cli::{one_line_error, succeed, wivi};
use wivi_test_support::{building_toml, small_scenario};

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

/// Starts `wivi survey` of `scenario` into `out` and kills it (SIGKILL) once at least two
/// records are written, before the dataset is finished; the records written.
fn interrupted_survey(scenario: &Path, out: &Path) -> usize {
    interrupted(&["survey"], scenario, out, usize::MAX)
}

/// [`interrupted_survey`] for the command `args` (`["collect", "--day", "day90"]`), which must
/// leave fewer than `fewer_than` records. On a loaded machine the poll below can wake too late
/// (the command finished, or wrote every record before the kill landed); then `out` is
/// removed and the command started again, up to five times.
fn interrupted(args: &[&str], scenario: &Path, out: &Path, fewer_than: usize) -> usize {
    for _ in 0..5 {
        match kill_after_two_records(args, scenario, out) {
            Some(n) if n < fewer_than => return n,
            _ => std::fs::remove_dir_all(out).unwrap(),
        }
    }
    panic!("wivi {args:?} was never killed before it finished, in five tries");
}

/// One try of [`interrupted`]: the records written when the kill landed, or `None` when the
/// command finished before it.
fn kill_after_two_records(args: &[&str], scenario: &Path, out: &Path) -> Option<usize> {
    let mut child = wivi()
        .args(args)
        .args(["--quiet", "--scenario"])
        .arg(scenario)
        .arg("--out")
        .arg(out)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while finished_records(out) < 2 {
        if child.try_wait().unwrap().is_some() {
            return None;
        }
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "no record written"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    if out.join("manifest.json").exists() {
        return None;
    }
    Some(finished_records(out))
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
    let left = interrupted(&["survey"], &scenario, &cut, records);
    assert!((2..records).contains(&left), "{left} records");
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

/// `wivi survey --scenario S --out D --quiet`.
fn survey(scenario: &Path, out: &Path) -> std::process::Output {
    wivi()
        .args(["survey", "--quiet", "--scenario"])
        .arg(scenario)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

#[test]
fn a_survey_resumed_with_an_edited_scenario_is_refused_not_mixed() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = small_scenario(tmp.path());
    let cut = tmp.path().join("cut");
    let left = interrupted_survey(&scenario, &cut);
    let text = std::fs::read_to_string(&scenario).unwrap();
    // Fewer scans per point: the records of the killed run have 40, the rest would have 20.
    let edited = tmp.path().join("edited.toml");
    std::fs::write(
        &edited,
        text.replacen("scans_per_point = 40", "scans_per_point = 20", 1),
    )
    .unwrap();
    let line = one_line_error(&survey(&edited, &cut));
    assert!(
        line.contains(&format!(
            "{}: has another survey.scans_per_point than {}",
            cut.join("scenario.toml").display(),
            edited.display()
        )),
        "{line}"
    );
    assert!(line.contains("would mix the two"), "{line}");
    // Nothing was added, and the copy still names what made the records.
    assert_eq!(finished_records(&cut), left);
    assert_eq!(
        std::fs::read_to_string(cut.join("scenario.toml")).unwrap(),
        text
    );
    // The same for a test run: fewer scans per request.
    let q = tmp.path().join("q");
    interrupted(&["collect", "--day", "day90"], &scenario, &q, usize::MAX);
    let fewer = tmp.path().join("fewer.toml");
    std::fs::write(
        &fewer,
        text.replacen("scans_per_request = 10", "scans_per_request = 9", 1),
    )
    .unwrap();
    let out = wivi()
        .args(["collect", "--quiet", "--day", "day90", "--scenario"])
        .arg(&fewer)
        .arg("--out")
        .arg(&q)
        .output()
        .unwrap();
    let line = one_line_error(&out);
    assert!(
        line.contains("has another test.scans_per_request than"),
        "{line}"
    );
    // An edit of the training table is not part of the recording: the survey resumes.
    let train = tmp.path().join("train.toml");
    std::fs::write(&train, text.replacen("epochs = 10", "epochs = 2", 1)).unwrap();
    succeed(
        wivi()
            .args(["survey", "--quiet", "--scenario"])
            .arg(&train)
            .arg("--out")
            .arg(&cut),
    );
    let check = wivi()
        .args(["dataset", "check"])
        .arg(&cut)
        .output()
        .unwrap();
    assert!(check.status.success());
}

#[test]
fn a_resume_redoes_a_record_whose_files_were_lost_before_marking_the_dataset_finished() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = small_scenario(tmp.path());
    let cut = tmp.path().join("cut");
    interrupted_survey(&scenario, &cut);
    // Record 0's RSSI file deleted, record 1's photo strip cut short.
    let rssi = cut.join("rssi/000000.i16");
    let strip = cut.join("images/000001.png");
    let (rssi_bytes, strip_bytes) = (
        std::fs::read(&rssi).unwrap(),
        std::fs::read(&strip).unwrap(),
    );
    std::fs::remove_file(&rssi).unwrap();
    std::fs::write(&strip, &strip_bytes[..strip_bytes.len() / 2]).unwrap();
    let out = survey(&scenario, &cut);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // Both written anew, to the same bytes; the finished dataset passes its own check.
    assert!(std::fs::read(&rssi).unwrap() == rssi_bytes);
    assert!(std::fs::read(&strip).unwrap() == strip_bytes);
    let check = wivi()
        .args(["dataset", "check"])
        .arg(&cut)
        .output()
        .unwrap();
    assert!(
        check.status.success(),
        "{}",
        String::from_utf8_lossy(&check.stderr)
    );
}

/// `small_scenario` on a copy of the scene in `dir` (`scene.toml` there), whose text is given
/// back for edits.
fn scenario_on_own_scene(dir: &Path) -> (std::path::PathBuf, std::path::PathBuf, String) {
    let small = small_scenario(dir);
    let scene_text = std::fs::read_to_string(building_toml()).unwrap();
    let scene = dir.join("my-scene.toml");
    std::fs::write(&scene, &scene_text).unwrap();
    let text = std::fs::read_to_string(&small).unwrap();
    let line = text.lines().find(|l| l.starts_with("scene = ")).unwrap();
    let own = text.replacen(
        line,
        &format!("scene = {:?}", scene.display().to_string()),
        1,
    );
    let path = dir.join("own.toml");
    std::fs::write(&path, own).unwrap();
    (path, scene, scene_text)
}

#[test]
fn run_refuses_to_keep_a_survey_recorded_on_a_scene_edited_since() {
    let tmp = tempfile::tempdir().unwrap();
    let (scenario, scene, scene_text) = scenario_on_own_scene(tmp.path());
    let run = tmp.path().join("run");
    // The run's survey stage, finished (what `wivi run` records there, made by `survey`).
    succeed(
        wivi()
            .args(["survey", "--quiet", "--scenario"])
            .arg(&scenario)
            .arg("--out")
            .arg(run.join("survey")),
    );
    let run_cmd = || {
        wivi()
            .args(["run", "--quiet", "--scenario"])
            .arg(&scenario)
            .arg("--out")
            .arg(&run)
            .output()
            .unwrap()
    };
    // An AP at −30 dBm instead of 17 dBm: the survey is not this scene's any more.
    let from = "tx_2g4_dbm = 17";
    assert!(scene_text.contains(from));
    std::fs::write(&scene, scene_text.replacen(from, "tx_2g4_dbm = -30", 1)).unwrap();
    let line = one_line_error(&run_cmd());
    let copy = run.join("survey/scene.toml");
    assert!(
        line.contains(&format!(
            "{}: is another scene than {}",
            copy.display(),
            scene.display()
        )),
        "{line}"
    );
    assert!(!run.join("model").exists());
    // A survey of an older wivi, without the scene copy: whether the scene changed is unknown.
    std::fs::remove_file(&copy).unwrap();
    let line = one_line_error(&run_cmd());
    assert!(
        line.contains(&format!("{}: is missing (a wivi older", copy.display())),
        "{line}"
    );
    // The survey removed as told, a model left beside it: trained on the survey that is gone.
    std::fs::remove_dir_all(run.join("survey")).unwrap();
    std::fs::create_dir_all(run.join("model/.partial")).unwrap();
    std::fs::write(run.join("model/.partial/plan.json"), b"{}").unwrap();
    let line = one_line_error(&run_cmd());
    assert!(
        line.contains("model holds a model trained on a survey that"),
        "{line}"
    );
    assert!(!run.join("survey").exists());
}
