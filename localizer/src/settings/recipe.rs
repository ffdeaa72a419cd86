//! Training recipes: the paper's training as written, and wivi's robust recipe (augmented
//! WiFi and photos, a validation split that picks the epoch by localization error, calibrated
//! likelihoods).

use serde::{Deserialize, Serialize};
use std::fmt;

/// Depth of the scene the viewpoint perturbation assumes for a whole photo, in metres: the
/// distance to the walls and furniture that fill most of an indoor view (corridors of
/// teaching buildings are 2–3 m wide, rooms 6–8 m deep; a view along a corridor shows both
/// near side walls and its far end).
pub const VIEW_DEPTH_M: f64 = 3.0;

/// Which training a model gets; each recipe is a preset of the settings below, any of which
/// can be set on its own.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Recipe {
    /// The paper's training ("Data collecting", "Training"): every survey pair as it was
    /// recorded, no validation, the last epoch kept, the softmax taken as it comes.
    Paper,
    /// wivi's default: WiFi and photo augmentation drawn afresh for every sample, a
    /// validation split by groups, the epoch of the smallest validation error in metres kept
    /// (or the mean of the last epochs' weights where it validates better), two `f_v`
    /// averaged, each network's logits temperature-scaled on the held-out groups.
    #[default]
    Robust,
}

impl Recipe {
    /// The recipe called `name` (`paper`, `robust`).
    pub fn from_name(name: &str) -> Option<Recipe> {
        match name {
            "paper" => Some(Recipe::Paper),
            "robust" => Some(Recipe::Robust),
            _ => None,
        }
    }

    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            Recipe::Paper => "paper",
            Recipe::Robust => "robust",
        }
    }
}

impl fmt::Display for Recipe {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// How the learning rate changes after the warm-up.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum LrSchedule {
    /// It stays at its value (the paper says nothing of a schedule; models from before the
    /// setting existed).
    #[default]
    Constant,
    /// Cosine annealing from its value at the end of the warm-up to zero at the last step of
    /// the last epoch (Loshchilov & Hutter, "SGDR: stochastic gradient descent with warm
    /// restarts", ICLR 2017, without the restarts): a short training ends on small steps
    /// instead of stopping mid-stride.
    Cosine,
}

impl LrSchedule {
    /// The schedule called `name` in a scenario or on the command line.
    pub fn from_name(name: &str) -> Option<LrSchedule> {
        match name {
            "constant" => Some(LrSchedule::Constant),
            "cosine" => Some(LrSchedule::Cosine),
            _ => None,
        }
    }

    /// Its name in a scenario, `model.json` and the report.
    pub fn name(self) -> &'static str {
        match self {
            LrSchedule::Constant => "constant",
            LrSchedule::Cosine => "cosine",
        }
    }

    /// The share of the learning rate at optimizer step `step` (0-based) of `total`, of which
    /// the first `warmup` rise linearly from one step's share to the whole.
    pub fn share(self, step: usize, warmup: usize, total: usize) -> f64 {
        if step < warmup {
            return (step + 1) as f64 / warmup as f64;
        }
        match self {
            LrSchedule::Constant => 1.0,
            LrSchedule::Cosine if total > warmup => {
                let t = (step - warmup) as f64 / (total - warmup) as f64;
                0.5 * (1.0 + (std::f64::consts::PI * t.min(1.0)).cos())
            }
            LrSchedule::Cosine => 1.0,
        }
    }
}

/// How the epoch whose weights are kept is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Selection {
    /// The last epoch (the paper; also what any rule falls back to without validation).
    Last,
    /// The smallest validation cross-entropy. It stops `f_v` early: its loss rises from
    /// overconfidence while its accuracy still climbs.
    ValLoss,
    /// The smallest mean validation error distance of the argmax cell, in metres (ties: the
    /// smaller loss). It rewards the near misses a localizer needs, and works for `f_v`.
    ValError,
}

impl Selection {
    /// The rule called `name` (`last`, `val_loss`, `val_error`).
    pub fn from_name(name: &str) -> Option<Selection> {
        match name {
            "last" => Some(Selection::Last),
            "val_loss" => Some(Selection::ValLoss),
            "val_error" => Some(Selection::ValError),
            _ => None,
        }
    }
}

