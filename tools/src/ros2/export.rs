//! `wivi export mcap`: a run or one dataset as an MCAP file of ROS 2 messages, written record
//! by record (memory does not grow with the number of records) into a temporary file beside
//! the output, renamed over it at the end.
//!
//! Each dataset gets a topic prefix (`/survey`, `/day90`; a test day's name made a ROS name)
//! and these topics, stamped with the scenario's clock:
//! - `P/camera/image/compressed`, `sensor_msgs/msg/CompressedImage`, one PNG per photo;
//! - `P/truth/pose`, `geometry_msgs/msg/PoseStamped`: the record's pose at its start and the
//!   camera's heading at each photo;
//! - `P/wifi/scan`, `wivi_msgs/msg/WifiScan`: the APs each scan heard;
//! - `P/request`, `std_msgs/msg/Header` (query datasets): one per localization request;
//! - `P/estimate/METHOD`, `geometry_msgs/msg/PoseStamped` (a run's test days): each method's
//!   estimate, at the request's last scan or photo, orientation the identity;
//! - `/map/floor_plan`, `visualization_msgs/msg/MarkerArray`: walls, cells and their names,
//!   at the start of each dataset.
//!
//! What has no ROS message is in MCAP Metadata records: `wivi.dataset` (the manifest, the
//! dataset's folder, its topics file for `wivi import mcap`) before each dataset's messages
//! and `wivi.record` (the record's entry, with its exact times and headings) after each
//! record's; a dataset folder's other files (`scene.toml`, `scenario.toml`) are attachments.

use super::msg::{self, Header, Marker, PlanarPose};
use super::{ns_of, ros_name, Ros2Error};
use mcap::records::MessageHeader;
use std::collections::{BTreeMap, HashMap};
use std::fs;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use wivi_localizer::dataset::{self, DatasetKind, Manifest, Record, RecordEntry};

/// What an export wrote: messages per topic and the file's size.
#[derive(Debug, Default)]
pub struct ExportSummary {
    /// Messages written, by topic.
    pub messages: BTreeMap<String, u64>,
    /// Size of the MCAP file, in bytes.
    pub bytes: u64,
}

impl ExportSummary {
    /// Total number of messages.
    pub fn total(&self) -> u64 {
        self.messages.values().sum()
    }
}

/// One dataset to export: its folder, its topic prefix, and the estimates of a run's methods.
struct Source {
    dir: PathBuf,
    /// The folder's name in a run (`survey`, `test/day90`), or its own name.
    name: String,
    prefix: String,
    estimates: Option<PathBuf>,
}

/// Exports the run in `run` (its `survey/`, every `test/DAY/` and `results/DAY/estimates.json`).
pub fn export_run(run: &Path, out: &Path) -> Result<ExportSummary, Ros2Error> {
    let survey = run.join("survey");
    if !survey.join("manifest.json").exists() {
        return Err(Ros2Error::about(
            run,
            "is not a finished run (survey/manifest.json is missing)",
        ));
    }
    let mut sources = vec![Source {
        dir: survey.clone(),
        name: "survey".into(),
        prefix: "/survey".into(),
        estimates: None,
    }];
    let mut days: Vec<String> = fs::read_dir(run.join("test"))
        .map_err(|e| Ros2Error::about(&run.join("test"), format!("cannot be read ({e})")))?
        .flatten()
        .filter(|e| e.path().join("manifest.json").exists())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    days.sort();
    for day in days {
        let est = run.join("results").join(&day).join("estimates.json");
        sources.push(Source {
            dir: run.join("test").join(&day),
            name: format!("test/{day}"),
            prefix: format!("/{}", ros_name(&day)),
            estimates: est.exists().then_some(est),
        });
    }
    export(&sources, &survey.join("scene.toml"), out)
}

