//! `wivi export mcap` and `wivi import mcap` as a ROS 2 user runs them: a quick run exported
//! and read back by the Python `mcap` and `mcap-ros2-support` packages (an independent
//! reader), its datasets imported back byte for byte, a bag written by the Python `rosbags`
//! package (not by wivi) imported into datasets `wivi dataset check` accepts, and each kind
//! of bad input refused in one sentence with nothing left behind. The Python packages come
//! from `scripts/setup-python.sh` (the README's test command runs it).

mod cli;

use cli::{one_line_error, repo, succeed, wivi};
use serde_json::Value;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The quick run the command-line tests share.
fn quick_run() -> &'static Path {
    &cli::quick_run().dir
}

fn python(script: &str, args: &[&Path]) -> String {
    let out = Command::new("python3")
        .arg(repo().join("tools/tests/python").join(script))
        .args(args)
        .output()
        .expect("python3 runs (scripts/setup-python.sh installs its packages)");
    assert!(
        out.status.success(),
        "{script} failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn json_file(p: &Path) -> Value {
    serde_json::from_str(&fs::read_to_string(p).unwrap()).unwrap()
}

/// Every file of a dataset directory, relative name → bytes.
fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).unwrap().to_string_lossy().into_owned();
                out.push((rel, fs::read(&p).unwrap()));
            }
        }
    }
    out.sort();
    out
}

