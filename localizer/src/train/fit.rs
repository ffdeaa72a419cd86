//! Training one network: seeded initialization and shuffles, AdamW on mini-batches of
//! cross-entropy over augmented samples, validation after every epoch, early stopping and the
//! kept epoch by the selection rule (or the mean of the last epochs' weights where it
//! validates better), then temperature scaling on the held-out samples.

use super::association::{Association, Sample, ScanGroup};
use super::augment::{move_aps, perturb_photos, perturb_wifi, sample_key, SampleRng};
use super::calibrate::{calibrate, near_cells, NEAR_M};
use super::{LrSchedule, Selection, TrainSettings};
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
/// Smallest drop of the mean validation error that counts as better, in metres (a
/// millimetre: below any cell spacing, above rounding).
const MIN_ERROR_IMPROVEMENT_M: f64 = 1e-3;
/// Stream of the validation samples' fixed perturbations, apart from the training streams.
const VAL_STREAM: u64 = 1 << 32;
/// Streams between one ensemble member of a network and the next: past the three networks'
/// streams, so that member 0 keeps the streams a network had before ensembles (its training
/// is the same) and each member's differ from every other network's.
const MEMBER_STREAMS: u64 = 4;
/// Batches made ahead of the one being trained on.
const PREFETCH_BATCHES: usize = 2;

/// How one epoch went.
#[derive(Debug, Clone, PartialEq)]
pub struct EpochReport {
    /// The network being trained.
    pub net: NetKind,
    /// Which of its ensemble members (0-based).
    pub member: usize,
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
    /// Mean validation error distance of the argmax cell after the epoch, in metres.
    pub val_error_m: Option<f64>,
    /// Whether these are the best weights so far (kept).
    pub best: bool,
    /// The learning rate of the epoch's last step (warm-up and schedule applied).
    pub learning_rate: f64,
    /// Training throughput over the epoch (features, forward, backward, update), in
    /// samples per second.
    pub samples_per_s: f64,
    /// Share of the epoch's training time spent waiting for the inputs (features, photo
    /// planes, batch tensors), which are made ahead while the network trains.
    pub input_share: f64,
}

/// What a network is trained on: the survey, its records in the model's AP columns, and the
/// association's groups and samples.
pub struct TrainData<'a> {
    /// The survey.
    pub data: &'a Dataset,
    /// Each record's RSSI in the model's K columns, row-major.
    pub aligned: Vec<Vec<i16>>,
    /// Groups and samples, one association per validation fold: ensemble member `i` trains
    /// on fold `i` when there are several, else every network on the one (the groups are
    /// the same in every fold; the samples differ).
    pub folds: &'a [Association],
    /// The model being trained.
    pub config: &'a ModelConfig,
}