/// Exports the one dataset in `data`, with topic prefix `/NAME` (its folder's name), and the
/// estimates of `wivi test` on it (its `estimates.json`) when given.
pub fn export_dataset(
    data: &Path,
    estimates: Option<&Path>,
    out: &Path,
) -> Result<ExportSummary, Ros2Error> {
    let name = data
        .canonicalize()
        .ok()
        .and_then(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
        .unwrap_or_else(|| "dataset".into());
    let sources = [Source {
        dir: data.to_path_buf(),
        prefix: format!("/{}", ros_name(&name)),
        name,
        estimates: estimates.map(Path::to_path_buf),
    }];
    export(&sources, &data.join("scene.toml"), out)
}

/// The `topics.toml` that imports what the export wrote under `prefix` back into the same
/// dataset (`wivi import mcap --topics`).
pub fn topics_toml(prefix: &str, kind: DatasetKind, images: bool) -> String {
    let mut t = format!(
        "# Imports {prefix} of a bag written by `wivi export mcap` (docs/ros2.md).\n\
         kind = \"{}\"\n\n[topics]\npose = \"{prefix}/truth/pose\"\nwifi = \"{prefix}/wifi/scan\"\n",
        match kind {
            DatasetKind::Survey => "survey",
            DatasetKind::Query => "query",
        }
    );
    if images {
        t += &format!("image = \"{prefix}/camera/image/compressed\"\n");
    }
    match kind {
        DatasetKind::Survey => {
            t += "\n[group]\nrule = \"stop\"\nradius_m = 0.05\nmin_duration_s = 0.0\n"
        }
        DatasetKind::Query => {
            t += &format!("request = \"{prefix}/request\"\n\n[group]\nrule = \"request\"\n")
        }
    }
    t
}

/// The MCAP being written: channels by topic, each with its message count.
struct Bag<W: std::io::Write + std::io::Seek> {
    w: mcap::Writer<W>,
    schemas: HashMap<&'static str, u16>,
    channels: HashMap<String, (u16, u32)>,
    summary: ExportSummary,
}

impl<W: std::io::Write + std::io::Seek> Bag<W> {
    fn put(
        &mut self,
        topic: &str,
        ty: &'static str,
        t_ns: u64,
        data: &[u8],
    ) -> mcap::McapResult<()> {
        if !self.channels.contains_key(topic) {
            let schema = match self.schemas.get(ty) {
                Some(&id) => id,
                None => {
                    let id = self
                        .w
                        .add_schema(ty, "ros2msg", msg::schema(ty).as_bytes())?;
                    self.schemas.insert(ty, id);
                    id
                }
            };
            let id = self.w.add_channel(schema, topic, "cdr", &BTreeMap::new())?;
            self.channels.insert(topic.to_string(), (id, 0));
        }
        let (id, seq) = self.channels.get_mut(topic).expect("added above");
        *seq += 1;
        self.w.write_to_known_channel(
            &MessageHeader {
                channel_id: *id,
                sequence: *seq,
                log_time: t_ns,
                publish_time: t_ns,
            },
            data,
        )?;
        *self.summary.messages.entry(topic.to_string()).or_default() += 1;
        Ok(())
    }
}

fn export(sources: &[Source], scene: &Path, out: &Path) -> Result<ExportSummary, Ros2Error> {
    let dir = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = out
        .file_name()
        .ok_or_else(|| Ros2Error::about(out, "names no file"))?
        .to_string_lossy();
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let result = write_bag(sources, scene, &tmp).map_err(|e| match e {
        Failure::Mcap(e) => Ros2Error::about(out, format!("cannot be written ({e})")),
        Failure::Input(e) => e,
    });
    let result = result.and_then(|mut s| {
        fs::rename(&tmp, out)
            .map_err(|e| Ros2Error::about(out, format!("cannot be written ({e})")))?;
        s.bytes = fs::metadata(out).map(|m| m.len()).unwrap_or(0);
        Ok(s)
    });
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

enum Failure {
    Mcap(String),
    Input(Ros2Error),
}

impl From<mcap::McapError> for Failure {
    fn from(e: mcap::McapError) -> Self {
        Failure::Mcap(e.to_string())
    }
}

impl From<std::io::Error> for Failure {
    fn from(e: std::io::Error) -> Self {
        Failure::Mcap(e.to_string())
    }
}

impl From<dataset::DatasetError> for Failure {
    fn from(e: dataset::DatasetError) -> Self {
        Failure::Input(e)
    }
}

fn write_bag(sources: &[Source], scene: &Path, tmp: &Path) -> Result<ExportSummary, Failure> {
    let file = fs::File::create(tmp)?;
    let w = mcap::WriteOptions::new()
        .profile("ros2")
        .library(format!("wivi {}", env!("CARGO_PKG_VERSION")))
        .compression(Some(mcap::Compression::Zstd))
        .create(BufWriter::new(file))?;
    let mut bag = Bag {
        w,
        schemas: HashMap::new(),
        channels: HashMap::new(),
        summary: ExportSummary::default(),
    };
    let walls = floor_plan_walls(scene)?;
    for s in sources {
        export_one(&mut bag, s, &walls)?;
    }
    bag.w.finish()?;
    let inner = bag.w.into_inner();
    let file = inner
        .into_inner()
        .map_err(|e| Failure::Mcap(e.to_string()))?;
    file.sync_all()?;
    Ok(bag.summary)
}

/// The scene's wall segments, in metres; none when `scene` is not there.
fn floor_plan_walls(scene: &Path) -> Result<Vec<[f64; 4]>, Failure> {
    if !scene.exists() {
        return Ok(Vec::new());
    }
    // Checked as every loader checks a scene, its world's checks included.
    let (s, _) = wivi_sim::World::load(scene).map_err(Failure::Input)?;
    Ok(s.walls
        .iter()
        .flat_map(|w| w.segments())
        .map(|(a, b)| [a[0] as f64, a[1] as f64, b[0] as f64, b[1] as f64])
        .collect())
}

/// The floor plan as markers: walls (a grey LINE_LIST), cells (a blue SPHERE_LIST) and each
/// cell's name.
fn floor_plan(walls: &[[f64; 4]], m: &Manifest) -> Vec<Marker> {
    let mut out = vec![
        Marker {
            ns: "walls".into(),
            id: 0,
            kind: 5,
            position: [0.0; 3],
            scale: [0.1, 0.0, 0.0],
            color: [0.35, 0.35, 0.35, 1.0],
            points: walls
                .iter()
                .flat_map(|s| [[s[0], s[1], 0.0], [s[2], s[3], 0.0]])
                .collect(),
            text: String::new(),
        },
        Marker {
            ns: "cells".into(),
            id: 0,
            kind: 7,
            position: [0.0; 3],
            scale: [0.3, 0.3, 0.3],
            color: [0.2, 0.4, 0.9, 0.8],
            points: m.cells.iter().map(|c| [c.x_m, c.y_m, 0.0]).collect(),
            text: String::new(),
        },
    ];
    for (i, c) in m.cells.iter().enumerate() {
        out.push(Marker {
            ns: "cell_names".into(),
            id: i as i32,
            kind: 9,
            position: [c.x_m, c.y_m, 0.5],
            scale: [0.0, 0.0, 0.4],
            color: [0.1, 0.1, 0.1, 1.0],
            points: Vec::new(),
            text: c.id.clone(),
        });
    }
    out
}

/// Each method's estimates of a test day, by record id: (method, x, y).
type Estimates = HashMap<usize, Vec<(String, f64, f64)>>;

fn read_estimates(path: &Path) -> Result<Estimates, Failure> {
    let bad = |m: String| Failure::Input(Ros2Error::about(path, m));
    let text = wivi_localizer::io::read_text(path, 1 << 30).map_err(bad)?;
    let v: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| bad(format!("malformed JSON: {e}")))?;
    let ids: Vec<usize> = v["truth"]["record_id"]
        .as_array()
        .ok_or_else(|| bad("truth.record_id is missing".into()))?
        .iter()
        .map(|x| x.as_u64().unwrap_or(u64::MAX) as usize)
        .collect();
    let order: Vec<String> = v["order"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|s| s.as_str().map(String::from))
                .collect()
        })
        .unwrap_or_default();
    let mut out: Estimates = HashMap::new();
    for name in order {
        let m = &v["methods"][&name];
        let (Some(xs), Some(ys)) = (m["x_m"].as_array(), m["y_m"].as_array()) else {
            return Err(bad(format!("methods.{name} has no x_m and y_m")));
        };
        for (i, id) in ids.iter().enumerate() {
            if let (Some(x), Some(y)) = (
                xs.get(i).and_then(|x| x.as_f64()),
                ys.get(i).and_then(|y| y.as_f64()),
            ) {
                out.entry(*id).or_default().push((name.clone(), x, y));
            }
        }
    }
    Ok(out)
}

