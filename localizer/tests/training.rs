//! Training: a LeNet learns a separable toy problem; the three networks learn synthetic cells
//! from WiFi and from photos; training is reproducible from its seed, resumes after an
//! interruption with the same result, and refuses data it cannot train on.

use candle_core::{DType, Device, Module, Tensor};
use candle_nn::{AdamW, Optimizer, ParamsAdamW};
use std::collections::HashSet;
use std::fs;
use std::path::Path;
use wivi_localizer::dataset::DatasetKind;
use wivi_localizer::features::Standardize;
use wivi_localizer::model::Model;
use wivi_localizer::nets::{LeNet, NetKind, SeededVarMap};
use wivi_localizer::train::association::associate;
use wivi_localizer::train::{
    plan, train, train_into, EpochReport, LrSchedule, Progress, Recipe, Selection, TrainSettings,
};
use wivi_localizer::{Dataset, Likelihoods};
use wivi_test_support::synthetic::{self, Synth};

#[test]
fn a_small_lenet_learns_a_separable_toy_problem() {
    // Four classes of 16×16 one-channel images: a bright 8×8 quadrant (which one is the
    // class) on noise.
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
    let n = 96;
    let mut x = vec![0f32; n * 256];
    let mut y = vec![0u32; n];
    for i in 0..n {
        let class = i % 4;
        y[i] = class as u32;
        let (qx, qy) = (class % 2 * 8, class / 2 * 8);
        for r in 0..16 {
            for c in 0..16 {
                let bright = (qy..qy + 8).contains(&r) && (qx..qx + 8).contains(&c);
                x[i * 256 + r * 16 + c] = f32::from(bright) * 0.8 + rng.random_range(0.0..0.4);
            }
        }
    }
    let dev = Device::Cpu;
    let xs = Tensor::from_vec(x, (n, 1, 16, 16), &dev).unwrap();
    let ys = Tensor::from_vec(y, n, &dev).unwrap();
    let (vars, vb) = SeededVarMap::new(11).builder(&dev);
    let net = LeNet::new(vb, 1, 16, 4).unwrap();
    let mut opt = AdamW::new(vars.all_vars(), ParamsAdamW::default()).unwrap();
    let accuracy = |net: &LeNet| {
        let right = net
            .forward(&xs)
            .unwrap()
            .argmax(1)
            .unwrap()
            .eq(&ys)
            .unwrap()
            .to_dtype(DType::F32)
            .unwrap()
            .mean_all()
            .unwrap();
        right.to_scalar::<f32>().unwrap()
    };
    let before = accuracy(&net);
    for _ in 0..60 {
        let loss = candle_nn::loss::cross_entropy(&net.forward(&xs).unwrap(), &ys).unwrap();
        opt.backward_step(&loss).unwrap();
    }
    let after = accuracy(&net);
    assert!(after >= 0.95, "training accuracy {after} (before {before})");
}

/// Short training runs of the paper's recipe with a validation split and the loss rule (what
/// these tests check is learning itself). Survey standardization: the synthetic cells differ
/// mostly in RSSI level, which per-query standardization removes (see the features' tests).
fn quick(wifi_only: bool) -> TrainSettings {
    let mut s = TrainSettings {
        epochs: 15,
        batch_size: 16,
        pairs_per_point: Some(40),
        patience: 4,
        wifi_only,
        seed: 3,
        val_fraction: 0.2,
        selection: Selection::ValLoss,
        ..TrainSettings::for_recipe(Recipe::Paper)
    };
    s.features.standardize = Standardize::Survey;
    s
}

/// Share of `q`'s records that `model`'s f_w puts in their own cell after the APs of the
/// columns `vanish` are set to not heard in every scan.
fn wifi_hits_without(model: &Model, q: &Dataset, vanish: &[usize]) -> f64 {
    let mut q = q.clone();
    let k = q.manifest.k();
    for r in &mut q.records {
        for row in r.rssi.values.chunks_exact_mut(k) {
            for &j in vanish {
                row[j] = q.manifest.not_heard;
            }
        }
    }
    hit_rate(model, &q, |l| &l.p_w)
}

/// A line of 8 cells 2 m apart, 20 APs, 200 scans each: the WiFi survey of the recipe tests.
fn line_survey() -> Synth {
    Synth {
        cells: 8,
        k: 20,
        scans: 200,
        ..Default::default()
    }
}

/// Short WiFi-only training over `recipe` with survey standardization and soft targets of
/// σ `label_spread_m`.
fn line_settings(recipe: Recipe, label_spread_m: f64) -> TrainSettings {
    let mut s = TrainSettings {
        epochs: 12,
        batch_size: 16,
        pairs_per_point: Some(40),
        wifi_only: true,
        seed: 3,
        label_spread_m,
        ..TrainSettings::for_recipe(recipe)
    };
    s.features.standardize = Standardize::Survey;
    s
}

