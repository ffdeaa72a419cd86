//! The UJI importer and k-NN against the README's reference figure on the real data: k = 3,
//! Euclidean on RSSI with not-detected at −105 dBm, every month-01 training scan a
//! fingerprint, position = mean of the 3 neighbours' x, y, single test scans, 2-D error:
//! month 01 RMSE 2.86 m (mean 2.35 m), month 04 RMSE 2.98 m (mean 2.41 m), 3,120 scans each.
//! Tolerance 0.01 m: the README rounds to centimetres; ties and the 6 floor-0 scans the
//! importer skips could move the last digit.
//!
//! The data lives outside the repository: `$WIVI_UJI_DIR`, which must hold it, or else
//! `shared/data/uji-longterm` beside the repository root (`wivi_test_support::uji_dir`);
//! without either the test says so on the log's standard error and passes.

use wivi_localizer::evaluation::{evaluate, EvaluationInput};
use wivi_localizer::import::uji::{self, Split, UjiOptions};
use wivi_localizer::methods::{parse, Fingerprints};

#[test]
fn knn_on_imported_uji_data_reproduces_the_readme_figures() {
    let Some(root) = wivi_test_support::uji_dir_or_skip("uji_knn") else {
        return;
    };
    let opts = |month, split| UjiOptions {
        month,
        split,
        scans_per_query: 1,
    };
    let survey = uji::import(&root, &opts(1, Split::Train)).unwrap();
    assert_eq!(survey.k(), 620);
    assert_eq!(survey.n_cells(), 48, "48 reference points");
    let scans: usize = survey.records.iter().map(|r| r.rssi.rows).sum();
    // 15 sets × 48 points × 12 scans, less the 6 labelled floor 0.
    assert_eq!(scans, 15 * 48 * 12 - 6);
    let fp = Fingerprints::new(&survey, -105.0);
    // The README's k-NN, and wivi's `knn` (on each reference point's mean fingerprint), which
    // must beat the README's month-04 figure, the bar (measured: 2.91 m).
    let knn = [parse("knn_scans_3").unwrap(), parse("knn").unwrap()];
    for (month, rmse_m, mean_m) in [(1, 2.86, 2.35), (4, 2.98, 2.41)] {
        let queries = uji::import(&root, &opts(month, Split::Test)).unwrap();
        assert_eq!(queries.records.len(), 3120);
        let e = evaluate(
            EvaluationInput {
                queries: &queries,
                cells: &survey.manifest.cells,
                likelihoods: None,
                fingerprints: Some(&fp),
                photos: None,
            },
            &knn,
        )
        .unwrap();
        let s = e.methods[0].summary;
        eprintln!(
            "month {month:02}: k-NN RMSE {:.3} m, mean {:.3} m, floor right {:.3}",
            s.rmse_m,
            s.mean_m,
            e.methods[0].area_hit.unwrap()
        );
        assert!(
            (s.rmse_m - rmse_m).abs() < 0.01,
            "RMSE {} vs {rmse_m}",
            s.rmse_m
        );
        assert!(
            (s.mean_m - mean_m).abs() < 0.01,
            "mean {} vs {mean_m}",
            s.mean_m
        );
        let cell_means = e.methods[1].summary;
        eprintln!(
            "month {month:02}: knn on cell means RMSE {:.3} m",
            cell_means.rmse_m
        );
        assert!(
            cell_means.rmse_m < rmse_m,
            "knn on cell means: RMSE {} m, not below the README's {rmse_m} m",
            cell_means.rmse_m
        );
    }
}