/// Perturbations of each training sample's WiFi matrix, drawn afresh for every sample and
/// epoch: what a building does to its radio between a survey and a test (all zero: none).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WifiAugment {
    /// Largest share of the model's APs that vanish from a sample (set to not heard in every
    /// scan): each sample draws a share uniformly in [0, this], each AP goes with that
    /// probability. An AP removed or replaced (new BSSIDs) looks like this to the model.
    pub ap_vanish_max: f64,
    /// Standard deviation of a per-AP offset added to every scan of the sample, in dB:
    /// transmit power steps (3 dB in enterprise TPC, Cisco RRM), a moved AP, another card.
    pub ap_offset_db: f64,
    /// Standard deviation of noise added to each reading, in dB (fading beyond the survey's).
    pub scan_noise_db: f64,
    /// Probability that a heard reading is missed (not heard) in one scan.
    pub missed_reading: f64,
    /// Largest share of the model's APs that are moved in a sample: each sample draws a
    /// share uniformly in [0, this], each AP goes with that probability, and its readings
    /// become those it gave in a training scan of another surveyed cell up to
    /// [`WifiAugment::ap_move_m`] away (same floor or area). An AP moved by d reads at x
    /// about what it read at x − d: path loss depends on the distance between the two
    /// (ITU-R P.1238's log-distance model), so a move looks like the AP's readings taken
    /// somewhere else, while the other APs still say where the sample is. Absent in models
    /// from before it existed: 0.
    #[serde(default)]
    pub ap_move_max: f64,
    /// Farthest a moved AP's readings are taken from, in metres (see
    /// [`WifiAugment::ap_move_max`]). Absent in models from before it existed: 0.
    #[serde(default)]
    pub ap_move_m: f64,
}

impl WifiAugment {
    /// No perturbation.
    pub const NONE: WifiAugment = WifiAugment {
        ap_vanish_max: 0.0,
        ap_offset_db: 0.0,
        scan_noise_db: 0.0,
        missed_reading: 0.0,
        ap_move_max: 0.0,
        ap_move_m: 0.0,
    };

    /// Whether anything is perturbed (a move distance without a share of APs to move moves
    /// nothing).
    pub fn is_active(&self) -> bool {
        WifiAugment {
            ap_move_m: 0.0,
            ..*self
        } != WifiAugment::NONE
    }
}

/// The robust recipe's [`WifiAugment::ap_move_max`]: up to 30 % of the APs moved (15 % on
/// average). Chosen on `wivi sweep` days of the default scenario with three training seeds,
/// never on its test days (BENCHMARKS.md, "Stop 23"): with APs removed, moved or replaced
/// `double_layer` went from 0.97–1.41 m to 0.93–1.20 m (moves gained most: `wifi` 2.60 →
/// 2.16 m with four moved), with no AP change it stayed within 0.04 m; on UJI with K = 58
/// it helped every month (with UJI's own settings, `pooled` and K = 128, it did not:
/// "Stop 24"), on a second building too.
pub const AP_MOVE_MAX: f64 = 0.3;
/// The robust recipe's [`WifiAugment::ap_move_m`]: 10 m, about the distance between
/// neighbouring APs of a WLAN planned for capacity (the default building's 20 APs over
/// 60 m × 30 m are √(1800 m² / 20) ≈ 9.5 m apart), so that a moved AP serves about where a
/// neighbour did.
pub const AP_MOVE_M: f64 = 10.0;

