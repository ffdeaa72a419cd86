//! Model directories: a model saved and loaded predicts the same probabilities; bad
//! directories and incompatible datasets are refused with one sentence; AP columns of a query
//! dataset are aligned to the model's by id.

use std::fs;
use std::path::Path;
use wivi_localizer::dataset::{DatasetKind, DEFAULT_NOT_HEARD};
use wivi_localizer::model::Model;
use wivi_localizer::train::{plan, LrSchedule, TrainSettings};
use wivi_localizer::{Dataset, Likelihoods};
use wivi_test_support::synthetic::{self, Synth};

fn survey() -> Synth {
    Synth {
        cells: 3,
        k: 12,
        scans: 30,
        photos: 8,
        side: 16,
        ..Default::default()
    }
}

fn query() -> Synth {
    Synth {
        scans: 10,
        photos: 4,
        kind: DatasetKind::Query,
        seed: 2,
        ..survey()
    }
}

/// A model with freshly initialized (untrained) networks for `data`.
fn untrained(data: &Dataset, settings: &TrainSettings) -> Model {
    let config = plan(data, Path::new("survey"), settings).unwrap().config;
    Model::untrained(config, 5).unwrap()
}

fn saved(dir: &Path) -> Model {
    let mut m = untrained(&synthetic::dataset(&survey()), &TrainSettings::default());
    m.save(dir).unwrap();
    m
}

fn assert_probabilities(p: &[f32], n: usize) {
    assert_eq!(p.len(), n);
    assert!(p.iter().all(|&x| (0.0..=1.0).contains(&x)));
    assert!((p.iter().sum::<f32>() - 1.0).abs() < 1e-5, "{p:?}");
}

#[test]
fn a_saved_model_loads_and_predicts_the_same_probabilities() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("model");
    let model = saved(&dir);
    for f in [
        "model.json",
        "f_w.safetensors",
        "f_v.safetensors",
        "f_wv.safetensors",
    ] {
        assert!(dir.join(f).exists(), "{f}");
    }
    let loaded = Model::load(&dir).unwrap();
    assert_eq!(loaded.config, model.config);
    let q = synthetic::dataset(&query());
    let a = model.bind(&q.manifest, Path::new("q")).unwrap();
    let b = loaded.bind(&q.manifest, Path::new("q")).unwrap();
    assert!(b.with_photos());
    let (pa, pb) = (
        a.predict_all(&q.records).unwrap(),
        b.predict_all(&q.records).unwrap(),
    );
    assert_eq!(pa, pb);
    assert_eq!(pa.len(), q.records.len());
    for l in &pb {
        assert_probabilities(&l.p_w, 3);
        assert_probabilities(l.p_v.as_ref().unwrap(), 3);
        assert_probabilities(l.p_wv.as_ref().unwrap(), 3);
    }
    // One record at a time gives what the batch gives (up to rounding: candle's matrix
    // products take another path for a batch of one).
    let one = loaded.predict(&q.records[1], &q.manifest).unwrap();
    let close = |a: &[f32], b: &[f32]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-5);
    assert!(close(&one.p_w, &pb[1].p_w), "{one:?} {:?}", pb[1]);
    assert!(close(
        one.p_wv.as_ref().unwrap(),
        pb[1].p_wv.as_ref().unwrap()
    ));
    // Saving again writes the same bytes.
    let dir2 = tmp.path().join("again");
    Model::load(&dir).unwrap().save(&dir2).unwrap();
    for f in ["model.json", "f_w.safetensors", "f_wv.safetensors"] {
        assert_eq!(
            fs::read(dir.join(f)).unwrap(),
            fs::read(dir2.join(f)).unwrap()
        );
    }
}

/// A model saved into `dir`, and the same model read back from a `model.json` without the
/// line `line` gives for it (as a wivi from before that setting wrote it).
fn saved_and_read_without(dir: &Path, line: impl Fn(&Model) -> String) -> (Model, Model) {
    let model = saved(dir);
    let path = dir.join("model.json");
    let json = fs::read_to_string(&path).unwrap();
    let line = line(&model);
    assert!(json.contains(&line), "{line} not in {json}");
    fs::write(&path, json.replace(&line, "")).unwrap();
    (model, Model::load(dir).unwrap())
}

