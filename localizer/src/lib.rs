//! wivi-localizer: the double-layer soft WiFi-visual fusion localizer of Ding et al., its
//! baselines and metrics. It reads the dataset format of `wivi-dataset` (re-exported as
//! [`dataset`], with that crate's [`io`], [`paths`] and [`threads`]) and never depends on the
//! simulator: a real robot's recordings in the dataset format work the same.

pub mod bench;
pub use wivi_dataset as dataset;
pub use wivi_dataset::{io, paths, threads};
pub mod evaluation;
pub mod features;
pub mod fusion;
pub mod import;
pub mod likelihood;
pub mod methods;
pub mod metrics;
pub mod model;
pub mod nets;
pub mod out_dir;
pub mod settings;
pub mod train;

pub use dataset::{Dataset, DatasetError};
pub use likelihood::Likelihoods;
