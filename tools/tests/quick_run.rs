//! The whole chain on `scenarios/quick.toml` as a user runs it: `wivi run --quick` (the survey
//! and the test day rendered on lavapipe, the three networks really trained for a few epochs,
//! every method evaluated, the report), on two threads and on one; a rerun that keeps every
//! stage; and a sweep on the run's model. The two-thread run is the one the other test
//! binaries share (`cli::quick_run`); the rerun and the sweep work on a copy of it.

mod cli;

use cli::{quick_run, repo, succeed, wivi};
use std::path::{Path, PathBuf};
use std::process::Output;
use wivi_test_support::copy_dir;

/// Files every report holds besides the figures: the metrics, the estimates, the text, the
/// page.
const REPORT_FILES: [&str; 4] = ["metrics.json", "estimates.json", "report.md", "report.html"];

/// A fresh run directory under the target directory (kept after the test, to look at).
fn fresh(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// `wivi ARGS` in the repository root (where the scenario paths resolve), with
/// `WIVI_THREADS`, `RAYON_NUM_THREADS`, `CANDLE_NUM_THREADS` and `LP_NUM_THREADS` removed so that only
/// `--threads` decides; it must succeed. Its output, standard error as text.
fn wivi_ok(args: &[&str]) -> (String, String) {
    let out: Output = succeed(
        wivi()
            .args(args)
            .current_dir(repo())
            .env_remove("WIVI_THREADS")
            .env_remove("RAYON_NUM_THREADS")
            .env_remove("CANDLE_NUM_THREADS")
            .env_remove("LP_NUM_THREADS"),
    );
    (
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The bytes of `dir/name`, or a panic naming the missing file.
fn read(dir: &Path, name: &str) -> Vec<u8> {
    std::fs::read(dir.join(name)).unwrap_or_else(|e| panic!("{}: {e}", dir.join(name).display()))
}

/// `dir/name` parsed as JSON.
fn json(dir: &Path, name: &str) -> serde_json::Value {
    serde_json::from_slice(&read(dir, name))
        .unwrap_or_else(|e| panic!("{}: not JSON ({e})", dir.join(name).display()))
}

/// The quick run on two threads, which must have printed each day's table.
fn two_threads() -> &'static Path {
    let run = quick_run();
    assert!(
        run.stdout.contains("double_layer"),
        "no table:\n{}",
        run.stdout
    );
    &run.dir
}

#[test]
fn quick_run_reports_every_method_and_gives_the_same_bytes_on_one_and_two_threads() {
    let two = two_threads();
    let report = two.join("report");
    for f in REPORT_FILES {
        assert!(!read(&report, f).is_empty(), "{f} is empty");
    }
    for (f, _) in wivi::report::FIGURES {
        let img = image::open(report.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(
            img.width() >= 800 && img.height() >= 400,
            "{f} is {}×{}",
            img.width(),
            img.height()
        );
    }
    let m = json(&report, "metrics.json");
    assert_eq!(m["scenario"], "quick");
    assert_eq!(m["seed"], 20240917);
    let n_test = m["n_test"].as_u64().unwrap();
    assert!(n_test >= 8, "{n_test} test points");
    assert_eq!(
        json(&report, "estimates.json")["n_test"].as_u64(),
        Some(n_test)
    );
    assert_eq!(m["paper"]["comparison"]["double_layer"]["rmse_m"], 1.32);
    let methods = m["methods"].as_object().unwrap();
    for named in wivi_localizer::methods::default_methods(wivi_localizer::methods::Available {
        model: true,
        vision: true,
        survey: true,
        photos: true,
    }) {
        let figures = methods
            .get(&named.name)
            .unwrap_or_else(|| panic!("metrics.json lacks {}", named.name))
            .as_object()
            .unwrap();
        assert_eq!(figures.len(), 10, "{}: {figures:?}", named.name);
        for (k, v) in figures {
            let v = v.as_f64().unwrap_or(f64::NAN);
            assert!(v.is_finite() && v >= 0.0, "{}.{k} = {v}", named.name);
        }
    }
    let rmse = |name: &str| methods[name]["rmse_m"].as_f64().unwrap();
    // report.md checks the paper's claims with this run's figures.
    let md = String::from_utf8(read(&report, "report.md")).unwrap();
    let claim = format!(
        "here it does: {:.2} m against {:.2} m",
        rmse("double_layer"),
        rmse("wifi")
    );
    assert!(
        md.contains("## What this run shows") && md.contains(&claim),
        "{md}"
    );
    // The report names the f_w and f_v ensembles and gives each member its row.
    assert!(
        md.contains("p_w the mean of 2 f_w networks") && md.contains("\n| f_w.1 | "),
        "{md}"
    );
    assert!(
        md.contains("p_v the mean of 2 f_v networks") && md.contains("\n| f_v.1 | "),
        "{md}"
    );
    // The report says which weights each network kept, as model.json does: the weights of
    // the last epochs averaged where that validated better, else one epoch's.
    assert!(
        md.contains("or the mean of the last 4 epochs' weights where it validates better"),
        "{md}"
    );
    let model = json(&two.join("model"), "model.json");
    for n in model["networks"].as_array().unwrap() {
        let r = &n["result"];
        let run = r["epochs_run"].as_u64().unwrap();
        let kept = match r["averaged_epochs"].as_u64() {
            Some(a) => format!("the mean of epochs {}–{run}", run + 1 - a),
            None => format!("epoch {}", r["best_epoch"]),
        };
        let net = n["name"].as_str().unwrap();
        let name = match n["member"].as_u64() {
            Some(m) => format!("{net}.{m}"),
            None => net.to_string(),
        };
        assert!(
            md.contains(&format!("\n| {name} | {run} | {kept} | ")),
            "{name}: {md}"
        );
    }
    assert!(
        rmse("double_layer") < rmse("wifi"),
        "double_layer RMSE {} m is not below wifi's {} m",
        rmse("double_layer"),
        rmse("wifi")
    );

    let one = fresh("e2e-quick-1-thread");
    let (stdout, _) = wivi_ok(&[
        "--threads",
        "1",
        "run",
        "--quick",
        "--out",
        &one.to_string_lossy(),
    ]);
    assert!(stdout.contains("double_layer"), "no table:\n{stdout}");
    for f in REPORT_FILES {
        assert!(
            read(&report, f) == read(&one.join("report"), f),
            "{f} differs between one and two threads"
        );
    }
    assert!(
        read(&two.join("model"), "model.json") == read(&one.join("model"), "model.json"),
        "model.json differs between one and two threads"
    );
}

#[test]
fn a_rerun_keeps_every_stage_and_a_sweep_reuses_the_run_changing_only_the_radio() {
    let two = fresh("e2e-quick-rerun");
    copy_dir(two_threads(), &two);
    let d = two.to_string_lossy().into_owned();
    let before = read(&two.join("report"), "metrics.json");
    let (_, stderr) = wivi_ok(&["--threads", "2", "run", "--quick", "--out", &d]);
    for stage in ["survey: kept", "training: kept", "test run day90: kept"] {
        assert!(stderr.contains(stage), "no \"{stage}\" in:\n{stderr}");
    }
    assert!(read(&two.join("report"), "metrics.json") == before);

    let (_, stderr) = wivi_ok(&[
        "sweep",
        "--quick",
        "--out",
        &d,
        "--ap-change",
        "0,1",
        "--seeds",
        "2",
    ]);
    assert!(stderr.contains("training: kept"), "{stderr}");
    let sweep = two.join("sweep");
    let s = json(&sweep, "sweep.json");
    let img = image::open(sweep.join("sweep.png")).unwrap();
    assert!(img.width() >= 800);
    let n_aps = s["n_aps"].as_u64().unwrap() as usize;
    let points = s["points"].as_array().unwrap();
    assert_eq!(points.len(), 4);
    let rmse = |p: &serde_json::Value, m: &str| p["methods"][m]["rmse_m"].as_f64().unwrap();
    let mut wifi = [0.0; 2];
    for p in points {
        let changes = p["changes"].as_array().unwrap().len();
        let full = p["fraction"].as_f64().unwrap() == 1.0;
        assert_eq!(changes, if full { n_aps } else { 0 }, "{p}");
        // Only the radio changes between sweep points: the photos and so f_v are the same.
        assert_eq!(rmse(p, "visual"), rmse(&points[0], "visual"));
        wifi[full as usize] += rmse(p, "wifi") / 2.0;
    }
    assert!(
        wifi[1] > wifi[0],
        "reconfiguring every AP should hurt WiFi: RMSE {} m at 0 %, {} m at 100 %",
        wifi[0],
        wifi[1]
    );
}
