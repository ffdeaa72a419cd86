//! One record of a dataset: a pose, an RSSI matrix and photos.

use serde::{Deserialize, Serialize};

/// Ground-truth pose of the robot.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pose {
    /// Position x, in metres.
    pub x_m: f64,
    /// Position y, in metres.
    pub y_m: f64,
    /// Heading, counter-clockwise from +x, in radians.
    pub yaw_rad: f64,
    /// Time the record began, in seconds since the scenario's epoch (day 0, 00:00).
    pub t_s: f64,
}

/// RSSI scans: `rows` samples × `k` logical APs, integer dBm; `not_heard` where absent.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RssiMatrix {
    /// Number of scans (rows).
    pub rows: usize,
    /// Number of logical APs (columns).
    pub k: usize,
    /// Row-major values, in dBm, or the dataset's not-heard value.
    pub values: Vec<i16>,
}

impl RssiMatrix {
    /// A matrix of `rows` × `k` scans in which no AP is heard.
    pub fn not_heard(rows: usize, k: usize, not_heard: i16) -> Self {
        RssiMatrix {
            rows,
            k,
            values: vec![not_heard; rows * k],
        }
    }

    /// Row `r`: one scan.
    pub fn row(&self, r: usize) -> &[i16] {
        &self.values[r * self.k..(r + 1) * self.k]
    }

    /// Rows `start..start + n` as a new matrix (a group of consecutive scans).
    pub fn rows_slice(&self, start: usize, n: usize) -> RssiMatrix {
        RssiMatrix {
            rows: n,
            k: self.k,
            values: self.values[start * self.k..(start + n) * self.k].to_vec(),
        }
    }
}

/// Photos of one record, side by side: `count` images of the manifest's size, RGB8.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Photos {
    /// Number of photos.
    pub count: usize,
    /// Width of one photo, in pixels.
    pub width: u32,
    /// Height of one photo, in pixels.
    pub height: u32,
    /// Pixels, photo after photo, each row-major RGB8 (`count × height × width × 3` bytes).
    pub pixels: Vec<u8>,
}

impl Photos {
    /// Bytes of photo `i`: `height × width × 3`, row-major RGB.
    pub fn photo(&self, i: usize) -> &[u8] {
        let n = (self.width * self.height * 3) as usize;
        &self.pixels[i * n..(i + 1) * n]
    }
}

/// One record: a surveyed point (survey) or a localization request (query).
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Index of the record, 0-based, in `records.json` order.
    pub id: usize,
    /// The record's cell (index into the manifest's cells): the surveyed cell for a survey
    /// record; for a query, the cell nearest the ground truth, when known.
    pub cell: Option<usize>,
    /// Ground-truth pose at the start of the record.
    pub pose: Pose,
    /// The scans.
    pub rssi: RssiMatrix,
    /// Time of each scan, in seconds since the epoch (one per row of `rssi`).
    pub scan_t_s: Vec<f64>,
    /// The photos; `None` in a WiFi-only dataset.
    pub photos: Option<Photos>,
    /// Camera heading of each photo, counter-clockwise from +x, in radians.
    pub photo_yaw_rad: Vec<f64>,
    /// Time of each photo, in seconds since the epoch.
    pub photo_t_s: Vec<f64>,
}

/// A record as listed in `records.json`: metadata and the names of its data files.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordEntry {
    /// Index of the record.
    pub id: usize,
    /// Cell index, see [`Record::cell`].
    pub cell: Option<usize>,
    /// Ground-truth pose.
    pub pose: Pose,
    /// RSSI file, relative to the dataset directory: `rssi/000012.i16`.
    pub rssi_file: String,
    /// Number of scans (rows) in the RSSI file.
    pub scans: usize,
    /// Time of each scan, in seconds.
    pub scan_t_s: Vec<f64>,
    /// Photo strip, relative to the dataset directory: `images/000012.png`; `None` WiFi-only.
    pub image_file: Option<String>,
    /// Camera heading of each photo, in radians.
    pub photo_yaw_rad: Vec<f64>,
    /// Time of each photo, in seconds.
    pub photo_t_s: Vec<f64>,
}
