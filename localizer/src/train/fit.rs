//! Training one network: seeded initialization and shuffles, AdamW on mini-batches of
//! cross-entropy, validation after every epoch, early stopping on the validation loss, and
//! the best epoch's weights kept.

use super::association::{Association, Sample};
use super::TrainSettings;
use crate::dataset::Dataset;
use crate::model::{InputBuilder, ModelConfig, Network, TrainResult};
use crate::nets::NetKind;
use candle_core::{DType, Device, Module, Tensor, Var};
use candle_nn::{AdamW, Optimizer, ParamsAdamW};
use rand::seq::SliceRandom;
use rand::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Instant;

/// Samples per forward pass when evaluating.
const EVAL_BATCH: usize = 128;
/// Smallest drop of the validation loss that counts as better, in nats.
const MIN_IMPROVEMENT: f64 = 1e-6;

/// How one epoch went.
#[derive(Debug, Clone, PartialEq)]
pub struct EpochReport {
    /// The network being trained.
    pub net: NetKind,
    /// The epoch, 1-based.
    pub epoch: usize,
    /// Most epochs.
    pub epochs: usize,
    /// Mean training cross-entropy over the epoch, in nats.
    pub train_loss: f64,
    /// Training accuracy over the epoch.
    pub train_accuracy: f64,
    /// Validation cross-entropy after the epoch, in nats.
    pub val_loss: Option<f64>,
    /// Validation accuracy after the epoch.
    pub val_accuracy: Option<f64>,
    /// Whether these are the best weights so far (kept).
    pub best: bool,
    /// Training throughput over the epoch (features, forward, backward, update), in
    /// samples per second.
    pub samples_per_s: f64,
    /// Share of the epoch's training time spent making the inputs (features, photo planes,
    /// batch tensors).
    pub input_share: f64,
}

/// What a network is trained on: the survey, its records in the model's AP columns, and the
/// association's groups and samples.
pub struct TrainData<'a> {
    /// The survey.
    pub data: &'a Dataset,
    /// Each record's RSSI in the model's K columns, row-major.
    pub aligned: Vec<Vec<i16>>,
    /// Groups and samples.
    pub assoc: &'a Association,
    /// The model being trained.
    pub config: &'a ModelConfig,
}

impl TrainData<'_> {
    /// The inputs and labels of `samples` for `net`, as one batch; the samples are shared out
    /// among `inputs` (one builder per thread; each sample is made alone, so the batch does
    /// not depend on the number of threads).
    fn batch(
        &self,
        inputs: &mut [InputBuilder],
        net: NetKind,
        samples: &[Sample],
    ) -> candle_core::Result<(Tensor, Tensor)> {
        let n = inputs[0].sample_len(net);
        let side = inputs[0].side();
        let mut buf = vec![0f32; samples.len() * n];
        let per = samples.len().div_ceil(inputs.len()).max(1);
        if inputs.len() == 1 || samples.len() < 2 * inputs.len() {
            self.fill(&mut inputs[0], net, samples, &mut buf);
        } else {
            std::thread::scope(|scope| {
                for ((part, out), input) in samples
                    .chunks(per)
                    .zip(buf.chunks_mut(per * n))
                    .zip(inputs.iter_mut())
                {
                    scope.spawn(move || self.fill(input, net, part, out));
                }
            });
        }
        let ch = net.in_channels(self.config.photos_per_query.unwrap_or(0));
        let x = Tensor::from_vec(buf, (samples.len(), ch, side, side), &Device::Cpu)?;
        let labels: Vec<u32> = samples.iter().map(|s| s.cell as u32).collect();
        let y = Tensor::from_vec(labels, samples.len(), &Device::Cpu)?;
        Ok((x, y))
    }

    /// Writes the inputs of `samples` for `net` into `out`, one after the other.
    fn fill(&self, input: &mut InputBuilder, net: NetKind, samples: &[Sample], out: &mut [f32]) {
        let (k, m) = (self.config.k, self.config.scans_per_query);
        let n = input.sample_len(net);
        let nh = self.data.manifest.not_heard;
        for (s, out) in samples.iter().zip(out.chunks_exact_mut(n)) {
            let g = self.assoc.scan_groups[s.scans];
            let rssi = &self.aligned[g.record][g.start * k..(g.start + m) * k];
            let photos = s.photos.map(|p| {
                let pg = &self.assoc.photo_groups[p];
                let ph = self.data.records[pg.record]
                    .photos
                    .as_ref()
                    .expect("photo groups come from records with photos");
                (ph, pg.photos.as_slice())
            });
            input.fill(net, rssi, nh, photos, out);
        }
    }
}

/// Number of right answers of `logits` for labels `y`.
fn right_answers(logits: &Tensor, y: &Tensor) -> candle_core::Result<usize> {
    Ok(logits
        .argmax(1)?
        .eq(y)?
        .to_dtype(DType::U32)?
        .sum_all()?
        .to_scalar::<u32>()? as usize)
}

/// Sum of the cross-entropy and number of right answers of `logits` for labels `y`.
fn score(logits: &Tensor, y: &Tensor) -> candle_core::Result<(f64, usize)> {
    let n = y.dims1()?;
    let loss = candle_nn::loss::cross_entropy(logits, y)?.to_scalar::<f32>()? as f64;
    Ok((loss * n as f64, right_answers(logits, y)?))
}

