//! The paper's WiFi network `f_w` on real data: trained on the UJI long-term data's month 01
//! training sets, tested on the test sets of months 01 and 04 (the paper's "three months
//! later" on real radio), beside k-NN. Slow (minutes of training on 2 cores), hence ignored:
//!
//! `cargo test --release -p wivi-localizer --test uji_network -- --ignored --nocapture`
//!
//! Settings (see [`settings`]): one scan per query (M = 1, like the README's k-NN figure),
//! each AP standardized with its survey mean and deviation (with M = 1, per-query
//! standardization would leave nothing: every column of a 1×K matrix is constant), the 58
//! APs heard in the most survey scans (the paper's K = 58; 128 did worse with these
//! statistics and trains 6 times slower: BENCHMARKS.md), input side K. Errors are 2-D,
//! floors apart, as in the README's figure. The data: `$WIVI_UJI_DIR`, or else
//! `shared/data/uji-longterm` beside the repository root; the test fails without it.
//!
//! The settings chosen for this data on months 02 and 03 (BENCHMARKS.md, "Stop 20" and
//! "Stop 24"; about 30–50 minutes): `WIVI_UJI_STANDARDIZE=pooled WIVI_UJI_MAX_APS=128
//! WIVI_UJI_WIFI_MEMBERS=3 WIVI_UJI_AP_MOVE=0` (moved APs, in the robust recipe since stop
//! 23, did not help `wifi` there), and `WIVI_UJI_MONTHS=1,2,3,4` to see the months they were
//! chosen on.
//!
//! `WIVI_UJI_SAVE=DIR` writes the trained model to DIR; `WIVI_UJI_LOAD=DIR` evaluates the
//! model in DIR instead of training one (one to three minutes instead of half an hour, for
//! trying what is done with a model's output, such as [`tta`]). `WIVI_UJI_LOAD=DIR,DIR…`
//! pools saved models into one ensemble: `p_w` is the mean over all their `f_w` members
//! (each model's mean weighted by its member count), so two models trained with other
//! seeds give the ensemble of a larger `WIVI_UJI_WIFI_MEMBERS` without training it again.

use std::path::Path;
use std::time::Instant;
use wivi_dataset::Record;
use wivi_localizer::evaluation::{evaluate, format_table, EvaluationInput};
use wivi_localizer::features::Standardize;
use wivi_localizer::import::uji::{self, Split, UjiOptions};
use wivi_localizer::likelihood::Likelihoods;
use wivi_localizer::methods::{parse, Fingerprints};
use wivi_localizer::model::{Model, Predictor};
use wivi_localizer::train::augment::{perturb_wifi, sample_key, SampleRng};
use wivi_localizer::train::recipe::WifiAugment;
use wivi_localizer::train::{train, Progress, Recipe, TrainSettings};

/// The value of the environment variable `name`, if it is set and parses.
fn env<T: std::str::FromStr>(name: &str) -> Option<T> {
    std::env::var(name).ok().and_then(|v| v.parse().ok())
}

/// `WIVI_UJI_M`: scans per query M for training and for the test queries (default 1).
fn scans_per_query_override() -> Option<usize> {
    env("WIVI_UJI_M")
}

