//! Calibration of a network's likelihoods: temperature scaling of its logits on held-out
//! samples (Guo et al., "On calibration of modern neural networks", ICML 2017), and the
//! expected calibration error that measures it (Naeini et al., AAAI 2015; 15 equal-width
//! confidence bins as Guo et al.).

use crate::dataset::Cell;
pub use crate::settings::calibration::{Calibration, NEAR_M, TEMPERATURE_RANGE};

/// Confidence bins of the expected calibration error (Guo et al. use 15).
pub const ECE_BINS: usize = 15;

/// Row-wise log-softmax of `logits / t` (`rows × classes`) as f64.
fn log_softmax_row(row: &[f32], t: f64, out: &mut Vec<f64>) {
    out.clear();
    let max = row.iter().fold(f32::NEG_INFINITY, |m, &v| m.max(v)) as f64;
    out.extend(row.iter().map(|&v| (v as f64 - max) / t));
    let lse = out.iter().map(|v| v.exp()).sum::<f64>().ln();
    for v in out.iter_mut() {
        *v -= lse;
    }
}

/// The argmax of a row of log-probabilities (the first of equal ones) and its value.
fn pick(log_p: &[f64]) -> (usize, f64) {
    log_p.iter().enumerate().fold(
        (0, f64::NEG_INFINITY),
        |b, (i, &v)| if v > b.1 { (i, v) } else { b },
    )
}

/// Mean cross-entropy of `softmax(logits / t)` for `labels`, in nats.
pub fn nll(logits: &[f32], classes: usize, labels: &[u32], t: f64) -> f64 {
    let mut buf = Vec::with_capacity(classes);
    let n = labels.len().max(1) as f64;
    logits
        .chunks_exact(classes)
        .zip(labels)
        .map(|(row, &y)| {
            log_softmax_row(row, t, &mut buf);
            -buf[y as usize]
        })
        .sum::<f64>()
        / n
}

/// The expected calibration error of (confidence, outcome) pairs: the sample-weighted mean
/// over [`ECE_BINS`] equal-width confidence bins of |share of outcomes − mean confidence|.
fn binned_error(pairs: impl Iterator<Item = (f64, bool)>) -> f64 {
    let mut conf = [0.0f64; ECE_BINS];
    let mut right = [0.0f64; ECE_BINS];
    let mut n = 0usize;
    for (p, hit) in pairs {
        let bin = ((p * ECE_BINS as f64) as usize).min(ECE_BINS - 1);
        conf[bin] += p;
        right[bin] += f64::from(u8::from(hit));
        n += 1;
    }
    (0..ECE_BINS)
        .map(|b| (right[b] - conf[b]).abs())
        .sum::<f64>()
        / n.max(1) as f64
}

/// Expected calibration error of `softmax(logits / t)` for `labels`: the sample-weighted
/// mean over [`ECE_BINS`] equal-width bins of the top probability of |accuracy − confidence|.
pub fn expected_calibration_error(logits: &[f32], classes: usize, labels: &[u32], t: f64) -> f64 {
    let mut buf = Vec::with_capacity(classes);
    binned_error(logits.chunks_exact(classes).zip(labels).map(|(row, &y)| {
        log_softmax_row(row, t, &mut buf);
        let (best, lp) = pick(&buf);
        (lp.exp(), best == y as usize)
    }))
}

/// Which cells are near which (`classes × classes`, row-major): on the same floor or area and
/// at most `radius_m` apart, centre to centre (as the soft targets count distance).
pub fn near_cells(cells: &[Cell], radius_m: f64) -> Vec<bool> {
    cells
        .iter()
        .flat_map(|a| {
            cells
                .iter()
                .map(move |b| a.area == b.area && (a.x_m - b.x_m).hypot(a.y_m - b.y_m) <= radius_m)
        })
        .collect()
}

/// Expected calibration error of `softmax(logits / t)` for `labels` with the likelihood near
/// the pick as the confidence: for each sample, the summed probability of the cells that
/// `near` (from [`near_cells`]) puts near its argmax cell, against whether its true cell is
/// one of them; the sample-weighted mean over [`ECE_BINS`] equal-width bins of |share near −
/// confidence|. A network trained toward soft targets spreads its likelihood over the
/// neighbours of its pick on purpose: the top-1 error then reads as underconfidence, this one
/// does not.
pub fn near_calibration_error(
    logits: &[f32],
    classes: usize,
    labels: &[u32],
    t: f64,
    near: &[bool],
) -> f64 {
    let mut buf = Vec::with_capacity(classes);
    binned_error(logits.chunks_exact(classes).zip(labels).map(|(row, &y)| {
        log_softmax_row(row, t, &mut buf);
        let near_pick = &near[pick(&buf).0 * classes..][..classes];
        let p: f64 = buf
            .iter()
            .zip(near_pick)
            .filter(|(_, &n)| n)
            .map(|(lp, _)| lp.exp())
            .sum();
        (p.min(1.0), near_pick[y as usize])
    }))
}

