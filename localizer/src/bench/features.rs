//! The localizer's input making, one query at a time: the WiFi planes (preprocessing, 2-D
//! DFT, R, padding, resampling) and the photo planes, outside any network.

use crate::dataset::{Photos, DEFAULT_NOT_HEARD};
use crate::features::{photo_planes, ColumnStats, FeatureSettings, Padding, WifiFeaturizer};
use std::hint::black_box;

/// One shape of WiFi query: M scans of K logical APs made into planes of a side, padded one
/// way.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WifiCase {
    /// Scans per query.
    pub m: usize,
    /// Logical APs.
    pub k: usize,
    /// Side of the output planes, in pixels.
    pub side: usize,
    /// How S and its spectrum are padded from M to K rows.
    pub padding: Padding,
}

impl WifiCase {
    /// Its name in the benchmarks' output: `M=10 K=58 side=58 ZeroRows`.
    pub fn label(&self) -> String {
        format!(
            "M={} K={} side={} {:?}",
            self.m, self.k, self.side, self.padding
        )
    }
}

/// The measured shapes: the default (M = 10, K = 58, side 58, zero rows), zero padding
/// before the DFT, UJI's K in full (128) and resampled to 58 (182), and one scan.
pub const WIFI_CASES: [WifiCase; 5] = [
    WifiCase {
        m: 10,
        k: 58,
        side: 58,
        padding: Padding::ZeroRows,
    },
    WifiCase {
        m: 10,
        k: 58,
        side: 58,
        padding: Padding::ZeroBeforeDft,
    },
    WifiCase {
        m: 10,
        k: 128,
        side: 128,
        padding: Padding::ZeroRows,
    },
    WifiCase {
        m: 10,
        k: 182,
        side: 58,
        padding: Padding::ZeroRows,
    },
    WifiCase {
        m: 1,
        k: 128,
        side: 128,
        padding: Padding::ZeroRows,
    },
];

/// A fixed `m × k` RSSI matrix, in dBm: about 2 in 11 values not heard, the rest from −45 to
/// −92 dBm.
pub fn synthetic_rssi(m: usize, k: usize) -> Vec<i16> {
    (0..m * k)
        .map(|i| match (i * 7919) % 11 {
            0 | 1 => DEFAULT_NOT_HEARD,
            h => -40 - (h as i16 * 5) - (i % 3) as i16,
        })
        .collect()
}

/// Scans of the synthetic survey whose statistics standardize the queries.
const SURVEY_SCANS: usize = 20;

/// The WiFi planes of one query, made again at every [`WifiPlanes::run`].
pub struct WifiPlanes {
    featurizer: WifiFeaturizer,
    rssi: Vec<i16>,
    out: Vec<f32>,
}

impl WifiPlanes {
    /// A featurizer for `case` with the default settings (standardized with the survey's
    /// statistics, here those of a 20-scan synthetic survey) and its query.
    pub fn new(case: WifiCase) -> WifiPlanes {
        let settings = FeatureSettings {
            padding: case.padding,
            ..Default::default()
        };
        let survey = synthetic_rssi(SURVEY_SCANS, case.k);
        let stats = ColumnStats::from_scans(
            [survey.as_slice()],
            case.k,
            DEFAULT_NOT_HEARD,
            settings.floor_dbm,
        );
        let featurizer = WifiFeaturizer::new(case.m, case.k, case.side, settings, Some(stats));
        let out = vec![0f32; featurizer.len()];
        WifiPlanes {
            featurizer,
            rssi: synthetic_rssi(case.m, case.k),
            out,
        }
    }

    /// Makes the query's four planes; returns them.
    pub fn run(&mut self) -> &[f32] {
        self.featurizer
            .planes(black_box(&self.rssi), DEFAULT_NOT_HEARD, &mut self.out);
        black_box(&self.out)
    }
}

/// The photo planes of one query of four 58 × 58 photos.
pub struct PhotoPlanes {
    photos: Photos,
    out: Vec<f32>,
}

impl PhotoPlanes {
    /// Photos per query.
    pub const COUNT: usize = 4;
    /// Photo side, in pixels.
    pub const SIDE: usize = 58;

    /// Four fixed 58 × 58 RGB photos.
    pub fn new() -> PhotoPlanes {
        let (n, side) = (Self::COUNT, Self::SIDE);
        PhotoPlanes {
            photos: Photos {
                count: n,
                width: side as u32,
                height: side as u32,
                pixels: (0..n * side * side * 3).map(|i| (i % 251) as u8).collect(),
            },
            out: vec![0f32; 3 * n * side * side],
        }
    }

    /// Makes the query's 12 planes; returns them.
    pub fn run(&mut self) -> &[f32] {
        photo_planes(black_box(&self.photos), &[0, 1, 2, 3], &mut self.out);
        black_box(&self.out)
    }
}

impl Default for PhotoPlanes {
    fn default() -> Self {
        PhotoPlanes::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_case_makes_four_finite_planes_and_the_same_twice() {
        for case in WIFI_CASES {
            let mut w = WifiPlanes::new(case);
            let first = w.run().to_vec();
            assert_eq!(first.len(), 4 * case.side * case.side, "{}", case.label());
            assert!(first.iter().all(|v| v.is_finite()), "{}", case.label());
            assert!(first.iter().any(|&v| v != 0.0), "{}", case.label());
            assert_eq!(w.run(), first.as_slice());
        }
        assert_eq!(WIFI_CASES[1].label(), "M=10 K=58 side=58 ZeroBeforeDft");
    }

    #[test]
    fn photo_planes_are_twelve_planes_of_the_photos_pixels() {
        let mut p = PhotoPlanes::new();
        let out = p.run();
        assert_eq!(out.len(), 12 * 58 * 58);
        assert!(out.iter().all(|v| v.is_finite()));
        assert!(out.iter().any(|&v| v != out[0]));
    }
}
