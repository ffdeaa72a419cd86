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
    /// Expected calibration error of the likelihood within [`NEAR_M`] of the pick, before
    /// scaling: confidence the summed likelihood of the cells near the argmax cell, outcome
    /// whether the true cell is one of them (`crate::train::calibrate`). What soft targets
    /// train toward; absent in models from before it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub near_ece_before: Option<f64>,
    /// The same after scaling.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub near_ece_after: Option<f64>,
}

/// Radius of [`Calibration::near_ece_before`], in metres: a fix within 2 m counts as right
/// in every report's "≤ 2 m" share, so the likelihood a network gives to the cells within
/// 2 m of its pick should be the chance that the truth is there.
pub const NEAR_M: f64 = 2.0;

impl Calibration {
    /// The figures that must be shares in [0, 1], by their field under a training result.
    pub fn shares(&self) -> [(&'static str, Option<f64>); 4] {
        [
            ("calibration.ece_before", Some(self.ece_before)),
            ("calibration.ece_after", Some(self.ece_after)),
            ("calibration.near_ece_before", self.near_ece_before),
            ("calibration.near_ece_after", self.near_ece_after),
        ]
    }
}
