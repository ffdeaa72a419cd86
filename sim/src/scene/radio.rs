//! Propagation parameters of a scene (the `[radio]` table): part of the scene file, read by
//! the radio simulator (`crate::radio`, which re-exports them as `radio::params`).
//!
//! Each default names its source; `sim/src/radio/README.md` lists them in one table, with the
//! analysis of the UJI long-term data that gives the day-to-day figures.

use serde::{Deserialize, Serialize};

/// How radio propagates on this floor; every field has a documented default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RadioParams {
    /// Distance power-loss exponent n of the log-distance model beyond the 1 m reference.
    pub path_loss_exponent: f32,
    /// Standard deviation of the static log-normal shadowing, in dB.
    pub shadowing_sigma_db: f32,
    /// Distance at which the shadowing's correlation falls to 1/e (Gudmundson's exponential
    /// model), in metres.
    pub shadowing_decorrelation_m: f32,
    /// Standard deviation of the part of the shadowing drawn afresh each day, in dB.
    pub shadowing_day_sigma_db: f32,
    /// Rician K-factor of a line-of-sight link, in dB (no line of sight: Rayleigh).
    pub los_k_factor_db: f32,
    /// RMS delay spread of the channel, in ns: sets how much the 20 MHz measurement bandwidth
    /// averages the fading out.
    pub rms_delay_spread_ns: f32,
    /// Time over which the fading's complex gain decorrelates to 1/e at 2.4 GHz, in seconds
    /// (at 5 GHz it is shorter by the ratio of the carriers: Doppler scales with frequency).
    pub coherence_time_s: f32,
    /// Standard deviation of the slow drift of each AP radio's power, in dB.
    pub drift_sigma_db: f32,
    /// Time constant of the slow drift (Ornstein–Uhlenbeck), in days.
    pub drift_time_constant_days: f32,
    /// Standard deviation of the fast (within-a-day) drift of each AP radio's power, in dB.
    pub drift_hourly_sigma_db: f32,
    /// Time constant of the fast drift (Ornstein–Uhlenbeck), in hours.
    pub drift_hourly_time_constant_h: f32,
    /// Loss through one person standing in the path at 2.4 GHz, in dB.
    pub body_loss_2g4_db: f32,
    /// Loss through one person standing in the path at 5 GHz, in dB.
    pub body_loss_5g_db: f32,
}

impl Default for RadioParams {
    fn default() -> Self {
        RadioParams {
            // Free-space exponent: walls are counted one by one (COST 231 multi-wall model,
            // COST Action 231 final report, ch. 4.7), so the distance term is free space.
            // ITU-R P.1238's office exponent (N = 30) folds the walls in and would count
            // them twice here.
            path_loss_exponent: 2.0,
            // 3GPP TR 38.901 (V16.1.0) Table 7.4.1-1, InH-Office LOS: σ_SF = 3 dB. The LOS
            // figure, because the multi-wall term already carries what makes NLOS worse.
            shadowing_sigma_db: 3.0,
            // 3GPP TR 38.901 Table 7.5-6 part 1, InH-Office LOS: shadow-fading correlation
            // distance 10 m (exponential model of Gudmundson, Electronics Letters 27(23), 1991).
            shadowing_decorrelation_m: 10.0,
            // UJI long-term data (Mendoza-Silva et al., Data 3(1), 2018), months 01–05, our
            // analysis: a point's mean RSSI from one AP moves by 1.9–2.3 dB (sd, beyond the
            // sampling noise, AP offsets removed) between sessions hours to months apart,
            // not growing with the gap: 2.0/√2 dB drawn afresh per session.
            shadowing_day_sigma_db: 1.4,
            // IEEE 802.11 TGn channel models (Erceg et al., IEEE 802.11-03/940r4, 2004),
            // model D (typical office), LOS below the breakpoint: K = 3 dB.
            los_k_factor_db: 3.0,
            // TGn model D: RMS delay spread 50 ns.
            rms_delay_spread_ns: 50.0,
            // TGn: fixed terminals, people moving around at the environmental speed
            // v0 = 1.2 km/h; bell-shaped Doppler spectrum 1/(1 + 9 (f/f_d)²), f_d = v0/λ,
            // whose correlation decays as exp(−2π f_d τ/3): 1/e after 3λ/(2π v0) = 0.176 s
            // at 2.437 GHz.
            coherence_time_s: 0.176,
            // UJI long-term data, months 01–05, our analysis (README.md beside this file): an
            // AP's offset (mean over the points, the points' own scatter removed) between two
            // sessions differs by 0.9 dB (sd) when they are hours to ten days apart, and by
            // 1.55 dB when months apart, the growth levelling off after a few weeks. Two OU
            // terms: fast 2σ² = 0.9² → σ = 0.65 dB, τ a few hours (sessions on one day are
            // 3–9 h apart, already fully apart: 2 h); slow 2σ² = 1.55² − 0.9² → σ = 0.9 dB,
            // τ = 15 days (1.37 dB at 10–25 days apart).
            drift_sigma_db: 0.9,
            drift_time_constant_days: 15.0,
            drift_hourly_sigma_db: 0.65,
            drift_hourly_time_constant_h: 2.0,
            // Bahl & Padmanabhan, RADAR (IEEE INFOCOM 2000): a user's body between card and
            // AP lowers the signal strength by up to 5 dB at 2.4 GHz.
            body_loss_2g4_db: 5.0,
            // Cotton & Scanlon, IEEE Antennas Wireless Propag. Lett. 3, 2004: body shadowing
            // of a 5.2 GHz link in a corridor, 5.4 dB (15.7 dB in a small office, where less
            // multipath fills the shadow in).
            body_loss_5g_db: 5.4,
        }
    }
}

