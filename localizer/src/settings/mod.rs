//! Training settings: everything that makes a training run what it is, stored in the model
//! (`model.json` records them with the calibration each network got). Plain data below both
//! the model (which records them) and training (which follows them), so that neither
//! depends on the other's settings: `crate::train` re-exports them.

pub mod calibration;
pub mod recipe;

use crate::features::{floor_dbm_problem, FeatureSettings};
use recipe::{LrSchedule, PhotoAugment, Recipe, Selection, WifiAugment};
use serde::{Deserialize, Serialize};

/// Smallest input side LeNet takes: two conv-5 + pool-2 stages leave one pixel of 16.
pub const MIN_INPUT_SIDE: usize = 16;

/// Largest input side, in pixels: a sample's WiFi planes then take 16 MB and a batch of 32
/// about a gigabyte with LeNet's first activations (UJI's 620 BSSIDs, all kept, make 620;
/// wivi's photos 58).
pub const MAX_INPUT_SIDE: usize = 1024;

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
/// The robust recipe's [`TrainSettings::photo_order_from_deg`]: halfway between the floor
/// plan's axes.
pub const PHOTO_ORDER_FROM_DEG: f64 = -45.0;
/// The robust recipe's [`TrainSettings::label_spread_m`], in metres: about two thirds of the
/// default survey's point spacing (1.5–1.7 m), so a neighbouring point gets e^(−1.1) ≈ a
/// third of the surveyed point's target. Chosen over 0 and 2 m on `wivi sweep` days with
/// three training seeds (BENCHMARKS.md, "Robust learning", stop 13), never on test days.
pub const LABEL_SPREAD_M: f64 = 1.0;
/// The robust recipe's [`TrainSettings::lr_schedule`]: constant. Cosine annealing gave
/// better held-out survey figures and worse sweep days (BENCHMARKS.md, "Stop 14").
pub const LR_SCHEDULE: LrSchedule = LrSchedule::Constant;

/// The robust recipe's [`TrainSettings::visual_members`]: two `f_v`s from their own
/// streams, their likelihoods averaged. On `wivi sweep` days of the default scenario with
/// three training seeds (never its test days) `visual` went from 3.85 / 4.57 m (by day / at
/// night) to 3.04 / 4.20 m and `double_layer` stayed (BENCHMARKS.md, "Stop 18").
pub const VISUAL_MEMBERS: usize = 2;
/// The robust recipe's [`TrainSettings::average_epochs`]: the last four of the epochs.
pub const AVERAGE_EPOCHS: usize = 4;
/// Most [`TrainSettings::visual_members`]: each is a whole `f_v` training (about a quarter of
/// a default training's time).
pub const MAX_VISUAL_MEMBERS: usize = 8;
/// The robust recipe's [`TrainSettings::wifi_members`]: two `f_w`s. On `wivi sweep` days of
/// the default scenario with three training seeds (never its test days) the second member
/// took `wifi` from 1.14 to 1.06 m and `double_layer` from 0.93 to 0.90 m (BENCHMARKS.md,
/// "Stop 20"); since the networks train side by side it costs the default `wivi run` about
/// 7 s ("Stop 22"). On UJI three members helped too.
pub const WIFI_MEMBERS: usize = 2;
/// The robust recipe's [`TrainSettings::member_folds`].
pub const MEMBER_FOLDS: bool = false;
/// Most [`TrainSettings::wifi_members`]: each is a whole `f_w` training.
pub const MAX_WIFI_MEMBERS: usize = 8;

