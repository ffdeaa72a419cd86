//! Matching the AP columns of one dataset to another's (a model's, a survey's).

use super::{Cell, Manifest, RssiMatrix};

/// Largest difference between two datasets' centres of the same cell, in metres, still
/// counted as the same cell (positions are written with far finer resolution).
pub const SAME_CENTRE_M: f64 = 1e-3;

/// What localizes a dataset's records over its own cells and APs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reference {
    /// A trained model (its cells and APs are its survey's).
    Model,
    /// A survey's fingerprints (k-NN) and photos (`visual_nn`).
    Survey,
}

/// Why the records of a dataset with manifest `m` cannot be localized by a `reference` over
/// `cells` with the APs `aps`, if they cannot: other cells (another building, another survey)
/// or no AP in common. One rule, in one sentence shape, for a model and for k-NN.
pub fn mismatch(
    reference: Reference,
    cells: &[Cell],
    aps: &[String],
    m: &Manifest,
) -> Option<String> {
    let (noun, has, only) = match reference {
        Reference::Model => (
            "model",
            "was trained on",
            "a model localizes only over the cells it was trained on",
        ),
        Reference::Survey => (
            "survey",
            "has",
            "k-NN localizes only over the survey's cells",
        ),
    };
    if m.cells.len() != cells.len() {
        return Some(format!(
            "the {noun} {has} N = {} cells and the dataset has N = {}; {only}",
            cells.len(),
            m.cells.len()
        ));
    }
    for (i, (a, b)) in cells.iter().zip(&m.cells).enumerate() {
        if a.id != b.id
            || (a.x_m - b.x_m).abs() > SAME_CENTRE_M
            || (a.y_m - b.y_m).abs() > SAME_CENTRE_M
        {
            return Some(format!(
                "cell {i} is \"{}\" at ({:.3}, {:.3}) m in the {noun} but \"{}\" at \
                 ({:.3}, {:.3}) m in the dataset",
                a.id, a.x_m, a.y_m, b.id, b.x_m, b.y_m
            ));
        }
    }
    if column_map(&m.aps, aps).iter().all(Option::is_none) {
        return Some(format!(
            "none of the dataset's K = {} APs is among the {noun}'s K = {} (different \
             building, or APs named differently)",
            m.k(),
            aps.len()
        ));
    }
    None
}

/// For each AP of `target`, its column in `source`, or `None` when `source` never lists it.
/// APs of `source` that `target` lacks have no column in the result: they are ignored.
pub fn column_map(source: &[String], target: &[String]) -> Vec<Option<usize>> {
    let index: std::collections::HashMap<&str, usize> = source
        .iter()
        .enumerate()
        .map(|(i, s)| (s.as_str(), i))
        .collect();
    target
        .iter()
        .map(|t| index.get(t.as_str()).copied())
        .collect()
}

/// `m` re-expressed in `target`'s columns through `map` (from [`column_map`]): an AP the
/// source does not list is not heard; one the target does not list is dropped.
pub fn realign(m: &RssiMatrix, map: &[Option<usize>], not_heard: i16) -> RssiMatrix {
    let k = map.len();
    let mut values = vec![not_heard; m.rows * k];
    for r in 0..m.rows {
        let row = m.row(r);
        for (j, src) in map.iter().enumerate() {
            if let Some(s) = src {
                values[r * k + j] = row[*s];
            }
        }
    }
    RssiMatrix {
        rows: m.rows,
        k,
        values,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_aps_are_dropped_and_missing_ones_not_heard() {
        let src: Vec<String> = ["a", "b", "c"].map(String::from).to_vec();
        let dst: Vec<String> = ["c", "x", "a"].map(String::from).to_vec();
        let map = column_map(&src, &dst);
        assert_eq!(map, vec![Some(2), None, Some(0)]);
        let m = RssiMatrix {
            rows: 2,
            k: 3,
            values: vec![-40, -50, -60, -41, 127, -61],
        };
        let r = realign(&m, &map, 127);
        assert_eq!(r.values, vec![-60, 127, -40, -61, 127, -41]);
    }
}
