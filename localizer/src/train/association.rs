//! The paper's data association (section "Data collecting"): per surveyed point, its long
//! RSSI series cut into groups of M consecutive scans and its photo ring into groups of S
//! photos spread evenly around; every (WiFi group, photo group) pair of the same point is a
//! training sample. A WiFi-only model's samples are the WiFi groups.
//!
//! A point is a cell: the groups of all records of a cell are pooled (a group never spans two
//! records). Per cell the last WiFi groups (in time) and a spread share of the photo groups are
//! held out for validation, so that validation samples share no scan and no photo with
//! training ones; pairs are formed within training groups and within validation groups.
//! The held-out photo groups are spread around the ring (every fifth heading step for 20 %),
//! not a block of headings, so that the trained model has seen every heading sector.

use super::TrainSettings;
use crate::dataset::{Dataset, DatasetError};
use crate::features::photos::{canonical_order, ring_group};
use rand::seq::index;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::path::Path;

/// M consecutive scans of one record.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ScanGroup {
    /// Index of the record.
    pub record: usize,
    /// First scan (row) of the group.
    pub start: usize,
}

/// S photos of one record, spread evenly around, in heading order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PhotoGroup {
    /// Index of the record.
    pub record: usize,
    /// The photos' indices in the record.
    pub photos: Vec<usize>,
}

/// One training or validation sample: a WiFi group, a photo group (visual models), a cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Sample {
    /// The cell (class).
    pub cell: usize,
    /// Index into [`Association::scan_groups`].
    pub scans: usize,
    /// Index into [`Association::photo_groups`]; `None` for a WiFi-only model.
    pub photos: Option<usize>,
}

/// All groups of a survey and the samples drawn from them.
#[derive(Debug, Clone, Default)]
pub struct Association {
    /// Every WiFi group.
    pub scan_groups: Vec<ScanGroup>,
    /// Every photo group (empty for WiFi-only).
    pub photo_groups: Vec<PhotoGroup>,
    /// Training samples, cell by cell.
    pub train: Vec<Sample>,
    /// Validation samples, cell by cell.
    pub val: Vec<Sample>,
}

/// Groups held out of `n` for validation: a `fraction` of them, at least one and leaving at
/// least one for training; none when there are fewer than 2.
pub fn held_out(n: usize, fraction: f64) -> usize {
    if n < 2 || fraction <= 0.0 {
        return 0;
    }
    ((n as f64 * fraction).round() as usize).clamp(1, n - 1)
}

/// Groups `first .. first + n` split into training and `held` held-out groups, the held-out
/// ones spread evenly (the middle of each of `held` equal runs), moved on by `fold` groups
/// (round the ring) for fold `fold`. For photo groups, which are
/// in angle order: a held-out block of headings would leave every query facing into it
/// (a robot driving along a corridor faces within a few degrees of the ring's start, on
/// either side) that far from any training heading, in the model trained for use too.
pub fn split_spread(first: usize, n: usize, held: usize, fold: usize) -> (Vec<usize>, Vec<usize>) {
    let val: Vec<usize> = (0..held)
        .map(|k| first + ((2 * k + 1) * n / (2 * held) + fold) % n)
        .collect();
    let train = (first..first + n).filter(|g| !val.contains(g)).collect();
    (train, val)
}

/// Groups `first .. first + n` (in time order) split into training and `held` held-out
/// groups, a run of consecutive ones: for fold 0 the last `held`, for fold `f` the run that
/// ends `f` runs earlier (round from the first back to the last). Fold 0 holds out what is
/// most like later days; ensemble members on other folds see it
/// ([`crate::settings::TrainSettings::member_folds`]).
pub fn split_time(first: usize, n: usize, held: usize, fold: usize) -> (Vec<usize>, Vec<usize>) {
    if held == 0 {
        return ((first..first + n).collect(), Vec::new());
    }
    let start = (n - held + n - (fold * held) % n) % n;
    let val: Vec<usize> = (0..held).map(|j| first + (start + j) % n).collect();
    let train = (first..first + n).filter(|g| !val.contains(g)).collect();
    (train, val)
}

/// `count` of the `total` pairs (or groups) drawn without replacement, in index order.
fn draw(total: usize, count: Option<usize>, rng: &mut ChaCha8Rng) -> Vec<usize> {
    match count {
        Some(c) if c < total => {
            let mut v = index::sample(rng, total, c).into_vec();
            v.sort_unstable();
            v
        }
        _ => (0..total).collect(),
    }
}

