//! `wivi sweep` over one change kind at a time on `scenarios/quick.toml`, as a user runs it:
//! two APs removed and the lights of night and day, two seeds each, with the run's model
//! really trained; the points, their seeds and the statistics checked in `sweep.json`; bad
//! levels refused in one sentence before anything is recorded; `--help` as the manual.

mod cli;

use cli::{one_line_error, repo, succeed, wivi};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// A fresh directory under the target directory (kept after the test, to look at).
fn fresh(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// The sweep `--remove 0,2 --light day,night --seeds 2` on the quick scenario, run once for
/// the tests of this file: its run directory and stdout.
fn kind_sweep() -> &'static (PathBuf, String) {
    static RUN: OnceLock<(PathBuf, String)> = OnceLock::new();
    RUN.get_or_init(|| {
        let dir = fresh("sweep-kinds");
        let out = succeed(wivi().current_dir(repo()).args([
            "--threads",
            "2",
            "sweep",
            "--quick",
            "--quiet",
            "--out",
            &dir.to_string_lossy(),
            "--remove",
            "0,2",
            "--light",
            "day,night",
            "--seeds",
            "2",
        ]));
        (dir, String::from_utf8_lossy(&out.stdout).into_owned())
    })
}

fn sweep_json(dir: &Path) -> Value {
    let text = std::fs::read_to_string(dir.join("sweep").join("sweep.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// The kind entry named `kind` of `sweep.json`.
fn kind<'a>(s: &'a Value, kind: &str) -> &'a Value {
    s["kinds"]
        .as_array()
        .unwrap()
        .iter()
        .find(|k| k["kind"] == kind)
        .unwrap_or_else(|| panic!("no kind \"{kind}\" in {s}"))
}

fn rmse(p: &Value, method: &str) -> f64 {
    p["methods"][method]["rmse_m"].as_f64().unwrap()
}

/// Mean and population standard deviation.
fn mean_std(v: &[f64]) -> (f64, f64) {
    let m = v.iter().sum::<f64>() / v.len() as f64;
    let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len() as f64;
    (m, var.sqrt())
}

#[test]
fn every_level_and_seed_is_a_point_and_the_summary_is_their_mean_and_std() {
    let (dir, stdout) = kind_sweep();
    let s = sweep_json(dir);
    assert!(
        s["fractions"].as_array().unwrap().is_empty(),
        "no share sweep was asked for"
    );
    assert!(s["points"].as_array().unwrap().is_empty());
    assert_eq!(s["kinds"].as_array().unwrap().len(), 2);
    for (name, levels) in [
        ("remove", vec![Value::from(0), 2.into()]),
        ("light", vec!["day".into(), "night".into()]),
    ] {
        let k = kind(&s, name);
        assert_eq!(k["levels"].as_array().unwrap(), &levels);
        let points = k["points"].as_array().unwrap();
        assert_eq!(points.len(), 4, "{name}: 2 levels × 2 seeds");
        for level in &levels {
            let of: Vec<&Value> = points.iter().filter(|p| p["level"] == *level).collect();
            let seeds: Vec<u64> = of
                .iter()
                .map(|p| p["seed_index"].as_u64().unwrap())
                .collect();
            assert_eq!(seeds, [0, 1]);
            assert!(of.iter().all(|p| p["n_test"].as_u64().unwrap() >= 5));
            for (method, stats) in k["summary"].as_object().unwrap() {
                let st = stats
                    .as_array()
                    .unwrap()
                    .iter()
                    .find(|st| st["level"] == *level)
                    .unwrap();
                let r: Vec<f64> = of.iter().map(|p| rmse(p, method)).collect();
                let u: Vec<f64> = of
                    .iter()
                    .map(|p| p["methods"][method]["under_2m"].as_f64().unwrap())
                    .collect();
                let close = |a: f64, b: &Value| (a - b.as_f64().unwrap()).abs() < 1e-9;
                let ((rm, rs), (um, us)) = (mean_std(&r), mean_std(&u));
                assert!(
                    close(rm, &st["rmse_mean_m"]) && close(rs, &st["rmse_std_m"]),
                    "{method}: {st}"
                );
                assert!(
                    close(um, &st["under_2m_mean"]) && close(us, &st["under_2m_std"]),
                    "{method}: {st}"
                );
                assert!(
                    close(r[0].min(r[1]), &st["rmse_min_m"])
                        && close(r[0].max(r[1]), &st["rmse_max_m"])
                );
                assert_eq!(st["runs"], 2);
            }
        }
        // Seeds are different test runs: the fading differs, so WiFi's errors do. (The
        // posterior mean: the argmax over the quick floor's few cells can give two runs the
        // same RMSE to the last digit.)
        assert_ne!(
            rmse(&points[0], "wifi_mean"),
            rmse(&points[1], "wifi_mean"),
            "{name}: seeds 0 and 1"
        );
    }
    for heading in [
        "--remove: physical APs removed",
        "--light: light condition",
        "≤ 2 m (%)",
    ] {
        assert!(stdout.contains(heading), "no \"{heading}\" in:\n{stdout}");
    }
    let sweep = dir.join("sweep");
    let img = image::open(sweep.join("sweep-kinds.png")).unwrap();
    assert!(img.width() >= 900 && img.height() >= 600);
    assert!(
        !sweep.join("sweep.png").exists(),
        "no share sweep, no share figure"
    );
}

#[test]
fn removing_aps_changes_wifi_and_leaves_the_photos_while_the_light_changes_them() {
    let (dir, _) = kind_sweep();
    let s = sweep_json(dir);
    let remove = kind(&s, "remove")["points"].as_array().unwrap();
    let at = |level: i64, seed: u64| {
        remove
            .iter()
            .find(|p| p["level"] == level && p["seed_index"] == seed)
            .unwrap()
    };
    let names = |p: &Value| -> Vec<String> {
        p["changes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c["remove"].as_str().unwrap().to_string())
            .collect()
    };
    for seed in [0, 1] {
        assert!(names(at(0, seed)).is_empty());
        let two = names(at(2, seed));
        assert_eq!(two.len(), 2, "{two:?}");
        assert_ne!(two[0], two[1]);
        // The same test run but for the two APs: WiFi's likelihoods change (its estimates, or
        // where they are fused with the photos', the first layer's: on a short route the
        // WiFi network's best cell may stay the same at every request), k-NN and the photos'
        // methods still give finite errors, and the photos are the same.
        let changed = |m: &str| rmse(at(0, seed), m) != rmse(at(2, seed), m);
        assert!(changed("wifi") || changed("first_layer"), "seed {seed}");
        for m in ["knn", "knn_scans", "visual", "double_layer"] {
            let e = rmse(at(2, seed), m);
            assert!(e.is_finite() && e > 0.0, "{m}: {e}");
        }
        assert_eq!(rmse(at(0, seed), "visual"), rmse(at(2, seed), "visual"));
        assert_eq!(at(2, seed)["light"], "night", "the base day's light stays");
    }
    assert_ne!(
        names(at(2, 0)),
        names(at(2, 1)),
        "each seed draws its own APs"
    );
    // WiFi's own estimates change for at least one seed.
    assert!(
        [0, 1]
            .iter()
            .any(|&seed| rmse(at(0, seed), "wifi") != rmse(at(2, seed), "wifi")),
        "removing two APs changed no WiFi estimate"
    );
    let light = kind(&s, "light")["points"].as_array().unwrap();
    for p in light {
        assert_eq!(p["light"], p["level"]);
        assert!(p["changes"].as_array().unwrap().is_empty());
        assert_eq!(p["people"], 10, "the base day's people stay");
    }
    let visual = |l: &str, seed: u64| {
        rmse(
            light
                .iter()
                .find(|p| p["level"] == l && p["seed_index"] == seed)
                .unwrap(),
            "visual",
        )
    };
    assert!(
        visual("day", 0) != visual("night", 0) || visual("day", 1) != visual("night", 1),
        "day and night photos should give f_v other errors"
    );
}

/// `wivi sweep --quick ARGS` in a fresh directory, which must fail with one sentence.
fn refused(args: &[&str]) -> String {
    let dir = fresh("sweep-kinds-refused");
    let out = wivi()
        .current_dir(repo())
        .args([
            "sweep",
            "--quick",
            "--quiet",
            "--out",
            &dir.to_string_lossy(),
        ])
        .args(args)
        .output()
        .unwrap();
    let line = one_line_error(&out);
    assert!(
        !dir.join("survey").exists(),
        "{args:?} recorded before refusing"
    );
    line
}

#[test]
fn bad_levels_are_refused_in_one_sentence() {
    for (args, expected) in [
        (
            &["--remove", "0,-1"][..],
            "--remove: \"-1\" is not a count (a whole number ≥ 0)",
        ),
        (&["--move", "1.5"], "--move: \"1.5\" is not a count"),
        (
            &["--replace", "0,21"],
            "--replace: 21 APs asked for, the scene has 20 physical APs",
        ),
        (
            &["--light", "day,dusk"],
            "--light: \"dusk\" is not a light condition (day, night or off)",
        ),
        (
            &["--power", "3,nan"],
            "--power: \"nan\" is not a power step in dB (a number ≥ 0)",
        ),
        (
            &["--power", "-3"],
            "--power: \"-3\" is not a power step in dB",
        ),
        (&["--people"], "--people: no level given"),
        (&["--remove", "1,1"], "--remove: level 1 is given twice"),
        (
            &["--power-aps", "3", "--remove", "1"],
            "--power-aps: only a --power sweep",
        ),
        (
            &["--power", "3", "--power-aps", "40"],
            "--power-aps: 40 APs asked for",
        ),
        (
            &["--power", "3", "--power-aps", "x"],
            "--power-aps: \"x\" is not a count",
        ),
        (
            &["--light", "day", "--seeds", "0"],
            "--seeds: a sweep needs at least one seed",
        ),
    ] {
        let line = refused(args);
        assert!(line.contains(expected), "{args:?}: {line}");
    }
}

/// The entry of `flag` in a clap help text: its line and the indented lines after it, up to
/// the next flag's.
fn help_entry(help: &str, flag: &str) -> Option<String> {
    let lines: Vec<&str> = help.lines().collect();
    let is_flag_line = |l: &str| {
        let t = l.trim_start();
        l.len() - t.len() <= 6 && t.starts_with('-')
    };
    let names = |l: &str| -> bool { l.trim_start().split([' ', '=', ',']).any(|w| w == flag) };
    let start = lines.iter().position(|l| is_flag_line(l) && names(l))?;
    let end = lines[start + 1..]
        .iter()
        .position(|l| is_flag_line(l) || !l.starts_with(' '))
        .map_or(lines.len(), |e| start + 1 + e);
    Some(lines[start..end].join("\n"))
}

#[test]
fn help_documents_every_flag_with_its_default() {
    let out = succeed(wivi().args(["sweep", "--help"]));
    let help = String::from_utf8_lossy(&out.stdout);
    for flag in [
        "--ap-change",
        "--remove",
        "--move",
        "--replace",
        "--power",
        "--power-aps",
        "--light",
        "--people",
        "--seeds",
        "--max-move-m",
        "--out",
        "--scenario",
    ] {
        let entry = help_entry(&help, flag).unwrap_or_else(|| panic!("no {flag} in:\n{help}"));
        assert!(
            entry.contains("[default:"),
            "{flag} shows no default:\n{entry}"
        );
    }
    let power = help_entry(&help, "--power").unwrap();
    assert!(power.contains("3 dB"), "the power steps' source:\n{power}");
}