/// Largest [`recipe::WifiAugment::ap_move_m`], in metres: a floor's span (the dataset format
/// bounds coordinates far beyond any building; a move across a whole campus is no longer a
/// move within the building's WLAN).
pub const MAX_AP_MOVE_M: f64 = 1000.0;
/// Largest [`TrainSettings::label_spread_m`], in metres: beyond a building's corridor width
/// the targets no longer say where the sample was.
pub const MAX_LABEL_SPREAD_M: f64 = 10.0;
/// Most samples in a mini-batch: a batch of the visual networks' inputs takes about 0.2 MB a
/// sample at 58 × 58 (f_wv: 16 planes), so 4096 of them about 1 GB with their activations'
/// share; the paper's recipe uses 32.
pub const MAX_BATCH_SIZE: usize = 4096;
/// Largest σ of the WiFi augmentation's per-AP offset and per-reading noise, in dB: three
/// times the largest shadowing σ of the indoor models (ITU-R P.1238 and multi-wall fits give
/// 3–10 dB); beyond, every reading is noise and lands on the floor or 0 dBm.
pub const MAX_RSSI_SIGMA_DB: f64 = 30.0;

/// How to train a model from a survey dataset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainSettings {
    /// The recipe these settings started from (the report names it); the fields below are
    /// what was used.
    pub recipe: Recipe,
    /// Most passes over the training samples (early stopping may end sooner).
    pub epochs: usize,
    /// Samples per mini-batch.
    pub batch_size: usize,
    /// Epochs over which the learning rate rises linearly from one step's share to its
    /// value (Goyal et al., "Accurate, large minibatch SGD", 2017): the first updates of a
    /// freshly initialized network on perturbed samples are the ones that can kill its
    /// ReLUs. 0: none (the paper).
    pub warmup_epochs: usize,
    /// AdamW learning rate (Loshchilov & Hutter 2019; 1e-3 is Adam's default, Kingma & Ba).
    pub learning_rate: f64,
    /// How the learning rate changes after the warm-up, over the `epochs` (early stopping
    /// does not shorten the schedule). Absent in models from before it existed: constant.
    #[serde(default)]
    pub lr_schedule: LrSchedule,
    /// AdamW decoupled weight decay (0.01, PyTorch's and candle-nn's default).
    pub weight_decay: f64,
    /// (WiFi group, photo group) pairs drawn per surveyed point; `None` for all of them
    /// (the paper's 100 × 100). A WiFi-only model draws WiFi groups.
    pub pairs_per_point: Option<usize>,
    /// Share of each point's WiFi groups and photo groups held out for validation (the last
    /// WiFi groups in time; photo groups spread around the ring), so validation samples
    /// share no scan or photo with training.
    pub val_fraction: f64,
    /// Epochs without better validation figures (by `selection`) before training stops.
    pub patience: usize,
    /// Which epoch's weights are kept.
    pub selection: Selection,
    /// Whether each network's logits are temperature-scaled on the validation groups
    /// (Guo et al., "On calibration of modern neural networks", ICML 2017), so that its
    /// outputs are calibrated likelihoods before the Hadamard product.
    pub calibrate: bool,
    /// Perturbations of the training samples' WiFi matrices.
    pub wifi_augment: WifiAugment,
    /// Perturbations of the training samples' photos.
    pub photo_augment: PhotoAugment,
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
    /// The heading, in degrees counter-clockwise from the floor plan's x axis, from which a
    /// query's photos are put in heading order for the networks
    /// ([`crate::features::photos::canonical_order`]). The robust default −45°: floor plans
    /// are drawn with their corridors along the axes, so a robot driving a corridor faces
    /// within a few degrees of a multiple of 90°; an order starting there (0°, wivi's first
    /// order, kept by the paper's recipe, which says none) puts those queries on its seam,
    /// where a degree of heading noise turns the four photos by one slot. Absent in models
    /// from before it existed: 0°.
    #[serde(default)]
    pub photo_order_from_deg: f64,
    /// Spread of the training targets over the floor, in metres: 0 trains on the surveyed
    /// cell alone (one-hot cross-entropy, the paper); σ > 0 gives every cell of the same
    /// floor or area a target share ∝ exp(−d² / 2σ²), d its distance from the surveyed cell
    /// (soft labels for ordered classes: Díaz & Marathe, "Soft labels for ordinal
    /// regression", CVPR 2019). The cells are places on a floor, so a near miss is a smaller
    /// error than a far one, and a place between surveyed points (most test positions) looks
    /// like its neighbours. Absent in models from before it existed: 0.
    #[serde(default)]
    pub label_spread_m: f64,
    /// How many `f_v` networks are trained, each from its own initialization, shuffles and
    /// perturbations (the same samples), and `p_v` is the mean of their calibrated outputs
    /// (a deep ensemble: Lakshminarayanan et al., "Simple and scalable predictive uncertainty
    /// estimation using deep ensembles", NeurIPS 2017). Where `f_v` goes wrong three months
    /// later depends on its seed more than on any recipe change tried, and averaging seeds
    /// helps it (BENCHMARKS.md, "Stop 17", "Stop 18"). The paper trains one. Absent in models
    /// from before it existed: 1.
    #[serde(default = "one")]
    pub visual_members: usize,
    /// How many `f_w` networks are trained, each from its own initialization, shuffles and
    /// perturbations, and `p_w` is the mean of their calibrated outputs: the ensemble of
    /// [`TrainSettings::visual_members`] for the WiFi network. The paper trains one. Absent
    /// in models from before it existed: 1.
    #[serde(default = "one")]
    pub wifi_members: usize,
    /// Whether each ensemble member holds out its own validation fold: member `i` the run of
    /// WiFi groups that ends `i` runs before the last (in time) and the photo groups moved
    /// `i` steps round the ring (`train::association::split_time`, `split_spread`). Member 0
    /// keeps the one-member model's fold, so its network is the same byte for byte; the
    /// members together train on more of the survey than any one does (as in cross-validation
    /// ensembles: Krogh & Vedelsby, "Neural network ensembles, cross validation, and active
    /// learning", NIPS 1994). `false`: every member holds out the same groups. Absent in
    /// models from before it existed: `false`.
    #[serde(default)]
    pub member_folds: bool,
    /// Over how many of the last epochs each network's weights are averaged (stochastic
    /// weight averaging: Izmailov et al., "Averaging weights leads to wider optima and better
    /// generalization", UAI 2018): the weights after each of the last N epochs run (all of
    /// them when fewer ran; early stopping ends the run) are summed and divided by their
    /// count, and the mean is kept when the selection rule prefers it to the best single
    /// epoch on the held-out samples (always, with `selection = "last"`). With a constant
    /// learning rate the last epochs' weights wander around a minimum of the training loss;
    /// their mean sits nearer its flat centre, which moves less when the inputs do. A
    /// LeNet has no batch normalization, so the mean needs no statistics recomputed. 0 or 1:
    /// one epoch's weights (the paper). Absent in models from before it existed: 0.
    #[serde(default)]
    pub average_epochs: usize,
    /// Side of the network inputs, in pixels; `None`: the photos' side, or for a WiFi-only
    /// model K (at least 16, the smallest side LeNet takes).
    pub input_side: Option<usize>,
    /// How the WiFi features are computed.
    pub features: FeatureSettings,
    /// Threads for the convolution kernels and for making the inputs, shared out among the
    /// networks that train side by side (a lane a thread, up to a lane a network);
    /// `None`: every core. Results do not depend on it, so it is not stored in
    /// the model.
    #[serde(skip)]
    pub threads: Option<usize>,
}

