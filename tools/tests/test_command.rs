//! `wivi test` on small synthetic datasets: with a visual model every method runs and
//! `metrics.json` lists them all; a WiFi-only model gets the WiFi methods; bad inputs are
//! refused in one sentence.

use std::path::{Path, PathBuf};
use wivi::cmd::test::{evaluate_args, TestArgs};
use wivi_localizer::dataset::DatasetKind;
use wivi_localizer::methods::default_methods;
use wivi_localizer::model::Model;
use wivi_localizer::train::{plan, TrainSettings};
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
        per_cell: 2,
        ..survey()
    }
}

/// Writes a survey, a query dataset and an untrained model (seeded weights) under `root`;
/// returns their directories.
fn fixtures(root: &Path, wifi_only: bool) -> (PathBuf, PathBuf, PathBuf) {
    let s = synthetic::dataset(&survey());
    let q = synthetic::dataset(&query());
    let (sd, qd, md) = (root.join("survey"), root.join("query"), root.join("model"));
    s.write(&sd).unwrap();
    q.write(&qd).unwrap();
    let settings = TrainSettings {
        wifi_only,
        ..TrainSettings::default()
    };
    let config = plan(&s, &sd, &settings).unwrap().config;
    let mut model = Model::untrained(config, 3).unwrap();
    model.save(&md).unwrap();
    (sd, qd, md)
}

fn args(root: &Path, model: Option<PathBuf>, data: PathBuf, survey: Option<PathBuf>) -> TestArgs {
    TestArgs {
        model,
        data,
        out: root.join("report"),
        survey,
        methods: vec![],
        knn_floor_dbm: -100.0,
        survey_as_queries: false,
    }
}

