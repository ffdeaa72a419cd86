//! Reading and validating a dataset directory.

use super::*;
use crate::paths::NotInside;
use std::fs;
use std::io::Read;
use std::path::PathBuf;

/// Reads and validates `dir/manifest.json` alone.
pub fn read_manifest(dir: &Path) -> Result<Manifest, DatasetError> {
    let path = dir.join("manifest.json");
    if !dir.is_dir() {
        return Err(DatasetError::new(
            dir,
            "",
            "is not a dataset directory (it does not exist or is a file)",
        ));
    }
    if !path.exists() {
        return Err(DatasetError::new(
            &path,
            "",
            "missing: not a dataset, or one whose writing was interrupted (resume it to finish)",
        ));
    }
    let m: Manifest = read_json(&path)?;
    validate_manifest(&m, &path)?;
    Ok(m)
}

pub(super) fn read(dir: &Path) -> Result<Dataset, DatasetError> {
    let (manifest, entries) = read_entries(dir)?;
    let records = entries
        .iter()
        .enumerate()
        .map(|(i, e)| read_record(dir, &manifest, i, e))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Dataset { manifest, records })
}

/// Reads and validates `dir`'s manifest and its list of records, without the records' data
/// files: for reading a dataset record by record ([`read_record`]) in bounded memory.
pub fn read_entries(dir: &Path) -> Result<(Manifest, Vec<RecordEntry>), DatasetError> {
    let manifest = read_manifest(dir)?;
    let path = dir.join("records.json");
    let entries: Vec<RecordEntry> = read_json(&path)?;
    if entries.len() != manifest.records {
        return Err(DatasetError::new(
            &path,
            "",
            format!(
                "holds {} records where manifest.json says {}",
                entries.len(),
                manifest.records
            ),
        ));
    }
    Ok((manifest, entries))
}

/// Largest `manifest.json` or `records.json` read, in bytes (a million records take about
/// 400 MB).
const MAX_JSON_BYTES: u64 = 4 << 30;

fn read_json<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, DatasetError> {
    let text =
        crate::io::read_text(path, MAX_JSON_BYTES).map_err(|m| DatasetError::new(path, "", m))?;
    serde_json::from_str(&text).map_err(|e| {
        let what = if e.is_eof() {
            "truncated or incomplete JSON"
        } else {
            "malformed JSON"
        };
        DatasetError::new(path, format!("line {}", e.line()), format!("{what}: {e}")).with_source(e)
    })
}

pub(super) fn validate_manifest(m: &Manifest, path: &Path) -> Result<(), DatasetError> {
    let err = |field: &str, msg: String| Err(DatasetError::new(path, field, msg));
    if m.schema_version != SCHEMA_VERSION {
        return err(
            "schema_version",
            format!(
                "unknown schema version {} (this wivi reads version {SCHEMA_VERSION})",
                m.schema_version
            ),
        );
    }
    if m.aps.is_empty() {
        return err("aps", "lists no access points (K = 0)".into());
    }
    let mut seen = std::collections::HashSet::new();
    for (i, ap) in m.aps.iter().enumerate() {
        if !seen.insert(ap.as_str()) {
            return err(
                &format!("aps[{i}]"),
                format!("AP id \"{ap}\" is listed twice"),
            );
        }
    }
    if (MIN_RSSI_DBM..=MAX_RSSI_DBM).contains(&m.not_heard) {
        return err(
            "not_heard",
            format!(
                "{} dBm could be a real reading; use a value above 0",
                m.not_heard
            ),
        );
    }
    if let Some(s) = m.image {
        if s.width == 0 || s.height == 0 || s.channels != 3 {
            return err(
                "image",
                format!(
                    "must be RGB (3 channels) of positive size, is {}×{}×{}",
                    s.width, s.height, s.channels
                ),
            );
        }
    }
    if m.cells.is_empty() {
        return err("cells", "lists no cells (N = 0)".into());
    }
    let mut ids = std::collections::HashSet::new();
    for (i, c) in m.cells.iter().enumerate() {
        if !ids.insert(c.id.as_str()) {
            return err(
                &format!("cells[{i}].id"),
                format!("cell id \"{}\" is used twice", c.id),
            );
        }
        for (name, v) in [("x_m", c.x_m), ("y_m", c.y_m)] {
            if let Some(why) = coordinate_problem(v) {
                return err(&format!("cells[{i}].{name}"), why);
            }
        }
    }
    if m.frame.units != "m" {
        return err(
            "frame.units",
            format!("must be \"m\", is \"{}\"", m.frame.units),
        );
    }
    Ok(())
}

