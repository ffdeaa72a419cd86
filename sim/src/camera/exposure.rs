//! Auto exposure (AE) and auto white balance (AWB), as the robot's head camera runs them: each
//! photo is metered (mean linear RGB of the box-filtered view at the base exposure), the
//! exposure follows the metered one with a time constant, exposure time first and then
//! analogue gain, within the sensor's limits; the white balance follows a grey-world estimate
//! held between the ceiling lamps' and daylight's colour. A cheap pass on the encoded photo
//! applies both (one lookup table per channel), then the read noise, which grows with the gain.
//!
//! Every default cites its source here and in `README.md` beside this file.

use super::box_filter::encode_table;
use super::lighting::{DAY_COLOUR, LIGHT_COLOUR};
use super::texture::texels::srgb_to_linear;
use super::CameraError;
use serde::{Deserialize, Serialize};
use std::sync::OnceLock;

/// Whether the camera meters each photo or keeps one setting.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ControlMode {
    /// Metered from the photos (the Orbbec Astra's and Asus Xtion's RGB cameras have auto
    /// exposure and auto white balance on by default: OpenNI 2, `VideoStream` camera settings).
    #[default]
    Auto,
    /// One setting for every photo: the base exposure at unit gain, no white balance gains
    /// (the images the camera gave before it metered, byte for byte).
    Fixed,
}

/// The camera's exposure and white-balance controls (`[camera.exposure]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExposureParams {
    /// Auto exposure or fixed.
    #[serde(default)]
    pub mode: ControlMode,
    /// Auto white balance or fixed.
    #[serde(default)]
    pub white_balance: ControlMode,
    /// Mean linear luminance (0–1 of full scale) auto exposure aims at. Default 0.18: the
    /// reflectance of the photographic mid-grey card that averaging meters are calibrated to
    /// (ISO 2720 reflected-light meters, Kodak grey card).
    #[serde(default = "default_target")]
    pub target_mean: f32,
    /// Exposure time of the base exposure, in milliseconds: the images of a fixed camera
    /// (exposure compensation 0) are those at this time and unit gain. Default 8 ms: the
    /// reflected-light exposure equation `t = K·N²/(L·S)` (ISO 2720, K = 12.5) for a corridor
    /// under 500 lx (EN 12464-1) of mean reflectance 0.4 (L = 64 cd/m²) at f/2 and ISO 100.
    #[serde(default = "default_base_ms")]
    pub base_exposure_ms: f32,
    /// Shortest exposure time, in milliseconds. Default 0.03 ms: one row time of a VGA CMOS
    /// sensor (ON Semiconductor MT9V034 datasheet: minimum coarse shutter width one row,
    /// 752 + 94 columns at 26.6 MHz ≈ 32 µs).
    #[serde(default = "default_min_ms")]
    pub min_exposure_ms: f32,
    /// Longest exposure time, in milliseconds. Default 33.3 ms: one frame at 30 frames/s, the
    /// Orbbec Astra's RGB rate at 640 × 480 (Orbbec Astra datasheet); auto exposure keeps the
    /// frame rate (MT9V034 datasheet: maximum total shutter width, default one frame).
    #[serde(default = "default_max_ms")]
    pub max_exposure_ms: f32,
    /// Least analogue gain (× the base). Default 1.
    #[serde(default = "default_min_gain")]
    pub min_gain: f32,
    /// Most analogue gain (× the base), reached only once the exposure time is at its longest.
    /// Default 4: the MT9V034's maximum analogue gain (datasheet: AGC gain 16–64, 1×–4×).
    #[serde(default = "default_max_gain")]
    pub max_gain: f32,
    /// Time constant of auto exposure and white balance, in camera frames: each frame moves
    /// the setting by `1 − e^(−1/τ)` of the way to the metered one. Default 4.3 frames: the
    /// MT9V034's defaults, half the way per update (AEC low-pass filter 1) every third frame
    /// (AEC update frequency 2): `(1/2)^(1/3) = e^(−1/4.3)` per frame.
    #[serde(default = "default_time_constant")]
    pub time_constant_frames: f32,
    /// Camera frames between two photos of a session when their times are not known (a
    /// contact sheet, `Camera::render`). Default 8: a request's photo is taken 0.27 s after
    /// its quarter turn ends (session.rs), at 30 frames/s.
    #[serde(default = "default_frames_per_photo")]
    pub frames_per_photo: u32,
    /// Frames per second the camera streams at, between photos too: a recorded session's
    /// photos are `Δt × frame_rate_hz` frames apart ([`ExposureParams::settle_timed`]).
    /// Default 30: the Orbbec Astra's RGB stream at 640 × 480 (Orbbec Astra datasheet).
    #[serde(default = "default_frame_rate")]
    pub frame_rate_hz: f32,
}

