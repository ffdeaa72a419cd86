//! The seeds of a scenario: one master seed, and the seed of each part derived from it by
//! name unless the file sets it.

use crate::seeds::sub_seed;
use serde::{Deserialize, Serialize};

/// The `[seeds]` table: a master seed and optional explicit seeds per part.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SeedSpec {
    /// The seed every other seed derives from.
    pub master: u64,
    /// The building's radio realization (shadowing, AP drift), shared by every day.
    pub radio_environment: Option<u64>,
    /// The radio's measurement noise (fading, missed scans), drawn afresh per day.
    pub radio_measurement: Option<u64>,
    /// The people of each day.
    pub people: Option<u64>,
    /// The camera's sensor noise.
    pub camera: Option<u64>,
    /// The ground-truth pose error.
    pub pose_noise: Option<u64>,
    /// Random AP reconfigurations and the BSSIDs of replaced APs.
    pub changes: Option<u64>,
    /// The localizer's training run (pair draw, shuffles, weight initialization).
    pub training: Option<u64>,
}

/// Every seed of a scenario, resolved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Seeds {
    /// The master seed.
    pub master: u64,
    /// See [`SeedSpec::radio_environment`].
    pub radio_environment: u64,
    /// See [`SeedSpec::radio_measurement`].
    pub radio_measurement: u64,
    /// See [`SeedSpec::people`].
    pub people: u64,
    /// See [`SeedSpec::camera`].
    pub camera: u64,
    /// See [`SeedSpec::pose_noise`].
    pub pose_noise: u64,
    /// See [`SeedSpec::changes`].
    pub changes: u64,
    /// See [`SeedSpec::training`].
    pub training: u64,
}

impl SeedSpec {
    /// Each part's seed: the explicit one, or the master's sub-seed of the part's name.
    pub fn resolve(&self) -> Seeds {
        let m = self.master;
        let pick = |v: Option<u64>, name: &str| v.unwrap_or_else(|| sub_seed(m, name));
        Seeds {
            master: m,
            radio_environment: pick(self.radio_environment, "radio_environment"),
            radio_measurement: pick(self.radio_measurement, "radio_measurement"),
            people: pick(self.people, "people"),
            camera: pick(self.camera, "camera"),
            pose_noise: pick(self.pose_noise, "pose_noise"),
            changes: pick(self.changes, "changes"),
            training: pick(self.training, "training"),
        }
    }
}

impl Seeds {
    /// The seed of `part` (one of the fields above) for the day named `day`.
    pub fn for_day(part: u64, day: &str) -> u64 {
        sub_seed(part, &format!("day/{day}"))
    }
}
