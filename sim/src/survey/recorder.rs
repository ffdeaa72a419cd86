//! The recorder: turns a day of a scenario into a dataset. It drives the protocol (the
//! robot's motion is replayed in full on every run: it is cheap and fixes every instant),
//! then reads the sensors for each record still missing and writes it. The radio, the people
//! and the camera are pure functions of their instants, so a run resumed after an
//! interruption writes the same bytes as one that never stopped.
//!
//! Three threads share the work: the caller's renders the photos, one computes the scans,
//! one assembles, encodes and writes the records in order.

use super::inputs::{check_recording, SCENARIO_COPY, SCENE_COPY};
use super::sensors::{render_shots, DaySensors};
use super::{explain_run_error, plan_survey, plan_test, RecordPlan, RunError, RunPlan};
use crate::camera::Camera;
use crate::people::Crowd;
use crate::radio::{RadioSeeds, RadioSim};
use crate::scenario::{Day, Scenario, Seeds};
use crate::scene::Scene;
use crate::seeds::{indexed_seed, rng, sub_seed};
use crate::world::World;
use rand::Rng;
use rand_distr::StandardNormal;
use std::path::Path;
use std::sync::mpsc::sync_channel;
use wivi_dataset::io::write_atomic;
use wivi_dataset::{
    Cell, DatasetKind, DatasetWriter, Frame, ImageSpec, Manifest, Photos, Pose, Provenance, Record,
    RssiMatrix, DEFAULT_NOT_HEARD, SCHEMA_VERSION,
};

/// How far a run has got.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Records written, those of an earlier interrupted run included.
    pub done: usize,
    /// Records the run writes in all.
    pub total: usize,
    /// Records an earlier run had written (this run skipped them).
    pub resumed: usize,
}

/// What a finished run did.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    /// Survey or query.
    pub kind: DatasetKind,
    /// The day's name.
    pub day: String,
    /// Records in the dataset.
    pub records: usize,
    /// Records found written by an earlier run.
    pub resumed: usize,
    /// K, logical APs the card could hear that day.
    pub k: usize,
    /// Distance the robot drove, in metres.
    pub driven_m: f64,
    /// Robot time from the day's start to the run's end, in seconds.
    pub robot_time_s: f64,
}

/// Records the survey of `scenario` (its survey day) into the dataset directory `out`,
/// resuming an interrupted run there.
pub fn record_survey(
    scenario: &Scenario,
    out: &Path,
    progress: &mut (dyn FnMut(Progress) + Send),
) -> Result<RunSummary, RunError> {
    let day = scenario.survey_day().clone();
    let s = &scenario.file.survey;
    record_day(
        scenario,
        &day,
        DatasetKind::Survey,
        s.photos_per_point > 0,
        out,
        progress,
    )
}

/// Records the test run of `scenario` on the day named `day` into `out` (a query dataset
/// whose cells are the survey's), resuming an interrupted run there.
pub fn record_test(
    scenario: &Scenario,
    day: &str,
    out: &Path,
    progress: &mut (dyn FnMut(Progress) + Send),
) -> Result<RunSummary, RunError> {
    let day = scenario.day(day)?.clone();
    let photos = scenario.file.test.photos_per_request > 0;
    record_day(scenario, &day, DatasetKind::Query, photos, out, progress)
}