#[test]
fn a_model_from_before_the_label_spread_setting_reads_as_one_hot_training() {
    let tmp = tempfile::tempdir().unwrap();
    let (mut model, old) = saved_and_read_without(&tmp.path().join("model"), |m| {
        format!(
            "\"label_spread_m\": {:?},",
            m.config.training.label_spread_m
        )
    });
    assert_eq!(old.config.training.label_spread_m, 0.0);
    model.config.training.label_spread_m = 0.0;
    assert_eq!(old.config, model.config);
}

#[test]
fn a_model_from_before_weight_averaging_reads_as_trained_without_it() {
    let tmp = tempfile::tempdir().unwrap();
    let (mut model, old) = saved_and_read_without(&tmp.path().join("model"), |m| {
        format!("\"average_epochs\": {},", m.config.training.average_epochs)
    });
    assert_eq!(old.config.training.average_epochs, 0);
    model.config.training.average_epochs = 0;
    assert_eq!(old.config, model.config);
    // A result with `averaged_epochs` beyond the epochs run is refused, naming the field.
    let dir = tmp.path().join("model");
    let path = dir.join("model.json");
    let json = fs::read_to_string(&path).unwrap();
    let runs = "\"epochs_run\": ";
    let at = json.find(runs).unwrap() + runs.len();
    let end = at + json[at..].find(',').unwrap();
    let bad = format!(
        "{}{}, \"averaged_epochs\": 99{}",
        &json[..at],
        &json[at..end],
        &json[end..]
    );
    fs::write(&path, bad).unwrap();
    let e = Model::load(&dir).unwrap_err().to_string();
    assert!(
        e.contains("model.json") && e.contains("averaged_epochs") && e.contains("beyond"),
        "{e}"
    );
}

#[test]
fn a_model_from_before_ensembles_reads_as_one_f_v_and_one_member_is_written_as_before() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("model");
    let settings = TrainSettings {
        visual_members: 1,
        wifi_members: 1,
        ..TrainSettings::default()
    };
    let mut model = untrained(&synthetic::dataset(&survey()), &settings);
    model.save(&dir).unwrap();
    let path = dir.join("model.json");
    let json = fs::read_to_string(&path).unwrap();
    // One member of each network: no member field, the files of before.
    assert!(!json.contains("\"member\""), "{json}");
    let before = json
        .replace("\"visual_members\": 1,", "")
        .replace("\"wifi_members\": 1,", "");
    assert!(!before.contains("members"), "{before}");
    fs::write(&path, before).unwrap();
    let old = Model::load(&dir).unwrap();
    assert_eq!(old.config, model.config);
    assert_eq!(old.config.training.visual_members, 1);
    assert_eq!(old.config.training.wifi_members, 1);
}