/// One `f_v` (models from before [`TrainSettings::visual_members`]).
fn one() -> usize {
    1
}

impl TrainSettings {
    /// The settings of `recipe`, every other field at its default.
    pub fn for_recipe(recipe: Recipe) -> Self {
        match recipe {
            Recipe::Robust => TrainSettings::default(),
            Recipe::Paper => TrainSettings {
                recipe,
                val_fraction: 0.0,
                warmup_epochs: 0,
                lr_schedule: LrSchedule::Constant,
                selection: Selection::Last,
                calibrate: false,
                wifi_augment: WifiAugment::NONE,
                photo_augment: PhotoAugment::NONE,
                photo_order_from_deg: 0.0,
                label_spread_m: 0.0,
                visual_members: 1,
                wifi_members: 1,
                member_folds: false,
                average_epochs: 0,
                ..TrainSettings::default()
            },
        }
    }

    /// The field that is out of range and why, if any (names as in `model.json`'s
    /// `training` and a scenario's `[train]`). Every number has a stated range (MODEL.md,
    /// "Settings and their ranges"): beyond it a value is a mistake that would train on
    /// NaN, abort on memory or write a model that cannot be loaded.
    pub fn check(&self) -> Result<(), (String, String)> {
        let bad = |f: &str, m: String| Err((f.to_string(), m));
        let finite_at_least = |v: f64, lo: f64| v.is_finite() && v >= lo;
        for (name, v) in [
            ("epochs", self.epochs),
            ("batch_size", self.batch_size),
            // (0 was taken as 1.)
            ("patience", self.patience),
            ("max_aps", self.max_aps),
            ("scans_per_query", self.scans_per_query),
            ("photos_per_query", self.photos_per_query),
            ("visual_members", self.visual_members),
            ("wifi_members", self.wifi_members),
        ] {
            if v == 0 {
                return bad(name, "must be at least 1".into());
            }
        }
        for (name, v, max, net) in [
            (
                "visual_members",
                self.visual_members,
                MAX_VISUAL_MEMBERS,
                "f_v",
            ),
            ("wifi_members", self.wifi_members, MAX_WIFI_MEMBERS, "f_w"),
        ] {
            if v > max {
                return bad(
                    name,
                    format!("must be at most {max} (each is a whole {net} training), is {v}"),
                );
            }
        }
        if self.pairs_per_point == Some(0) {
            return bad("pairs_per_point", "must be at least 1".into());
        }
        if self.batch_size > MAX_BATCH_SIZE {
            return bad(
                "batch_size",
                format!(
                    "must be at most {MAX_BATCH_SIZE} samples (a batch is held in memory), is {}",
                    self.batch_size
                ),
            );
        }
        if self.warmup_epochs > self.epochs {
            return bad(
                "warmup_epochs",
                format!(
                    "must be at most the {} epochs, is {}",
                    self.epochs, self.warmup_epochs
                ),
            );
        }
        if let Some(side) = self.input_side {
            if !(MIN_INPUT_SIDE..=MAX_INPUT_SIDE).contains(&side) {
                return bad(
                    "input_side",
                    format!(
                        "must be {MIN_INPUT_SIDE}…{MAX_INPUT_SIDE} pixels (LeNet's smallest; \
                         beyond the largest a batch of inputs takes gigabytes), is {side}"
                    ),
                );
            }
        }
        // AdamW moves each weight by about the learning rate per step, and multiplies it by
        // 1 − rate × decay: beyond 1 either destroys the weights.
        if !(self.learning_rate.is_finite()
            && self.learning_rate > 0.0
            && self.learning_rate <= 1.0)
        {
            return bad(
                "learning_rate",
                format!("must be a rate in (0, 1], is {}", self.learning_rate),
            );
        }
        if !(finite_at_least(self.weight_decay, 0.0) && self.weight_decay <= 1.0) {
            return bad(
                "weight_decay",
                format!("must be a number in [0, 1], is {}", self.weight_decay),
            );
        }
        if !(self.val_fraction.is_finite() && (0.0..1.0).contains(&self.val_fraction)) {
            return bad(
                "val_fraction",
                format!("must be a share in [0, 1), is {}", self.val_fraction),
            );
        }
        let from = self.photo_order_from_deg;
        if !(from.is_finite() && (-360.0..=360.0).contains(&from)) {
            return bad(
                "photo_order_from_deg",
                format!("must be a heading in [-360, 360] degrees, is {from}"),
            );
        }
        let spread = self.label_spread_m;
        if !(spread.is_finite() && (0.0..=MAX_LABEL_SPREAD_M).contains(&spread)) {
            return bad(
                "label_spread_m",
                format!("must be a distance in [0, {MAX_LABEL_SPREAD_M}] metres, is {spread}"),
            );
        }
        if let Some(why) = floor_dbm_problem(self.features.floor_dbm as f64) {
            return bad("floor_dbm", why);
        }
        let w = &self.wifi_augment;
        let p = &self.photo_augment;
        for (name, v, range) in [
            ("ap_vanish_max", w.ap_vanish_max, Share),
            ("missed_reading", w.missed_reading, Share),
            ("ap_move_max", w.ap_move_max, Share),
            ("ap_move_m", w.ap_move_m, UpTo(MAX_AP_MOVE_M, " m")),
            (
                "ap_offset_db",
                w.ap_offset_db,
                UpTo(MAX_RSSI_SIGMA_DB, " dB"),
            ),
            (
                "scan_noise_db",
                w.scan_noise_db,
                UpTo(MAX_RSSI_SIGMA_DB, " dB"),
            ),
            ("exposure_stops", p.exposure_stops, UpTo(4.0, " stops")),
            (
                "white_balance_stops",
                p.white_balance_stops,
                UpTo(2.0, " stops"),
            ),
            ("contrast", p.contrast, UpTo(1.0, "")),
            ("noise", p.noise, UpTo(1.0, " of full scale")),
            ("occlusion", p.occlusion, Share),
            ("blur_px", p.blur_px, UpTo(8.0, " pixels")),
            ("shade", p.shade, Share),
        ] {
            match range {
                Share if !(v.is_finite() && (0.0..1.0).contains(&v)) => {
                    return bad(name, format!("must be a share in [0, 1), is {v}"));
                }
                UpTo(..) if !finite_at_least(v, 0.0) => {
                    return bad(name, format!("must be a number ≥ 0, is {v}"));
                }
                UpTo(max, unit) if v > max => {
                    return bad(name, format!("must be at most {max}{unit}, is {v}"));
                }
                _ => {}
            }
        }
        if !finite_at_least(p.viewpoint_m, 0.0) {
            return bad(
                "viewpoint_m",
                format!("must be a number ≥ 0, is {}", p.viewpoint_m),
            );
        }
        if p.viewpoint_m > 0.5 * recipe::VIEW_DEPTH_M {
            return bad(
                "viewpoint_m",
                format!(
                    "must be at most {} m (half the scene depth the warp assumes), is {}",
                    0.5 * recipe::VIEW_DEPTH_M,
                    p.viewpoint_m
                ),
            );
        }
        if p.shift_px > 8 {
            return bad(
                "shift_px",
                format!("must be at most 8 pixels, is {}", p.shift_px),
            );
        }
        Ok(())
    }
}