#[test]
fn a_visual_model_and_a_survey_run_every_method_into_metrics_json() {
    let tmp = tempfile::tempdir().unwrap();
    let (sd, qd, md) = fixtures(tmp.path(), false);
    let out = evaluate_args(&args(tmp.path(), Some(md), qd, Some(sd))).unwrap();
    let all = default_methods(wivi_localizer::methods::Available {
        model: true,
        vision: true,
        survey: true,
        photos: true,
    });
    assert_eq!(out.evaluation.methods.len(), all.len());
    assert_eq!(out.metrics.n_test, 6);
    let text = std::fs::read_to_string(tmp.path().join("report/metrics.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    for m in &all {
        let rmse = json["methods"][&m.name]["rmse_m"].as_f64().unwrap();
        assert!(rmse.is_finite() && rmse >= 0.0, "{}", m.name);
    }
    // The model is untrained, but k-NN over single scans of well-separated synthetic cells
    // finds every query's cell.
    assert_eq!(json["methods"]["knn_scans"]["under_1m"], 1.0);
    assert!(tmp.path().join("report/estimates.json").exists());
}

#[test]
fn a_wifi_only_model_gets_the_wifi_methods_only() {
    let tmp = tempfile::tempdir().unwrap();
    let (_, qd, md) = fixtures(tmp.path(), true);
    let out = evaluate_args(&args(tmp.path(), Some(md.clone()), qd.clone(), None)).unwrap();
    let names: Vec<&str> = out
        .evaluation
        .methods
        .iter()
        .map(|m| m.name.as_str())
        .collect();
    assert_eq!(names, vec!["wifi", "wifi_mean"]);
    // A k-NN floor that is not an RSSI level is refused before anything is read.
    for bad in [f64::NAN, 5.0, -1e6] {
        let mut a = args(tmp.path(), Some(md.clone()), qd.clone(), None);
        a.knn_floor_dbm = bad;
        let e = wivi::one_sentence(&evaluate_args(&a).unwrap_err());
        assert!(e.contains("--knn-floor-dbm must be a level"), "{e}");
    }
    // Asking for a visual method with it is refused in one sentence.
    let mut a = args(tmp.path(), Some(md), qd.clone(), None);
    a.methods = vec!["double_layer".into()];
    let e = wivi::one_sentence(&evaluate_args(&a).unwrap_err());
    assert!(e.contains("double_layer") && e.contains("WiFi-only"), "{e}");
    // Neither a model nor a survey: nothing to evaluate.
    let e = wivi::one_sentence(&evaluate_args(&args(tmp.path(), None, qd, None)).unwrap_err());
    assert!(e.contains("nothing to evaluate"), "{e}");
    // A missing query dataset names its directory.
    let missing = tmp.path().join("nowhere");
    let e = wivi::one_sentence(&evaluate_args(&args(tmp.path(), None, missing, None)).unwrap_err());
    assert!(e.contains("nowhere") && e.contains("query dataset"), "{e}");
}

#[test]
fn a_survey_as_queries_or_a_query_dataset_as_survey_is_refused_naming_the_kind() {
    let tmp = tempfile::tempdir().unwrap();
    let (sd, qd, md) = fixtures(tmp.path(), true);
    // The survey given as the queries: figures on the training data, unless asked for.
    let a = args(tmp.path(), Some(md.clone()), sd.clone(), None);
    let e = wivi::one_sentence(&evaluate_args(&a).unwrap_err());
    assert_eq!(
        e,
        format!(
            "{}: kind: is \"survey\": wivi test localizes the records of a query dataset (kind \
             \"query\"); give --survey-as-queries to evaluate on a survey's own records",
            sd.join("manifest.json").display()
        )
    );
    let asked = TestArgs {
        survey_as_queries: true,
        ..a
    };
    assert_eq!(evaluate_args(&asked).unwrap().metrics.n_test, 3);
    // A query dataset given as the survey.
    let a = args(tmp.path(), None, qd.clone(), Some(qd.clone()));
    let e = wivi::one_sentence(&evaluate_args(&a).unwrap_err());
    assert!(
        e.starts_with(&format!(
            "{}: kind: is \"query\": --survey takes a survey dataset",
            qd.join("manifest.json").display()
        )),
        "{e}"
    );
}

#[test]
fn knn_refuses_queries_of_another_building_in_the_sentence_a_model_uses() {
    let tmp = tempfile::tempdir().unwrap();
    let (sd, _, md) = fixtures(tmp.path(), true);
    // The same queries with every AP renamed: no AP in common with the survey.
    let mut renamed = synthetic::dataset(&query());
    for ap in &mut renamed.manifest.aps {
        ap.push('x');
    }
    let rd = tmp.path().join("renamed");
    renamed.write(&rd).unwrap();
    let knn = wivi::one_sentence(
        &evaluate_args(&args(tmp.path(), None, rd.clone(), Some(sd.clone()))).unwrap_err(),
    );
    let model = wivi::one_sentence(
        &evaluate_args(&args(tmp.path(), Some(md), rd.clone(), None)).unwrap_err(),
    );
    let what = |noun: &str| {
        format!(
            "cannot be used on {}: none of the dataset's K = 12 APs is among the {noun}'s K = 12 \
             (different building, or APs named differently)",
            rd.display()
        )
    };
    assert_eq!(
        knn,
        format!("{}: {}", sd.join("manifest.json").display(), what("survey"))
    );
    assert!(model.ends_with(&what("model")), "{model}");
    // Another building's cells.
    let other = synthetic::dataset(&Synth {
        cells: 4,
        ..query()
    });
    let od = tmp.path().join("other");
    other.write(&od).unwrap();
    let e = wivi::one_sentence(
        &evaluate_args(&args(tmp.path(), None, od.clone(), Some(sd.clone()))).unwrap_err(),
    );
    assert!(
        e.ends_with(
            "the survey has N = 3 cells and the dataset has N = 4; k-NN localizes only over \
             the survey's cells"
        ),
        "{e}"
    );
    assert!(!tmp.path().join("report").exists(), "a report was written");
}

/// `DIR/likelihoods.json`, read back.
fn likelihoods(dir: &Path) -> wivi_localizer::evaluation::LikelihoodsFile {
    serde_json::from_slice(&std::fs::read(dir.join("likelihoods.json")).unwrap()).unwrap()
}

#[test]
fn likelihoods_json_holds_each_querys_vectors_and_final_gives_double_layers_cell() {
    let tmp = tempfile::tempdir().unwrap();
    let (sd, qd, md) = fixtures(tmp.path(), false);
    let out = evaluate_args(&args(tmp.path(), Some(md), qd.clone(), Some(sd.clone()))).unwrap();
    let report = tmp.path().join("report");
    let l = likelihoods(&report);
    assert_eq!(Some(&l), out.likelihoods.as_ref());
    assert_eq!(l.problem(), None);
    assert_eq!(l.vectors, ["p_w", "p_v", "p_wv", "p_wvm", "final"]);
    assert_eq!(l.cells.len(), 3);
    let est = &out.estimates;
    assert_eq!(l.queries.len(), est.n_test);
    let dl = &est.methods["double_layer"];
    let hadamard = &est.methods["hadamard"];
    for (i, q) in l.queries.iter().enumerate() {
        assert_eq!(q.record, est.truth.record_id[i]);
        for name in wivi_localizer::evaluation::VECTORS {
            let v = q.vector(name).unwrap();
            assert_eq!(v.len(), 3, "{name}");
            let sum: f64 = v.iter().map(|&p| p as f64).sum();
            assert!((sum - 1.0).abs() < 1e-5, "query {i}: {name} sums to {sum}");
        }
        let argmax = |name: &str| wivi_localizer::fusion::argmax(q.vector(name).unwrap());
        assert_eq!(argmax("final"), dl.cell[i], "query {i}");
        assert_eq!(argmax("p_wvm"), hadamard.cell[i], "query {i}");
        assert_eq!(argmax("p_w"), est.methods["wifi"].cell[i], "query {i}");
    }
    // The same inputs give the same bytes.
    let bytes = std::fs::read(report.join("likelihoods.json")).unwrap();
    let again = tmp.path().join("again");
    let a = TestArgs {
        out: again.clone(),
        ..args(tmp.path(), Some(tmp.path().join("model")), qd.clone(), None)
    };
    evaluate_args(&a).unwrap();
    assert!(std::fs::read(again.join("likelihoods.json")).unwrap() == bytes);
    // k-NN alone into the same directory: no likelihoods, and the old file is gone with the
    // estimates it went with.
    let knn_only = args(tmp.path(), None, qd, Some(sd));
    assert!(evaluate_args(&knn_only).unwrap().likelihoods.is_none());
    assert!(report.join("estimates.json").exists());
    assert!(!report.join("likelihoods.json").exists());
}

#[test]
fn a_wifi_only_model_stores_p_w_and_nulls() {
    let tmp = tempfile::tempdir().unwrap();
    let (_, qd, md) = fixtures(tmp.path(), true);
    evaluate_args(&args(tmp.path(), Some(md), qd, None)).unwrap();
    let l = likelihoods(&tmp.path().join("report"));
    assert_eq!(l.problem(), None);
    assert_eq!(l.queries.len(), 6);
    for q in &l.queries {
        assert_eq!(q.p_w.len(), 3);
        assert!(q.p_v.is_none() && q.p_wv.is_none() && q.p_wvm.is_none() && q.final_.is_none());
    }
    let text = std::fs::read_to_string(tmp.path().join("report/likelihoods.json")).unwrap();
    assert!(text.contains("\"p_v\":null") && text.contains("\"final\":null"));
}
