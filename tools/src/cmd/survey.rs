//! `wivi survey`: record a scenario's survey day as a survey dataset.

use crate::progress::{describe, RunBar};
use anyhow::{Context, Result};
use clap::Args;
use std::path::PathBuf;
use wivi_sim::survey::record_survey;

/// Arguments of `wivi survey`.
#[derive(Args)]
pub struct SurveyArgs {
    /// The scenario file (TOML).
    #[arg(long)]
    pub scenario: PathBuf,
    /// The dataset directory to write (an interrupted survey there is resumed).
    #[arg(long)]
    pub out: PathBuf,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// Runs `wivi survey`.
pub fn run(a: SurveyArgs) -> Result<()> {
    let scenario = crate::training_table::load_scenario(&a.scenario)?;
    let mut bar = RunBar::new("points", a.quiet);
    let summary = record_survey(&scenario, &a.out, &mut |p| bar.update(p))
        .with_context(|| format!("survey into {}", a.out.display()))?;
    bar.finish();
    println!("{}", describe(&a.out, &summary));
    Ok(())
}