/// One message of a record, in the order it is written.
enum Event {
    Request,
    Pose(PlanarPose),
    Scan(usize),
    Photo(usize),
    Estimate(usize),
}

fn export_one<W: std::io::Write + std::io::Seek>(
    bag: &mut Bag<W>,
    s: &Source,
    walls: &[[f64; 4]],
) -> Result<(), Failure> {
    let (manifest, entries) = dataset::read_entries(&s.dir)?;
    let estimates = match &s.estimates {
        Some(p) => read_estimates(p)?,
        None => Estimates::new(),
    };
    let p = &s.prefix;
    let start_ns = entries.first().map_or(0, |e| ns_of(e.pose.t_s));
    bag.w.write_metadata(&mcap::records::Metadata {
        name: "wivi.dataset".into(),
        metadata: BTreeMap::from([
            ("prefix".to_string(), p.clone()),
            ("dir".to_string(), s.name.clone()),
            ("manifest".to_string(), to_json(&manifest)),
            (
                "topics_toml".to_string(),
                topics_toml(p, manifest.kind, manifest.image.is_some()),
            ),
        ]),
    })?;
    attach_extra_files(bag, s, start_ns)?;
    let h = |ns: u64, frame: &str| Header {
        stamp_ns: ns,
        frame_id: frame.to_string(),
    };
    bag.put(
        "/map/floor_plan",
        "visualization_msgs/msg/MarkerArray",
        start_ns,
        &msg::encode_marker_array(&h(start_ns, "map"), &floor_plan(walls, &manifest)),
    )?;
    let topic_pose = format!("{p}/truth/pose");
    let topic_scan = format!("{p}/wifi/scan");
    let topic_image = format!("{p}/camera/image/compressed");
    let topic_request = format!("{p}/request");
    for (i, e) in entries.iter().enumerate() {
        let r = dataset::read_record(&s.dir, &manifest, i, e)?;
        let mut events = record_events(&manifest, e, &r);
        let mut end = events.iter().map(|(t, _)| *t).max().unwrap_or(0);
        let est = estimates.get(&i).map(Vec::as_slice).unwrap_or(&[]);
        end = end.max(ns_of(e.pose.t_s));
        for j in 0..est.len() {
            events.push((end, Event::Estimate(j)));
        }
        for (t, ev) in events {
            match ev {
                Event::Request => bag.put(
                    &topic_request,
                    "std_msgs/msg/Header",
                    t,
                    &h(t, "map").encode(),
                )?,
                Event::Pose(pose) => bag.put(
                    &topic_pose,
                    "geometry_msgs/msg/PoseStamped",
                    t,
                    &msg::encode_pose_stamped(&h(t, "map"), pose),
                )?,
                Event::Scan(row) => {
                    let heard: Vec<(&str, i16)> = manifest
                        .aps
                        .iter()
                        .zip(r.rssi.row(row))
                        .filter(|(_, &v)| v != manifest.not_heard)
                        .map(|(a, &v)| (a.as_str(), v))
                        .collect();
                    bag.put(
                        &topic_scan,
                        "wivi_msgs/msg/WifiScan",
                        t,
                        &msg::encode_wifi_scan(&h(t, "base_link"), &heard),
                    )?
                }
                Event::Photo(k) => {
                    let ph = r.photos.as_ref().expect("photo events only with photos");
                    let png = encode_png(ph.photo(k), ph.width, ph.height);
                    bag.put(
                        &topic_image,
                        "sensor_msgs/msg/CompressedImage",
                        t,
                        &msg::encode_compressed_image(&h(t, "camera"), "png", &png),
                    )?
                }
                Event::Estimate(j) => {
                    let (name, x, y) = &est[j];
                    bag.put(
                        &format!("{p}/estimate/{}", ros_name(name)),
                        "geometry_msgs/msg/PoseStamped",
                        t,
                        &msg::encode_pose_stamped(
                            &h(t, "map"),
                            PlanarPose {
                                x_m: *x,
                                y_m: *y,
                                yaw_rad: 0.0,
                            },
                        ),
                    )?
                }
            }
        }
        bag.w.write_metadata(&mcap::records::Metadata {
            name: "wivi.record".into(),
            metadata: BTreeMap::from([
                ("prefix".to_string(), p.clone()),
                ("entry".to_string(), to_json(e)),
            ]),
        })?;
    }
    Ok(())
}

