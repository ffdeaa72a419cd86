//! Calibration of a network's likelihoods: temperature scaling of its logits on held-out
//! samples (Guo et al., "On calibration of modern neural networks", ICML 2017), and the
//! expected calibration error that measures it (Naeini et al., AAAI 2015; 15 equal-width
//! confidence bins as Guo et al.).

pub use crate::settings::calibration::{Calibration, TEMPERATURE_RANGE};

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

/// Expected calibration error of `softmax(logits / t)` for `labels`: the sample-weighted
/// mean over [`ECE_BINS`] equal-width bins of the top probability of |accuracy − confidence|.
pub fn expected_calibration_error(logits: &[f32], classes: usize, labels: &[u32], t: f64) -> f64 {
    let mut conf = [0.0f64; ECE_BINS];
    let mut right = [0.0f64; ECE_BINS];
    let mut count = [0usize; ECE_BINS];
    let mut buf = Vec::with_capacity(classes);
    for (row, &y) in logits.chunks_exact(classes).zip(labels) {
        log_softmax_row(row, t, &mut buf);
        let (best, lp) =
            buf.iter().enumerate().fold(
                (0, f64::NEG_INFINITY),
                |b, (i, &v)| if v > b.1 { (i, v) } else { b },
            );
        let p = lp.exp();
        let bin = ((p * ECE_BINS as f64) as usize).min(ECE_BINS - 1);
        conf[bin] += p;
        right[bin] += f64::from(u8::from(best == y as usize));
        count[bin] += 1;
    }
    let n = labels.len().max(1) as f64;
    (0..ECE_BINS)
        .map(|b| (right[b] - conf[b]).abs())
        .sum::<f64>()
        / n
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
