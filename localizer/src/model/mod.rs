//! A trained model: a directory with `model.json` ([`ModelConfig`]) and one safetensors file
//! per network (`f_w.safetensors`, and `f_v`, `f_wv` unless WiFi-only). `model.json` is
//! written last: its presence marks the model complete.
//!
//! Prediction: [`Model::bind`] matches a query dataset to the model (same cells; AP columns
//! aligned by id with [`crate::dataset::align`]: an AP the model never saw is ignored, one it
//! knows that the dataset does not list is "not heard"), then [`Predictor::predict_all`] gives
//! one [`Likelihoods`] per record.

mod config;
mod error;
pub mod input;
mod predict;
pub mod weights;

pub use config::{
    ModelConfig, NetworkEntry, SurveyInfo, TrainResult, MAX_INPUT_SIDE, MIN_INPUT_SIDE,
    MODEL_SCHEMA_VERSION,
};
pub use error::{net_failure, ModelError};
pub use input::InputBuilder;
pub use predict::Predictor;

use crate::dataset::{Manifest, Record};
use crate::io::write_atomic;
use crate::likelihood::Likelihoods;
use crate::nets::{LeNet, NetKind};
use crate::paths::NotInside;
use candle_core::Tensor;
use std::path::{Path, PathBuf};

/// Name of the configuration file in a model directory.
pub const CONFIG_FILE: &str = "model.json";

/// One network of a loaded model: which, the network, its weights.
#[derive(Debug, Clone)]
pub struct Network {
    /// Which network.
    pub kind: NetKind,
    /// Which of its ensemble members (0-based; see [`NetworkEntry::member`]).
    pub member: usize,
    /// The network.
    pub net: LeNet,
    /// Its weights, sorted by name.
    pub tensors: Vec<(String, Tensor)>,
}

impl Network {
    /// Ensemble member `member` of network `kind`, freshly initialized for `photos` photos
    /// per query, inputs of side `side` and `n_cells` outputs, its weights drawn from
    /// `seed`; also returns its variables, for training.
    pub fn seeded(
        kind: NetKind,
        member: usize,
        photos: usize,
        side: usize,
        n_cells: usize,
        seed: u64,
    ) -> candle_core::Result<(Network, candle_nn::VarMap)> {
        let (vars, vb) = crate::nets::SeededVarMap::new(seed).builder(&candle_core::Device::Cpu);
        let net = LeNet::new(vb, kind.in_channels(photos), side, n_cells)?;
        let tensors = crate::nets::init::sorted_tensors(&vars);
        let network = Network {
            kind,
            member,
            net,
            tensors,
        };
        Ok((network, vars))
    }
}

/// A model in memory: its configuration and networks.
#[derive(Debug, Clone)]
pub struct Model {
    /// The configuration (`model.json`).
    pub config: ModelConfig,
    /// The networks, in the order of `config.networks`.
    pub networks: Vec<Network>,
    /// The directory it was loaded from or saved to (for messages); empty if neither.
    pub dir: PathBuf,
}

impl Model {
    /// A model of `config` whose networks (every member it lists) are freshly initialized
    /// from `seed`, untrained: a model directory of the right shapes for tests and
    /// benchmarks of the format and of prediction.
    pub fn untrained(config: ModelConfig, seed: u64) -> candle_core::Result<Model> {
        let photos = config.photos_per_query.unwrap_or(0);
        let networks = config
            .networks
            .iter()
            .map(|e| {
                let (n, _) = Network::seeded(
                    e.name,
                    e.member,
                    photos,
                    config.input_side,
                    config.n_cells,
                    seed,
                )?;
                Ok(n)
            })
            .collect::<candle_core::Result<Vec<_>>>()?;
        Ok(Model {
            config,
            networks,
            dir: PathBuf::new(),
        })
    }

