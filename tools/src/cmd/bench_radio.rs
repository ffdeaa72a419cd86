//! `wivi bench radio`: how fast the radio model reads RSSI once a point's geometry is cached.

use anyhow::{bail, Result};
use clap::Args;
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;
use wivi_sim::radio::{Person, RadioSeeds, RadioSim, WifiCard};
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

/// Scans per point and round: a query's M = 10.
const SCANS_PER_ROUND: usize = 10;

/// Runs the benchmark on the calling thread and prints its figures.
pub fn run(a: BenchRadioArgs) -> Result<()> {
    if !(a.seconds.is_finite() && (0.01..=3600.0).contains(&a.seconds)) {
        bail!("--seconds must be between 0.01 and 3600, is {}", a.seconds);
    }
    if a.people > 1000 {
        bail!("--people must be at most 1000, is {}", a.people);
    }
    let (scene, world) = World::load(&a.scene)?;
    let points = scene.survey_points();
    if points.is_empty() {
        bail!("{} has no survey points to scan at", a.scene.display());
    }
    let card = WifiCard::default();
    let sim = RadioSim::new(&scene, &world, &card, RadioSeeds::default(), 0)?;
    let k = sim.logical_aps().len();

    let start = Instant::now();
    let links: Vec<_> = points
        .iter()
        .map(|p| sim.links_at(&world, [p.at[0], p.at[1], card.antenna_height_m]))
        .collect();
    let geometry_s = start.elapsed().as_secs_f64();
    let below = links
        .iter()
        .flat_map(|l| &l.links)
        .filter(|l| l.ceiling_dbm + card.offset_db < card.sensitivity_dbm)
        .count();
    println!(
        "{}: {} logical APs, {} survey points; geometry of every link cached in {:.1} ms ({:.1} µs per link); \
         {:.1} % of links below the sensitivity whatever the fading (their fading is skipped)",
        a.scene.display(),
        k,
        points.len(),
        1e3 * geometry_s,
        1e6 * geometry_s / (k * points.len()) as f64,
        100.0 * below as f64 / (k * points.len()).max(1) as f64
    );

    let mut out = vec![0i16; SCANS_PER_ROUND * k];
    let mut crowd_sizes = vec![0];
    if a.people > 0 {
        crowd_sizes.push(a.people);
    }
    for people in crowd_sizes {
        let crowd = |p: [f32; 2]| -> Vec<Person> {
            (0..people)
                .map(|i| {
                    let t = i as f32 * 1.3;
                    Person::at([p[0] + 2.0 * t.cos(), p[1] + 2.0 * t.sin()])
                })
                .collect()
        };
        let crowds: Vec<Vec<Person>> = points.iter().map(|p| crowd(p.at)).collect();
        let (mut readings, mut rounds) = (0u64, 0u64);
        let mut checksum = 0i64;
        let start = Instant::now();
        let cpu0 = thread_cpu_s();
        while start.elapsed().as_secs_f64() < a.seconds {
            for (i, l) in links.iter().enumerate() {
                let t0 = 36_000.0 + (rounds as usize * points.len() + i) as f64 * 10.0;
                sim.scan_series(l, t0, SCANS_PER_ROUND, 0.5, &crowds[i], &mut out);
                checksum += black_box(&out).iter().map(|&v| v as i64).sum::<i64>();
            }
            readings += (points.len() * SCANS_PER_ROUND * k) as u64;
            rounds += 1;
        }
        let elapsed = start.elapsed().as_secs_f64();
        let cpu = match (cpu0, thread_cpu_s()) {
            (Some(a), Some(b)) if b > a => format!(
                ", {:.1} million per second of CPU time ({:.0} % of the wall time on the CPU)",
                readings as f64 / (b - a) / 1e6,
                100.0 * (b - a) / elapsed
            ),
            _ => String::new(),
        };
        println!(
            "{people} people around each point: {readings} readings in {elapsed:.2} s on one thread: {:.1} million RSSI readings per second{cpu} (checksum {checksum})",
            readings as f64 / elapsed / 1e6
        );
    }
    Ok(())
}

/// Time this thread has run on a CPU, in seconds (Linux: `/proc/thread-self/schedstat`),
/// so a figure taken on a busy machine can be read per CPU-second.
fn thread_cpu_s() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = text.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}
