//! A whole training run: plan the model, associate the survey's groups, train the networks
//! (side by side, one lane a thread: [`train_in_lanes`]), write the model directory. An
//! interrupted run resumes: each finished network is kept in `OUT/.partial/` and reused by a
//! run of the same plan (training is deterministic, so the result is the same as an
//! uninterrupted run).

use super::association::associate;
use super::fit::{fit, EpochReport, TrainData};
use super::{plan, TrainSettings};
use crate::dataset::align::realign;
use crate::dataset::Dataset;
use crate::io::write_atomic;
use crate::model::{config_bytes, weights, Model, ModelError, Network, TrainResult, CONFIG_FILE};
use crate::nets::NetKind;
use std::fs;
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;

/// A training run that cannot go on: bad survey data, or a model directory problem (a
/// dataset's or a model's file error).
pub type TrainError = ModelError;

/// What a training run reports as it goes.
#[derive(Debug, Clone, PartialEq)]
pub enum Progress {
    /// A network starts training.
    Start {
        /// Which network.
        net: NetKind,
        /// Which of its ensemble members (0-based).
        member: usize,
        /// Training samples per epoch.
        train_samples: usize,
        /// Validation samples.
        val_samples: usize,
    },
    /// An epoch ended.
    Epoch(EpochReport),
    /// A network is done (or was taken from an interrupted run).
    Done {
        /// Which network.
        net: NetKind,
        /// Which of its ensemble members (0-based).
        member: usize,
        /// How it went.
        result: TrainResult,
        /// Whether it was taken from an interrupted run rather than trained now.
        resumed: bool,
    },
}

/// Trains a model on the survey `data` (read from `dir`, named in messages) in memory.
pub fn train(
    data: &Dataset,
    dir: &Path,
    settings: &TrainSettings,
    progress: &mut dyn FnMut(&Progress),
) -> Result<Model, TrainError> {
    run(data, dir, None, settings, progress)
}

/// Trains a model on the survey `data` (read from `dir`) and writes it into `out`, resuming
/// an interrupted run of the same plan there; refuses a directory that holds a model, and
/// one that is neither new, empty nor an interrupted training ([`crate::out_dir`]).
pub fn train_into(
    data: &Dataset,
    dir: &Path,
    out: &Path,
    settings: &TrainSettings,
    progress: &mut dyn FnMut(&Progress),
) -> Result<Model, TrainError> {
    if out.join(CONFIG_FILE).exists() {
        return Err(ModelError::new(
            out,
            "",
            "already holds a trained model; choose another directory or remove it",
        ));
    }
    crate::out_dir::check_out_dir(out, &crate::out_dir::MODEL)
        .map_err(|m| ModelError::new(out, "", m))?;
    run(data, dir, Some(out), settings, progress)
}

fn io_err(p: &Path, e: std::io::Error) -> ModelError {
    ModelError::new(p, "", format!("cannot write ({e})")).with_source(e)
}

fn run(
    data: &Dataset,
    dir: &Path,
    out: Option<&Path>,
    settings: &TrainSettings,
    progress: &mut dyn FnMut(&Progress),
) -> Result<Model, TrainError> {
    if let Err((field, msg)) = settings.check() {
        return Err(ModelError::new(
            out.unwrap_or(dir),
            format!("training.{field}"),
            msg,
        ));
    }
    let plan = plan(data, dir, settings)?;
    let mut config = plan.config;
    let visual = config.has_photos();
    // One validation fold per ensemble member when members hold out their own share.
    let n_folds = if settings.member_folds {
        settings.wifi_members.max(settings.visual_members).max(1)
    } else {
        1
    };
    let folds = (0..n_folds)
        .map(|f| associate(data, dir, settings, visual, f))
        .collect::<Result<Vec<_>, _>>()?;
    let map: Vec<Option<usize>> = plan.columns.iter().map(|&j| Some(j)).collect();
    let nh = data.manifest.not_heard;
    let td = TrainData {
        data,
        aligned: data
            .records
            .iter()
            .map(|r| realign(&r.rssi, &map, nh).values)
            .collect(),
        folds: &folds,
        config: &config,
    };
    let partial = out.map(|o| o.join(".partial"));
    if let Some(p) = &partial {
        fs::create_dir_all(p).map_err(|e| io_err(p, e))?;
        let plan_file = p.join("plan.json");
        let bytes = config_bytes(td.config);
        if plan_file.exists() {
            let old = fs::read(&plan_file).map_err(|e| io_err(&plan_file, e))?;
            if old != bytes {
                return Err(ModelError::new(
                    out.unwrap_or(p),
                    "",
                    "holds an interrupted training of another survey or other settings; \
                     remove it or choose another directory",
                ));
            }
        } else {
            write_atomic(&plan_file, &bytes).map_err(|e| io_err(&plan_file, e))?;
        }
    }
    let photos = td.config.photos_per_query.unwrap_or(0);
    let entries = &td.config.networks;
    // The networks an interrupted run finished.
    let cached: Vec<Option<(Network, TrainResult)>> = entries
        .iter()
        .map(|entry| {
            let p = partial.as_ref()?;
            let (kind, member) = (entry.name, entry.member);
            let w = p.join(&entry.file);
            let r = p.join(format!("{}.json", kind.member_name(member)));
            let result: TrainResult = serde_json::from_slice(&fs::read(&r).ok()?).ok()?;
            let (net, tensors) = weights::load(
                &w,
                kind.in_channels(photos),
                td.config.input_side,
                td.config.n_cells,
            )
            .ok()?;
            let network = Network {
                kind,
                member,
                net,
                tensors,
            };
            Some((network, result))
        })
        .collect();
    let place = out.unwrap_or(dir);
    let (networks, results): (Vec<_>, Vec<_>) =
        train_in_lanes(&td, cached, settings, place, partial.as_deref(), progress)?
            .into_iter()
            .unzip();
    drop(td);
    for (entry, r) in config.networks.iter_mut().zip(results) {
        entry.result = r;
    }
    let mut model = Model {
        config,
        networks,
        dir: Default::default(),
    };
    if let (Some(o), Some(p)) = (out, &partial) {
        model.save(o)?;
        fs::remove_dir_all(p).map_err(|e| io_err(p, e))?;
    }
    Ok(model)
}

