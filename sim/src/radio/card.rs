//! The robot's WiFi card: how often it scans, what it can hear, how it reports.
//!
//! These settings belong to the robot, so a scenario embeds [`WifiCard`] (TOML table, every
//! field optional):
//!
//! ```toml
//! [robot.wifi]
//! scan_period_s = 1.0
//! sensitivity_dbm = -95
//! miss_probability = 0.04
//! offset_db = 0.0
//! antenna_height_m = 1.0
//! body_loss_db = 0.0       # robot body behind the antenna; 0 = not modelled
//! body_sector_deg = 90
//! body_bearing_deg = 180
//! ```

use super::params::{non_negative, positive, ParamError};
use serde::{Deserialize, Serialize};
use wivi_dataset::{MAX_RSSI_DBM, MIN_RSSI_DBM};

/// The WiFi card of one robot; every field has a documented default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WifiCard {
    /// Time between the starts of two scans, in seconds.
    pub scan_period_s: f64,
    /// Weakest signal the card reports, in dBm; weaker APs are not heard.
    pub sensitivity_dbm: f32,
    /// Probability that an AP above the sensitivity is missing from one scan.
    pub miss_probability: f32,
    /// What this card reads above (positive) or below the true power, in dB.
    pub offset_db: f32,
    /// Height of the card's antenna above the floor, in metres.
    pub antenna_height_m: f32,
    /// Loss through the robot's own body when it stands between antenna and AP, in dB
    /// (0: the body is not modelled).
    pub body_loss_db: f32,
    /// Width of the sector of bearings the body shadows, in degrees.
    pub body_sector_deg: f32,
    /// Direction of the body's centre seen from the antenna, relative to the robot's heading,
    /// counter-clockwise, in degrees (180: the body is behind the antenna).
    pub body_bearing_deg: f32,
}

impl Default for WifiCard {
    fn default() -> Self {
        WifiCard {
            // One scan a second: the rate of the RSSI series of Youssef & Agrawala (Horus,
            // UMIACS-TR-2003-75) and Kaemarungsi & Krishnamurthy (MobiQuitous 2004). The
            // smartphone of the UJI long-term data scans every 3.85 s (median, our analysis).
            scan_period_s: 1.0,
            // UJI long-term data, months 01–05 (our analysis): 1 % of all readings are at or
            // below −93 dBm, 0.1 % at or below −95; the weakest is −99.
            sensitivity_dbm: -95.0,
            // UJI long-term data (our analysis): an AP whose mean at a point is −75 dBm or
            // stronger is missing from 4.0 % of that point's scans.
            miss_probability: 0.04,
            // The robot that surveys is the robot that tests.
            offset_db: 0.0,
            // Inside TIAGo's torso, below its 1.10 m top with the torso lowered (PAL
            // Robotics, TIAGo datasheet).
            antenna_height_m: 1.0,
            // No published figure for TIAGo's body; a person's is 5 dB at 2.4 GHz (RADAR,
            // Bahl & Padmanabhan 2000): set it to model the robot's.
            body_loss_db: 0.0,
            body_sector_deg: 90.0,
            body_bearing_deg: 180.0,
        }
    }
}

impl WifiCard {
    /// Checks every field's range; the error names the field.
    pub fn check(&self) -> Result<(), ParamError> {
        if !(self.scan_period_s.is_finite() && self.scan_period_s > 0.0) {
            return Err(ParamError {
                field: "scan_period_s".into(),
                message: format!("must be a positive number, is {}", self.scan_period_s),
            });
        }
        let s = self.sensitivity_dbm;
        if !(s.is_finite() && (MIN_RSSI_DBM as f32..=MAX_RSSI_DBM as f32).contains(&s)) {
            return Err(ParamError {
                field: "sensitivity_dbm".into(),
                message: format!("must be a power in [{MIN_RSSI_DBM}, {MAX_RSSI_DBM}] dBm, is {s}"),
            });
        }
        let p = self.miss_probability;
        if !(p.is_finite() && (0.0..=1.0).contains(&p)) {
            return Err(ParamError {
                field: "miss_probability".into(),
                message: format!("must be a probability in [0, 1], is {p}"),
            });
        }
        if !self.offset_db.is_finite() {
            return Err(ParamError {
                field: "offset_db".into(),
                message: format!("must be a number, is {}", self.offset_db),
            });
        }
        positive("antenna_height_m", self.antenna_height_m)?;
        non_negative("body_loss_db", self.body_loss_db)?;
        let w = self.body_sector_deg;
        if !(w.is_finite() && (0.0..=360.0).contains(&w)) {
            return Err(ParamError {
                field: "body_sector_deg".into(),
                message: format!("must be an angle in [0, 360] degrees, is {w}"),
            });
        }
        if !self.body_bearing_deg.is_finite() {
            return Err(ParamError {
                field: "body_bearing_deg".into(),
                message: format!("must be an angle in degrees, is {}", self.body_bearing_deg),
            });
        }
        Ok(())
    }

    /// What the card reports for a received power `dbm`: the integer reading, or `None`
    /// below its sensitivity (quantization rounds to the nearest dBm; readings above 0 dBm
    /// saturate at 0).
    #[inline(always)]
    pub fn report(&self, dbm: f32) -> Option<i16> {
        let v = dbm + self.offset_db;
        if v.is_nan() || v < self.sensitivity_dbm {
            return None;
        }
        Some(round_dbm(v).clamp(MIN_RSSI_DBM, MAX_RSSI_DBM))
    }
}

/// Rounds a power in dBm to the nearest integer (halves up), without a libm call.
#[inline(always)]
pub(crate) fn round_dbm(v: f32) -> i16 {
    // Shift to positive so truncation is floor; every reading lies far above −1024 dBm.
    let shifted = (v + 1024.5).max(0.0);
    (shifted as i32 - 1024).clamp(i16::MIN as i32, i16::MAX as i32) as i16
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn readings_round_to_the_nearest_dbm_and_weak_ones_are_not_heard() {
        let card = WifiCard::default();
        assert_eq!(card.report(-60.4), Some(-60));
        assert_eq!(card.report(-60.6), Some(-61));
        assert_eq!(card.report(-60.5), Some(-60));
        assert_eq!(card.report(-94.9), Some(-95));
        assert_eq!(card.report(-95.1), None);
        assert_eq!(card.report(f32::NAN), None);
        assert_eq!(card.report(12.0), Some(0));
        let loud = WifiCard {
            offset_db: 3.0,
            ..WifiCard::default()
        };
        assert_eq!(loud.report(-97.0), Some(-94));
    }

    #[test]
    fn bad_settings_name_their_field() {
        let bad = WifiCard {
            miss_probability: 1.5,
            ..WifiCard::default()
        };
        assert_eq!(bad.check().unwrap_err().field, "miss_probability");
        assert_eq!(WifiCard::default().check(), Ok(()));
    }
}