impl TrainData<'_> {
    /// The groups and samples ensemble member `member` trains on.
    pub fn fold(&self, member: usize) -> &Association {
        &self.folds[member % self.folds.len()]
    }

    /// The inputs and labels of `samples` for `net`, as one batch, sample `i` perturbed by
    /// the generator of `keys[i]` (no perturbation when `keys` is empty); the samples are
    /// shared out among `inputs` (one builder per thread; each sample is made alone, so the
    /// batch does not depend on the number of threads).
    fn batch(
        &self,
        inputs: &mut [InputBuilder],
        net: NetKind,
        samples: &[Sample],
        keys: &[u64],
        donors: &[Vec<ScanGroup>],
    ) -> candle_core::Result<(Tensor, Tensor)> {
        let n = inputs[0].sample_len(net);
        let side = inputs[0].side();
        let mut buf = vec![0f32; samples.len() * n];
        let per = samples.len().div_ceil(inputs.len()).max(1);
        if inputs.len() == 1 || samples.len() < 2 * inputs.len() {
            self.fill(&mut inputs[0], net, samples, keys, donors, &mut buf);
        } else {
            std::thread::scope(|scope| {
                for (i, ((part, out), input)) in samples
                    .chunks(per)
                    .zip(buf.chunks_mut(per * n))
                    .zip(inputs.iter_mut())
                    .enumerate()
                {
                    let keys = keys.get(i * per..(i * per + part.len())).unwrap_or(&[]);
                    scope.spawn(move || self.fill(input, net, part, keys, donors, out));
                }
            });
        }
        let ch = net.in_channels(self.config.photos_per_query.unwrap_or(0));
        let x = Tensor::from_vec(buf, (samples.len(), ch, side, side), &Device::Cpu)?;
        let labels: Vec<u32> = samples.iter().map(|s| s.cell as u32).collect();
        let y = Tensor::from_vec(labels, samples.len(), &Device::Cpu)?;
        Ok((x, y))
    }

    /// Writes the inputs of `samples` for `net` into `out`, one after the other, each
    /// perturbed by its key's generator when `keys` has one per sample, a moved AP's readings
    /// taken from `donors` of the sample's cell ([`move_donors`]; empty: no AP moves).
    fn fill(
        &self,
        input: &mut InputBuilder,
        net: NetKind,
        samples: &[Sample],
        keys: &[u64],
        donors: &[Vec<ScanGroup>],
        out: &mut [f32],
    ) {
        let (k, m) = (self.config.k, self.config.scans_per_query);
        let n = input.sample_len(net);
        let nh = self.data.manifest.not_heard;
        let side = input.side();
        let t = &self.config.training;
        let augment = keys.len() == samples.len();
        let mut rssi_buf = Vec::new();
        let mut scratch = Vec::new();
        for (i, (s, out)) in samples.iter().zip(out.chunks_exact_mut(n)).enumerate() {
            let g = self.folds[0].scan_groups[s.scans];
            let mut rssi = &self.aligned[g.record][g.start * k..(g.start + m) * k];
            let mut rng = augment.then(|| SampleRng::new(keys[i]));
            if let Some(rng) = rng.as_mut().filter(|_| net.uses_wifi()) {
                rssi_buf.clear();
                rssi_buf.extend_from_slice(rssi);
                if let Some(from) = donors.get(s.cell) {
                    move_aps(&mut rssi_buf, k, from, &self.aligned, &t.wifi_augment, rng);
                }
                let floor = t.features.floor_dbm;
                perturb_wifi(&mut rssi_buf, k, nh, floor, &t.wifi_augment, rng);
                rssi = &rssi_buf;
            }
            let photos = s.photos.map(|p| {
                let pg = &self.folds[0].photo_groups[p];
                let ph = self.data.records[pg.record]
                    .photos
                    .as_ref()
                    .expect("photo groups come from records with photos");
                (ph, pg.photos.as_slice())
            });
            input.fill(net, rssi, nh, photos, out);
            let photos = photos.filter(|_| net.uses_photos());
            if let (Some(rng), Some((_, idx))) = (rng.as_mut(), photos) {
                let len = 3 * idx.len() * side * side;
                let at = out.len() - len;
                perturb_photos(
                    &mut out[at..],
                    side,
                    idx.len(),
                    &t.photo_augment,
                    rng,
                    &mut scratch,
                );
            }
        }
    }

    /// Hands the batches of `plan` to `each` in order, as [`TrainData::batch`] makes them,
    /// made up to [`PREFETCH_BATCHES`] ahead on a thread of their own while `each` works;
    /// returns the seconds `each` waited for them. The kernels leave part of the second
    /// core idle (their two-thread speed-up is about 1.35×): making inputs fills it.
    fn made_ahead(
        &self,
        inputs: &mut [InputBuilder],
        net: NetKind,
        plan: &[Batch],
        donors: &[Vec<ScanGroup>],
        mut each: impl FnMut(&Batch, Tensor, Tensor) -> candle_core::Result<()>,
    ) -> candle_core::Result<f64> {
        std::thread::scope(|scope| {
            let (tx, rx) = std::sync::mpsc::sync_channel(PREFETCH_BATCHES);
            scope.spawn(move || {
                for b in plan {
                    if tx
                        .send(self.batch(inputs, net, &b.samples, &b.keys, donors))
                        .is_err()
                    {
                        break;
                    }
                }
            });
            let mut waited = 0.0;
            for b in plan {
                let start = Instant::now();
                let made = rx.recv().map_err(|_| {
                    candle_core::Error::Msg("the thread making the inputs stopped".into())
                })?;
                waited += start.elapsed().as_secs_f64();
                let (x, y) = made?;
                each(b, x, y)?;
            }
            Ok(waited)
        })
    }

    /// For each cell, the training scan groups of `fold` (deduplicated, in index order) of
    /// the other cells of its floor or area within [`WifiAugment::ap_move_m`]: where a
    /// moved AP's readings are taken from. Empty when `net` moves no AP.
    ///
    /// [`WifiAugment::ap_move_m`]: crate::settings::recipe::WifiAugment::ap_move_m
    fn move_donors(&self, net: NetKind, fold: &Association) -> Vec<Vec<ScanGroup>> {
        let a = &self.config.training.wifi_augment;
        if !(net.uses_wifi() && a.ap_move_max > 0.0) {
            return Vec::new();
        }
        let cells = &self.config.cells;
        let mut own: Vec<Vec<usize>> = vec![Vec::new(); cells.len()];
        for s in &fold.train {
            own[s.cell].push(s.scans);
        }
        for groups in &mut own {
            groups.sort_unstable();
            groups.dedup();
        }
        cells
            .iter()
            .enumerate()
            .map(|(c, here)| {
                cells
                    .iter()
                    .enumerate()
                    .filter(|&(d, there)| {
                        d != c
                            && here.area == there.area
                            && (here.x_m - there.x_m).hypot(here.y_m - there.y_m) <= a.ap_move_m
                    })
                    .flat_map(|(d, _)| own[d].iter().map(|&g| fold.scan_groups[g]))
                    .collect()
            })
            .collect()
    }

    /// Whether training samples are perturbed at all.
    fn augments(&self, net: NetKind) -> bool {
        let t = &self.config.training;
        (net.uses_wifi() && t.wifi_augment.is_active())
            || (net.uses_photos() && t.photo_augment.is_active())
    }
}

