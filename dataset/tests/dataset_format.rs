//! The dataset format: a written dataset reads back identical; bad directories are refused
//! with one sentence naming the file and the field.

use std::fs;
use std::path::Path;
use wivi_dataset::*;

fn manifest(kind: DatasetKind, k: usize, image: bool) -> Manifest {
    Manifest {
        schema_version: SCHEMA_VERSION,
        kind,
        aps: (0..k)
            .map(|i| format!("02:00:00:00:{:02x}:{:02x}", i / 256, i % 256))
            .collect(),
        not_heard: DEFAULT_NOT_HEARD,
        image: image.then_some(ImageSpec {
            width: 6,
            height: 4,
            channels: 3,
        }),
        cells: (0..3)
            .map(|i| Cell {
                id: format!("P{i:03}"),
                x_m: i as f64 * 1.5,
                y_m: 2.0,
                area: None,
            })
            .collect(),
        frame: Frame {
            name: "scene".into(),
            units: "m".into(),
            description: "test".into(),
        },
        provenance: Provenance {
            source: "test".into(),
            wivi_version: "0".into(),
            seed: Some(7),
            ..Default::default()
        },
        records: 0,
    }
}

fn record(id: usize, k: usize, scans: usize, photos: usize) -> Record {
    let values = (0..scans * k)
        .map(|j| {
            if j % 5 == 0 {
                DEFAULT_NOT_HEARD
            } else {
                -30 - (j % 60) as i16
            }
        })
        .collect();
    Record {
        id,
        cell: Some(id % 3),
        pose: Pose {
            x_m: 1.25 * id as f64,
            y_m: 2.0,
            yaw_rad: 0.5,
            t_s: 10.0 * id as f64,
        },
        rssi: RssiMatrix {
            rows: scans,
            k,
            values,
        },
        scan_t_s: (0..scans)
            .map(|s| 10.0 * id as f64 + 0.5 * s as f64)
            .collect(),
        photos: (photos > 0).then(|| Photos {
            count: photos,
            width: 6,
            height: 4,
            pixels: (0..photos * 6 * 4 * 3)
                .map(|j| ((j * 7 + id) % 251) as u8)
                .collect(),
        }),
        photo_yaw_rad: (0..photos)
            .map(|p| p as f64 * std::f64::consts::FRAC_PI_2)
            .collect(),
        photo_t_s: (0..photos).map(|p| 10.0 * id as f64 + p as f64).collect(),
    }
}

fn sample(dir: &Path) -> Dataset {
    let mut m = manifest(DatasetKind::Survey, 5, true);
    let records: Vec<Record> = (0..3).map(|i| record(i, 5, 12, 4)).collect();
    m.records = records.len();
    let d = Dataset {
        manifest: m,
        records,
    };
    d.write(dir).unwrap();
    d
}

#[test]
fn a_dataset_written_and_read_back_is_identical() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("ds");
    let d = sample(&dir);
    let back = Dataset::read(&dir).unwrap();
    assert_eq!(back, d);
    assert!(!dir.join(".partial").exists());
    // Writing the same dataset again gives the same bytes.
    let dir2 = tmp.path().join("ds2");
    d.write(&dir2).unwrap();
    for f in [
        "manifest.json",
        "records.json",
        "rssi/000001.i16",
        "images/000002.png",
    ] {
        assert_eq!(
            fs::read(dir.join(f)).unwrap(),
            fs::read(dir2.join(f)).unwrap(),
            "{f}"
        );
    }
}

#[test]
fn a_wifi_only_query_dataset_round_trips() {
    let tmp = tempfile::tempdir().unwrap();
    let mut m = manifest(DatasetKind::Query, 7, false);
    let records: Vec<Record> = (0..4).map(|i| record(i, 7, 10, 0)).collect();
    m.records = 4;
    let d = Dataset {
        manifest: m,
        records,
    };
    d.write(tmp.path()).unwrap();
    assert_eq!(Dataset::read(tmp.path()).unwrap(), d);
}