    /// Reads and validates the model in `dir`: refuses a missing `model.json` or weights
    /// file, an unknown schema version and weights of the wrong shape, each in one sentence.
    pub fn load(dir: &Path) -> Result<Model, ModelError> {
        let path = dir.join(CONFIG_FILE);
        if !dir.is_dir() {
            return Err(ModelError::new(
                dir,
                "",
                "is not a model directory (it does not exist or is a file)",
            ));
        }
        if !path.exists() {
            return Err(ModelError::new(
                &path,
                "",
                "missing: not a model directory, or one whose training did not finish",
            ));
        }
        // A FIFO or a link to /dev/zero is refused, not waited on; a model.json is kilobytes.
        let text =
            crate::io::read_text(&path, 256 << 20).map_err(|m| ModelError::new(&path, "", m))?;
        // Check the version before the rest, so that a future schema gets the right sentence.
        #[derive(serde::Deserialize)]
        struct Version {
            schema_version: Option<u32>,
        }
        let bad_json = |e: serde_json::Error| {
            let what = if e.is_eof() {
                "truncated or incomplete JSON"
            } else {
                "malformed model.json"
            };
            ModelError::new(&path, format!("line {}", e.line()), format!("{what}: {e}"))
                .with_source(e)
        };
        let v: Version = serde_json::from_str(&text).map_err(bad_json)?;
        match v.schema_version {
            Some(MODEL_SCHEMA_VERSION) => {}
            Some(old) if old < MODEL_SCHEMA_VERSION => {
                return Err(ModelError::new(
                    &path,
                    "schema_version",
                    format!(
                        "is {old}, a model of an older wivi (before training recipes and \
                         calibrated networks); this wivi reads version {MODEL_SCHEMA_VERSION}: \
                         train the model again"
                    ),
                ))
            }
            Some(other) => {
                return Err(ModelError::new(
                    &path,
                    "schema_version",
                    format!(
                        "unknown schema version {other} (this wivi reads version \
                         {MODEL_SCHEMA_VERSION})"
                    ),
                ))
            }
            None => {
                return Err(ModelError::new(
                    &path,
                    "schema_version",
                    "is missing: not a wivi model",
                ))
            }
        }
        let config: ModelConfig = serde_json::from_str(&text).map_err(bad_json)?;
        config.validate(&path)?;
        let photos = config.photos_per_query.unwrap_or(0);
        let networks = config
            .networks
            .iter()
            .enumerate()
            .map(|(i, entry)| {
                let file = match crate::paths::file_inside(dir, &entry.file) {
                    Ok(file) => file,
                    // weights::load says that the file is missing.
                    Err(NotInside::Missing) => dir.join(&entry.file),
                    Err(why) => {
                        return Err(ModelError::new(
                            &path,
                            format!("networks[{i}].file"),
                            format!(
                                "\"{}\" is not a file inside the model directory ({why})",
                                entry.file
                            ),
                        ))
                    }
                };
                let (net, tensors) = weights::load(
                    &file,
                    entry.name.in_channels(photos),
                    config.input_side,
                    config.n_cells,
                )?;
                Ok(Network {
                    kind: entry.name,
                    member: entry.member,
                    net,
                    tensors,
                })
            })
            .collect::<Result<Vec<_>, ModelError>>()?;
        Ok(Model {
            config,
            networks,
            dir: dir.to_path_buf(),
        })
    }

    /// Writes the model into `dir` (created if needed): weights files first, `model.json`
    /// last, each atomically.
    pub fn save(&mut self, dir: &Path) -> Result<(), ModelError> {
        let path = dir.join(CONFIG_FILE);
        self.config.validate(&path)?;
        std::fs::create_dir_all(dir)
            .map_err(|e| ModelError::new(dir, "", format!("cannot create ({e})")).with_source(e))?;
        for (entry, net) in self.config.networks.iter().zip(&self.networks) {
            let p = dir.join(&entry.file);
            let bytes =
                weights::to_bytes(&net.tensors).map_err(|e| crate::model::net_failure(&p, e))?;
            write_atomic(&p, &bytes).map_err(|e| {
                ModelError::new(&p, "", format!("cannot write ({e})")).with_source(e)
            })?;
        }
        write_atomic(&path, &config_bytes(&self.config)).map_err(|e| {
            ModelError::new(&path, "", format!("cannot write ({e})")).with_source(e)
        })?;
        self.dir = dir.to_path_buf();
        Ok(())
    }

    /// The (first) network `kind`, if the model has it.
    pub fn network(&self, kind: NetKind) -> Option<&Network> {
        self.networks.iter().find(|n| n.kind == kind)
    }

    /// Prepares predictions on records of the dataset at `dataset` with manifest `manifest`:
    /// refuses a dataset of other cells, one sharing no AP with the model, and photos of
    /// another size, naming both.
    pub fn bind(&self, manifest: &Manifest, dataset: &Path) -> Result<Predictor<'_>, ModelError> {
        Predictor::new(self, manifest, dataset)
    }

    /// The likelihoods of one query `record` of a dataset with manifest `manifest`.
    pub fn predict(&self, record: &Record, manifest: &Manifest) -> Result<Likelihoods, ModelError> {
        let p = self.bind(manifest, Path::new("the query dataset"))?;
        Ok(p.predict_all(std::slice::from_ref(record))?.remove(0))
    }
}

/// `model.json`'s bytes: pretty JSON and a final newline.
pub fn config_bytes(config: &ModelConfig) -> Vec<u8> {
    let mut out = serde_json::to_vec_pretty(config).expect("a model configuration serializes");
    out.push(b'\n');
    out
}