/// The samples of one mini-batch and their perturbation keys (none: unperturbed).
struct Batch {
    samples: Vec<Sample>,
    keys: Vec<u64>,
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

/// The soft training targets of [`TrainSettings::label_spread_m`] `spread_m` over `cells`,
/// one row per surveyed cell (N × N, rows summing to 1); `None` for σ = 0, one-hot targets.
/// Cells of another floor or area get no share, whatever their plan distance.
pub fn soft_targets(
    cells: &[crate::dataset::Cell],
    spread_m: f64,
) -> candle_core::Result<Option<Tensor>> {
    if spread_m <= 0.0 {
        return Ok(None);
    }
    let n = cells.len();
    let mut q = vec![0f32; n * n];
    for (a, row) in cells.iter().zip(q.chunks_exact_mut(n)) {
        let w: Vec<f64> = cells
            .iter()
            .map(|b| {
                if a.area != b.area {
                    return 0.0;
                }
                let d2 = (a.x_m - b.x_m).powi(2) + (a.y_m - b.y_m).powi(2);
                (-d2 / (2.0 * spread_m * spread_m)).exp()
            })
            .collect();
        let sum: f64 = w.iter().sum();
        for (o, w) in row.iter_mut().zip(&w) {
            *o = (w / sum) as f32;
        }
    }
    Ok(Some(Tensor::from_vec(q, (n, n), &Device::Cpu)?))
}

/// Mean cross-entropy of `logits` against the soft targets `q` (one row per sample):
/// −Σ_j q_j log softmax(logits)_j.
fn soft_cross_entropy(logits: &Tensor, q: &Tensor) -> candle_core::Result<Tensor> {
    let log_p = candle_nn::ops::log_softmax(logits, 1)?;
    (log_p * q)?.sum(1)?.neg()?.mean_all()
}

/// Validation figures of one epoch.
#[derive(Debug, Clone, Copy)]
struct Validation {
    /// Mean cross-entropy, in nats.
    loss: f64,
    /// Share classified right.
    accuracy: f64,
    /// Mean distance between the argmax cell's centre and the true cell's, in metres.
    error_m: f64,
}

/// Validation figures of `net` over the samples of `held` (perturbed by its keys, if any,
/// moved APs taken from `donors`; `None` when there are no samples) and, with `keep_logits`,
/// every sample's logits in order (else none).
fn evaluate(
    td: &TrainData,
    input: &mut [InputBuilder],
    kind: NetKind,
    net: &impl Module,
    held: &Batch,
    donors: &[Vec<ScanGroup>],
    keep_logits: bool,
) -> candle_core::Result<(Option<Validation>, Vec<f32>)> {
    let (samples, keys) = (&held.samples, &held.keys);
    let mut logits = Vec::new();
    if samples.is_empty() {
        return Ok((None, logits));
    }
    let cells = &td.config.cells;
    let (mut loss, mut right, mut error) = (0.0, 0, 0.0);
    let plan: Vec<Batch> = samples
        .chunks(EVAL_BATCH)
        .enumerate()
        .map(|(i, chunk)| Batch {
            samples: chunk.to_vec(),
            keys: keys
                .get(i * EVAL_BATCH..i * EVAL_BATCH + chunk.len())
                .unwrap_or(&[])
                .to_vec(),
        })
        .collect();
    td.made_ahead(input, kind, &plan, donors, |batch, x, y| {
        let out = net.forward(&x)?.detach();
        let (l, r) = score(&out, &y)?;
        loss += l;
        right += r;
        let picks = out.argmax(1)?.to_vec1::<u32>()?;
        for (s, &p) in batch.samples.iter().zip(&picks) {
            let (a, b) = (&cells[s.cell], &cells[p as usize]);
            error += (a.x_m - b.x_m).hypot(a.y_m - b.y_m);
        }
        if keep_logits {
            logits.extend(out.flatten_all()?.to_vec1::<f32>()?);
        }
        Ok(())
    })?;
    let n = samples.len() as f64;
    let v = Validation {
        loss: loss / n,
        accuracy: right as f64 / n,
        error_m: error / n,
    };
    Ok((Some(v), logits))
}

/// A copy of the variables' current values, in `named`'s order.
fn weights_now(named: &[(String, Var)]) -> candle_core::Result<Vec<Tensor>> {
    named.iter().map(|(_, v)| v.as_tensor().copy()).collect()
}

/// Records the kept weights' validation figures in `result`.
fn record_validation(result: &mut TrainResult, v: Option<Validation>) {
    result.val_loss = v.map(|e| e.loss);
    result.val_accuracy = v.map(|e| e.accuracy);
    result.val_error_m = v.map(|e| e.error_m);
}

/// Whether validation figures `v` beat the best so far, `best`, by the rule `selection`
/// (without validation, every epoch is the best: the last is kept).
fn is_better(selection: Selection, v: Option<Validation>, best: Option<Validation>) -> bool {
    let (Some(v), Some(b)) = (v, best) else {
        return true;
    };
    match selection {
        Selection::Last => true,
        Selection::ValLoss => v.loss < b.loss - MIN_IMPROVEMENT,
        Selection::ValError => {
            v.error_m < b.error_m - MIN_ERROR_IMPROVEMENT_M
                || ((v.error_m - b.error_m).abs() <= MIN_ERROR_IMPROVEMENT_M
                    && v.loss < b.loss - MIN_IMPROVEMENT)
        }
    }
}

/// Trains ensemble member `member` of network `kind` on `td` with `settings`, reporting
/// each epoch to `progress`.
pub fn fit(
    kind: NetKind,
    member: usize,
    td: &TrainData,
    settings: &TrainSettings,
    progress: &mut dyn FnMut(&EpochReport),
) -> candle_core::Result<(Network, TrainResult)> {
    let c = td.config;
    // One generator stream per network and member: its weights, shuffles and perturbations
    // do not depend on which other networks are trained. (The held-out samples' fixed
    // perturbations are the network's, the same for all its members.)
    let stream = kind as u64 + MEMBER_STREAMS * member as u64;
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    rng.set_stream(1 + stream);
    let photos = c.photos_per_query.unwrap_or(0);
    let (mut network, vars) = Network::seeded(
        kind,
        member,
        photos,
        c.input_side,
        c.n_cells,
        rng.next_u64(),
    )?;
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
    let train = &td.fold(member).train;
    let val = &td.fold(member).val;
    let mut order: Vec<usize> = (0..train.len()).collect();
    let mut result = TrainResult {
        train_samples: train.len(),
        val_samples: val.len(),
        ..Default::default()
    };
    // The best epoch so far: its validation figures, weights and held-out logits.
    let mut best: Option<(Option<Validation>, Vec<Tensor>, Vec<f32>)> = None;
    let mut stale = 0;
    let batch_size = settings.batch_size.max(1);
    let augment = td.augments(kind);
    let donors = td.move_donors(kind, td.fold(member));
    // The held-out samples are perturbed as training ones are, but with draws fixed for the
    // whole run: selection and calibration see the conditions the network is trained for,
    // and every epoch is judged on the same inputs.
    let val_keys: Vec<u64> = if augment {
        (0..val.len() as u64)
            .map(|i| sample_key(settings.seed, VAL_STREAM + kind as u64, 0, i))
            .collect()
    } else {
        Vec::new()
    };
    let held = Batch {
        samples: val.clone(),
        keys: val_keys,
    };
    // The held-out samples' figures of the weights now in `net`, and their logits for
    // calibration.
    let held_out = |input: &mut [InputBuilder], net: &crate::nets::LeNet| {
        evaluate(td, input, kind, net, &held, &donors, settings.calibrate)
    };
    let targets = soft_targets(&c.cells, settings.label_spread_m)?;
    let warmup_steps = settings.warmup_epochs * train.len().div_ceil(batch_size);
    let total_steps = settings.epochs * train.len().div_ceil(batch_size);
    let mut step = 0usize;
    // The weights after each of the last `average_epochs` epochs run, oldest first.
    let mut recent: std::collections::VecDeque<Vec<Tensor>> = Default::default();
    let mut lr = settings.learning_rate;
    for epoch in 1..=settings.epochs {
        order.shuffle(&mut rng);
        let start = Instant::now();
        let (mut loss, mut right) = (0.0, 0);
        let mut input_s = 0.0;
        // The epoch's batches in training order, each sample's perturbation keyed by its
        // index and the epoch: what a batch holds does not depend on when it is made.
        let plan: Vec<Batch> = order
            .chunks(batch_size)
            .map(|chunk| Batch {
                samples: chunk.iter().map(|&i| train[i]).collect(),
                keys: if augment {
                    chunk
                        .iter()
                        .map(|&i| sample_key(settings.seed, stream, epoch as u64, i as u64))
                        .collect()
                } else {
                    Vec::new()
                },
            })
            .collect();
        input_s += td.made_ahead(&mut input, kind, &plan, &donors, |batch, x, y| {
            if warmup_steps > 0 || settings.lr_schedule != LrSchedule::Constant {
                lr = settings.learning_rate
                    * settings.lr_schedule.share(step, warmup_steps, total_steps);
                opt.set_learning_rate(lr);
            }
            step += 1;
            let logits = network.net.forward(&x)?;
            let l = match &targets {
                None => candle_nn::loss::cross_entropy(&logits, &y)?,
                Some(q) => soft_cross_entropy(&logits, &q.index_select(&y, 0)?)?,
            };
            opt.backward_step(&l)?;
            loss += l.to_scalar::<f32>()? as f64 * batch.samples.len() as f64;
            right += right_answers(&logits.detach(), &y)?;
            Ok(())
        })?;
        let seconds = start.elapsed().as_secs_f64();
        let n = train.len().max(1) as f64;
        // With calibration, the epoch's held-out logits are kept with its weights, so that the
        // temperature is fitted without another pass.
        let (evaluated, logits) = held_out(&mut input, &network.net)?;
        let is_best = is_better(
            settings.selection,
            evaluated,
            best.as_ref().and_then(|b| b.0),
        );
        if is_best {
            best = Some((evaluated, weights_now(&named)?, logits));
            stale = 0;
            result.best_epoch = epoch;
            result.train_loss = loss / n;
            result.train_accuracy = right as f64 / n;
            record_validation(&mut result, evaluated);
        } else {
            stale += 1;
        }
        result.epochs_run = epoch;
        if settings.average_epochs > 1 {
            if recent.len() == settings.average_epochs {
                recent.pop_front();
            }
            recent.push_back(weights_now(&named)?);
        }
        progress(&EpochReport {
            net: kind,
            member,
            epoch,
            epochs: settings.epochs,
            train_loss: loss / n,
            train_accuracy: right as f64 / n,
            val_loss: evaluated.map(|e| e.loss),
            val_accuracy: evaluated.map(|e| e.accuracy),
            val_error_m: evaluated.map(|e| e.error_m),
            best: is_best,
            learning_rate: lr,
            samples_per_s: train.len() as f64 / seconds.max(1e-9),
            input_share: input_s / seconds.max(1e-9),
        });
        if settings.selection != Selection::Last && stale >= settings.patience.max(1) {
            break;
        }
    }
    if recent.len() > 1 {
        let n = recent.len();
        let mut sum = recent.pop_front().expect("two or more");
        for later in &recent {
            sum = sum
                .iter()
                .zip(later)
                .map(|(a, b)| a + b)
                .collect::<candle_core::Result<Vec<_>>>()?;
        }
        let mean = sum
            .iter()
            .map(|t| t / n as f64)
            .collect::<candle_core::Result<Vec<_>>>()?;
        for ((_, var), t) in named.iter().zip(&mean) {
            var.set(t)?;
        }
        let (evaluated, logits) = held_out(&mut input, &network.net)?;
        if is_better(
            settings.selection,
            evaluated,
            best.as_ref().and_then(|b| b.0),
        ) {
            result.averaged_epochs = n;
            record_validation(&mut result, evaluated);
            best = Some((evaluated, mean, logits));
        }
    }
    if let Some((_, snapshot, logits)) = best {
        for ((_, var), t) in named.iter().zip(&snapshot) {
            var.set(t)?;
        }
        if settings.calibrate && !val.is_empty() {
            let labels: Vec<u32> = val.iter().map(|s| s.cell as u32).collect();
            let near = near_cells(&c.cells, NEAR_M);
            result.calibration = calibrate(&logits, c.n_cells, &labels)
                .map(|cal| cal.with_near(&logits, c.n_cells, &labels, &near));
        }
    }
    network.tensors = crate::nets::init::sorted_tensors(&vars);
    Ok((network, result))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dataset::Cell;

    fn cell(x_m: f64, y_m: f64, area: Option<&str>) -> Cell {
        Cell {
            id: format!("{x_m},{y_m}"),
            x_m,
            y_m,
            area: area.map(str::to_string),
        }
    }

    #[test]
    fn soft_targets_fall_with_distance_and_stay_on_the_floor() {
        let cells = [
            cell(0.0, 0.0, Some("3")),
            cell(1.5, 0.0, Some("3")),
            cell(6.0, 0.0, Some("3")),
            cell(0.0, 0.0, Some("5")),
        ];
        assert!(soft_targets(&cells, 0.0).unwrap().is_none());
        let q = soft_targets(&cells, 1.5)
            .unwrap()
            .unwrap()
            .to_vec2::<f32>()
            .unwrap();
        for row in &q {
            assert!((row.iter().sum::<f32>() - 1.0).abs() < 1e-6, "{row:?}");
        }
        // From cell 0: itself, then 1.5 m away (e^-0.5 of it), then 6 m (e^-8), never the
        // other floor's cell at the same plan position.
        assert!(q[0][0] > q[0][1] && q[0][1] > q[0][2] && q[0][2] > 0.0);
        assert!((q[0][1] / q[0][0] - (-0.5f32).exp()).abs() < 1e-5);
        assert_eq!(q[0][3], 0.0);
        assert_eq!(q[3], vec![0.0, 0.0, 0.0, 1.0]);
    }

    #[test]
    fn soft_cross_entropy_with_one_hot_targets_is_the_cross_entropy() {
        let logits = Tensor::new(&[[2.0f32, -1.0, 0.5], [0.1, 0.2, 3.0]], &Device::Cpu).unwrap();
        let y = Tensor::new(&[0u32, 2], &Device::Cpu).unwrap();
        let eye = Tensor::eye(3, DType::F32, &Device::Cpu).unwrap();
        let soft = soft_cross_entropy(&logits, &eye.index_select(&y, 0).unwrap())
            .unwrap()
            .to_scalar::<f32>()
            .unwrap();
        let hard = candle_nn::loss::cross_entropy(&logits, &y)
            .unwrap()
            .to_scalar::<f32>()
            .unwrap();
        assert!((soft - hard).abs() < 1e-6, "{soft} vs {hard}");
    }
}
