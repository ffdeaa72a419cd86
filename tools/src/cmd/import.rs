//! `wivi import`: recorded data into the dataset format.

use anyhow::{Context, Result};
use clap::{Subcommand, ValueEnum};
use std::path::PathBuf;
use wivi_localizer::import::uji::{self, Split, UjiOptions};

/// Import subcommands.
#[derive(Subcommand)]
pub enum ImportCmd {
    /// The UJI long-term WiFi fingerprinting data (WiFi only): a month's training sets as a
    /// survey dataset (one cell per reference point, area = floor), or its test sets as a
    /// query dataset over the same cells.
    Uji {
        /// The UJI folder (the one holding db/MM/).
        #[arg(long)]
        root: PathBuf,
        /// Month number (01 = June 2016).
        #[arg(long)]
        month: u32,
        /// Which sets: train (survey dataset) or test (query dataset).
        #[arg(long, value_enum)]
        split: SplitArg,
        /// Output dataset directory (must not hold a finished dataset).
        #[arg(long)]
        out: PathBuf,
        /// Consecutive scans of one test point per query (test split): 1 matches the UJI
        /// README's single-scan k-NN figures.
        #[arg(long, default_value_t = 1)]
        scans_per_query: usize,
    },
    /// A ROS 2 recording (MCAP, as `ros2 bag record -s mcap` writes it) as a survey or query
    /// dataset: photos, poses and WiFi scans from the topics and grouping rule of a topics
    /// file (docs/ros2.md).
    Mcap {
        /// The MCAP file.
        #[arg(long)]
        bag: PathBuf,
        /// The topics file: kind, topics, grouping rule (docs/ros2.md).
        #[arg(long)]
        topics: PathBuf,
        /// For a query dataset: the survey dataset whose cells and APs it uses.
        #[arg(long)]
        survey: Option<PathBuf>,
        /// Output dataset directory (new, or an empty directory).
        #[arg(long)]
        out: PathBuf,
    },
}

/// The `--split` values.
#[derive(Clone, Copy, ValueEnum)]
pub enum SplitArg {
    /// Training sets → survey dataset.
    Train,
    /// Test sets → query dataset.
    Test,
}

/// Runs an import subcommand.
pub fn run(cmd: ImportCmd) -> Result<()> {
    match cmd {
        ImportCmd::Uji {
            root,
            month,
            split,
            out,
            scans_per_query,
        } => {
            let opts = UjiOptions {
                month,
                split: match split {
                    SplitArg::Train => Split::Train,
                    SplitArg::Test => Split::Test,
                },
                scans_per_query,
            };
            let d = uji::import(&root, &opts).context("cannot import the UJI data")?;
            d.write(&out)
                .with_context(|| format!("cannot write the dataset {}", out.display()))?;
            println!("{}: {}", out.display(), d.summary());
            Ok(())
        }
        ImportCmd::Mcap {
            bag,
            topics,
            survey,
            out,
        } => {
            let s = crate::ros2::import::import(&bag, &topics, survey.as_deref(), &out)?;
            let m = &s.manifest;
            println!(
                "{}: {:?} dataset: {} records, {} cells, K = {} APs, {} scans, {} photos{}",
                out.display(),
                m.kind,
                s.records,
                m.cells.len(),
                m.k(),
                s.scans,
                s.photos,
                m.image.map_or(" (WiFi only)".to_string(), |i| format!(
                    " of {}×{}",
                    i.width, i.height
                ))
            );
            if s.exact {
                println!("(the bag's wivi metadata restored the exported dataset exactly)");
            }
            if !s.new_bssids.is_empty() {
                println!(
                    "{} BSSIDs the survey does not have are kept as extra columns (wivi test ignores them): {}",
                    s.new_bssids.len(),
                    s.new_bssids.join(", ")
                );
            }
            Ok(())
        }
    }
}
