//! The localization methods, each selectable by name: the paper's double layer, its parts,
//! the hard-fusion baselines it compares with, and k-NN fingerprinting.
//!
//! | name | estimate |
//! |---|---|
//! | `wifi` | cell maximizing `p_w` |
//! | `wifi_mean` | `p_w`-weighted mean of the cell centres (wivi's addition: the posterior mean) |
//! | `visual` | cell maximizing `p_v` |
//! | `first_layer` | cell maximizing `p_wv` |
//! | `hadamard` | cell maximizing `p_wvm = p_w ⊙ p_v ⊙ p_wv` (no median) |
//! | `double_layer` | cell maximizing the element-wise median of `p_wvm`, `p_w`, `p_v` |
//! | `double_layer_trajectory[_W]` | running median of the `hadamard` positions, window W (5) |
//! | `double_layer_knn` | the double layer with k-NN's likelihood as a fourth vector ([`Fingerprints::likelihood`]) |
//! | `knn[_k]` | mean of the k (3) nearest cell-mean RSSI fingerprints of the survey |
//! | `knn_scans[_k]` | the same over every survey scan (the UJI README's k-NN) |
//! | `visual_nn` | the cell whose survey photos (nearest heading, 8 × 8 thumbnails) are nearest ([`PhotoIndex`]) |
//! | `distance_threshold[_Dm]` | visual pick within D (3) m of the `wifi` estimate |
//! | `probability_threshold[_G]` | visual pick among the fewest WiFi cells holding G (0.95) of `p_w` |
//! | `top_k[_K]` | visual pick among the K (10) most WiFi-likely cells |
//! | `tang[_Z]` | visual pick within Z (2) WiFi spreads of the WiFi mean ([`tang_candidates`]) |

mod candidates;
mod knn;
mod visual_nn;

pub use candidates::{
    by_wifi_likelihood, pick_visual, tang_candidates, wifi_probability_mass, wifi_top_k,
    within_radius_of_wifi, TangSettings,
};
pub use knn::{FingerprintSet, Fingerprints, KnnSettings, DEFAULT_FLOOR_DBM};
pub use visual_nn::{ring_distance, PhotoIndex, Thumb, DEFAULT_BLOCKS};

use crate::fusion::TrajectoryMedian;
use crate::metrics::Point;
use std::fmt;

/// One method's estimate for one query.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    /// Estimated position, in metres.
    pub position: Point,
    /// The cell estimated, for methods whose estimate is a cell (not k-NN or a running median).
    pub cell: Option<usize>,
    /// Estimated floor or area, when the cells carry one.
    pub area: Option<String>,
}

/// A localization method and its settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Argmax of `p_w` (eq. `likelihood maximization`).
    Wifi,
    /// The posterior mean under `p_w`: Σ p_w,i · c_i (not in the paper, which takes the
    /// argmax; a soft estimate can fall between cells, as k-NN's mean of neighbours does).
    WifiMean,
    /// Argmax of `p_v` (eq. `likelihood maximization visual`).
    Visual,
    /// Argmax of `p_wv` (eq. `likelihood maximization fusion`).
    FirstLayer,
    /// Argmax of the normalized `p_wvm` (eq. `likelihood_wifi_vision_mask`), no median.
    Hadamard,
    /// Argmax of the default median step (element-wise median of `p_wvm`, `p_w`, `p_v`).
    DoubleLayer,
    /// The trajectory reading of the median step.
    DoubleLayerTrajectory(TrajectoryMedian),
    /// The double layer with a fourth vector, k-NN's likelihood `p_k` over the cells: the
    /// element-wise median of `p_w ⊙ p_v ⊙ p_wv ⊙ p_k` (renormalized), `p_w`, `p_v` and
    /// `p_k` (the paper's framework with k-NN as one more WiFi localizer).
    DoubleLayerKnn {
        /// k of the k-NN likelihood's bandwidth.
        k: usize,
    },
    /// k-nearest-neighbour fingerprinting on the survey dataset.
    Knn(KnnSettings),
    /// Nearest neighbour on the survey's downsampled photos.
    VisualNn {
        /// Side of the thumbnails, in blocks.
        blocks: usize,
    },
    /// Visual pick among the cells within `radius_m` metres of the WiFi estimate.
    DistanceThreshold {
        /// Radius d, in metres.
        radius_m: f64,
    },
    /// Visual pick among the fewest WiFi cells whose probabilities sum to `gamma`.
    ProbabilityThreshold {
        /// Cumulative WiFi probability γ, in (0, 1].
        gamma: f64,
    },
    /// Visual pick among the `k` most WiFi-likely cells.
    TopK {
        /// Number of candidates K.
        k: usize,
    },
    /// wivi's reading of Tang's sequential fusion ([`tang_candidates`]).
    Tang(TangSettings),
}