#[test]
fn exported_run_decodes_in_python_with_the_datasets_counts_and_values() {
    let run = quick_run();
    let tmp = tempfile::tempdir().unwrap();
    let bag = tmp.path().join("run.mcap");
    succeed(
        wivi()
            .args(["export", "mcap", "--run"])
            .arg(run)
            .arg("--out")
            .arg(&bag),
    );
    let names: Vec<_> = fs::read_dir(tmp.path())
        .unwrap()
        .flatten()
        .map(|e| e.file_name())
        .collect();
    assert_eq!(names.len(), 1, "a temporary was left: {names:?}");
    let v: Value = serde_json::from_str(&python("read_mcap.py", &[&bag])).unwrap();
    assert_eq!(v["profile"], "ros2");
    let topics = &v["topics"];

    let survey = json_file(&run.join("survey/records.json"));
    let sm = json_file(&run.join("survey/manifest.json"));
    let recs = survey.as_array().unwrap();
    let scans: u64 = recs.iter().map(|r| r["scans"].as_u64().unwrap()).sum();
    let photos: u64 = recs
        .iter()
        .map(|r| r["photo_yaw_rad"].as_array().unwrap().len() as u64)
        .sum();
    let img = &topics["/survey/camera/image/compressed"];
    assert_eq!(img["schema"], "sensor_msgs/msg/CompressedImage");
    assert_eq!(img["schema_encoding"], "ros2msg");
    assert_eq!(img["message_encoding"], "cdr");
    assert_eq!(img["count"].as_u64().unwrap(), photos);
    assert_eq!(img["first"]["format"], "png");
    assert_eq!(img["first"]["png"], true);
    assert_eq!(img["first"]["width"], sm["image"]["width"]);
    assert_eq!(img["first"]["height"], sm["image"]["height"]);
    let wifi = &topics["/survey/wifi/scan"];
    assert_eq!(wifi["schema"], "wivi_msgs/msg/WifiScan");
    assert_eq!(wifi["count"].as_u64().unwrap(), scans);
    // The first scan: exactly the APs record 0's first row heard, with their dBm.
    let k = sm["aps"].as_array().unwrap().len();
    let raw = fs::read(run.join("survey/rssi/000000.i16")).unwrap();
    let row: Vec<i16> = raw[..k * 2]
        .chunks(2)
        .map(|b| i16::from_le_bytes([b[0], b[1]]))
        .collect();
    let heard: Vec<(String, i64)> = sm["aps"]
        .as_array()
        .unwrap()
        .iter()
        .zip(&row)
        .filter(|(_, &v)| v != sm["not_heard"].as_i64().unwrap() as i16)
        .map(|(a, &v)| (a.as_str().unwrap().to_string(), v as i64))
        .collect();
    let got: Vec<(String, i64)> = wifi["first"]["bssids"]
        .as_array()
        .unwrap()
        .iter()
        .zip(wifi["first"]["rssi_dbm"].as_array().unwrap())
        .map(|(b, v)| (b.as_str().unwrap().to_string(), v.as_i64().unwrap()))
        .collect();
    assert!(!heard.is_empty());
    assert_eq!(got, heard);
    // The truth: record 0's pose, stamped with the scenario's clock.
    let pose = &topics["/survey/truth/pose"];
    assert_eq!(pose["schema"], "geometry_msgs/msg/PoseStamped");
    let p0 = &recs[0]["pose"];
    assert_eq!(pose["first"]["x"], p0["x_m"]);
    assert_eq!(pose["first"]["y"], p0["y_m"]);
    let yaw = p0["yaw_rad"].as_f64().unwrap();
    assert!((pose["first"]["qz"].as_f64().unwrap() - (yaw / 2.0).sin()).abs() < 1e-12);
    let t0 = (p0["t_s"].as_f64().unwrap() * 1e9).round() as u64;
    assert_eq!(pose["first"]["log_time"].as_u64().unwrap(), t0);
    for (name, t) in topics.as_object().unwrap() {
        assert_eq!(t["stamps_match_log_time"], true, "{name}");
    }
    // The floor plan: the walls as a line list, the cells as spheres.
    let plan = &topics["/map/floor_plan"];
    assert_eq!(plan["schema"], "visualization_msgs/msg/MarkerArray");
    assert_eq!(plan["first"]["markers"][0]["ns"], "walls");
    assert_eq!(plan["first"]["markers"][0]["type"], 5);
    assert!(plan["first"]["markers"][0]["points"].as_u64().unwrap() > 20);
    assert_eq!(
        plan["first"]["markers"][1]["points"].as_u64().unwrap(),
        sm["cells"].as_array().unwrap().len() as u64
    );
    // Each test day: requests, and one estimate per method and test point.
    for day in fs::read_dir(run.join("test")).unwrap().flatten() {
        let name = day.file_name().to_string_lossy().replace('-', "_");
        let recs = json_file(&day.path().join("records.json"));
        let n = recs.as_array().unwrap().len() as u64;
        assert_eq!(
            topics[format!("/{name}/request")]["count"]
                .as_u64()
                .unwrap(),
            n
        );
        assert_eq!(
            topics[format!("/{name}/request")]["schema"],
            "std_msgs/msg/Header"
        );
        let est = json_file(
            &run.join("results")
                .join(day.file_name())
                .join("estimates.json"),
        );
        let dl = &est["methods"]["double_layer"];
        let e = &topics[format!("/{name}/estimate/double_layer")];
        assert_eq!(
            e["count"].as_u64().unwrap(),
            est["n_test"].as_u64().unwrap()
        );
        assert_eq!(e["first"]["x"], dl["x_m"][0]);
        assert_eq!(e["first"]["y"], dl["y_m"][0]);
    }
    // What has no ROS message: the manifests and each record's entry, as metadata.
    let meta = v["metadata_names"].as_array().unwrap();
    let records: usize = 1 + fs::read_dir(run.join("test")).unwrap().count();
    assert_eq!(
        meta.iter().filter(|m| *m == "wivi.dataset").count(),
        records
    );
    assert_eq!(v["datasets"][0]["dir"], "survey");
    let m0: Value = serde_json::from_str(v["datasets"][0]["manifest"].as_str().unwrap()).unwrap();
    assert_eq!(m0, sm);
    let atts: Vec<&str> = v["attachments"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a["name"].as_str().unwrap())
        .collect();
    assert!(atts.contains(&"survey/scene.toml"), "{atts:?}");
}

#[test]
fn export_then_import_gives_the_same_dataset_bytes() {
    let run = quick_run();
    let tmp = tempfile::tempdir().unwrap();
    let bag = tmp.path().join("run.mcap");
    succeed(
        wivi()
            .args(["export", "mcap", "--run"])
            .arg(run)
            .arg("--out")
            .arg(&bag),
    );
    // The topics files are those the export documents (and stores in its metadata).
    let survey_topics = tmp.path().join("survey.toml");
    fs::write(
        &survey_topics,
        wivi::ros2::export::topics_toml(
            "/survey",
            wivi_localizer::dataset::DatasetKind::Survey,
            true,
        ),
    )
    .unwrap();
    let out = tmp.path().join("survey");
    let o = succeed(
        wivi()
            .args(["import", "mcap", "--bag"])
            .arg(&bag)
            .arg("--topics")
            .arg(&survey_topics)
            .arg("--out")
            .arg(&out),
    );
    assert!(String::from_utf8_lossy(&o.stdout).contains("exactly"));
    assert_eq!(files(&out), files(&run.join("survey")));

    let day = fs::read_dir(run.join("test"))
        .unwrap()
        .flatten()
        .next()
        .unwrap()
        .file_name();
    let prefix = format!("/{}", day.to_string_lossy().replace('-', "_"));
    let query_topics = tmp.path().join("query.toml");
    fs::write(
        &query_topics,
        wivi::ros2::export::topics_toml(&prefix, wivi_localizer::dataset::DatasetKind::Query, true),
    )
    .unwrap();
    let qout = tmp.path().join("query");
    succeed(
        wivi()
            .args(["import", "mcap", "--bag"])
            .arg(&bag)
            .arg("--topics")
            .arg(&query_topics)
            .arg("--survey")
            .arg(&out)
            .arg("--out")
            .arg(&qout),
    );
    assert_eq!(files(&qout), files(&run.join("test").join(&day)));
}

