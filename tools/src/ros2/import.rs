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

use super::grouping::group;
use super::msg;
use super::plan::{plan, Plan, Scan1};
use super::topics::{Kind, Rule, TopicsFile};
use super::{fmt_ns, Ros2Error};
use mcap::records::Record as McapRecord;
use std::collections::{BTreeMap, HashMap};
use std::fs;
use std::path::Path;
use wivi_localizer::dataset::{self, DatasetWriter, ImageSpec, Manifest, Photos, RecordEntry};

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
        return Err(Ros2Error::about(
            out,
            "already exists and is not an empty directory; choose a new one",
        ));
    }
    let survey_manifest = match (t.kind, survey) {
        (Kind::Query, None) => {
            return Err(Ros2Error::about(
                topics_path,
                "kind is \"query\": give the survey dataset its records are localized over with --survey",
            ))
        }
        (Kind::Query, Some(s)) => Some(dataset::read_manifest(s)?),
        (Kind::Survey, _) => None,
    };
    let file =
        fs::File::open(bag).map_err(|e| Ros2Error::about(bag, format!("cannot be read ({e})")))?;
    if !file.metadata().is_ok_and(|m| m.is_file()) {
        return Err(Ros2Error::about(bag, "is not a regular file"));
    }
    // SAFETY: the map is read only; a bag changed under us while importing gives wrong data
    // or a decoding error, never undefined behaviour in safe code reading bytes.
    let map = unsafe { memmap2::Mmap::map(&file) }
        .map_err(|e| Ros2Error::about(bag, format!("cannot be read ({e})")))?;
    let buf: &[u8] = &map;
    if buf.len() < 8 || &buf[..8] != MAGIC {
        return Err(Ros2Error::about(
            bag,
            "is not an MCAP file (it does not begin with MCAP's magic bytes)",
        ));
    }
    if buf.len() < 16 || &buf[buf.len() - 8..] != MAGIC {
        return Err(Ros2Error::about(
            bag,
            "is truncated: it does not end with MCAP's closing magic bytes (a recording cut \
             short; `mcap recover` can repair it)",
        ));
    }
    let channels = channels(bag, buf, &t, topics_path)?;
    let first = first_pass(bag, buf, &t, &channels)?;
    let windows = group(bag, &t, &first.poses, &first.requests)?;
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
                .map_err(|e| Ros2Error::about(&p, format!("cannot be written ({e})")))?;
        }
        if out.exists() {
            let _ = fs::remove_dir(out);
        }
        fs::rename(&tmp, out).map_err(|e| Ros2Error::about(out, format!("cannot be written ({e})")))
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
        .map_err(|e| Ros2Error::about(bag, format!("is damaged ({e})")))?
        .ok_or_else(|| {
            Ros2Error::about(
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
            return Err(Ros2Error::about(
                bag,
                format!(
                    "has no topic {topic} ({} {field}); its topics are {}",
                    topics_path.display(),
                    all.join(", ")
                ),
            ));
        };
        if !types.is_empty() && !types.contains(&schema.as_str()) {
            return Err(Ros2Error::about(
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
            return Err(Ros2Error::about(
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
            return Err(Ros2Error::about(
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
        .map_err(|e| Ros2Error::about(bag, format!("is damaged ({e})")))?;
    for r in reader {
        let r = r.map_err(|e| Ros2Error::about(bag, format!("is damaged ({e})")))?;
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
                    Ros2Error::about(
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
        return Err(Ros2Error::about(
            bag,
            format!("topic {topic} has no pose{what}"),
        ));
    }
    Ok(s)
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
                Ros2Error::about(
                    bag,
                    format!(
                        "topic {image_topic}: the photo at {} {m}",
                        fmt_ns(header.log_time)
                    ),
                )
            };
            let (stamp, w, h, rgb) =
                msg::decode_photo(&data, role == Some(Role::Raw)).map_err(bad)?;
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
        return Err(Ros2Error::about(
            bag,
            format!("topic {image_topic}: record {next}'s photos could not all be read back"),
        ));
    }
    writer
        .expect("at least one record")
        .finish()
        .map_err(ds_err)
}

/// The manifest of the dataset just written in `dir`.
fn written_manifest(dir: &Path) -> Result<Manifest, Ros2Error> {
    dataset::read_manifest(dir)
}
