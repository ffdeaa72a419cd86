//! What records and manifest a bag's grouped messages make (`wivi import mcap`), before any
//! photo is decoded: cells, APs, times, headings and the RSSI matrices.

use super::grouping::{inside, pose_at, Stamped, Window};
use super::topics::TopicsFile;
use super::{fmt_ns, msg, s_of, Ros2Error};
use std::collections::{BTreeSet, HashMap};
use std::path::Path;
use wivi_localizer::dataset::{
    Cell, DatasetKind, Frame, Manifest, Pose, Provenance, Record, RecordEntry, RssiMatrix,
    DEFAULT_NOT_HEARD, MAX_RSSI_DBM, MIN_RSSI_DBM, SCHEMA_VERSION,
};

/// What the first pass over a bag found (`import`), for the plan.
pub(super) struct Scan1 {
    /// The robot's poses, by time.
    pub poses: Vec<Stamped>,
    /// Each scan: time and (BSSID, dBm), the BSSID an index into `bssids`.
    pub scans: Vec<(u64, Vec<(u32, i16)>)>,
    /// Every BSSID listed, lowercase, in order of first appearance.
    pub bssids: Vec<String>,
    /// The requests' times.
    pub requests: Vec<u64>,
    /// The photos' stamps, sorted.
    pub photo_times: Vec<u64>,
    /// The manifest of a wivi export's metadata for these topics.
    pub manifest: Option<Manifest>,
    /// The record entries of that metadata.
    pub entries: Vec<RecordEntry>,
    /// The exported dataset's folder name in the run.
    pub dir_name: Option<String>,
    /// The dataset folder's other files.
    pub attachments: Vec<(String, Vec<u8>)>,
}

/// Everything about the dataset but its photos' pixels.
pub struct Plan {
    /// The manifest (its image size set from the photos when they are decoded).
    pub manifest: Manifest,
    /// The records, without their photos.
    pub records: Vec<Record>,
    /// Photos of each record: indices into the sorted photo times.
    pub photo_ranges: Vec<std::ops::Range<usize>>,
    /// Whether the bag's wivi metadata gave the manifest and exact values.
    pub exact: bool,
    /// BSSIDs heard that the survey lacks (kept as extra columns).
    pub new_bssids: Vec<String>,
}

pub fn plan(
    bag: &Path,
    t: &TopicsFile,
    s: &Scan1,
    windows: &[Window],
    survey: Option<&Manifest>,
) -> Result<Plan, Ros2Error> {
    let mut records = Vec::new();
    let mut photo_ranges = Vec::new();
    let mut heard: BTreeSet<String> = BTreeSet::new();
    let wifi = &t.topics.wifi;
    for (i, w) in windows.iter().enumerate() {
        let scans = inside(|k| s.scans[k].0, s.scans.len(), w);
        if scans.is_empty() {
            return Err(Ros2Error::about(
                bag,
                format!(
                    "topic {wifi} has no scan in record {i} (from {}), and a record needs one",
                    fmt_ns(w.start)
                ),
            ));
        }
        let photos = if t.topics.image.is_some() {
            let r = inside(|k| s.photo_times[k], s.photo_times.len(), w);
            if r.is_empty() {
                return Err(Ros2Error::about(
                    bag,
                    format!(
                        "topic {} has no photo in record {i} (from {}), and a record needs one",
                        t.topics.image.as_deref().unwrap_or(""),
                        fmt_ns(w.start)
                    ),
                ));
            }
            r
        } else {
            0..0
        };
        for (ts, list) in &s.scans[scans.clone()] {
            for (id, v) in list {
                let b = &s.bssids[*id as usize];
                if *v == msg::WIFI_NOT_HEARD {
                    continue;
                }
                if !(MIN_RSSI_DBM..=MAX_RSSI_DBM).contains(v) {
                    return Err(Ros2Error::about(
                        bag,
                        format!(
                            "topic {wifi}: the scan at {} gives {b} {v} dBm, outside [{MIN_RSSI_DBM}, {MAX_RSSI_DBM}] dBm",
                            fmt_ns(*ts)
                        ),
                    ));
                }
                heard.insert(b.clone());
            }
        }
        let photo_t: Vec<u64> = s.photo_times[photos.clone()].to_vec();
        records.push(Record {
            id: i,
            cell: None,
            pose: Pose {
                x_m: w.pose.x_m,
                y_m: w.pose.y_m,
                yaw_rad: w.pose.yaw_rad,
                t_s: s_of(w.start),
            },
            rssi: RssiMatrix::not_heard(0, 0, DEFAULT_NOT_HEARD),
            scan_t_s: s.scans[scans.clone()].iter().map(|x| s_of(x.0)).collect(),
            photos: None,
            photo_yaw_rad: photo_t
                .iter()
                .map(|&pt| pose_at(&s.poses, pt).yaw_rad)
                .collect(),
            photo_t_s: photo_t.iter().map(|&pt| s_of(pt)).collect(),
        });
        photo_ranges.push(photos);
    }
    let exact = s.manifest.is_some() && matches_entries(&records, &s.entries);
    let (manifest, new_bssids) = match (&s.manifest, exact) {
        (Some(m), true) => (m.clone(), Vec::new()),
        _ => new_manifest(bag, t, &records, &heard, survey),
    };
    if exact {
        for (r, e) in records.iter_mut().zip(&s.entries) {
            r.cell = e.cell;
            r.pose = e.pose;
            r.scan_t_s = e.scan_t_s.clone();
            r.photo_yaw_rad = e.photo_yaw_rad.clone();
            r.photo_t_s = e.photo_t_s.clone();
        }
    } else {
        for r in &mut records {
            r.cell = Some(nearest(&manifest.cells, r.pose.x_m, r.pose.y_m));
        }
    }
    // Scans as matrices over the manifest's APs.
    let col: HashMap<&str, usize> = manifest
        .aps
        .iter()
        .enumerate()
        .map(|(i, a)| (a.as_str(), i))
        .collect();
    let col: Vec<Option<usize>> = s
        .bssids
        .iter()
        .map(|b| col.get(b.as_str()).copied())
        .collect();
    let k = manifest.k();
    for (r, w) in records.iter_mut().zip(windows) {
        let scans = inside(|j| s.scans[j].0, s.scans.len(), w);
        let mut m = RssiMatrix::not_heard(scans.len(), k, manifest.not_heard);
        for (row, (_, list)) in s.scans[scans].iter().enumerate() {
            for (id, v) in list {
                if *v == msg::WIFI_NOT_HEARD {
                    continue;
                }
                if let Some(c) = col[*id as usize] {
                    m.values[row * k + c] = *v;
                }
            }
        }
        r.rssi = m;
    }
    Ok(Plan {
        manifest,
        records,
        photo_ranges,
        exact,
        new_bssids,
    })
}

