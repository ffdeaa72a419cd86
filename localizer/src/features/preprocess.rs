//! Preprocessing of an RSSI matrix (the paper's section "Correlation matrix of access points"):
//! not heard → floor value, then each AP column centred to 0 and scaled to unit deviation.

use serde::{Deserialize, Serialize};

/// Deviation below which a column counts as constant, in dB: readings are whole dB, so any
/// column that varies at all has a deviation of at least about 0.3 dB.
const CONSTANT_BELOW_DB: f32 = 1e-6;

/// Mean and deviation of each AP over a survey, for [`super::Standardize::Survey`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ColumnStats {
    /// Mean RSSI of each AP (not heard counted as the floor), in dBm.
    pub mean_dbm: Vec<f32>,
    /// Population standard deviation of each AP, in dB.
    pub std_db: Vec<f32>,
}

impl ColumnStats {
    /// Statistics of each of the `k` columns over all rows of the row-major matrices in
    /// `matrices` (scans × k each); `not_heard` values count as `floor_dbm`.
    pub fn from_scans<'a>(
        matrices: impl IntoIterator<Item = &'a [i16]>,
        k: usize,
        not_heard: i16,
        floor_dbm: f32,
    ) -> ColumnStats {
        let mut sum = vec![0f64; k];
        let mut sum_sq = vec![0f64; k];
        let mut rows = 0usize;
        for values in matrices {
            for row in values.chunks_exact(k) {
                for (j, &v) in row.iter().enumerate() {
                    let x = reading(v, not_heard, floor_dbm) as f64;
                    sum[j] += x;
                    sum_sq[j] += x * x;
                }
                rows += 1;
            }
        }
        let n = rows.max(1) as f64;
        let mean: Vec<f64> = sum.iter().map(|s| s / n).collect();
        ColumnStats {
            mean_dbm: mean.iter().map(|&m| m as f32).collect(),
            std_db: sum_sq
                .iter()
                .zip(&mean)
                .map(|(s, m)| (s / n - m * m).max(0.0).sqrt() as f32)
                .collect(),
        }
    }
}

impl ColumnStats {
    /// The same mean and deviation for every AP: those of all the APs' readings together
    /// (the pooled population: the mean of the means; the deviation from the mean of each
    /// AP's variance plus its mean's squared distance to the pooled mean).
    pub fn pooled(&self) -> ColumnStats {
        let k = self.mean_dbm.len();
        let n = k.max(1) as f64;
        let mean = self.mean_dbm.iter().map(|&m| m as f64).sum::<f64>() / n;
        let var = self
            .mean_dbm
            .iter()
            .zip(&self.std_db)
            .map(|(&m, &s)| (s as f64).powi(2) + (m as f64 - mean).powi(2))
            .sum::<f64>()
            / n;
        ColumnStats {
            mean_dbm: vec![mean as f32; k],
            std_db: vec![var.sqrt() as f32; k],
        }
    }
}

/// A reading in dBm, the floor where the AP was not heard.
fn reading(v: i16, not_heard: i16, floor_dbm: f32) -> f32 {
    if v == not_heard {
        floor_dbm
    } else {
        v as f32
    }
}