/// The record's messages, by time (a request first, then the pose, scans and photos of one
/// instant in that order).
fn record_events(m: &Manifest, e: &RecordEntry, r: &Record) -> Vec<(u64, Event)> {
    let t0 = ns_of(e.pose.t_s);
    let mut ev = Vec::new();
    if m.kind == DatasetKind::Query {
        ev.push((t0, Event::Request));
    }
    ev.push((
        t0,
        Event::Pose(PlanarPose {
            x_m: e.pose.x_m,
            y_m: e.pose.y_m,
            yaw_rad: e.pose.yaw_rad,
        }),
    ));
    for (k, (&t, &yaw)) in e.photo_t_s.iter().zip(&e.photo_yaw_rad).enumerate() {
        // The camera's heading at each photo, unless it is the record's own first pose.
        if !(ns_of(t) == t0 && yaw == e.pose.yaw_rad) {
            ev.push((
                ns_of(t),
                Event::Pose(PlanarPose {
                    x_m: e.pose.x_m,
                    y_m: e.pose.y_m,
                    yaw_rad: yaw,
                }),
            ));
        }
        if r.photos.is_some() {
            ev.push((ns_of(t), Event::Photo(k)));
        }
    }
    for (row, &t) in e.scan_t_s.iter().enumerate() {
        ev.push((ns_of(t), Event::Scan(row)));
    }
    let rank = |x: &Event| match x {
        Event::Request => 0,
        Event::Pose(_) => 1,
        Event::Scan(_) => 2,
        Event::Photo(_) => 3,
        Event::Estimate(_) => 4,
    };
    ev.sort_by_key(|(t, x)| (*t, rank(x)));
    ev
}

