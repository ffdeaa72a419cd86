//! The `[train]` table: how an end-to-end run (`wivi run`) trains the localizer on the
//! survey. Every field left out keeps the localizer's default (`wivi train --help`); M and S
//! come from the `[test]` protocol, the seed from `[seeds]`.

use super::{Seeds, TestSettings};
use serde::{Deserialize, Serialize};
use wivi_localizer::features::{Padding, Standardize};
use wivi_localizer::train::{LrSchedule, Recipe, RecipeOverrides, Selection, TrainSettings};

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
    /// Heading in degrees from which a query's photos are ordered for the networks.
    pub photo_order_from_deg: Option<f64>,
    /// Spread of the training targets over the floor, metres (0: the surveyed cell only).
    pub label_spread_m: Option<f64>,
    /// Largest displacement from the surveyed spot a training photo is warped for, metres.
    pub viewpoint_m: Option<f64>,
    /// Most APs the model keeps.
    pub max_aps: Option<usize>,
    /// RSSI given to an AP not heard, in dBm.
    pub floor_dbm: Option<f32>,
    /// Where each AP's mean and deviation come from (`per_query`, `survey`).
    pub standardize: Option<Standardize>,
    /// How the WiFi planes are made square (`zero_rows`, `zero_before_dft`).
    pub padding: Option<Padding>,
}

impl TrainingSpec {
    /// The field that is out of range and why, if any (names relative to `[train]`).
    pub fn check(&self) -> Result<(), (String, String)> {
        let bad = |f: &str, m: String| Err((f.to_string(), m));
        if let Some(r) = self
            .recipe
            .as_deref()
            .filter(|r| Recipe::from_name(r).is_none())
        {
            return bad(
                "recipe",
                format!("\"{r}\" is not a recipe (recipes: \"robust\", \"paper\")"),
            );
        }
        if let Some(r) = self
            .selection
            .as_deref()
            .filter(|r| Selection::from_name(r).is_none())
        {
            return bad(
                "selection",
                format!(
                    "\"{r}\" is not a selection rule (rules: \"val_error\", \"val_loss\", \"last\")"
                ),
            );
        }
        if let Some(r) = self
            .lr_schedule
            .as_deref()
            .filter(|r| LrSchedule::from_name(r).is_none())
        {
            return bad(
                "lr_schedule",
                format!("\"{r}\" is not a schedule (schedules: \"cosine\", \"constant\")"),
            );
        }
        if let Some(PairCount::Word(w)) = &self.pairs_per_point {
            if w != "all" {
                return bad(
                    "pairs_per_point",
                    format!("must be a count or \"all\", is \"{w}\""),
                );
            }
        }
        // Every range as the localizer checks a model's settings; its field names are this
        // table's, but the photo noise.
        self.apply(TrainSettings::default())
            .check()
            .map_err(|(f, m)| {
                let f = if f == "noise" {
                    "photo_noise".into()
                } else {
                    f
                };
                (f, m)
            })
    }

    /// The recipe's settings with this table's fields set on them (M, S, the seed and the
    /// WiFi-only choice are the caller's).
    fn apply(&self, base: TrainSettings) -> TrainSettings {
        let recipe = self
            .recipe
            .as_deref()
            .and_then(Recipe::from_name)
            .unwrap_or(base.recipe);
        let mut s = TrainSettings {
            threads: base.threads,
            ..TrainSettings::for_recipe(recipe)
        };
        let set = |dst: &mut usize, v: Option<usize>| {
            if let Some(v) = v {
                *dst = v;
            }
        };
        set(&mut s.epochs, self.epochs);
        set(&mut s.batch_size, self.batch_size);
        set(&mut s.patience, self.patience);
        set(&mut s.max_aps, self.max_aps);
        match &self.pairs_per_point {
            Some(PairCount::Count(n)) => s.pairs_per_point = Some(*n),
            Some(PairCount::Word(_)) => s.pairs_per_point = None,
            None => {}
        }
        let setf = |dst: &mut f64, v: Option<f64>| {
            if let Some(v) = v {
                *dst = v;
            }
        };
        setf(&mut s.learning_rate, self.learning_rate);
        setf(&mut s.weight_decay, self.weight_decay);
        RecipeOverrides {
            val_fraction: self.val_fraction,
            selection: self.selection.as_deref().and_then(Selection::from_name),
            calibrate: self.calibrate,
            warmup_epochs: self.warmup_epochs,
            lr_schedule: self.lr_schedule.as_deref().and_then(LrSchedule::from_name),
            ap_vanish_max: self.ap_vanish_max,
            ap_offset_db: self.ap_offset_db,
            scan_noise_db: self.scan_noise_db,
            missed_reading: self.missed_reading,
            exposure_stops: self.exposure_stops,
            white_balance_stops: self.white_balance_stops,
            contrast: self.contrast,
            photo_noise: self.photo_noise,
            shift_px: self.shift_px,
            occlusion: self.occlusion,
            blur_px: self.blur_px,
            photo_order_from_deg: self.photo_order_from_deg,
            viewpoint_m: self.viewpoint_m,
            label_spread_m: self.label_spread_m,
        }
        .apply(&mut s);
        s.features.floor_dbm = self.floor_dbm.unwrap_or(s.features.floor_dbm);
        s.features.standardize = self.standardize.unwrap_or(s.features.standardize);
        s.features.padding = self.padding.unwrap_or(s.features.padding);
        s
    }