#[test]
fn the_robust_recipe_survives_vanished_aps_that_break_the_papers() {
    let survey = line_survey();
    let data = synthetic::dataset(&survey);
    // The recipes' augmentation and selection alone: soft targets trade the exact cell of
    // this 12-epoch line of cells 2 m apart for near misses (hit rate 0.75). No moved APs:
    // the synthetic levels are drawn afresh for every cell, so an AP's levels at a cell
    // nearby say nothing of where it moved (a building's do; BENCHMARKS.md, "Stop 23").
    let settings = |recipe| {
        let mut s = line_settings(recipe, 0.0);
        s.wifi_augment.ap_move_max = 0.0;
        s
    };
    let paper = train(&data, Path::new("s"), &settings(Recipe::Paper), &mut silent).unwrap();
    let mut epochs = Vec::new();
    let robust = train(&data, Path::new("s"), &settings(Recipe::Robust), &mut |p| {
        if let Progress::Epoch(e) = p {
            epochs.push(e.clone());
        }
    })
    .unwrap();
    let q = queries_of(survey);
    let clean = (
        wifi_hits_without(&paper, &q, &[]),
        wifi_hits_without(&robust, &q, &[]),
    );
    assert!(
        clean.0 >= 0.9 && clean.1 >= 0.85,
        "clean hit rates {clean:?}"
    );
    // A quarter of the APs gone (removed or replaced since the survey): every AP in one of
    // four patterns, the hit rate averaged over them.
    let mean_hits = |m: &Model| {
        (0..4)
            .map(|o| wifi_hits_without(m, &q, &[o, o + 4, o + 8, o + 12, o + 16]))
            .sum::<f64>()
            / 4.0
    };
    let after = (mean_hits(&paper), mean_hits(&robust));
    assert!(
        after.1 >= 0.75 && after.1 >= after.0 + 0.08,
        "hit rates with 5 APs gone {after:?}"
    );
    // The robust recipe kept the epoch of the smallest validation error, and calibrated.
    let r = &robust.config.networks[0].result;
    let best = epochs
        .iter()
        .map(|e| e.val_error_m.unwrap())
        .fold(f64::INFINITY, f64::min);
    assert_eq!(r.val_error_m, Some(best));
    let c = r.calibration.expect("the robust recipe calibrates");
    assert!(
        c.temperature >= 1.0 && c.nll_after <= c.nll_before + 1e-12,
        "{c:?}"
    );
    assert_eq!(c.samples, r.val_samples);
    let near = c.near_ece_before.zip(c.near_ece_after);
    assert!(
        near.is_some_and(|(b, a)| (0.0..=1.0).contains(&b) && (0.0..=1.0).contains(&a)),
        "{c:?}"
    );
    // The paper's recipe: no validation, the last epoch, T = 1.
    let p = &paper.config.networks[0].result;
    assert_eq!((p.val_samples, p.best_epoch, p.calibration), (0, 12, None));
}

#[test]
fn moved_aps_take_their_readings_only_from_cells_within_ap_move_m() {
    let data = synthetic::dataset(&line_survey());
    let mut still = TrainSettings {
        wifi_members: 1,
        epochs: 3,
        ..line_settings(Recipe::Robust, 0.0)
    };
    still.wifi_augment.ap_move_max = 0.0;
    let with_moves = |ap_move_m| {
        let mut s = still.clone();
        s.wifi_augment.ap_move_max = 0.3;
        s.wifi_augment.ap_move_m = ap_move_m;
        s
    };
    let s = Path::new("s");
    let tmp = tempfile::tempdir().unwrap();
    let dir = |name: &str| tmp.path().join(name);
    train_into(&data, s, &dir("still"), &still, &mut silent).unwrap();
    // The cells are 2 m apart: within 1 m no other cell gives readings, so nothing moves
    // and the weights are those of training without moves (nothing else drawn changed);
    // within 4 m the two neighbours on either side do.
    train_into(&data, s, &dir("none"), &with_moves(1.0), &mut silent).unwrap();
    train_into(&data, s, &dir("moved"), &with_moves(4.0), &mut silent).unwrap();
    assert_same_files(&dir("still"), &dir("none"), &["f_w.safetensors"]);
    let weights = |d: &str| fs::read(dir(d).join("f_w.safetensors")).unwrap();
    assert_ne!(weights("still"), weights("moved"));
    let kept = Model::load(&dir("moved"))
        .unwrap()
        .config
        .training
        .wifi_augment;
    assert_eq!((kept.ap_move_max, kept.ap_move_m), (0.3, 4.0));
}

/// The test queries of the floor of `survey`: 4 per cell of 10 scans, their own seed.
fn queries_of(survey: Synth) -> Dataset {
    synthetic::dataset(&Synth {
        scans: 10,
        per_cell: 4,
        kind: DatasetKind::Query,
        seed: 9,
        ..survey
    })
}

fn wifi_survey() -> Synth {
    Synth {
        cells: 5,
        k: 20,
        scans: 160,
        ..Default::default()
    }
}

fn visual_survey() -> Synth {
    Synth {
        cells: 4,
        k: 16,
        scans: 200,
        photos: 16,
        side: 16,
        ..Default::default()
    }
}

fn silent(_: &Progress) {}

/// Share of `queries` whose most likely cell under `p` is their own cell.
fn hit_rate(model: &Model, q: &Dataset, pick: fn(&Likelihoods) -> &[f32]) -> f64 {
    let l = predict(model, q);
    let hits = l
        .iter()
        .zip(&q.records)
        .filter(|(l, r)| {
            let p = pick(l);
            let best = (0..p.len()).max_by(|&a, &b| p[a].total_cmp(&p[b])).unwrap();
            Some(best) == r.cell
        })
        .count();
    hits as f64 / q.records.len() as f64
}

