//! `wivi import mcap`: a ROS 2 recording (MCAP) as a survey or query dataset.
//!
//! Two passes over the bag, memory-mapped: the first reads poses, scans, requests and the
//! times of the photos, and groups them into records by `topics.toml`'s rule; the second
//! decodes the photos and writes each record as soon as its photos are in. The dataset is
//! written into a temporary folder beside `--out`, renamed to it at the end: a failure
//! leaves nothing behind.
//!
//! A bag that `wivi export mcap` wrote carries the exported dataset's manifest and each
//! record's exact times and headings in metadata (ROS time has nanoseconds, a dataset f64
//! seconds); when the records grouped from the messages match them, they are used, and the
//! dataset comes back byte for byte.

use super::msg;
use super::topics::{Kind, Rule, TopicsFile};
use super::{fmt_ns, s_of, Ros2Error};
use mcap::records::Record as McapRecord;
use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::fs;
use std::path::Path;
use wivi_localizer::dataset::{
    self, Cell, DatasetKind, DatasetWriter, Frame, ImageSpec, Manifest, Photos, Pose, Provenance,
    Record, RecordEntry, RssiMatrix, DEFAULT_NOT_HEARD, MAX_RSSI_DBM, MIN_RSSI_DBM, SCHEMA_VERSION,
};

/// What an import wrote.
#[derive(Debug)]
pub struct ImportSummary {
    /// Records written.
    pub records: usize,
    /// The manifest written.
    pub manifest: Manifest,
    /// Scans and photos written.
    pub scans: usize,
    /// Photos written.
    pub photos: usize,
    /// Whether the bag's wivi metadata restored the exported dataset exactly.
    pub exact: bool,
    /// BSSIDs heard that the survey does not have (query import), kept as extra columns.
    pub new_bssids: Vec<String>,
}

const MAGIC: &[u8; 8] = b"\x89MCAP0\r\n";

/// A pose message: time and planar pose.
type Stamped = (u64, msg::PlanarPose);

/// What the first pass found.
struct Scan1 {
    poses: Vec<Stamped>,
    /// Each scan: time and (BSSID, dBm), the BSSID an index into `bssids`.
    scans: Vec<(u64, Vec<(u32, i16)>)>,
    /// Every BSSID listed, lowercase, in order of first appearance.
    bssids: Vec<String>,
    requests: Vec<u64>,
    photo_times: Vec<u64>,
    manifest: Option<Manifest>,
    entries: Vec<RecordEntry>,
    dir_name: Option<String>,
    attachments: Vec<(String, Vec<u8>)>,
}

/// One record's time window `[start, end)` and its pose.
#[derive(Debug, Clone, Copy)]
struct Window {
    start: u64,
    end: u64,
    pose: msg::PlanarPose,
}

