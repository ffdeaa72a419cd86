//! f_w on real radio: trained on the UJI long-term data of month 01, tested on the test sets
//! of months 01 and 04 (queries of M consecutive scans of one test point in one set, as
//! `wivi_localizer::import::uji` makes them; a point's run shorter than M gives none). Slow (a
//! minute or more): run with `cargo test --release -p wivi-localizer --test uji_wifi --
//! --ignored --nocapture`. `UJI_VARIANTS=s:58:6,q:58:6` (the default) picks the variants:
//! standardization (`s` survey, `q` per query), most APs kept, scans per query M. M = 6 by
//! default: a test point's run in a set is 6 or 12 scans, so M = 10 (this test's default
//! with its own CSV reader, whose queries were all of a point's scans in a set) leaves 10
//! queries a month, M = 6 about 520. The data: `$WIVI_UJI_DIR`,
//! or else `shared/data/uji-longterm` beside the repository root; the test fails without it.

use std::path::Path;
use wivi_localizer::features::Standardize;
use wivi_localizer::import::uji::{import, Split, UjiOptions};
use wivi_localizer::model::Model;
use wivi_localizer::train::{train, Progress, TrainSettings};
use wivi_localizer::Dataset;

/// RMSE and mean of the 2-D error distance from the most likely cell's centre to the truth,
/// in metres (floors not counted, as in the UJI README's figure), and the share of queries
/// on the right floor.
fn errors(model: &Model, q: &Dataset) -> (f64, f64, f64) {
    let p = model.bind(&q.manifest, Path::new("q")).unwrap();
    let l = p.predict_all(&q.records).unwrap();
    let mut right_floor = 0;
    let d: Vec<f64> = l
        .iter()
        .zip(&q.records)
        .map(|(l, r)| {
            let best = (0..l.p_w.len())
                .max_by(|&a, &b| l.p_w[a].total_cmp(&l.p_w[b]))
                .unwrap();
            let c = &model.config.cells[best];
            if c.area == q.manifest.cells[r.cell.unwrap()].area {
                right_floor += 1;
            }
            ((c.x_m - r.pose.x_m).powi(2) + (c.y_m - r.pose.y_m).powi(2)).sqrt()
        })
        .collect();
    let n = d.len() as f64;
    (
        (d.iter().map(|e| e * e).sum::<f64>() / n).sqrt(),
        d.iter().sum::<f64>() / n,
        right_floor as f64 / n,
    )
}

#[test]
#[ignore = "trains on real data for a minute or more; run by hand"]
fn f_w_trained_on_month_01_localizes_months_01_and_04() {
    let root = wivi_test_support::require_uji_dir();
    let load = |month, split, scans_per_query| {
        import(
            &root,
            &UjiOptions {
                month,
                split,
                scans_per_query,
            },
        )
        .unwrap_or_else(|e| panic!("{e}"))
    };
    let survey = load(1, Split::Train, 1);
    let variants: Vec<(Standardize, usize, usize)> = std::env::var("UJI_VARIANTS")
        .ok()
        .map(|v| {
            v.split(',')
                .map(|t| {
                    let p: Vec<&str> = t.split(':').collect();
                    let st = if p[0] == "q" {
                        Standardize::PerQuery
                    } else {
                        Standardize::Survey
                    };
                    (st, p[1].parse().unwrap(), p[2].parse().unwrap())
                })
                .collect()
        })
        .unwrap_or(vec![
            (Standardize::Survey, 58, 6),
            (Standardize::PerQuery, 58, 6),
        ]);
    for (standardize, max_aps, m) in variants {
        let mut s = TrainSettings {
            wifi_only: true,
            max_aps,
            scans_per_query: m,
            ..Default::default()
        };
        s.features.standardize = standardize;
        let start = std::time::Instant::now();
        let mut rate = Vec::new();
        let model = train(&survey, Path::new("uji/01/trn"), &s, &mut |p| {
            if let Progress::Epoch(e) = p {
                rate.push(e.samples_per_s);
            }
        })
        .unwrap();
        let r = &model.config.networks[0].result;
        print!(
            "{standardize:?} K={} M={m} side={}: {} train / {} val samples, kept epoch {}/{}, \
             val acc {:.3}, {:.0} samples/s, {:.0} s;",
            model.config.k,
            model.config.input_side,
            r.train_samples,
            r.val_samples,
            r.best_epoch,
            r.epochs_run,
            r.val_accuracy.unwrap_or(0.0),
            rate.iter().sum::<f64>() / rate.len() as f64,
            start.elapsed().as_secs_f64()
        );
        for (month, q) in [
            ("01", load(1, Split::Test, m)),
            ("04", load(4, Split::Test, m)),
        ] {
            let (rmse, mean, floor) = errors(&model, &q);
            print!(
                " month {month}: RMSE {rmse:.2} m, mean {mean:.2} m, right floor {:.1} % ({} \
                 queries);",
                100.0 * floor,
                q.records.len()
            );
            // The bar: about k-NN's on single scans (README: 2.86 m at month 01), with room
            // for the rounding of other convolution kernels.
            if standardize == Standardize::Survey && month == "01" {
                assert!(rmse < 3.5, "RMSE {rmse}");
            }
        }
        println!();
    }
}