fn default_frame_rate() -> f32 {
    30.0
}

fn default_target() -> f32 {
    0.18
}
fn default_base_ms() -> f32 {
    8.0
}
fn default_min_ms() -> f32 {
    0.03
}
fn default_max_ms() -> f32 {
    33.3
}
fn default_min_gain() -> f32 {
    1.0
}
fn default_max_gain() -> f32 {
    4.0
}
fn default_time_constant() -> f32 {
    4.3
}
fn default_frames_per_photo() -> u32 {
    8
}

impl Default for ExposureParams {
    fn default() -> Self {
        ExposureParams {
            mode: ControlMode::Auto,
            white_balance: ControlMode::Auto,
            target_mean: default_target(),
            base_exposure_ms: default_base_ms(),
            min_exposure_ms: default_min_ms(),
            max_exposure_ms: default_max_ms(),
            min_gain: default_min_gain(),
            max_gain: default_max_gain(),
            time_constant_frames: default_time_constant(),
            frames_per_photo: default_frames_per_photo(),
            frame_rate_hz: default_frame_rate(),
        }
    }
}

/// The mean linear RGB of a photo at the base exposure, what the camera meters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Metering {
    /// Mean linear red, green, blue (0–1 of full scale).
    pub rgb: [f32; 3],
}

impl Metering {
    /// Mean linear luminance (Rec. 709 weights).
    pub fn luminance(&self) -> f32 {
        luminance(self.rgb)
    }
}

/// The settings one photo was taken with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhotoExposure {
    /// Exposure time, in milliseconds.
    pub exposure_ms: f32,
    /// Analogue gain (× the base).
    pub gain: f32,
    /// White-balance gains on linear red, green, blue.
    pub white_balance: [f32; 3],
}

/// Linear luminance of linear RGB (Rec. 709 / sRGB primaries).
pub fn luminance(rgb: [f32; 3]) -> f32 {
    0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2]
}

/// sRGB byte to linear light in 0–65535, for integer sums.
fn decode16() -> &'static [u32; 256] {
    static T: OnceLock<[u32; 256]> = OnceLock::new();
    T.get_or_init(|| std::array::from_fn(|b| (srgb_to_linear(b as u8) * 65535.0).round() as u32))
}

/// Meters one photo (sRGB RGB8): its mean linear RGB.
pub fn meter(img: &[u8]) -> Metering {
    let dec = decode16();
    // Integer sums (exact, and no chain of dependent float additions): 2^16 per pixel, so a
    // u64 holds any image.
    let mut acc = [0u64; 3];
    for row in img.chunks(3 * 1024) {
        let mut part = [0u32; 3];
        for p in row.chunks_exact(3) {
            part[0] += dec[p[0] as usize];
            part[1] += dec[p[1] as usize];
            part[2] += dec[p[2] as usize];
        }
        for k in 0..3 {
            acc[k] += part[k] as u64;
        }
    }
    let n = (img.len() / 3).max(1) as f64 * 65535.0;
    Metering {
        rgb: acc.map(|a| (a as f64 / n) as f32),
    }
}

/// Multiplies each channel of `img` (sRGB RGB8) by `factor` in linear light, clipping at
/// full scale.
pub fn apply_gains(img: &mut [u8], factor: [f32; 3]) {
    let (dec, enc) = (decode16(), encode_table());
    // Factors in 16.16 fixed point: linear light (0–65535) × factor, integer all the way.
    let luts: [[u8; 256]; 3] = std::array::from_fn(|k| {
        let f = (factor[k].clamp(0.0, 65535.0) * 65536.0).round() as u64;
        std::array::from_fn(|b| enc[((dec[b] as u64 * f + 32768) >> 16).min(65535) as usize])
    });
    let [r, g, b] = &luts;
    for p in img.chunks_exact_mut(3) {
        p[0] = r[p[0] as usize];
        p[1] = g[p[1] as usize];
        p[2] = b[p[2] as usize];
    }
}