#[test]
fn f_w_learns_cells_from_wifi_and_localizes_new_queries() {
    let data = synthetic::dataset(&wifi_survey());
    let mut epochs = Vec::new();
    let model = train(&data, Path::new("s"), &quick(true), &mut |p| {
        if let Progress::Epoch(e) = p {
            epochs.push(e.clone());
        }
    })
    .unwrap();
    assert_eq!(model.networks.len(), 1);
    let r = &model.config.networks[0].result;
    // 16 groups of 10 scans per cell: 3 held out, 13 for training.
    assert_eq!((r.train_samples, r.val_samples), (5 * 13, 5 * 3));
    assert!(r.val_accuracy.unwrap() >= 0.9, "{r:?}");
    assert!(epochs.first().unwrap().train_loss > epochs.last().unwrap().train_loss);
    // The kept weights are those of the epoch with the lowest validation loss (the rule
    // these settings ask for).
    let best = epochs
        .iter()
        .min_by(|a, b| a.val_loss.unwrap().total_cmp(&b.val_loss.unwrap()))
        .unwrap();
    assert_eq!((r.best_epoch, r.val_loss), (best.epoch, best.val_loss));
    assert_eq!(r.epochs_run, epochs.len());
    let q = queries_of(wifi_survey());
    let hits = hit_rate(&model, &q, |l| &l.p_w);
    assert!(hits >= 0.9, "hit rate {hits}");
}

#[test]
fn pooled_standardization_stores_one_scale_for_every_ap_and_f_w_learns_with_it() {
    let data = synthetic::dataset(&wifi_survey());
    let mut settings = quick(true);
    settings.features.standardize = Standardize::Pooled;
    let mut model = train(&data, Path::new("s"), &settings, &mut silent).unwrap();
    let stats = model.config.ap_stats.clone().unwrap();
    // One mean and one deviation, repeated for every AP, and not the per-AP ones.
    let per_ap = plan(&data, Path::new("s"), &quick(true))
        .unwrap()
        .config
        .ap_stats
        .unwrap();
    assert_eq!(stats.mean_dbm.len(), model.config.k);
    assert!(stats.mean_dbm.iter().all(|&m| m == stats.mean_dbm[0]));
    assert!(stats.std_db.iter().all(|&d| d == stats.std_db[0]));
    assert_ne!(stats, per_ap);
    assert_eq!(stats, per_ap.pooled());
    let r = &model.config.networks[0].result;
    assert!(r.val_accuracy.unwrap() >= 0.9, "{r:?}");
    // The saved model reads back as pooled and predicts as before.
    let dir = tempfile::tempdir().unwrap();
    model.save(dir.path()).unwrap();
    let loaded = Model::load(dir.path()).unwrap();
    assert_eq!(loaded.config.features.standardize, Standardize::Pooled);
    let q = queries_of(wifi_survey());
    let hits = hit_rate(&loaded, &q, |l| &l.p_w);
    assert!(hits >= 0.9, "hit rate {hits}");
    assert_eq!(hits, hit_rate(&model, &q, |l| &l.p_w));
}

#[test]
fn the_three_networks_learn_and_photos_carry_the_visual_ones() {
    let data = synthetic::dataset(&visual_survey());
    let model = train(&data, Path::new("s"), &quick(false), &mut silent).unwrap();
    let names: Vec<&str> = model.networks.iter().map(|n| n.kind.name()).collect();
    assert_eq!(names, ["f_w", "f_v", "f_wv"]);
    for e in &model.config.networks {
        assert!(
            e.result.val_accuracy.unwrap() >= 0.9,
            "{}: {:?}",
            e.name,
            e.result
        );
    }
    // Queries whose WiFi is useless (nothing heard): the photos still find the cell.
    let mut q = synthetic::dataset(&Synth {
        scans: 10,
        photos: 4,
        per_cell: 3,
        kind: DatasetKind::Query,
        seed: 8,
        ..visual_survey()
    });
    for r in &mut q.records {
        r.rssi.values.fill(q.manifest.not_heard);
    }
    let hits = hit_rate(&model, &q, |l| l.p_v.as_deref().unwrap());
    assert!(hits >= 0.9, "f_v hit rate {hits}");
}

/// Asserts that `files` are the same bytes in directories `a` and `b`.
fn assert_same_files(a: &Path, b: &Path, files: &[&str]) {
    for f in files {
        assert_eq!(
            fs::read(a.join(f)).unwrap(),
            fs::read(b.join(f)).unwrap(),
            "{f}"
        );
    }
}

/// The small visual survey and two-epoch training of the reproducibility tests.
fn small_visual() -> (Dataset, TrainSettings) {
    let data = synthetic::dataset(&Synth {
        cells: 3,
        scans: 60,
        photos: 8,
        ..visual_survey()
    });
    let settings = TrainSettings {
        epochs: 2,
        ..quick(false)
    };
    (data, settings)
}

/// Trains into `out` until the first member of `net` is done, then stops as a killed run
/// would (a panic in the progress report).
fn interrupt_after(data: &Dataset, out: &Path, settings: &TrainSettings, net: &str) {
    let interrupted = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        train_into(data, Path::new("s"), out, settings, &mut |p| {
            if let Progress::Done {
                net: n, member: 0, ..
            } = p
            {
                if n.name() == net {
                    panic!("interrupted");
                }
            }
        })
    }));
    assert!(interrupted.is_err());
    assert!(!out.join("model.json").exists());
}

