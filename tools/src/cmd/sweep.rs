//! `wivi sweep`: robustness to AP changes — the run's models trained once, then every method
//! after reconfiguring a share of the APs at random, over several seeds.

use crate::cmd::run::{DEFAULT_SCENARIO, QUICK_SCENARIO};
use crate::experiment::{default_out, Console, Experiment};
use crate::sweep::{format_sweep, plot::SWEEP_METHODS, run_sweep, SweepSpec};
use anyhow::Result;
use clap::Args;
use std::path::PathBuf;
use wivi_sim::scenario::Scenario;

/// Arguments of `wivi sweep`.
#[derive(Args, Debug, Clone)]
pub struct SweepArgs {
    /// The scenario file [default: scenarios/three-months.toml; with --quick:
    /// scenarios/quick.toml].
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// The CI-sized experiment, scenarios/quick.toml.
    #[arg(long, conflicts_with = "scenario")]
    pub quick: bool,
    /// Shares of the physical APs reconfigured at random on the main test day, in place of
    /// its own AP changes (its light, people, furniture and posters stay), comma-separated,
    /// each in [0, 1].
    #[arg(long, value_delimiter = ',', default_value = "0,0.25,0.5,0.75,1")]
    pub ap_change: Vec<f32>,
    /// Seeds per share (the error bars).
    #[arg(long, default_value_t = 3)]
    pub seeds: usize,
    /// Farthest a moved AP goes, in metres.
    #[arg(long, default_value_t = 10.0)]
    pub max_move_m: f32,
    /// The run directory whose survey and model the sweep uses (made there if missing); the
    /// sweep writes into its sweep/ [default: runs/NAME-SEED, as `wivi run`].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// No stage lines or progress bars (the table is still printed).
    #[arg(long)]
    pub quiet: bool,
}

/// Runs `wivi sweep`.
pub fn run(a: SweepArgs) -> Result<()> {
    let path = match (&a.scenario, a.quick) {
        (Some(p), _) => p.clone(),
        (None, true) => PathBuf::from(QUICK_SCENARIO),
        (None, false) => PathBuf::from(DEFAULT_SCENARIO),
    };
    let scenario = Scenario::load(&path)?;
    let out = a.out.clone().unwrap_or_else(|| default_out(&scenario));
    let exp = Experiment::new(scenario, &out);
    let spec = SweepSpec {
        fractions: a.ap_change.clone(),
        seeds: a.seeds,
        max_move_m: a.max_move_m,
    };
    let file = run_sweep(&exp, &spec, &Console { quiet: a.quiet })?;
    print!("{}", format_sweep(&file, &SWEEP_METHODS));
    let dir = exp.layout.sweep();
    println!(
        "wrote {} and {}",
        dir.join("sweep.json").display(),
        dir.join("sweep.png").display()
    );
    Ok(())
}