/// Reads and validates record `i` of the dataset in `dir` (manifest `m`, list entry `e`,
/// from [`read_entries`]): its RSSI file and photo strip.
pub fn read_record(
    dir: &Path,
    m: &Manifest,
    i: usize,
    e: &RecordEntry,
) -> Result<Record, DatasetError> {
    let list = dir.join("records.json");
    let field = |f: &str| format!("records[{i}].{f}");
    let err = |f: &str, msg: String| Err(DatasetError::new(&list, field(f), msg));
    if e.id != i {
        return err(
            "id",
            format!("is {} where the record's position is {i}", e.id),
        );
    }
    if let Some(why) = cell_problem(m.kind, e.cell, m.cells.len()) {
        return err("cell", why);
    }
    for (name, v) in [("x_m", e.pose.x_m), ("y_m", e.pose.y_m)] {
        if let Some(why) = coordinate_problem(v) {
            return err(&format!("pose.{name}"), why);
        }
    }
    for (name, v) in [("yaw_rad", e.pose.yaw_rad), ("t_s", e.pose.t_s)] {
        if !v.is_finite() {
            return err(&format!("pose.{name}"), format!("must be a number, is {v}"));
        }
    }
    if e.scans == 0 {
        return err("scans", "a record needs at least one scan".into());
    }
    if e.scan_t_s.len() != e.scans {
        return err(
            "scan_t_s",
            format!("has {} times for {} scans", e.scan_t_s.len(), e.scans),
        );
    }
    finite_times(&list, &field("scan_t_s"), &e.scan_t_s)?;

    let rssi_path = data_file(dir, &list, &field("rssi_file"), &e.rssi_file)?;
    let rssi = read_rssi(&rssi_path, e.scans, m)?;

    if e.photo_t_s.len() != e.photo_yaw_rad.len() {
        return err(
            "photo_t_s",
            format!(
                "has {} times for {} photo headings",
                e.photo_t_s.len(),
                e.photo_yaw_rad.len()
            ),
        );
    }
    finite_times(&list, &field("photo_t_s"), &e.photo_t_s)?;
    if let Some(j) = e.photo_yaw_rad.iter().position(|v| !v.is_finite()) {
        return err(&format!("photo_yaw_rad[{j}]"), "must be a number".into());
    }
    let photos = match (m.image, &e.image_file) {
        (None, None) => None,
        (None, Some(_)) => {
            return err(
                "image_file",
                "is set in a dataset without images (manifest image is null)".into(),
            )
        }
        (Some(_), None) => {
            return err(
                "image_file",
                "is missing: the manifest says records have photos".into(),
            )
        }
        (Some(spec), Some(name)) => {
            if e.photo_yaw_rad.is_empty() {
                return err(
                    "photo_yaw_rad",
                    "is empty: a record with an image needs at least one photo".into(),
                );
            }
            let path = data_file(dir, &list, &field("image_file"), name)?;
            Some(read_photos(&path, spec, e.photo_yaw_rad.len())?)
        }
    };
    Ok(Record {
        id: e.id,
        cell: e.cell,
        pose: e.pose,
        rssi,
        scan_t_s: e.scan_t_s.clone(),
        photos,
        photo_yaw_rad: e.photo_yaw_rad.clone(),
        photo_t_s: e.photo_t_s.clone(),
    })
}

/// Why `cell`, the cell of a record of a `kind` dataset of `n_cells` cells, is wrong, if it
/// is: beyond the manifest's cells, or null in a survey (a survey record is a surveyed point;
/// training and k-NN's fingerprints need its cell). The one rule for reading, training and
/// `wivi dataset check`.
pub fn cell_problem(kind: DatasetKind, cell: Option<usize>, n_cells: usize) -> Option<String> {
    match (kind, cell) {
        (_, Some(c)) if c >= n_cells => Some(format!("is {c}, but there are {n_cells} cells")),
        (DatasetKind::Survey, None) => {
            Some("is null: a survey record is a surveyed point and needs its cell".into())
        }
        _ => None,
    }
}

/// `dir/rel` when `rel`, the `field` of `list`, names a regular file inside the dataset
/// directory; a missing file passes (its reader says that it is missing).
fn data_file(dir: &Path, list: &Path, field: &str, rel: &str) -> Result<PathBuf, DatasetError> {
    match crate::paths::file_inside(dir, rel) {
        Ok(path) => Ok(path),
        Err(NotInside::Missing) if crate::paths::stays_inside(rel) => Ok(dir.join(rel)),
        Err(why) => Err(DatasetError::new(
            list,
            field,
            format!("{rel:?} is not a file inside the dataset directory ({why})"),
        )),
    }
}

fn finite_times(file: &Path, field: &str, t: &[f64]) -> Result<(), DatasetError> {
    for (j, w) in t.windows(2).enumerate() {
        if w[1] < w[0] {
            return Err(DatasetError::new(
                file,
                format!("{field}[{}]", j + 1),
                "times must not decrease",
            ));
        }
    }
    match t.iter().position(|v| !v.is_finite()) {
        Some(j) => Err(DatasetError::new(
            file,
            format!("{field}[{j}]"),
            "must be a number",
        )),
        None => Ok(()),
    }
}