fn record_day(
    scenario: &Scenario,
    day: &Day,
    kind: DatasetKind,
    photos: bool,
    out: &Path,
    progress: &mut (dyn FnMut(Progress) + Send),
) -> Result<RunSummary, RunError> {
    let scene = scenario.day_scene(day)?;
    let mut world = World::new(&scene);
    let cells = scenario.cells();
    let plan = match kind {
        DatasetKind::Survey => plan_survey(scenario, &scene, &mut world),
        DatasetKind::Query => plan_test(scenario, day, &scene, &mut world, &cells),
    }
    .map_err(|e| explain_run_error(scenario, day, kind == DatasetKind::Survey, e))?;
    let robot = &scenario.file.robot;
    let manifest = manifest(
        scenario,
        day,
        &scene,
        kind,
        cells,
        photos,
        plan.records.len(),
    );
    let mut writer = DatasetWriter::create(out, manifest)?;
    // Records of an interrupted run are kept only for the same recording: an edited
    // scenario (`scans_per_point`) or scene (an AP's power) would mix two in one dataset.
    if writer.done() > 0 {
        check_recording(out, scenario, &day.name, kind == DatasetKind::Survey)?;
    }
    for (name, text) in [
        (SCENARIO_COPY, &scenario.source),
        (SCENE_COPY, &scenario.scene_source),
    ] {
        let p = out.join(name);
        write_atomic(&p, text.as_bytes()).map_err(|e| {
            wivi_dataset::DatasetError::new(&p, "", format!("cannot write ({e})")).with_source(e)
        })?;
    }
    let resumed = writer.done();
    let t0 = day.start_s().unwrap_or(0.0);
    let summary = RunSummary {
        kind,
        day: day.name.clone(),
        records: plan.records.len(),
        resumed,
        k: scene.logical_aps().len(),
        driven_m: plan.driven_m,
        robot_time_s: plan.end_s - t0,
    };
    if resumed < plan.records.len() {
        let seeds = scenario.seeds;
        let radio = RadioSim::new(
            &scene,
            &world,
            &robot.wifi,
            RadioSeeds {
                environment: seeds.radio_environment,
                measurement: Seeds::for_day(seeds.radio_measurement, &day.name),
            },
            day.day,
        )?
        .with_not_heard(writer.manifest().not_heard);
        let anchor = scenario.survey_points()[0].at;
        let crowd = Crowd::new(
            &scene,
            &world,
            &day.people,
            Seeds::for_day(seeds.people, &day.name),
            t0,
            anchor,
        )
        .map_err(|e| RunError::agent(format!("people of day \"{}\"", day.name), e))?;
        let sensors = DaySensors {
            world: &world,
            radio,
            crowd,
            robot: robot.clone(),
            light: day.light,
            frame_seed: Seeds::for_day(seeds.camera, &day.name),
        };
        let camera = if photos {
            Some(Camera::new(&scene, robot.camera)?)
        } else {
            None
        };
        let noise_seed = sub_seed(Seeds::for_day(seeds.pose_noise, &day.name), kind_name(kind));
        writer = run(&plan, &sensors, camera, writer, noise_seed, progress)?;
    } else {
        progress(Progress {
            done: resumed,
            total: plan.records.len(),
            resumed,
        });
    }
    writer.finish()?;
    Ok(summary)
}

fn kind_name(kind: DatasetKind) -> &'static str {
    match kind {
        DatasetKind::Survey => "survey",
        DatasetKind::Query => "query",
    }
}

/// Senses and writes every record from `writer.done()` on, on three threads.
fn run(
    plan: &RunPlan,
    sensors: &DaySensors,
    mut camera: Option<Camera>,
    mut writer: DatasetWriter,
    noise_seed: u64,
    progress: &mut (dyn FnMut(Progress) + Send),
) -> Result<DatasetWriter, RunError> {
    let records = &plan.records;
    let first = writer.done();
    let total = records.len();
    let k = sensors.k();
    let spec = writer.manifest().image;
    let robot = &sensors.robot;
    std::thread::scope(|s| {
        let (scan_tx, scan_rx) = sync_channel::<Vec<i16>>(4);
        let (record_tx, record_rx) = sync_channel::<Record>(2);
        s.spawn(move || {
            for p in &records[first..] {
                if scan_tx.send(sensors.rssi(p)).is_err() {
                    break;
                }
            }
        });
        let writing = s.spawn(move || -> Result<DatasetWriter, RunError> {
            for r in record_rx {
                writer.write(&r)?;
                progress(Progress {
                    done: r.id + 1,
                    total,
                    resumed: first,
                });
            }
            Ok(writer)
        });
        let mut sensing = || -> Result<(), RunError> {
            let batch = camera.as_ref().map_or(1, |c| c.batch_capacity() as usize);
            for chunk in render_chunks(records, batch) {
                if chunk.end <= first {
                    continue;
                }
                // The whole chunk is rendered even when it starts before the first missing
                // record, so that what each render call holds (views, their order, the people
                // groups) never depends on where a run starts: a resumed run makes exactly the
                // calls an uninterrupted one made.
                let (shots, pixels) = match camera.as_mut() {
                    Some(cam) => {
                        let shots: Vec<_> = records[chunk.clone()]
                            .iter()
                            .map(|p| sensors.shots(p))
                            .collect();
                        let pixels = render_shots(cam, sensors, &shots)?;
                        (shots, pixels)
                    }
                    None => (vec![Vec::new(); chunk.len()], Vec::new()),
                };
                let mut offset = 0;
                for (j, p) in records[chunk.clone()].iter().enumerate() {
                    let id = chunk.start + j;
                    let n = shots[j].len();
                    let from = offset;
                    offset += n;
                    if id < first {
                        continue;
                    }
                    let Ok(rssi) = scan_rx.recv() else {
                        return Ok(());
                    };
                    let ph = spec.map(|sp| {
                        let per = (sp.width * sp.height * 3) as usize;
                        Photos {
                            count: n,
                            width: sp.width,
                            height: sp.height,
                            pixels: pixels[from * per..(from + n) * per].to_vec(),
                        }
                    });
                    let record = assemble(id, p, rssi, k, ph, robot, noise_seed);
                    if record_tx.send(record).is_err() {
                        return Ok(());
                    }
                }
            }
            Ok(())
        };
        let sensed = sensing();
        drop(record_tx);
        drop(scan_rx);
        let written = writing.join().map_err(|_| panic_error())?;
        sensed?;
        written
    })
}