/// Chroma of a linear RGB colour along the lamp–daylight axis: `ln(R/B)`.
fn chroma(rgb: [f32; 3]) -> f32 {
    (rgb[0].max(1e-6) / rgb[2].max(1e-6)).ln()
}

/// White-balance gains that make a grey lit at position `s` between the ceiling lamps (0) and
/// daylight (1) grey, interpolated in log space, scaled to keep a grey's luminance.
fn white_balance_gains(s: f32) -> [f32; 3] {
    let neutral = |c: [f32; 3]| [c[1] / c[0], 1.0, c[1] / c[2]];
    let (lamp, day) = (neutral(LIGHT_COLOUR), neutral(DAY_COLOUR));
    let g: [f32; 3] = std::array::from_fn(|k| (lamp[k].ln() * (1.0 - s) + day[k].ln() * s).exp());
    let y = luminance(g);
    g.map(|v| v / y)
}

/// Where a grey-world estimate (the photo's mean colour) lies between the ceiling lamps' colour
/// (0) and daylight's (1), clamped to that range.
fn illuminant_position(m: &Metering) -> f32 {
    let (lamp, day) = (chroma(LIGHT_COLOUR), chroma(DAY_COLOUR));
    ((chroma(m.rgb) - lamp) / (day - lamp)).clamp(0.0, 1.0)
}

impl ExposureParams {
    /// Every control fixed: the camera's images before it metered.
    pub fn fixed() -> ExposureParams {
        ExposureParams {
            mode: ControlMode::Fixed,
            white_balance: ControlMode::Fixed,
            ..ExposureParams::default()
        }
    }

    /// Whether nothing is metered (exposure and white balance both fixed).
    pub fn is_fixed(&self) -> bool {
        self.mode == ControlMode::Fixed && self.white_balance == ControlMode::Fixed
    }

    /// The settings of the base exposure: the base time at unit gain, no white balance.
    pub fn base(&self) -> PhotoExposure {
        PhotoExposure {
            exposure_ms: self.base_exposure_ms,
            gain: 1.0,
            white_balance: [1.0; 3],
        }
    }

    /// Share of the way to the metered setting still left after one photo's frames.
    pub fn lag_per_photo(&self) -> f32 {
        (-(self.frames_per_photo as f32) / self.time_constant_frames).exp()
    }

    /// Camera frames after which a step in the scene's brightness is followed to within
    /// `share` of the step (e.g. 0.1): `⌈τ·ln(1/share)⌉`.
    pub fn frames_to_settle(&self, share: f32) -> u32 {
        (self.time_constant_frames * (1.0 / share).ln()).ceil() as u32
    }

    /// Exposure time and gain giving relative exposure `e` (× the base): time first, then
    /// gain, each within its limits.
    fn split(&self, e: f32) -> (f32, f32) {
        let t = (e * self.base_exposure_ms / self.min_gain)
            .clamp(self.min_exposure_ms, self.max_exposure_ms);
        let g = (e * self.base_exposure_ms / t).clamp(self.min_gain, self.max_gain);
        (t, g)
    }

    /// The settings of one session's photos (`meters`, in the order they were taken), the
    /// first settled on its own metering (the robot stood there before), each next one
    /// [`Self::lag_per_photo`] of the way from the previous one to its own metered one.
    /// `compensation_ev` scales the target (exposure compensation).
    pub fn settle(&self, meters: &[Metering], compensation_ev: f32) -> Vec<PhotoExposure> {
        self.settle_after(meters, None, compensation_ev)
    }

    /// [`Self::settle`] for photos taken at `times_s` (seconds, one per photo, in order):
    /// between two photos the camera streams `Δt × frame_rate_hz` frames, and each moves the
    /// setting toward the later photo's metering (the views during a turn between them are
    /// taken as the earlier view: an upper bound of the lag). A survey point's photos 10 s
    /// apart, or a request's 2–3 s apart (its quarter turns), arrive settled; photos taken
    /// a few frames apart do not.
    pub fn settle_timed(
        &self,
        meters: &[Metering],
        times_s: &[f64],
        compensation_ev: f32,
    ) -> Vec<PhotoExposure> {
        self.settle_after(meters, Some(times_s), compensation_ev)
    }