/// Trains into `out` to the end; returns each network's name and whether it was taken from
/// the interrupted run, as `f_v.1 true`.
fn resume(data: &Dataset, out: &Path, settings: &TrainSettings) -> Vec<String> {
    let mut resumed = Vec::new();
    train_into(data, Path::new("s"), out, settings, &mut |p| {
        if let Progress::Done {
            net,
            member,
            resumed: r,
            ..
        } = p
        {
            resumed.push(format!("{} {r}", net.member_name(*member)));
        }
    })
    .unwrap();
    resumed
}

#[test]
fn the_same_seed_gives_the_same_model_bytes_and_an_interrupted_run_resumes_to_them() {
    let tmp = tempfile::tempdir().unwrap();
    let (data, settings) = small_visual();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    train_into(&data, Path::new("s"), &a, &settings, &mut silent).unwrap();
    // Interrupt the second run after f_v is done. The networks that read photos are
    // trained first; f_wv, trained beside f_v, is kept only in its turn, after f_v's
    // report, so whatever the lanes did the resumed run trains it again.
    interrupt_after(&data, &b, &settings, "f_v");
    assert!(b.join(".partial/f_v.safetensors").exists());
    assert!(!b.join(".partial/f_wv.safetensors").exists());
    assert_eq!(
        resume(&data, &b, &settings),
        ["f_v true", "f_wv false", "f_w false"]
    );
    assert!(!b.join(".partial").exists());
    assert_same_files(
        &a,
        &b,
        &[
            "model.json",
            "f_w.safetensors",
            "f_v.safetensors",
            "f_wv.safetensors",
        ],
    );
    // Another seed, other weights.
    let c = tmp.path().join("c");
    let other = TrainSettings {
        seed: 4,
        ..settings.clone()
    };
    train_into(&data, Path::new("s"), &c, &other, &mut silent).unwrap();
    assert_ne!(
        fs::read(a.join("f_w.safetensors")).unwrap(),
        fs::read(c.join("f_w.safetensors")).unwrap()
    );
    // A finished model is not overwritten.
    let e = train_into(&data, Path::new("s"), &a, &settings, &mut silent).unwrap_err();
    assert!(
        e.to_string().contains("already holds a trained model"),
        "{e}"
    );
}

/// Every progress report of a training run on `threads` threads, with the throughput
/// figures (which depend on the machine) left out.
fn reports(data: &Dataset, out: &Path, settings: &TrainSettings, threads: usize) -> Vec<String> {
    let mut seen = Vec::new();
    let settings = TrainSettings {
        threads: Some(threads),
        ..settings.clone()
    };
    train_into(data, Path::new("s"), out, &settings, &mut |p| {
        let mut p = p.clone();
        if let Progress::Epoch(e) = &mut p {
            (e.samples_per_s, e.input_share) = (0.0, 0.0);
        }
        seen.push(format!("{p:?}"));
    })
    .unwrap();
    seen
}

#[test]
fn networks_trained_side_by_side_give_the_bytes_and_reports_of_one_after_another() {
    let tmp = tempfile::tempdir().unwrap();
    let (data, settings) = small_visual();
    let (one, three) = (tmp.path().join("one"), tmp.path().join("three"));
    // One thread: one network after the other. Three threads: one lane for each network.
    let sequential = reports(&data, &one, &settings, 1);
    let lanes = reports(&data, &three, &settings, 3);
    assert_eq!(sequential, lanes);
    let starts: Vec<_> = lanes.iter().filter(|r| r.starts_with("Start")).collect();
    assert_eq!(starts.len(), 3, "{lanes:#?}");
    let epochs = lanes.iter().filter(|r| r.starts_with("Epoch")).count();
    assert_eq!(epochs, 3 * settings.epochs, "{lanes:#?}");
    // Each network's reports come together: its start, its epochs, its end.
    for (i, r) in lanes.iter().enumerate() {
        let phase = i % (settings.epochs + 2);
        let kind = if phase == 0 {
            "Start"
        } else if phase <= settings.epochs {
            "Epoch"
        } else {
            "Done"
        };
        assert!(
            r.starts_with(kind),
            "report {i} is not a {kind}: {lanes:#?}"
        );
    }
    assert_same_files(
        &one,
        &three,
        &[
            "model.json",
            "f_w.safetensors",
            "f_v.safetensors",
            "f_wv.safetensors",
        ],
    );
}

