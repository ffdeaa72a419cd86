//! `model.json`: what a trained model is — its APs, cells, feature settings, input shapes,
//! networks and how it was trained.

use super::ModelError;
use crate::dataset::{coordinate_problem, Cell, ImageSpec};
use crate::features::{
    floor_dbm_problem, ColumnStats, FeatureSettings, Standardize, MIN_FLOOR_DBM,
};
use crate::nets::NetKind;
use crate::settings::calibration::{Calibration, TEMPERATURE_RANGE};
use crate::settings::TrainSettings;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Most photos a query may have in a model (a panorama of 100,000 is beyond any robot).
pub const MAX_PHOTOS_PER_QUERY: usize = 100_000;
/// Schema version of `model.json` this build writes and the only one it reads (2: training
/// recipes, the validation error, calibrated networks).
pub const MODEL_SCHEMA_VERSION: u32 = 2;

pub use crate::settings::{MAX_INPUT_SIDE, MIN_INPUT_SIDE};

/// Largest deviation of an AP's RSSI over the survey, in dB: half the span from the lowest
/// floor ([`MIN_FLOOR_DBM`]) to 0 dBm, the most any values in that span can deviate.
const MAX_STD_DB: f64 = -MIN_FLOOR_DBM / 2.0;

/// The configuration of a model directory (`model.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelConfig {
    /// Format version: [`MODEL_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// Version of wivi that trained the model.
    pub wivi_version: String,
    /// K, the number of logical APs the model reads.
    pub k: usize,
    /// The K AP ids (BSSIDs), in the column order of the WiFi planes.
    pub aps: Vec<String>,
    /// N, the number of cells.
    pub n_cells: usize,
    /// The cells (classes), in output order.
    pub cells: Vec<Cell>,
    /// How the WiFi features are computed.
    pub features: FeatureSettings,
    /// Survey statistics of each AP, present with `features.standardize = "survey"`.
    pub ap_stats: Option<ColumnStats>,
    /// M, scans per query.
    pub scans_per_query: usize,
    /// S, photos per query; `None` for a WiFi-only model.
    pub photos_per_query: Option<usize>,
    /// Size of each photo; `None` for a WiFi-only model.
    pub photo: Option<ImageSpec>,
    /// Side of every network input plane, in pixels.
    pub input_side: usize,
    /// The networks and their weights files.
    pub networks: Vec<NetworkEntry>,
    /// The settings the model was trained with (its seed included).
    pub training: TrainSettings,
    /// The survey the model was trained on.
    pub survey: SurveyInfo,
}

/// One network of a model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NetworkEntry {
    /// Which network.
    pub name: NetKind,
    /// Which of the network's ensemble members (0-based; `f_v` has
    /// [`TrainSettings::visual_members`] of them, `f_w` [`TrainSettings::wifi_members`],
    /// `f_wv` one): members of a network are listed in order and their outputs averaged.
    /// Absent for the first (and in models from before ensembles): 0.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub member: usize,
    /// Weights file, relative to the model directory.
    pub file: String,
    /// Input channels.
    pub in_channels: usize,
    /// How its training went.
    pub result: TrainResult,
}

/// Whether a count or index is 0: the value `model.json` leaves out (a network's first
/// member; no averaged epochs), as files from before those fields read.
fn is_zero(n: &usize) -> bool {
    *n == 0
}