/// A trained network, or why it could not be trained.
type Trained = Result<(Network, TrainResult), TrainError>;

/// What a lane tells the thread that reports progress.
enum LaneMessage {
    /// Network `.0` (its index among the model's networks) made progress.
    Progress(usize, Progress),
    /// Network `.0` is trained, or failed.
    Done(usize, Box<Trained>),
}

/// Trains every network `cached` does not hold, on lanes that run side by side, and returns
/// all of them in the model's order, or the first failure.
///
/// With `T` threads and `N` networks to train, `min(T, N)` lanes each train one network at
/// a time on `T / lanes` threads. A network's bytes do not depend on its thread count, so
/// neither do the model's (test `quick_run_reports_every_method_and_gives_the_same_bytes_on_one_and_two_threads`).
/// Lanes fill the cores better than threads within one network, whose optimizer, loss and
/// small layers run on one thread: on 2 cores the default run's four networks train in
/// 191 s against 247 s one after the other (BENCHMARKS.md, "Stop 22").
///
/// The networks that read photos, which take longest, are trained first ([`training_order`]).
/// Progress is reported, and finished networks are kept in `partial`, in that order, as if
/// one network were trained after the other: a network finished before its turn waits in
/// memory. So a run stopped at any report resumes with the same networks taken and trained
/// whatever the lanes did (test `the_same_seed_gives_the_same_model_bytes_and_an_interrupted_run_resumes_to_them`).
/// The networks taken from an interrupted run are reported first. After a failure, or when
/// the progress report panics, no lane starts another network.
fn train_in_lanes(
    td: &TrainData,
    cached: Vec<Option<(Network, TrainResult)>>,
    settings: &TrainSettings,
    place: &Path,
    partial: Option<&Path>,
    progress: &mut dyn FnMut(&Progress),
) -> Result<Vec<(Network, TrainResult)>, TrainError> {
    let entries = &td.config.networks;
    let todo: Vec<usize> = training_order(td.config)
        .into_iter()
        .filter(|&i| cached[i].is_none())
        .collect();
    let threads = settings
        .threads
        .unwrap_or_else(crate::nets::ops::default_threads)
        .max(1);
    let lanes = threads.min(todo.len()).max(1);
    let lane_settings = TrainSettings {
        threads: Some((threads / lanes).max(1)),
        ..settings.clone()
    };
    let next = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    let (tx, rx) = mpsc::channel();
    let mut done: Vec<Option<Trained>> = cached.into_iter().map(|c| c.map(Ok)).collect();
    for (i, taken) in done.iter().enumerate() {
        if let Some(Ok((_, result))) = taken {
            progress(&done_event(td, i, result, true));
        }
    }
    std::thread::scope(|scope| {
        for _ in 0..lanes {
            let tx = tx.clone();
            let (todo, next, stop, settings) = (&todo, &next, &stop, &lane_settings);
            scope.spawn(move || {
                while let Some(&i) = todo.get(next.fetch_add(1, Ordering::Relaxed)) {
                    if stop.load(Ordering::Relaxed) {
                        break;
                    }
                    let send = |p: Progress| {
                        // The receiver lives until every lane has ended.
                        let _ = tx.send(LaneMessage::Progress(i, p));
                    };
                    let trained = train_one(td, i, settings, place, &send);
                    let _ = tx.send(LaneMessage::Done(i, Box::new(trained)));
                }
            });
        }
        drop(tx);
        // Stops the lanes when the report panics, as well as when the run is over.
        let _stop = StopOnDrop(&stop);
        let mut turn = 0;
        let mut held: Vec<Vec<Progress>> = vec![Vec::new(); entries.len()];
        for message in rx {
            match message {
                LaneMessage::Progress(i, p) if todo.get(turn) == Some(&i) => progress(&p),
                LaneMessage::Progress(i, p) => held[i].push(p),
                LaneMessage::Done(i, trained) => done[i] = Some(*trained),
            }
            // The networks whose turn it is and that are trained: kept, then reported.
            while let Some(&i) = todo.get(turn) {
                let Some(trained) = done[i].take() else {
                    break;
                };
                let kept = trained.and_then(|n| keep(td, i, n, partial));
                let failed = kept.is_err();
                if let Ok((_, result)) = &kept {
                    progress(&done_event(td, i, result, false));
                }
                done[i] = Some(kept);
                if failed {
                    stop.store(true, Ordering::Relaxed);
                    turn = todo.len();
                    break;
                }
                turn += 1;
                if let Some(&n) = todo.get(turn) {
                    for p in held[n].drain(..) {
                        progress(&p);
                    }
                }
            }
        }
    });
    // The first failure in training order; else every network is there.
    for &i in &todo {
        if let Some(Err(_)) = &done[i] {
            return Err(done[i].take().and_then(Result::err).expect("a failure"));
        }
    }
    Ok(done
        .into_iter()
        .map(|d| d.expect("every network trained").expect("no failure"))
        .collect())
}