    fn settle_after(
        &self,
        meters: &[Metering],
        times_s: Option<&[f64]>,
        compensation_ev: f32,
    ) -> Vec<PhotoExposure> {
        let fixed_lag = self.lag_per_photo();
        let lag_at = |k: usize| match times_s {
            Some(t) if k > 0 && k < t.len() => {
                let frames = ((t[k] - t[k - 1]).max(0.0) * self.frame_rate_hz as f64) as f32;
                (-frames / self.time_constant_frames).exp()
            }
            _ => fixed_lag,
        };
        let target = self.target_mean * 2f32.powf(compensation_ev);
        let lo = self.min_exposure_ms * self.min_gain / self.base_exposure_ms;
        let hi = self.max_exposure_ms * self.max_gain / self.base_exposure_ms;
        let mut state: Option<(f32, f32)> = None;
        meters
            .iter()
            .enumerate()
            .map(|(k, m)| {
                let lag = lag_at(k);
                let y = m.luminance();
                let want_e = if y > 0.0 { target / y } else { hi }.clamp(lo, hi);
                let want_s = illuminant_position(m);
                let (e, s) = match state {
                    None => (want_e, want_s),
                    Some((e, s)) => (want_e + (e - want_e) * lag, want_s + (s - want_s) * lag),
                };
                state = Some((e, s));
                let (exposure_ms, gain) = match self.mode {
                    ControlMode::Auto => self.split(e),
                    ControlMode::Fixed => (self.base_exposure_ms, 1.0),
                };
                PhotoExposure {
                    exposure_ms,
                    gain,
                    white_balance: match self.white_balance {
                        ControlMode::Auto => white_balance_gains(s),
                        ControlMode::Fixed => [1.0; 3],
                    },
                }
            })
            .collect()
    }

