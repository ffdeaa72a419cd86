//! Writing a dataset record by record, atomically, resumable after an interruption.
//!
//! While writing, `.partial/` holds the manifest being written and one entry per finished
//! record; `finish` writes `records.json` and then `manifest.json` (the completion mark) and
//! removes `.partial/`. A writer opened on a directory with a `.partial/` of the same
//! manifest continues after the last finished record whose files are all there, of the right
//! size (a record whose RSSI file or photo strip was lost is written again); any other
//! directory must be new or empty ([`crate::out_dir`]).

use super::*;
use crate::io::write_atomic;
use std::fs;
use std::path::PathBuf;

/// Writes a dataset directory record by record.
#[derive(Debug)]
pub struct DatasetWriter {
    dir: PathBuf,
    manifest: Manifest,
    entries: Vec<RecordEntry>,
}

impl DatasetWriter {
    /// Starts writing into `dir`, or resumes an interrupted write of the same `manifest`
    /// (its `records` count is filled in by `finish`). Refuses a directory that holds a
    /// finished dataset or an interrupted write of another manifest.
    pub fn create(dir: &Path, manifest: Manifest) -> Result<DatasetWriter, DatasetError> {
        let io = |p: &Path, e: std::io::Error| {
            DatasetError::new(p, "", format!("cannot write ({e})")).with_source(e)
        };
        if dir.join("manifest.json").exists() {
            return Err(DatasetError::new(
                dir,
                "",
                "already holds a finished dataset; choose another directory or remove it",
            ));
        }
        reader::validate_manifest(&manifest, &dir.join("manifest.json"))?;
        let partial = dir.join(".partial");
        crate::out_dir::check_out_dir(dir, &crate::out_dir::DATASET)
            .map_err(|m| DatasetError::new(dir, "", m))?;
        for sub in ["rssi", "images", ".partial"] {
            fs::create_dir_all(dir.join(sub)).map_err(|e| io(&dir.join(sub), e))?;
        }
        // A write killed mid-file left its temporary: gone, so that a resumed write ends with
        // the same files as one that never stopped.
        for sub in ["", "rssi", "images", ".partial"] {
            crate::io::remove_stale_temporaries(&dir.join(sub));
        }
        let template = partial.join("manifest.json");
        let mut pending = manifest.clone();
        pending.records = 0;
        let bytes = to_json(&pending);
        let mut entries = Vec::new();
        if template.exists() {
            let old = fs::read(&template).map_err(|e| io(&template, e))?;
            if old != bytes {
                return Err(DatasetError::new(
                    dir,
                    "",
                    "holds an interrupted write of a different dataset (other manifest); remove it or choose another directory",
                ));
            }
            // Resume: keep the finished records 0, 1, 2, ... up to the first gap, a record
            // whose data files are missing or cut short counting as one.
            loop {
                let p = partial.join(format!("{:06}.json", entries.len()));
                let Ok(text) = fs::read_to_string(&p) else {
                    break;
                };
                let Ok(e) = serde_json::from_str::<RecordEntry>(&text) else {
                    break;
                };
                if lost_file(dir, &manifest, &e).is_some() {
                    break;
                }
                entries.push(e);
            }
        } else {
            write_atomic(&template, &bytes).map_err(|e| io(&template, e))?;
        }
        Ok(DatasetWriter {
            dir: dir.to_path_buf(),
            manifest,
            entries,
        })
    }

    /// Number of records already written (on a resumed write, those of the earlier run).
    pub fn done(&self) -> usize {
        self.entries.len()
    }

    /// The manifest being written.
    pub fn manifest(&self) -> &Manifest {
        &self.manifest
    }

