//! `wivi train` as a user runs it: it trains and writes a model, gives the same bytes with 1
//! and 2 threads (`RAYON_NUM_THREADS`, which `wivi` takes for its convolution kernels and
//! input making; candle's own pools run on one thread), and refuses bad input in one
//! sentence.

use std::fs;
use std::path::Path;
use std::process::Command;
use wivi_test_support::synthetic::{self, Synth};

fn wivi(threads: &str, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_wivi"))
        .env("RAYON_NUM_THREADS", threads)
        .args(args)
        .output()
        .unwrap()
}

fn train(data: &Path, out: &Path, threads: &str) -> String {
    let o = wivi(
        threads,
        &[
            "train",
            "--threads",
            threads,
            "--data",
            data.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--epochs",
            "2",
            "--pairs-per-point",
            "24",
            "--standardize",
            "survey",
        ],
    );
    let stdout = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(
        o.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    stdout
}

#[test]
fn wivi_train_writes_the_same_model_with_1_and_2_threads() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("survey");
    synthetic::dataset(&Synth {
        cells: 3,
        k: 32,
        scans: 60,
        photos: 8,
        side: 32,
        ..Default::default()
    })
    .write(&data)
    .unwrap();
    let (one, two) = (tmp.path().join("m1"), tmp.path().join("m2"));
    let out = train(&data, &one, "1");
    train(&data, &two, "2");
    for line in [
        "f_w epoch   1/2",
        "f_wv epoch   2/2",
        "samples/s",
        "model written to",
    ] {
        assert!(out.contains(line), "{line}: {out}");
    }
    for f in [
        "model.json",
        "f_w.safetensors",
        "f_v.safetensors",
        "f_wv.safetensors",
    ] {
        assert_eq!(
            fs::read(one.join(f)).unwrap(),
            fs::read(two.join(f)).unwrap(),
            "{f}"
        );
    }
}

#[test]
fn wivi_train_refuses_bad_input_in_one_sentence() {
    let tmp = tempfile::tempdir().unwrap();
    let nowhere = tmp.path().join("nowhere");
    let o = wivi(
        "1",
        &["train", "--data", nowhere.to_str().unwrap(), "--out", "m"],
    );
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.starts_with("wivi: cannot train on"), "{err}");
    assert!(err.contains("is not a dataset directory"), "{err}");

    let data = tmp.path().join("wifi");
    synthetic::dataset(&Synth::default()).write(&data).unwrap();
    let o = wivi(
        "1",
        &["train", "--data", data.to_str().unwrap(), "--out", "m"],
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("this dataset has no photos; train a WiFi-only model (--wifi-only)"),
        "{err}"
    );
    // A query dataset is not trained on (a survey relabelled "query" was).
    let queries = tmp.path().join("queries");
    synthetic::dataset(&Synth {
        kind: wivi_localizer::dataset::DatasetKind::Query,
        ..Synth::default()
    })
    .write(&queries)
    .unwrap();
    let o = wivi(
        "1",
        &[
            "train",
            "--wifi-only",
            "--data",
            queries.to_str().unwrap(),
            "--out",
            tmp.path().join("mq").to_str().unwrap(),
        ],
    );
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains(&format!(
            "{}: kind: is \"query\": a model is trained on a survey dataset (kind \"survey\"), \
             one record per surveyed point",
            queries.join("manifest.json").display()
        )),
        "{err}"
    );
    assert!(!tmp.path().join("mq").join("model.json").exists());
    let o = wivi(
        "1",
        &[
            "train",
            "--data",
            "d",
            "--out",
            "m",
            "--pairs-per-point",
            "0",
        ],
    );
    assert_eq!(o.status.code(), Some(2));
    // Training settings out of range: one sentence naming the flag, before any data is read.
    for (flag, value, says) in [
        (
            "--ap-vanish-max",
            "1.5",
            "--ap-vanish-max must be a share in [0, 1), is 1.5",
        ),
        (
            "--learning-rate",
            "NaN",
            "--learning-rate must be a rate in (0, 1], is NaN",
        ),
        (
            "--learning-rate",
            "-1",
            "--learning-rate must be a rate in (0, 1], is -1",
        ),
        (
            "--weight-decay",
            "NaN",
            "--weight-decay must be a number in [0, 1], is NaN",
        ),
        (
            "--floor-dbm",
            "NaN",
            "--floor-dbm must be a level in -200…0 dBm, is NaN",
        ),
        (
            "--floor-dbm",
            "500",
            "--floor-dbm must be a level in -200…0 dBm, is 500",
        ),
        ("--max-aps", "0", "--max-aps must be at least 1"),
        ("--patience", "0", "--patience must be at least 1"),
        (
            "--batch-size",
            "100000000000",
            "--batch-size must be at most 4096 samples (a batch is held in memory), is 100000000000",
        ),
        (
            "--warmup-epochs",
            "40",
            "--warmup-epochs must be at most the 30 epochs, is 40",
        ),
        (
            "--input-side",
            "100000",
            "--input-side must be 16…1024 pixels (LeNet's smallest; beyond the largest a batch of \
             inputs takes gigabytes), is 100000",
        ),
        (
            "--blur-px",
            "1e9",
            "--blur-px must be at most 8 pixels, is 1000000000",
        ),
        (
            "--shade",
            "-0.5",
            "--shade must be a share in [0, 1), is -0.5",
        ),
        (
            "--visual-members",
            "0",
            "--visual-members must be at least 1",
        ),
        (
            "--visual-members",
            "9",
            "--visual-members must be at most 8 (each is a whole f_v training), is 9",
        ),
        (
            "--exposure-stops",
            "1e10",
            "--exposure-stops must be at most 4 stops, is 10000000000",
        ),
        (
            "--photo-noise",
            "-0.1",
            "--photo-noise must be a number ≥ 0, is -0.1",
        ),
        (
            "--scan-noise-db",
            "inf",
            "--scan-noise-db must be a number ≥ 0, is inf",
        ),
        (
            "--shift-px",
            "20",
            "--shift-px must be at most 8 pixels, is 20",
        ),
    ] {
        // `--flag=value`: a negative value is not taken for a flag.
        let arg = format!("{flag}={value}");
        let o = wivi("1", &["train", "--data", "d", "--out", "m", &arg]);
        assert_eq!(o.status.code(), Some(1), "{flag}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.trim(), format!("wivi: {says}"), "{flag}");
    }
    let o = wivi(
        "1",
        &["train", "--data", "d", "--out", "m", "--recipe", "fast"],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("robust"));
}

