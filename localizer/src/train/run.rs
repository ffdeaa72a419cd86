//! A whole training run: plan the model, associate the survey's groups, train each network,
//! write the model directory. An interrupted run resumes: each finished network is kept in
//! `OUT/.partial/` and reused by a run of the same plan (training is deterministic, so the
//! result is the same as an uninterrupted run).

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
    let assoc = associate(data, dir, settings, visual)?;
    let map: Vec<Option<usize>> = plan.columns.iter().map(|&j| Some(j)).collect();
    let nh = data.manifest.not_heard;
    let td = TrainData {
        data,
        aligned: data
            .records
            .iter()
            .map(|r| realign(&r.rssi, &map, nh).values)
            .collect(),
        assoc: &assoc,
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
    let mut networks = Vec::with_capacity(entries.len());
    let mut results = Vec::with_capacity(entries.len());
    for (entry, cached) in entries.iter().zip(cached) {
        let (kind, member) = (entry.name, entry.member);
        let (network, result, resumed) = match cached {
            Some((n, r)) => (n, r, true),
            None => {
                progress(&Progress::Start {
                    net: kind,
                    member,
                    train_samples: assoc.train.len(),
                    val_samples: assoc.val.len(),
                });
                let mut report = |e: &EpochReport| progress(&Progress::Epoch(e.clone()));
                let (n, r) = fit(kind, member, &td, settings, &mut report)
                    .map_err(|e| crate::model::net_failure(out.unwrap_or(dir), e))?;
                if let Some(p) = &partial {
                    let w = p.join(&entry.file);
                    let bytes = weights::to_bytes(&n.tensors)
                        .map_err(|e| crate::model::net_failure(&w, e))?;
                    write_atomic(&w, &bytes).map_err(|e| io_err(&w, e))?;
                    let rf = p.join(format!("{}.json", kind.member_name(member)));
                    let json = serde_json::to_vec_pretty(&r).expect("results serialize");
                    write_atomic(&rf, &json).map_err(|e| io_err(&rf, e))?;
                }
                (n, r, false)
            }
        };
        progress(&Progress::Done {
            net: kind,
            member,
            result: result.clone(),
            resumed,
        });
        networks.push(network);
        results.push(result);
    }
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