#[test]
fn an_interrupted_write_resumes_after_its_last_record() {
    let tmp = tempfile::tempdir().unwrap();
    let m = manifest(DatasetKind::Survey, 5, true);
    let mut w = DatasetWriter::create(tmp.path(), m.clone()).unwrap();
    w.write(&record(0, 5, 12, 4)).unwrap();
    w.write(&record(1, 5, 12, 4)).unwrap();
    drop(w); // interrupted
             // Killed while writing record 2's RSSI file and the dataset's own file: temporaries left.
    let stale = [
        tmp.path().join("rssi").join(".000002.i16.tmp-4242"),
        tmp.path().join(".scenario.toml.tmp-4242"),
    ];
    for p in &stale {
        fs::write(p, b"half").unwrap();
    }
    assert!(Dataset::read(tmp.path())
        .unwrap_err()
        .to_string()
        .contains("interrupted"));
    let mut w = DatasetWriter::create(tmp.path(), m.clone()).unwrap();
    assert_eq!(w.done(), 2);
    for p in &stale {
        assert!(!p.exists(), "{} was left", p.display());
    }
    w.write(&record(2, 5, 12, 4)).unwrap();
    w.finish().unwrap();
    let whole = tempfile::tempdir().unwrap();
    let d = sample(whole.path());
    assert_eq!(Dataset::read(tmp.path()).unwrap(), d);
    // Another manifest is not resumed into the same directory.
    let other = tempfile::tempdir().unwrap();
    DatasetWriter::create(other.path(), m.clone()).unwrap();
    let err =
        DatasetWriter::create(other.path(), manifest(DatasetKind::Survey, 6, true)).unwrap_err();
    assert!(err.to_string().contains("different dataset"), "{err}");
}

#[test]
fn a_resume_writes_a_lost_record_again_and_finish_refuses_a_dataset_missing_one() {
    let tmp = tempfile::tempdir().unwrap();
    let m = manifest(DatasetKind::Survey, 5, true);
    let mut w = DatasetWriter::create(tmp.path(), m.clone()).unwrap();
    for id in 0..3 {
        w.write(&record(id, 5, 12, 4)).unwrap();
    }
    drop(w); // interrupted
             // Record 1's photo strip cut short: records 1 and 2 are written again.
    let strip = tmp.path().join("images/000001.png");
    let bytes = fs::read(&strip).unwrap();
    fs::write(&strip, &bytes[..bytes.len() / 2]).unwrap();
    let w = DatasetWriter::create(tmp.path(), m.clone()).unwrap();
    assert_eq!(w.done(), 1);
    drop(w);
    // Record 0's RSSI file lost while finishing: no completion mark over it.
    let mut w = DatasetWriter::create(tmp.path(), m.clone()).unwrap();
    for id in 1..3 {
        w.write(&record(id, 5, 12, 4)).unwrap();
    }
    let rssi = tmp.path().join("rssi/000000.i16");
    fs::remove_file(&rssi).unwrap();
    let err = w.finish().unwrap_err().to_string();
    assert!(
        err.contains(&format!("{}: records[0]: is missing", rssi.display())),
        "{err}"
    );
    assert!(!tmp.path().join("manifest.json").exists());
    // The next run writes it again and finishes.
    let mut w = DatasetWriter::create(tmp.path(), m.clone()).unwrap();
    assert_eq!(w.done(), 0);
    for id in 0..3 {
        w.write(&record(id, 5, 12, 4)).unwrap();
    }
    w.finish().unwrap();
    assert_eq!(Dataset::read(tmp.path()).unwrap().records.len(), 3);
}

/// Writes the sample, breaks it with `corrupt`, and returns the reader's message.
fn broken(corrupt: impl FnOnce(&Path)) -> String {
    let tmp = tempfile::tempdir().unwrap();
    sample(tmp.path());
    corrupt(tmp.path());
    Dataset::read(tmp.path()).unwrap_err().to_string()
}

fn edit_json(path: &Path, f: impl FnOnce(&mut serde_json::Value)) {
    let mut v: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(path).unwrap()).unwrap();
    f(&mut v);
    fs::write(path, serde_json::to_string_pretty(&v).unwrap()).unwrap();
}

