//! The four WiFi planes A(S̃), P(S̃), R, S of one query (eq. `likelihood_wifi`), computed with
//! reused FFT plans and buffers.

use super::correlation::correlation;
use super::resample::AreaResampler;
use super::spectrum::{amplitude, phase, Spectrum2d};
use super::WIFI_PLANES;
use super::{natural_side, preprocess, ColumnStats, FeatureSettings, Padding, Standardize};

/// Computes the WiFi planes of M×K RSSI matrices, `4 × side × side` floats each (channel
/// order A, P, R, S). One per worker thread; clone it for another.
#[derive(Debug, Clone)]
pub struct WifiFeaturizer {
    settings: FeatureSettings,
    m: usize,
    k: usize,
    natural: usize,
    side: usize,
    stats: Option<ColumnStats>,
    spectrum: Spectrum2d,
    s: Vec<f32>,
    padded: Vec<f32>,
    r: Vec<f32>,
    planes: Vec<f32>,
    resampler: Option<AreaResampler>,
}

impl WifiFeaturizer {
    /// A featurizer for `m` scans × `k` APs giving planes of side `side` (resampled from
    /// max(m, k) when different). `stats` are the survey's per-AP statistics, required (and
    /// only used) with [`Standardize::Survey`] and [`Standardize::Pooled`].
    pub fn new(
        m: usize,
        k: usize,
        side: usize,
        settings: FeatureSettings,
        stats: Option<ColumnStats>,
    ) -> Self {
        assert!(m > 0 && k > 0 && side > 0, "empty WiFi matrix or plane");
        let stats = match settings.standardize {
            Standardize::PerQuery => None,
            Standardize::Survey | Standardize::Pooled => {
                let s = stats.expect("survey standardization needs the survey's AP statistics");
                assert!(
                    s.mean_dbm.len() == k && s.std_db.len() == k,
                    "stats are not of K APs"
                );
                Some(s)
            }
        };
        let natural = natural_side(m, k);
        let spectrum = match settings.padding {
            Padding::ZeroRows => Spectrum2d::new(m, k),
            Padding::ZeroBeforeDft => Spectrum2d::new(natural, natural),
        };
        WifiFeaturizer {
            settings,
            m,
            k,
            natural,
            side,
            stats,
            spectrum,
            s: vec![0.0; m * k],
            padded: vec![0.0; natural * natural],
            r: vec![0.0; k * k],
            planes: vec![0.0; WIFI_PLANES * natural * natural],
            resampler: (natural != side).then(|| AreaResampler::new(natural, side)),
        }
    }

    /// Side of the output planes, in pixels.
    pub fn side(&self) -> usize {
        self.side
    }

    /// Floats per output: `4 × side × side`.
    pub fn len(&self) -> usize {
        WIFI_PLANES * self.side * self.side
    }

