//! The UJI importer on a small folder in the UJI layout: cells, records, times, grouping of
//! test scans, skipped floors, and one-sentence errors naming the file and line.

use std::fs;
use std::path::Path;
use wivi_localizer::dataset::{Dataset, DatasetKind, DEFAULT_NOT_HEARD};
use wivi_localizer::import::uji::{import, Split, UjiOptions};

/// Writes set `name` of month `mm` under `root`: one scan per row of (rss, (x, y, floor), tms).
/// One scan of a set: RSS row, (x, y, floor), timestamp.
type Row<'a> = (&'a str, (f64, f64, i32), &'a str);

fn write_set(root: &Path, mm: &str, name: &str, rows: &[Row]) {
    let dir = root.join("db").join(mm);
    fs::create_dir_all(&dir).unwrap();
    let join =
        |f: &dyn Fn(&Row) -> String| rows.iter().map(f).collect::<Vec<_>>().join("\n") + "\n";
    fs::write(
        dir.join(format!("{name}rss.csv")),
        join(&|r| r.0.to_string()),
    )
    .unwrap();
    fs::write(
        dir.join(format!("{name}crd.csv")),
        join(&|r| format!("{},{},{}", r.1 .0, r.1 .1, r.1 .2)),
    )
    .unwrap();
    fs::write(
        dir.join(format!("{name}tms.csv")),
        join(&|r| r.2.to_string()),
    )
    .unwrap();
}

const A: (f64, f64, i32) = (1.5, 2.0, 3);
const B: (f64, f64, i32) = (4.0, 2.0, 3);
const C: (f64, f64, i32) = (1.5, 2.0, 5);

/// Two training sets over points A, B (floor 3) and C (floor 5), one test set.
fn sample(root: &Path) {
    write_set(
        root,
        "02",
        "trn01",
        &[
            ("-40,100,-70", A, "20160701120000000"),
            ("-41,100,-71", A, "20160701120003000"),
            ("100,-50,-60", B, "20160701120010000"),
            ("-80,-80,100", C, "20160701120020000"),
            ("-60,-60,-60", (9.0, 9.0, 0), "20160701120030000"),
        ],
    );
    write_set(
        root,
        "02",
        "trn02",
        &[
            ("-42,100,-72", A, "20160702120000000"),
            ("100,-51,-61", B, "20160702120010000"),
        ],
    );
    write_set(
        root,
        "02",
        "tst01",
        &[
            ("-40,100,-70", (1.0, 2.0, 3), "20160703120000000"),
            ("-40,100,-70", (1.0, 2.0, 3), "20160703120001000"),
            ("-40,100,-70", (1.0, 2.0, 3), "20160703120002000"),
            ("-80,-80,100", (2.0, 2.5, 5), "20160703120010000"),
            ("-80,-81,100", (2.0, 2.5, 5), "20160703120011000"),
        ],
    );
}

fn opts(split: Split, scans_per_query: usize) -> UjiOptions {
    UjiOptions {
        month: 2,
        split,
        scans_per_query,
    }
}

#[test]
fn training_sets_become_one_record_per_reference_point() {
    let tmp = tempfile::tempdir().unwrap();
    sample(tmp.path());
    let d = import(tmp.path(), &opts(Split::Train, 1)).unwrap();
    let m = &d.manifest;
    assert_eq!(m.kind, DatasetKind::Survey);
    assert_eq!(m.aps, vec!["WAP001", "WAP002", "WAP003"]);
    assert!(m.image.is_none());
    // Cells ordered by floor, x, y; the floor-0 scan is skipped and noted.
    let cells: Vec<(f64, f64, Option<&str>)> = m
        .cells
        .iter()
        .map(|c| (c.x_m, c.y_m, c.area.as_deref()))
        .collect();
    assert_eq!(
        cells,
        vec![
            (1.5, 2.0, Some("3")),
            (4.0, 2.0, Some("3")),
            (1.5, 2.0, Some("5"))
        ]
    );
    assert!(
        m.provenance.notes.contains("skipped 1 scans of 02/trn01"),
        "{}",
        m.provenance.notes
    );
    assert_eq!(m.provenance.day, "02");
    assert_eq!(d.records.len(), 3);
    let a = &d.records[0];
    assert_eq!(a.cell, Some(0));
    assert_eq!((a.pose.x_m, a.pose.y_m), (1.5, 2.0));
    // Three scans of A from both sets, in time order; 100 → not heard.
    assert_eq!(a.rssi.rows, 3);
    assert_eq!(
        a.rssi.values,
        vec![
            -40,
            DEFAULT_NOT_HEARD,
            -70,
            -41,
            DEFAULT_NOT_HEARD,
            -71,
            -42,
            DEFAULT_NOT_HEARD,
            -72
        ]
    );
    // July 1 12:00 is 30 days and 12 hours after the June 1 epoch.
    assert_eq!(a.scan_t_s, vec![2_635_200.0, 2_635_203.0, 2_721_600.0]);
    assert_eq!(d.records[2].cell, Some(2));
    // It is a valid dataset: it writes and reads back identical.
    let out = tmp.path().join("survey");
    d.write(&out).unwrap();
    assert_eq!(Dataset::read(&out).unwrap(), d);
}

