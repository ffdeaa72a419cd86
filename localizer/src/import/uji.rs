//! The UJI long-term WiFi fingerprinting data (Mendoza-Silva et al., Data 2018, 3, 3; the
//! folder's README.md) as wivi datasets, WiFi only.
//!
//! Layout: `db/MM/` is month MM; a set is `trnNN*.csv` (training) or `tstNN*.csv` (test), one
//! row per scan across `rss` (one column per AP, dBm, `100` = not detected), `crd` (x, y in
//! metres, floor) and `tms` (`yyyymmddHHMMSSmmm`). `ids` files are not needed and not read.
//!
//! - `train` → a survey dataset: one cell per distinct (x, y, floor) of the month's training
//!   sets (the reference points; `area` = the floor), one record per cell holding all its
//!   scans in time order.
//! - `test` → a query dataset over the same cells (the month's reference points, so that a
//!   model and the data agree on N): one record per `scans_per_query` consecutive scans of one
//!   test point in one set. The default is M = 1, one query per scan, because the README's
//!   reference k-NN figure is over single scans (3,120 a month) and a phone user localizes
//!   from one scan; a point's run of scans is 6 or 12 long, so M above 6 would drop points.
//!   Leftover scans of a run fewer than M are dropped. A query's cell is the reference point
//!   nearest it on its floor, which carries the query's true floor.
//!
//! Scans labelled with a floor other than the library's 3 and 5 (README) are skipped and
//! counted in the manifest's notes: month 01's `trn14crd.csv` labels its first 6 scans
//! floor 0 at (12.91, 16.70), where their RSSI matches the floor-3 points near (8.5, 29.2) —
//! a labelling error of the source.

use super::{import_error, ImportError};
use crate::dataset::{
    Cell, Dataset, DatasetKind, Frame, Manifest, Pose, Provenance, Record, RssiMatrix,
    DEFAULT_NOT_HEARD, MAX_RSSI_DBM, MIN_RSSI_DBM, SCHEMA_VERSION,
};
use std::collections::BTreeMap;
use std::path::Path;

/// RSSI value of the UJI files for "AP not detected" (README).
pub const UJI_NOT_DETECTED: i32 = 100;
/// The floors of the UJI library that the data covers (README: "two floors (3 and 5)").
pub const LIBRARY_FLOORS: [i32; 2] = [3, 5];
/// Time origin of imported datasets: 2016-06-01 00:00, the start of month 01 (June 2016,
/// README), as (year, month, day).
pub const EPOCH_DATE: (i64, i64, i64) = (2016, 6, 1);
/// The largest CSV file read: the published files are at most 2 MB (`tst04rss.csv`); a
/// thousand times that is not a UJI file.
const MAX_CSV_BYTES: u64 = 2 << 30;

/// Which sets of a month to import.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Split {
    /// The training sets (`trnNN`): a survey dataset.
    Train,
    /// The test sets (`tstNN`): a query dataset.
    Test,
}

impl Split {
    fn prefix(self) -> &'static str {
        match self {
            Split::Train => "trn",
            Split::Test => "tst",
        }
    }
}

/// What to import.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UjiOptions {
    /// Month, 1-based (01 = June 2016).
    pub month: u32,
    /// Training or test sets.
    pub split: Split,
    /// Consecutive scans of one test point per query (test split only); at least 1.
    pub scans_per_query: usize,
}

/// One scan of a set.
#[derive(Debug, Clone)]
struct Scan {
    rssi: Vec<i16>,
    x_m: f64,
    y_m: f64,
    floor: i32,
    t_s: f64,
}

/// The scans of one set, in file order, and where they come from.
#[derive(Debug)]
struct Set {
    name: String,
    scans: Vec<Scan>,
    skipped: usize,
}

