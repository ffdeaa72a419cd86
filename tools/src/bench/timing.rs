//! The timing loop of `wivi bench`: a workload run again and again until a least time and a
//! least number of runs have passed, timed by the wall clock and by the CPU time the thread
//! got (the steadier figure on a shared machine).

use anyhow::Result;
use std::time::{Duration, Instant};

/// What one timing measured.
#[derive(Debug, Clone, Copy)]
pub struct Timing {
    /// Runs timed.
    pub runs: u64,
    /// Wall-clock time of all runs, in seconds.
    pub wall_s: f64,
    /// Wall-clock time of the fastest run, in seconds (the least disturbed by other processes).
    pub best_s: f64,
    /// CPU time the calling thread got during the runs, in seconds; `None` where the system
    /// does not say.
    pub thread_cpu_s: Option<f64>,
}

impl Timing {
    /// Runs per second of wall-clock time.
    pub fn per_s(&self) -> f64 {
        self.runs as f64 / self.wall_s
    }
}

/// Runs `run` until at least `min_runs` runs and `min_time` have passed (no warm-up: run one
/// first where it matters).
pub fn time_runs(
    min_time: Duration,
    min_runs: u64,
    mut run: impl FnMut() -> Result<()>,
) -> Result<Timing> {
    let cpu0 = thread_cpu_s();
    let start = Instant::now();
    let (mut runs, mut best_s) = (0, f64::INFINITY);
    while runs < min_runs || start.elapsed() < min_time {
        let t = Instant::now();
        run()?;
        best_s = best_s.min(t.elapsed().as_secs_f64());
        runs += 1;
    }
    let wall_s = start.elapsed().as_secs_f64();
    let thread_cpu_s = thread_cpu_s().zip(cpu0).map(|(b, a)| b - a);
    Ok(Timing {
        runs,
        wall_s,
        best_s,
        thread_cpu_s,
    })
}

/// Runs per second of `step` after one warm-up run, over at least `min_time` and 3 runs.
pub fn rate(min_time: Duration, mut step: impl FnMut() -> Result<()>) -> Result<f64> {
    step()?;
    Ok(time_runs(min_time, 3, step)?.per_s())
}

/// CPU time this thread has used so far, in seconds (`CLOCK_THREAD_CPUTIME_ID`): unlike wall
/// time, not stretched when other processes share the cores.
pub fn thread_cpu_s() -> Option<f64> {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid timespec to write; the clock id is a constant of the platform.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    (rc == 0).then_some(ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9)
}

/// CPU time of this process so far, all threads, user and system, in seconds (Linux:
/// `/proc/self/stat`, in the kernel's fixed 100 Hz user clock ticks); `None` elsewhere.
pub fn process_cpu_s() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name (which may hold spaces) start after the last ')'.
    let rest = stat.rsplit_once(')')?.1;
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let utime: f64 = fields.get(11)?.parse().ok()?;
    let stime: f64 = fields.get(12)?.parse().ok()?;
    Some((utime + stime) / 100.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn timing_runs_at_least_the_least_count_and_time_and_counts_the_cpu() {
        let mut calls = 0;
        let t = time_runs(Duration::ZERO, 4, || {
            calls += 1;
            Ok(())
        })
        .unwrap();
        assert_eq!((t.runs, calls), (4, 4));
        let t = time_runs(Duration::from_millis(30), 1, || {
            // Busy work, so the thread's CPU time moves.
            std::hint::black_box((0..10_000u64).sum::<u64>());
            Ok(())
        })
        .unwrap();
        assert!(t.wall_s >= 0.03 && t.runs > 1, "{t:?}");
        assert!(t.best_s <= t.wall_s / t.runs as f64 * 1.0001, "{t:?}");
        let cpu = t.thread_cpu_s.unwrap();
        assert!(cpu > 0.0 && cpu <= t.wall_s * 1.01, "{t:?}");
        let mut warm = 0;
        let r = rate(Duration::ZERO, || {
            warm += 1;
            Ok(())
        })
        .unwrap();
        assert_eq!(warm, 4, "one warm-up and three timed runs");
        assert!(r > 0.0);
        let e = time_runs(Duration::ZERO, 1, || anyhow::bail!("broken")).unwrap_err();
        assert_eq!(e.to_string(), "broken");
    }
}
