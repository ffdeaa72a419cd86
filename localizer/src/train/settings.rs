//! Training settings: everything that makes a training run what it is, stored in the model.

use crate::features::FeatureSettings;
use serde::{Deserialize, Serialize};

/// RSSI scans per query, M (paper, section "Experiment platform": M = 10).
pub const DEFAULT_SCANS_PER_QUERY: usize = 10;
/// Photos per query, S (paper: S = 4, spaced 90° apart).
pub const DEFAULT_PHOTOS_PER_QUERY: usize = 4;
/// (WiFi group, photo group) pairs drawn per surveyed point by default: 2 % of the paper's
/// 100 × 100, enough for LeNet to see every group of a point about twice per epoch.
pub const DEFAULT_PAIRS_PER_POINT: usize = 200;
/// Most APs a model keeps; beyond, the ones heard in the most survey scans: the paper's
/// K = 58 (section "Experiment platform"). It bounds the planes (max(M, K)² floats each) and
/// the first linear layer for datasets such as UJI's 620 BSSIDs (182 ever heard in month 01,
/// about 50 often), where K = 58 also localized better than 128 (BENCHMARKS.md, fusion's
/// UJI figures) and trains about 6× faster.
pub const DEFAULT_MAX_APS: usize = 58;

/// How to train a model from a survey dataset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainSettings {
    /// Most passes over the training samples (early stopping may end sooner).
    pub epochs: usize,
    /// Samples per mini-batch.
    pub batch_size: usize,
    /// AdamW learning rate (Loshchilov & Hutter 2019; 1e-3 is Adam's default, Kingma & Ba).
    pub learning_rate: f64,
    /// AdamW decoupled weight decay (0.01, PyTorch's and candle-nn's default).
    pub weight_decay: f64,
    /// (WiFi group, photo group) pairs drawn per surveyed point; `None` for all of them
    /// (the paper's 100 × 100). A WiFi-only model draws WiFi groups.
    pub pairs_per_point: Option<usize>,
    /// Share of each point's WiFi groups and photo groups held out for validation (the last
    /// ones in time and angle), so validation samples share no scan or photo with training.
    pub val_fraction: f64,
    /// Epochs without a better validation loss before training stops.
    pub patience: usize,
    /// Seed of the pair draw, the shuffles and the weight initialization.
    pub seed: u64,
    /// Train `f_w` only (for WiFi-only datasets such as UJI's).
    pub wifi_only: bool,
    /// Most APs the model keeps (see [`DEFAULT_MAX_APS`]).
    pub max_aps: usize,
    /// M, scans per query.
    pub scans_per_query: usize,
    /// S, photos per query.
    pub photos_per_query: usize,
    /// Side of the network inputs, in pixels; `None`: the photos' side, or for a WiFi-only
    /// model K (at least 16, the smallest side LeNet takes).
    pub input_side: Option<usize>,
    /// How the WiFi features are computed.
    pub features: FeatureSettings,
    /// Threads for the convolution kernels and for making the inputs; `None`: every core.
    /// Results do not depend on it, so it is not stored in the model.
    #[serde(skip)]
    pub threads: Option<usize>,
}

impl Default for TrainSettings {
    fn default() -> Self {
        TrainSettings {
            epochs: 30,
            batch_size: 32,
            learning_rate: 1e-3,
            weight_decay: 1e-2,
            pairs_per_point: Some(DEFAULT_PAIRS_PER_POINT),
            val_fraction: 0.2,
            patience: 5,
            seed: 1,
            wifi_only: false,
            max_aps: DEFAULT_MAX_APS,
            scans_per_query: DEFAULT_SCANS_PER_QUERY,
            photos_per_query: DEFAULT_PHOTOS_PER_QUERY,
            input_side: None,
            features: FeatureSettings::default(),
            threads: None,
        }
    }
}