#[test]
fn f_v_members_train_from_their_own_seeds_resume_and_p_v_is_their_mean() {
    let tmp = tempfile::tempdir().unwrap();
    let (data, one) = small_visual();
    assert_eq!(one.visual_members, 1, "the paper's recipe trains one f_v");
    let two = TrainSettings {
        visual_members: 2,
        ..one.clone()
    };
    let (a, b, c) = (
        tmp.path().join("a"),
        tmp.path().join("b"),
        tmp.path().join("c"),
    );
    let mut started = Vec::new();
    train_into(&data, Path::new("s"), &a, &one, &mut silent).unwrap();
    train_into(&data, Path::new("s"), &b, &two, &mut |p| {
        if let Progress::Start { net, member, .. } = p {
            started.push(net.member_name(*member));
        }
    })
    .unwrap();
    // The networks that read photos are trained first (they take longest); the model
    // lists its networks in its own order (below).
    assert_eq!(started, ["f_v", "f_v.1", "f_wv", "f_w"]);
    // The first member is the one-member model's f_v, byte for byte (as are f_w and f_wv):
    // adding members changes no other network. The second is another network.
    assert_same_files(
        &a,
        &b,
        &["f_w.safetensors", "f_v.safetensors", "f_wv.safetensors"],
    );
    let member_1 = fs::read(b.join("f_v.1.safetensors")).unwrap();
    assert_ne!(fs::read(b.join("f_v.safetensors")).unwrap(), member_1);
    let ensemble = Model::load(&b).unwrap();
    let listed: Vec<_> = ensemble
        .config
        .networks
        .iter()
        .map(|n| (n.name.name(), n.member, n.file.as_str()))
        .collect();
    assert_eq!(
        listed,
        [
            ("f_w", 0, "f_w.safetensors"),
            ("f_v", 0, "f_v.safetensors"),
            ("f_v", 1, "f_v.1.safetensors"),
            ("f_wv", 0, "f_wv.safetensors"),
        ]
    );
    // Interrupted after the first member, a run resumes to the same bytes.
    interrupt_after(&data, &c, &two, "f_v");
    assert_eq!(
        resume(&data, &c, &two),
        ["f_v true", "f_v.1 false", "f_wv false", "f_w false"]
    );
    assert_same_files(
        &b,
        &c,
        &[
            "model.json",
            "f_v.safetensors",
            "f_v.1.safetensors",
            "f_wv.safetensors",
        ],
    );
    // p_v is the mean of the members' own (calibrated) outputs; p_w and p_wv are the
    // networks' as they are.
    let second = second_member_alone(&ensemble, NetKind::Visual);
    let first = Model::load(&a).unwrap();
    let q = synthetic::dataset(&Synth {
        scans: 10,
        photos: 4,
        cells: 3,
        per_cell: 3,
        kind: DatasetKind::Query,
        seed: 8,
        ..visual_survey()
    });
    let (e, p0, p1) = (
        predict(&ensemble, &q),
        predict(&first, &q),
        predict(&second, &q),
    );
    let mut apart = 0.0f32;
    for ((e, p0), p1) in e.iter().zip(&p0).zip(&p1) {
        assert_eq!((&e.p_w, &e.p_wv), (&p0.p_w, &p0.p_wv));
        fn v(l: &Likelihoods) -> &[f32] {
            l.p_v.as_deref().unwrap()
        }
        apart = apart.max(mean_of_two(v(e), v(p0), v(p1)));
    }
    assert!(apart > 1e-3, "the two members predict the same ({apart})");
}

/// `ensemble` with its two-member network `kind` cut down to its second member, as a
/// one-member model of it.
fn second_member_alone(ensemble: &Model, kind: NetKind) -> Model {
    let mut m = ensemble.clone();
    let first = m
        .config
        .networks
        .iter()
        .position(|n| n.name == kind)
        .unwrap();
    m.networks.remove(first);
    m.config.networks.remove(first);
    m.networks[first].member = 0;
    m.config.networks[first].member = 0;
    match kind {
        NetKind::Wifi => m.config.training.wifi_members = 1,
        NetKind::Visual => m.config.training.visual_members = 1,
        NetKind::Joint => panic!("f_wv has no members"),
    }
    m
}

/// `model`'s likelihoods for every record of `q`.
fn predict(model: &Model, q: &Dataset) -> Vec<Likelihoods> {
    model
        .bind(&q.manifest, Path::new("q"))
        .unwrap()
        .predict_all(&q.records)
        .unwrap()
}

/// Asserts that every entry of `mean` is the mean of those of `a` and `b` (within 1e-6);
/// returns the largest difference between `a` and `b`.
fn mean_of_two(mean: &[f32], a: &[f32], b: &[f32]) -> f32 {
    let mut apart = 0.0f32;
    for ((m, a), b) in mean.iter().zip(a).zip(b) {
        assert!((m - 0.5 * (a + b)).abs() < 1e-6, "{m} against {a} and {b}");
        apart = apart.max((a - b).abs());
    }
    apart
}

#[test]
fn f_w_members_train_from_their_own_seeds_and_p_w_is_their_mean() {
    let tmp = tempfile::tempdir().unwrap();
    let data = synthetic::dataset(&wifi_survey());
    let one = quick(true);
    assert_eq!(one.wifi_members, 1, "the paper's recipe trains one f_w");
    let two = TrainSettings {
        wifi_members: 2,
        ..one.clone()
    };
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    let mut started = Vec::new();
    train_into(&data, Path::new("s"), &a, &one, &mut silent).unwrap();
    train_into(&data, Path::new("s"), &b, &two, &mut |p| {
        if let Progress::Start { net, member, .. } = p {
            started.push(net.member_name(*member));
        }
    })
    .unwrap();
    assert_eq!(started, ["f_w", "f_w.1"]);
    // The first member is the one-member model's f_w, byte for byte; the second another.
    assert_same_files(&a, &b, &["f_w.safetensors"]);
    assert_ne!(
        fs::read(b.join("f_w.safetensors")).unwrap(),
        fs::read(b.join("f_w.1.safetensors")).unwrap()
    );
    let ensemble = Model::load(&b).unwrap();
    assert_eq!(ensemble.config.training.wifi_members, 2);
    let second = second_member_alone(&ensemble, NetKind::Wifi);
    let first = Model::load(&a).unwrap();
    let q = queries_of(wifi_survey());
    let (e, p0, p1) = (
        predict(&ensemble, &q),
        predict(&first, &q),
        predict(&second, &q),
    );
    let apart = e
        .iter()
        .zip(&p0)
        .zip(&p1)
        .map(|((e, p0), p1)| mean_of_two(&e.p_w, &p0.p_w, &p1.p_w))
        .fold(0.0f32, f32::max);
    assert!(apart > 1e-3, "the two members predict the same ({apart})");
}