impl Default for WifiAugment {
    /// The robust recipe's perturbations:
    /// - up to half of the APs vanish (a quarter on average): a partial reorganization of
    ///   an enterprise WLAN replaces a share of this size (the UJI long-term study saw about
    ///   40 % of its APs replaced within months: Mendoza-Silva et al., "Long-term WiFi
    ///   fingerprinting dataset", Data 2018), and the paper's own test came after such a
    ///   change. 0.5 was chosen over 0.3 on `wivi sweep` seeds of the default scenario
    ///   (BENCHMARKS.md, "Robust learning"), never on its test days;
    /// - per-AP offsets of σ = 3 dB: one TPC step (Cisco RRM) or the spread between phone
    ///   models' RSSI (Laoudias et al., IPIN 2013, report 2–5 dB device offsets);
    /// - reading noise of σ = 2 dB and 5 % missed readings: the card's own scan-to-scan
    ///   spread (the radio model's temporal σ, 2–6 dB) and its misses near sensitivity;
    /// - up to 30 % of the APs moved up to 10 m ([`AP_MOVE_MAX`], [`AP_MOVE_M`]): the same
    ///   reorganizations move APs as well as replace them (the default scenario moves one of
    ///   its six).
    fn default() -> Self {
        WifiAugment {
            ap_vanish_max: 0.5,
            ap_offset_db: 3.0,
            scan_noise_db: 2.0,
            missed_reading: 0.05,
            ap_move_max: AP_MOVE_MAX,
            ap_move_m: AP_MOVE_M,
        }
    }
}

/// Perturbations of each training sample's photos, drawn afresh for every sample, epoch and
/// photo: what a camera does between two visits (all zero: none).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhotoAugment {
    /// Standard deviation of the exposure (gain) change, in stops (log2 of the factor).
    pub exposure_stops: f64,
    /// Standard deviation of each colour channel's gain, in stops: white balance error.
    pub white_balance_stops: f64,
    /// Standard deviation of the contrast factor around 1 (values scaled about the mean).
    pub contrast: f64,
    /// Standard deviation of per-pixel sensor noise, in units of full scale (1 = 255).
    pub noise: f64,
    /// Largest shift of a photo, in pixels, horizontally and vertically: heading jitter
    /// within one photo step and a few centimetres of camera height or pitch.
    pub shift_px: usize,
    /// Probability that a photo gets a person-sized patch of one flat colour (random
    /// erasing, Zhong et al., AAAI 2020): someone standing in view, a cart, a moved chair.
    /// (Absent in a model file: 0.)
    #[serde(default)]
    pub occlusion: f64,
    /// Largest blur of a photo: each photo is low-passed by a Gaussian of σ drawn uniformly
    /// in [0, this], in pixels (focus, and the motion blur of a camera on a moving robot).
    /// (Absent in a model file: 0.)
    #[serde(default)]
    pub blur_px: f64,
    /// Probability that a photo gets a window-sized region darkened (a rectangle a sixth to
    /// a half of the view wide and a quarter to three quarters high, anywhere in it, its
    /// pixels scaled by a factor drawn in [0.1, 0.6]): daylight through a window or glass
    /// door that is gone at night, while auto exposure keeps the lit interior where it was.
    /// (Absent in a model file: 0.)
    #[serde(default)]
    pub shade: f64,
    /// Largest displacement of the robot from its surveyed spot, in metres: each sample's
    /// photos are warped as the views from a spot drawn uniformly in a disc of this radius
    /// would look (forward: magnified; sideways: shifted), for a scene at
    /// [`VIEW_DEPTH_M`]. A query is taken anywhere between surveyed
    /// points, the survey's photos only at them. (Absent in a model file: 0.)
    #[serde(default)]
    pub viewpoint_m: f64,
}

impl PhotoAugment {
    /// No perturbation.
    pub const NONE: PhotoAugment = PhotoAugment {
        exposure_stops: 0.0,
        white_balance_stops: 0.0,
        contrast: 0.0,
        noise: 0.0,
        shift_px: 0,
        occlusion: 0.0,
        blur_px: 0.0,
        shade: 0.0,
        viewpoint_m: 0.0,
    };

    /// Whether anything is perturbed.
    pub fn is_active(&self) -> bool {
        *self != PhotoAugment::NONE
    }
}

/// The robust recipe's occlusion probability (see [`PhotoAugment::occlusion`]): none. At 0.3
/// f_v got worse on the default scenario's sweep seeds with daylight and with people
/// (BENCHMARKS.md, "Robust learning"), so it stays a setting to try.
const OCCLUSION: f64 = 0.0;

/// The robust recipe's largest blur (see [`PhotoAugment::blur_px`]), in pixels: none. At 1
/// pixel `double_layer` lost 0.4–0.5 m on the default scenario's sweep seeds (f_wv trained
/// worse) for little gain in f_v (BENCHMARKS.md, "Robust learning").
const BLUR_PX: f64 = 0.0;