/// The range of an augmentation setting in [`TrainSettings::check`].
#[derive(Clone, Copy)]
enum Range {
    /// A share, in [0, 1).
    Share,
    /// From 0 to this value, in this unit (with its leading space).
    UpTo(f64, &'static str),
}
use Range::{Share, UpTo};

impl Default for TrainSettings {
    /// The robust recipe.
    fn default() -> Self {
        TrainSettings {
            recipe: Recipe::Robust,
            epochs: 30,
            batch_size: 32,
            warmup_epochs: 1,
            learning_rate: 1e-3,
            lr_schedule: LR_SCHEDULE,
            weight_decay: 1e-2,
            pairs_per_point: Some(DEFAULT_PAIRS_PER_POINT),
            val_fraction: 0.2,
            patience: 5,
            selection: Selection::ValError,
            calibrate: true,
            wifi_augment: WifiAugment::default(),
            photo_augment: PhotoAugment::default(),
            seed: 1,
            wifi_only: false,
            max_aps: DEFAULT_MAX_APS,
            scans_per_query: DEFAULT_SCANS_PER_QUERY,
            photos_per_query: DEFAULT_PHOTOS_PER_QUERY,
            photo_order_from_deg: PHOTO_ORDER_FROM_DEG,
            label_spread_m: LABEL_SPREAD_M,
            visual_members: VISUAL_MEMBERS,
            wifi_members: WIFI_MEMBERS,
            member_folds: MEMBER_FOLDS,
            average_epochs: AVERAGE_EPOCHS,
            input_side: None,
            features: FeatureSettings::default(),
            threads: None,
        }
    }
}
