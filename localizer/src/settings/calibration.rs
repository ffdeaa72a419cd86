//! What a network's temperature scaling found ([`Calibration`], recorded in `model.json`)
//! and the range it searches; the fitting itself is training's
//! (`crate::train::calibrate`).

use serde::{Deserialize, Serialize};

/// Smallest and largest temperature searched. Never below 1: the held-out groups come from
/// the survey itself (the same day, the same surveyed spots), which is easier than any later
/// query between the spots; a network that separates them perfectly would be sharpened
/// without bound (T → 0), making one confident network overrule the others in the
/// Hadamard product exactly when the building has changed. Scaling only ever softens.
pub const TEMPERATURE_RANGE: (f64, f64) = (1.0, 50.0);

/// How a network's outputs were calibrated, measured on the held-out samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Calibration {
    /// T: the likelihoods are `softmax(logits / T)`.
    pub temperature: f64,
    /// Held-out samples it was fitted and measured on.
    pub samples: usize,
    /// Mean held-out cross-entropy before scaling (T = 1), in nats.
    pub nll_before: f64,
    /// Mean held-out cross-entropy after scaling, in nats.
    pub nll_after: f64,
    /// Expected calibration error before scaling (share, 0 = calibrated).
    pub ece_before: f64,
    /// Expected calibration error after scaling.
    pub ece_after: f64,
}