#[test]
fn an_unknown_schema_version_is_refused() {
    let msg = broken(|d| edit_json(&d.join("manifest.json"), |v| v["schema_version"] = 9.into()));
    assert!(
        msg.contains("manifest.json: schema_version: unknown schema version 9"),
        "{msg}"
    );
}

#[test]
fn a_truncated_rssi_file_is_refused() {
    let msg = broken(|d| {
        let p = d.join("rssi/000001.i16");
        let b = fs::read(&p).unwrap();
        fs::write(&p, &b[..b.len() - 10]).unwrap();
    });
    assert!(
        msg.contains(
            "000001.i16: truncated: 110 bytes where 12 scans × K = 5 APs × 2 bytes make 120"
        ),
        "{msg}"
    );
}

#[test]
fn a_k_mismatch_between_manifest_and_rssi_is_refused() {
    let msg = broken(|d| {
        edit_json(&d.join("manifest.json"), |v| {
            v["aps"]
                .as_array_mut()
                .unwrap()
                .push("02:00:00:00:ff:ff".into())
        })
    });
    assert!(msg.contains("000000.i16: K mismatch: 120 bytes hold 12 scans of 5 APs, where the manifest lists K = 6"), "{msg}");
}

#[test]
fn a_missing_image_is_refused() {
    let msg = broken(|d| fs::remove_file(d.join("images/000002.png")).unwrap());
    assert!(msg.contains("000002.png: missing image file"), "{msg}");
}

#[test]
fn a_nan_in_a_pose_is_refused() {
    let msg = broken(|d| {
        let p = d.join("records.json");
        let t = fs::read_to_string(&p)
            .unwrap()
            .replacen("\"x_m\": 1.25", "\"x_m\": NaN", 1);
        fs::write(&p, t).unwrap();
    });
    assert!(
        msg.contains("records.json: line") && msg.contains("malformed JSON"),
        "{msg}"
    );
    let msg = broken(|d| {
        edit_json(&d.join("manifest.json"), |v| {
            v["cells"][1]["x_m"] = serde_json::Value::Null
        })
    });
    assert!(msg.contains("manifest.json"), "{msg}");
}

#[test]
fn a_photo_strip_of_the_wrong_shape_is_refused() {
    let msg = broken(|d| {
        let img = image::RgbImage::new(18, 4);
        img.save(d.join("images/000000.png")).unwrap();
    });
    assert!(
        msg.contains("000000.png: is 18×4 pixels where 4 photos of 6×4 side by side make 24×4"),
        "{msg}"
    );
}

#[test]
fn a_truncated_records_list_is_refused() {
    let msg = broken(|d| {
        let p = d.join("records.json");
        let t = fs::read_to_string(&p).unwrap();
        fs::write(&p, &t[..t.len() / 2]).unwrap();
    });
    assert!(
        msg.contains("records.json: line") && msg.contains("truncated"),
        "{msg}"
    );
}

#[test]
fn a_fake_reading_in_place_of_not_heard_is_refused() {
    let msg = broken(|d| {
        let p = d.join("rssi/000000.i16");
        let mut b = fs::read(&p).unwrap();
        b[2..4].copy_from_slice(&55i16.to_le_bytes());
        fs::write(&p, b).unwrap();
    });
    assert!(
        msg.contains("scan 0, AP 1: value 55 is neither a reading"),
        "{msg}"
    );
}