impl Calibration {
    /// `self` with the near-the-pick calibration errors of `logits` (those it was fitted
    /// on) before and after its temperature, `near` from [`near_cells`].
    pub fn with_near(
        mut self,
        logits: &[f32],
        classes: usize,
        labels: &[u32],
        near: &[bool],
    ) -> Self {
        self.near_ece_before = Some(near_calibration_error(logits, classes, labels, 1.0, near));
        self.near_ece_after = Some(near_calibration_error(
            logits,
            classes,
            labels,
            self.temperature,
            near,
        ));
        self
    }
}

/// The temperature minimizing the held-out cross-entropy of `logits` (`labels.len() ×
/// classes`), by golden-section search on log T (the loss is unimodal in 1/T), and the
/// figures before and after; `None` without samples.
pub fn calibrate(logits: &[f32], classes: usize, labels: &[u32]) -> Option<Calibration> {
    if labels.is_empty() || classes == 0 || logits.len() != labels.len() * classes {
        return None;
    }
    let f = |log_t: f64| nll(logits, classes, labels, log_t.exp());
    let (mut a, mut b) = (TEMPERATURE_RANGE.0.ln(), TEMPERATURE_RANGE.1.ln());
    let r = (5f64.sqrt() - 1.0) / 2.0;
    let (mut c, mut d) = (b - r * (b - a), a + r * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    // 60 steps shrink the interval by 0.618^60 ≈ 3e-13 of its ln-width.
    for _ in 0..60 {
        if fc < fd {
            b = d;
            (d, fd) = (c, fc);
            c = b - r * (b - a);
            fc = f(c);
        } else {
            a = c;
            (c, fc) = (d, fd);
            d = a + r * (b - a);
            fd = f(d);
        }
    }
    let t = ((a + b) / 2.0).exp();
    Some(Calibration {
        temperature: t,
        samples: labels.len(),
        nll_before: nll(logits, classes, labels, 1.0),
        nll_after: nll(logits, classes, labels, t),
        ece_before: expected_calibration_error(logits, classes, labels, 1.0),
        ece_after: expected_calibration_error(logits, classes, labels, t),
        near_ece_before: None,
        near_ece_after: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::train::augment::SampleRng;

    /// Logits of a classifier that is right 60 % of the time but puts `sharp` nats on its
    /// pick: overconfident for large `sharp`.
    fn overconfident(n: usize, classes: usize, sharp: f32) -> (Vec<f32>, Vec<u32>) {
        let mut rng = SampleRng::new(5);
        let mut logits = Vec::new();
        let mut labels = Vec::new();
        for _ in 0..n {
            let y = (rng.next_u64() % classes as u64) as usize;
            let pick = if rng.uniform() < 0.6 {
                y
            } else {
                (y + 1 + (rng.next_u64() % (classes as u64 - 1)) as usize) % classes
            };
            for c in 0..classes {
                logits.push(if c == pick { sharp } else { 0.0 });
            }
            labels.push(y as u32);
        }
        (logits, labels)
    }

    #[test]
    fn an_overconfident_network_gets_a_temperature_above_one_and_a_smaller_ece() {
        let (logits, labels) = overconfident(3000, 10, 12.0);
        let c = calibrate(&logits, 10, &labels).unwrap();
        assert!(c.temperature > 2.0, "{c:?}");
        assert!(
            c.nll_after < c.nll_before && c.ece_after < 0.02 && c.ece_before > 0.3,
            "{c:?}"
        );
        // The best temperature makes the top probability about the accuracy, 0.6:
        // e^(12/T) / (e^(12/T) + 9) = 0.6.
        let want = 12.0 / (0.6f64 * 9.0 / 0.4).ln();
        assert!(
            (c.temperature - want).abs() / want < 0.05,
            "{} {want}",
            c.temperature
        );
    }

    #[test]
    fn a_network_right_on_every_held_out_sample_is_not_sharpened() {
        let (logits, labels) = overconfident(500, 10, 3.0);
        // Make every pick right: the loss falls as T → 0, but T stays at 1.
        let right: Vec<f32> = logits
            .chunks_exact(10)
            .zip(&labels)
            .flat_map(|(_, &y)| (0..10).map(move |c| if c == y as usize { 3.0 } else { 0.0 }))
            .collect();
        let c = calibrate(&right, 10, &labels).unwrap();
        assert!((c.temperature - 1.0).abs() < 1e-6, "{c:?}");
        assert!((c.nll_before - c.nll_after).abs() < 1e-9, "{c:?}");
    }

    /// Ten cells 1 m apart along a corridor of floor "1", and one at the first's spot on
    /// floor "2".
    fn corridor() -> Vec<Cell> {
        let cell = |i: usize, x_m: f64, area: &str| Cell {
            id: format!("c{i}"),
            x_m,
            y_m: 0.0,
            area: Some(area.to_string()),
        };
        let mut cells: Vec<Cell> = (0..10).map(|i| cell(i, i as f64, "1")).collect();
        cells.push(cell(10, 0.0, "2"));
        cells
    }

    /// Logits of `classes` cells whose softmax is each `(cell, share)` of `at` and about 0
    /// elsewhere.
    fn logits_of(classes: usize, at: &[(usize, f64)]) -> Vec<f32> {
        let mut row = vec![-30.0f32; classes];
        for &(c, p) in at {
            row[c] = p.ln() as f32;
        }
        row
    }

    #[test]
    fn near_cells_are_those_of_the_same_area_within_the_radius() {
        let cells = corridor();
        let near = near_cells(&cells, NEAR_M);
        let n = cells.len();
        let row0: Vec<usize> = (0..n).filter(|&j| near[j]).collect();
        assert_eq!(row0, [0, 1, 2]);
        let row5: Vec<usize> = (0..n).filter(|&j| near[5 * n + j]).collect();
        assert_eq!(row5, [3, 4, 5, 6, 7]);
        // The cell of another floor at cell 0's spot is near only itself.
        assert!(near[10 * n + 10] && !near[10 * n] && !near[10]);
    }

    #[test]
    fn likelihood_spread_over_the_neighbours_is_calibrated_near_the_pick() {
        // Always right, with 0.4 on the true cell and 0.3 on each neighbour 1 m away: what
        // soft targets train toward. The top likelihood (0.4) reads as underconfidence, the
        // likelihood within 2 m of the pick (1.0) is right.
        let cells = corridor();
        let n = cells.len();
        let near = near_cells(&cells, NEAR_M);
        let (mut logits, mut labels) = (Vec::new(), Vec::new());
        for y in 1..9 {
            logits.extend(logits_of(n, &[(y - 1, 0.3), (y, 0.4), (y + 1, 0.3)]));
            labels.push(y as u32);
        }
        let top = expected_calibration_error(&logits, n, &labels, 1.0);
        let within = near_calibration_error(&logits, n, &labels, 1.0, &near);
        assert!((top - 0.6).abs() < 1e-3, "{top}");
        assert!(within < 1e-3, "{within}");
        let c = calibrate(&logits, n, &labels)
            .unwrap()
            .with_near(&logits, n, &labels, &near);
        assert_eq!(c.near_ece_before, Some(within));
        assert!(c.near_ece_after.is_some_and(|a| a < 0.05), "{c:?}");
    }

    #[test]
    fn a_confident_pick_far_from_the_truth_is_miscalibrated_near_the_pick() {
        // All the likelihood on one cell, 5 m from the truth on every other sample: the
        // likelihood near the pick is 1, the truth is near it half the time.
        let cells = corridor();
        let n = cells.len();
        let near = near_cells(&cells, NEAR_M);
        let (mut logits, mut labels) = (Vec::new(), Vec::new());
        for i in 0..100 {
            let y = 2 + i % 3;
            let pick = if i % 2 == 0 { y } else { y + 5 };
            logits.extend(logits_of(n, &[(pick, 1.0)]));
            labels.push(y as u32);
        }
        let within = near_calibration_error(&logits, n, &labels, 1.0, &near);
        assert!((within - 0.5).abs() < 1e-3, "{within}");
        // A neighbour 1 m off is near: the same picks 1 m off are calibrated.
        let off: Vec<u32> = labels.iter().map(|&y| y + 1).collect();
        let mut right = Vec::new();
        for &y in &labels {
            right.extend(logits_of(n, &[(y as usize, 1.0)]));
        }
        assert!(near_calibration_error(&right, n, &off, 1.0, &near) < 1e-3);
    }

    #[test]
    fn a_calibrated_network_keeps_a_temperature_near_one() {
        // Top logit e^s / (e^s + 9) = 0.6 → s = ln(13.5): already calibrated.
        let (logits, labels) = overconfident(4000, 10, 13.5f32.ln());
        let c = calibrate(&logits, 10, &labels).unwrap();
        assert!((c.temperature - 1.0).abs() < 0.1, "{c:?}");
        assert!(c.ece_before < 0.03, "{c:?}");
        assert!(calibrate(&[], 10, &[]).is_none());
    }
}
