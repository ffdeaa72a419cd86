//! Training the three networks from a survey dataset: the plan (which APs, cells, input
//! side), the paper's data association, the training loop, the model directory. The
//! settings it follows are [`crate::settings`]'s, re-exported here.

pub mod association;
pub mod augment;
pub mod calibrate;
mod fit;
mod plan;
mod run;

pub use crate::settings::recipe;
pub use crate::settings::recipe::{
    LrSchedule, PhotoAugment, Recipe, RecipeOverrides, Selection, WifiAugment,
};
pub use crate::settings::*;
pub use fit::EpochReport;
pub use plan::{plan, Plan};
pub use run::{train, train_into, Progress, TrainError};
