//! `wivi sweep`: robustness to environment changes — the run's models trained once, then
//! every method after reconfiguring a share of the APs at random (`--ap-change`), or after
//! one kind of change at a time, each over its own levels (`--remove`, `--move`,
//! `--replace`, `--power`, `--light`, `--people`), over several seeds. The sweeps themselves
//! are documented in `crate::sweep`. `--shard I/N` runs one of N parts of the sweep and
//! `wivi sweep merge DIR` gathers the parts (`crate::sweep::shard`; `deploy/slurm/`).

use crate::cmd::run::{DEFAULT_SCENARIO, QUICK_SCENARIO};
use crate::experiment::{default_out, Console, Experiment};
use crate::sweep::jobs::SweepKey;
use crate::sweep::kinds::{ChangeKind, KindLevels};
use crate::sweep::kinds_plot::KIND_METHODS;
use crate::sweep::shard::{merge, run_shard, train_locked, Shard};
use crate::sweep::{
    format_kinds, format_sweep, plot::SWEEP_METHODS, run_sweep, SweepFile, SweepSpec, KINDS_FIGURE,
    SHARE_FIGURE,
};
use anyhow::{bail, Result};
use clap::{Args, Subcommand};
use std::path::{Path, PathBuf};

/// The share sweep's shares when neither `--ap-change` nor a kind flag is given.
const DEFAULT_SHARES: [f32; 5] = [0.0, 0.25, 0.5, 0.75, 1.0];

/// Arguments of `wivi sweep`.
#[derive(Args, Debug, Clone)]
#[command(after_long_help = "\
Each kind flag sweeps its kind alone (one factor at a time) from a base day: the scenario's \
main test day without its own AP changes, its light, people, furniture and posters kept but \
for the one swept. The AP kinds (--remove, --move, --replace, --power) change only the radio \
and keep the base day's photos; --light and --people change the photos, which are recorded \
anew. Seed i of a kind draws the same APs (and moves, signs) at every level, a larger count a \
superset of a smaller one. Output in RUN/sweep/: sweep.json (every point, per method and level \
the RMSE mean/std/min/max and the mean/std share of errors <= 2 m), sweep.png (the share \
sweep), sweep-kinds.png (one column per kind: RMSE and <= 2 m share, mean +- std).

Example: wivi sweep --quick --remove 0,1,2 --light day,night --seeds 2