/// Preprocessed `S` of the row-major `m × k` matrix `values` into `out` (`m × k`): not-heard
/// values become `floor_dbm`; each column is centred and scaled to unit (population)
/// deviation, over its own `m` rows or with `stats` of a survey. A constant column, or an AP
/// never heard, becomes zeros.
pub fn preprocess(
    values: &[i16],
    m: usize,
    k: usize,
    not_heard: i16,
    floor_dbm: f32,
    stats: Option<&ColumnStats>,
    out: &mut [f32],
) {
    assert_eq!(values.len(), m * k, "RSSI matrix is not m × k");
    assert_eq!(out.len(), m * k, "output is not m × k");
    for (o, &v) in out.iter_mut().zip(values) {
        *o = reading(v, not_heard, floor_dbm);
    }
    for j in 0..k {
        let (mean, std) = match stats {
            Some(s) => (s.mean_dbm[j], s.std_db[j]),
            None => {
                let mean = (0..m).map(|r| out[r * k + j]).sum::<f32>() / m as f32;
                let var = (0..m).map(|r| (out[r * k + j] - mean).powi(2)).sum::<f32>() / m as f32;
                (mean, var.sqrt())
            }
        };
        let scale = if std < CONSTANT_BELOW_DB {
            0.0
        } else {
            1.0 / std
        };
        for r in 0..m {
            let x = &mut out[r * k + j];
            *x = (*x - mean) * scale;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const NH: i16 = 127;

    #[test]
    fn columns_are_centred_and_of_unit_deviation() {
        // 3 scans × 2 APs; AP 1 not heard once (→ −100).
        let v = [-40, -60, -42, NH, -44, -80];
        let mut s = [0f32; 6];
        preprocess(&v, 3, 2, NH, -100.0, None, &mut s);
        for j in 0..2 {
            let col: Vec<f32> = (0..3).map(|r| s[r * 2 + j]).collect();
            let mean = col.iter().sum::<f32>() / 3.0;
            let var = col.iter().map(|x| (x - mean).powi(2)).sum::<f32>() / 3.0;
            assert!(mean.abs() < 1e-6, "{col:?}");
            assert!((var - 1.0).abs() < 1e-5, "{col:?}");
        }
        // AP 0 reads −40, −42, −44: mean −42, σ = √(8/3).
        let sigma = (8.0f32 / 3.0).sqrt();
        assert!((s[0] - 2.0 / sigma).abs() < 1e-6);
        // AP 1 reads −60, −100, −80: the not-heard scan is the lowest.
        assert!(s[3] < s[5] && s[5] < s[1]);
    }

    #[test]
    fn constant_and_never_heard_columns_give_zeros_not_nan() {
        let v = [-50, NH, -61, -50, NH, -62];
        let mut s = [f32::NAN; 6];
        preprocess(&v, 2, 3, NH, -100.0, None, &mut s);
        assert!(s.iter().all(|x| x.is_finite()), "{s:?}");
        assert_eq!([s[0], s[3], s[1], s[4]], [0.0; 4]);
        assert!((s[2] - 1.0).abs() < 1e-6 && (s[5] + 1.0).abs() < 1e-6);
        // A single scan: every column is constant.
        let mut one = [f32::NAN; 3];
        preprocess(&v[..3], 1, 3, NH, -100.0, None, &mut one);
        assert_eq!(one, [0.0; 3]);
    }

    #[test]
    fn per_query_standardization_removes_each_aps_level() {
        // The same fluctuations 20 dB weaker give the same S: only the survey statistics
        // keep the level, the main fingerprint of a place.
        let near = [-40i16, -60, -42, -61, -41, -63];
        let far = near.map(|v| v - 20);
        let (mut a, mut b) = ([0f32; 6], [0f32; 6]);
        preprocess(&near, 3, 2, NH, -100.0, None, &mut a);
        preprocess(&far, 3, 2, NH, -100.0, None, &mut b);
        assert!(
            a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-5),
            "{a:?} {b:?}"
        );
        let stats = ColumnStats::from_scans([&near[..], &far[..]], 2, NH, -100.0);
        preprocess(&near, 3, 2, NH, -100.0, Some(&stats), &mut a);
        preprocess(&far, 3, 2, NH, -100.0, Some(&stats), &mut b);
        assert!(a.iter().zip(&b).all(|(x, y)| x > y), "{a:?} {b:?}");
    }

    #[test]
    fn survey_statistics_keep_the_level_of_each_ap() {
        let survey = [-40i16, NH, -60, NH];
        let stats = ColumnStats::from_scans([&survey[..]], 2, NH, -100.0);
        assert_eq!(stats.mean_dbm, vec![-50.0, -100.0]);
        assert_eq!(stats.std_db, vec![10.0, 0.0]);
        let q = [-40i16, -70, -40, -70];
        let mut s = [0f32; 4];
        preprocess(&q, 2, 2, NH, -100.0, Some(&stats), &mut s);
        // AP 0 at −40 dBm is one deviation above its survey mean; AP 1 was never heard in the
        // survey, so its column carries nothing.
        assert_eq!(s, [1.0, 0.0, 1.0, 0.0]);
    }

    #[test]
    fn pooled_statistics_are_those_of_all_readings_and_keep_the_levels_between_aps() {
        // AP 0 heard at −40 and −60 dBm, AP 1 at −80 and −100 (not heard): all four readings
        // together have mean −70 and deviation √500.
        let survey = [-40i16, -80, -60, NH];
        let pooled = ColumnStats::from_scans([&survey[..]], 2, NH, -100.0).pooled();
        assert_eq!(pooled.mean_dbm, vec![-70.0, -70.0]);
        let sd = 500f32.sqrt();
        assert!(
            pooled.std_db.iter().all(|&s| (s - sd).abs() < 1e-4),
            "{pooled:?}"
        );
        // A query at −50 and −90 dBm: 40 dB apart before, 40 dB apart after, in one scale.
        let mut s = [0f32; 2];
        preprocess(&[-50, -90], 1, 2, NH, -100.0, Some(&pooled), &mut s);
        assert!(
            (s[0] - 20.0 / sd).abs() < 1e-5 && (s[1] + 20.0 / sd).abs() < 1e-5,
            "{s:?}"
        );
        // Per AP, each reading is at its own AP's mean: the 40 dB between them are gone.
        let per_ap = ColumnStats::from_scans([&survey[..]], 2, NH, -100.0);
        preprocess(&[-50, -90], 1, 2, NH, -100.0, Some(&per_ap), &mut s);
        assert_eq!(s, [0.0, 0.0]);
    }
}