#[test]
fn a_record_file_outside_the_dataset_or_not_a_regular_file_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    // A well-formed RSSI file outside the dataset: only the path check refuses it.
    let outside = tmp.path().join("x.i16");
    fs::write(&outside, [0x9c, 0xff].repeat(12 * 5)).unwrap();
    let cases = [
        (
            "rssi_file",
            "/dev/zero".to_string(),
            "it is empty, absolute or steps out with \"..\"",
        ),
        (
            "rssi_file",
            "../x.i16".into(),
            "it is empty, absolute or steps out with \"..\"",
        ),
        (
            "rssi_file",
            outside.display().to_string(),
            "it is empty, absolute or steps out with \"..\"",
        ),
        (
            "rssi_file",
            "rssi/./000001.i16".into(),
            "it is empty, absolute or steps out with \"..\"",
        ),
        (
            "rssi_file",
            "rssi".into(),
            "it is a directory, not a regular file",
        ),
        (
            "rssi_file",
            "rssi/fifo".into(),
            "it is a FIFO, not a regular file",
        ),
        (
            "rssi_file",
            "rssi/link".into(),
            "it is a link that leads out of the directory",
        ),
        (
            "rssi_file",
            "rssi/zero".into(),
            "it is a link that leads out of the directory",
        ),
        (
            "image_file",
            "/etc/hostname".into(),
            "it is empty, absolute or steps out with \"..\"",
        ),
        (
            "image_file",
            "images/fifo".into(),
            "it is a FIFO, not a regular file",
        ),
    ];
    // Each read runs in a thread: a FIFO or `/dev/zero` opened would hang it.
    for (i, (field, target, why)) in cases.iter().enumerate() {
        let case = tmp.path().join(format!("case{i}"));
        fs::create_dir(&case).unwrap();
        let dir = case.join("d");
        sample(&dir);
        // Special files inside the dataset directory.
        for fifo in ["rssi/fifo", "images/fifo"] {
            let made = std::process::Command::new("mkfifo")
                .arg(dir.join(fifo))
                .status()
                .unwrap();
            assert!(made.success(), "mkfifo {fifo}");
        }
        std::os::unix::fs::symlink(&outside, dir.join("rssi/link")).unwrap();
        std::os::unix::fs::symlink("/dev/zero", dir.join("rssi/zero")).unwrap();
        let list = dir.join("records.json");
        edit_json(&list, |v| v[1][*field] = target.as_str().into());
        let (send, receive) = std::sync::mpsc::channel();
        std::thread::spawn(move || send.send(Dataset::read(&dir).map(|_| ())));
        let msg = receive
            .recv_timeout(std::time::Duration::from_secs(20))
            .unwrap_or_else(|_| panic!("reading {field} = {target:?} hung"))
            .expect_err("read a record whose file is not in the dataset")
            .to_string();
        let want = format!(
            "{}: records[1].{field}: {target:?} is not a file inside the dataset directory ({why})",
            list.display()
        );
        assert_eq!(msg, want);
    }
}

#[test]
fn an_rssi_file_of_the_wrong_size_is_refused_before_it_is_read() {
    // 8 GiB, sparse: reading it would take the memory; its size alone refuses it.
    let msg = broken(|d| {
        let f = fs::OpenOptions::new()
            .write(true)
            .open(d.join("rssi/000001.i16"))
            .unwrap();
        f.set_len(1 << 33).unwrap();
    });
    assert!(
        msg.contains(
            "000001.i16: too long: 8589934592 bytes where 12 scans × K = 5 APs × 2 bytes make 120"
        ),
        "{msg}"
    );
}

#[test]
fn absurd_coordinates_of_a_cell_or_a_pose_are_refused_naming_the_field() {
    // 1e300 reads as a number; it made every method's RMSE `inf` or `null`.
    let msg = broken(|d| {
        edit_json(&d.join("manifest.json"), |v| {
            v["cells"][1]["x_m"] = 1e300.into()
        })
    });
    assert!(
        msg.ends_with("manifest.json: cells[1].x_m: must be a coordinate within ±1e7 m, is 1e300"),
        "{msg}"
    );
    let msg = broken(|d| {
        edit_json(&d.join("records.json"), |v| {
            v[2]["pose"]["y_m"] = (-2e7).into()
        })
    });
    assert!(
        msg.ends_with(
            "records.json: records[2].pose.y_m: must be a coordinate within ±1e7 m, is -2e7"
        ),
        "{msg}"
    );
    // Projected coordinates (a UTM northing) are places.
    let tmp = tempfile::tempdir().unwrap();
    sample(tmp.path());
    edit_json(&tmp.path().join("records.json"), |v| {
        v[0]["pose"]["y_m"] = 4_864_900.5.into()
    });
    assert_eq!(
        Dataset::read(tmp.path()).unwrap().records[0].pose.y_m,
        4_864_900.5
    );
}

