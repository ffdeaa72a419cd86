//! `wivi scenario`: check a scenario file as recording would, without recording.

use anyhow::Result;
use clap::Subcommand;
use std::path::{Path, PathBuf};
use wivi_sim::scenario::size::{Bytes, MAX_RUN_MEMORY_BYTES};
use wivi_sim::scenario::Scenario;
use wivi_sim::survey::{check_scenario, RunCheck, ScenarioCheck};

/// Scenario subcommands.
#[derive(Subcommand)]
pub enum ScenarioCmd {
    /// Load a scenario and its scene, apply every day's changes, drive the survey and every
    /// test run (no radio, no camera), estimate the output's size and print a summary; exits
    /// non-zero, naming the file and the field, on a scenario that cannot be recorded.
    Check {
        /// The scenario file (TOML).
        file: PathBuf,
    },
}

/// Runs a scenario subcommand.
pub fn run(cmd: ScenarioCmd) -> Result<()> {
    match cmd {
        ScenarioCmd::Check { file } => {
            let (scenario, check) = check(&file)?;
            println!("{}", summary(&file, &scenario, &check));
            Ok(())
        }
    }
}

/// Loads and checks the scenario at `file` ([`check_scenario`]).
pub fn check(file: &Path) -> Result<(Scenario, ScenarioCheck)> {
    let scenario = crate::training_table::load_scenario(file)?;
    let check = check_scenario(&scenario)?;
    Ok((scenario, check))
}

/// A checked scenario's summary for people: its scene and days, each run's records, drive
/// and size, the output's size and the memory recording needs.
pub fn summary(file: &Path, scenario: &Scenario, check: &ScenarioCheck) -> String {
    let s = &scenario.file;
    let mut out = format!(
        "{}: scenario \"{}\" on scene \"{}\" ({}), {} days",
        file.display(),
        s.name,
        scenario.scene.name,
        scenario.scene_path.display(),
        s.days.len()
    );
    let line = |what: &str, unit: &str, r: &RunCheck| {
        format!(
            "\n  {what}, day \"{}\": {} {unit} × {} scans, {} photos; {:.1} m driven, {:.2} h of robot time; about {}",
            r.day,
            r.records,
            r.size.scans_per_record,
            r.size.photos_per_record,
            r.driven_m,
            r.robot_time_s / 3600.0,
            Bytes(r.size.disk_bytes())
        )
    };
    out += &line("survey", "points", &check.survey);
    for t in &check.tests {
        out += &line("test", "requests", t);
    }
    out += &format!(
        "\n  output: about {}; recording needs about {} of memory at most (limit {})",
        Bytes(check.disk_bytes()),
        Bytes(check.memory_bytes()),
        Bytes(MAX_RUN_MEMORY_BYTES)
    );
    out
}
