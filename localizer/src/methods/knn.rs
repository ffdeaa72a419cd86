//! k-nearest-neighbour fingerprinting, the classic WiFi baseline (Bahl and Padmanabhan,
//! RADAR, 2000): Euclidean distance between RSSI vectors in dBm, not-heard APs at a floor
//! value, position = mean of the k nearest fingerprints' positions.

use super::Estimate;
use crate::dataset::{align, Cell, Dataset, Manifest, Record};
use crate::metrics::Point;

/// Which fingerprints the neighbours are taken from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FingerprintSet {
    /// One per cell: the mean RSSI of all its survey scans (`knn`).
    CellMeans,
    /// Every survey scan on its own, at its cell's centre (`knn_scans`; the UJI README's
    /// reference k-NN).
    Scans,
}

/// Settings of a k-NN method.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct KnnSettings {
    /// Number of neighbours averaged.
    pub k: usize,
    /// Fingerprints to search.
    pub set: FingerprintSet,
}

impl Default for KnnSettings {
    /// k = 3 on cell means (k = 3 as in the UJI README's reference figure).
    fn default() -> Self {
        KnnSettings {
            k: 3,
            set: FingerprintSet::CellMeans,
        }
    }
}

/// Default RSSI given to an AP not heard, in dBm: the sensitivity floor of DESIGN.md.
pub const DEFAULT_FLOOR_DBM: f64 = -100.0;

/// RSSI fingerprints of a survey dataset, values relative to the floor (0 = not heard).
#[derive(Debug, Clone)]
pub struct Fingerprints {
    aps: Vec<String>,
    not_heard: i16,
    floor_dbm: f64,
    cells: Vec<Cell>,
    cell_means: Table,
    scans: Table,
}

/// Dense fingerprints: one row of K values per fingerprint, each at a cell.
#[derive(Debug, Clone, Default)]
struct Table {
    k: usize,
    values: Vec<f32>,
    squared_norms: Vec<f64>,
    cell: Vec<usize>,
}

impl Table {
    fn push(&mut self, row: &[f64], cell: usize) {
        self.values.extend(row.iter().map(|&v| v as f32));
        self.squared_norms
            .push(row.iter().map(|&v| (v as f32 as f64).powi(2)).sum());
        self.cell.push(cell);
    }

    fn len(&self) -> usize {
        self.cell.len()
    }

    /// Squared distance of row `r` to `q` (given by its non-zero entries and squared norm).
    fn distance2(&self, r: usize, nonzero: &[(usize, f64)], q_norm: f64) -> f64 {
        let row = &self.values[r * self.k..(r + 1) * self.k];
        let dot: f64 = nonzero.iter().map(|&(j, v)| v * row[j] as f64).sum();
        q_norm + self.squared_norms[r] - 2.0 * dot
    }

    /// The `k` rows nearest `q` (given by its non-zero entries and squared norm), nearest
    /// first, equal distances by row index.
    fn nearest(&self, nonzero: &[(usize, f64)], q_norm: f64, k: usize) -> Vec<usize> {
        let mut best: Vec<(f64, usize)> = Vec::with_capacity(k + 1);
        for r in 0..self.len() {
            let d2 = self.distance2(r, nonzero, q_norm);
            if best.len() < k || d2 < best[best.len() - 1].0 {
                let at = best.partition_point(|&(d, _)| d <= d2);
                best.insert(at, (d2, r));
                best.truncate(k);
            }
        }
        best.into_iter().map(|(_, r)| r).collect()
    }
}

impl Fingerprints {
    /// The fingerprints of `survey`: every scan and every cell's mean, not-heard APs at
    /// `floor_dbm`. Records without a cell are left out.
    pub fn new(survey: &Dataset, floor_dbm: f64) -> Fingerprints {
        let m = &survey.manifest;
        let k = m.k();
        let n = m.cells.len();
        let mut scans = Table {
            k,
            ..Default::default()
        };
        let mut sums = vec![0.0f64; n * k];
        let mut counts = vec![0usize; n];
        for r in &survey.records {
            let Some(cell) = r.cell else { continue };
            for s in 0..r.rssi.rows {
                let row = relative_row(r.rssi.row(s), m.not_heard, floor_dbm);
                for (acc, v) in sums[cell * k..(cell + 1) * k].iter_mut().zip(&row) {
                    *acc += v;
                }
                counts[cell] += 1;
                scans.push(&row, cell);
            }
        }
        let mut cell_means = Table {
            k,
            ..Default::default()
        };
        for c in (0..n).filter(|&c| counts[c] > 0) {
            let mean: Vec<f64> = sums[c * k..(c + 1) * k]
                .iter()
                .map(|s| s / counts[c] as f64)
                .collect();
            cell_means.push(&mean, c);
        }
        Fingerprints {
            aps: m.aps.clone(),
            not_heard: m.not_heard,
            floor_dbm,
            cells: m.cells.clone(),
            cell_means,
            scans,
        }
    }

    /// The survey's cells.
    pub fn cells(&self) -> &[Cell] {
        &self.cells
    }

    /// Why the records of a dataset with manifest `m` cannot be located with these
    /// fingerprints, if they cannot: other cells or no AP in common, as a model refuses them
    /// ([`align::mismatch`]).
    pub fn mismatch(&self, m: &Manifest) -> Option<String> {
        align::mismatch(align::Reference::Survey, &self.cells, &self.aps, m)
    }