/// The robust recipe's shading probability (see [`PhotoAugment::shade`]): none. At 0.3 the
/// scenario seed's model lost, on the default scenario's night-time sweep days, the errors
/// it was aimed at (the west end of Corridor A, whose glass exit door goes dark, taken for
/// a place 17 m away), but over three training seeds f_v got worse at night on two (its
/// mean 4.46 → 4.96 m) and
/// `double_layer` stayed (0.93 / 0.94 m, 0.92 / 0.94 without): BENCHMARKS.md, "Stop 17".
const SHADE: f64 = 0.0;

/// The robust recipe's largest displacement (see [`PhotoAugment::viewpoint_m`]), in metres:
/// none. At 0.5 m f_v trained slower (78 % against 91 % training accuracy after the default
/// 8 epochs) and the default scenario's sweep seeds, over two training seeds, gave it no
/// clear gain while `double_layer` lost 0.1–0.2 m (BENCHMARKS.md, "Robust learning").
const VIEWPOINT_M: f64 = 0.0;

impl Default for PhotoAugment {
    /// The robust recipe's perturbations:
    /// - exposure σ = 0.3 stops: the auto-exposure error of consumer cameras under changing
    ///   light is a fraction of a stop (ISO 2720 metering tolerance ±1/3 stop);
    /// - white balance σ = 0.1 stops per channel: the residual cast of auto white balance
    ///   between daylight and fluorescent light (a few hundred kelvin);
    /// - contrast σ = 0.1 and noise σ = 0.02 (about 5 of 255: the read and shot noise of a
    ///   small RGB sensor at moderate gain, EMVA 1288 figures for such sensors);
    /// - shifts up to 2 pixels: one photo step of the paper's survey is 3.6°, about 3.5
    ///   pixels of a 58-pixel, 60° view, so ±2 pixels cover a query's heading between two
    ///   surveyed ones; vertically, a few centimetres of camera height or a pitch of 2°.
    fn default() -> Self {
        PhotoAugment {
            exposure_stops: 0.3,
            white_balance_stops: 0.1,
            contrast: 0.1,
            noise: 0.02,
            shift_px: 2,
            occlusion: OCCLUSION,
            blur_px: BLUR_PX,
            shade: SHADE,
            viewpoint_m: VIEWPOINT_M,
        }
    }
}

/// The recipe settings given one by one over a recipe's: a scenario's `[train]` fields or
/// `wivi train`'s flags (each `None` keeps the recipe's value).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RecipeOverrides {
    /// Share of each point's groups held out for validation.
    pub val_fraction: Option<f64>,
    /// Which epoch is kept.
    pub selection: Option<Selection>,
    /// Whether the logits are temperature-scaled.
    pub calibrate: Option<bool>,
    /// Epochs of learning-rate warm-up.
    pub warmup_epochs: Option<usize>,
    /// [`super::TrainSettings::lr_schedule`].
    pub lr_schedule: Option<LrSchedule>,
    /// [`WifiAugment::ap_vanish_max`].
    pub ap_vanish_max: Option<f64>,
    /// [`WifiAugment::ap_offset_db`].
    pub ap_offset_db: Option<f64>,
    /// [`WifiAugment::scan_noise_db`].
    pub scan_noise_db: Option<f64>,
    /// [`WifiAugment::missed_reading`].
    pub missed_reading: Option<f64>,
    /// [`WifiAugment::ap_move_max`].
    pub ap_move_max: Option<f64>,
    /// [`WifiAugment::ap_move_m`].
    pub ap_move_m: Option<f64>,
    /// [`PhotoAugment::exposure_stops`].
    pub exposure_stops: Option<f64>,
    /// [`PhotoAugment::white_balance_stops`].
    pub white_balance_stops: Option<f64>,
    /// [`PhotoAugment::contrast`].
    pub contrast: Option<f64>,
    /// [`PhotoAugment::noise`].
    pub photo_noise: Option<f64>,
    /// [`PhotoAugment::shift_px`].
    pub shift_px: Option<usize>,
    /// [`PhotoAugment::occlusion`].
    pub occlusion: Option<f64>,
    /// [`PhotoAugment::blur_px`].
    pub blur_px: Option<f64>,
    /// [`PhotoAugment::shade`].
    pub shade: Option<f64>,
    /// [`PhotoAugment::viewpoint_m`].
    pub viewpoint_m: Option<f64>,
    /// [`super::TrainSettings::photo_order_from_deg`].
    pub photo_order_from_deg: Option<f64>,
    /// [`super::TrainSettings::label_spread_m`].
    pub label_spread_m: Option<f64>,
    /// [`super::TrainSettings::visual_members`].
    pub visual_members: Option<usize>,
    /// [`super::TrainSettings::wifi_members`].
    pub wifi_members: Option<usize>,
    /// [`super::TrainSettings::member_folds`].
    pub member_folds: Option<bool>,
    /// [`super::TrainSettings::average_epochs`].
    pub average_epochs: Option<usize>,
}