#[test]
fn a_scenario_with_a_bad_train_setting_is_refused_naming_file_and_field() {
    let tmp = tempfile::tempdir().unwrap();
    let text = fs::read_to_string(wivi_test_support::quick_toml()).unwrap();
    assert!(text.contains("\n[train]\n"));
    for (line, says) in [
        (
            "recipe = \"fast\"",
            "train.recipe: \"fast\" is not a recipe",
        ),
        (
            "ap_vanish_max = -0.2",
            "train.ap_vanish_max: must be a share in [0, 1), is -0.2",
        ),
        (
            "selection = \"best\"",
            "train.selection: \"best\" is not a selection rule",
        ),
        (
            "photo_noise = nan",
            "train.photo_noise: must be a number ≥ 0, is NaN",
        ),
        (
            "floor_dbm = nan",
            "train.floor_dbm: must be a level in -200…0 dBm, is NaN",
        ),
        (
            "learning_rate = -1.0",
            "train.learning_rate: must be a rate in (0, 1], is -1",
        ),
        (
            "weight_decay = inf",
            "train.weight_decay: must be a number in [0, 1], is inf",
        ),
        ("max_aps = 0", "train.max_aps: must be at least 1"),
        (
            "scan_noise_db = 1e6",
            "train.scan_noise_db: must be at most 30 dB, is 1000000",
        ),
    ] {
        let path = wivi_test_support::repo()
            .join("scenarios")
            .join(format!("bad-train-{}.toml", std::process::id()));
        fs::write(
            &path,
            text.replace("\n[train]\n", &format!("\n[train]\n{line}\n")),
        )
        .unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_wivi"))
            .args(["run", "--scenario", path.to_str().unwrap(), "--out"])
            .arg(tmp.path().join("run"))
            .output()
            .unwrap();
        fs::remove_file(&path).unwrap();
        assert_eq!(o.status.code(), Some(1), "{line}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(
            err.contains(path.to_str().unwrap()) && err.contains(says),
            "{line}: {err}"
        );
        assert!(
            !tmp.path().join("run").exists(),
            "{line}: a run was started"
        );
    }
}