/// The groups and samples of survey `data` (from `dir`, for messages) for a model reading
/// photos when `visual`, with validation fold `fold` held out ([`split_time`],
/// [`split_spread`]); refuses a cell without one full group of M scans (or of S photos).
pub fn associate(
    data: &Dataset,
    dir: &Path,
    settings: &TrainSettings,
    visual: bool,
    fold: usize,
) -> Result<Association, DatasetError> {
    let m = settings.scans_per_query;
    let s = settings.photos_per_query;
    let vf = settings.val_fraction;
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let mut a = Association::default();
    let rpath = dir.join("records.json");
    let cells = &data.manifest.cells;
    let mut by_cell: Vec<Vec<usize>> = vec![Vec::new(); cells.len()];
    for (i, r) in data.records.iter().enumerate() {
        if let Some(c) = r.cell {
            by_cell[c].push(i);
        }
    }
    for (c, records) in by_cell.iter().enumerate() {
        let first_w = a.scan_groups.len();
        for &i in records {
            for g in 0..data.records[i].rssi.rows / m {
                a.scan_groups.push(ScanGroup {
                    record: i,
                    start: g * m,
                });
            }
        }
        let n_w = a.scan_groups.len() - first_w;
        if n_w == 0 {
            let most = records.iter().map(|&i| data.records[i].rssi.rows).max();
            return Err(DatasetError::new(
                &rpath,
                "",
                format!(
                    "cell {} (\"{}\") has no {m} consecutive scans to make a query of (its \
                     records have {} scans at most)",
                    c,
                    cells[c].id,
                    most.unwrap_or(0)
                ),
            ));
        }
        let first_p = a.photo_groups.len();
        if visual {
            for &i in records {
                let r = &data.records[i];
                let count = r.photos.as_ref().map_or(0, |p| p.count);
                let mut g = 0;
                while let Some(mut photos) = ring_group(count, s, g) {
                    canonical_order(
                        &mut photos,
                        &r.photo_yaw_rad,
                        settings.photo_order_from_deg.to_radians(),
                    );
                    a.photo_groups.push(PhotoGroup { record: i, photos });
                    g += 1;
                }
            }
            if a.photo_groups.len() == first_p {
                return Err(DatasetError::new(
                    &rpath,
                    "",
                    format!(
                        "cell {c} (\"{}\") has no record with the {s} photos a query needs",
                        cells[c].id
                    ),
                ));
            }
        }
        let n_p = a.photo_groups.len() - first_p;
        let (mut v_w, mut v_p) = (held_out(n_w, vf), held_out(n_p, vf));
        if visual && (v_w == 0 || v_p == 0) {
            (v_w, v_p) = (0, 0);
        }
        // WiFi groups: a run in time, the last one for fold 0. Photo groups: spread around
        // the ring.
        let (train_w, val_w) = split_time(first_w, n_w, v_w, fold);
        let (train_p, val_p) = split_spread(first_p, n_p, v_p, fold);
        let per = settings.pairs_per_point;
        let val_per = per.map(|p| ((p as f64 * vf / (1.0 - vf).max(1e-9)).ceil()) as usize);
        // Training pairs over the training WiFi × photo groups, validation pairs over the
        // held-out ones.
        for (split, w, p, count) in [(0, &train_w, &train_p, per), (1, &val_w, &val_p, val_per)] {
            let np = p.len();
            let total = if visual { w.len() * np } else { w.len() };
            let out = if split == 0 { &mut a.train } else { &mut a.val };
            for j in draw(total, count, &mut rng) {
                out.push(if visual {
                    Sample {
                        cell: c,
                        scans: w[j / np],
                        photos: Some(p[j % np]),
                    }
                } else {
                    Sample {
                        cell: c,
                        scans: w[j],
                        photos: None,
                    }
                });
            }
        }
    }
    Ok(a)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_folds_are_runs_back_from_the_last_that_together_cover_every_group() {
        // Fold 0 holds out the last two groups, fold 1 the two before, and so on.
        assert_eq!(split_time(100, 10, 2, 0).1, [108, 109]);
        assert_eq!(split_time(100, 10, 2, 1).1, [106, 107]);
        assert_eq!(split_time(100, 10, 2, 4).1, [100, 101]);
        // Past the fifth fold they come round again.
        assert_eq!(split_time(100, 10, 2, 5), split_time(100, 10, 2, 0));
        let mut seen = Vec::new();
        for fold in 0..5 {
            let (train, val) = split_time(100, 10, 2, fold);
            assert_eq!(train.len() + val.len(), 10);
            assert!(train.iter().all(|g| !val.contains(g)), "fold {fold}");
            seen.extend(val);
        }
        seen.sort_unstable();
        assert_eq!(seen, (100..110).collect::<Vec<_>>());
        // A run that does not divide the groups wraps from the first back to the last.
        assert_eq!(split_time(0, 10, 3, 3).1, [8, 9, 0]);
        assert_eq!(split_time(0, 4, 0, 1), ((0..4).collect(), Vec::new()));
    }

    #[test]
    fn photo_folds_move_the_spread_held_out_groups_round_the_ring() {
        let (train0, val0) = split_spread(10, 25, 5, 0);
        assert_eq!(val0, [12, 17, 22, 27, 32]);
        assert_eq!(train0.len(), 20);
        let (train1, val1) = split_spread(10, 25, 5, 1);
        assert_eq!(val1, [13, 18, 23, 28, 33]);
        assert!(train1.iter().all(|g| !val1.contains(g)));
        // Round the end of the ring back to its start.
        assert_eq!(split_spread(10, 25, 5, 3).1, [15, 20, 25, 30, 10]);
    }
}