Sharded (on a cluster, deploy/slurm/README.md): the same flags and --out on every shard, \
--shard I/N for I = 1..N (each resumable), then `wivi sweep merge RUN/sweep`, which writes \
the sweep.json and figures the unsharded sweep writes, byte for byte.")]
#[command(args_conflicts_with_subcommands = true)]
pub struct SweepArgs {
    /// `merge`: gather the shards of a sweep.
    #[command(subcommand)]
    pub action: Option<SweepCmd>,
    /// The scenario file [default: scenarios/three-months.toml; with --quick:
    /// scenarios/quick.toml].
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// The CI-sized experiment, scenarios/quick.toml.
    #[arg(long, conflicts_with = "scenario")]
    pub quick: bool,
    /// Shares of the physical APs reconfigured at random on the main test day, in place of
    /// its own AP changes (its light, people, furniture and posters stay), comma-separated,
    /// each in [0, 1] [default: 0,0.25,0.5,0.75,1 when no kind flag below is given; with
    /// one, no share sweep].
    #[arg(long, value_delimiter = ',')]
    pub ap_change: Option<Vec<f32>>,
    /// Numbers of physical APs switched off, drawn per seed, comma-separated (e.g. 0,1,2,4)
    /// [default: not swept].
    #[arg(long, value_name = "COUNTS", value_delimiter = ',', num_args = 0.., allow_negative_numbers = true)]
    pub remove: Option<Vec<String>>,
    /// Numbers of APs moved, drawn per seed, each to a random free spot up to --max-move-m
    /// away, comma-separated (e.g. 0,1,2,4) [default: not swept].
    #[arg(long = "move", value_name = "COUNTS", value_delimiter = ',', num_args = 0.., allow_negative_numbers = true)]
    pub move_: Option<Vec<String>>,
    /// Numbers of APs replaced by new hardware (new BSSIDs the model never saw), drawn per
    /// seed, comma-separated (e.g. 0,1,2,4) [default: not swept].
    #[arg(long, value_name = "COUNTS", value_delimiter = ',', num_args = 0.., allow_negative_numbers = true)]
    pub replace: Option<Vec<String>>,
    /// Transmit power steps in dB, each applied up or down (sign drawn per AP) on both bands
    /// of --power-aps APs drawn per seed, comma-separated (e.g. 0,3,6,10: enterprise transmit
    /// power control moves in 3 dB levels, Cisco RRM) [default: not swept].
    #[arg(long, value_name = "DB", value_delimiter = ',', num_args = 0.., allow_negative_numbers = true)]
    pub power: Option<Vec<String>>,
    /// Number of APs whose power --power steps [default: a quarter of the physical APs,
    /// rounded].
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub power_aps: Option<String>,
    /// Light conditions of the day, comma-separated, among day, night, off (e.g.
    /// day,night,off) [default: not swept].
    #[arg(long, value_name = "LIGHTS", value_delimiter = ',', num_args = 0..)]
    pub light: Option<Vec<String>>,
    /// Numbers of people walking the floor, comma-separated (e.g. 0,10,30) [default: not
    /// swept].
    #[arg(long, value_name = "COUNTS", value_delimiter = ',', num_args = 0.., allow_negative_numbers = true)]
    pub people: Option<Vec<String>>,
    /// Seeds per share or level (the error bars).
    #[arg(long, default_value_t = 3)]
    pub seeds: usize,
    /// Farthest a moved AP goes, in metres (--ap-change and --move).
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    pub max_move_m: f32,
    /// The run directory whose survey and model the sweep uses (made there if missing); the
    /// sweep writes into its sweep/ [default: runs/NAME-SEED, as `wivi run`].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// No stage lines or progress bars (the tables are still printed).
    #[arg(long)]
    pub quiet: bool,
    /// Run only the I-th of N equal parts of the sweep's points (I = 1..N; every N-th point
    /// in the sweep's fixed order), into RUN/sweep/shard-I-of-N.json, resuming what an
    /// earlier run of it finished; the survey and training are done once, by the first shard
    /// to need them, the others waiting; `wivi sweep merge` gathers the parts [default: the
    /// whole sweep].
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Only the survey and training every point needs (kept when finished), then stop: the job
    /// a cluster runs before the shards.
    #[arg(long, conflicts_with = "shard")]
    pub train_only: bool,
}

/// `wivi sweep`'s subcommands.
#[derive(Subcommand, Debug, Clone)]
pub enum SweepCmd {
    /// Gather the shards of a sweep (RUN/sweep/shard-I-of-N.json) into the sweep.json,
    /// sweep.png and sweep-kinds.png an unsharded run writes, byte for byte.
    Merge(MergeArgs),
}

/// Arguments of `wivi sweep merge`.
#[derive(Args, Debug, Clone)]
pub struct MergeArgs {
    /// The sweep directory the shards wrote into: RUN/sweep of their --out RUN (a run
    /// directory holding sweep/ is taken for its sweep/).
    pub dir: PathBuf,
    /// Merge even with shards missing or unfinished: sweep.json then has a "partial" entry
    /// naming them and the figures' titles say PARTIAL [default: refuse].
    #[arg(long)]
    pub partial: bool,
}

impl SweepArgs {
    /// The kinds given, in the order they run, each with its levels checked.
    pub fn kinds(&self) -> Result<Vec<KindLevels>> {
        let flags = [
            (ChangeKind::Remove, &self.remove),
            (ChangeKind::Move, &self.move_),
            (ChangeKind::Replace, &self.replace),
            (ChangeKind::Power, &self.power),
            (ChangeKind::Light, &self.light),
            (ChangeKind::People, &self.people),
        ];
        flags
            .into_iter()
            .filter_map(|(k, v)| v.as_ref().map(|v| KindLevels::parse(k, v)))
            .collect()
    }