#[test]
fn members_on_their_own_folds_hold_out_other_groups_and_member_0_stays_the_same() {
    let tmp = tempfile::tempdir().unwrap();
    let data = synthetic::dataset(&wifi_survey());
    let shared = TrainSettings {
        wifi_members: 2,
        ..quick(true)
    };
    let own = TrainSettings {
        member_folds: true,
        ..shared.clone()
    };
    // Fold 1 holds out other scans than fold 0, as many, and the same groups are used.
    let s = Path::new("s");
    let (f0, f1) = (
        associate(&data, s, &own, false, 0).unwrap(),
        associate(&data, s, &own, false, 1).unwrap(),
    );
    assert_eq!(f0.scan_groups, f1.scan_groups);
    assert_eq!(f0.val.len(), f1.val.len());
    assert!(!f0.val.is_empty());
    let groups = |v: &[wivi_localizer::train::association::Sample]| {
        v.iter().map(|s| s.scans).collect::<HashSet<_>>()
    };
    assert!(groups(&f0.val).is_disjoint(&groups(&f1.val)));
    assert!(groups(&f1.val).is_subset(&groups(&f0.train)));
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    let mut sizes = Vec::new();
    train_into(&data, s, &a, &shared, &mut silent).unwrap();
    train_into(&data, s, &b, &own, &mut |p| {
        if let Progress::Start { val_samples, .. } = p {
            sizes.push(*val_samples);
        }
    })
    .unwrap();
    assert_eq!(sizes, [f0.val.len(), f1.val.len()]);
    // Member 0 trains on fold 0 either way; member 1 on another fold is another network.
    assert_same_files(&a, &b, &["f_w.safetensors"]);
    assert_ne!(
        fs::read(a.join("f_w.1.safetensors")).unwrap(),
        fs::read(b.join("f_w.1.safetensors")).unwrap()
    );
    let model = Model::load(&b).unwrap();
    assert!(model.config.training.member_folds);
    assert!(!Model::load(&a).unwrap().config.training.member_folds);
}

#[test]
fn averaged_weights_are_the_mean_of_the_last_epochs_and_kept_only_when_they_validate_better() {
    let data = synthetic::dataset(&wifi_survey());
    let run = |epochs: usize, average_epochs: usize, selection: Selection| {
        let s = TrainSettings {
            epochs,
            average_epochs,
            selection,
            ..quick(true)
        };
        train(&data, Path::new("survey"), &s, &mut silent).unwrap()
    };
    // With the last epoch as the rule, the mean is always kept. The constant learning rate
    // and the per-epoch generator streams make epoch 4 of a 5-epoch run the last epoch of
    // a 4-epoch run, so the mean of epochs 4–5 is the mean of those two models' weights.
    let (four, five) = (run(4, 0, Selection::Last), run(5, 0, Selection::Last));
    let mean = run(5, 2, Selection::Last);
    let r = &mean.config.networks[0].result;
    assert_eq!(
        (r.averaged_epochs, r.kept()),
        (2, "the mean of epochs 4–5".to_string())
    );
    assert_eq!(five.config.networks[0].result.averaged_epochs, 0);
    let mut moved = 0.0f32;
    for (((name, m), (_, a)), (_, b)) in mean.networks[0]
        .tensors
        .iter()
        .zip(&four.networks[0].tensors)
        .zip(&five.networks[0].tensors)
    {
        let want = ((a + b).unwrap() * 0.5).unwrap();
        let diff = (m - &want).unwrap().abs().unwrap().max_all().unwrap();
        assert!(diff.to_scalar::<f32>().unwrap() <= 1e-6, "{name}");
        let step = (a - b).unwrap().abs().unwrap().max_all().unwrap();
        moved = moved.max(step.to_scalar::<f32>().unwrap());
    }
    assert!(moved > 1e-3, "the two epochs' weights differ ({moved})");
    // With a held-out rule, the mean is kept only when it is better than the best epoch:
    // the kept weights' validation error is never above the best single epoch's.
    let best = run(5, 0, Selection::ValError);
    let kept = run(5, 3, Selection::ValError);
    let (b, k) = (
        &best.config.networks[0].result,
        &kept.config.networks[0].result,
    );
    assert!(k.averaged_epochs == 0 || k.averaged_epochs == 3, "{k:?}");
    assert!(
        k.val_error_m.unwrap() <= b.val_error_m.unwrap() + 1e-3,
        "{k:?} against {b:?}"
    );
    if k.averaged_epochs == 0 {
        assert_eq!(k, b);
    }
}

