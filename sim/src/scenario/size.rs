//! How big a recording is, estimated before anything is recorded: the bytes a run (the survey,
//! or the test run of one day) writes, and the memory the recorder needs to write them. A run
//! whose estimate exceeds [`MAX_RUN_MEMORY_BYTES`] is refused up front, naming the setting,
//! rather than aborting on an allocation hours later.
//!
//! The recorder keeps the whole run's plan (every scan's and photo's instant) and its record
//! list (every scan's and photo's time, written to `records.json` at the end) in memory, and
//! holds a few records' RSSI matrices and photos in flight between its threads.

use std::fmt;

/// Most memory a run's recording may be estimated to need, in bytes (8 GiB: a quarter of a
/// small workstation, twice a CI runner's share).
pub const MAX_RUN_MEMORY_BYTES: f64 = 8.0 * GIB;

/// Bytes each scan holds for the whole run: its instant in the plan (16 B), its time in the
/// record list (8 B) and in the `records.json` text (about 24 B).
pub const SCAN_HELD_BYTES: f64 = 48.0;
/// Bytes each photo holds for the whole run: its instant in the plan (16 B), its heading and
/// time in the record list (16 B) and in the `records.json` text (about 48 B).
pub const PHOTO_HELD_BYTES: f64 = 80.0;
/// Records in flight at once between the recorder's threads (scans queued ahead, records
/// queued for writing, the one being sensed and the one being written).
pub const RECORDS_IN_FLIGHT: f64 = 8.0;
/// Copies of a photo's pixels a record in flight holds (the render, the exposed frame, the
/// record's own).
const PHOTO_COPIES: f64 = 3.0;
/// Bytes of a record's entry in `records.json` besides its times (ids, pose, file names).
const RECORD_ENTRY_BYTES: f64 = 400.0;

const GIB: f64 = 1024.0 * 1024.0 * 1024.0;

/// The size of one run, counted from its settings and its plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSize {
    /// Records (surveyed points, or localization requests).
    pub records: f64,
    /// RSSI scans per record.
    pub scans_per_record: f64,
    /// Photos per record.
    pub photos_per_record: f64,
    /// Logical APs the card can hear that day (K, the RSSI matrices' width).
    pub k: f64,
    /// Side of a photo, in pixels.
    pub image_px: f64,
}

impl RunSize {
    /// Bytes of one photo's pixels (RGB, 8 bits each).
    fn photo_bytes(&self) -> f64 {
        self.image_px * self.image_px * 3.0
    }

    /// Bytes the run writes: RSSI as 16-bit integers, photos as PNG (at most their raw size),
    /// the record list.
    pub fn disk_bytes(&self) -> f64 {
        let scans = self.records * self.scans_per_record;
        let photos = self.records * self.photos_per_record;
        scans * (self.k * 2.0 + 24.0)
            + photos * (self.photo_bytes() + 48.0)
            + self.records * RECORD_ENTRY_BYTES
    }

    /// Memory held for the whole run by its scans and photos, in bytes.
    pub fn held_bytes(&self) -> f64 {
        self.records
            * (self.scans_per_record * SCAN_HELD_BYTES + self.photos_per_record * PHOTO_HELD_BYTES)
    }

    /// Memory of the records in flight, in bytes.
    pub fn in_flight_bytes(&self) -> f64 {
        let one = self.scans_per_record * (self.k * 2.0 + 8.0)
            + self.photos_per_record * self.photo_bytes() * PHOTO_COPIES;
        RECORDS_IN_FLIGHT.min(self.records.max(1.0)) * one
    }

    /// Memory the recorder needs, in bytes.
    pub fn memory_bytes(&self) -> f64 {
        self.held_bytes() + self.in_flight_bytes()
    }

    /// Whether the scans, not the photos, make most of the memory (to name the setting).
    pub fn scans_dominate(&self) -> bool {
        let scans = self.scans_per_record * (SCAN_HELD_BYTES + self.k * 2.0);
        let photos = self.photos_per_record * (PHOTO_HELD_BYTES + self.photo_bytes());
        scans >= photos
    }

    /// `None` when the run fits the memory limit; else why not, as a phrase; `at` says where
    /// the records are taken: `each of 13 points`.
    pub fn memory_problem(&self, at: &str) -> Option<String> {
        let need = self.memory_bytes();
        (need > MAX_RUN_MEMORY_BYTES).then(|| {
            format!(
                "{} scans and {} photos at {at} would need about {} of memory to record ({} B per scan and {} B per photo for the whole run, plus {} records in flight with their RSSI and pixels), more than the limit of {}",
                self.scans_per_record,
                self.photos_per_record,
                Bytes(need),
                SCAN_HELD_BYTES,
                PHOTO_HELD_BYTES,
                RECORDS_IN_FLIGHT,
                Bytes(MAX_RUN_MEMORY_BYTES)
            )
        })
    }
}

/// A byte count for people: `812 B`, `3.4 MiB`, `1.6 TiB`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bytes(pub f64);

impl fmt::Display for Bytes {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        const UNITS: [&str; 6] = ["KiB", "MiB", "GiB", "TiB", "PiB", "EiB"];
        if self.0 < 1024.0 {
            return write!(f, "{:.0} B", self.0);
        }
        let mut v = self.0 / 1024.0;
        let mut unit = 0;
        while v >= 1024.0 && unit + 1 < UNITS.len() {
            v /= 1024.0;
            unit += 1;
        }
        write!(f, "{v:.1} {}", UNITS[unit])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_survey_fits_and_a_billion_scans_do_not() {
        let paper = RunSize {
            records: 100.0,
            scans_per_record: 1000.0,
            photos_per_record: 100.0,
            k: 58.0,
            image_px: 58.0,
        };
        // RSSI: 100 × 1000 × 58 × 2 B = 11.6 MB; photos: 10 000 × 10 092 B = 101 MB.
        assert!(
            (paper.disk_bytes() / 1e6 - 115.4).abs() < 0.5,
            "{}",
            paper.disk_bytes()
        );
        assert!(paper.memory_problem("each of 100 points").is_none());
        let huge = RunSize {
            scans_per_record: 1e9,
            ..paper
        };
        assert!(huge.scans_dominate());
        let m = huge.memory_problem("each of 100 points").unwrap();
        assert!(
            m.starts_with("1000000000 scans and 100 photos at each of 100 points would need about"),
            "{m}"
        );
        assert!(m.ends_with("more than the limit of 8.0 GiB"), "{m}");
        assert_eq!(Bytes(812.0).to_string(), "812 B");
        assert_eq!(Bytes(3.5 * 1024.0 * 1024.0).to_string(), "3.5 MiB");
    }
}