/// Mean loss and accuracy of `net` over `samples`; `None` when there are none.
fn evaluate(
    td: &TrainData,
    input: &mut [InputBuilder],
    kind: NetKind,
    net: &impl Module,
    samples: &[Sample],
) -> candle_core::Result<Option<(f64, f64)>> {
    if samples.is_empty() {
        return Ok(None);
    }
    let (mut loss, mut right) = (0.0, 0);
    for chunk in samples.chunks(EVAL_BATCH) {
        let (x, y) = td.batch(input, kind, chunk)?;
        let (l, r) = score(&net.forward(&x)?.detach(), &y)?;
        loss += l;
        right += r;
    }
    let n = samples.len() as f64;
    Ok(Some((loss / n, right as f64 / n)))
}

/// Trains network `kind` on `td` with `settings`, reporting each epoch to `progress`.
pub fn fit(
    kind: NetKind,
    td: &TrainData,
    settings: &TrainSettings,
    progress: &mut dyn FnMut(&EpochReport),
) -> candle_core::Result<(Network, TrainResult)> {
    let c = td.config;
    // One generator stream per network: its weights and shuffles do not depend on which
    // other networks are trained.
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    rng.set_stream(1 + kind as u64);
    let photos = c.photos_per_query.unwrap_or(0);
    let (mut network, vars) =
        Network::seeded(kind, photos, c.input_side, c.n_cells, rng.next_u64())?;
    let threads = settings
        .threads
        .unwrap_or_else(crate::nets::ops::default_threads)
        .max(1);
    network.net = network.net.with_threads(threads);
    let mut named: Vec<(String, Var)> = vars
        .data()
        .lock()
        .map_err(|_| candle_core::Error::Msg("variable store poisoned".into()))?
        .iter()
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect();
    named.sort_by(|a, b| a.0.cmp(&b.0));
    let params = ParamsAdamW {
        lr: settings.learning_rate,
        weight_decay: settings.weight_decay,
        ..Default::default()
    };
    let mut opt = AdamW::new(named.iter().map(|(_, v)| v.clone()).collect(), params)?;
    let mut input = vec![InputBuilder::for_model(c); threads];
    let train = &td.assoc.train;
    let val = &td.assoc.val;
    let mut order: Vec<usize> = (0..train.len()).collect();
    let mut result = TrainResult {
        train_samples: train.len(),
        val_samples: val.len(),
        ..Default::default()
    };
    let mut best: Option<(f64, Vec<Tensor>)> = None;
    let mut stale = 0;
    let batch_size = settings.batch_size.max(1);
    for epoch in 1..=settings.epochs {
        order.shuffle(&mut rng);
        let start = Instant::now();
        let (mut loss, mut right) = (0.0, 0);
        let mut input_s = 0.0;
        let mut samples = Vec::with_capacity(batch_size);
        for chunk in order.chunks(batch_size) {
            samples.clear();
            samples.extend(chunk.iter().map(|&i| train[i]));
            let made = Instant::now();
            let (x, y) = td.batch(&mut input, kind, &samples)?;
            input_s += made.elapsed().as_secs_f64();
            let logits = network.net.forward(&x)?;
            let l = candle_nn::loss::cross_entropy(&logits, &y)?;
            opt.backward_step(&l)?;
            loss += l.to_scalar::<f32>()? as f64 * samples.len() as f64;
            right += right_answers(&logits.detach(), &y)?;
        }
        let seconds = start.elapsed().as_secs_f64();
        let n = train.len().max(1) as f64;
        let evaluated = evaluate(td, &mut input, kind, &network.net, val)?;
        let is_best = match (&best, evaluated) {
            (_, None) => true,
            (None, Some(_)) => true,
            (Some((b, _)), Some((v, _))) => v < b - MIN_IMPROVEMENT,
        };
        if is_best {
            let snapshot = named
                .iter()
                .map(|(_, v)| v.as_tensor().copy())
                .collect::<candle_core::Result<Vec<_>>>()?;
            best = Some((evaluated.map_or(f64::INFINITY, |e| e.0), snapshot));
            stale = 0;
            result.best_epoch = epoch;
            result.train_loss = loss / n;
            result.train_accuracy = right as f64 / n;
            result.val_loss = evaluated.map(|e| e.0);
            result.val_accuracy = evaluated.map(|e| e.1);
        } else {
            stale += 1;
        }
        result.epochs_run = epoch;
        progress(&EpochReport {
            net: kind,
            epoch,
            epochs: settings.epochs,
            train_loss: loss / n,
            train_accuracy: right as f64 / n,
            val_loss: evaluated.map(|e| e.0),
            val_accuracy: evaluated.map(|e| e.1),
            best: is_best,
            samples_per_s: train.len() as f64 / seconds.max(1e-9),
            input_share: input_s / seconds.max(1e-9),
        });
        if stale >= settings.patience.max(1) {
            break;
        }
    }
    if let Some((_, snapshot)) = best {
        for ((_, var), t) in named.iter().zip(&snapshot) {
            var.set(t)?;
        }
    }
    network.tensors = crate::nets::init::sorted_tensors(&vars);
    Ok((network, result))
}
