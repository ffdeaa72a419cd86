//! Subcommands of `wivi`, one module each.

pub mod bench;
pub mod bench_radio;
pub mod bench_render;
pub mod bench_train;
mod bench_train_breakdown;
pub mod camera;
pub mod collect;
pub mod dataset;
pub mod explain;
pub mod import;
pub mod radio;
pub mod render;
pub mod run;
pub mod scenario;
pub mod scene;
pub mod survey;
pub mod sweep;
pub mod test;
pub mod train;