/// Imports month `opts.month` of the UJI folder `root` (the one holding `db/`).
pub fn import(root: &Path, opts: &UjiOptions) -> Result<Dataset, ImportError> {
    if !root.join("db").is_dir() {
        return Err(import_error(
            root,
            None,
            "is not the UJI long-term data folder: it has no db/ directory",
        ));
    }
    let dir = root.join("db").join(format!("{:02}", opts.month));
    if !dir.is_dir() {
        return Err(import_error(
            &dir,
            None,
            "is not a directory: no month of that number under db/",
        ));
    }
    if opts.scans_per_query == 0 {
        return Err(import_error(
            &dir,
            None,
            "scans per query must be at least 1",
        ));
    }
    let mut k = None;
    let train = read_sets(&dir, Split::Train, &mut k)?;
    let test = match opts.split {
        Split::Train => Vec::new(),
        Split::Test => read_sets(&dir, Split::Test, &mut k)?,
    };
    let k = k.unwrap_or(0);
    let cells = reference_points(&train);
    let used = match opts.split {
        Split::Train => &train,
        Split::Test => &test,
    };
    let records = match opts.split {
        Split::Train => survey_records(&train, &cells, k),
        Split::Test => query_records(&test, &cells, k, opts.scans_per_query),
    };
    let skipped: Vec<String> = used
        .iter()
        .filter(|s| s.skipped > 0)
        .map(|s| {
            format!(
                "{} scans of {} labelled with a floor other than 3 or 5",
                s.skipped, s.name
            )
        })
        .collect();
    let scans: usize = used.iter().map(|s| s.scans.len()).sum();
    let mut notes = format!(
        "UJI long-term WiFi fingerprinting data (Mendoza-Silva et al., Data 2018, 3, 3), month {:02}, \
         {} {} sets, {scans} scans; cells: the {} reference points of the month's training sets",
        opts.month,
        used.len(),
        opts.split.prefix(),
        cells.len()
    );
    if opts.split == Split::Test {
        notes.push_str(&format!(
            "; one query per {} consecutive scan(s) of a test point",
            opts.scans_per_query
        ));
    }
    if !skipped.is_empty() {
        notes.push_str(&format!("; skipped {}", skipped.join(", ")));
    }
    let manifest = Manifest {
        schema_version: SCHEMA_VERSION,
        kind: match opts.split {
            Split::Train => DatasetKind::Survey,
            Split::Test => DatasetKind::Query,
        },
        aps: (1..=k).map(|j| format!("WAP{j:03}")).collect(),
        not_heard: DEFAULT_NOT_HEARD,
        image: None,
        cells: cells.iter().map(|c| c.cell.clone()).collect(),
        frame: Frame {
            name: "uji-library".into(),
            units: "m".into(),
            description: "the UJI library frame of the crd files: x, y in metres; floors 3 \
                          and 5 share it (a cell's area is its floor)"
                .into(),
        },
        provenance: Provenance {
            source: "uji-longterm".into(),
            scenario: "uji-longterm".into(),
            day: format!("{:02}", opts.month),
            seed: None,
            wivi_version: env!("CARGO_PKG_VERSION").into(),
            notes,
        },
        records: records.len(),
    };
    Ok(Dataset { manifest, records })
}

/// A reference point: its cell and its floor.
#[derive(Debug, Clone)]
struct RefPoint {
    cell: Cell,
    floor: i32,
}

/// The distinct (x, y, floor) of `sets`, ordered by floor, x, y.
fn reference_points(sets: &[Set]) -> Vec<RefPoint> {
    let mut keys: Vec<(i32, f64, f64)> = Vec::new();
    for s in sets.iter().flat_map(|s| &s.scans) {
        let key = (s.floor, s.x_m, s.y_m);
        if !keys.contains(&key) {
            keys.push(key);
        }
    }
    keys.sort_by(|a, b| {
        a.0.cmp(&b.0)
            .then(a.1.total_cmp(&b.1))
            .then(a.2.total_cmp(&b.2))
    });
    let mut ids = std::collections::HashSet::new();
    keys.iter()
        .enumerate()
        .map(|(i, &(floor, x_m, y_m))| {
            let mut id = format!("f{floor}_x{x_m:.2}_y{y_m:.2}");
            if !ids.insert(id.clone()) {
                id = format!("{id}_{i}");
                ids.insert(id.clone());
            }
            RefPoint {
                cell: Cell {
                    id,
                    x_m,
                    y_m,
                    area: Some(floor.to_string()),
                },
                floor,
            }
        })
        .collect()
}

/// The reference point nearest (x, y) on `floor`.
fn nearest_on_floor(cells: &[RefPoint], x_m: f64, y_m: f64, floor: i32) -> Option<usize> {
    (0..cells.len())
        .filter(|&i| cells[i].floor == floor)
        .min_by(|&a, &b| {
            let d = |i: usize| (cells[i].cell.x_m - x_m).hypot(cells[i].cell.y_m - y_m);
            d(a).total_cmp(&d(b))
        })
}

fn record(id: usize, cell: Option<usize>, scans: &[&Scan], k: usize) -> Record {
    let mut scans = scans.to_vec();
    scans.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
    Record {
        id,
        cell,
        pose: Pose {
            x_m: scans[0].x_m,
            y_m: scans[0].y_m,
            // The phone's heading is not in the data.
            yaw_rad: 0.0,
            t_s: scans[0].t_s,
        },
        rssi: RssiMatrix {
            rows: scans.len(),
            k,
            values: scans.iter().flat_map(|s| s.rssi.iter().copied()).collect(),
        },
        scan_t_s: scans.iter().map(|s| s.t_s).collect(),
        photos: None,
        photo_yaw_rad: Vec::new(),
        photo_t_s: Vec::new(),
    }
}