/// The records rendered together: consecutive runs of records from the first, as many as
/// fill one submit of `batch` photos (at least one record each).
fn render_chunks(records: &[RecordPlan], batch: usize) -> Vec<std::ops::Range<usize>> {
    let mut out = Vec::new();
    let mut start = 0;
    while start < records.len() {
        let mut end = start + 1;
        let mut views = records[start].photos.len();
        while end < records.len() && views + records[end].photos.len() <= batch {
            views += records[end].photos.len();
            end += 1;
        }
        out.push(start..end);
        start = end;
    }
    out
}

fn panic_error() -> RunError {
    RunError::File(wivi_dataset::DatasetError::new(
        Path::new("."),
        "",
        "the writer thread stopped unexpectedly",
    ))
}

/// One record from its plan and its sensor readings, with the ground truth's error drawn for
/// record `id`.
fn assemble(
    id: usize,
    p: &RecordPlan,
    rssi: Vec<i16>,
    k: usize,
    photos: Option<Photos>,
    robot: &crate::agent::RobotParams,
    noise_seed: u64,
) -> Record {
    let mut r = rng(indexed_seed(noise_seed, id as u64));
    let mut draw = |sd: f64| -> f64 {
        let z: f64 = r.sample(StandardNormal);
        sd * z
    };
    let (dx, dy, dyaw) = (
        draw(robot.pose_noise_m),
        draw(robot.pose_noise_m),
        draw(robot.pose_noise_deg.to_radians()),
    );
    Record {
        id,
        cell: p.cell,
        pose: Pose {
            x_m: p.at[0] as f64 + dx,
            y_m: p.at[1] as f64 + dy,
            yaw_rad: crate::agent::wrap_angle(p.yaw_rad + dyaw),
            t_s: p.t_s,
        },
        rssi: RssiMatrix {
            rows: p.scans.len(),
            k,
            values: rssi,
        },
        scan_t_s: p.scans.iter().map(|s| s.t_s).collect(),
        photos: photos.filter(|ph| ph.count > 0),
        photo_yaw_rad: p
            .photos
            .iter()
            .map(|s| crate::agent::wrap_angle(s.yaw_rad + dyaw))
            .collect(),
        photo_t_s: p.photos.iter().map(|s| s.t_s).collect(),
    }
}

fn manifest(
    scenario: &Scenario,
    day: &Day,
    scene: &Scene,
    kind: DatasetKind,
    cells: Vec<Cell>,
    photos: bool,
    records: usize,
) -> Manifest {
    let size = scenario.file.robot.camera.size_px;
    Manifest {
        schema_version: SCHEMA_VERSION,
        kind,
        aps: scene.logical_aps().into_iter().map(|l| l.bssid).collect(),
        not_heard: DEFAULT_NOT_HEARD,
        image: photos.then_some(ImageSpec {
            width: size,
            height: size,
            channels: 3,
        }),
        cells,
        frame: Frame {
            name: "scene".into(),
            units: "m".into(),
            description: format!(
                "the scene \"{}\": origin at the floor's south-west corner, x east, y north",
                scenario.scene.name
            ),
        },
        provenance: Provenance {
            source: "wivi-sim".into(),
            scenario: scenario.file.name.clone(),
            day: day.name.clone(),
            seed: Some(scenario.seeds.master),
            wivi_version: env!("CARGO_PKG_VERSION").into(),
            notes: format!(
                "{} records; day {} of the experiment, {} start, light {}, {} people",
                records,
                day.day,
                day.start_time,
                day.light.name(),
                day.people.count
            ),
        },
        records: 0,
    }
}
