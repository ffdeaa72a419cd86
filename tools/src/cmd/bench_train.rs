//! `wivi bench train`: training (batch 64: forward, cross-entropy, backward, AdamW step) and
//! inference (batch 1 and 64) speed of `f_w`, `f_v` and `f_wv` with their real input channels
//! on seeded synthetic data of the real shapes, for stock candle (its conv2d, max_pool2d and
//! AdamW) and the fast path (`nets::ops` kernels and `nets::FusedAdamW`); then one
//! localization (the three forwards on one query, one thread).

use anyhow::{bail, Context, Result};
use candle_core::{DType, Device, Module, Tensor};
use candle_nn::{AdamW, Optimizer, ParamsAdamW, VarBuilder, VarMap};
use rand::Rng;
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::time::{Duration, Instant};
use wivi_localizer::nets::{self, lenet::INPUT_SIDE, ops::Isa, ConvPath, FusedAdamW, LeNet};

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
    /// this benchmark's own setting, the global --threads does not apply.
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

/// One of the paper's three networks.
#[derive(Debug, Clone, Copy)]
pub struct NetSpec {
    /// The paper's name (`f_w`, `f_v`, `f_wv`).
    pub name: &'static str,
    /// Input channels.
    pub in_channels: usize,
}

fn net_specs(args: &TrainArgs) -> Result<Vec<NetSpec>> {
    args.nets
        .iter()
        .map(|n| match n.as_str() {
            "w" => Ok(NetSpec {
                name: "f_w",
                in_channels: nets::WIFI_CHANNELS,
            }),
            "v" => Ok(NetSpec {
                name: "f_v",
                in_channels: nets::visual_channels(args.photos),
            }),
            "wv" => Ok(NetSpec {
                name: "f_wv",
                in_channels: nets::joint_channels(args.photos),
            }),
            other => bail!("--nets: unknown network {other:?} (expected w, v or wv)"),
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

fn path_name(p: ConvPath) -> &'static str {
    match p {
        ConvPath::Fast => "fast",
        ConvPath::Stock => "stock",
    }
}

/// Samples per second of each measured task for one network on one path.
#[derive(Debug, Clone, Copy)]
struct Figures {
    train: f64,
    infer_b1: f64,
    infer_batch: f64,
}

/// candle's matmul reads its thread count from `RAYON_NUM_THREADS` at every call.
fn set_candle_threads(threads: usize) {
    std::env::set_var("RAYON_NUM_THREADS", threads.to_string());
}

/// A network with seeded weights (uniform in ±1/√fan_in) in a fresh `VarMap`.
fn seeded_net(spec: NetSpec, classes: usize, seed: u64) -> Result<(LeNet, VarMap)> {
    let vm = VarMap::new();
    let vb = VarBuilder::from_varmap(&vm, DType::F32, &Device::Cpu);
    let net = LeNet::new(vb, spec.in_channels, INPUT_SIDE, classes)?;
    let data = vm
        .data()
        .lock()
        .map_err(|_| anyhow::anyhow!("weight map lock poisoned"))?;
    let mut names: Vec<&String> = data.keys().collect();
    names.sort();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for name in names {
        let var = &data[name];
        let dims = var.dims().to_vec();
        let fan_in = (var.elem_count() / dims[0].max(1)).max(1);
        let bound = 1.0 / (fan_in as f32).sqrt();
        let vals: Vec<f32> = (0..var.elem_count())
            .map(|_| rng.random_range(-bound..bound))
            .collect();
        var.set(&Tensor::from_vec(vals, dims.as_slice(), &Device::Cpu)?)?;
    }
    drop(data);
    Ok((net, vm))
}

/// Seeded inputs `[batch, channels, 58, 58]` uniform in ±1 and labels in `0..classes`.
fn synthetic_batch(
    rng: &mut ChaCha8Rng,
    batch: usize,
    channels: usize,
    classes: usize,
) -> Result<(Tensor, Tensor)> {
    let n = batch * channels * INPUT_SIDE * INPUT_SIDE;
    let x: Vec<f32> = (0..n).map(|_| rng.random_range(-1.0f32..1.0)).collect();
    let y: Vec<u32> = (0..batch)
        .map(|_| rng.random_range(0..classes as u32))
        .collect();
    Ok((
        Tensor::from_vec(x, (batch, channels, INPUT_SIDE, INPUT_SIDE), &Device::Cpu)?,
        Tensor::from_vec(y, batch, &Device::Cpu)?,
    ))
}

/// Repeats `step` (after one warm-up) until `min_time` has passed and at least 3 runs were
/// timed; returns runs per second.
pub fn rate(min_time: Duration, mut step: impl FnMut() -> Result<()>) -> Result<f64> {
    step()?;
    let start = Instant::now();
    let mut runs = 0u32;
    while runs < 3 || start.elapsed() < min_time {
        step()?;
        runs += 1;
    }
    Ok(f64::from(runs) / start.elapsed().as_secs_f64())
}

/// Training steps per second (forward, cross-entropy, backward, optimizer step) with `O`.
fn train_rate<O: Optimizer<Config = ParamsAdamW>>(
    net: &LeNet,
    vm: &VarMap,
    x: &Tensor,
    y: &Tensor,
    min_time: Duration,
) -> Result<f64> {
    let mut opt = O::new(vm.all_vars(), ParamsAdamW::default())?;
    rate(min_time, || {
        let loss = candle_nn::loss::cross_entropy(&net.forward(x)?, y)?;
        opt.backward_step(&loss)?;
        Ok(())
    })
}

fn measure(args: &TrainArgs, spec: NetSpec, path: ConvPath) -> Result<Figures> {
    let min_time = Duration::from_secs_f64(args.min_time_s.max(0.0));
    let (net, vm) = seeded_net(spec, args.classes, args.seed)?;
    let net = net.with_path(path).with_threads(args.threads);
    let mut rng = ChaCha8Rng::seed_from_u64(args.seed ^ 0x5eed);
    let (x, y) = synthetic_batch(&mut rng, args.batch, spec.in_channels, args.classes)?;
    let (x1, _) = synthetic_batch(&mut rng, 1, spec.in_channels, args.classes)?;
    set_candle_threads(args.threads);
    let train = match path {
        ConvPath::Stock => train_rate::<AdamW>(&net, &vm, &x, &y, min_time)?,
        ConvPath::Fast => train_rate::<FusedAdamW>(&net, &vm, &x, &y, min_time)?,
    } * args.batch as f64;
    let infer_batch =
        rate(min_time, || net.forward(&x).map(drop).map_err(Into::into))? * args.batch as f64;
    let single = net.clone().with_threads(1);
    set_candle_threads(1);
    let infer_b1 = rate(min_time, || {
        single.forward(&x1).map(drop).map_err(Into::into)
    })?;
    set_candle_threads(args.threads);
    Ok(Figures {
        train,
        infer_b1,
        infer_batch,
    })
}

/// CPU time this thread has used: unlike wall time, not stretched when other processes share
/// the cores.
fn thread_cpu_time() -> Duration {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid timespec to write; CLOCK_THREAD_CPUTIME_ID exists on Linux.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    if rc != 0 {
        return Duration::ZERO;
    }
    Duration::new(ts.tv_sec as u64, ts.tv_nsec as u32)
}

/// Milliseconds of one localization's networks (the three forwards and softmaxes on one query,
/// fast kernels, one thread): wall time and this thread's CPU time.
fn localization_ms(args: &TrainArgs) -> Result<(f64, f64)> {
    let specs = [
        NetSpec {
            name: "f_w",
            in_channels: nets::WIFI_CHANNELS,
        },
        NetSpec {
            name: "f_v",
            in_channels: nets::visual_channels(args.photos),
        },
        NetSpec {
            name: "f_wv",
            in_channels: nets::joint_channels(args.photos),
        },
    ];
    let mut rng = ChaCha8Rng::seed_from_u64(args.seed ^ 0x10ca);
    let mut runs = Vec::new();
    for spec in specs {
        let (net, _vm) = seeded_net(spec, args.classes, args.seed)?;
        let (x, _) = synthetic_batch(&mut rng, 1, spec.in_channels, args.classes)?;
        runs.push((net.with_path(ConvPath::Fast).with_threads(1), x));
    }
    set_candle_threads(1);
    let mut timed = 0u32;
    let cpu_start = thread_cpu_time();
    let per_s = rate(Duration::from_secs_f64(args.min_time_s.max(0.0)), || {
        for (net, x) in &runs {
            candle_nn::ops::softmax_last_dim(&net.forward(x)?)?;
        }
        timed += 1;
        Ok(())
    })?;
    // `rate` runs one untimed warm-up first; CPU time here covers it too.
    let cpu_ms = (thread_cpu_time() - cpu_start).as_secs_f64() * 1e3 / f64::from(timed);
    set_candle_threads(args.threads);
    Ok((1e3 / per_s, cpu_ms))
}

/// Runs the benchmark and prints its figures.
pub fn run(args: &TrainArgs) -> Result<()> {
    if args.batch == 0 || args.classes == 0 || args.threads == 0 || args.photos == 0 {
        bail!("--batch, --classes, --threads and --photos must be at least 1");
    }
    let specs = net_specs(args)?;
    let paths = paths(args)?;
    if args.breakdown {
        set_candle_threads(args.threads);
        for spec in specs {
            let min_time = Duration::from_secs_f64(args.min_time_s.max(0.0));
            super::bench_train_breakdown::print(
                spec,
                args.batch,
                args.classes,
                args.threads,
                min_time,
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
                    spec.name,
                    path_name(path)
                )
            })?;
            if args.tsv {
                for (metric, v) in [
                    ("train", f.train),
                    ("infer_b1", f.infer_b1),
                    ("infer_batch", f.infer_batch),
                ] {
                    println!("{}\t{}\t{metric}\t{v:.1}", spec.name, path_name(path));
                }
            } else {
                println!(
                    "{:<5} {:>4}  {:<8} {:>10.1} {:>12.1} {:>12.1}",
                    spec.name,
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
                    spec.name,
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
