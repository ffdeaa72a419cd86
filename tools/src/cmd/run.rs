//! `wivi run`: the paper's experiment end to end — survey, training, the test days, every
//! method, the report — in one directory, resuming an interrupted run there.

use crate::experiment::{default_out, Console, Experiment};
use anyhow::Result;
use clap::Args;
use std::path::PathBuf;
use std::time::Instant;
use wivi_localizer::evaluation::format_table;

/// The scenario `wivi run` and `wivi sweep` use without `--scenario`.
pub const DEFAULT_SCENARIO: &str = "scenarios/three-months.toml";
/// The scenario of `--quick`.
pub const QUICK_SCENARIO: &str = "scenarios/quick.toml";

/// Arguments of `wivi run`.
#[derive(Args, Debug, Clone)]
pub struct RunArgs {
    /// The scenario file [default: scenarios/three-months.toml; with --quick:
    /// scenarios/quick.toml].
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// The run directory (finished stages there are kept) [default: runs/NAME-SEED].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// The CI-sized experiment, scenarios/quick.toml.
    #[arg(long, conflicts_with = "scenario")]
    pub quick: bool,
    /// No stage lines or progress bars (the table is still printed).
    #[arg(long)]
    pub quiet: bool,
}

impl RunArgs {
    /// The scenario file these arguments name.
    pub fn scenario_path(&self) -> PathBuf {
        match (&self.scenario, self.quick) {
            (Some(p), _) => p.clone(),
            (None, true) => PathBuf::from(QUICK_SCENARIO),
            (None, false) => PathBuf::from(DEFAULT_SCENARIO),
        }
    }
}

/// The experiment these arguments describe.
pub fn experiment(a: &RunArgs) -> Result<Experiment> {
    let scenario = crate::training_table::load_scenario(&a.scenario_path())?;
    let out = a.out.clone().unwrap_or_else(|| default_out(&scenario));
    Ok(Experiment::new(scenario, &out))
}

/// Runs `wivi run`.
pub fn run(a: RunArgs) -> Result<()> {
    let exp = experiment(&a)?;
    let console = Console { quiet: a.quiet };
    let mut run = exp.run(&console)?;
    let t = Instant::now();
    crate::report::write(
        &exp,
        &run.trained,
        &run.results,
        run.main,
        &exp.layout.report(),
    )?;
    run.times.add("report", t);
    let (results, times) = (run.results, run.times);
    for (stage, s) in &times.stages {
        console.say(format!("  {stage}: {s:.1} s"));
    }
    for r in &results {
        println!("day \"{}\":", r.day);
        print!("{}", format_table(&r.outcome.evaluation));
    }
    println!(
        "report: {}",
        exp.layout.report().join("report.md").display()
    );
    Ok(())
}