fn read_rssi(path: &Path, scans: usize, m: &Manifest) -> Result<RssiMatrix, DatasetError> {
    let cannot = |e: std::io::Error| {
        DatasetError::new(path, "", format!("cannot read the RSSI file ({e})")).with_source(e)
    };
    // The size is checked before reading, so that a huge file is refused, not loaded.
    let len = fs::metadata(path).map_err(cannot)?.len();
    let k = m.k();
    let want = check_rssi_size(path, len, scans, k)?;
    let mut bytes = Vec::with_capacity(want);
    fs::File::open(path)
        .and_then(|f| f.take(want as u64).read_to_end(&mut bytes))
        .map_err(cannot)?;
    if bytes.len() != want {
        return Err(DatasetError::new(
            path,
            "",
            format!(
                "changed while read: {} bytes where {want} were there",
                bytes.len()
            ),
        ));
    }
    let values: Vec<i16> = bytes
        .chunks_exact(2)
        .map(|b| i16::from_le_bytes([b[0], b[1]]))
        .collect();
    if let Some(j) = values
        .iter()
        .position(|&v| v != m.not_heard && !(MIN_RSSI_DBM..=MAX_RSSI_DBM).contains(&v))
    {
        return Err(DatasetError::new(
            path,
            format!("scan {}, AP {}", j / k, j % k),
            format!(
                "value {} is neither a reading in [{MIN_RSSI_DBM}, {MAX_RSSI_DBM}] dBm nor the not-heard value {}",
                values[j], m.not_heard
            ),
        ));
    }
    Ok(RssiMatrix {
        rows: scans,
        k,
        values,
    })
}

/// Refuses an RSSI file of `len` bytes that does not hold `scans` × `k` int16 values; returns
/// their byte count.
fn check_rssi_size(path: &Path, len: u64, scans: usize, k: usize) -> Result<usize, DatasetError> {
    let Some(want) = scans.checked_mul(k).and_then(|n| n.checked_mul(2)) else {
        return Err(DatasetError::new(
            path,
            "",
            format!("{scans} scans × K = {k} APs is more than any file holds"),
        ));
    };
    let row = (scans * 2) as u64;
    if len != want as u64 && scans > 0 && len.is_multiple_of(row) {
        return Err(DatasetError::new(
            path,
            "",
            format!(
                "K mismatch: {len} bytes hold {scans} scans of {} APs, where the manifest lists K = {k}",
                len / row
            ),
        ));
    }
    if len != want as u64 {
        let what = if len < want as u64 {
            "truncated"
        } else {
            "too long"
        };
        return Err(DatasetError::new(
            path,
            "",
            format!("{what}: {len} bytes where {scans} scans × K = {k} APs × 2 bytes make {want}"),
        ));
    }
    Ok(want)
}

fn read_photos(path: &PathBuf, spec: ImageSpec, count: usize) -> Result<Photos, DatasetError> {
    if !path.exists() {
        return Err(DatasetError::new(path, "", "missing image file"));
    }
    check_png_header(path)?;
    let img = image::open(path)
        .map_err(|e| {
            DatasetError::new(path, "", format!("cannot decode the PNG ({e})")).with_source(e)
        })?
        .into_rgb8();
    let (w, h) = img.dimensions();
    if w != spec.width * count as u32 || h != spec.height {
        return Err(DatasetError::new(
            path,
            "",
            format!(
                "is {w}×{h} pixels where {count} photos of {}×{} side by side make {}×{}",
                spec.width,
                spec.height,
                spec.width * count as u32,
                spec.height
            ),
        ));
    }
    // The strip is row-major over its full width; regroup it photo by photo.
    let (pw, ph) = (spec.width as usize, spec.height as usize);
    let raw = img.into_raw();
    let mut pixels = Vec::with_capacity(raw.len());
    for p in 0..count {
        for y in 0..ph {
            let start = (y * pw * count + p * pw) * 3;
            pixels.extend_from_slice(&raw[start..start + pw * 3]);
        }
    }
    Ok(Photos {
        count,
        width: spec.width,
        height: spec.height,
        pixels,
    })
}

/// Refuses a photo strip that is not an 8-bit RGB PNG (the format's): a grey, RGBA,
/// palette or 16-bit one would be converted without a word, so its pixels would not be the
/// camera's. Reads only the PNG signature and the IHDR chunk that must follow it.
fn check_png_header(path: &Path) -> Result<(), DatasetError> {
    const SIGNATURE: &[u8] = b"\x89PNG\r\n\x1a\n";
    let mut head = Vec::with_capacity(26);
    fs::File::open(path)
        .and_then(|f| f.take(26).read_to_end(&mut head))
        .map_err(|e| {
            DatasetError::new(path, "", format!("cannot read the PNG ({e})")).with_source(e)
        })?;
    if head.len() < 26 || &head[..8] != SIGNATURE || &head[12..16] != b"IHDR" {
        return Err(DatasetError::new(
            path,
            "",
            "is not a PNG file (no PNG signature and header at its start)",
        ));
    }
    let (depth, colour) = (head[24], head[25]);
    if (colour, depth) == (2, 8) {
        return Ok(());
    }
    // PNG colour types (ISO/IEC 15948, 11.2.2).
    let name = match colour {
        0 => "grey",
        2 => "RGB",
        3 => "palette",
        4 => "grey with alpha",
        6 => "RGBA",
        _ => "unknown",
    };
    Err(DatasetError::new(
        path,
        "",
        format!(
            "is a PNG of colour type {colour} ({name}), {depth} bits per sample; photo \
             strips are 8-bit RGB (colour type 2)"
        ),
    ))
}
