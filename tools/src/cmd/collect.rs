//! `wivi collect`: record a scenario's test run on one day as a query dataset.

use crate::progress::RunBar;
use anyhow::{Context, Result};
use clap::Args;
use std::path::PathBuf;
use wivi_sim::survey::record_test;

/// Arguments of `wivi collect`.
#[derive(Args)]
pub struct CollectArgs {
    /// The scenario file (TOML).
    #[arg(long)]
    pub scenario: PathBuf,
    /// The day of the test run (a `days[].name` of the scenario).
    #[arg(long)]
    pub day: String,
    /// The dataset directory to write (an interrupted run there is resumed).
    #[arg(long)]
    pub out: PathBuf,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// Runs `wivi collect`.
pub fn run(a: CollectArgs) -> Result<()> {
    let scenario = crate::training_table::load_scenario(&a.scenario)?;
    let mut bar = RunBar::new("requests", a.quiet);
    let summary = record_test(&scenario, &a.day, &a.out, &mut |p| bar.update(p))
        .with_context(|| format!("test run of day \"{}\" into {}", a.day, a.out.display()))?;
    bar.finish();
    println!("{}", crate::progress::describe(&a.out, &summary));
    Ok(())
}
