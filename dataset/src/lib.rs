//! wivi-dataset: the dataset format, the contract between whatever records data (wivi's
//! simulator, a real robot, an importer) and the localizer; `dataset/DATASET.md` is its
//! documentation. With it come what every wivi crate needs to read and write files: one
//! error type ([`FileError`]), atomic writing ([`io`]), paths that stay inside their
//! directory ([`paths`]), the rules of where a command may write ([`out_dir`]) and the thread
//! count setting ([`threads`]). It depends on neither the simulator nor the networks.
//!
//! A dataset is a directory:
//! - `manifest.json`: [`Manifest`], written last (its presence marks the dataset complete);
//! - `records.json`: a list of [`RecordEntry`];
//! - `rssi/NNNNNN.i16`: each record's scans, little-endian int16, row-major `scans × K`;
//! - `images/NNNNNN.png`: each record's photos side by side, RGB8, `S·W × H`.

pub mod align;
mod error;
pub mod io;
mod manifest;
pub mod out_dir;
pub mod paths;
mod reader;
mod record;
pub mod threads;
mod writer;

pub use error::{DatasetError, FileError};
pub use manifest::{
    Cell, DatasetKind, Frame, ImageSpec, Manifest, Provenance, DEFAULT_NOT_HEARD, SCHEMA_VERSION,
};
pub use reader::{cell_problem, read_entries, read_manifest, read_record};
pub use record::{Photos, Pose, Record, RecordEntry, RssiMatrix};
pub use writer::DatasetWriter;

use std::path::Path;

/// Lowest RSSI value accepted as a reading, in dBm.
pub const MIN_RSSI_DBM: i16 = -150;
/// Highest RSSI value accepted as a reading, in dBm.
pub const MAX_RSSI_DBM: i16 = 0;

/// Largest |x| or |y| of a position, in metres: 10,000 km holds any local frame and the
/// projected coordinates datasets use (UTM northings reach 9,300 km; UJIIndoorLoc's
/// Web-Mercator ones are about 4,865 km), while squared errors summed over millions of
/// queries stay far from overflow and f64 keeps better than a micrometre of resolution.
/// Beyond it a number is a mistake, not a place (1e300 made the RMSE `inf`).
pub const MAX_COORDINATE_M: f64 = 1e7;

/// Why `v` is not a coordinate in metres (not a number, or beyond ±[`MAX_COORDINATE_M`]),
/// if it is not: one rule for cells and poses, in datasets and in models.
pub fn coordinate_problem(v: f64) -> Option<String> {
    if v.is_finite() && v.abs() <= MAX_COORDINATE_M {
        return None;
    }
    Some(if v.is_finite() {
        format!("must be a coordinate within ±{MAX_COORDINATE_M:e} m, is {v:e}")
    } else {
        format!("must be a number, is {v}")
    })
}

/// A dataset in memory: its manifest and all its records.
#[derive(Debug, Clone, PartialEq)]
pub struct Dataset {
    /// The manifest.
    pub manifest: Manifest,
    /// The records, in id order.
    pub records: Vec<Record>,
}

impl Dataset {
    /// Reads and validates the dataset in `dir`.
    pub fn read(dir: &Path) -> Result<Dataset, DatasetError> {
        reader::read(dir)
    }

    /// Writes the dataset into `dir` (created; must not hold a finished dataset).
    pub fn write(&self, dir: &Path) -> Result<(), DatasetError> {
        let mut w = DatasetWriter::create(dir, self.manifest.clone())?;
        for r in &self.records {
            w.write(r)?;
        }
        w.finish()
    }

    /// K, the number of logical APs.
    pub fn k(&self) -> usize {
        self.manifest.k()
    }

    /// N, the number of cells.
    pub fn n_cells(&self) -> usize {
        self.manifest.cells.len()
    }

    /// A one-paragraph summary for people: kind, records, K, cells, scans, photos, days.
    pub fn summary(&self) -> String {
        let m = &self.manifest;
        let scans: usize = self.records.iter().map(|r| r.rssi.rows).sum();
        let photos: usize = self
            .records
            .iter()
            .map(|r| r.photos.as_ref().map_or(0, |p| p.count))
            .sum();
        let heard = self
            .records
            .iter()
            .flat_map(|r| r.rssi.values.iter())
            .filter(|&&v| v != m.not_heard)
            .count();
        let per_scan = if scans > 0 {
            heard as f64 / scans as f64
        } else {
            0.0
        };
        let image = match m.image {
            Some(s) => format!("{}×{}×{}", s.width, s.height, s.channels),
            None => "none (WiFi only)".to_string(),
        };
        format!(
            "{:?} dataset: {} records, {} cells, K = {} logical APs, {} scans ({:.1} APs heard per scan), \
             {} photos of {}; source {}, scenario \"{}\", day \"{}\", seed {}",
            m.kind,
            self.records.len(),
            m.cells.len(),
            m.k(),
            scans,
            per_scan,
            photos,
            image,
            m.provenance.source,
            m.provenance.scenario,
            m.provenance.day,
            m.provenance.seed.map_or("none".to_string(), |s| s.to_string()),
        )
    }
}

/// File name of record `id`'s RSSI matrix, relative to the dataset directory.
pub fn rssi_file_name(id: usize) -> String {
    format!("rssi/{id:06}.i16")
}

/// File name of record `id`'s photo strip, relative to the dataset directory.
pub fn image_file_name(id: usize) -> String {
    format!("images/{id:06}.png")
}