    /// Writes record `record` (its `id` must be [`DatasetWriter::done`]): data files first,
    /// then its entry, each atomically.
    pub fn write(&mut self, record: &Record) -> Result<(), DatasetError> {
        let io = |p: &Path, e: String| DatasetError::new(p, "", format!("cannot write ({e})"));
        let id = self.entries.len();
        let k = self.manifest.k();
        let here = format!("record {}", record.id);
        if record.id != id {
            return Err(DatasetError::new(
                &self.dir,
                here,
                format!("records must be written in order; expected id {id}"),
            ));
        }
        if record.rssi.k != k || record.rssi.values.len() != record.rssi.rows * k {
            return Err(DatasetError::new(
                &self.dir,
                here,
                format!(
                    "RSSI matrix is {}×{} where the manifest has K = {k}",
                    record.rssi.rows, record.rssi.k
                ),
            ));
        }
        if record.scan_t_s.len() != record.rssi.rows {
            return Err(DatasetError::new(
                &self.dir,
                here,
                "needs one scan time per RSSI row",
            ));
        }
        let rssi_file = rssi_file_name(id);
        let mut bytes = Vec::with_capacity(record.rssi.values.len() * 2);
        for v in &record.rssi.values {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
        let p = self.dir.join(&rssi_file);
        write_atomic(&p, &bytes).map_err(|e| io(&p, e.to_string()))?;

        let image_file = match (&record.photos, self.manifest.image) {
            (None, None) => None,
            (Some(ph), Some(spec)) => {
                if ph.width != spec.width
                    || ph.height != spec.height
                    || ph.count != record.photo_yaw_rad.len()
                {
                    return Err(DatasetError::new(
                        &self.dir,
                        here,
                        "photos do not match the manifest's image size or the heading list",
                    ));
                }
                let name = image_file_name(id);
                let p = self.dir.join(&name);
                write_atomic(&p, &encode_strip(ph)).map_err(|e| io(&p, e.to_string()))?;
                Some(name)
            }
            _ => {
                return Err(DatasetError::new(
                    &self.dir,
                    here,
                    "has photos where the manifest has none, or none where it has",
                ))
            }
        };
        let entry = RecordEntry {
            id,
            cell: record.cell,
            pose: record.pose,
            rssi_file,
            scans: record.rssi.rows,
            scan_t_s: record.scan_t_s.clone(),
            image_file,
            photo_yaw_rad: record.photo_yaw_rad.clone(),
            photo_t_s: record.photo_t_s.clone(),
        };
        let p = self.dir.join(".partial").join(format!("{id:06}.json"));
        write_atomic(&p, &to_json(&entry)).map_err(|e| io(&p, e.to_string()))?;
        self.entries.push(entry);
        Ok(())
    }

    /// Writes `records.json`, then `manifest.json`, and removes the write's bookkeeping.
    pub fn finish(mut self) -> Result<(), DatasetError> {
        let io = |p: &Path, e: std::io::Error| {
            DatasetError::new(p, "", format!("cannot write ({e})")).with_source(e)
        };
        self.manifest.records = self.entries.len();
        // The completion mark only over a dataset whose every record is there.
        for e in &self.entries {
            if let Some(lost) = lost_file(&self.dir, &self.manifest, e) {
                return Err(DatasetError::new(
                    &self.dir.join(lost),
                    format!("records[{}]", e.id),
                    "is missing or not of its record's size, so the dataset is left unfinished; \
                     run the same command again to write that record anew",
                ));
            }
        }
        let p = self.dir.join("records.json");
        write_atomic(&p, &to_json(&self.entries)).map_err(|e| io(&p, e))?;
        let p = self.dir.join("manifest.json");
        write_atomic(&p, &to_json(&self.manifest)).map_err(|e| io(&p, e))?;
        let partial = self.dir.join(".partial");
        fs::remove_dir_all(&partial).map_err(|e| io(&partial, e))?;
        Ok(())
    }
}

/// The data file of record `e` (in `dir`, of `manifest`) that is missing or not of the size
/// the record says: the RSSI file must be `scans · K` little-endian i16, the photo strip a
/// whole PNG of `photos · W × H`.
fn lost_file<'a>(dir: &Path, manifest: &Manifest, e: &'a RecordEntry) -> Option<&'a str> {
    let rssi_len = (e.scans * manifest.k() * 2) as u64;
    let rssi_ok = crate::paths::file_inside(dir, &e.rssi_file)
        .ok()
        .and_then(|p| fs::metadata(p).ok())
        .is_some_and(|m| m.len() == rssi_len);
    if !rssi_ok {
        return Some(&e.rssi_file);
    }
    if let (Some(name), Some(spec)) = (&e.image_file, manifest.image) {
        let want = (spec.width * e.photo_yaw_rad.len() as u32, spec.height);
        let ok = crate::paths::file_inside(dir, name)
            .ok()
            .is_some_and(|p| image::image_dimensions(&p).ok() == Some(want) && png_ends(&p));
        if !ok {
            return Some(name);
        }
    }
    None
}

/// Whether the file at `path` ends with a PNG's closing `IEND` chunk (a strip cut short does
/// not), read without decoding the image.
fn png_ends(path: &Path) -> bool {
    use std::io::{Read, Seek, SeekFrom};
    const IEND: [u8; 12] = [0, 0, 0, 0, b'I', b'E', b'N', b'D', 0xAE, 0x42, 0x60, 0x82];
    let mut tail = [0u8; 12];
    fs::File::open(path)
        .and_then(|mut f| {
            f.seek(SeekFrom::End(-12))?;
            f.read_exact(&mut tail)
        })
        .is_ok_and(|_| tail == IEND)
}

fn to_json<T: serde::Serialize>(v: &T) -> Vec<u8> {
    let mut out = serde_json::to_vec_pretty(v).expect("dataset metadata always serializes");
    out.push(b'\n');
    out
}

/// PNG of the photos side by side (`count·W × H`, RGB8).
fn encode_strip(ph: &Photos) -> Vec<u8> {
    let (pw, ph_h, n) = (ph.width as usize, ph.height as usize, ph.count);
    let mut raw = vec![0u8; pw * ph_h * n * 3];
    for p in 0..n {
        let src = ph.photo(p);
        for y in 0..ph_h {
            let dst = (y * pw * n + p * pw) * 3;
            raw[dst..dst + pw * 3].copy_from_slice(&src[y * pw * 3..(y + 1) * pw * 3]);
        }
    }
    let mut out = Vec::new();
    let enc = image::codecs::png::PngEncoder::new(&mut out);
    image::ImageEncoder::write_image(
        enc,
        &raw,
        (pw * n) as u32,
        ph_h as u32,
        image::ExtendedColorType::Rgb8,
    )
    .expect("encoding a PNG into memory cannot fail");
    out
}