/// Imports `bag` into a new dataset at `out` by `topics` (file `topics_path`); a query
/// import takes its cells and APs from `survey`.
pub fn import(
    bag: &Path,
    topics_path: &Path,
    survey: Option<&Path>,
    out: &Path,
) -> Result<ImportSummary, Ros2Error> {
    let t = TopicsFile::read(topics_path)?;
    if out.exists() && fs::read_dir(out).map_or(true, |mut d| d.next().is_some()) {
        return Err(Ros2Error::new(
            out,
            "already exists and is not an empty directory; choose a new one",
        ));
    }
    let survey_manifest = match (t.kind, survey) {
        (Kind::Query, None) => {
            return Err(Ros2Error::new(
                topics_path,
                "kind is \"query\": give the survey dataset its records are localized over with --survey",
            ))
        }
        (Kind::Query, Some(s)) => Some(dataset::read_manifest(s)?),
        (Kind::Survey, _) => None,
    };
    let file =
        fs::File::open(bag).map_err(|e| Ros2Error::new(bag, format!("cannot be read ({e})")))?;
    if !file.metadata().is_ok_and(|m| m.is_file()) {
        return Err(Ros2Error::new(bag, "is not a regular file"));
    }
    // SAFETY: the map is read only; a bag changed under us while importing gives wrong data
    // or a decoding error, never undefined behaviour in safe code reading bytes.
    let map = unsafe { memmap2::Mmap::map(&file) }
        .map_err(|e| Ros2Error::new(bag, format!("cannot be read ({e})")))?;
    let buf: &[u8] = &map;
    if buf.len() < 8 || &buf[..8] != MAGIC {
        return Err(Ros2Error::new(
            bag,
            "is not an MCAP file (it does not begin with MCAP's magic bytes)",
        ));
    }
    if buf.len() < 16 || &buf[buf.len() - 8..] != MAGIC {
        return Err(Ros2Error::new(
            bag,
            "is truncated: it does not end with MCAP's closing magic bytes (a recording cut \
             short; `mcap recover` can repair it)",
        ));
    }
    let channels = channels(bag, buf, &t, topics_path)?;
    let first = first_pass(bag, buf, &t, &channels)?;
    let windows = group(bag, &t, &first)?;
    let plan = plan(bag, &t, &first, &windows, survey_manifest.as_ref())?;
    let tmp = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
        .join(format!(
            ".{}.tmp-{}",
            out.file_name()
                .map_or("dataset".into(), |n| n.to_string_lossy()),
            std::process::id()
        ));
    let _ = fs::remove_dir_all(&tmp);
    let result = write(bag, buf, &t, &channels, &first, &plan, &tmp).and_then(|()| {
        for (name, data) in &first.attachments {
            let p = tmp.join(name);
            wivi_localizer::io::write_atomic(&p, data)
                .map_err(|e| Ros2Error::new(&p, format!("cannot be written ({e})")))?;
        }
        if out.exists() {
            let _ = fs::remove_dir(out);
        }
        fs::rename(&tmp, out).map_err(|e| Ros2Error::new(out, format!("cannot be written ({e})")))
    });
    if result.is_err() {
        let _ = fs::remove_dir_all(&tmp);
    }
    result?;
    Ok(ImportSummary {
        records: plan.records.len(),
        manifest: written_manifest(out)?,
        scans: plan.records.iter().map(|r| r.rssi.rows).sum(),
        photos: plan.photo_ranges.iter().map(|r| r.len()).sum(),
        exact: plan.exact,
        new_bssids: plan.new_bssids.clone(),
    })
}

/// What a topic's channel is: its role.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Role {
    Pose,
    Tf,
    Wifi,
    Request,
    Compressed,
    Raw,
}

/// The channels the import reads, by channel id, checked against `topics.toml`.
fn channels(
    bag: &Path,
    buf: &[u8],
    t: &TopicsFile,
    topics_path: &Path,
) -> Result<HashMap<u16, Role>, Ros2Error> {
    let summary = mcap::Summary::read(buf)
        .map_err(|e| Ros2Error::new(bag, format!("is damaged ({e})")))?
        .ok_or_else(|| {
            Ros2Error::new(
                bag,
                "has no summary section (a recording cut short; `mcap recover` can repair it)",
            )
        })?;
    let mut by_topic: BTreeMap<&str, (u16, String, String)> = BTreeMap::new();
    for (id, c) in &summary.channels {
        let schema = c.schema.as_ref().map_or(String::new(), |s| s.name.clone());
        by_topic.insert(c.topic.as_str(), (*id, schema, c.message_encoding.clone()));
    }
    let mut wanted: Vec<(&str, &str, &[&str])> = vec![
        (
            "topics.pose",
            &t.topics.pose,
            &["geometry_msgs/msg/PoseStamped", "tf2_msgs/msg/TFMessage"],
        ),
        ("topics.wifi", &t.topics.wifi, &["wivi_msgs/msg/WifiScan"]),
    ];
    if let Some(i) = &t.topics.image {
        wanted.push((
            "topics.image",
            i,
            &["sensor_msgs/msg/CompressedImage", "sensor_msgs/msg/Image"],
        ));
    }
    if t.group.rule == Rule::Request {
        if let Some(r) = &t.topics.request {
            wanted.push(("topics.request", r, &[]));
        }
    }
    let mut out = HashMap::new();
    for (field, topic, types) in wanted {
        let Some((id, schema, enc)) = by_topic.get(topic) else {
            let all: Vec<&str> = by_topic.keys().copied().collect();
            return Err(Ros2Error::new(
                bag,
                format!(
                    "has no topic {topic} ({} {field}); its topics are {}",
                    topics_path.display(),
                    all.join(", ")
                ),
            ));
        };
        if !types.is_empty() && !types.contains(&schema.as_str()) {
            return Err(Ros2Error::new(
                bag,
                format!(
                    "topic {topic} carries {} where {field} must be {}",
                    if schema.is_empty() {
                        "messages without a schema"
                    } else {
                        schema
                    },
                    types.join(" or ")
                ),
            ));
        }
        if !types.is_empty() && enc != "cdr" {
            return Err(Ros2Error::new(
                bag,
                format!("topic {topic} is encoded as \"{enc}\"; wivi reads ROS 2's \"cdr\""),
            ));
        }
        let role = match (field, schema.as_str()) {
            ("topics.pose", "tf2_msgs/msg/TFMessage") => Role::Tf,
            ("topics.pose", _) => Role::Pose,
            ("topics.wifi", _) => Role::Wifi,
            ("topics.image", "sensor_msgs/msg/Image") => Role::Raw,
            ("topics.image", _) => Role::Compressed,
            _ => Role::Request,
        };
        if role == Role::Tf && t.tf.is_none() {
            return Err(Ros2Error::new(
                topics_path,
                format!("topics.pose {topic} is TF: say which transform is the robot's pose in [tf] parent and child"),
            ));
        }
        out.insert(*id, role);
    }
    Ok(out)
}