/// `WIVI_UJI_MONTHS`: the months whose test sets are evaluated, comma-separated (default
/// `1,4`; months 02 and 03 are where settings are chosen, 04 is reported).
fn test_months() -> Vec<u32> {
    std::env::var("WIVI_UJI_MONTHS")
        .ok()
        .map(|v| v.split(',').filter_map(|m| m.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![1, 4])
}

/// The training settings of this evaluation: the default (robust) recipe; for experiments
/// `WIVI_UJI_RECIPE=paper` the paper's, `WIVI_UJI_AP_VANISH` and `WIVI_UJI_AP_MOVE` the
/// largest shares of vanished and moved APs, `WIVI_UJI_MAX_APS` and `WIVI_UJI_SIDE` the AP
/// count and input side,
/// `WIVI_UJI_STANDARDIZE=per-query` or `pooled` the standardization (default: survey statistics),
/// `WIVI_UJI_M` the scans per query, `WIVI_UJI_SPREAD` the label spread,
/// `WIVI_UJI_PATIENCE`, `WIVI_UJI_EPOCHS`, `WIVI_UJI_SEED`, `WIVI_UJI_WIFI_MEMBERS`,
/// `WIVI_UJI_MEMBER_FOLDS` (`true`: each member holds out its own fold) and `WIVI_UJI_VAL`
/// the share of each point's scan groups held out.
fn settings() -> TrainSettings {
    let recipe = match std::env::var("WIVI_UJI_RECIPE").as_deref() {
        Ok("paper") => Recipe::Paper,
        _ => Recipe::Robust,
    };
    let mut s = TrainSettings {
        wifi_only: true,
        scans_per_query: 1,
        // The paper's K (section "Experiment platform").
        max_aps: 58,
        ..TrainSettings::for_recipe(recipe)
    };
    if let Some(v) = env("WIVI_UJI_AP_VANISH") {
        s.wifi_augment.ap_vanish_max = v;
    }
    if let Some(v) = env("WIVI_UJI_AP_MOVE") {
        s.wifi_augment.ap_move_max = v;
    }
    if let Some(v) = env("WIVI_UJI_SPREAD") {
        s.label_spread_m = v;
    }
    if let Some(v) = env("WIVI_UJI_PATIENCE") {
        s.patience = v;
    }
    if let Some(v) = env("WIVI_UJI_EPOCHS") {
        s.epochs = v;
    }
    if let Some(v) = env("WIVI_UJI_SEED") {
        s.seed = v;
    }
    if let Some(v) = env("WIVI_UJI_WIFI_MEMBERS") {
        s.wifi_members = v;
    }
    if let Some(v) = env("WIVI_UJI_MEMBER_FOLDS") {
        s.member_folds = v;
    }
    if let Some(v) = env("WIVI_UJI_VAL") {
        s.val_fraction = v;
    }
    s.features.standardize = match std::env::var("WIVI_UJI_STANDARDIZE").as_deref() {
        Ok("per-query") => Standardize::PerQuery,
        Ok("pooled") => Standardize::Pooled,
        _ => Standardize::Survey,
    };
    if let Some(n) = env("WIVI_UJI_MAX_APS") {
        s.max_aps = n;
    }
    if let Some(m) = scans_per_query_override() {
        s.scans_per_query = m;
    }
    if let Some(n) = env("WIVI_UJI_SIDE") {
        s.input_side = Some(n);
    }
    s
}

/// `WIVI_UJI_TTA=R[,S[,O]]`, test-time augmentation: each query's `p_w` is the mean over
/// itself and R − 1 copies perturbed by the training's WiFi augmentation
/// ([`perturb_wifi`]: vanished APs, per-AP offsets, scan noise, misses; no moves), with its
/// largest vanished share and offset σ set to S and O dB when given. Tried at stop 25 and not
/// taken (BENCHMARKS.md).
fn tta(s: &TrainSettings) -> Option<(usize, WifiAugment)> {
    let v = std::env::var("WIVI_UJI_TTA").ok()?;
    let mut it = v.split(',').map(|x| x.trim().parse::<f64>().ok());
    let copies = it.next()?? as usize;
    let mut a = s.wifi_augment;
    if let Some(share) = it.next().flatten() {
        a.ap_vanish_max = share;
    }
    if let Some(offset) = it.next().flatten() {
        a.ap_offset_db = offset;
    }
    Some((copies, a))
}

/// The likelihoods of [`tta`]; copy c of record i draws from `sample_key(seed, 0, c, i)`.
fn predict_augmented(
    predictor: &Predictor<'_>,
    records: &[Record],
    (copies, augment): (usize, WifiAugment),
    s: &TrainSettings,
    not_heard: i16,
) -> Vec<Likelihoods> {
    let mut out = predictor.predict_all(records).unwrap();
    for c in 1..copies {
        let copy: Vec<Record> = records
            .iter()
            .map(|r| {
                let mut rng = SampleRng::new(sample_key(s.seed, 0, c as u64, r.id as u64));
                let mut r = r.clone();
                let (k, floor) = (r.rssi.k, s.features.floor_dbm);
                perturb_wifi(&mut r.rssi.values, k, not_heard, floor, &augment, &mut rng);
                r
            })
            .collect();
        for (o, l) in out.iter_mut().zip(predictor.predict_all(&copy).unwrap()) {
            o.p_w.iter_mut().zip(&l.p_w).for_each(|(a, b)| *a += b);
        }
    }
    for o in &mut out {
        o.p_w.iter_mut().for_each(|a| *a /= copies as f32);
    }
    out
}

/// Prints each epoch's figures.
fn report(p: &Progress) {
    if let Progress::Epoch(e) = p {
        eprintln!(
            "epoch {}/{}: train loss {:.3} acc {:.3}, val loss {:.3} acc {:.3}{} ({:.0} samples/s)",
            e.epoch,
            e.epochs,
            e.train_loss,
            e.train_accuracy,
            e.val_loss.unwrap_or(f64::NAN),
            e.val_accuracy.unwrap_or(f64::NAN),
            if e.best { " *" } else { "" },
            e.samples_per_s
        );
    }
}

#[test]
#[ignore = "trains a network on the real UJI data: minutes"]
fn the_wifi_network_on_uji_months_01_and_04() {
    let root = wivi_test_support::require_uji_dir();
    let m = scans_per_query_override().unwrap_or(1);
    let opts = |month, split| UjiOptions {
        month,
        split,
        scans_per_query: m,
    };
    let survey = uji::import(&root, &opts(1, Split::Train)).unwrap();
    let s = settings();
    let started = Instant::now();
    let load = std::env::var("WIVI_UJI_LOAD").ok();
    let mut models: Vec<Model> = match &load {
        Some(dirs) => dirs
            .split(',')
            .map(|dir| Model::load(Path::new(dir.trim())).unwrap())
            .collect(),
        None => vec![train(&survey, Path::new("uji month 01"), &s, &mut report).unwrap()],
    };
    let extra = models.split_off(1);
    let mut model = models.pop().unwrap();
    for other in &extra {
        assert_eq!(
            (&other.config.aps, &other.config.cells),
            (&model.config.aps, &model.config.cells),
            "models pooled by WIVI_UJI_LOAD must share their APs and cells"
        );
    }
    if let (None, Ok(dir)) = (&load, std::env::var("WIVI_UJI_SAVE")) {
        model.save(Path::new(&dir)).unwrap();
    }
    eprintln!(
        "f_w trained or loaded in {:.0} s: K = {} APs, input side {}, N = {} cells",
        started.elapsed().as_secs_f64(),
        model.config.k,
        model.config.input_side,
        model.config.n_cells
    );
    eprintln!("{} recipe: {:?}", s.recipe, model.config.networks[0].result);
    let fp = Fingerprints::new(&survey, -105.0);
    let methods: Vec<_> = ["wifi", "wifi_mean", "knn", "knn_scans"]
        .iter()
        .map(|n| parse(n).unwrap())
        .collect();
    let mut wifi_rmse_m = Vec::new();
    let augment = tta(&s);
    for month in test_months() {
        let queries = uji::import(&root, &opts(month, Split::Test)).unwrap();
        // p_w of every pooled model, weighted by its member count: the mean over all members.
        let mut likelihoods: Option<Vec<Likelihoods>> = None;
        let mut members = 0.0;
        for m in std::iter::once(&model).chain(&extra) {
            let predictor = m.bind(&queries.manifest, Path::new("uji test")).unwrap();
            let p = match augment {
                Some(t) => predict_augmented(
                    &predictor,
                    &queries.records,
                    t,
                    &s,
                    queries.manifest.not_heard,
                ),
                None => predictor.predict_all(&queries.records).unwrap(),
            };
            let w = m.config.training.wifi_members as f32;
            members += w;
            match &mut likelihoods {
                None => likelihoods = Some(p),
                Some(mean) => {
                    for (l, o) in mean.iter_mut().zip(&p) {
                        l.p_w
                            .iter_mut()
                            .zip(&o.p_w)
                            .for_each(|(a, b)| *a += w / members * (b - *a));
                    }
                }
            }
        }
        let likelihoods = likelihoods.unwrap();
        let e = evaluate(
            EvaluationInput {
                queries: &queries,
                cells: &model.config.cells,
                likelihoods: Some(&likelihoods),
                fingerprints: Some(&fp),
                photos: None,
            },
            &methods,
        )
        .unwrap();
        eprintln!(
            "month {month:02} (k-NN with not-detected at -105 dBm):\n{}",
            format_table(&e)
        );
        wifi_rmse_m.push(e.methods[0].summary.rmse_m);
    }
    // With the default settings, far better than a guess: the reference points span
    // 8.8 m × 12.5 m, and a constant guess at their centroid has an RMSE of 5.3 m on month
    // 04's test points. (Per-query standardization does worse: BENCHMARKS.md.)
    if s.features.standardize != Standardize::PerQuery {
        for rmse in wifi_rmse_m {
            assert!(rmse.is_finite() && rmse < 4.0, "wifi RMSE {rmse} m");
        }
    }
}
