//! `wivi export`: a run or a dataset in another tool's format (MCAP for ROS 2 tools).

use crate::ros2::export;
use anyhow::{bail, Result};
use clap::Subcommand;
use std::path::PathBuf;

/// Export subcommands.
#[derive(Subcommand)]
pub enum ExportCmd {
    /// An MCAP file of ROS 2 messages (CDR, ros2msg schemas) that Foxglove, RViz (through
    /// `ros2 bag play`) and `ros2 bag` read: photos, poses, WiFi scans, the floor plan and
    /// each method's estimates (docs/ros2.md).
    Mcap {
        /// A finished run (`wivi run --out`): its survey, every test day and their results.
        #[arg(long, conflicts_with = "data", required_unless_present = "data")]
        run: Option<PathBuf>,
        /// One dataset instead of a run.
        #[arg(long)]
        data: Option<PathBuf>,
        /// With --data: the `estimates.json` of `wivi test` on it, for each method's estimates.
        #[arg(long, requires = "data")]
        estimates: Option<PathBuf>,
        /// The MCAP file to write (replaced atomically when it exists).
        #[arg(long)]
        out: PathBuf,
    },
}

/// Runs an export subcommand.
pub fn run(cmd: ExportCmd) -> Result<()> {
    match cmd {
        ExportCmd::Mcap {
            run,
            data,
            estimates,
            out,
        } => {
            let s = match (run, data) {
                (Some(r), None) => export::export_run(&r, &out)?,
                (None, Some(d)) => export::export_dataset(&d, estimates.as_deref(), &out)?,
                _ => bail!("give --run or --data"),
            };
            println!(
                "{}: {} messages on {} topics, {:.1} MB",
                out.display(),
                s.total(),
                s.messages.len(),
                s.bytes as f64 / 1e6
            );
            Ok(())
        }
    }
}