    /// Number of fingerprints in `set`.
    pub fn len(&self, set: FingerprintSet) -> usize {
        self.table(set).len()
    }

    fn table(&self, set: FingerprintSet) -> &Table {
        match set {
            FingerprintSet::CellMeans => &self.cell_means,
            FingerprintSet::Scans => &self.scans,
        }
    }

    /// Column map from a query dataset's APs (`query_aps`) to the survey's, for [`Self::locate`].
    pub fn column_map(&self, query_aps: &[String]) -> Vec<Option<usize>> {
        align::column_map(query_aps, &self.aps)
    }

    /// The k-NN estimate for `record` of a dataset with not-heard value `not_heard`, its
    /// columns mapped by [`Self::column_map`]: the query is the mean of its scans; the position
    /// the mean of the k nearest fingerprints' cell centres; the area the most frequent among
    /// them (the nearest's on a tie). `None` when the survey has no fingerprints.
    pub fn locate(
        &self,
        record: &Record,
        map: &[Option<usize>],
        not_heard: i16,
        s: KnnSettings,
    ) -> Option<Estimate> {
        let table = self.table(s.set);
        if table.len() == 0 {
            return None;
        }
        let (nonzero, q_norm) = self.query(record, map, not_heard);
        let rows = table.nearest(&nonzero, q_norm, s.k.max(1));
        let cells: Vec<usize> = rows.iter().map(|&r| table.cell[r]).collect();
        let n = cells.len() as f64;
        let position = Point {
            x_m: cells.iter().map(|&c| self.cells[c].x_m).sum::<f64>() / n,
            y_m: cells.iter().map(|&c| self.cells[c].y_m).sum::<f64>() / n,
        };
        Some(Estimate {
            position,
            cell: None,
            area: most_frequent_area(cells.iter().map(|&c| &self.cells[c].area)),
        })
    }

    /// The query vector of `record`: the mean of its scans relative to the floor, as its
    /// non-zero entries and its squared norm (at the fingerprints' f32 precision).
    fn query(
        &self,
        record: &Record,
        map: &[Option<usize>],
        not_heard: i16,
    ) -> (Vec<(usize, f64)>, f64) {
        let rssi = align::realign(&record.rssi, map, not_heard);
        let k_aps = self.aps.len();
        let mut mean = vec![0.0f64; k_aps];
        for r in 0..rssi.rows {
            for (m, v) in mean
                .iter_mut()
                .zip(relative_row(rssi.row(r), not_heard, self.floor_dbm))
            {
                *m += v / rssi.rows as f64;
            }
        }
        // Fingerprints are stored in f32: compare the query at the same precision.
        let nonzero: Vec<(usize, f64)> = mean
            .iter()
            .map(|&v| v as f32 as f64)
            .enumerate()
            .filter(|&(_, v)| v != 0.0)
            .collect();
        let q_norm: f64 = nonzero.iter().map(|(_, v)| v * v).sum();
        (nonzero, q_norm)
    }

    /// A likelihood vector over the survey's cells for `record` (columns mapped by
    /// [`Self::column_map`]), from the distances d_c to the cell-mean fingerprints: a
    /// Gaussian kernel `p_c ∝ exp(−d_c² / 2h²)` whose bandwidth h is the distance to the
    /// `k`-th nearest cell (the nearest-neighbour bandwidth of kernel density estimation,
    /// Silverman 1986, §5.2), so the k nearest cells share most of the mass whatever the
    /// distances' scale. Cells without scans get 0; `None` when there are none at all.
    pub fn likelihood(
        &self,
        record: &Record,
        map: &[Option<usize>],
        not_heard: i16,
        k: usize,
    ) -> Option<Vec<f64>> {
        let table = &self.cell_means;
        if table.len() == 0 {
            return None;
        }
        let (nonzero, q_norm) = self.query(record, map, not_heard);
        let d2: Vec<f64> = (0..table.len())
            .map(|r| table.distance2(r, &nonzero, q_norm).max(0.0))
            .collect();
        let mut sorted = d2.clone();
        sorted.sort_by(f64::total_cmp);
        let h2 = sorted[k.clamp(1, sorted.len()) - 1].max(1.0);
        let d_min = sorted[0];
        let mut p = vec![0.0f64; self.cells.len()];
        for (r, &d) in d2.iter().enumerate() {
            // Shifted by the nearest distance: the same vector, no underflow.
            p[table.cell[r]] = (-(d - d_min) / (2.0 * h2)).exp();
        }
        let total: f64 = p.iter().sum();
        Some(p.into_iter().map(|v| v / total).collect())
    }

    /// The not-heard value of the survey dataset.
    pub fn not_heard(&self) -> i16 {
        self.not_heard
    }
}

/// A scan in dBm relative to the floor: `rssi − floor`, 0 where not heard.
fn relative_row(row: &[i16], not_heard: i16, floor_dbm: f64) -> Vec<f64> {
    row.iter()
        .map(|&v| {
            if v == not_heard {
                0.0
            } else {
                v as f64 - floor_dbm
            }
        })
        .collect()
}

/// The most frequent of `areas` (the first to reach the top count on a tie); `None` if none
/// is known.
fn most_frequent_area<'a>(areas: impl Iterator<Item = &'a Option<String>>) -> Option<String> {
    let known: Vec<&String> = areas.flatten().collect();
    let count = |a: &String| known.iter().filter(|&&b| b == a).count();
    let top = known.iter().map(|a| count(a)).max()?;
    known.iter().find(|a| count(a) == top).map(|a| (*a).clone())
}
