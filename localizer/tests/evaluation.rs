//! Every method run on a small query dataset with hand-made likelihoods and a hand-made
//! survey; `metrics.json` and `estimates.json` in the end-to-end issue's schema.

use wivi_localizer::dataset::*;
use wivi_localizer::evaluation::{
    evaluate, format_table, write_report, EstimatesFile, EvaluationInput, MetricsFile,
};
use wivi_localizer::methods::{
    default_methods, parse, Available, Fingerprints, NamedMethod, PhotoIndex,
};
use wivi_localizer::Likelihoods;

/// Five cells on a line, 1 m apart: x = 0..4, y = 0.
fn cells() -> Vec<Cell> {
    (0..5)
        .map(|i| Cell {
            id: format!("P{i}"),
            x_m: i as f64,
            y_m: 0.0,
            area: Some("ground".into()),
        })
        .collect()
}

fn manifest(kind: DatasetKind, records: usize) -> Manifest {
    Manifest {
        schema_version: SCHEMA_VERSION,
        kind,
        aps: vec!["ap-a".into(), "ap-b".into()],
        not_heard: DEFAULT_NOT_HEARD,
        image: None,
        cells: cells(),
        frame: Frame {
            name: "scene".into(),
            units: "m".into(),
            description: String::new(),
        },
        provenance: Provenance {
            source: "test".into(),
            scenario: "line".into(),
            seed: Some(11),
            wivi_version: "0".into(),
            ..Default::default()
        },
        records,
    }
}

fn record(id: usize, x_m: f64, cell: Option<usize>, rows: &[[i16; 2]], t_s: f64) -> Record {
    Record {
        id,
        cell,
        pose: Pose {
            x_m,
            y_m: 0.0,
            yaw_rad: 0.0,
            t_s,
        },
        rssi: RssiMatrix {
            rows: rows.len(),
            k: 2,
            values: rows.iter().flatten().copied().collect(),
        },
        scan_t_s: (0..rows.len()).map(|i| t_s + i as f64).collect(),
        photos: None,
        photo_yaw_rad: vec![],
        photo_t_s: vec![],
    }
}

/// Three queries, truly at x = 1, 2 and 3.6.
fn queries() -> Dataset {
    let records = vec![
        record(0, 1.0, Some(1), &[[-40, -80]], 0.0),
        record(1, 2.0, Some(2), &[[-50, -70]], 5.0),
        record(2, 3.6, Some(4), &[[-70, -50], [-72, -48]], 10.0),
    ];
    Dataset {
        manifest: manifest(DatasetKind::Query, records.len()),
        records,
    }
}

fn v(p: [f32; 5]) -> Vec<f32> {
    p.to_vec()
}

/// Query 0: WiFi and the joint net right (cell 1), the camera fooled by a look-alike at
/// cell 4. Query 1: WiFi off by one (cell 3), camera and joint net right (cell 2). Query 2:
/// everything at cell 4.
fn likelihoods() -> Vec<Likelihoods> {
    let l = |w, vis, wv| Likelihoods {
        p_w: v(w),
        p_v: Some(v(vis)),
        p_wv: Some(v(wv)),
    };
    vec![
        l(
            [0.2, 0.5, 0.2, 0.05, 0.05],
            [0.05, 0.3, 0.05, 0.05, 0.55],
            [0.1, 0.6, 0.1, 0.1, 0.1],
        ),
        l(
            [0.05, 0.1, 0.35, 0.4, 0.1],
            [0.05, 0.05, 0.8, 0.05, 0.05],
            [0.1, 0.1, 0.5, 0.2, 0.1],
        ),
        l(
            [0.0, 0.0, 0.1, 0.2, 0.7],
            [0.0, 0.0, 0.0, 0.1, 0.9],
            [0.0, 0.0, 0.0, 0.2, 0.8],
        ),
    ]
}

fn named(names: &[&str]) -> Vec<NamedMethod> {
    names.iter().map(|n| parse(n).unwrap()).collect()
}

