//! `wivi bench train`: training (batch 64: forward, cross-entropy, backward, AdamW step) and
//! inference (batch 1 and 64) speed of `f_w`, `f_v` and `f_wv` with their real input channels
//! on seeded synthetic data of the real shapes, for stock candle (its conv2d, max_pool2d and
//! AdamW) and the fast path (`nets::ops` kernels and `nets::FusedAdamW`); then one
//! localization (the three forwards on one query, one thread). The workloads are
//! `wivi_localizer::bench::lenet`'s; candle's own thread count comes from the environment,
//! which `main` sets from `--threads` before any thread starts.

use crate::bench::timing::{rate, time_runs};
use anyhow::{bail, Context, Result};
use std::time::Duration;
use wivi_localizer::bench::lenet::{path_name, Localization, NetBench, NetBenchSettings, NetSpec};
use wivi_localizer::nets::{ops::Isa, ConvPath, NetKind};

/// Arguments of `wivi bench train`.
#[derive(clap::Args, Debug)]
pub struct TrainArgs {
    /// Networks to run, comma-separated (w = f_w, v = f_v, wv = f_wv).
    #[arg(long, value_delimiter = ',', default_value = "w,v,wv")]
    pub nets: Vec<String>,
    /// Kernels to run: fast, stock or both.
    #[arg(long, default_value = "both")]
    pub kernels: String,
    /// Training batch size (the large inference batch too).
    #[arg(long, default_value_t = 64)]
    pub batch: usize,
    /// Output cells N.
    #[arg(long, default_value_t = 100)]
    pub classes: usize,
    /// Photos per query S (f_v takes 3·S channels).
    #[arg(long, default_value_t = 4)]
    pub photos: usize,
    /// Threads for training and batched inference (the fast kernels and candle's matmul);
    /// this benchmark's own setting, in place of the global --threads.
    #[arg(long, default_value_t = 2)]
    pub threads: usize,
    /// Least time spent measuring each figure, in seconds.
    #[arg(long, default_value_t = 2.0)]
    pub min_time_s: f64,
    /// Seed of the synthetic data and initial weights.
    #[arg(long, default_value_t = 7)]
    pub seed: u64,
    /// Instead of the figures, print where a training step's time goes, op by op.
    #[arg(long)]
    pub breakdown: bool,
    /// Print tab-separated `net kernels metric samples_per_s` lines instead of a table.
    #[arg(long)]
    pub tsv: bool,
}

fn net_specs(args: &TrainArgs) -> Result<Vec<NetSpec>> {
    args.nets
        .iter()
        .map(|n| {
            let kind = match n.as_str() {
                "w" => NetKind::Wifi,
                "v" => NetKind::Visual,
                "wv" => NetKind::Joint,
                other => bail!("--nets: unknown network {other:?} (expected w, v or wv)"),
            };
            Ok(NetSpec::new(kind, args.photos))
        })
        .collect()
}

fn paths(args: &TrainArgs) -> Result<Vec<ConvPath>> {
    Ok(match args.kernels.as_str() {
        "both" => vec![ConvPath::Stock, ConvPath::Fast],
        "fast" => vec![ConvPath::Fast],
        "stock" => vec![ConvPath::Stock],
        other => bail!("--kernels: unknown value {other:?} (expected fast, stock or both)"),
    })
}

fn min_time(args: &TrainArgs) -> Duration {
    Duration::from_secs_f64(args.min_time_s.max(0.0))
}

/// Samples per second of each measured task for one network on one path.
#[derive(Debug, Clone, Copy)]
struct Figures {
    train: f64,
    infer_b1: f64,
    infer_batch: f64,
}

fn measure(args: &TrainArgs, spec: NetSpec, path: ConvPath) -> Result<Figures> {
    let settings = NetBenchSettings {
        batch: args.batch,
        classes: args.classes,
        threads: args.threads,
        seed: args.seed,
    };
    let mut b = NetBench::new(spec, path, settings)?;
    let batch = b.batch() as f64;
    let train = rate(min_time(args), || {
        b.train_step().map(drop).map_err(Into::into)
    })? * batch;
    let infer_batch = rate(min_time(args), || {
        b.infer_batch().map(drop).map_err(Into::into)
    })? * batch;
    let infer_b1 = rate(min_time(args), || {
        b.infer_one().map(drop).map_err(Into::into)
    })?;
    Ok(Figures {
        train,
        infer_b1,
        infer_batch,
    })
}

/// Milliseconds of one localization's networks (the three forwards and softmaxes on one query,
/// fast kernels, one thread): wall time and this thread's CPU time.
fn localization_ms(args: &TrainArgs) -> Result<(f64, f64)> {
    let loc = Localization::new(args.photos, args.classes, args.seed)?;
    let run = || loc.run().map(drop).map_err(Into::into);
    run()?;
    let t = time_runs(min_time(args), 3, run)?;
    let cpu_ms = t.thread_cpu_s.unwrap_or(0.0) * 1e3 / t.runs as f64;
    Ok((1e3 / t.per_s(), cpu_ms))
}