/// Whether records grouped from the messages are those the metadata lists, to the
/// nanosecond a ROS stamp keeps.
fn matches_entries(records: &[Record], entries: &[RecordEntry]) -> bool {
    let close = |a: &[f64], b: &[f64]| {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-6)
    };
    records.len() == entries.len()
        && records.iter().zip(entries).all(|(r, e)| {
            close(&r.scan_t_s, &e.scan_t_s)
                && close(&r.photo_t_s, &e.photo_t_s)
                && (r.pose.t_s - e.pose.t_s).abs() < 1e-6
                && (r.pose.x_m - e.pose.x_m).abs() < 1e-9
                && (r.pose.y_m - e.pose.y_m).abs() < 1e-9
        })
}

fn nearest(cells: &[Cell], x: f64, y: f64) -> usize {
    let d = |c: &Cell| (c.x_m - x).hypot(c.y_m - y);
    (0..cells.len())
        .min_by(|&a, &b| d(&cells[a]).total_cmp(&d(&cells[b])))
        .unwrap_or(0)
}

fn new_manifest(
    bag: &Path,
    t: &TopicsFile,
    records: &[Record],
    heard: &BTreeSet<String>,
    survey: Option<&Manifest>,
) -> (Manifest, Vec<String>) {
    let stem = bag
        .file_stem()
        .map_or(String::new(), |s| s.to_string_lossy().into_owned());
    let (kind, cells, aps, new) = match survey {
        None => (
            DatasetKind::Survey,
            records
                .iter()
                .enumerate()
                .map(|(i, r)| Cell {
                    id: format!("P{i:03}"),
                    x_m: r.pose.x_m,
                    y_m: r.pose.y_m,
                    area: None,
                })
                .collect(),
            heard.iter().cloned().collect(),
            Vec::new(),
        ),
        Some(s) => {
            let known: BTreeSet<&str> = s.aps.iter().map(String::as_str).collect();
            let new: Vec<String> = heard
                .iter()
                .filter(|b| !known.contains(b.as_str()))
                .cloned()
                .collect();
            let mut aps = s.aps.clone();
            aps.extend(new.iter().cloned());
            (DatasetKind::Query, s.cells.clone(), aps, new)
        }
    };
    let m = Manifest {
        schema_version: SCHEMA_VERSION,
        kind,
        aps,
        not_heard: DEFAULT_NOT_HEARD,
        image: None,
        cells,
        frame: Frame {
            name: t.frame.clone(),
            units: "m".into(),
            description: format!("the frame of the bag's poses on {}", t.topics.pose),
        },
        provenance: Provenance {
            source: "ros2-bag".into(),
            scenario: stem,
            day: String::new(),
            seed: None,
            wivi_version: env!("CARGO_PKG_VERSION").into(),
            notes: format!("wivi import mcap of {}", bag.display()),
        },
        records: records.len(),
    };
    (m, new)
}
