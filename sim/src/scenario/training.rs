//! The `[train]` table: how an end-to-end run (`wivi run`) trains the localizer on the
//! survey. Every field left out keeps the localizer's default (`wivi train --help`); M and S
//! come from the `[test]` protocol, the seed from `[seeds]`.
//!
//! The simulator only reads the table: it never trains, and does not depend on the
//! localizer. Its names and ranges are checked, and it is turned into the localizer's
//! settings, by the `wivi` crate (`wivi::training_table`), which knows both sides.

use serde::{Deserialize, Serialize};

/// (WiFi group, photo group) pairs drawn per surveyed point: a count, or `"all"`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum PairCount {
    /// This many pairs.
    Count(usize),
    /// A word; only `"all"` (every pair, the paper's 100 × 100) is valid.
    Word(String),
}

/// The `[train]` table of a scenario.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrainingSpec {
    /// The training recipe the other fields start from: `robust` (default) or `paper`.
    pub recipe: Option<String>,
    /// Most passes over the training samples (early stopping may end sooner).
    pub epochs: Option<usize>,
    /// Pairs drawn per surveyed point.
    pub pairs_per_point: Option<PairCount>,
    /// Samples per mini-batch.
    pub batch_size: Option<usize>,
    /// Epochs of linear learning-rate warm-up.
    pub warmup_epochs: Option<usize>,
    /// AdamW learning rate.
    pub learning_rate: Option<f64>,
    /// How the learning rate changes after the warm-up: `constant`, `cosine`.
    pub lr_schedule: Option<String>,
    /// AdamW weight decay.
    pub weight_decay: Option<f64>,
    /// Share of each point's WiFi and photo groups held out for validation, in [0, 1).
    pub val_fraction: Option<f64>,
    /// Epochs without better validation figures before training stops.
    pub patience: Option<usize>,
    /// Which epoch is kept: `last`, `val_loss`, `val_error`.
    pub selection: Option<String>,
    /// Whether the networks' logits are temperature-scaled on the validation groups.
    pub calibrate: Option<bool>,
    /// Largest share of the APs that vanish from a training sample, in [0, 1).
    pub ap_vanish_max: Option<f64>,
    /// Standard deviation of a training sample's per-AP offset, in dB.
    pub ap_offset_db: Option<f64>,
    /// Standard deviation of a training reading's noise, in dB.
    pub scan_noise_db: Option<f64>,
    /// Probability that a training reading is missed, in [0, 1).
    pub missed_reading: Option<f64>,
    /// Largest share of APs moved in a training sample, in [0, 1).
    pub ap_move_max: Option<f64>,
    /// Farthest a moved AP's readings are taken from, metres.
    pub ap_move_m: Option<f64>,
    /// Standard deviation of a training photo's exposure change, in stops.
    pub exposure_stops: Option<f64>,
    /// Standard deviation of a training photo's per-channel gain, in stops.
    pub white_balance_stops: Option<f64>,
    /// Standard deviation of a training photo's contrast factor around 1.
    pub contrast: Option<f64>,
    /// Standard deviation of a training photo's pixel noise, in units of full scale.
    pub photo_noise: Option<f64>,
    /// Largest shift of a training photo, in pixels.
    pub shift_px: Option<usize>,
    /// Probability that a training photo gets a person-sized flat patch, in [0, 1).
    pub occlusion: Option<f64>,
    /// Largest Gaussian blur σ of a training photo, in pixels.
    pub blur_px: Option<f64>,
    /// Probability that a training photo gets a window-sized region darkened, in [0, 1).
    pub shade: Option<f64>,
    /// Heading in degrees from which a query's photos are ordered for the networks.
    pub photo_order_from_deg: Option<f64>,
    /// Spread of the training targets over the floor, metres (0: the surveyed cell only).
    pub label_spread_m: Option<f64>,
    /// Largest displacement from the surveyed spot a training photo is warped for, metres.
    pub viewpoint_m: Option<f64>,
    /// How many `f_v` networks are trained and averaged (an ensemble), 1–8.
    pub visual_members: Option<usize>,
    /// How many `f_w` networks are trained and averaged (an ensemble), 1–8.
    pub wifi_members: Option<usize>,
    /// Whether each ensemble member holds out its own validation fold.
    pub member_folds: Option<bool>,
    /// Over how many of the last epochs each network's weights are averaged (0: none).
    pub average_epochs: Option<usize>,
    /// Most APs the model keeps.
    pub max_aps: Option<usize>,
    /// RSSI given to an AP not heard, in dBm.
    pub floor_dbm: Option<f32>,
    /// Where each AP's mean and deviation come from (`per_query`, `survey`, `pooled`).
    pub standardize: Option<String>,
    /// How the WiFi planes are made square (`zero_rows`, `zero_before_dft`).
    pub padding: Option<String>,
}