    /// `--power-aps`, checked to be a whole number (the scene bounds it later).
    pub fn power_aps(&self) -> Result<Option<usize>> {
        let Some(text) = &self.power_aps else {
            return Ok(None);
        };
        if self.power.is_none() {
            bail!("--power-aps: only a --power sweep steps APs' power; give --power too");
        }
        match text.trim().parse::<usize>() {
            Ok(n) => Ok(Some(n)),
            Err(_) => bail!("--power-aps: \"{text}\" is not a count (a whole number ≥ 1)"),
        }
    }

    /// The sweep these arguments ask for.
    pub fn spec(&self) -> Result<SweepSpec> {
        let kinds = self.kinds()?;
        let fractions = match (&self.ap_change, kinds.is_empty()) {
            (Some(f), _) => f.clone(),
            (None, true) => DEFAULT_SHARES.to_vec(),
            (None, false) => Vec::new(),
        };
        Ok(SweepSpec {
            fractions,
            seeds: self.seeds,
            max_move_m: self.max_move_m,
            kinds,
            power_aps: self.power_aps()?,
        })
    }
}

/// Runs `wivi sweep`.
pub fn run(a: SweepArgs) -> Result<()> {
    if let Some(SweepCmd::Merge(m)) = &a.action {
        return run_merge(m);
    }
    let shard = a.shard.as_deref().map(Shard::parse).transpose()?;
    let spec = a.spec()?;
    let path = match (&a.scenario, a.quick) {
        (Some(p), _) => p.clone(),
        (None, true) => PathBuf::from(QUICK_SCENARIO),
        (None, false) => PathBuf::from(DEFAULT_SCENARIO),
    };
    let scenario = crate::training_table::load_scenario(&path)?;
    let out = a.out.clone().unwrap_or_else(|| default_out(&scenario));
    let exp = Experiment::new(scenario, &out);
    let console = Console { quiet: a.quiet };
    if a.train_only {
        SweepKey::new(&exp, &spec)?;
        train_locked(&exp, &console)?;
        println!(
            "survey and model ready in {} and {}",
            exp.layout.survey().display(),
            exp.layout.model().display()
        );
        return Ok(());
    }
    if let Some(shard) = shard {
        let o = run_shard(&exp, &spec, shard, &console)?;
        println!(
            "shard {}/{}: {} of the sweep's {} points ({} kept from an earlier run); wrote {}",
            shard.index,
            shard.count,
            o.jobs,
            o.total,
            o.kept,
            o.path.display()
        );
        return Ok(());
    }
    let file = run_sweep(&exp, &spec, &console)?;
    print_sweep(&exp.layout.sweep(), &file);
    Ok(())
}

/// Runs `wivi sweep merge`.
fn run_merge(m: &MergeArgs) -> Result<()> {
    let nested = m.dir.join("sweep");
    let dir = match has_shards(&m.dir) || !has_shards(&nested) {
        true => m.dir.clone(),
        false => nested,
    };
    let file = merge(&dir, m.partial)?;
    print_sweep(&dir, &file);
    Ok(())
}

/// Whether `dir` holds a file named like a shard's.
fn has_shards(dir: &Path) -> bool {
    std::fs::read_dir(dir).is_ok_and(|entries| {
        entries.flatten().any(|e| {
            let n = e.file_name().to_string_lossy().into_owned();
            n.starts_with("shard-") && n.ends_with(".json")
        })
    })
}

/// The tables of `file` and the files written into the sweep directory `dir`.
fn print_sweep(dir: &Path, file: &SweepFile) {
    let mut wrote = vec![dir.join("sweep.json")];
    if !file.fractions.is_empty() {
        print!("{}", format_sweep(file, &SWEEP_METHODS));
        wrote.push(dir.join(SHARE_FIGURE));
    }
    if !file.kinds.is_empty() {
        if !file.fractions.is_empty() {
            println!();
        }
        print!("{}", format_kinds(file, &KIND_METHODS));
        wrote.push(dir.join(KINDS_FIGURE));
    }
    if let Some(p) = &file.partial {
        println!("{}", p.label());
    }
    let mut wrote: Vec<String> = wrote.iter().map(|p| p.display().to_string()).collect();
    let last = wrote.pop().unwrap_or_default();
    match wrote.is_empty() {
        true => println!("wrote {last}"),
        false => println!("wrote {} and {last}", wrote.join(", ")),
    }
}