#[test]
fn an_ensemble_lists_its_members_in_order_each_with_a_file_of_its_own() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("model");
    let model = saved(&dir);
    let training = &model.config.training;
    assert_eq!(
        (training.wifi_members, training.visual_members),
        (2, 2),
        "the robust default"
    );
    assert!(dir.join("f_w.1.safetensors").exists());
    assert!(dir.join("f_v.1.safetensors").exists());
    let loaded = Model::load(&dir).unwrap();
    assert_eq!(loaded.config, model.config);
    assert_eq!(
        loaded
            .networks
            .iter()
            .map(|n| n.kind.member_name(n.member))
            .collect::<Vec<_>>(),
        ["f_w", "f_w.1", "f_v", "f_v.1", "f_wv"]
    );
    let path = dir.join("model.json");
    let json: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(json["networks"][3]["member"], 1);
    type Edit = fn(&mut serde_json::Value);
    let cases: [(Edit, &str); 8] = [
        (
            |v| v["networks"][3]["member"] = 0.into(),
            "networks[3].member: f_v member 0 is listed twice",
        ),
        (
            |v| v["networks"][3]["member"] = 3.into(),
            "networks[3].member: is 3 where the next f_v member is 1 (members are listed in \
             order from 0)",
        ),
        (
            |v| v["networks"][1]["member"] = 0.into(),
            "networks[1].member: f_w member 0 is listed twice",
        ),
        (
            |v| v["networks"][0]["member"] = 1.into(),
            "networks[0].member: is 1 for the first f_w listed; it must be 0",
        ),
        (
            |v| v["training"]["visual_members"] = 3.into(),
            "networks: lists 2 f_v members where training.visual_members is 3",
        ),
        (
            |v| v["training"]["visual_members"] = 0.into(),
            "training.visual_members: must be at least 1",
        ),
        (
            |v| v["training"]["wifi_members"] = 3.into(),
            "networks: lists 2 f_w members where training.wifi_members is 3",
        ),
        (
            |v| v["networks"][3]["file"] = "f_v.safetensors".into(),
            "networks[3].file: \"f_v.safetensors\" is also f_v's: every network has a weights \
             file of its own",
        ),
    ];
    for (edit, says) in cases {
        let mut v = json.clone();
        edit(&mut v);
        fs::write(&path, serde_json::to_string_pretty(&v).unwrap()).unwrap();
        assert_eq!(load_err(&dir), format!("{}: {says}", path.display()));
    }
    // A missing member's weights are named.
    fs::write(&path, serde_json::to_string_pretty(&json).unwrap()).unwrap();
    fs::remove_file(dir.join("f_v.1.safetensors")).unwrap();
    let e = load_err(&dir);
    assert!(e.contains("f_v.1.safetensors"), "{e}");
}

#[test]
fn a_model_from_before_the_shade_setting_reads_as_trained_without_it() {
    let tmp = tempfile::tempdir().unwrap();
    // (The robust recipe's shade is 0, so the model read back is the one saved.)
    let (model, old) = saved_and_read_without(&tmp.path().join("model"), |m| {
        assert_eq!(m.config.training.photo_augment.shade, 0.0);
        "\"shade\": 0.0,".to_string()
    });
    assert_eq!(old.config, model.config);
}

#[test]
fn a_model_from_before_the_learning_rate_schedule_reads_as_a_constant_rate() {
    let tmp = tempfile::tempdir().unwrap();
    let (mut model, old) = saved_and_read_without(&tmp.path().join("model"), |m| {
        format!(
            "\"lr_schedule\": \"{}\",",
            m.config.training.lr_schedule.name()
        )
    });
    assert_eq!(old.config.training.lr_schedule, LrSchedule::Constant);
    model.config.training.lr_schedule = LrSchedule::Constant;
    assert_eq!(old.config, model.config);
}

#[test]
fn a_model_from_before_the_photo_order_setting_orders_photos_from_east() {
    let tmp = tempfile::tempdir().unwrap();
    let (mut model, old) = saved_and_read_without(&tmp.path().join("model"), |m| {
        assert_eq!(m.config.training.photo_order_from_deg, -45.0);
        "\"photo_order_from_deg\": -45.0,".to_string()
    });
    assert_eq!(old.config.training.photo_order_from_deg, 0.0);
    model.config.training.photo_order_from_deg = 0.0;
    let q = synthetic::dataset(&query());
    let p = |m: &Model| {
        m.bind(&q.manifest, Path::new("q"))
            .unwrap()
            .predict_all(&q.records)
            .unwrap()
    };
    assert_eq!(p(&old), p(&model));
}

fn load_err(dir: &Path) -> String {
    Model::load(dir).unwrap_err().to_string()
}