/// The outcome of training one network (deterministic: no timings, so that the same inputs
/// and seed give the same `model.json`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainResult {
    /// Epochs run.
    pub epochs_run: usize,
    /// Epoch whose weights were kept (1-based; the best by the selection rule, else the
    /// last).
    pub best_epoch: usize,
    /// Training samples per epoch.
    pub train_samples: usize,
    /// Validation samples.
    pub val_samples: usize,
    /// Mean training cross-entropy of the kept epoch, in nats.
    pub train_loss: f64,
    /// Training accuracy of the kept epoch (share of samples classified right).
    pub train_accuracy: f64,
    /// Validation cross-entropy of the kept weights, in nats; `None` without validation.
    pub val_loss: Option<f64>,
    /// Validation accuracy of the kept weights.
    pub val_accuracy: Option<f64>,
    /// Mean validation error distance of the kept weights' argmax cell, in metres.
    pub val_error_m: Option<f64>,
    /// Temperature scaling of the network's logits and its calibration figures on the
    /// held-out samples; `None`: not calibrated (T = 1).
    pub calibration: Option<Calibration>,
    /// How many epochs' weights were averaged into the kept weights, the last ones run
    /// (`epochs_run − n + 1 … epochs_run`; [`TrainSettings::average_epochs`]); 0: the
    /// weights of `best_epoch` alone. The validation figures above are the kept weights';
    /// the training loss and accuracy are `best_epoch`'s (the mean was never trained on).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub averaged_epochs: usize,
}

impl TrainResult {
    /// Which weights were kept, in words: `epoch 8`, or `the mean of epochs 5–8`.
    pub fn kept(&self) -> String {
        match self.averaged_epochs {
            0 | 1 => format!("epoch {}", self.best_epoch),
            n => format!(
                "the mean of epochs {}–{}",
                self.epochs_run + 1 - n.min(self.epochs_run),
                self.epochs_run
            ),
        }
    }

    /// The temperature the network's logits are divided by (1 when not calibrated).
    pub fn temperature(&self) -> f64 {
        self.calibration.map_or(1.0, |c| c.temperature)
    }

    /// The figure that no training gives and why, if any (the report prints them): a
    /// loss or error below 0 or not a number, an accuracy beyond [0, 1], a kept epoch
    /// beyond those run.
    fn problem(&self) -> Option<(&'static str, String)> {
        // (name, value, whether it is a share in [0, 1] rather than a number ≥ 0)
        for (name, v, share) in [
            ("train_loss", Some(self.train_loss), false),
            ("val_loss", self.val_loss, false),
            ("val_error_m", self.val_error_m, false),
            ("train_accuracy", Some(self.train_accuracy), true),
            ("val_accuracy", self.val_accuracy, true),
        ] {
            let Some(v) = v else { continue };
            if !(v.is_finite() && v >= 0.0 && (!share || v <= 1.0)) {
                let what = if share {
                    "a share in [0, 1]"
                } else {
                    "a number ≥ 0"
                };
                return Some((name, format!("must be {what}, is {v}")));
            }
        }
        for (name, v) in self.calibration.iter().flat_map(Calibration::shares) {
            let Some(v) = v else { continue };
            if !(v.is_finite() && (0.0..=1.0).contains(&v)) {
                return Some((name, format!("must be a share in [0, 1], is {v}")));
            }
        }
        if self.best_epoch > self.epochs_run {
            return Some((
                "best_epoch",
                format!(
                    "is {}, beyond the {} epochs run",
                    self.best_epoch, self.epochs_run
                ),
            ));
        }
        (self.averaged_epochs > self.epochs_run).then(|| {
            (
                "averaged_epochs",
                format!(
                    "is {}, beyond the {} epochs run",
                    self.averaged_epochs, self.epochs_run
                ),
            )
        })
    }
}

/// Where a model's training data came from.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurveyInfo {
    /// The producer of the survey (`wivi-sim`, `uji-longterm`).
    pub source: String,
    /// Its scenario or campaign.
    pub scenario: String,
    /// Its day or month.
    pub day: String,
    /// Its scenario seed.
    pub seed: Option<u64>,
    /// K of the survey dataset, before the model's AP selection.
    pub k: usize,
    /// Records in the survey.
    pub records: usize,
}

impl ModelConfig {
    /// The (first) network entry for `kind`, if the model has it.
    pub fn network(&self, kind: NetKind) -> Option<&NetworkEntry> {
        self.networks.iter().find(|n| n.name == kind)
    }

    /// Whether the model has the visual networks `f_v` and `f_wv`.
    pub fn has_photos(&self) -> bool {
        self.photos_per_query.is_some()
    }