#[test]
fn each_method_estimates_as_defined_and_fusion_beats_each_source() {
    let q = queries();
    let l = likelihoods();
    let cells = cells();
    let methods = named(&[
        "wifi",
        "visual",
        "first_layer",
        "hadamard",
        "double_layer",
        "distance_threshold_1m",
        "top_k_2",
        "probability_threshold_0.5",
        "tang",
        "double_layer_trajectory_3",
    ]);
    let e = evaluate(
        EvaluationInput {
            queries: &q,
            cells: &cells,
            likelihoods: Some(&l),
            fingerprints: None,
            photos: None,
        },
        &methods,
    )
    .unwrap();
    let xs = |name: &str| -> Vec<f64> {
        let m = e.methods.iter().find(|m| m.name == name).unwrap();
        m.estimates.iter().map(|x| x.position.x_m).collect()
    };
    assert_eq!(xs("wifi"), vec![1.0, 3.0, 4.0]);
    assert_eq!(xs("visual"), vec![4.0, 2.0, 4.0]);
    assert_eq!(xs("first_layer"), vec![1.0, 2.0, 4.0]);
    // p_wvm: query 0 → cell 1 (0.5·0.3·0.6 against 0.05·0.55·0.1); query 1 → cell 2.
    assert_eq!(xs("hadamard"), vec![1.0, 2.0, 4.0]);
    assert_eq!(xs("double_layer"), vec![1.0, 2.0, 4.0]);
    // Within 1 m of the WiFi estimate the camera picks cell 1 (q0) and cell 2 (q1).
    assert_eq!(xs("distance_threshold_1m"), vec![1.0, 2.0, 4.0]);
    // Top-2 WiFi cells: q0 {1, 0 or 2} → 1; q1 {3, 2} → 2.
    assert_eq!(xs("top_k_2"), vec![1.0, 2.0, 4.0]);
    // γ = 0.5: q0 {1} holds 0.5 → 1; q1 {3, 2} → 2; q2 {4} → 4.
    assert_eq!(xs("probability_threshold_0.5"), vec![1.0, 2.0, 4.0]);
    // Running median over hadamard positions 1, 2, 4 (gaps of 5 s, one trajectory).
    assert_eq!(xs("double_layer_trajectory_3"), vec![1.0, 1.5, 2.0]);
    // Tang q0: μ_w = 1.25, σ_w ≈ 0.99 → a disc of 1.99 m holds cells 0..3 → camera picks 1.
    assert_eq!(xs("tang")[0], 1.0);

    let rmse = |name: &str| {
        e.methods
            .iter()
            .find(|m| m.name == name)
            .unwrap()
            .summary
            .rmse_m
    };
    // Errors of double_layer: 0, 0, 0.4; of wifi: 0, 1, 0.4; of visual: 3, 0, 0.4.
    assert!((rmse("double_layer") - (0.16f64 / 3.0).sqrt()).abs() < 1e-12);
    assert!(rmse("double_layer") < rmse("wifi") && rmse("double_layer") < rmse("visual"));
    let table = format_table(&e);
    assert!(
        table.contains("double_layer") && table.contains("RMSE"),
        "{table}"
    );
    assert_eq!(e.methods[0].area_hit, Some(1.0));
}