/// Every record of the bag, chunks opened, each as `f(record)`; a damaged bag's error.
fn each_record<'a>(
    bag: &Path,
    buf: &'a [u8],
    mut f: impl FnMut(McapRecord<'a>) -> Result<(), Ros2Error>,
) -> Result<(), Ros2Error> {
    let reader = mcap::read::ChunkFlattener::new(buf)
        .map_err(|e| Ros2Error::new(bag, format!("is damaged ({e})")))?;
    for r in reader {
        let r = r.map_err(|e| Ros2Error::new(bag, format!("is damaged ({e})")))?;
        f(r)?;
    }
    Ok(())
}

fn first_pass(
    bag: &Path,
    buf: &[u8],
    t: &TopicsFile,
    channels: &HashMap<u16, Role>,
) -> Result<Scan1, Ros2Error> {
    let mut s = Scan1 {
        poses: Vec::new(),
        scans: Vec::new(),
        bssids: Vec::new(),
        requests: Vec::new(),
        photo_times: Vec::new(),
        manifest: None,
        entries: Vec::new(),
        dir_name: None,
        attachments: Vec::new(),
    };
    let mut topic_of: HashMap<u16, String> = HashMap::new();
    let mut bssid_index: HashMap<String, u32> = HashMap::new();
    let wivi_prefix = t.topics.wifi.strip_suffix("/wifi/scan").map(String::from);
    each_record(bag, buf, |r| {
        match r {
            McapRecord::Channel(c) => {
                topic_of.insert(c.id, c.topic);
            }
            McapRecord::Message { header, data } => {
                let Some(role) = channels.get(&header.channel_id) else {
                    return Ok(());
                };
                let topic = topic_of.get(&header.channel_id).map_or("", String::as_str);
                let bad = |m: String| {
                    Ros2Error::new(
                        bag,
                        format!(
                            "topic {topic}: the message at {} {m}",
                            fmt_ns(header.log_time)
                        ),
                    )
                };
                match role {
                    Role::Pose => {
                        let (h, p) = msg::decode_pose_stamped(&data).map_err(bad)?;
                        s.poses.push((h.stamp_ns, p));
                    }
                    Role::Tf => {
                        let pair = t.tf.as_ref().expect("checked with the channels");
                        for tr in msg::decode_tf(&data).map_err(bad)? {
                            if tr.header.frame_id.trim_start_matches('/') == pair.parent
                                && tr.child_frame_id.trim_start_matches('/') == pair.child
                            {
                                s.poses.push((tr.header.stamp_ns, tr.pose));
                            }
                        }
                    }
                    Role::Wifi => {
                        let (h, heard) = msg::decode_wifi_scan(&data).map_err(bad)?;
                        let list = heard
                            .into_iter()
                            .map(|(b, v)| {
                                let b = b.to_ascii_lowercase();
                                let n = bssid_index.len() as u32;
                                let id = *bssid_index.entry(b.clone()).or_insert(n);
                                if id == n {
                                    s.bssids.push(b);
                                }
                                (id, v)
                            })
                            .collect();
                        s.scans.push((h.stamp_ns, list));
                    }
                    Role::Request => s.requests.push(header.log_time),
                    Role::Compressed | Role::Raw => {
                        let stamp = if *role == Role::Raw {
                            msg::decode_image(&data).map(|i| i.header.stamp_ns)
                        } else {
                            msg::decode_compressed_image(&data).map(|i| i.0.stamp_ns)
                        };
                        s.photo_times.push(stamp.map_err(bad)?);
                    }
                }
            }
            McapRecord::Metadata(m) => {
                let ours = m.metadata.get("prefix").map(String::as_str) == wivi_prefix.as_deref();
                if !ours {
                    return Ok(());
                }
                if m.name == "wivi.dataset" {
                    s.manifest = m
                        .metadata
                        .get("manifest")
                        .and_then(|j| serde_json::from_str(j).ok());
                    s.dir_name = m.metadata.get("dir").cloned();
                } else if m.name == "wivi.record" {
                    if let Some(e) = m
                        .metadata
                        .get("entry")
                        .and_then(|j| serde_json::from_str::<RecordEntry>(j).ok())
                    {
                        s.entries.push(e);
                    }
                }
            }
            McapRecord::Attachment { header, data, .. } => {
                if let Some(dir) = &s.dir_name {
                    if let Some(n) = header.name.strip_prefix(&format!("{dir}/")) {
                        // Only a plain file name: an attachment never writes outside the dataset.
                        if !n.is_empty() && !n.contains(['/', '\\']) && n != ".." && n != "." {
                            s.attachments.push((n.to_string(), data.into_owned()));
                        }
                    }
                }
            }
            _ => {}
        }
        Ok(())
    })?;
    s.poses.sort_by_key(|p| p.0);
    s.scans.sort_by_key(|p| p.0);
    s.requests.sort();
    s.photo_times.sort();
    let topic = &t.topics.pose;
    if s.poses.is_empty() {
        let what = match &t.tf {
            Some(p) if channels.values().any(|r| *r == Role::Tf) => {
                format!(" with the transform {} → {}", p.parent, p.child)
            }
            _ => String::new(),
        };
        return Err(Ros2Error::new(
            bag,
            format!("topic {topic} has no pose{what}"),
        ));
    }
    Ok(s)
}