#[test]
fn test_sets_become_queries_of_m_scans_at_their_nearest_reference_point() {
    let tmp = tempfile::tempdir().unwrap();
    sample(tmp.path());
    let single = import(tmp.path(), &opts(Split::Test, 1)).unwrap();
    assert_eq!(single.manifest.kind, DatasetKind::Query);
    assert_eq!(single.records.len(), 5);
    // Cells are the month's reference points, so a model trained on them fits.
    let train = import(tmp.path(), &opts(Split::Train, 1)).unwrap();
    assert_eq!(single.manifest.cells, train.manifest.cells);
    let r = &single.records[3];
    assert_eq!((r.pose.x_m, r.pose.y_m), (2.0, 2.5));
    // (2.0, 2.5) on floor 5: the nearest floor-5 point is C (cell 2), not A above it.
    assert_eq!(r.cell, Some(2));
    assert_eq!(single.records[0].cell, Some(0));
    // Two scans per query: the 3-scan run gives one query (its last scan dropped), the
    // 2-scan run one.
    let pairs = import(tmp.path(), &opts(Split::Test, 2)).unwrap();
    assert_eq!(pairs.records.len(), 2);
    assert_eq!(
        pairs.records[1].rssi.values,
        vec![-80, -80, DEFAULT_NOT_HEARD, -80, -81, DEFAULT_NOT_HEARD]
    );
    let out = tmp.path().join("q");
    pairs.write(&out).unwrap();
    assert_eq!(Dataset::read(&out).unwrap(), pairs);
}

/// The error message of importing `root`'s month 02 training sets.
fn error(root: &Path) -> String {
    import(root, &opts(Split::Train, 1))
        .unwrap_err()
        .to_string()
}

#[test]
fn bad_files_are_refused_naming_the_file_and_line() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path();
    sample(root);
    let dir = root.join("db/02");

    // Wrong column count in the second row of an RSS file.
    fs::write(dir.join("trn02rss.csv"), "-42,100,-72\n100,-51\n").unwrap();
    let e = error(root);
    assert!(e.contains("trn02rss.csv: line 2: 2 values where"), "{e}");

    // A non-number.
    fs::write(dir.join("trn02rss.csv"), "-42,100,-72\n100,abc,-61\n").unwrap();
    let e = error(root);
    assert!(
        e.contains("trn02rss.csv: line 2: column 2: \"abc\" is not a whole number"),
        "{e}"
    );

    // A coordinate that is not a number, and a bad time stamp.
    sample(root);
    fs::write(
        dir.join("trn01crd.csv"),
        "1.5,2,3\n1.5,2,3\n4,x,3\n1.5,2,5\n9,9,0\n",
    )
    .unwrap();
    let e = error(root);
    assert!(
        e.contains("trn01crd.csv: line 3: y \"x\" is not a number"),
        "{e}"
    );
    sample(root);
    fs::write(dir.join("trn02tms.csv"), "20160702120000000\n2016070212\n").unwrap();
    let e = error(root);
    assert!(
        e.contains("trn02tms.csv: line 2: time stamp \"2016070212\""),
        "{e}"
    );

    // Row counts that disagree.
    sample(root);
    fs::write(dir.join("trn02crd.csv"), "1.5,2,3\n").unwrap();
    let e = error(root);
    assert!(e.contains("trn02crd.csv: has 1 rows where"), "{e}");

    // A missing companion file, a missing month.
    sample(root);
    fs::remove_file(dir.join("trn01tms.csv")).unwrap();
    let e = error(root);
    assert!(e.contains("trn01tms.csv: is missing"), "{e}");
    let e = import(
        root,
        &UjiOptions {
            month: 7,
            ..opts(Split::Train, 1)
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("db/07") && e.contains("no month"), "{e}");
    let e = import(&root.join("elsewhere"), &opts(Split::Train, 1))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("elsewhere: is not the UJI long-term data folder"),
        "{e}"
    );

    // A month without test sets.
    sample(root);
    fs::remove_file(dir.join("tst01rss.csv")).unwrap();
    let e = import(root, &opts(Split::Test, 1)).unwrap_err().to_string();
    assert!(e.contains("holds no tstNNrss.csv set"), "{e}");
}