#[test]
fn metrics_json_follows_the_end_to_end_schema() {
    let q = queries();
    let l = likelihoods();
    let cells = cells();
    let methods = default_methods(Available {
        model: true,
        vision: true,
        survey: false,
        photos: false,
    });
    let e = evaluate(
        EvaluationInput {
            queries: &q,
            cells: &cells,
            likelihoods: Some(&l),
            fingerprints: None,
            photos: None,
        },
        &methods,
    )
    .unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let metrics = MetricsFile::new("line", Some(11), &e);
    let ids = q.records.iter().map(|r| r.id).collect();
    write_report(tmp.path(), &metrics, &EstimatesFile::new(&e, ids)).unwrap();
    let text = std::fs::read_to_string(tmp.path().join("metrics.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(json["scenario"], "line");
    assert_eq!(json["seed"], 11);
    assert_eq!(json["n_test"], 3);
    let want = [
        "rmse_m", "mae_m", "std_m", "mean_m", "median_m", "p90_m", "max_m", "under_1m", "under_2m",
        "under_3m",
    ];
    let names = json["methods"].as_object().unwrap();
    for required in [
        "wifi",
        "visual",
        "first_layer",
        "hadamard",
        "double_layer",
        "distance_threshold",
        "probability_threshold",
        "top_k",
        "tang",
        "top_k_10",
    ] {
        let m = names[required].as_object().unwrap();
        let mut keys: Vec<&str> = m.keys().map(|k| k.as_str()).collect();
        keys.sort();
        let mut w = want.to_vec();
        w.sort();
        assert_eq!(keys, w, "{required}");
        assert!(m.values().all(|v| v.as_f64().unwrap().is_finite()));
    }
    assert_eq!(json["paper"]["comparison"]["double_layer"]["rmse_m"], 1.32);
    // It reads back (to the last digit or so: serde_json's default float parsing is not
    // exactly round-trip), and estimates.json carries per-query columns.
    let back: MetricsFile = serde_json::from_str(&text).unwrap();
    assert_eq!(back.methods.len(), metrics.methods.len());
    for (name, s) in &metrics.methods {
        assert!(
            (back.methods[name].rmse_m - s.rmse_m).abs() < 1e-12,
            "{name}"
        );
    }
    let est: EstimatesFile =
        serde_json::from_str(&std::fs::read_to_string(tmp.path().join("estimates.json")).unwrap())
            .unwrap();
    assert_eq!(est.truth.x_m, vec![1.0, 2.0, 3.6]);
    assert_eq!(est.methods["wifi"].x_m, vec![1.0, 3.0, 4.0]);
    assert_eq!(est.methods["wifi"].cdf_m.len(), 3);
    assert_eq!(est.order.len(), methods.len());
}

#[test]
fn a_wifi_only_model_runs_wifi_and_knn_and_refuses_visual_methods() {
    let q = queries();
    let cells = cells();
    let wifi_only: Vec<Likelihoods> = likelihoods()
        .into_iter()
        .map(|l| Likelihoods {
            p_v: None,
            p_wv: None,
            ..l
        })
        .collect();
    // A survey: cell 1 hears a strongly, cell 2 both alike, cell 4 b strongly.
    let survey_records = vec![
        record(0, 1.0, Some(1), &[[-40, -80], [-42, -82]], 0.0),
        record(1, 2.0, Some(2), &[[-50, -70]], 0.0),
        record(
            2,
            4.0,
            Some(4),
            &[[-70, -50], [DEFAULT_NOT_HEARD, -52]],
            0.0,
        ),
    ];
    let survey = Dataset {
        manifest: manifest(DatasetKind::Survey, 3),
        records: survey_records,
    };
    let fp = Fingerprints::new(&survey, -100.0);
    let input = EvaluationInput {
        queries: &q,
        cells: &cells,
        likelihoods: Some(&wifi_only),
        fingerprints: Some(&fp),
        photos: None,
    };
    let e = evaluate(
        input,
        &named(&["wifi", "knn_1", "knn_scans_1", "knn_2", "wifi_mean"]),
    )
    .unwrap();
    let xs = |i: usize| -> Vec<f64> {
        e.methods[i]
            .estimates
            .iter()
            .map(|x| x.position.x_m)
            .collect()
    };
    assert_eq!(xs(1), vec![1.0, 2.0, 4.0]);
    assert_eq!(xs(2), vec![1.0, 2.0, 4.0]);
    // Two nearest cell means for query 0 are cells 1 and 2: position 1.5.
    assert_eq!(xs(3)[0], 1.5);
    // The posterior mean of query 0: 0.5·1 + 0.2·2 + 0.05·3 + 0.05·4 = 1.25.
    assert!((xs(4)[0] - 1.25).abs() < 1e-6, "{}", xs(4)[0]);
    assert_eq!(e.methods[4].estimates[0].area.as_deref(), Some("ground"));
    let err = evaluate(input, &named(&["visual"]))
        .unwrap_err()
        .to_string();
    assert!(err.contains("visual") && err.contains("WiFi-only"), "{err}");
    let no_survey = EvaluationInput {
        fingerprints: None,
        photos: None,
        ..input
    };
    let err = evaluate(no_survey, &named(&["knn"]))
        .unwrap_err()
        .to_string();
    assert!(err.contains("--survey"), "{err}");
    // A likelihood vector of the wrong length is refused naming the query.
    let mut short = wifi_only.clone();
    short[1].p_w.pop();
    let bad = EvaluationInput {
        likelihoods: Some(&short),
        ..input
    };
    let err = evaluate(bad, &named(&["wifi"])).unwrap_err().to_string();
    assert!(
        err.contains("query 1: p_w has 4 values for 5 cells"),
        "{err}"
    );
}

/// A 16 × 16 photo of one colour.
fn flat(rgb: [u8; 3]) -> Vec<u8> {
    rgb.iter().copied().cycle().take(16 * 16 * 3).collect()
}

/// A record with `photos` (colour, heading in degrees) and one scan.
fn with_photos(id: usize, x_m: f64, cell: Option<usize>, photos: &[([u8; 3], f64)]) -> Record {
    let mut r = record(id, x_m, cell, &[[-50, -60]], 0.0);
    r.photos = Some(Photos {
        count: photos.len(),
        width: 16,
        height: 16,
        pixels: photos.iter().flat_map(|(c, _)| flat(*c)).collect(),
    });
    r.photo_yaw_rad = photos.iter().map(|(_, d)| d.to_radians()).collect();
    r.photo_t_s = vec![0.0; photos.len()];
    r
}

#[test]
fn visual_nn_compares_each_query_photo_with_the_survey_photo_of_the_nearest_heading() {
    let (red, blue, grey) = ([200, 20, 20], [20, 20, 200], [120, 120, 120]);
    let image = Some(ImageSpec {
        width: 16,
        height: 16,
        channels: 3,
    });
    // Cell 0 sees red to the east and blue to the west; cell 3 the other way round; cell 4
    // grey everywhere. Cells 1 and 2 have no photos.
    let survey = Dataset {
        manifest: Manifest {
            image,
            ..manifest(DatasetKind::Survey, 3)
        },
        records: vec![
            with_photos(0, 0.0, Some(0), &[(red, 0.0), (blue, 180.0)]),
            with_photos(1, 3.0, Some(3), &[(blue, 0.0), (red, 180.0)]),
            with_photos(2, 4.0, Some(4), &[(grey, 0.0), (grey, 180.0)]),
        ],
    };
    let index = PhotoIndex::new(&survey, 8).unwrap();
    // A query looking east at blue (heading 10°, nearest the survey's 0°) and west at red:
    // cell 3. The same colours with the headings swapped: cell 0. Nearly grey: cell 4.
    let queries = Dataset {
        manifest: Manifest {
            image,
            ..manifest(DatasetKind::Query, 3)
        },
        records: vec![
            with_photos(0, 3.0, Some(3), &[(blue, 10.0), (red, 170.0)]),
            with_photos(1, 0.2, Some(0), &[(red, -20.0), (blue, 200.0)]),
            with_photos(2, 4.0, Some(4), &[([110, 125, 120], 90.0)]),
        ],
    };
    let d = index.distances(&queries.records[0]).unwrap();
    assert_eq!((d[1], d[2]), (None, None));
    assert_eq!(d[3], Some(0.0));
    // 8 × 8 blocks × 3 channels × 2 photos, each value (180/255)² or 0 apart.
    let far = 2.0 * 64.0 * 2.0 * (180.0f64 / 255.0).powi(2);
    assert!((d[0].unwrap() - far).abs() < 1e-3, "{d:?}");
    let fp = Fingerprints::new(&survey, -100.0);
    let cells = cells();
    let e = evaluate(
        EvaluationInput {
            queries: &queries,
            cells: &cells,
            likelihoods: None,
            fingerprints: Some(&fp),
            photos: Some(&index),
        },
        &named(&["visual_nn"]),
    )
    .unwrap();
    let xs: Vec<f64> = e.methods[0]
        .estimates
        .iter()
        .map(|x| x.position.x_m)
        .collect();
    assert_eq!(xs, vec![3.0, 0.0, 4.0]);
    // Without the survey's photos the method says what it needs.
    let err = evaluate(
        EvaluationInput {
            queries: &queries,
            cells: &cells,
            likelihoods: None,
            fingerprints: Some(&fp),
            photos: None,
        },
        &named(&["visual_nn"]),
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("visual_nn") && err.contains("photos"), "{err}");
    // A survey without photos gives no index.
    assert!(PhotoIndex::new(
        &Dataset {
            manifest: manifest(DatasetKind::Survey, 0),
            records: vec![]
        },
        8
    )
    .is_none());
}

#[test]
fn double_layer_knn_lets_the_fingerprints_overrule_a_confidently_wrong_wifi_network() {
    // Survey fingerprints: cell 1 hears ap-a strongly, cell 3 ap-b.
    let survey = Dataset {
        manifest: manifest(DatasetKind::Survey, 2),
        records: vec![
            record(0, 1.0, Some(1), &[[-40, -90], [-42, -88]], 0.0),
            record(1, 3.0, Some(3), &[[-90, -40], [-88, -42]], 0.0),
        ],
    };
    let fp = Fingerprints::new(&survey, -100.0);
    // The query hears like cell 1.
    let queries = Dataset {
        manifest: manifest(DatasetKind::Query, 1),
        records: vec![record(0, 1.0, Some(1), &[[-41, -89]], 0.0)],
    };
    let map = fp.column_map(&queries.manifest.aps);
    let p_k = fp
        .likelihood(&queries.records[0], &map, DEFAULT_NOT_HEARD, 3)
        .unwrap();
    assert!((p_k.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    // Two cells with scans, 48 dB apart on each AP: the bandwidth is the farther one's
    // distance (k = 3 clamped to 2), so p_3 / p_1 = e^(−1/2); cells without scans get 0.
    let want = 1.0 / (1.0 + (-0.5f64).exp());
    assert!((p_k[1] - want).abs() < 1e-6 && p_k[0] == 0.0, "{p_k:?}");
    // f_w leans to cell 3 (a changed AP); the camera and the joint net are split.
    let l = vec![Likelihoods {
        p_w: v([0.05, 0.35, 0.0, 0.6, 0.0]),
        p_v: Some(v([0.1, 0.4, 0.1, 0.3, 0.1])),
        p_wv: Some(v([0.1, 0.35, 0.1, 0.35, 0.1])),
    }];
    let cells = cells();
    let e = evaluate(
        EvaluationInput {
            queries: &queries,
            cells: &cells,
            likelihoods: Some(&l),
            fingerprints: Some(&fp),
            photos: None,
        },
        &named(&["double_layer", "double_layer_knn"]),
    )
    .unwrap();
    let x = |i: usize| e.methods[i].estimates[0].position.x_m;
    assert_eq!((x(0), x(1)), (3.0, 1.0));
}

#[test]
fn knn_refuses_queries_of_other_cells_or_without_a_shared_ap_as_a_model_does() {
    let survey = Dataset {
        manifest: manifest(DatasetKind::Survey, 2),
        records: vec![
            record(0, 1.0, Some(1), &[[-40, -90]], 0.0),
            record(1, 3.0, Some(3), &[[-90, -40]], 0.0),
        ],
    };
    let fp = Fingerprints::new(&survey, -100.0);
    let cells = cells();
    let knn_err = |q: &Dataset, method: &str| {
        evaluate(
            EvaluationInput {
                queries: q,
                cells: &cells,
                likelihoods: None,
                fingerprints: Some(&fp),
                photos: None,
            },
            &named(&[method]),
        )
        .map(|e| e.methods[0].summary.rmse_m)
    };
    assert!(knn_err(&queries(), "knn").unwrap().is_finite());
    // The same building with its APs renamed (or another building): no AP in common, so
    // every query looked like every fingerprint and k-NN still gave figures.
    let mut renamed = queries();
    renamed.manifest.aps = vec!["ap-x".into(), "ap-y".into()];
    for method in ["knn", "knn_scans_1"] {
        let e = knn_err(&renamed, method).unwrap_err().to_string();
        assert_eq!(
            e,
            "the survey cannot be used on the query dataset: none of the dataset's K = 2 APs is \
             among the survey's K = 2 (different building, or APs named differently)"
        );
    }
    // Other cells: another survey's or another building's.
    let mut moved = queries();
    moved.manifest.cells[2].x_m = 7.5;
    let e = knn_err(&moved, "knn").unwrap_err().to_string();
    assert!(
        e.ends_with(
            "cell 2 is \"P2\" at (2.000, 0.000) m in the survey but \"P2\" at (7.500, 0.000) m \
             in the dataset"
        ),
        "{e}"
    );
    let mut fewer = queries();
    fewer.manifest.cells.truncate(4);
    fewer.records.truncate(2);
    let e = knn_err(&fewer, "knn").unwrap_err().to_string();
    assert!(
        e.ends_with(
            "the survey has N = 5 cells and the dataset has N = 4; k-NN localizes only over \
             the survey's cells"
        ),
        "{e}"
    );
    // A method that does not use the fingerprints is not refused for them.
    let l: Vec<Likelihoods> = likelihoods().into_iter().take(3).collect();
    let input = EvaluationInput {
        queries: &renamed,
        cells: &cells,
        likelihoods: Some(&l),
        fingerprints: Some(&fp),
        photos: None,
    };
    assert!(evaluate(input, &named(&["wifi"])).is_ok());
    assert!(evaluate(input, &named(&["double_layer_knn"])).is_err());
}