#[test]
fn pairs_come_from_one_point_and_validation_shares_no_scan_or_photo_with_training() {
    let data = synthetic::dataset(&Synth {
        cells: 3,
        scans: 105,
        photos: 20,
        per_cell: 2,
        ..visual_survey()
    });
    let settings = TrainSettings {
        pairs_per_point: Some(30),
        ..quick(false)
    };
    let a = associate(&data, Path::new("s"), &settings, true, 0).unwrap();
    // Per cell: 2 records × 10 groups of 10 scans (5 scans left over each), 2 × 5 photo groups.
    assert_eq!(a.scan_groups.len(), 3 * 20);
    assert_eq!(a.photo_groups.len(), 3 * 10);
    assert_eq!(a.photo_groups[1].photos.len(), 4);
    for g in &a.photo_groups {
        let r = &data.records[g.record];
        let yaw: Vec<f64> = g
            .photos
            .iter()
            .map(|&i| r.photo_yaw_rad[i].rem_euclid(std::f64::consts::TAU))
            .collect();
        assert!(yaw.windows(2).all(|w| w[0] < w[1]), "heading order {yaw:?}");
        let mut idx = g.photos.clone();
        idx.sort_unstable();
        assert!(
            idx.windows(2).all(|w| w[1] - w[0] == 5),
            "spread evenly {idx:?}"
        );
    }
    let per_cell = |v: &[wivi_localizer::train::association::Sample], c| {
        v.iter().filter(|s| s.cell == c).count()
    };
    for c in 0..3 {
        // 16 × 8 training pairs available, 30 drawn; 4 × 2 validation pairs, all 8 taken.
        assert_eq!((per_cell(&a.train, c), per_cell(&a.val, c)), (30, 8));
    }
    let rows = |s: &wivi_localizer::train::association::Sample| {
        let g = a.scan_groups[s.scans];
        (g.start..g.start + 10).map(move |r| (g.record, r))
    };
    let photos = |s: &wivi_localizer::train::association::Sample| {
        let g = &a.photo_groups[s.photos.unwrap()];
        g.photos.iter().map(|&p| (g.record, p)).collect::<Vec<_>>()
    };
    let train_rows: HashSet<_> = a.train.iter().flat_map(rows).collect();
    let train_photos: HashSet<_> = a.train.iter().flat_map(photos).collect();
    for s in a.train.iter().chain(&a.val) {
        assert_eq!(
            data.records[a.scan_groups[s.scans].record].cell,
            Some(s.cell)
        );
        assert_eq!(
            data.records[a.photo_groups[s.photos.unwrap()].record].cell,
            Some(s.cell)
        );
    }
    for s in &a.val {
        assert!(rows(s).all(|r| !train_rows.contains(&r)));
        assert!(photos(s).iter().all(|p| !train_photos.contains(p)));
    }
    // The held-out photo groups are spread around each ring, not a block of headings: in
    // every record the trained groups (by their first photo, 5 groups per 90°) leave no gap
    // wider than 2 groups around the ring, so every heading sector is trained.
    let trained_groups: HashSet<usize> = a.train.iter().map(|s| s.photos.unwrap()).collect();
    for r in 0..data.records.len() {
        let mut starts: Vec<usize> = trained_groups
            .iter()
            .map(|&g| &a.photo_groups[g])
            .filter(|g| g.record == r)
            .map(|g| *g.photos.iter().min().unwrap())
            .collect();
        starts.sort_unstable();
        let widest = starts
            .windows(2)
            .map(|w| w[1] - w[0])
            .chain([starts[0] + 5 - starts[starts.len() - 1]])
            .max()
            .unwrap();
        assert!(widest <= 2, "record {r}: trained groups {starts:?}");
    }
    // Distinct pairs, and the same draw from the same seed.
    let pairs: HashSet<_> = a.train.iter().map(|s| (s.scans, s.photos)).collect();
    assert_eq!(pairs.len(), a.train.len());
    assert_eq!(
        associate(&data, Path::new("s"), &settings, true, 0)
            .unwrap()
            .train,
        a.train
    );
}

#[test]
fn a_model_keeps_the_most_heard_aps_beyond_max_aps() {
    let data = synthetic::dataset(&wifi_survey());
    let heard = |j: usize| {
        data.records
            .iter()
            .flat_map(|r| r.rssi.values.chunks_exact(20).map(move |row| row[j]))
            .filter(|&v| v != data.manifest.not_heard)
            .count()
    };
    let settings = TrainSettings {
        max_aps: 6,
        ..quick(true)
    };
    let p = plan(&data, Path::new("s"), &settings).unwrap();
    assert_eq!(p.config.k, 6);
    assert!(p.columns.windows(2).all(|w| w[0] < w[1]), "survey order");
    let least_kept = p.columns.iter().map(|&j| heard(j)).min().unwrap();
    let most_dropped = (0..20)
        .filter(|j| !p.columns.contains(j))
        .map(heard)
        .max()
        .unwrap();
    assert!(least_kept >= most_dropped, "{least_kept} < {most_dropped}");
    assert_eq!(p.config.aps[0], data.manifest.aps[p.columns[0]]);
    // WiFi-only: side max(M, K) = 10, raised to LeNet's smallest, 16.
    assert_eq!(p.config.input_side, 16);
    assert_eq!(
        plan(&data, Path::new("s"), &quick(true))
            .unwrap()
            .config
            .input_side,
        20
    );
}

#[test]
fn data_that_cannot_be_trained_on_is_refused_in_one_sentence() {
    let dir = Path::new("data/survey");
    let err =
        |d: &Dataset, s: &TrainSettings| train(d, dir, s, &mut silent).unwrap_err().to_string();
    let wifi = synthetic::dataset(&wifi_survey());
    let e = err(&wifi, &quick(false));
    assert!(
        e.contains("data/survey/manifest.json: image: is null: this dataset has no photos"),
        "{e}"
    );

    let mut d = wifi.clone();
    d.records[2].cell = None;
    let e = err(&d, &quick(true));
    assert!(e.contains("records.json: records[2].cell: is null"), "{e}");

    let short = synthetic::dataset(&Synth {
        scans: 7,
        ..wifi_survey()
    });
    let e = err(&short, &quick(true));
    assert!(
        e.contains("cell 0 (\"P000\") has no 10 consecutive scans"),
        "{e}"
    );
    assert!(e.contains("7 scans at most"), "{e}");

    let few = synthetic::dataset(&Synth {
        photos: 3,
        ..visual_survey()
    });
    let e = err(&few, &quick(false));
    assert!(
        e.contains("has no record with the 4 photos a query needs"),
        "{e}"
    );
}

