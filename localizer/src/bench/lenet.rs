//! The three LeNets on synthetic data: training (batch forward, cross-entropy, backward,
//! AdamW step) and inference, on stock candle or the fast kernels.

use crate::nets::lenet::INPUT_SIDE;
use crate::nets::{ConvPath, FusedAdamW, LeNet, NetKind};
use candle_core::{DType, Device, Module, Result, Tensor};
use candle_nn::{AdamW, Optimizer, ParamsAdamW, VarBuilder, VarMap};
use rand::Rng;
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// One of the paper's three networks at a given number of photos per query.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NetSpec {
    /// Which network.
    pub kind: NetKind,
    /// Input channels.
    pub in_channels: usize,
}

impl NetSpec {
    /// `kind` for queries of `photos` photos (`f_v` and `f_wv` take 3 channels a photo).
    pub fn new(kind: NetKind, photos: usize) -> NetSpec {
        NetSpec {
            kind,
            in_channels: kind.in_channels(photos),
        }
    }

    /// The paper's name (`f_w`, `f_v`, `f_wv`).
    pub fn name(&self) -> &'static str {
        self.kind.name()
    }
}

/// Name of a kernel path as the benchmarks print it: `fast` or `stock`.
pub fn path_name(path: ConvPath) -> &'static str {
    match path {
        ConvPath::Fast => "fast",
        ConvPath::Stock => "stock",
    }
}

