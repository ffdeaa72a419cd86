//! Localization error figures, as the paper defines them (section "Experiment platform"),
//! and the paper's own figures to put beside them.
//!
//! Errors are 2-D: the distance in the plane between the estimated and the true position.
//! A floor or area is not part of the distance (the UJI README's reference figure is 2-D too);
//! whether the estimate's area is right is counted apart ([`area_hit_share`]).

mod paper;

pub use paper::{paper_figures, PaperFigures, PaperMethod};

use serde::{Deserialize, Serialize};

/// A position in the plane, in metres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// x, in metres.
    pub x_m: f64,
    /// y, in metres.
    pub y_m: f64,
}

impl Point {
    /// Distance to `other`, in metres.
    pub fn distance(&self, other: &Point) -> f64 {
        (self.x_m - other.x_m).hypot(self.y_m - other.y_m)
    }
}

/// The figures of one method over the test queries. Distances in metres; shares in [0, 1].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Summary {
    /// Root mean square of the error distance: `sqrt(1/N Σ (x̂−x)² + (ŷ−y)²)`, in metres.
    pub rmse_m: f64,
    /// The paper's MAE, an L1 figure: `1/N Σ |x̂−x| + |ŷ−y|`, in metres (not the mean distance).
    pub mae_m: f64,
    /// Population standard deviation of the error distance (divides by N), in metres.
    pub std_m: f64,
    /// Mean error distance, in metres.
    pub mean_m: f64,
    /// Median error distance (mean of the two middle ones for an even count), in metres.
    pub median_m: f64,
    /// 90th percentile of the error distance (linear between order statistics), in metres.
    pub p90_m: f64,
    /// Largest error distance, in metres.
    pub max_m: f64,
    /// Share of queries with an error distance of at most 1 m.
    pub under_1m: f64,
    /// Share of queries with an error distance of at most 2 m.
    pub under_2m: f64,
    /// Share of queries with an error distance of at most 3 m.
    pub under_3m: f64,
}

impl Summary {
    /// The figures of `estimates` against `truths` (same length, at least one), or `None`
    /// for no queries.
    pub fn of(estimates: &[Point], truths: &[Point]) -> Option<Summary> {
        assert_eq!(estimates.len(), truths.len(), "one estimate per truth");
        let n = estimates.len();
        if n == 0 {
            return None;
        }
        let errors: Vec<f64> = estimates
            .iter()
            .zip(truths)
            .map(|(e, t)| e.distance(t))
            .collect();
        let l1: f64 = estimates
            .iter()
            .zip(truths)
            .map(|(e, t)| (e.x_m - t.x_m).abs() + (e.y_m - t.y_m).abs())
            .sum();
        let nf = n as f64;
        let mean = errors.iter().sum::<f64>() / nf;
        let mean_square = errors.iter().map(|e| e * e).sum::<f64>() / nf;
        let variance = errors.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / nf;
        let sorted = cdf(&errors);
        let share = |limit_m: f64| sorted.iter().filter(|&&e| e <= limit_m).count() as f64 / nf;
        Some(Summary {
            rmse_m: mean_square.sqrt(),
            mae_m: l1 / nf,
            std_m: variance.sqrt(),
            mean_m: mean,
            median_m: quantile(&sorted, 0.5),
            p90_m: quantile(&sorted, 0.9),
            max_m: sorted[n - 1],
            under_1m: share(1.0),
            under_2m: share(2.0),
            under_3m: share(3.0),
        })
    }
}

/// The empirical CDF of `errors_m`: the errors sorted ascending (the i-th of N is at
/// cumulative share (i+1)/N). NaNs sort last.
pub fn cdf(errors_m: &[f64]) -> Vec<f64> {
    let mut sorted = errors_m.to_vec();
    sorted.sort_by(|a, b| a.total_cmp(b));
    sorted
}

/// The `q`-quantile (0..=1) of ascending `sorted`, linear between order statistics at
/// position `q·(N−1)` (numpy's default); NaN for no values.
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let pos = q.clamp(0.0, 1.0) * (sorted.len() - 1) as f64;
    let lo = pos.floor() as usize;
    let hi = pos.ceil() as usize;
    sorted[lo] + (sorted[hi] - sorted[lo]) * (pos - lo as f64)
}

/// Share of queries whose estimated area (floor) is their true one, over the queries where
/// both are known; `None` when no query has both.
pub fn area_hit_share(estimated: &[Option<String>], truth: &[Option<String>]) -> Option<f64> {
    let both: Vec<bool> = estimated
        .iter()
        .zip(truth)
        .filter_map(|(e, t)| Some(e.as_ref()? == t.as_ref()?))
        .collect();
    (!both.is_empty()).then(|| both.iter().filter(|&&h| h).count() as f64 / both.len() as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x_m: f64, y_m: f64) -> Point {
        Point { x_m, y_m }
    }

    #[test]
    fn figures_match_hand_computed_values() {
        // Errors: (3,4) → 5, (0,1) → 1, (−1,0) → 1, (0,0) → 0.
        let truth = vec![p(0.0, 0.0); 4];
        let est = [p(3.0, 4.0), p(0.0, 1.0), p(-1.0, 0.0), p(0.0, 0.0)];
        let s = Summary::of(&est, &truth).unwrap();
        let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
        // RMSE = sqrt((25 + 1 + 1 + 0) / 4) = sqrt(6.75).
        assert!(close(s.rmse_m, 6.75f64.sqrt()), "{}", s.rmse_m);
        // MAE (L1) = (7 + 1 + 1 + 0) / 4 = 2.25, not the mean distance 1.75.
        assert!(close(s.mae_m, 2.25), "{}", s.mae_m);
        assert!(close(s.mean_m, 1.75));
        // STD (population) = sqrt((3.25² + 2·0.75² + 1.75²) / 4) = sqrt(14.75 / 4).
        assert!(close(s.std_m, 3.6875f64.sqrt()), "{}", s.std_m);
        // Sorted 0, 1, 1, 5: median 1, p90 at position 2.7 → 1 + 0.7·4 = 3.8.
        assert!(close(s.median_m, 1.0));
        assert!(close(s.p90_m, 3.8), "{}", s.p90_m);
        assert!(close(s.max_m, 5.0));
        // At most 1 m: 0, 1, 1 → 3/4; the 5 m one is under none.
        assert!(close(s.under_1m, 0.75));
        assert!(close(s.under_2m, 0.75));
        assert!(close(s.under_3m, 0.75));
    }

    #[test]
    fn an_even_count_has_the_mean_of_the_middle_two_as_median() {
        let truth = vec![p(0.0, 0.0); 2];
        let s = Summary::of(&[p(1.0, 0.0), p(0.0, 2.5)], &truth).unwrap();
        assert!((s.median_m - 1.75).abs() < 1e-12);
        assert!((s.under_2m - 0.5).abs() < 1e-12);
        assert!((s.under_3m - 1.0).abs() < 1e-12);
        assert!(Summary::of(&[], &[]).is_none());
    }

    #[test]
    fn cdf_sorts_errors_and_area_hits_count_known_pairs_only() {
        assert_eq!(cdf(&[2.0, 0.5, 1.0]), vec![0.5, 1.0, 2.0]);
        let s = |v: &str| Some(v.to_string());
        let est = [s("3"), s("5"), None, s("3")];
        let truth = [s("3"), s("3"), s("5"), None];
        assert_eq!(area_hit_share(&est, &truth), Some(0.5));
        assert_eq!(area_hit_share(&[None], &[s("3")]), None);
    }
}
