//! The WiFi radio model: mean received power, shadowing, fading, drift and the card.
//!
//! [`RadioSim`] is the entry point: built from a scene, its world, the robot's [`WifiCard`],
//! [`RadioSeeds`] and a day; [`RadioSim::links_at`] caches the geometry of a receiver point and
//! [`RadioSim::scan`] reads every logical AP at any time, as a pure function of its inputs.
//! [`changes`] applies environment changes (scenario data) to a scene. `README.md` beside this
//! file documents the model, its parameters and their sources, and the TOML forms.

pub mod body;
pub mod card;
pub mod changes;
pub mod drift;
pub mod fading;
pub mod noise;
pub mod path_loss;
pub mod shadowing;
pub mod sim;
pub mod stats;

pub use crate::scene::radio as params;
pub use body::Person;
pub use card::WifiCard;
pub use changes::{apply_ap_changes, random_reconfiguration, ApChange, ChangeError};
pub use params::{ParamError, RadioParams};
pub use sim::{Link, Links, RadioError, RadioSeeds, RadioSim};
pub use stats::{scan_stats, ScanStats};