/// Default radius d of `distance_threshold`, in metres: the smallest the paper tried (3..6 m).
pub const DEFAULT_RADIUS_M: f64 = 3.0;
/// Default γ of `probability_threshold`: the middle of the paper's 0.9, 0.95, 0.98.
pub const DEFAULT_GAMMA: f64 = 0.95;
/// Default K of `top_k`: the middle of the paper's 5, 10, 15.
pub const DEFAULT_TOP_K: usize = 10;

impl Method {
    /// Whether the method needs the visual likelihoods `p_v` (and `p_wv`).
    pub fn needs_vision(&self) -> bool {
        !matches!(
            self,
            Method::Wifi | Method::WifiMean | Method::Knn(_) | Method::VisualNn { .. }
        )
    }

    /// Whether the method needs the network likelihoods at all (k-NN and `visual_nn` need a
    /// survey instead).
    pub fn needs_model(&self) -> bool {
        !matches!(self, Method::Knn(_) | Method::VisualNn { .. })
    }

    /// Whether the method needs the survey dataset (its fingerprints or photos).
    pub fn needs_survey(&self) -> bool {
        matches!(
            self,
            Method::Knn(_) | Method::VisualNn { .. } | Method::DoubleLayerKnn { .. }
        )
    }

    /// Whether the method compares the photos themselves (survey's and queries').
    pub fn needs_photos(&self) -> bool {
        matches!(self, Method::VisualNn { .. })
    }
}

/// A method under its name in reports.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedMethod {
    /// The name, as given or as [`default_methods`] spells it.
    pub name: String,
    /// The method.
    pub method: Method,
}

/// A method name that wivi does not know or whose setting is out of range.
#[derive(Debug, Clone, PartialEq)]
pub struct MethodError(pub String);

impl fmt::Display for MethodError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for MethodError {}

/// The names `parse` knows, for error messages and `--help`.
pub const METHOD_NAMES: &str = "wifi, wifi_mean, visual, first_layer, hadamard, double_layer, \
    double_layer_trajectory[_W], double_layer_knn, knn[_k], knn_scans[_k], visual_nn, \
    distance_threshold[_Dm], \
    probability_threshold[_G], top_k[_K], tang[_Z]";

/// The method called `name`: a base name, or a base name with its setting appended
/// (`top_k_15`, `distance_threshold_4.5m`, `probability_threshold_0.9`, `knn_5`).
pub fn parse(name: &str) -> Result<NamedMethod, MethodError> {
    let bad = |what: &str| {
        Err(MethodError(format!(
            "method \"{name}\": {what} (methods: {METHOD_NAMES})"
        )))
    };
    let setting = |prefix: &str| -> Option<&str> { name.strip_prefix(prefix) };
    let number = |s: &str| s.parse::<f64>().ok().filter(|v| v.is_finite());
    let count = |s: &str| s.parse::<usize>().ok().filter(|&v| v > 0);
    let method = match name {
        "wifi" => Method::Wifi,
        "wifi_mean" => Method::WifiMean,
        "visual" => Method::Visual,
        "first_layer" => Method::FirstLayer,
        "hadamard" => Method::Hadamard,
        "double_layer" => Method::DoubleLayer,
        "double_layer_trajectory" => Method::DoubleLayerTrajectory(TrajectoryMedian::default()),
        "double_layer_knn" => Method::DoubleLayerKnn {
            k: KnnSettings::default().k,
        },
        "visual_nn" => Method::VisualNn {
            blocks: DEFAULT_BLOCKS,
        },
        "knn" => Method::Knn(KnnSettings::default()),
        "knn_scans" => Method::Knn(KnnSettings {
            set: FingerprintSet::Scans,
            ..KnnSettings::default()
        }),
        "distance_threshold" => Method::DistanceThreshold {
            radius_m: DEFAULT_RADIUS_M,
        },
        "probability_threshold" => Method::ProbabilityThreshold {
            gamma: DEFAULT_GAMMA,
        },
        "top_k" => Method::TopK { k: DEFAULT_TOP_K },
        "tang" => Method::Tang(TangSettings::default()),
        _ => {
            if let Some(s) = setting("double_layer_trajectory_") {
                let Some(window) = count(s) else {
                    return bad("the window must be a whole number of queries, at least 1");
                };
                Method::DoubleLayerTrajectory(TrajectoryMedian {
                    window,
                    ..TrajectoryMedian::default()
                })
            } else if let Some(s) = setting("knn_scans_") {
                let Some(k) = count(s) else {
                    return bad("k must be a whole number, at least 1");
                };
                Method::Knn(KnnSettings {
                    k,
                    set: FingerprintSet::Scans,
                })
            } else if let Some(s) = setting("knn_") {
                let Some(k) = count(s) else {
                    return bad("k must be a whole number, at least 1");
                };
                Method::Knn(KnnSettings {
                    k,
                    set: FingerprintSet::CellMeans,
                })
            } else if let Some(s) = setting("distance_threshold_") {
                match s.strip_suffix('m').and_then(number) {
                    Some(radius_m) if radius_m >= 0.0 => Method::DistanceThreshold { radius_m },
                    _ => return bad("the radius must be metres ≥ 0 ending in m, like _3m"),
                }
            } else if let Some(s) = setting("probability_threshold_") {
                match number(s) {
                    Some(gamma) if gamma > 0.0 && gamma <= 1.0 => {
                        Method::ProbabilityThreshold { gamma }
                    }
                    _ => return bad("γ must be a number in (0, 1], like _0.95"),
                }
            } else if let Some(s) = setting("top_k_") {
                let Some(k) = count(s) else {
                    return bad("K must be a whole number, at least 1");
                };
                Method::TopK { k }
            } else if let Some(s) = setting("tang_") {
                match number(s) {
                    Some(spread_factor) if spread_factor >= 0.0 => {
                        Method::Tang(TangSettings { spread_factor })
                    }
                    _ => return bad("the spread factor must be a number ≥ 0, like _2"),
                }
            } else {
                return bad("unknown method");
            }
        }
    };
    Ok(NamedMethod {
        name: name.to_string(),
        method,
    })
}

