//! The Python example of DATASET.md reads what `Dataset::write` writes: the values it prints
//! equal the Rust data. Runs `/usr/bin/python3` (Debian's, with python3-numpy and
//! python3-pil from scripts/setup-system.sh).

use std::path::Path;
use std::process::Command;
use wivi_dataset::*;

fn dataset(k: usize, photos: usize) -> Dataset {
    let (w, h) = (7u32, 5u32);
    let manifest = Manifest {
        schema_version: SCHEMA_VERSION,
        kind: DatasetKind::Survey,
        aps: (0..k).map(|i| format!("02:00:00:00:00:{i:02x}")).collect(),
        not_heard: DEFAULT_NOT_HEARD,
        image: Some(ImageSpec {
            width: w,
            height: h,
            channels: 3,
        }),
        cells: (0..2)
            .map(|i| Cell {
                id: format!("P{i:03}"),
                x_m: 1.5 * i as f64,
                y_m: 9.5,
                area: None,
            })
            .collect(),
        frame: Frame {
            name: "scene".into(),
            units: "m".into(),
            description: "x east, y north".into(),
        },
        provenance: Provenance {
            source: "test".into(),
            wivi_version: "0".into(),
            ..Default::default()
        },
        records: 0,
    };
    let records = (0..3)
        .map(|id| {
            let scans = 4 + id;
            Record {
                id,
                cell: Some(id % 2),
                pose: Pose {
                    x_m: 1.25 + id as f64,
                    y_m: 9.5,
                    yaw_rad: 0.25 * id as f64,
                    t_s: 60.0 * id as f64,
                },
                rssi: RssiMatrix {
                    rows: scans,
                    k,
                    values: (0..scans * k)
                        .map(|j| {
                            if (j + id) % 4 == 0 {
                                DEFAULT_NOT_HEARD
                            } else {
                                -35 - ((j * 7 + id) % 60) as i16
                            }
                        })
                        .collect(),
                },
                scan_t_s: (0..scans).map(|s| 60.0 * id as f64 + s as f64).collect(),
                photos: Some(Photos {
                    count: photos,
                    width: w,
                    height: h,
                    // Each photo its own pattern, so a mix-up of photos shows in the sums.
                    pixels: (0..photos * (w * h * 3) as usize)
                        .map(|j| ((j * 13 + id * 29 + j / (w * h * 3) as usize * 71) % 256) as u8)
                        .collect(),
                }),
                photo_yaw_rad: (0..photos)
                    .map(|p| p as f64 * std::f64::consts::FRAC_PI_2)
                    .collect(),
                photo_t_s: (0..photos).map(|p| 60.0 * id as f64 + p as f64).collect(),
            }
        })
        .collect();
    Dataset { manifest, records }
}

/// The line the example prints for `r`, computed from the Rust data.
fn expected_line(d: &Dataset, r: &Record) -> String {
    let nh = d.manifest.not_heard;
    let heard: Vec<i16> = r.rssi.values.iter().copied().filter(|&v| v != nh).collect();
    let floored: f64 = r
        .rssi
        .values
        .iter()
        .map(|&v| if v == nh { -100.0 } else { v as f64 })
        .sum::<f64>()
        / r.rssi.values.len() as f64;
    let ph = r.photos.as_ref().unwrap();
    let sums: Vec<String> = (0..ph.count)
        .map(|i| {
            ph.photo(i)
                .iter()
                .map(|&b| b as u64)
                .sum::<u64>()
                .to_string()
        })
        .collect();
    let first = ph.photo(0);
    format!(
        "record {} cell {} pose {:.3} {:.3} {:.3} {:.3} rssi {}x{} heard {} sum_heard {} mean_floored {:.4} \
         photos {}x{}x{} first_rgb {} {} {} photo_sums {}",
        r.id,
        r.cell.unwrap(),
        r.pose.x_m,
        r.pose.y_m,
        r.pose.yaw_rad,
        r.pose.t_s,
        r.rssi.rows,
        r.rssi.k,
        heard.len(),
        heard.iter().map(|&v| v as i64).sum::<i64>(),
        floored,
        ph.count,
        ph.height,
        ph.width,
        first[0],
        first[1],
        first[2],
        sums.join(" ")
    )
}

#[test]
fn the_python_example_reads_a_written_dataset_with_the_same_values() {
    let d = dataset(11, 4);
    let dir = tempfile::tempdir().unwrap();
    let at = dir.path().join("survey");
    d.write(&at).unwrap();
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/read_dataset.py");
    let out = Command::new("/usr/bin/python3")
        .arg(&script)
        .arg(&at)
        .output()
        .expect(
            "/usr/bin/python3 runs (scripts/setup-system.sh installs it with numpy and Pillow)",
        );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "python failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines[0], "kind survey K 11 cells 2 records 3 not_heard 127");
    assert_eq!(lines.len(), 1 + d.records.len());
    for (r, line) in d.records.iter().zip(&lines[1..]) {
        assert_eq!(*line, expected_line(&d, r));
    }
}
