//! `wivi explain`: the likelihood maps of one query of a run ([`crate::explain`]).

use anyhow::Result;
use clap::Args;
use std::path::PathBuf;

/// Arguments of `wivi explain`.
#[derive(Args, Debug, Clone)]
pub struct ExplainArgs {
    /// Run directory (from `wivi run`): its results/DAY/{estimates,likelihoods}.json, the
    /// day's scene copy in test/DAY/ and the model's cells.
    #[arg(long)]
    pub run: PathBuf,
    /// Test day, as named in results/.
    #[arg(long)]
    pub day: String,
    /// Query index in the day's estimates.json, from 0.
    #[arg(long)]
    pub query: usize,
    /// PNG to write [default: explain-DAY-QUERY.png].
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs `wivi explain`: draws the maps and says where they went.
pub fn run(args: ExplainArgs) -> Result<()> {
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("explain-{}-{}.png", args.day, args.query)));
    crate::explain::explain(&args.run, &args.day, args.query, &out)?;
    println!("wrote {}", out.display());
    Ok(())
}
