//! Segment queries of the world on a pool of threads: sweeps of every logical AP to every
//! survey point (`wivi_sim::bench::world`), spread over the workers in tasks.

use super::timing::time_runs;
use anyhow::{Context, Result};
use std::time::Duration;
use wivi_sim::bench::world::{crossings, Segment, SEGMENTS_PER_TASK};
use wivi_sim::World;

/// What one benchmark run measured.
#[derive(Debug, Clone)]
pub struct WorldBench {
    /// Segments in one sweep (logical APs × survey points).
    pub segments_per_sweep: usize,
    /// Sweeps run.
    pub sweeps: usize,
    /// Worker threads.
    pub threads: usize,
    /// Wall-clock time of all sweeps, in seconds.
    pub elapsed_s: f64,
    /// Wall-clock time of the fastest sweep, in seconds (the least disturbed by other
    /// processes on a shared machine).
    pub best_sweep_s: f64,
    /// Solid crossings found in one sweep (the same every sweep).
    pub crossings_per_sweep: usize,
    /// Static solids in the world.
    pub solids: usize,
}

impl WorldBench {
    /// Segment queries per second, over all sweeps.
    pub fn queries_per_s(&self) -> f64 {
        (self.segments_per_sweep * self.sweeps) as f64 / self.elapsed_s
    }

    /// Segment queries per second in the fastest sweep.
    pub fn best_queries_per_s(&self) -> f64 {
        self.segments_per_sweep as f64 / self.best_sweep_s
    }
}

/// Runs sweeps of `segments` through `world` on `threads` workers for at least `min_time`
/// (and one sweep), after one untimed sweep.
pub fn run(
    world: &World,
    segments: &[Segment],
    threads: usize,
    min_time: Duration,
) -> Result<WorldBench> {
    use rayon::prelude::*;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("cannot start the benchmark's worker threads")?;
    let sweep = || -> usize {
        segments
            .par_chunks(SEGMENTS_PER_TASK)
            .map(|chunk| crossings(world, chunk))
            .sum()
    };
    let crossings_per_sweep = pool.install(sweep);
    let t = time_runs(min_time, 1, || {
        let n = pool.install(sweep);
        if n != crossings_per_sweep {
            anyhow::bail!(
                "a sweep found {n} crossings where the first found {crossings_per_sweep}"
            );
        }
        Ok(())
    })?;
    Ok(WorldBench {
        segments_per_sweep: segments.len(),
        sweeps: t.runs as usize,
        threads,
        elapsed_s: t.wall_s,
        best_sweep_s: t.best_s,
        crossings_per_sweep,
        solids: world.solids().len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use wivi_sim::bench::world::sweep_segments;
    use wivi_sim::Scene;

    #[test]
    fn a_sweep_counts_the_same_crossings_on_one_and_two_threads_as_one_query_after_another() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../scenes/teaching-building.toml");
        let scene = Scene::load(&path).unwrap();
        let world = World::new(&scene);
        let segments = sweep_segments(&scene);
        let one = run(&world, &segments, 1, Duration::ZERO).unwrap();
        let two = run(&world, &segments, 2, Duration::ZERO).unwrap();
        assert_eq!(one.crossings_per_sweep, two.crossings_per_sweep);
        assert_eq!(one.crossings_per_sweep, crossings(&world, &segments));
        assert_eq!((one.sweeps, one.segments_per_sweep), (1, segments.len()));
        assert!(one.best_queries_per_s() >= one.queries_per_s() * 0.9999);
    }
}