#[test]
fn a_survey_record_without_a_cell_is_refused_and_a_query_record_may_lack_one() {
    // Training refused it and k-NN silently left it out: the reader refuses it for all.
    let msg = broken(|d| {
        edit_json(&d.join("records.json"), |v| {
            v[1]["cell"] = serde_json::Value::Null
        })
    });
    assert!(
        msg.ends_with(
            "records.json: records[1].cell: is null: a survey record is a surveyed point and \
             needs its cell"
        ),
        "{msg}"
    );
    // The writer's dataset reads back the same way: refused.
    let tmp = tempfile::tempdir().unwrap();
    let mut m = manifest(DatasetKind::Survey, 5, false);
    m.records = 1;
    let mut r = record(0, 5, 12, 0);
    r.cell = None;
    let d = Dataset {
        manifest: m,
        records: vec![r],
    };
    d.write(&tmp.path().join("s")).unwrap();
    assert!(Dataset::read(&tmp.path().join("s"))
        .unwrap_err()
        .to_string()
        .contains("records[0].cell: is null"));
    // A query record's cell is the nearest one "when known".
    let q = Dataset {
        manifest: Manifest {
            kind: DatasetKind::Query,
            ..d.manifest.clone()
        },
        records: d.records.clone(),
    };
    q.write(&tmp.path().join("q")).unwrap();
    assert_eq!(Dataset::read(&tmp.path().join("q")).unwrap(), q);
}

#[test]
fn a_photo_strip_that_is_not_8_bit_rgb_is_refused_naming_its_colour_type_and_depth() {
    // Each one decoded and converted to RGB8 without a word before.
    type Save = fn(&Path);
    let cases: [(&str, Save); 3] = [
        ("is a PNG of colour type 0 (grey), 8 bits per sample", |p| {
            image::GrayImage::new(24, 4).save(p).unwrap()
        }),
        ("is a PNG of colour type 6 (RGBA), 8 bits per sample", |p| {
            image::RgbaImage::new(24, 4).save(p).unwrap()
        }),
        ("is a PNG of colour type 2 (RGB), 16 bits per sample", |p| {
            image::ImageBuffer::<image::Rgb<u16>, Vec<u16>>::new(24, 4)
                .save(p)
                .unwrap()
        }),
    ];
    for (says, save) in cases {
        let msg = broken(|d| save(&d.join("images/000001.png")));
        assert!(
            msg.ends_with(&format!(
                "images/000001.png: {says}; photo strips are 8-bit RGB (colour type 2)"
            )),
            "{msg}"
        );
    }
    let msg =
        broken(|d| fs::write(d.join("images/000000.png"), b"GIF89a, not a PNG at all").unwrap());
    assert!(
        msg.ends_with(
            "images/000000.png: is not a PNG file (no PNG signature and header at its start)"
        ),
        "{msg}"
    );
}

/// `manifest.json` or `records.json` that is a link to /dev/zero or a FIFO: refused, not read
/// (the reader would fill the memory or wait forever).
#[test]
fn a_dataset_json_file_that_is_a_device_or_a_fifo_is_refused_not_read() {
    let tmp = tempfile::tempdir().unwrap();
    for (i, (file, is)) in [
        ("manifest.json", "a device"),
        ("records.json", "a device"),
        ("records.json", "a FIFO"),
    ]
    .into_iter()
    .enumerate()
    {
        let dir = tmp.path().join(format!("case{i}"));
        sample(&dir);
        let path = dir.join(file);
        fs::remove_file(&path).unwrap();
        if is == "a FIFO" {
            let made = std::process::Command::new("mkfifo")
                .arg(&path)
                .status()
                .unwrap();
            assert!(made.success());
        } else {
            std::os::unix::fs::symlink("/dev/zero", &path).unwrap();
        }
        let (send, receive) = std::sync::mpsc::channel();
        let d = dir.clone();
        std::thread::spawn(move || send.send(Dataset::read(&d).map(|_| ())));
        let msg = receive
            .recv_timeout(std::time::Duration::from_secs(20))
            .unwrap_or_else(|_| panic!("reading {file} as {is} hung"))
            .unwrap_err()
            .to_string();
        assert_eq!(
            msg,
            format!("{}: is {is}, not a regular file", path.display())
        );
    }
}
