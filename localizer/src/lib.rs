//! wivi-localizer: the double-layer soft WiFi-visual fusion localizer of Ding et al., its
//! baselines and metrics, and the dataset format it reads. It never depends on the simulator:
//! a real robot's recordings in the dataset format work the same.

pub mod bench;
pub mod dataset;
pub mod evaluation;
pub mod features;
pub mod fusion;
pub mod import;
pub mod io;
pub mod likelihood;
pub mod methods;
pub mod metrics;
pub mod model;
pub mod nets;
pub mod out_dir;
pub mod paths;
pub mod threads;
pub mod train;

pub use dataset::{Dataset, DatasetError};
pub use likelihood::Likelihoods;
