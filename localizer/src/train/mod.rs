//! Training the three networks from a survey dataset: the plan (which APs, cells, input
//! side), the paper's data association, the training loop, the model directory.

pub mod association;
pub mod augment;
pub mod calibrate;
mod fit;
mod plan;
pub mod recipe;
mod run;
mod settings;

pub use fit::EpochReport;
pub use plan::{plan, Plan};
pub use recipe::{LrSchedule, PhotoAugment, Recipe, RecipeOverrides, Selection, WifiAugment};
pub use run::{train, train_into, Progress, TrainError};
pub use settings::*;
