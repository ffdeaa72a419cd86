//! Small synthetic datasets for the tests of the localizer and the command line (and the
//! `synthetic_survey` example): cells with distinct RSSI means plus noise, and photos with
//! distinct colour patterns. Same [`Synth`], same bytes.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::TAU;
use wivi_dataset::*;

/// What to generate.
#[derive(Clone, Copy)]
pub struct Synth {
    /// Cells (reference points), 2 m apart on a line.
    pub cells: usize,
    /// Access points.
    pub k: usize,
    /// Scans per record.
    pub scans: usize,
    /// Photos per record (0: WiFi-only dataset).
    pub photos: usize,
    /// Photo side, in pixels.
    pub side: u32,
    /// Records per cell.
    pub per_cell: usize,
    /// RSSI noise, ± dB (uniform).
    pub noise_db: i16,
    /// Survey or query.
    pub kind: DatasetKind,
    /// Seed of the noise, the photos' headings and the provenance.
    pub seed: u64,
}

impl Default for Synth {
    fn default() -> Self {
        Synth {
            cells: 4,
            k: 20,
            scans: 40,
            photos: 0,
            side: 16,
            per_cell: 1,
            noise_db: 3,
            kind: DatasetKind::Survey,
            seed: 1,
        }
    }
}

/// AP `j`'s mean RSSI at cell `c`, in dBm, or `None` where it is not heard there.
pub fn mean_dbm(c: usize, j: usize) -> Option<i16> {
    let h = (c * 7919 + j * 104729 + 13) % 97;
    if h < 20 {
        None
    } else {
        Some(-35 - (h as i16 * 55) / 97)
    }
}

/// AP `j`'s identifier, a locally administered MAC address.
pub fn ap_id(j: usize) -> String {
    format!("02:00:00:00:{:02x}:{:02x}", j / 256, j % 256)
}

/// The manifest of a dataset of `s` with `records` records.
pub fn manifest(s: &Synth, records: usize) -> Manifest {
    Manifest {
        schema_version: SCHEMA_VERSION,
        kind: s.kind,
        aps: (0..s.k).map(ap_id).collect(),
        not_heard: DEFAULT_NOT_HEARD,
        image: (s.photos > 0).then_some(ImageSpec {
            width: s.side,
            height: s.side,
            channels: 3,
        }),
        cells: (0..s.cells)
            .map(|i| Cell {
                id: format!("P{i:03}"),
                x_m: 2.0 * i as f64,
                y_m: 1.0,
                area: None,
            })
            .collect(),
        frame: Frame {
            name: "scene".into(),
            units: "m".into(),
            description: "synthetic".into(),
        },
        provenance: Provenance {
            source: "test".into(),
            wivi_version: "0".into(),
            seed: Some(s.seed),
            ..Default::default()
        },
        records,
    }
}

/// A photo of `side`² pixels at cell `c` looking at heading `yaw`: the cell's colour in the
/// upper half, a stripe pattern that turns with the heading in the lower half, noise.
fn photo(c: usize, yaw: f64, side: u32, rng: &mut ChaCha8Rng, out: &mut Vec<u8>) {
    let base = [(c * 83) % 256, (c * 151 + 60) % 256, (c * 211 + 120) % 256];
    for y in 0..side {
        for x in 0..side {
            for (ch, b) in base.iter().enumerate() {
                let v = if y < side / 2 {
                    *b as f64
                } else {
                    let phase = (x as f64 / side as f64 + yaw / TAU + ch as f64 / 3.0) * TAU;
                    128.0 + 100.0 * phase.sin()
                };
                let n: f64 = rng.random_range(-12.0..12.0);
                out.push((v + n).clamp(0.0, 255.0) as u8);
            }
        }
    }
}

/// The dataset `s` describes: `per_cell` records per cell, record `id` at cell `id % cells`.
pub fn dataset(s: &Synth) -> Dataset {
    let mut rng = ChaCha8Rng::seed_from_u64(s.seed);
    let n = s.cells * s.per_cell;
    let records = (0..n)
        .map(|id| {
            let c = id % s.cells;
            let mut values = Vec::with_capacity(s.scans * s.k);
            for _ in 0..s.scans {
                for j in 0..s.k {
                    values.push(match mean_dbm(c, j) {
                        None => DEFAULT_NOT_HEARD,
                        Some(m) => {
                            let v = m + rng.random_range(-s.noise_db..=s.noise_db);
                            // Weak APs drop out now and then.
                            if v < -85 && rng.random_bool(0.3) {
                                DEFAULT_NOT_HEARD
                            } else {
                                v.min(0)
                            }
                        }
                    });
                }
            }
            let start: f64 = rng.random_range(0.0..TAU);
            let yaws: Vec<f64> = (0..s.photos)
                .map(|p| start + TAU * p as f64 / s.photos as f64)
                .collect();
            let photos = (s.photos > 0).then(|| {
                let mut pixels = Vec::new();
                for &y in &yaws {
                    photo(c, y, s.side, &mut rng, &mut pixels);
                }
                Photos {
                    count: s.photos,
                    width: s.side,
                    height: s.side,
                    pixels,
                }
            });
            Record {
                id,
                cell: Some(c),
                pose: Pose {
                    x_m: 2.0 * c as f64,
                    y_m: 1.0,
                    yaw_rad: 0.0,
                    t_s: 100.0 * id as f64,
                },
                rssi: RssiMatrix {
                    rows: s.scans,
                    k: s.k,
                    values,
                },
                scan_t_s: (0..s.scans).map(|i| 100.0 * id as f64 + i as f64).collect(),
                photos,
                photo_t_s: (0..s.photos)
                    .map(|i| 100.0 * id as f64 + i as f64)
                    .collect(),
                photo_yaw_rad: yaws,
            }
        })
        .collect();
    Dataset {
        manifest: manifest(s, n),
        records,
    }
}