/// A robot's bag written by `rosbags`: its .mcap path and what the script says it wrote.
fn robot_bag(dir: &Path, name: &str, flags: &[&str]) -> (PathBuf, Value) {
    let bag = dir.join(name);
    let mut args: Vec<&Path> = vec![&bag];
    let flags: Vec<PathBuf> = flags.iter().map(PathBuf::from).collect();
    args.extend(flags.iter().map(PathBuf::as_path));
    let v: Value = serde_json::from_str(&python("write_robot_bag.py", &args)).unwrap();
    (PathBuf::from(v["mcap"].as_str().unwrap()), v)
}

const ROBOT_SURVEY: &str = "kind = \"survey\"\n[topics]\nimage = \"/camera/image_raw\"\npose = \"/tf\"\nwifi = \"/wifi/scan\"\n[tf]\nparent = \"map\"\nchild = \"base_link\"\n[group]\nrule = \"stop\"\nradius_m = 0.02\nmin_duration_s = 2.0\n";

#[test]
fn a_bag_written_by_rosbags_imports_as_a_survey_wivi_accepts() {
    let tmp = tempfile::tempdir().unwrap();
    let (bag, v) = robot_bag(tmp.path(), "robot", &[]);
    let topics = tmp.path().join("topics.toml");
    fs::write(&topics, ROBOT_SURVEY).unwrap();
    let out = tmp.path().join("survey");
    succeed(
        wivi()
            .args(["import", "mcap", "--bag"])
            .arg(&bag)
            .arg("--topics")
            .arg(&topics)
            .arg("--out")
            .arg(&out),
    );
    let check = succeed(wivi().args(["dataset", "check"]).arg(&out));
    let text = String::from_utf8_lossy(&check.stdout).to_string();
    assert!(text.contains("3 records"), "{text}");
    let m = json_file(&out.join("manifest.json"));
    let r = json_file(&out.join("records.json"));
    let stops = v["stops"].as_array().unwrap();
    assert_eq!(r.as_array().unwrap().len(), stops.len());
    for (rec, stop) in r.as_array().unwrap().iter().zip(stops) {
        assert!((rec["pose"]["x_m"].as_f64().unwrap() - stop["x"].as_f64().unwrap()).abs() < 1e-9);
        assert_eq!(
            rec["pose"]["t_s"].as_f64().unwrap(),
            stop["t0"].as_u64().unwrap() as f64 / 1e9
        );
        // 8 s stopped: 8 scans at 1 Hz, 4 photos; the scans while driving belong to no record.
        assert_eq!(rec["scans"], 8);
        assert_eq!(rec["photo_yaw_rad"].as_array().unwrap().len(), 4);
    }
    assert_eq!(m["kind"], "survey");
    assert_eq!(m["image"]["width"], 32);
    assert_eq!(m["image"]["height"], 24);
    // The fixed-list AP listed as NOT_HEARD is never heard, so it is no column.
    let aps: Vec<&str> = m["aps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a.as_str().unwrap())
        .collect();
    assert!(!aps.contains(&"24:de:c6:00:00:ff"), "{aps:?}");
    assert!(aps.contains(&"24:de:c6:00:00:01"), "{aps:?}");
    // The photos are the pixels the script wrote: record 0, photo 1, pixel (0, 0) = 10.
    let strip = image::open(out.join("images/000000.png"))
        .unwrap()
        .to_rgb8();
    assert_eq!(strip.dimensions(), (4 * 32, 24));
    assert_eq!(strip.get_pixel(32, 0).0, [10, 10, 10]);

    // Queries over that survey from a second bag whose scans hear an AP the survey lacks:
    // kept as an extra column, as the dataset format says.
    let (qbag, _) = robot_bag(tmp.path(), "robot-q", &["--extra-bssid", "--compressed"]);
    let qtopics = tmp.path().join("q.toml");
    fs::write(
        &qtopics,
        ROBOT_SURVEY
            .replace("survey", "query")
            .replace("/camera/image_raw", "/camera/image/compressed"),
    )
    .unwrap();
    let qout = tmp.path().join("query");
    let o = succeed(
        wivi()
            .args(["import", "mcap", "--bag"])
            .arg(&qbag)
            .arg("--topics")
            .arg(&qtopics)
            .arg("--survey")
            .arg(&out)
            .arg("--out")
            .arg(&qout),
    );
    assert!(String::from_utf8_lossy(&o.stdout).contains("66:66:66:66:66:66"));
    succeed(wivi().args(["dataset", "check"]).arg(&qout));
    let qm = json_file(&qout.join("manifest.json"));
    assert_eq!(qm["kind"], "query");
    assert_eq!(qm["cells"], m["cells"]);
    let qaps = qm["aps"].as_array().unwrap();
    assert_eq!(&qaps[..aps.len()], m["aps"].as_array().unwrap().as_slice());
    assert_eq!(qaps.last().unwrap(), "66:66:66:66:66:66");
}

/// `wivi import mcap` of `bag` with `topics` must fail in one sentence holding each of
/// `says`, leaving neither the output nor a temporary.
fn refused(bag: &Path, topics: &str, survey: Option<&Path>, says: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let t = dir.path().join("topics.toml");
    fs::write(&t, topics).unwrap();
    let out = dir.path().join("out");
    let mut c = wivi();
    c.args(["import", "mcap", "--bag"])
        .arg(bag)
        .arg("--topics")
        .arg(&t)
        .arg("--out")
        .arg(&out);
    if let Some(s) = survey {
        c.arg("--survey").arg(s);
    }
    let err = one_line_error(&c.output().unwrap());
    for s in says {
        assert!(err.contains(s), "{err} lacks {s}");
    }
    let left: Vec<_> = fs::read_dir(dir.path())
        .unwrap()
        .flatten()
        .map(|e| e.file_name())
        .collect();
    assert_eq!(left.len(), 1, "left behind: {left:?}");
}

#[test]
fn bad_bags_and_topics_files_are_refused_in_one_sentence_leaving_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let (bag, _) = robot_bag(tmp.path(), "robot", &[]);
    let b = bag.to_str().unwrap();

    let cut = tmp.path().join("cut.mcap");
    let bytes = fs::read(&bag).unwrap();
    fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    refused(
        &cut,
        ROBOT_SURVEY,
        None,
        &[cut.to_str().unwrap(), "truncated"],
    );

    let text = tmp.path().join("notes.mcap");
    fs::write(&text, "not a bag\n").unwrap();
    refused(
        &text,
        ROBOT_SURVEY,
        None,
        &[text.to_str().unwrap(), "not an MCAP file"],
    );

    refused(
        &bag,
        &ROBOT_SURVEY.replace("/wifi/scan", "/wifi/scans"),
        None,
        &[b, "has no topic /wifi/scans", "topics.wifi", "/chatter"],
    );
    refused(
        &bag,
        &ROBOT_SURVEY.replace("wifi = \"/wifi/scan\"", "wifi = \"/chatter\""),
        None,
        &[
            b,
            "topic /chatter carries std_msgs/msg/String",
            "wivi_msgs/msg/WifiScan",
        ],
    );
    refused(
        &bag,
        &format!("{ROBOT_SURVEY}colour = \"red\"\n"),
        None,
        &[
            "topics.toml",
            "line 13",
            "unknown field `colour`",
            "radius_m",
        ],
    );
    let (mixed, _) = robot_bag(tmp.path(), "mixed", &["--mixed-sizes"]);
    refused(
        &mixed,
        ROBOT_SURVEY,
        None,
        &[
            mixed.to_str().unwrap(),
            "/camera/image_raw",
            "is 16×12 pixels where the first photo is 32×24",
        ],
    );
    refused(
        &bag,
        &ROBOT_SURVEY.replace("kind = \"survey\"", "kind = \"query\""),
        None,
        &["topics.toml", "--survey"],
    );
}
