//! `wivi scenario check` as a user runs it, and `wivi run` refusing a scenario that cannot be
//! recorded before any stage.

mod cli;

use cli::{one_line_error, quick_text_with_absolute_scene, repo, succeed, wivi};
use std::path::{Path, PathBuf};

/// `scenarios/quick.toml` copied into `dir` with its scene path made absolute and the
/// corridor's bench turned across Corridor A (it blocks the way to the hall on day90).
fn blocked_copy(dir: &Path) -> PathBuf {
    let edited = quick_text_with_absolute_scene().replace(
        "id = \"corridor-A-bench\"\nat = [8.6, 10.7]",
        "id = \"corridor-A-bench\"\nat = [15, 9.5]\nyaw_deg = 90",
    );
    assert_eq!(
        edited.matches("yaw_deg = 90").count(),
        2,
        "the edit no longer matches"
    );
    let path = dir.join("blocked.toml");
    std::fs::write(&path, edited).unwrap();
    path
}

#[test]
fn checking_quick_prints_each_run_and_the_output_size() {
    let file = repo().join("scenarios/quick.toml");
    let out = succeed(wivi().args(["scenario", "check"]).arg(&file));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("scenario \"quick\" on scene \"teaching-building\""),
        "{text}"
    );
    assert!(
        text.contains("survey, day \"day0\": 13 points × 200 scans, 100 photos"),
        "{text}"
    );
    assert!(text.contains("test, day \"day90\": "), "{text}");
    assert!(text.contains("output: about 13."), "{text}");
    assert!(text.contains("(limit 8.0 GiB)"), "{text}");
}

#[test]
fn a_blocking_change_is_named_by_check_and_stops_run_before_any_stage() {
    let dir = tempfile::tempdir().unwrap();
    let file = blocked_copy(dir.path());
    let want = format!(
        "wivi: {}: days[1].changes.furniture[1] (\"corridor-A-bench\"): blocks test.route[0] (Entrance Hall) on day \"day90\": ",
        file.display()
    );
    let out = wivi()
        .args(["scenario", "check"])
        .arg(&file)
        .output()
        .unwrap();
    let line = one_line_error(&out);
    assert!(line.starts_with(&want), "{line}");
    assert!(out.stdout.is_empty());

    let run_dir = dir.path().join("run");
    let out = wivi()
        .args(["run", "--quiet", "--scenario"])
        .arg(&file)
        .arg("--out")
        .arg(&run_dir)
        .output()
        .unwrap();
    let line = one_line_error(&out);
    assert!(line.starts_with(&want), "{line}");
    assert!(!run_dir.join("survey").exists(), "the survey stage ran");

    // Recording the day alone names the file and the move too (it used to name neither).
    let day_dir = dir.path().join("day90");
    let out = wivi()
        .args(["collect", "--quiet", "--scenario"])
        .arg(&file)
        .args(["--day", "day90", "--out"])
        .arg(&day_dir)
        .output()
        .unwrap();
    let line = one_line_error(&out);
    let cause = &want["wivi: ".len()..];
    assert!(line.contains(cause), "{line}");
    assert!(!day_dir.join("records.json").exists());
}

#[test]
fn a_survey_too_big_to_record_is_refused_naming_the_setting() {
    let dir = tempfile::tempdir().unwrap();
    let huge = quick_text_with_absolute_scene()
        .replace("scans_per_point = 200", "scans_per_point = 1000000000");
    let file = dir.path().join("huge.toml");
    std::fs::write(&file, huge).unwrap();
    let out = wivi()
        .args(["scenario", "check"])
        .arg(&file)
        .output()
        .unwrap();
    let line = one_line_error(&out);
    assert!(
        line.starts_with(&format!(
            "wivi: {}: survey.scans_per_point: 1000000000 scans and 100 photos at each of 13 points would need about",
            file.display()
        )),
        "{line}"
    );
    assert!(line.ends_with("more than the limit of 8.0 GiB"), "{line}");
}