#[test]
fn loading_refuses_missing_files_unknown_versions_and_wrong_shapes() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("model");
    saved(&dir);
    let json = fs::read_to_string(dir.join("model.json")).unwrap();

    fs::write(
        dir.join("model.json"),
        json.replace("\"schema_version\": 2", "\"schema_version\": 7"),
    )
    .unwrap();
    let e = load_err(&dir);
    assert!(
        e.contains("model.json: schema_version: unknown schema version 7"),
        "{e}"
    );
    // A model of the schema before recipes and calibration: refused, asking to retrain.
    fs::write(
        dir.join("model.json"),
        json.replace("\"schema_version\": 2", "\"schema_version\": 1"),
    )
    .unwrap();
    let e = load_err(&dir);
    assert!(
        e.contains("schema_version: is 1, a model of an older wivi")
            && e.contains("train the model again"),
        "{e}"
    );
    // Settings out of range in a model are refused, naming the field.
    for (from, to, field) in [
        (
            "\"ap_vanish_max\": 0.5",
            "\"ap_vanish_max\": -0.5",
            "training.ap_vanish_max",
        ),
        ("\"recipe\": \"robust\"", "\"recipe\": \"fast\"", "`fast`"),
        ("\"floor_dbm\": -100.0", "\"floor_dbm\": 500.0", "floor_dbm"),
    ] {
        assert!(json.contains(from), "{from} not in model.json");
        fs::write(dir.join("model.json"), json.replace(from, to)).unwrap();
        let e = load_err(&dir);
        assert!(e.contains(field) && e.contains("model.json"), "{e}");
    }

    // Claim a fourth cell: f_w's last layer has 3 outputs, not 4.
    let mut v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let mut cell = v["cells"][0].clone();
    cell["id"] = "P999".into();
    v["cells"].as_array_mut().unwrap().push(cell);
    v["n_cells"] = 4.into();
    fs::write(dir.join("model.json"), serde_json::to_string(&v).unwrap()).unwrap();
    let e = load_err(&dir);
    assert!(
        e.contains("f_w.safetensors: fc3.bias: tensor has shape [3]"),
        "{e}"
    );
    assert!(e.contains("N = 4 cells) needs [4]"), "{e}");

    fs::write(dir.join("model.json"), &json).unwrap();
    fs::write(dir.join("f_v.safetensors"), b"not weights").unwrap();
    let e = load_err(&dir);
    assert!(
        e.contains("f_v.safetensors: is not a readable safetensors file"),
        "{e}"
    );

    fs::remove_file(dir.join("f_v.safetensors")).unwrap();
    let e = load_err(&dir);
    assert!(e.contains("f_v.safetensors: missing"), "{e}");

    fs::write(dir.join("model.json"), &json[..json.len() / 2]).unwrap();
    assert!(load_err(&dir).contains("truncated or incomplete JSON"));

    fs::remove_file(dir.join("model.json")).unwrap();
    let e = load_err(&dir);
    assert!(
        e.contains("model.json: missing: not a model directory"),
        "{e}"
    );
    assert!(load_err(&tmp.path().join("nothing")).contains("is not a model directory"));
}

