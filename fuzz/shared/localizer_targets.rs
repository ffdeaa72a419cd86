//! The dataset and `model.json` fuzz targets' bodies, shared by `fuzz/fuzz_targets/` and
//! `localizer/tests/fuzz_readers.rs` (included with `#[path]`): each writes the fuzzed bytes
//! into a copy of a seed directory (`fuzz/seeds/`) and reads it with the reader the CLI uses
//! (`wivi dataset check`, `train`, `test` → [`Dataset::read`]; `wivi test` → [`Model::load`]),
//! returning the error's sentence; a panic is the finding.
#![allow(dead_code)]

use std::fs;
use std::path::Path;
use wivi_localizer::model::Model;
use wivi_localizer::Dataset;

/// The dataset files a fuzzed input may replace, by its first byte (modulo their number).
pub const DATASET_FILES: &[&str] = &[
    "manifest.json",
    "records.json",
    "rssi/000000.i16",
    "images/000000.png",
];

/// Copies the directory tree `from` into `to` (emptied first).
pub fn copy_dir(from: &Path, to: &Path) {
    let _ = fs::remove_dir_all(to);
    fs::create_dir_all(to).unwrap();
    for entry in fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            fs::copy(entry.path(), target).unwrap();
        }
    }
}

/// Copies the seed dataset `base` to `work` (once; later calls restore its files), replaces the file `data[0]` picks from
/// [`DATASET_FILES`] with `data[1..]`, and reads the dataset.
pub fn dataset(base: &Path, work: &Path, data: &[u8]) -> Result<(), String> {
    let Some((&pick, content)) = data.split_first() else {
        return Ok(());
    };
    if !work.exists() {
        copy_dir(base, work);
    }
    // Restore what the last input replaced; the readers write nothing.
    for f in DATASET_FILES {
        // libFuzzer's timer signal may interrupt a copy: try again.
        while let Err(e) = fs::copy(base.join(f), work.join(f)) {
            assert_eq!(e.kind(), std::io::ErrorKind::Interrupted, "{e}");
        }
    }
    let file = DATASET_FILES[pick as usize % DATASET_FILES.len()];
    fs::write(work.join(file), content).unwrap();
    Dataset::read(work).map(|_| ()).map_err(|e| e.to_string())
}

/// The input that [`dataset`] reads as the seed dataset `base` itself, with `file` chosen.
pub fn dataset_seed(base: &Path, pick: usize) -> Vec<u8> {
    let mut out = vec![pick as u8];
    out.extend(fs::read(base.join(DATASET_FILES[pick])).unwrap());
    out
}

/// Copies the seed model `base` to `work` (once), replaces its `model.json` with `data`, and loads
/// the model.
pub fn model(base: &Path, work: &Path, data: &[u8]) -> Result<(), String> {
    if !work.exists() {
        copy_dir(base, work);
    }
    fs::write(work.join("model.json"), data).unwrap();
    Model::load(work).map(|_| ()).map_err(|e| e.to_string())
}