    /// The localizer's settings: the defaults with this table's fields, M and S of the test
    /// protocol, the training seed; WiFi only when the survey or the test takes no photos.
    pub fn settings(
        &self,
        test: &TestSettings,
        photos_per_point: usize,
        seeds: &Seeds,
    ) -> TrainSettings {
        let mut s = self.apply(TrainSettings::default());
        s.seed = seeds.training;
        s.scans_per_query = test.scans_per_request;
        if test.photos_per_request > 0 {
            s.photos_per_query = test.photos_per_request;
        }
        s.wifi_only = test.photos_per_request == 0 || photos_per_point == 0;
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::SeedSpec;

    #[test]
    fn fields_left_out_keep_the_localizer_defaults_and_m_s_come_from_the_test() {
        let spec: TrainingSpec = toml::from_str("epochs = 7\npairs_per_point = \"all\"").unwrap();
        let test = TestSettings {
            scans_per_request: 12,
            photos_per_request: 3,
            ..TestSettings::default()
        };
        let seeds = SeedSpec {
            master: 5,
            ..SeedSpec::default()
        }
        .resolve();
        let s = spec.settings(&test, 100, &seeds);
        let d = TrainSettings::default();
        assert_eq!((s.epochs, s.pairs_per_point), (7, None));
        assert_eq!((s.batch_size, s.patience), (d.batch_size, d.patience));
        assert_eq!((s.scans_per_query, s.photos_per_query), (12, 3));
        assert_eq!(s.seed, seeds.training);
        assert!(!s.wifi_only);
        assert!(spec.settings(&test, 0, &seeds).wifi_only);
    }

    #[test]
    fn out_of_range_fields_are_named() {
        let field = |text: &str| {
            toml::from_str::<TrainingSpec>(text)
                .unwrap()
                .check()
                .unwrap_err()
                .0
        };
        assert_eq!(field("epochs = 0"), "epochs");
        assert_eq!(field("pairs_per_point = \"most\""), "pairs_per_point");
        assert_eq!(field("val_fraction = 1.0"), "val_fraction");
        assert_eq!(field("learning_rate = 0.0"), "learning_rate");
        assert_eq!(field("recipe = \"fast\""), "recipe");
        assert_eq!(field("selection = \"best\""), "selection");
        assert_eq!(field("lr_schedule = \"step\""), "lr_schedule");
        assert_eq!(field("ap_vanish_max = -0.1"), "ap_vanish_max");
        assert_eq!(field("missed_reading = 1.0"), "missed_reading");
        assert_eq!(field("ap_offset_db = nan"), "ap_offset_db");
        assert_eq!(field("photo_noise = -1.0"), "photo_noise");
        assert_eq!(field("shift_px = 20"), "shift_px");
        assert_eq!(field("learning_rate = nan"), "learning_rate");
        assert_eq!(field("learning_rate = -1.0"), "learning_rate");
        assert_eq!(field("weight_decay = nan"), "weight_decay");
        assert_eq!(field("floor_dbm = 500.0"), "floor_dbm");
        assert_eq!(field("max_aps = 0"), "max_aps");
        assert_eq!(field("blur_px = 1e9"), "blur_px");
        assert_eq!(field("batch_size = 100000"), "batch_size");
        assert_eq!(field("epochs = 3\nwarmup_epochs = 4"), "warmup_epochs");
        assert_eq!(
            field("photo_order_from_deg = 400.0"),
            "photo_order_from_deg"
        );
        assert_eq!(field("label_spread_m = -1.0"), "label_spread_m");
        assert!(toml::from_str::<TrainingSpec>("epoch = 3").is_err());
    }

    #[test]
    fn the_recipe_sets_the_defaults_and_fields_override_them() {
        let test = TestSettings::default();
        let seeds = SeedSpec::default().resolve();
        let robust: TrainingSpec = toml::from_str("").unwrap();
        let s = robust.settings(&test, 100, &seeds);
        assert_eq!(s.recipe, Recipe::Robust);
        assert!(s.calibrate && s.val_fraction > 0.0 && s.wifi_augment.is_active());
        assert_eq!(s.photo_order_from_deg, -45.0);
        let paper: TrainingSpec =
            toml::from_str("recipe = \"paper\"\nap_vanish_max = 0.2").unwrap();
        let p = paper.settings(&test, 100, &seeds);
        assert_eq!(p.recipe, Recipe::Paper);
        assert_eq!((p.val_fraction, p.calibrate), (0.0, false));
        assert_eq!(p.selection, Selection::Last);
        assert_eq!(p.wifi_augment.ap_vanish_max, 0.2);
        assert_eq!(p.photo_order_from_deg, 0.0);
        assert!(!p.photo_augment.is_active());
    }
}