    /// Always false: a featurizer's output has four planes.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The planes of the row-major `m × k` matrix `values` (dBm, `not_heard` where absent)
    /// into `out` (`4 × side × side`: A, P, R, S).
    pub fn planes(&mut self, values: &[i16], not_heard: i16, out: &mut [f32]) {
        let (m, k, l) = (self.m, self.k, self.natural);
        assert_eq!(out.len(), self.len(), "output is not 4 × side × side");
        preprocess(
            values,
            m,
            k,
            not_heard,
            self.settings.floor_dbm,
            self.stats.as_ref(),
            &mut self.s,
        );
        self.planes.fill(0.0);
        let plane = l * l;
        let (amp, rest) = self.planes.split_at_mut(plane);
        let (pha, rest) = rest.split_at_mut(plane);
        let (cor, sig) = rest.split_at_mut(plane);
        for r in 0..m {
            sig[r * l..r * l + k].copy_from_slice(&self.s[r * k..(r + 1) * k]);
        }
        let (rows, cols, spec) = match self.settings.padding {
            Padding::ZeroRows => (m, k, self.spectrum.transform(&self.s)),
            Padding::ZeroBeforeDft => {
                self.padded.copy_from_slice(sig);
                (l, l, self.spectrum.transform(&self.padded))
            }
        };
        for r in 0..rows {
            for c in 0..cols {
                let z = spec[r * cols + c];
                amp[r * l + c] = amplitude(z);
                pha[r * l + c] = phase(z);
            }
        }
        correlation(&self.s, m, k, &mut self.r);
        for a in 0..k {
            cor[a * l..a * l + k].copy_from_slice(&self.r[a * k..(a + 1) * k]);
        }
        match &mut self.resampler {
            None => out.copy_from_slice(&self.planes),
            Some(rs) => {
                let t = rs.to() * rs.to();
                for p in 0..WIFI_PLANES {
                    rs.apply(
                        &self.planes[p * plane..(p + 1) * plane],
                        &mut out[p * t..(p + 1) * t],
                    );
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::features::DEFAULT_FLOOR_DBM;

    const NH: i16 = 127;
    /// These tests need no survey statistics: each query standardizes itself.
    const PER_QUERY: FeatureSettings = FeatureSettings {
        floor_dbm: DEFAULT_FLOOR_DBM,
        standardize: Standardize::PerQuery,
        padding: Padding::ZeroRows,
    };

    fn scans(m: usize, k: usize) -> Vec<i16> {
        (0..m * k)
            .map(|i| {
                let (r, c) = (i / k, i % k);
                if c % 7 == 3 {
                    NH
                } else {
                    -40 - (c as i16 % 30) - ((r * 5 + c * 3) % 4) as i16
                }
            })
            .collect()
    }

    #[test]
    fn planes_are_a_p_r_s_zero_padded_to_k_rows() {
        let (m, k) = (10, 58);
        let v = scans(m, k);
        let mut f = WifiFeaturizer::new(m, k, k, PER_QUERY, None);
        let mut out = vec![f32::NAN; f.len()];
        f.planes(&v, NH, &mut out);
        assert!(out.iter().all(|x| x.is_finite()));
        let p = k * k;
        let (a, ph, r, s) = (&out[..p], &out[p..2 * p], &out[2 * p..3 * p], &out[3 * p..]);
        // S: the preprocessed matrix in the first M rows, zeros below.
        let mut want = vec![0f32; m * k];
        preprocess(&v, m, k, NH, -100.0, None, &mut want);
        assert_eq!(&s[..m * k], &want[..]);
        assert!(s[m * k..].iter().all(|&x| x == 0.0));
        // A and P: the M×K spectrum, zero rows below; Parseval over the first M rows.
        assert!(a[m * k..].iter().all(|&x| x == 0.0) && ph[m * k..].iter().all(|&x| x == 0.0));
        let e_s: f32 = want.iter().map(|x| x * x).sum();
        let e_a: f32 = a.iter().map(|x| x * x).sum();
        assert!((e_s - e_a).abs() < 1e-3 * e_s);
        // Centred columns: the temporal DC row of S̃ is zero, so is its phase.
        assert!(a[..k].iter().all(|&x| x < 1e-4) && ph[..k].iter().all(|&x| x == 0.0));
        // R: K×K, symmetric, unit diagonal where the AP varies, 0 for never-heard APs.
        assert!((r[0] - 1.0).abs() < 1e-5);
        assert_eq!(r[3 * k + 3], 0.0);
        assert_eq!(r[5 * k + 9], r[9 * k + 5]);
    }

    #[test]
    fn padding_before_the_dft_gives_a_full_square_spectrum_of_the_same_energy() {
        let (m, k) = (10, 58);
        let v = scans(m, k);
        let settings = FeatureSettings {
            padding: Padding::ZeroBeforeDft,
            ..PER_QUERY
        };
        let mut f = WifiFeaturizer::new(m, k, k, settings, None);
        let mut out = vec![0f32; f.len()];
        f.planes(&v, NH, &mut out);
        let p = k * k;
        let e_s: f32 = out[3 * p..].iter().map(|x| x * x).sum();
        let e_a: f32 = out[..p].iter().map(|x| x * x).sum();
        assert!((e_s - e_a).abs() < 1e-3 * e_s, "{e_s} {e_a}");
        assert!(
            out[m * k..p].iter().any(|&x| x > 1e-3),
            "rows beyond M hold spectrum"
        );
    }

    #[test]
    fn few_aps_and_more_scans_than_aps_make_a_finite_resampled_plane() {
        // M = 10 > K = 6: planes are 10×10 before resampling to 16×16.
        let v = scans(10, 6);
        let mut f = WifiFeaturizer::new(10, 6, 16, PER_QUERY, None);
        let mut out = vec![f32::NAN; f.len()];
        assert_eq!(out.len(), 4 * 16 * 16);
        f.planes(&v, NH, &mut out);
        assert!(out.iter().all(|x| x.is_finite()));
        assert!(out[3 * 256..].iter().any(|&x| x != 0.0));
    }

    #[test]
    fn nothing_heard_gives_all_zero_planes() {
        let v = vec![NH; 10 * 58];
        let mut f = WifiFeaturizer::new(10, 58, 58, PER_QUERY, None);
        let mut out = vec![f32::NAN; f.len()];
        f.planes(&v, NH, &mut out);
        assert!(out.iter().all(|&x| x == 0.0));
    }
}