/// A parameter out of its range: the field (as written in the file) and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamError {
    /// The field, relative to its table: `shadowing_sigma_db`.
    pub field: String,
    /// What is wrong, as a phrase without a trailing full stop.
    pub message: String,
}

impl std::fmt::Display for ParamError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.field, self.message)
    }
}

impl std::error::Error for ParamError {}

/// `Err` unless `v` is finite and above zero.
pub(crate) fn positive(field: &str, v: f32) -> Result<(), ParamError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(ParamError {
            field: field.into(),
            message: format!("must be a positive number, is {v}"),
        })
    }
}

/// `Err` unless `v` is finite and at least zero.
pub(crate) fn non_negative(field: &str, v: f32) -> Result<(), ParamError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(ParamError {
            field: field.into(),
            message: format!("must be 0 or more, is {v}"),
        })
    }
}

impl RadioParams {
    /// Checks every field's range; the error names the field.
    pub fn check(&self) -> Result<(), ParamError> {
        positive("path_loss_exponent", self.path_loss_exponent)?;
        non_negative("shadowing_sigma_db", self.shadowing_sigma_db)?;
        positive("shadowing_decorrelation_m", self.shadowing_decorrelation_m)?;
        non_negative("shadowing_day_sigma_db", self.shadowing_day_sigma_db)?;
        if !self.los_k_factor_db.is_finite() {
            return Err(ParamError {
                field: "los_k_factor_db".into(),
                message: format!("must be a number, is {}", self.los_k_factor_db),
            });
        }
        non_negative("rms_delay_spread_ns", self.rms_delay_spread_ns)?;
        positive("coherence_time_s", self.coherence_time_s)?;
        non_negative("drift_sigma_db", self.drift_sigma_db)?;
        positive("drift_time_constant_days", self.drift_time_constant_days)?;
        non_negative("drift_hourly_sigma_db", self.drift_hourly_sigma_db)?;
        positive(
            "drift_hourly_time_constant_h",
            self.drift_hourly_time_constant_h,
        )?;
        non_negative("body_loss_2g4_db", self.body_loss_2g4_db)?;
        non_negative("body_loss_5g_db", self.body_loss_5g_db)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_pass_and_a_negative_sigma_is_named() {
        assert_eq!(RadioParams::default().check(), Ok(()));
        let p = RadioParams {
            shadowing_sigma_db: -1.0,
            ..RadioParams::default()
        };
        assert_eq!(p.check().unwrap_err().field, "shadowing_sigma_db");
    }
}