/// One record per reference point with all its scans, in time order.
fn survey_records(sets: &[Set], cells: &[RefPoint], k: usize) -> Vec<Record> {
    let mut by_cell: BTreeMap<usize, Vec<&Scan>> = BTreeMap::new();
    for s in sets.iter().flat_map(|s| &s.scans) {
        let c = cells
            .iter()
            .position(|c| c.floor == s.floor && c.cell.x_m == s.x_m && c.cell.y_m == s.y_m)
            .expect("every training scan's point is a reference point");
        by_cell.entry(c).or_default().push(s);
    }
    by_cell
        .into_iter()
        .enumerate()
        .map(|(id, (c, scans))| record(id, Some(c), &scans, k))
        .collect()
}

/// One record per `m` consecutive scans of one test point in one set.
fn query_records(sets: &[Set], cells: &[RefPoint], k: usize, m: usize) -> Vec<Record> {
    let mut out = Vec::new();
    for set in sets {
        let mut start = 0;
        while start < set.scans.len() {
            let a = &set.scans[start];
            let same = |s: &Scan| s.floor == a.floor && s.x_m == a.x_m && s.y_m == a.y_m;
            let len = set.scans[start..].iter().take_while(|s| same(s)).count();
            let cell = nearest_on_floor(cells, a.x_m, a.y_m, a.floor);
            for chunk in set.scans[start..start + len].chunks_exact(m) {
                let scans: Vec<&Scan> = chunk.iter().collect();
                out.push(record(out.len(), cell, &scans, k));
            }
            start += len;
        }
    }
    out
}

/// The sets `prefixNN` of `dir`, NN = 01..=99 in order; `k` is set from the first RSS row read
/// and checked against every later one.
fn read_sets(dir: &Path, split: Split, k: &mut Option<usize>) -> Result<Vec<Set>, ImportError> {
    let mut sets = Vec::new();
    for nn in 1..=99 {
        let name = format!("{}{nn:02}", split.prefix());
        if dir.join(format!("{name}rss.csv")).exists() {
            sets.push(read_set(dir, &name, k)?);
        }
    }
    if sets.is_empty() {
        return Err(import_error(
            dir,
            None,
            format!("holds no {}NNrss.csv set", split.prefix()),
        ));
    }
    Ok(sets)
}

fn read_set(dir: &Path, name: &str, k: &mut Option<usize>) -> Result<Set, ImportError> {
    let path = |part: &str| dir.join(format!("{name}{part}.csv"));
    let (rss_path, crd_path, tms_path) = (path("rss"), path("crd"), path("tms"));
    let rss = read_rows(&rss_path, None)?;
    let crd = read_rows(&crd_path, Some(3))?;
    let tms = read_rows(&tms_path, Some(1))?;
    for (p, rows) in [(&crd_path, &crd), (&tms_path, &tms)] {
        if rows.len() != rss.len() {
            return Err(import_error(
                p,
                None,
                format!(
                    "has {} rows where {} has {}",
                    rows.len(),
                    rss_path.display(),
                    rss.len()
                ),
            ));
        }
    }
    let mut scans = Vec::with_capacity(rss.len());
    let mut skipped = 0;
    for (i, ((r, c), t)) in rss.iter().zip(&crd).zip(&tms).enumerate() {
        let line = Some(i + 1);
        let want = *k.get_or_insert(r.len());
        if r.len() != want {
            return Err(import_error(
                &rss_path,
                line,
                format!(
                    "{} values where the first RSS row read has {want} (one per AP)",
                    r.len()
                ),
            ));
        }
        let rssi = r
            .iter()
            .enumerate()
            .map(|(j, v)| {
                rssi_value(v)
                    .map_err(|m| import_error(&rss_path, line, format!("column {}: {m}", j + 1)))
            })
            .collect::<Result<Vec<i16>, _>>()?;
        let num = |v: &str, what: &str| -> Result<f64, ImportError> {
            v.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    import_error(&crd_path, line, format!("{what} \"{v}\" is not a number"))
                })
        };
        let x_m = num(&c[0], "x")?;
        let y_m = num(&c[1], "y")?;
        let floor = num(&c[2], "floor")?;
        if floor.fract() != 0.0 {
            return Err(import_error(
                &crd_path,
                line,
                format!("floor \"{}\" is not a whole number", c[2]),
            ));
        }
        let t_s = timestamp_s(&t[0]).map_err(|m| import_error(&tms_path, line, m))?;
        let floor = floor as i32;
        if !LIBRARY_FLOORS.contains(&floor) {
            skipped += 1;
            continue;
        }
        scans.push(Scan {
            rssi,
            x_m,
            y_m,
            floor,
            t_s,
        });
    }
    Ok(Set {
        name: format!(
            "{}/{name}",
            dir.file_name()
                .map_or(String::new(), |d| d.to_string_lossy().into_owned())
        ),
        scans,
        skipped,
    })
}