#[test]
fn a_dataset_of_other_cells_or_other_photos_is_refused_naming_both() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("model");
    let model = saved(&dir);
    let mut q = synthetic::dataset(&Synth {
        cells: 4,
        ..query()
    });
    let e = model
        .bind(&q.manifest, Path::new("data/q4"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("model/model.json: cannot be used on data/q4"),
        "{e}"
    );
    assert!(e.contains("N = 3 cells and the dataset has N = 4"), "{e}");
    q.manifest.cells.truncate(3);
    q.manifest.cells[2].x_m += 0.5;
    let e = model
        .bind(&q.manifest, Path::new("data/q4"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("cell 2 is \"P002\" at (4.000, 1.000) m in the model"),
        "{e}"
    );

    let q = synthetic::dataset(&Synth {
        side: 20,
        ..query()
    });
    let e = model
        .bind(&q.manifest, Path::new("q"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("takes 16×16 photos and the dataset's are 20×20"),
        "{e}"
    );

    let mut q = synthetic::dataset(&query());
    for ap in &mut q.manifest.aps {
        ap.push('x');
    }
    let e = model
        .bind(&q.manifest, Path::new("q"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("none of the dataset's K = 12 APs is among the model's K = 12"),
        "{e}"
    );

    let mut q = synthetic::dataset(&query());
    q.records[1].rssi = q.records[1].rssi.rows_slice(0, 4);
    let p = model.bind(&q.manifest, Path::new("q")).unwrap();
    let e = p.predict_all(&q.records).unwrap_err().to_string();
    assert!(
        e.contains("q/records.json: records[1].scans: has 4 scans where the model needs M = 10"),
        "{e}"
    );
}

fn p_w(model: &Model, q: &Dataset) -> Vec<Likelihoods> {
    model
        .bind(&q.manifest, Path::new("q"))
        .unwrap()
        .predict_all(&q.records)
        .unwrap()
}

#[test]
fn query_aps_are_aligned_by_id_unknown_ones_ignored_and_missing_ones_not_heard() {
    let model = untrained(&synthetic::dataset(&survey()), &TrainSettings::default());
    let q = synthetic::dataset(&query());
    let want = p_w(&model, &q);

    // Reverse the columns and add an AP the model never saw: same likelihoods.
    let mut shuffled = q.clone();
    shuffled.manifest.aps.reverse();
    shuffled.manifest.aps.push("0a:00:00:00:00:01".into());
    for r in &mut shuffled.records {
        let k = r.rssi.k;
        r.rssi.values = r
            .rssi
            .values
            .chunks_exact(k)
            .flat_map(|row| row.iter().rev().copied().chain([-42]).collect::<Vec<_>>())
            .collect();
        r.rssi.k = k + 1;
    }
    let b = model.bind(&shuffled.manifest, Path::new("q")).unwrap();
    assert_eq!(
        (b.shared_aps(), b.missing_aps(), b.ignored_aps()),
        (12, 0, 1)
    );
    assert_eq!(p_w(&model, &shuffled), want);

    // Drop AP 3 from the dataset: the same as AP 3 never heard.
    let mut dropped = q.clone();
    dropped.manifest.aps.remove(3);
    let mut silent = q.clone();
    for (r, s) in dropped.records.iter_mut().zip(&mut silent.records) {
        let k = r.rssi.k;
        r.rssi.values = r
            .rssi
            .values
            .chunks_exact(k)
            .flat_map(|row| {
                row.iter()
                    .enumerate()
                    .filter(|(j, _)| *j != 3)
                    .map(|(_, v)| *v)
                    .collect::<Vec<_>>()
            })
            .collect();
        r.rssi.k = k - 1;
        for row in s.rssi.values.chunks_exact_mut(k) {
            row[3] = DEFAULT_NOT_HEARD;
        }
    }
    assert_eq!(
        model
            .bind(&dropped.manifest, Path::new("q"))
            .unwrap()
            .missing_aps(),
        1
    );
    let got = p_w(&model, &dropped);
    assert_eq!(got, p_w(&model, &silent));
    assert_ne!(got, want, "AP 3 mattered to the untrained f_w");
}

#[test]
fn a_visual_model_on_a_wifi_only_dataset_gives_wifi_likelihoods_only() {
    let model = untrained(&synthetic::dataset(&survey()), &TrainSettings::default());
    let q = synthetic::dataset(&Synth {
        photos: 0,
        ..query()
    });
    let l = p_w(&model, &q);
    assert_probabilities(&l[0].p_w, 3);
    assert!(l[0].p_v.is_none() && l[0].p_wv.is_none());
}

#[test]
fn model_json_numbers_out_of_range_are_refused_naming_model_json_and_the_field() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("model");
    saved(&dir);
    let path = dir.join("model.json");
    let json: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(&path).unwrap()).unwrap();
    assert!(json["ap_stats"]["std_db"][3].as_f64().unwrap() > 0.0);
    type Edit = fn(&mut serde_json::Value);
    let cases: [(Edit, &str); 11] = [
        (
            |v| v["ap_stats"]["std_db"][3] = (-2.0).into(),
            "ap_stats.std_db[3]: must be a deviation in 0…100 dB, is -2",
        ),
        (
            |v| v["ap_stats"]["std_db"][0] = 500.0.into(),
            "ap_stats.std_db[0]: must be a deviation in 0…100 dB, is 500",
        ),
        (
            |v| v["ap_stats"]["mean_dbm"][5] = 40.0.into(),
            "ap_stats.mean_dbm[5]: must be a level in -200…0 dBm, is 40",
        ),
        (
            |v| v["features"]["floor_dbm"] = 500.0.into(),
            "features.floor_dbm: must be a level in -200…0 dBm, is 500",
        ),
        (
            |v| v["training"]["features"]["floor_dbm"] = (-1e6).into(),
            "training.floor_dbm: must be a level in -200…0 dBm, is -1000000",
        ),
        (
            |v| v["cells"][1]["y_m"] = 1e300.into(),
            "cells[1].y_m: must be a coordinate within ±1e7 m, is 1e300",
        ),
        (
            |v| v["networks"][0]["result"]["train_accuracy"] = 2.0.into(),
            "networks[0].result.train_accuracy: must be a share in [0, 1], is 2",
        ),
        (
            |v| {
                v["networks"][1]["result"]["calibration"] = serde_json::json!({
                    "temperature": 0.01, "samples": 10, "nll_before": 1.0, "nll_after": 1.0,
                    "ece_before": 0.1, "ece_after": 0.1
                })
            },
            "networks[1].result.calibration.temperature: must be in 1…50, the range \
             calibration searches, is 0.01",
        ),
        (
            |v| {
                v["networks"][1]["result"]["calibration"] = serde_json::json!({
                    "temperature": 1.0, "samples": 10, "nll_before": 1.0, "nll_after": 1.0,
                    "ece_before": 0.1, "ece_after": 0.1,
                    "near_ece_before": 0.2, "near_ece_after": 1.5
                })
            },
            "networks[1].result.calibration.near_ece_after: must be a share in [0, 1], is 1.5",
        ),
        (
            |v| {
                v["networks"][0]["result"]["calibration"] = serde_json::json!({
                    "temperature": 1.0, "samples": 10, "nll_before": 1.0, "nll_after": 1.0,
                    "ece_before": -0.1, "ece_after": 0.1
                })
            },
            "networks[0].result.calibration.ece_before: must be a share in [0, 1], is -0.1",
        ),
        (
            |v| v["training"]["learning_rate"] = 100.0.into(),
            "training.learning_rate: must be a rate in (0, 1], is 100",
        ),
    ];
    for (edit, says) in cases {
        let mut v = json.clone();
        edit(&mut v);
        fs::write(&path, serde_json::to_string_pretty(&v).unwrap()).unwrap();
        let e = load_err(&dir);
        assert_eq!(e, format!("{}: {says}", path.display()));
    }
    fs::write(&path, serde_json::to_string_pretty(&json).unwrap()).unwrap();
    assert!(Model::load(&dir).is_ok());
}

/// A `model.json` that is a FIFO or a link to /dev/zero: refused, not waited on or read.
#[test]
fn a_model_json_that_is_a_device_or_a_fifo_is_refused_not_read() {
    let tmp = tempfile::tempdir().unwrap();
    for (i, is) in ["a device", "a FIFO"].into_iter().enumerate() {
        let dir = tmp.path().join(format!("model{i}"));
        saved(&dir);
        let path = dir.join("model.json");
        fs::remove_file(&path).unwrap();
        if is == "a FIFO" {
            let made = std::process::Command::new("mkfifo")
                .arg(&path)
                .status()
                .unwrap();
            assert!(made.success());
        } else {
            std::os::unix::fs::symlink("/dev/zero", &path).unwrap();
        }
        let (send, receive) = std::sync::mpsc::channel();
        let d = dir.clone();
        std::thread::spawn(move || send.send(Model::load(&d).map(|_| ())));
        let e = receive
            .recv_timeout(std::time::Duration::from_secs(20))
            .unwrap_or_else(|_| panic!("loading a model.json that is {is} hung"))
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            format!("{}: is {is}, not a regular file", path.display())
        );
    }
}

// Found by `fuzz/run.sh` (the model target): a huge photos_per_query overflowed the
// networks' channel count (a panic in debug builds, a wrong count in release).
#[test]
fn a_model_json_with_an_absurd_photo_count_is_refused_naming_the_field() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("model");
    saved(&dir);
    let path = dir.join("model.json");
    let mut v: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(&path).unwrap()).unwrap();
    assert!(v["photos_per_query"].as_u64().is_some());
    v["photos_per_query"] = 9223372036854775807u64.into();
    fs::write(&path, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    assert_eq!(
        load_err(&dir),
        format!(
            "{}: photos_per_query: is 9223372036854775807, more than 100000",
            path.display()
        )
    );
}
