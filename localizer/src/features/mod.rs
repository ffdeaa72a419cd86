//! WiFi features and photo planes: what the three networks see (DESIGN.md, "The paper's
//! method"; the paper's section "WiFi Localization").
//!
//! From one query's M×K RSSI matrix `S` the WiFi features are four square planes, in this
//! channel order:
//! 1. `A(S̃)`, the amplitude of the temporal-spatial spectrum `S̃ = F_Mᵀ S F_K` (eq. `DFT`, the
//!    unitary DFT matrices, ω = e^{−2πj/N} with N the transform's own length);
//! 2. `P(S̃)`, its phase in radians, in (−π, π] (0 where the amplitude is zero: the phase of a
//!    zero is undefined, and rounding noise there would be a random input);
//! 3. `R = SᵀS/M` (eq. `correlation matrix`), K×K;
//! 4. `S` itself.
//!
//! `S` is preprocessed first ([`preprocess()`]): an AP not heard in a scan gets the floor value
//! (default −100 dBm), then each AP column is centred and scaled to unit deviation.
//!
//! The planes are made L×L with L = max(M, K) (K×K whenever M ≤ K, as in the paper's M = 10,
//! K = 58). The paper says only that "additional points can be added" when M ≠ K; the
//! default, [`Padding::ZeroRows`], zero-pads `S` and its M×K spectrum with K − M zero rows.
//! [`Padding::ZeroBeforeDft`] pads `S` first and takes the K×K transform (an interpolated
//! temporal spectrum). `R` is always K×K (zero-padded when M > K).
//!
//! When the network's input side differs from L (a WiFi-only dataset with K ≠ 58 APs, or a
//! model whose AP selection kept fewer or more than the photos' side), each plane is resampled
//! by area averaging to the input side ([`resample::AreaResampler`]).
//!
//! Photos become 3 planes each (R, G, B), scaled from 0..255 to [0, 1] ([`photos`]).

pub mod correlation;
pub mod photos;
pub mod preprocess;
pub mod resample;
pub mod spectrum;
pub mod wifi;

pub use photos::photo_planes;
pub use preprocess::{preprocess, ColumnStats};
pub use wifi::WifiFeaturizer;

use serde::{Deserialize, Serialize};

/// RSSI given to an AP not heard in a scan, in dBm: the sensitivity floor DESIGN.md names
/// (typical WiFi cards report nothing below about −100 dBm).
pub const DEFAULT_FLOOR_DBM: f32 = -100.0;

/// Lowest floor level accepted, in dBm: cards report nothing below about −100 dBm (the UJI
/// README's k-NN uses −105); −200 leaves room for any card, and a floor far below every
/// reading would only scale the RSSI differences (NaN or ±∞ would poison every one).
pub const MIN_FLOOR_DBM: f64 = -200.0;

/// Why `floor_dbm` cannot stand for an AP that a scan did not hear (a level in
/// [`MIN_FLOOR_DBM`]…0 dBm; no card reads above 0 dBm), if it cannot: one rule for the
/// networks' features, the model and k-NN.
pub fn floor_dbm_problem(floor_dbm: f64) -> Option<String> {
    (!(floor_dbm.is_finite() && (MIN_FLOOR_DBM..=0.0).contains(&floor_dbm)))
        .then(|| format!("must be a level in {MIN_FLOOR_DBM}…0 dBm, is {floor_dbm}"))
}

/// Where each AP column's mean and deviation come from before centring and scaling.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Standardize {
    /// Over the M scans of the query itself (the brief's reading of the paper's "μ_k is centred
    /// to 0, σ_k normalized to 1"): `S` keeps only the fluctuation of each AP, not its level.
    PerQuery,
    /// With the mean and deviation of each AP over all scans of the survey, stored in the
    /// model: `S` keeps each AP's level relative to the whole floor.
    Survey,
    /// With one mean and one deviation for every AP, pooled over all the model's APs and all
    /// scans of the survey (stored in the model as each AP's, [`ColumnStats::pooled`]): `S`
    /// is the RSSI in dB, shifted and scaled alike for every AP, so each AP keeps its level
    /// relative to the others, as k-NN's Euclidean distance compares them. `survey` divides by
    /// each AP's own deviation instead, which lifts a rarely heard AP's readings far above
    /// the rest: on the UJI data an AP heard in 6 % of the scans (mean −99 dBm, σ 3 dB) has
    /// its readings at up to +7σ.
    Pooled,
}

/// How `S` and its spectrum are made square when M ≠ K.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Padding {
    /// `S̃ = F_Mᵀ S F_K` on the M×K matrix, then `S` and `S̃` get zero rows up to L.
    ZeroRows,
    /// `S` gets zero rows (and columns) up to L first; `S̃ = F_Lᵀ S F_L`.
    ZeroBeforeDft,
}

/// How the WiFi features are computed; stored in a model so that queries get the same.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FeatureSettings {
    /// RSSI given to an AP not heard in a scan, in dBm.
    pub floor_dbm: f32,
    /// Source of each AP's mean and deviation.
    pub standardize: Standardize,
    /// How `S` and `S̃` are made square.
    pub padding: Padding,
}

impl Default for FeatureSettings {
    fn default() -> Self {
        FeatureSettings {
            floor_dbm: DEFAULT_FLOOR_DBM,
            // The survey's statistics, not the query's own: per-query scaling erases each AP's
            // level, the fingerprint itself (UJI month 04, f_w: RMSE 2.98 m with survey
            // statistics, 4.12 m per query; localizer/MODEL.md). `per_query` stays available.
            standardize: Standardize::Survey,
            padding: Padding::ZeroRows,
        }
    }
}

/// Number of WiFi planes: A, P, R, S.
pub const WIFI_PLANES: usize = 4;

/// Side of the WiFi planes before any resampling, for M scans of K APs: max(M, K).
pub fn natural_side(m: usize, k: usize) -> usize {
    m.max(k)
}