/// What an evaluation has, for [`default_methods`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Available {
    /// A model's likelihoods.
    pub model: bool,
    /// The visual likelihoods `p_v` and `p_wv` (a visual model on queries with photos).
    pub vision: bool,
    /// The survey dataset.
    pub survey: bool,
    /// Photos in both the survey and the queries.
    pub photos: bool,
}

/// Every method with its default setting, then the settings the paper compared (d = 3..6 m,
/// γ = 0.9, 0.95, 0.98, K = 5, 10, 15), in report order; those that need what is missing
/// (`p_v` for a WiFi-only model, the survey for k-NN, photos for `visual_nn`) left out.
pub fn default_methods(has: Available) -> Vec<NamedMethod> {
    let names = [
        "wifi",
        "wifi_mean",
        "visual",
        "first_layer",
        "hadamard",
        "double_layer",
        "double_layer_trajectory",
        "double_layer_knn",
        "knn",
        "knn_scans",
        "visual_nn",
        "distance_threshold",
        "probability_threshold",
        "top_k",
        "tang",
        "distance_threshold_3m",
        "distance_threshold_4m",
        "distance_threshold_5m",
        "distance_threshold_6m",
        "probability_threshold_0.9",
        "probability_threshold_0.95",
        "probability_threshold_0.98",
        "top_k_5",
        "top_k_10",
        "top_k_15",
    ];
    names
        .iter()
        .filter_map(|n| parse(n).ok())
        .filter(|m| {
            (has.model || !m.method.needs_model())
                && (has.vision || !m.method.needs_vision())
                && (has.survey || !m.method.needs_survey())
                && (has.photos || !m.method.needs_photos())
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_with_settings_parse_and_bad_ones_are_refused() {
        assert_eq!(parse("top_k_15").unwrap().method, Method::TopK { k: 15 });
        assert_eq!(
            parse("distance_threshold_4.5m").unwrap().method,
            Method::DistanceThreshold { radius_m: 4.5 }
        );
        assert_eq!(
            parse("probability_threshold_0.9").unwrap().method,
            Method::ProbabilityThreshold { gamma: 0.9 }
        );
        assert_eq!(
            parse("knn_scans_3").unwrap().method,
            Method::Knn(KnnSettings {
                k: 3,
                set: FingerprintSet::Scans
            })
        );
        match parse("double_layer_trajectory_7").unwrap().method {
            Method::DoubleLayerTrajectory(t) => assert_eq!(t.window, 7),
            m => panic!("{m:?}"),
        }
        for bad in [
            "top_k_0",
            "probability_threshold_1.5",
            "distance_threshold_3",
            "knn_x",
            "median",
        ] {
            let e = parse(bad).unwrap_err().to_string();
            assert!(e.contains(bad) && e.contains("methods:"), "{e}");
        }
    }

    #[test]
    fn a_wifi_only_model_gets_the_wifi_methods_only() {
        let names = |model, vision, survey, photos| {
            default_methods(Available {
                model,
                vision,
                survey,
                photos,
            })
            .into_iter()
            .map(|m| m.name)
            .collect::<Vec<_>>()
        };
        assert_eq!(names(true, false, false, false), vec!["wifi", "wifi_mean"]);
        assert_eq!(
            names(true, false, true, false),
            vec!["wifi", "wifi_mean", "knn", "knn_scans"]
        );
        assert_eq!(names(false, false, true, false), vec!["knn", "knn_scans"]);
        // Photos without a model: the pixel match still runs.
        assert_eq!(
            names(false, false, true, true),
            vec!["knn", "knn_scans", "visual_nn"]
        );
        let all = names(true, true, true, true);
        assert_eq!(all.len(), 25);
        for n in ["tang", "top_k_15", "visual_nn", "double_layer_knn"] {
            assert!(all.contains(&n.to_string()), "{n}");
        }
    }
}
