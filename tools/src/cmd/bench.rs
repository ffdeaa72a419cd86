//! `wivi bench`: speed measurements recorded in BENCHMARKS.md, a front over the workloads of
//! `wivi_sim::bench` and `wivi_localizer::bench` (which the crates' Criterion benchmarks time
//! too; docs/benchmarks.md).

use crate::bench;
use anyhow::{bail, Result};
use clap::Subcommand;
use std::path::PathBuf;
use std::time::Duration;
use wivi_sim::World;

/// Benchmark subcommands.
#[derive(Subcommand)]
pub enum BenchCmd {
    /// Segment queries per second: every logical AP to every survey point (receiver at 1 m).
    World {
        /// The scene file (TOML).
        #[arg(long, default_value = "scenes/teaching-building.toml")]
        scene: PathBuf,
        /// Worker threads (this benchmark's own setting; the global --threads does not
        /// apply).
        #[arg(long, default_value_t = 2)]
        threads: usize,
        /// Least time to measure for, in seconds.
        #[arg(long, default_value_t = 3.0)]
        seconds: f64,
    },
    /// Camera frames per second (58 × 58, batched, including readback) and single-view latency.
    Render(super::bench_render::BenchRenderArgs),
    /// RSSI readings (one logical AP, one scan) per second on one core, geometry cached per
    /// point.
    Radio(super::bench_radio::BenchRadioArgs),

    /// Train and run the three LeNets on synthetic data of the real shapes: samples/s for
    /// stock candle and the fast kernels side by side.
    Train(super::bench_train::TrainArgs),
}

impl BenchCmd {
    /// The thread count this benchmark sets for the whole process (`bench train --threads`:
    /// candle reads it from the environment), which `main` must set before any thread starts.
    pub fn process_threads(&self) -> Option<usize> {
        match self {
            BenchCmd::Train(a) => Some(a.threads),
            _ => None,
        }
    }
}

/// Runs a benchmark subcommand.
pub fn run(cmd: BenchCmd) -> Result<()> {
    match cmd {
        BenchCmd::Radio(a) => super::bench_radio::run(a),

        BenchCmd::Train(a) => super::bench_train::run(&a),

        BenchCmd::Render(a) => super::bench_render::run(a),
        BenchCmd::World {
            scene,
            threads,
            seconds,
        } => {
            if !(1..=256).contains(&threads) {
                bail!("--threads must be between 1 and 256, is {threads}");
            }
            if !(seconds.is_finite() && (0.0..=3600.0).contains(&seconds)) {
                bail!("--seconds must be between 0 and 3600, is {seconds}");
            }
            let (s, world) = World::load(&scene)?;
            let segments = wivi_sim::bench::world::sweep_segments(&s);
            let r =
                bench::world::run(&world, &segments, threads, Duration::from_secs_f64(seconds))?;
            println!(
                "{}: {} logical APs × {} survey points = {} segments per sweep, {} solids, {:.2} crossings per segment",
                scene.display(),
                s.logical_aps().len(),
                s.survey_points().len(),
                r.segments_per_sweep,
                r.solids,
                r.crossings_per_sweep as f64 / r.segments_per_sweep.max(1) as f64
            );
            println!(
                "{} sweeps in {:.2} s on {} threads: {:.2} million segment queries per second \
                 (fastest sweep: {:.2} million per second)",
                r.sweeps,
                r.elapsed_s,
                r.threads,
                r.queries_per_s() / 1e6,
                r.best_queries_per_s() / 1e6
            );
            Ok(())
        }
    }
}