/// The dataset folder's files other than the format's own (`scene.toml`, `scenario.toml`),
/// as attachments named `DIR/FILE`.
fn attach_extra_files<W: std::io::Write + std::io::Seek>(
    bag: &mut Bag<W>,
    s: &Source,
    t_ns: u64,
) -> Result<(), Failure> {
    let mut names: Vec<String> = fs::read_dir(&s.dir)?
        .flatten()
        .filter(|e| e.file_type().is_ok_and(|t| t.is_file()))
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| {
            n != "manifest.json" && n != "records.json" && !wivi_localizer::io::is_temporary(n)
        })
        .collect();
    names.sort();
    for n in names {
        let data = fs::read(s.dir.join(&n))?;
        bag.w.attach(&mcap::Attachment {
            log_time: t_ns,
            create_time: t_ns,
            name: format!("{}/{n}", s.name),
            media_type: if n.ends_with(".toml") {
                "application/toml".into()
            } else {
                "application/octet-stream".into()
            },
            data: data.into(),
        })?;
    }
    Ok(())
}

fn to_json<T: serde::Serialize>(v: &T) -> String {
    serde_json::to_string(v).expect("dataset metadata always serializes")
}

/// One photo (`height × width × 3` RGB8) as a PNG.
pub fn encode_png(rgb: &[u8], width: u32, height: u32) -> Vec<u8> {
    let mut out = Vec::new();
    let enc = image::codecs::png::PngEncoder::new(&mut out);
    image::ImageEncoder::write_image(enc, rgb, width, height, image::ExtendedColorType::Rgb8)
        .expect("encoding a PNG into memory cannot fail");
    out
}