    /// Checks that the configuration is coherent; `path` is the `model.json` it came from.
    pub fn validate(&self, path: &Path) -> Result<(), ModelError> {
        let err = |field: &str, msg: String| Err(ModelError::new(path, field, msg));
        if self.schema_version != MODEL_SCHEMA_VERSION {
            return err(
                "schema_version",
                format!(
                    "unknown schema version {} (this wivi reads version {MODEL_SCHEMA_VERSION})",
                    self.schema_version
                ),
            );
        }
        if self.aps.is_empty() || self.k != self.aps.len() {
            return err(
                "k",
                format!("is {} but the model lists {} APs", self.k, self.aps.len()),
            );
        }
        let mut seen = std::collections::HashSet::new();
        if let Some(i) = self.aps.iter().position(|a| !seen.insert(a.as_str())) {
            return err(
                &format!("aps[{i}]"),
                format!("AP id \"{}\" is listed twice", self.aps[i]),
            );
        }
        if self.cells.is_empty() || self.n_cells != self.cells.len() {
            return err(
                "n_cells",
                format!(
                    "is {} but the model lists {} cells",
                    self.n_cells,
                    self.cells.len()
                ),
            );
        }
        if self.scans_per_query == 0 {
            return err("scans_per_query", "must be at least 1".into());
        }
        if self.input_side < MIN_INPUT_SIDE {
            return err(
                "input_side",
                format!(
                    "is {} pixels; LeNet needs at least {MIN_INPUT_SIDE}",
                    self.input_side
                ),
            );
        }
        if self.input_side > MAX_INPUT_SIDE {
            return err(
                "input_side",
                format!(
                    "is {} pixels, beyond the largest, {MAX_INPUT_SIDE}",
                    self.input_side
                ),
            );
        }
        for (i, c) in self.cells.iter().enumerate() {
            for (name, v) in [("x_m", c.x_m), ("y_m", c.y_m)] {
                if let Some(why) = coordinate_problem(v) {
                    return err(&format!("cells[{i}].{name}"), why);
                }
            }
        }
        match (&self.ap_stats, self.features.standardize) {
            (None, Standardize::Survey | Standardize::Pooled) => {
                return err(
                    "ap_stats",
                    "is missing: survey standardization needs each AP's statistics".into(),
                )
            }
            (Some(s), _) if s.mean_dbm.len() != self.k || s.std_db.len() != self.k => {
                return err(
                    "ap_stats",
                    format!(
                        "has {} means and {} deviations for K = {} APs",
                        s.mean_dbm.len(),
                        s.std_db.len(),
                        self.k
                    ),
                )
            }
            _ => {}
        }
        match (self.photos_per_query, self.photo) {
            (None, None) => {}
            (Some(s), Some(p)) => {
                if s == 0 {
                    return err("photos_per_query", "must be at least 1".into());
                }
                // Its networks take 3 channels a photo: past this the count overflows.
                if s > MAX_PHOTOS_PER_QUERY {
                    return err(
                        "photos_per_query",
                        format!("is {s}, more than {MAX_PHOTOS_PER_QUERY}"),
                    );
                }
                if p.channels != 3 {
                    return err(
                        "photo.channels",
                        format!("must be 3 (RGB), is {}", p.channels),
                    );
                }
                if p.width as usize != self.input_side || p.height as usize != self.input_side {
                    return err(
                        "photo",
                        format!(
                            "is {}×{} but the input side is {}",
                            p.width, p.height, self.input_side
                        ),
                    );
                }
            }
            _ => {
                return err(
                    "photos_per_query",
                    "and photo must both be set (visual model) or both be null (WiFi-only)".into(),
                )
            }
        }
        if let Err((field, msg)) = self.training.check() {
            return err(&format!("training.{field}"), msg);
        }
        if let Some(why) = floor_dbm_problem(self.features.floor_dbm as f64) {
            return err("features.floor_dbm", why);
        }
        if let Some(s) = &self.ap_stats {
            // Means of readings in [−150, 0] dBm and of the floor; deviations of the same.
            let (lo, hi) = (MIN_FLOOR_DBM, 0.0);
            if let Some(j) = s.std_db.iter().position(|&v| {
                let v = v as f64;
                !(v.is_finite() && (0.0..=MAX_STD_DB).contains(&v))
            }) {
                return err(
                    &format!("ap_stats.std_db[{j}]"),
                    format!(
                        "must be a deviation in 0…{MAX_STD_DB} dB, is {}",
                        s.std_db[j]
                    ),
                );
            }
            if let Some(j) = s.mean_dbm.iter().position(|&v| {
                let v = v as f64;
                !(v.is_finite() && (lo..=hi).contains(&v))
            }) {
                return err(
                    &format!("ap_stats.mean_dbm[{j}]"),
                    format!("must be a level in {lo}…{hi} dBm, is {}", s.mean_dbm[j]),
                );
            }
        }
        if self.network(NetKind::Wifi).is_none() {
            return err("networks", "lacks f_w".into());
        }
        let visual = self
            .networks
            .iter()
            .filter(|n| n.name == NetKind::Visual)
            .count();
        if self.has_photos() && visual != self.training.visual_members {
            return err(
                "networks",
                format!(
                    "lists {visual} f_v members where training.visual_members is {}",
                    self.training.visual_members
                ),
            );
        }
        let wifi = self
            .networks
            .iter()
            .filter(|n| n.name == NetKind::Wifi)
            .count();
        if wifi != self.training.wifi_members {
            return err(
                "networks",
                format!(
                    "lists {wifi} f_w members where training.wifi_members is {}",
                    self.training.wifi_members
                ),
            );
        }
        for (i, n) in self.networks.iter().enumerate() {
            let field = format!("networks[{i}]");
            let before = self.networks[..i]
                .iter()
                .filter(|o| o.name == n.name)
                .count();
            if n.member != before {
                return err(
                    &format!("{field}.member"),
                    if before == 0 {
                        format!(
                            "is {} for the first {} listed; it must be 0",
                            n.member, n.name
                        )
                    } else if self.networks[..i]
                        .iter()
                        .any(|o| o.name == n.name && o.member == n.member)
                    {
                        format!("{} member {} is listed twice", n.name, n.member)
                    } else {
                        format!(
                            "is {} where the next {} member is {before} (members are listed \
                             in order from 0)",
                            n.member, n.name
                        )
                    },
                );
            }
            if n.name.uses_photos() && !self.has_photos() {
                return err(
                    &field,
                    format!("{} needs photos but the model has none", n.name),
                );
            }
            let want = n.name.in_channels(self.photos_per_query.unwrap_or(0));
            if n.in_channels != want {
                return err(
                    &format!("{field}.in_channels"),
                    format!("is {} where {} takes {want}", n.in_channels, n.name),
                );
            }
            let t = n.result.temperature();
            let (t_lo, t_hi) = TEMPERATURE_RANGE;
            // (exp of the search's last ln T may pass the top by a rounding.)
            if !(t.is_finite() && t >= t_lo && t <= t_hi * (1.0 + 1e-12)) {
                return err(
                    &format!("{field}.result.calibration.temperature"),
                    format!("must be in {t_lo}…{t_hi}, the range calibration searches, is {t}"),
                );
            }
            if let Some((name, why)) = n.result.problem() {
                return err(&format!("{field}.result.{name}"), why);
            }
            if let Some(o) = self.networks[..i].iter().find(|o| o.file == n.file) {
                return err(
                    &format!("{field}.file"),
                    format!(
                        "\"{}\" is also {}'s: every network has a weights file of its own",
                        n.file,
                        o.name.member_name(o.member)
                    ),
                );
            }
            // A bare file name: the model directory has no subdirectories.
            if n.file.contains('/') || !crate::paths::stays_inside(&n.file) {
                return err(
                    &format!("{field}.file"),
                    format!("\"{}\" is not a file name in the model directory", n.file),
                );
            }
        }
        Ok(())
    }
}