/// The records' windows by the file's rule.
fn group(bag: &Path, t: &TopicsFile, s: &Scan1) -> Result<Vec<Window>, Ros2Error> {
    let mut out = Vec::new();
    match t.group.rule {
        Rule::Stop => {
            let min_ns = (t.group.min_duration_s * 1e9) as u64;
            let mut i = 0;
            while i < s.poses.len() {
                let (t0, p0) = s.poses[i];
                let mut j = i + 1;
                while j < s.poses.len()
                    && (s.poses[j].1.x_m - p0.x_m).hypot(s.poses[j].1.y_m - p0.y_m)
                        <= t.group.radius_m
                {
                    j += 1;
                }
                let last = s.poses[j - 1].0;
                if last - t0 >= min_ns && (j > i + 1 || min_ns == 0) {
                    out.push(Window {
                        start: t0,
                        end: s.poses.get(j).map_or(u64::MAX, |p| p.0),
                        pose: p0,
                    });
                }
                i = j;
            }
        }
        Rule::Request => {
            let topic = t.topics.request.as_deref().unwrap_or("");
            if s.requests.is_empty() {
                return Err(Ros2Error::new(bag, format!("topic {topic} has no request")));
            }
            let max_ns = t.group.max_duration_s.map(|d| (d * 1e9) as u64);
            for (k, &r) in s.requests.iter().enumerate() {
                let mut end = s.requests.get(k + 1).copied().unwrap_or(u64::MAX);
                if let Some(m) = max_ns {
                    end = end.min(r.saturating_add(m));
                }
                out.push(Window {
                    start: r,
                    end,
                    pose: pose_at(&s.poses, r),
                });
            }
        }
    }
    if out.is_empty() {
        return Err(Ros2Error::new(
            bag,
            format!(
                "topic {}: the robot never stops within {} m for {} s (topics.toml group.radius_m, group.min_duration_s), so there is no record",
                t.topics.pose, t.group.radius_m, t.group.min_duration_s
            ),
        ));
    }
    Ok(out)
}