#[test]
fn settings_out_of_range_are_refused_before_training_naming_the_field() {
    let data = synthetic::dataset(&wifi_survey());
    for (edit, field) in [
        (
            (|s: &mut TrainSettings| s.learning_rate = f64::NAN) as fn(&mut TrainSettings),
            "training.learning_rate",
        ),
        (
            |s| s.wifi_augment.ap_vanish_max = -0.1,
            "training.ap_vanish_max",
        ),
        (|s| s.photo_augment.noise = f64::INFINITY, "training.noise"),
        (|s| s.val_fraction = 1.0, "training.val_fraction"),
        (
            |s| s.photo_order_from_deg = f64::NAN,
            "training.photo_order_from_deg",
        ),
        (|s| s.label_spread_m = -1.0, "training.label_spread_m"),
        (|s| s.label_spread_m = f64::NAN, "training.label_spread_m"),
        (|s| s.label_spread_m = 50.0, "training.label_spread_m"),
        (|s| s.visual_members = 0, "training.visual_members"),
        (|s| s.visual_members = 9, "training.visual_members"),
        (|s| s.wifi_members = 0, "training.wifi_members"),
        (|s| s.wifi_members = 9, "training.wifi_members"),
    ] {
        let mut s = quick(true);
        edit(&mut s);
        let e = train(&data, Path::new("survey"), &s, &mut silent)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("survey: ") && e.contains(field), "{e}");
    }
}

/// Smallest entropy of a row of the soft targets of σ `spread_m` over cells `spacing_m` apart
/// on a line of `n`, in nats: any cross-entropy against them is at least this.
fn least_target_entropy(n: usize, spacing_m: f64, spread_m: f64) -> f64 {
    (0..n)
        .map(|c| {
            let w: Vec<f64> = (0..n)
                .map(|j| {
                    let d = (c as f64 - j as f64) * spacing_m;
                    (-d * d / (2.0 * spread_m * spread_m)).exp()
                })
                .collect();
            let sum: f64 = w.iter().sum();
            -w.iter().map(|&x| x / sum * (x / sum).ln()).sum::<f64>()
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn a_cosine_schedule_anneals_the_rate_after_the_same_warm_up_and_a_constant_one_keeps_it() {
    let data = synthetic::dataset(&line_survey());
    let run = |schedule| {
        let s = TrainSettings {
            lr_schedule: schedule,
            warmup_epochs: 1,
            ..line_settings(Recipe::Robust, 0.0)
        };
        let mut epochs = Vec::new();
        let model = train(&data, Path::new("s"), &s, &mut |p| {
            // The first f_w's epochs (the robust recipe trains two).
            if let Progress::Epoch(e) = p {
                if e.member == 0 {
                    epochs.push(e.clone());
                }
            }
        })
        .unwrap();
        assert_eq!(model.config.training.lr_schedule, schedule);
        (epochs, s.learning_rate)
    };
    let ((constant, rate), (cosine, _)) = (run(LrSchedule::Constant), run(LrSchedule::Cosine));
    // The warm-up epoch is the same training: same loss, same held-out figures.
    let figures = |e: &EpochReport| (e.train_loss, e.val_loss, e.val_error_m, e.learning_rate);
    assert_eq!(figures(&constant[0]), figures(&cosine[0]));
    assert!(constant.iter().all(|e| e.learning_rate == rate));
    let lr: Vec<f64> = cosine.iter().map(|e| e.learning_rate).collect();
    assert!(lr.windows(2).all(|w| w[1] < w[0]), "{lr:?}");
    if cosine.len() == 12 {
        assert!(lr[11] < 0.01 * rate, "{lr:?}");
    }
    // Past the warm-up the two trainings part.
    assert_ne!(constant[2].train_loss, cosine[2].train_loss);
}

#[test]
fn soft_targets_are_what_the_networks_are_trained_toward() {
    let survey = line_survey();
    let data = synthetic::dataset(&survey);
    let last_loss = |spread_m| {
        let s = line_settings(Recipe::Paper, spread_m);
        let mut loss = f64::NAN;
        let model = train(&data, Path::new("s"), &s, &mut |p| {
            if let Progress::Epoch(e) = p {
                loss = e.train_loss;
            }
        })
        .unwrap();
        assert_eq!(model.config.training.label_spread_m, spread_m);
        loss
    };
    // Cells 2 m apart (synthetic::dataset): at σ = 2 m every target row holds at least this
    // much entropy, which one-hot training (unperturbed samples) goes well below.
    let floor = least_target_entropy(survey.cells, 2.0, 2.0);
    let (one_hot, soft) = (last_loss(0.0), last_loss(2.0));
    assert!(
        one_hot < floor,
        "one-hot training loss {one_hot} vs {floor}"
    );
    assert!(
        soft >= floor,
        "soft training loss {soft} below the targets' entropy {floor}"
    );
}