/// The rows of a CSV file as fields; `columns` checked when given.
fn read_rows(path: &Path, columns: Option<usize>) -> Result<Vec<Vec<String>>, ImportError> {
    if !path.exists() {
        return Err(import_error(path, None, "is missing"));
    }
    let text =
        crate::io::read_text(path, MAX_CSV_BYTES).map_err(|m| import_error(path, None, m))?;
    let mut rows = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line_no = Some(i + 1);
        if line.trim().is_empty() {
            return Err(import_error(path, line_no, "is empty"));
        }
        let fields: Vec<String> = line.split(',').map(|f| f.trim().to_string()).collect();
        if let Some(n) = columns {
            if fields.len() != n {
                return Err(import_error(
                    path,
                    line_no,
                    format!("{} values where {n} are expected", fields.len()),
                ));
            }
        }
        rows.push(fields);
    }
    if rows.is_empty() {
        return Err(import_error(path, None, "holds no rows"));
    }
    Ok(rows)
}

/// A UJI RSSI field: `100` → not heard; otherwise an integer in the dataset's dBm range.
fn rssi_value(v: &str) -> Result<i16, String> {
    let n: i32 = v
        .parse()
        .map_err(|_| format!("\"{v}\" is not a whole number"))?;
    if n == UJI_NOT_DETECTED {
        return Ok(DEFAULT_NOT_HEARD);
    }
    if !(MIN_RSSI_DBM as i32..=MAX_RSSI_DBM as i32).contains(&n) {
        return Err(format!(
            "{n} is neither {UJI_NOT_DETECTED} (not detected) nor an RSSI in [{MIN_RSSI_DBM}, {MAX_RSSI_DBM}] dBm"
        ));
    }
    Ok(n as i16)
}

/// Seconds from [`EPOCH_DATE`] to a `yyyymmddHHMMSSmmm` time stamp.
fn timestamp_s(v: &str) -> Result<f64, String> {
    let bad = || format!("time stamp \"{v}\" is not yyyymmddHHMMSSmmm");
    if v.len() != 17 || !v.bytes().all(|b| b.is_ascii_digit()) {
        return Err(bad());
    }
    let f = |a: usize, b: usize| v[a..b].parse::<i64>().map_err(|_| bad());
    let (y, mo, d, h, mi, s, ms) = (
        f(0, 4)?,
        f(4, 6)?,
        f(6, 8)?,
        f(8, 10)?,
        f(10, 12)?,
        f(12, 14)?,
        f(14, 17)?,
    );
    if !(1..=12).contains(&mo) || !(1..=31).contains(&d) || h > 23 || mi > 59 || s > 60 {
        return Err(bad());
    }
    let (ey, em, ed) = EPOCH_DATE;
    let days = days_from_civil(y, mo, d) - days_from_civil(ey, em, ed);
    Ok((days * 86_400 + h * 3600 + mi * 60 + s) as f64 + ms as f64 / 1000.0)
}

/// Days from 1970-01-01 to a proleptic Gregorian date (H. Hinnant's `days_from_civil`).
fn days_from_civil(y: i64, m: i64, d: i64) -> i64 {
    let y = if m <= 2 { y - 1 } else { y };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let mp = (m + 9) % 12;
    let doy = (153 * mp + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_stamps_count_seconds_from_june_2016() {
        assert_eq!(days_from_civil(1970, 1, 1), 0);
        assert_eq!(days_from_civil(2016, 6, 1), 16_953);
        assert_eq!(timestamp_s("20160601000000000").unwrap(), 0.0);
        // 2 June 15:52:17.232 → 1 day, 15 h 52 min 17.232 s.
        let t = timestamp_s("20160602155217232").unwrap();
        assert!((t - (86_400.0 + 15.0 * 3600.0 + 52.0 * 60.0 + 17.232)).abs() < 1e-9);
        assert!(timestamp_s("2016060215521723").is_err());
        assert!(timestamp_s("20161302155217232").is_err());
    }

    #[test]
    fn rssi_fields_map_100_to_not_heard() {
        assert_eq!(rssi_value("100"), Ok(DEFAULT_NOT_HEARD));
        assert_eq!(rssi_value("-87"), Ok(-87));
        assert!(rssi_value("-87.5")
            .unwrap_err()
            .contains("not a whole number"));
        assert!(rssi_value("12").unwrap_err().contains("neither 100"));
    }
}