impl RecipeOverrides {
    /// Sets every field given on `s`.
    pub fn apply(&self, s: &mut super::TrainSettings) {
        fn set<T: Copy>(dst: &mut T, v: Option<T>) {
            if let Some(v) = v {
                *dst = v;
            }
        }
        set(&mut s.val_fraction, self.val_fraction);
        set(&mut s.selection, self.selection);
        set(&mut s.calibrate, self.calibrate);
        set(&mut s.warmup_epochs, self.warmup_epochs);
        set(&mut s.lr_schedule, self.lr_schedule);
        set(&mut s.photo_order_from_deg, self.photo_order_from_deg);
        set(&mut s.label_spread_m, self.label_spread_m);
        set(&mut s.visual_members, self.visual_members);
        set(&mut s.wifi_members, self.wifi_members);
        set(&mut s.member_folds, self.member_folds);
        set(&mut s.average_epochs, self.average_epochs);
        let (w, p) = (&mut s.wifi_augment, &mut s.photo_augment);
        set(&mut w.ap_vanish_max, self.ap_vanish_max);
        set(&mut w.ap_offset_db, self.ap_offset_db);
        set(&mut w.scan_noise_db, self.scan_noise_db);
        set(&mut w.missed_reading, self.missed_reading);
        set(&mut w.ap_move_max, self.ap_move_max);
        set(&mut w.ap_move_m, self.ap_move_m);
        set(&mut p.exposure_stops, self.exposure_stops);
        set(&mut p.white_balance_stops, self.white_balance_stops);
        set(&mut p.contrast, self.contrast);
        set(&mut p.noise, self.photo_noise);
        set(&mut p.shift_px, self.shift_px);
        set(&mut p.occlusion, self.occlusion);
        set(&mut p.blur_px, self.blur_px);
        set(&mut p.shade, self.shade);
        set(&mut p.viewpoint_m, self.viewpoint_m);
    }
}

#[cfg(test)]
mod tests {
    use super::LrSchedule;

    #[test]
    fn the_warm_up_rises_then_a_cosine_schedule_anneals_to_zero_and_a_constant_one_stays() {
        let (warmup, total) = (4, 20);
        for s in [LrSchedule::Constant, LrSchedule::Cosine] {
            assert_eq!(s.share(0, warmup, total), 0.25);
            assert_eq!(s.share(3, warmup, total), 1.0);
            assert_eq!(s.share(4, warmup, total), 1.0);
        }
        let c = |step| LrSchedule::Cosine.share(step, warmup, total);
        // Half-way through the steps after the warm-up: half the rate.
        assert!((c(12) - 0.5).abs() < 1e-12, "{}", c(12));
        assert!(c(19) < 0.01 && c(19) > 0.0, "{}", c(19));
        assert!((4..19).all(|i| c(i + 1) < c(i)));
        assert!((0..total)
            .all(|i| LrSchedule::Constant.share(i, warmup, total) == (i.min(3) + 1) as f64 / 4.0));
        // No warm-up: the first step has the whole rate.
        assert_eq!(LrSchedule::Cosine.share(0, 0, 10), 1.0);
        assert_eq!(LrSchedule::from_name("cosine"), Some(LrSchedule::Cosine));
        assert_eq!(LrSchedule::from_name("step"), None);
        assert_eq!(LrSchedule::Cosine.name(), "cosine");
    }
}