/// The pose at time `t`: the latest one not after it, else the first.
fn pose_at(poses: &[Stamped], t: u64) -> msg::PlanarPose {
    let k = poses.partition_point(|p| p.0 <= t);
    poses[k.saturating_sub(1)].1
}

/// Indices `a..b` of the sorted times `ts` inside window `w`.
fn inside(ts: impl Fn(usize) -> u64, n: usize, w: &Window) -> std::ops::Range<usize> {
    let lo = partition(&ts, n, w.start);
    let hi = partition(&ts, n, w.end);
    lo..hi
}

fn partition(ts: &impl Fn(usize) -> u64, n: usize, t: u64) -> usize {
    let (mut lo, mut hi) = (0, n);
    while lo < hi {
        let mid = (lo + hi) / 2;
        if ts(mid) < t {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    lo
}

/// Everything about the dataset but its photos' pixels.
struct Plan {
    manifest: Manifest,
    records: Vec<Record>,
    /// Photos of each record: indices into the sorted photo times.
    photo_ranges: Vec<std::ops::Range<usize>>,
    exact: bool,
    new_bssids: Vec<String>,
}

fn plan(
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
            return Err(Ros2Error::new(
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
                return Err(Ros2Error::new(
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
                    return Err(Ros2Error::new(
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

/// The second pass: photos decoded, records written in order as their photos come in.
fn write(
    bag: &Path,
    buf: &[u8],
    t: &TopicsFile,
    channels: &HashMap<u16, Role>,
    s: &Scan1,
    plan: &Plan,
    tmp: &Path,
) -> Result<(), Ros2Error> {
    let image_topic = t.topics.image.as_deref().unwrap_or("");
    let mut manifest = plan.manifest.clone();
    // The photo size: the bag's first photo's (checked against every other one).
    let mut spec: Option<ImageSpec> = None;
    // Pixels of the records not yet written.
    let mut pending: BTreeMap<usize, Vec<Option<Vec<u8>>>> = BTreeMap::new();
    let mut writer: Option<DatasetWriter> = None;
    let mut next = 0usize;
    let ds_err = Ros2Error::from;
    let flush = |pending: &mut BTreeMap<usize, Vec<Option<Vec<u8>>>>,
                 writer: &mut Option<DatasetWriter>,
                 spec: Option<ImageSpec>,
                 manifest: &mut Manifest,
                 next: &mut usize|
     -> Result<(), Ros2Error> {
        while *next < plan.records.len() {
            let want = plan.photo_ranges[*next].len();
            let ready = want == 0
                || pending
                    .get(next)
                    .is_some_and(|v| v.iter().all(Option::is_some));
            if !ready {
                break;
            }
            if writer.is_none() {
                manifest.image = spec;
                *writer = Some(DatasetWriter::create(tmp, manifest.clone()).map_err(ds_err)?);
            }
            let mut r = plan.records[*next].clone();
            if let (Some(sp), Some(px)) = (spec, pending.remove(next)) {
                let pixels: Vec<u8> = px.into_iter().flatten().flatten().collect();
                r.photos = Some(Photos {
                    count: want,
                    width: sp.width,
                    height: sp.height,
                    pixels,
                });
            }
            writer
                .as_mut()
                .expect("made above")
                .write(&r)
                .map_err(ds_err)?;
            *next += 1;
        }
        Ok(())
    };
    if t.topics.image.is_some() {
        // Which record each photo time belongs to.
        let mut by_time: HashMap<u64, Vec<(usize, usize)>> = HashMap::new();
        for (ri, range) in plan.photo_ranges.iter().enumerate() {
            for (k, pi) in range.clone().enumerate() {
                by_time.entry(s.photo_times[pi]).or_default().push((ri, k));
            }
        }
        // Photos of one stamp are taken in order: the first is popped first.
        for v in by_time.values_mut() {
            v.reverse();
        }
        each_record(bag, buf, |rec| {
            let McapRecord::Message { header, data } = rec else {
                return Ok(());
            };
            let role = channels.get(&header.channel_id).copied();
            if !matches!(role, Some(Role::Compressed | Role::Raw)) {
                return Ok(());
            }
            let bad = |m: String| {
                Ros2Error::new(
                    bag,
                    format!(
                        "topic {image_topic}: the photo at {} {m}",
                        fmt_ns(header.log_time)
                    ),
                )
            };
            let (stamp, w, h, rgb) = decode_photo(&data, role == Some(Role::Raw)).map_err(bad)?;
            match spec {
                None => {
                    spec = Some(ImageSpec {
                        width: w,
                        height: h,
                        channels: 3,
                    })
                }
                Some(sp) if (sp.width, sp.height) != (w, h) => {
                    return Err(bad(format!(
                        "is {w}×{h} pixels where the first photo is {}×{}; every photo of a dataset must be of one size",
                        sp.width, sp.height
                    )))
                }
                _ => {}
            }
            let Some(slots) = by_time.get_mut(&stamp) else {
                return Ok(()); // a photo outside every record (travel)
            };
            let Some((ri, k)) = slots.pop() else {
                return Ok(());
            };
            let n = plan.photo_ranges[ri].len();
            let v = pending.entry(ri).or_insert_with(|| vec![None; n]);
            v[k] = Some(rgb);
            flush(&mut pending, &mut writer, spec, &mut manifest, &mut next)
        })?;
    }
    flush(&mut pending, &mut writer, spec, &mut manifest, &mut next)?;
    if next < plan.records.len() {
        return Err(Ros2Error::new(
            bag,
            format!("topic {image_topic}: record {next}'s photos could not all be read back"),
        ));
    }
    writer
        .expect("at least one record")
        .finish()
        .map_err(ds_err)
}

/// A photo message as (stamp, width, height, RGB8 pixels).
fn decode_photo(data: &[u8], raw: bool) -> Result<(u64, u32, u32, Vec<u8>), String> {
    if raw {
        let im = msg::decode_image(data)?;
        let (w, h) = (im.width as usize, im.height as usize);
        let bpp = match im.encoding.as_str() {
            "rgb8" | "bgr8" => 3,
            "rgba8" | "bgra8" => 4,
            "mono8" => 1,
            e => {
                return Err(format!(
                    "has encoding \"{e}\"; wivi reads rgb8, bgr8, rgba8, bgra8 and mono8"
                ))
            }
        };
        let step = im.step as usize;
        if step < w * bpp || im.data.len() < step * h {
            return Err(format!(
                "holds {} bytes, too few for {w}×{h} {} (step {step})",
                im.data.len(),
                im.encoding
            ));
        }
        let mut rgb = Vec::with_capacity(w * h * 3);
        for y in 0..h {
            let row = &im.data[y * step..y * step + w * bpp];
            for px in row.chunks_exact(bpp) {
                match im.encoding.as_str() {
                    "rgb8" | "rgba8" => rgb.extend_from_slice(&px[..3]),
                    "bgr8" | "bgra8" => rgb.extend_from_slice(&[px[2], px[1], px[0]]),
                    _ => rgb.extend_from_slice(&[px[0], px[0], px[0]]),
                }
            }
        }
        return Ok((im.header.stamp_ns, im.width, im.height, rgb));
    }
    let (h, format, bytes) = msg::decode_compressed_image(data)?;
    let img = image::load_from_memory(bytes)
        .map_err(|e| format!("cannot be decoded as \"{format}\" ({e})"))?
        .to_rgb8();
    Ok((h.stamp_ns, img.width(), img.height(), img.into_raw()))
}

/// The manifest of the dataset just written in `dir`.
fn written_manifest(dir: &Path) -> Result<Manifest, Ros2Error> {
    Ok(dataset::read_manifest(dir)?)
}
