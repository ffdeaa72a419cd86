//! `wivi bench radio`: how fast the radio model reads RSSI once a point's geometry is cached.

use crate::bench::timing::time_runs;
use anyhow::{bail, Result};
use clap::Args;
use std::path::PathBuf;
use std::time::{Duration, Instant};
use wivi_sim::bench::radio::{RadioBench, ScanRounds};
use wivi_sim::World;

/// Arguments of `wivi bench radio`.
#[derive(Debug, Args)]
pub struct BenchRadioArgs {
    /// The scene file (TOML).
    #[arg(long, default_value = "scenes/teaching-building.toml")]
    pub scene: PathBuf,
    /// Least time to measure the scans for, in seconds.
    #[arg(long, default_value_t = 3.0)]
    pub seconds: f64,
    /// People standing around each point while it is scanned (a second figure; 0: none).
    #[arg(long, default_value_t = 5)]
    pub people: usize,
}

/// Runs the benchmark on the calling thread and prints its figures.
pub fn run(a: BenchRadioArgs) -> Result<()> {
    if !(a.seconds.is_finite() && (0.01..=3600.0).contains(&a.seconds)) {
        bail!("--seconds must be between 0.01 and 3600, is {}", a.seconds);
    }
    if a.people > 1000 {
        bail!("--people must be at most 1000, is {}", a.people);
    }
    let (scene, world) = World::load(&a.scene)?;
    let points: Vec<[f32; 2]> = scene.survey_points().iter().map(|p| p.at).collect();
    if points.is_empty() {
        bail!("{} has no survey points to scan at", a.scene.display());
    }
    let bench = RadioBench::new(&scene, &world)?;
    let k = bench.sim.logical_aps().len();

    let start = Instant::now();
    let links = bench.links(&world, &points);
    let geometry_s = start.elapsed().as_secs_f64();
    println!(
        "{}: {} logical APs, {} survey points; geometry of every link cached in {:.1} ms ({:.1} µs per link); \
         {:.1} % of links below the sensitivity whatever the fading (their fading is skipped)",
        a.scene.display(),
        k,
        points.len(),
        1e3 * geometry_s,
        1e6 * geometry_s / (k * points.len()) as f64,
        100.0 * bench.share_below_sensitivity(&links)
    );

    let mut crowd_sizes = vec![0];
    if a.people > 0 {
        crowd_sizes.push(a.people);
    }
    for people in crowd_sizes {
        let mut rounds = ScanRounds::new(&bench, &links, &points, people);
        let mut checksum = 0i64;
        let t = time_runs(Duration::from_secs_f64(a.seconds), 1, || {
            checksum += rounds.round();
            Ok(())
        })?;
        let readings = t.runs * rounds.readings_per_round();
        let cpu = match t.thread_cpu_s {
            Some(cpu) if cpu > 0.0 => format!(
                ", {:.1} million per second of CPU time ({:.0} % of the wall time on the CPU)",
                readings as f64 / cpu / 1e6,
                100.0 * cpu / t.wall_s
            ),
            _ => String::new(),
        };
        println!(
            "{people} people around each point: {readings} readings in {:.2} s on one thread: {:.1} million RSSI readings per second{cpu} (checksum {checksum})",
            t.wall_s,
            readings as f64 / t.wall_s / 1e6
        );
    }
    Ok(())
}
