//! The dataset manifest (`manifest.json`): what every record of the directory shares.

use serde::{Deserialize, Serialize};

/// Schema version this build writes and the only one it reads.
pub const SCHEMA_VERSION: u32 = 1;

/// Default value that stands for "AP not heard in this scan" in RSSI files (no real reading
/// is ever positive in dBm).
pub const DEFAULT_NOT_HEARD: i16 = 127;

/// What a dataset holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DatasetKind {
    /// Per surveyed point: its long RSSI series and its photo ring (training data).
    Survey,
    /// Per localization request: M scans and S photos with the ground-truth pose (test data).
    Query,
}

/// The manifest of a dataset directory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// Format version: [`SCHEMA_VERSION`].
    pub schema_version: u32,
    /// Survey or query.
    pub kind: DatasetKind,
    /// The K logical AP ids (BSSIDs), in column order of every RSSI matrix.
    pub aps: Vec<String>,
    /// Value in RSSI files that means "not heard" (never a reading).
    pub not_heard: i16,
    /// Size of every photo; `None` for a WiFi-only dataset.
    pub image: Option<ImageSpec>,
    /// The localization cells (classes): one per surveyed position.
    pub cells: Vec<Cell>,
    /// The coordinate frame of every position.
    pub frame: Frame,
    /// Where the data comes from.
    pub provenance: Provenance,
    /// Number of records in `records.json`.
    pub records: usize,
}

/// Size of one photo.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImageSpec {
    /// Width, in pixels.
    pub width: u32,
    /// Height, in pixels.
    pub height: u32,
    /// Channels per pixel: 3 (RGB, 8 bits each).
    pub channels: u32,
}

/// A localization cell: a surveyed position and the class that stands for it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Cell {
    /// Name of the cell, unique in the dataset: `P017`, or a reference point's id.
    pub id: String,
    /// Centre, x, in metres (frame below).
    pub x_m: f64,
    /// Centre, y, in metres.
    pub y_m: f64,
    /// Floor or area the cell belongs to, if the source says (`3` for a building's floor 3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub area: Option<String>,
}

/// The coordinate frame: a right-handed plane frame, metres, yaw counter-clockwise from +x.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Frame {
    /// Name of the frame: `scene` (a wivi scene's own), `uji-library`, `map` (a robot's map).
    pub name: String,
    /// Unit of positions: always `m`.
    pub units: String,
    /// Free text: where the origin is and where the axes point.
    #[serde(default)]
    pub description: String,
}

/// Where the data comes from.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Provenance {
    /// The producer: `wivi-sim`, `uji-longterm`, a robot's name.
    pub source: String,
    /// Scenario name (simulated data) or campaign.
    #[serde(default)]
    pub scenario: String,
    /// Day name (`day0`, `day90`) or month (`04`).
    #[serde(default)]
    pub day: String,
    /// Scenario seed, for simulated data.
    #[serde(default)]
    pub seed: Option<u64>,
    /// Version of wivi that wrote the dataset.
    pub wivi_version: String,
    /// Free text.
    #[serde(default)]
    pub notes: String,
}

impl Manifest {
    /// K, the number of logical APs.
    pub fn k(&self) -> usize {
        self.aps.len()
    }
}