/// The order networks are trained in: those that read photos first (in the model's
/// order), as each takes about 1.5 to 2 times as long as an `f_w`, then the WiFi networks,
/// so that the lanes end near together (the default run's training: 191 s against 224 s in
/// the model's order; BENCHMARKS.md, "Stop 22").
fn training_order(config: &crate::model::ModelConfig) -> Vec<usize> {
    let mut order: Vec<usize> = (0..config.networks.len()).collect();
    order.sort_by_key(|&i| !config.networks[i].name.uses_photos());
    order
}

/// Sets its flag when dropped: at the end of the report loop, or when it unwinds.
struct StopOnDrop<'a>(&'a AtomicBool);

impl Drop for StopOnDrop<'_> {
    fn drop(&mut self) {
        self.0.store(true, Ordering::Relaxed);
    }
}

/// The report that network `i` of the model is done.
fn done_event(td: &TrainData, i: usize, result: &TrainResult, resumed: bool) -> Progress {
    let entry = &td.config.networks[i];
    Progress::Done {
        net: entry.name,
        member: entry.member,
        result: result.clone(),
        resumed,
    }
}

/// Trains network `i` of the model, reporting its progress to `send`; a failure of the
/// network is told of `place` (the model directory, or the survey's).
fn train_one(
    td: &TrainData,
    i: usize,
    settings: &TrainSettings,
    place: &Path,
    send: &dyn Fn(Progress),
) -> Trained {
    let entry = &td.config.networks[i];
    let (kind, member) = (entry.name, entry.member);
    send(Progress::Start {
        net: kind,
        member,
        train_samples: td.fold(member).train.len(),
        val_samples: td.fold(member).val.len(),
    });
    let mut report = |e: &EpochReport| send(Progress::Epoch(e.clone()));
    fit(kind, member, td, settings, &mut report).map_err(|e| crate::model::net_failure(place, e))
}

/// Keeps trained network `i` in `partial`, when the run has one, for a resumed run to take.
fn keep(
    td: &TrainData,
    i: usize,
    (network, result): (Network, TrainResult),
    partial: Option<&Path>,
) -> Trained {
    if let Some(p) = partial {
        let entry = &td.config.networks[i];
        let w = p.join(&entry.file);
        let bytes =
            weights::to_bytes(&network.tensors).map_err(|e| crate::model::net_failure(&w, e))?;
        write_atomic(&w, &bytes).map_err(|e| io_err(&w, e))?;
        let rf = p.join(format!("{}.json", entry.name.member_name(entry.member)));
        let json = serde_json::to_vec_pretty(&result).expect("results serialize");
        write_atomic(&rf, &json).map_err(|e| io_err(&rf, e))?;
    }
    Ok((network, result))
}
