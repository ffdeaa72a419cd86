//! Statistics over a sweep's seeds: per method and per share (the share sweep) or per level
//! (the kind sweeps), the mean, population standard deviation and range of the RMSE, and the
//! mean and standard deviation of the share of errors of at most 2 m.

use super::{SweepPoint, SweepStat};
use std::collections::BTreeMap;
use wivi_localizer::metrics::Summary;

/// Mean, population standard deviation, minimum and maximum of `v` (not empty).
pub fn stats(v: &[f64]) -> (f64, f64, f64, f64) {
    let n = v.len().max(1) as f64;
    let mean = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
    let min = v.iter().copied().fold(f64::INFINITY, f64::min);
    let max = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (mean, var.sqrt(), min, max)
}

/// The method names of the first point (every point of a sweep has the same).
pub(super) fn method_names(first: Option<&BTreeMap<String, Summary>>) -> Vec<String> {
    first
        .map(|m| m.keys().cloned().collect())
        .unwrap_or_default()
}

/// Per method, the RMSE statistics at each share of `points`.
pub fn summarize(fractions: &[f32], points: &[SweepPoint]) -> BTreeMap<String, Vec<SweepStat>> {
    let mut out: BTreeMap<String, Vec<SweepStat>> = BTreeMap::new();
    for name in method_names(points.first().map(|p| &p.methods)) {
        let per: Vec<SweepStat> = fractions
            .iter()
            .filter_map(|&f| {
                let v: Vec<f64> = points
                    .iter()
                    .filter(|p| p.fraction == f)
                    .filter_map(|p| p.methods.get(&name).map(|s| s.rmse_m))
                    .collect();
                (!v.is_empty()).then(|| {
                    let (mean, std, min, max) = stats(&v);
                    SweepStat {
                        fraction: f,
                        rmse_mean_m: mean,
                        rmse_std_m: std,
                        rmse_min_m: min,
                        rmse_max_m: max,
                        runs: v.len(),
                    }
                })
            })
            .collect();
        out.insert(name, per);
    }
    out
}

/// A method's figures with only the RMSE and the ≤ 2 m share set (for the sweep tests).
#[cfg(test)]
pub(super) fn summary(rmse_m: f64, under_2m: f64) -> Summary {
    Summary {
        rmse_m,
        mae_m: 0.0,
        std_m: 0.0,
        mean_m: 0.0,
        median_m: 0.0,
        p90_m: 0.0,
        max_m: 0.0,
        under_1m: 0.0,
        under_2m,
        under_3m: 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(fraction: f32, rmse_m: f64) -> SweepPoint {
        SweepPoint {
            fraction,
            seed_index: 0,
            changes: Vec::new(),
            n_test: 1,
            methods: BTreeMap::from([("wifi".to_string(), summary(rmse_m, 0.0))]),
        }
    }

    #[test]
    fn rmse_statistics_are_taken_per_share_over_the_seeds() {
        let pts = [point(0.0, 1.0), point(0.0, 3.0), point(0.5, 4.0)];
        let s = &summarize(&[0.0, 0.5], &pts)["wifi"];
        assert_eq!(s.len(), 2);
        assert_eq!(
            (s[0].rmse_mean_m, s[0].rmse_std_m, s[0].runs),
            (2.0, 1.0, 2)
        );
        assert_eq!((s[0].rmse_min_m, s[0].rmse_max_m), (1.0, 3.0));
        assert_eq!(
            (s[1].rmse_mean_m, s[1].rmse_std_m, s[1].runs),
            (4.0, 0.0, 1)
        );
    }
}