/// Runs the benchmark and prints its figures.
pub fn run(args: &TrainArgs) -> Result<()> {
    if args.batch == 0 || args.classes == 0 || args.threads == 0 || args.photos == 0 {
        bail!("--batch, --classes, --threads and --photos must be at least 1");
    }
    let specs = net_specs(args)?;
    let paths = paths(args)?;
    if args.breakdown {
        for spec in specs {
            super::bench_train_breakdown::print(
                spec,
                args.batch,
                args.classes,
                args.threads,
                min_time(args),
            )?;
        }
        return Ok(());
    }
    if !args.tsv {
        println!(
            "wivi bench train: batch {}, N = {} cells, {} threads, fast kernels on {:?}",
            args.batch,
            args.classes,
            args.threads,
            Isa::best()
        );
        println!("samples/s; inference at batch 1 runs on one thread");
        println!(
            "{:<5} {:>4}  {:<8} {:>10} {:>12} {:>12}",
            "net",
            "C_in",
            "kernels",
            "train",
            "infer b1",
            format!("infer b{}", args.batch)
        );
    }
    for spec in &specs {
        let mut got = Vec::new();
        for &path in &paths {
            let f = measure(args, *spec, path).with_context(|| {
                format!(
                    "benchmarking {} on the {} kernels",
                    spec.name(),
                    path_name(path)
                )
            })?;
            if args.tsv {
                for (metric, v) in [
                    ("train", f.train),
                    ("infer_b1", f.infer_b1),
                    ("infer_batch", f.infer_batch),
                ] {
                    println!("{}\t{}\t{metric}\t{v:.1}", spec.name(), path_name(path));
                }
            } else {
                println!(
                    "{:<5} {:>4}  {:<8} {:>10.1} {:>12.1} {:>12.1}",
                    spec.name(),
                    spec.in_channels,
                    path_name(path),
                    f.train,
                    f.infer_b1,
                    f.infer_batch
                );
            }
            got.push(f);
        }
        if let [stock, fast] = got.as_slice() {
            if !args.tsv {
                println!(
                    "{:<5} {:>4}  {:<8} {:>9.1}× {:>11.1}× {:>11.1}×",
                    spec.name(),
                    "",
                    "speed-up",
                    fast.train / stock.train,
                    fast.infer_b1 / stock.infer_b1,
                    fast.infer_batch / stock.infer_batch
                );
            }
        }
    }
    if paths.contains(&ConvPath::Fast) {
        let (wall, cpu) = localization_ms(args)?;
        if args.tsv {
            println!("localization\tfast\tms\t{wall:.3}");
            println!("localization\tfast\tcpu_ms\t{cpu:.3}");
        } else {
            println!("one localization (f_w + f_v + f_wv forwards and softmax, batch 1, one thread, fast): {wall:.3} ms wall, {cpu:.3} ms CPU");
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tiny(nets: &str, kernels: &str) -> TrainArgs {
        TrainArgs {
            nets: nets.split(',').map(String::from).collect(),
            kernels: kernels.into(),
            batch: 2,
            classes: 5,
            photos: 4,
            threads: 2,
            min_time_s: 0.0,
            seed: 1,
            breakdown: false,
            tsv: true,
        }
    }

    #[test]
    fn a_tiny_benchmark_measures_positive_rates_on_both_paths() {
        let args = tiny("w", "both");
        for path in [ConvPath::Stock, ConvPath::Fast] {
            let f = measure(&args, net_specs(&args).unwrap()[0], path).unwrap();
            assert!(
                f.train > 0.0 && f.infer_b1 > 0.0 && f.infer_batch > 0.0,
                "{f:?}"
            );
        }
        let (wall, cpu) = localization_ms(&args).unwrap();
        assert!(wall > 0.0 && cpu > 0.0);
    }

    #[test]
    fn networks_are_named_with_their_channels() {
        let specs = net_specs(&tiny("w,v,wv", "fast")).unwrap();
        let got: Vec<_> = specs.iter().map(|s| (s.name(), s.in_channels)).collect();
        assert_eq!(got, [("f_w", 4), ("f_v", 12), ("f_wv", 16)]);
    }

    #[test]
    fn unknown_networks_and_kernels_are_named_in_one_sentence() {
        let e = run(&tiny("w,x", "fast")).unwrap_err().to_string();
        assert_eq!(e, "--nets: unknown network \"x\" (expected w, v or wv)");
        let e = run(&tiny("w", "gpu")).unwrap_err().to_string();
        assert_eq!(
            e,
            "--kernels: unknown value \"gpu\" (expected fast, stock or both)"
        );
    }
}