/// A network with seeded weights (uniform in ±1/√fan_in) in a fresh `VarMap`.
pub fn seeded_net(spec: NetSpec, classes: usize, seed: u64) -> Result<(LeNet, VarMap)> {
    let vm = VarMap::new();
    let vb = VarBuilder::from_varmap(&vm, DType::F32, &Device::Cpu);
    let net = LeNet::new(vb, spec.in_channels, INPUT_SIDE, classes)?;
    let data = vm
        .data()
        .lock()
        .map_err(|_| candle_core::Error::Msg("weight map lock poisoned".into()))?;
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
pub fn synthetic_batch(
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

/// The optimizer each path trains with: candle's `AdamW` for stock, `FusedAdamW` for fast.
enum TrainOptimizer {
    Stock(AdamW),
    Fast(FusedAdamW),
}

/// Settings of a [`NetBench`].
#[derive(Debug, Clone, Copy)]
pub struct NetBenchSettings {
    /// Training batch size (the large inference batch too).
    pub batch: usize,
    /// Output cells N.
    pub classes: usize,
    /// Threads of the fast kernels for training and batched inference.
    pub threads: usize,
    /// Seed of the synthetic data and the initial weights.
    pub seed: u64,
}

impl Default for NetBenchSettings {
    /// The measured defaults: batch 64, N = 100, 2 threads, seed 7.
    fn default() -> Self {
        NetBenchSettings {
            batch: 64,
            classes: 100,
            threads: 2,
            seed: 7,
        }
    }
}

/// One network on one kernel path with its synthetic batch, single query and optimizer.
pub struct NetBench {
    net: LeNet,
    single: LeNet,
    x: Tensor,
    y: Tensor,
    x1: Tensor,
    optimizer: TrainOptimizer,
}

impl NetBench {
    /// `spec` with seeded weights on `path`, a seeded batch and a seeded single query.
    pub fn new(spec: NetSpec, path: ConvPath, s: NetBenchSettings) -> Result<NetBench> {
        let (net, vm) = seeded_net(spec, s.classes, s.seed)?;
        let net = net.with_path(path).with_threads(s.threads);
        let mut rng = ChaCha8Rng::seed_from_u64(s.seed ^ 0x5eed);
        let (x, y) = synthetic_batch(&mut rng, s.batch, spec.in_channels, s.classes)?;
        let (x1, _) = synthetic_batch(&mut rng, 1, spec.in_channels, s.classes)?;
        let optimizer = match path {
            ConvPath::Stock => {
                TrainOptimizer::Stock(AdamW::new(vm.all_vars(), ParamsAdamW::default())?)
            }
            ConvPath::Fast => {
                TrainOptimizer::Fast(FusedAdamW::new(vm.all_vars(), ParamsAdamW::default())?)
            }
        };
        let single = net.clone().with_threads(1);
        Ok(NetBench {
            net,
            single,
            x,
            y,
            x1,
            optimizer,
        })
    }

    /// Samples in the batch.
    pub fn batch(&self) -> usize {
        self.x.dims()[0]
    }

    /// One training step on the batch: forward, cross-entropy, backward, optimizer step.
    /// Returns the loss before the step (a scalar tensor).
    pub fn train_step(&mut self) -> Result<Tensor> {
        let loss = candle_nn::loss::cross_entropy(&self.net.forward(&self.x)?, &self.y)?;
        match &mut self.optimizer {
            TrainOptimizer::Stock(o) => o.backward_step(&loss)?,
            TrainOptimizer::Fast(o) => o.backward_step(&loss)?,
        }
        Ok(loss)
    }

    /// The forward pass on the batch, on the benchmark's threads; returns the logits.
    pub fn infer_batch(&self) -> Result<Tensor> {
        self.net.forward(&self.x)
    }

    /// The forward pass on the single query, on one thread; returns the logits.
    pub fn infer_one(&self) -> Result<Tensor> {
        self.single.forward(&self.x1)
    }
}

/// One localization's networks: `f_w`, `f_v` and `f_wv` forwards and softmaxes on one query,
/// fast kernels, one thread.
pub struct Localization {
    runs: Vec<(LeNet, Tensor)>,
}

impl Localization {
    /// The three networks for queries of `photos` photos over `classes` cells, seeded.
    pub fn new(photos: usize, classes: usize, seed: u64) -> Result<Localization> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x10ca);
        let mut runs = Vec::new();
        for kind in NetKind::ALL {
            let spec = NetSpec::new(kind, photos);
            let (net, _vm) = seeded_net(spec, classes, seed)?;
            let (x, _) = synthetic_batch(&mut rng, 1, spec.in_channels, classes)?;
            runs.push((net.with_path(ConvPath::Fast).with_threads(1), x));
        }
        Ok(Localization { runs })
    }

    /// Runs the three networks on the query; returns their probability vectors.
    pub fn run(&self) -> Result<Vec<Tensor>> {
        self.runs
            .iter()
            .map(|(net, x)| candle_nn::ops::softmax_last_dim(&net.forward(x)?))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tiny() -> NetBenchSettings {
        NetBenchSettings {
            batch: 2,
            classes: 5,
            threads: 2,
            seed: 1,
        }
    }

    #[test]
    fn both_paths_train_and_infer_the_same_function_of_the_same_seeded_data() {
        let spec = NetSpec::new(NetKind::Wifi, 4);
        let mut stock = NetBench::new(spec, ConvPath::Stock, tiny()).unwrap();
        let mut fast = NetBench::new(spec, ConvPath::Fast, tiny()).unwrap();
        assert_eq!(fast.batch(), 2);
        let logits = |t: Tensor| t.flatten_all().unwrap().to_vec1::<f32>().unwrap();
        let (a, b) = (
            logits(stock.infer_batch().unwrap()),
            logits(fast.infer_batch().unwrap()),
        );
        assert_eq!(a.len(), 2 * 5);
        for (a, b) in a.iter().zip(&b) {
            assert!((a - b).abs() < 1e-4, "{a} {b}");
        }
        assert_eq!(fast.infer_one().unwrap().dims(), &[1, 5]);
        // The loss of a 5-way classifier near its start is about ln 5; a step lowers it.
        let loss = |t: Tensor| t.to_scalar::<f32>().unwrap();
        let first = loss(fast.train_step().unwrap());
        assert!((first - 5f32.ln()).abs() < 1.0, "{first}");
        let mut later = first;
        for _ in 0..5 {
            later = loss(fast.train_step().unwrap());
        }
        assert!(later < first, "{first} → {later}");
        assert!(loss(stock.train_step().unwrap()).is_finite());
    }

    #[test]
    fn a_localization_gives_three_probability_vectors() {
        let loc = Localization::new(4, 5, 1).unwrap();
        let p = loc.run().unwrap();
        assert_eq!(p.len(), 3);
        for p in p {
            let v = p.flatten_all().unwrap().to_vec1::<f32>().unwrap();
            assert_eq!(v.len(), 5);
            assert!((v.iter().sum::<f32>() - 1.0).abs() < 1e-5, "{v:?}");
        }
    }
}