    /// Checks every setting's range.
    pub fn validate(&self) -> Result<(), CameraError> {
        let bad = |field: &'static str, message: String| Err(CameraError::Param { field, message });
        let within = |v: f32, lo: f32, hi: f32| v.is_finite() && v >= lo && v <= hi;
        if !(self.target_mean.is_finite() && self.target_mean > 0.0 && self.target_mean < 1.0) {
            return bad(
                "exposure.target_mean",
                format!(
                    "must lie between 0 and 1 (a mean linear luminance), is {}",
                    self.target_mean
                ),
            );
        }
        for (field, v) in [
            ("exposure.base_exposure_ms", self.base_exposure_ms),
            ("exposure.min_exposure_ms", self.min_exposure_ms),
            ("exposure.max_exposure_ms", self.max_exposure_ms),
        ] {
            if !(within(v, 0.0, 10_000.0) && v > 0.0) {
                return bad(field, format!("must lie in 0–10000 ms (above 0), is {v}"));
            }
        }
        if self.max_exposure_ms < self.min_exposure_ms {
            return bad(
                "exposure.max_exposure_ms",
                format!(
                    "must not be below exposure.min_exposure_ms ({} ms), is {}",
                    self.min_exposure_ms, self.max_exposure_ms
                ),
            );
        }
        for (field, v) in [
            ("exposure.min_gain", self.min_gain),
            ("exposure.max_gain", self.max_gain),
        ] {
            if !within(v, 1.0, 1024.0) {
                return bad(field, format!("must lie in 1–1024, is {v}"));
            }
        }
        if self.max_gain < self.min_gain {
            return bad(
                "exposure.max_gain",
                format!(
                    "must not be below exposure.min_gain ({}), is {}",
                    self.min_gain, self.max_gain
                ),
            );
        }
        if !(within(self.time_constant_frames, 0.0, 10_000.0) && self.time_constant_frames > 0.0) {
            return bad(
                "exposure.time_constant_frames",
                format!(
                    "must lie in 0–10000 frames (above 0), is {}",
                    self.time_constant_frames
                ),
            );
        }
        if !(within(self.frame_rate_hz, 0.0, 10_000.0) && self.frame_rate_hz > 0.0) {
            return bad(
                "exposure.frame_rate_hz",
                format!(
                    "must lie in 0–10000 frames/s (above 0), is {}",
                    self.frame_rate_hz
                ),
            );
        }
        if !(1..=100_000).contains(&self.frames_per_photo) {
            return bad(
                "exposure.frames_per_photo",
                format!("must lie in 1–100000, is {}", self.frames_per_photo),
            );
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grey(y: f32) -> Metering {
        Metering { rgb: [y; 3] }
    }

    #[test]
    fn photos_seconds_apart_arrive_settled_and_photos_frames_apart_do_not() {
        let p = ExposureParams::default();
        let meters = [grey(0.09), grey(0.045)];
        let alone = p.settle(&meters[1..], 0.0)[0];
        let e = |s: &PhotoExposure| s.exposure_ms * s.gain;
        // A request's next photo 2 s later (a quarter turn): 60 frames, settled.
        let later = p.settle_timed(&meters, &[100.0, 102.0], 0.0)[1];
        assert!(
            (e(&later) / e(&alone) - 1.0).abs() < 1e-4,
            "{later:?} {alone:?}"
        );
        // 0.1 s later: 3 frames, e^(−3/4.3) ≈ 0.50 of the way still to go.
        let soon = p.settle_timed(&meters, &[100.0, 100.1], 0.0);
        let (from, to) = (e(&soon[0]), e(&alone));
        let left = (to - e(&soon[1])) / (to - from);
        assert!((left - (-3.0f32 / 4.3).exp()).abs() < 0.01, "{left}");
        // Untimed photos are `frames_per_photo` (8) apart: e^(−8/4.3) ≈ 0.16 to go.
        let untimed = p.settle(&meters, 0.0)[1];
        let left = (to - e(&untimed)) / (to - from);
        assert!((left - p.lag_per_photo()).abs() < 0.01, "{left}");
    }

    #[test]
    fn a_step_in_brightness_settles_to_within_ten_percent_in_the_stated_frames() {
        let one_frame = ExposureParams {
            frames_per_photo: 1,
            ..ExposureParams::default()
        };
        // τ = 4.3 frames: ⌈4.3 · ln 10⌉ = ⌈9.9⌉ = 10 frames.
        let n = one_frame.frames_to_settle(0.1);
        assert_eq!(n, 10);
        // Standing in a scene of luminance 0.09, then one of 0.045 (one stop darker): the
        // exposure goes from 2 to 4 (× the base).
        let mut meters = vec![grey(0.09)];
        meters.extend(std::iter::repeat_n(grey(0.045), 12));
        let e: Vec<f32> = one_frame
            .settle(&meters, 0.0)
            .iter()
            .map(|p| p.exposure_ms * p.gain / one_frame.base_exposure_ms)
            .collect();
        assert!((e[0] - 2.0).abs() < 1e-4, "{e:?}");
        let left = |i: usize| (4.0 - e[i]) / 2.0;
        assert!(left(n as usize - 1) > 0.1, "{e:?}");
        assert!(left(n as usize) < 0.1, "{e:?}");
        // At the default 8 frames a photo, a photo is 1 − e^(−8/4.3) = 84 % of the way there,
        // within 10 % after the second photo.
        let d = ExposureParams::default();
        assert!((d.lag_per_photo() - 0.156).abs() < 0.001);
        let e: Vec<f32> = d
            .settle(&meters, 0.0)
            .iter()
            .map(|p| p.exposure_ms * p.gain / d.base_exposure_ms)
            .collect();
        assert!(
            (4.0 - e[1]) / 2.0 > 0.1 && (4.0 - e[2]) / 2.0 < 0.1,
            "{e:?}"
        );
    }

    #[test]
    fn exposure_time_rises_first_then_gain_up_to_the_limits() {
        let p = ExposureParams::default();
        let s = p.settle(&[grey(0.18), grey(0.04), grey(0.01), grey(0.0)], 0.0);
        let all = ExposureParams {
            frames_per_photo: 1000,
            ..p
        }
        .settle(&[grey(0.18), grey(0.04), grey(0.01), grey(0.0)], 0.0);
        // Settled on 0.18: the base exposure.
        assert!((s[0].exposure_ms - 8.0).abs() < 1e-3 && s[0].gain == 1.0);
        // 0.04: 4.5 × the base, 33.3 ms at 1.08 gain.
        assert!((all[1].exposure_ms - 33.3).abs() < 1e-3);
        assert!((all[1].gain - 36.0 / 33.3).abs() < 1e-3, "{:?}", all[1]);
        // Darker: the gain stops at 4, a dark room stays dark.
        assert!((all[2].gain - 4.0).abs() < 1e-4 && (all[3].gain - 4.0).abs() < 1e-4);
        // A bright view: shorter time at least gain.
        let b = p.settle(&[grey(0.9)], 0.0)[0];
        assert!((b.exposure_ms - 1.6).abs() < 1e-3 && b.gain == 1.0, "{b:?}");
        // +1 EV compensation doubles the exposure.
        let c = p.settle(&[grey(0.9)], 1.0)[0];
        assert!((c.exposure_ms - 3.2).abs() < 1e-3);
    }

    #[test]
    fn white_balance_stays_between_the_lamps_and_daylight() {
        let p = ExposureParams::default();
        let lamp = Metering { rgb: LIGHT_COLOUR };
        let day = Metering { rgb: DAY_COLOUR };
        let s = p.settle(&[lamp], 0.0)[0].white_balance;
        // A grey under the lamps comes out grey.
        let out: Vec<f32> = (0..3).map(|k| LIGHT_COLOUR[k] * s[k]).collect();
        assert!((out[0] - out[2]).abs() < 1e-4 && (out[0] - out[1]).abs() < 1e-4);
        let d = p.settle(&[day], 0.0)[0].white_balance;
        let out: Vec<f32> = (0..3).map(|k| DAY_COLOUR[k] * d[k]).collect();
        assert!((out[0] - out[2]).abs() < 1e-4);
        // A red room is not taken for a red light: the gains stop at the lamps'.
        let red = p.settle(
            &[Metering {
                rgb: [0.5, 0.1, 0.05],
            }],
            0.0,
        )[0]
        .white_balance;
        assert_eq!(red, s);
        // Grey's luminance is kept.
        assert!((luminance(s) - 1.0).abs() < 1e-5);
    }

    #[test]
    fn gains_of_one_change_no_byte() {
        let mut img: Vec<u8> = (0..=255).flat_map(|b| [b, b, b]).collect();
        let before = img.clone();
        apply_gains(&mut img, [1.0; 3]);
        assert_eq!(img, before);
        apply_gains(&mut img, [2.0, 1.0, 0.5]);
        // In linear light: sRGB 128 is 0.216, doubled and halved.
        let want = |f: f32| super::super::texture::texels::linear_to_srgb(srgb_to_linear(128) * f);
        assert_eq!(&img[128 * 3..128 * 3 + 3], &[want(2.0), 128, want(0.5)]);
        assert_eq!(img[255 * 3], 255);
    }

    #[test]
    fn settings_out_of_range_are_refused_naming_the_field() {
        let field = |p: ExposureParams| match p.validate() {
            Err(CameraError::Param { field, .. }) => field,
            other => panic!("{other:?}"),
        };
        let d = ExposureParams::default();
        assert!(d.validate().is_ok());
        assert_eq!(
            field(ExposureParams {
                target_mean: -0.1,
                ..d
            }),
            "exposure.target_mean"
        );
        assert_eq!(
            field(ExposureParams {
                target_mean: f32::NAN,
                ..d
            }),
            "exposure.target_mean"
        );
        assert_eq!(
            field(ExposureParams {
                time_constant_frames: 0.0,
                ..d
            }),
            "exposure.time_constant_frames"
        );
        assert_eq!(
            field(ExposureParams {
                min_gain: 8.0,
                max_gain: 2.0,
                ..d
            }),
            "exposure.max_gain"
        );
        assert_eq!(
            field(ExposureParams {
                min_exposure_ms: 40.0,
                ..d
            }),
            "exposure.max_exposure_ms"
        );
        assert_eq!(
            field(ExposureParams {
                base_exposure_ms: f32::INFINITY,
                ..d
            }),
            "exposure.base_exposure_ms"
        );
        assert_eq!(
            field(ExposureParams {
                frames_per_photo: 0,
                ..d
            }),
            "exposure.frames_per_photo"
        );
        assert_eq!(
            field(ExposureParams {
                frame_rate_hz: f32::NAN,
                ..d
            }),
            "exposure.frame_rate_hz"
        );
    }
}
