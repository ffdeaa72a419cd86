//! Sharded sweeps: `wivi sweep ... --shard I/N` runs the I-th of N parts of the sweep's
//! points, `wivi sweep merge DIR` gathers the parts into the `sweep.json` and figures an
//! unsharded run writes, byte for byte.
//!
//! - **Jobs.** The sweep's points in the one order [`SweepKey::jobs`] gives; shard I owns the
//!   points whose 0-based index is I − 1 modulo N (interleaved, so each shard gets its share
//!   of every kind: a light or people point, which renders photos, costs more than an AP
//!   one). Every point needs the run's survey and model: that job runs first, under an
//!   exclusive lock on `RUN/train.lock`, so the first shard to reach it records and trains
//!   while the others wait, then find both finished and keep them (`--train-only` runs just
//!   that job, for a cluster job that runs before the shards).
//! - **Files.** Shard I of N keeps its finished points in `RUN/sweep/shard-I-of-N.json`,
//!   rewritten atomically after each point (`"finished": true` once it has all its points),
//!   with the sweep's [`SweepKey`] (wivi version, scenario digest, settings). A shard killed
//!   part way keeps its finished points when run again and runs only the others.
//! - **Checks.** A shard refuses to start in a sweep directory that holds a shard file of
//!   another sweep (other settings, another number of shards, another wivi version); the merge
//!   refuses such a mix, a shard file of another wivi version than its own, and missing or
//!   unfinished shards (listing them) unless `--partial`, which writes `sweep.json` with a
//!   `partial` entry naming them and marks the figures' titles.

use super::jobs::{assemble, run_job, Job, PointResult, SweepKey};
use super::{write_sweep, Partial, SweepFile, SweepSpec};
use crate::experiment::{Console, Experiment, Trained};
use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fs::{File, OpenOptions, TryLockError};
use std::path::{Path, PathBuf};
use wivi_localizer::io::write_atomic;

/// The largest shard file read: one holds a few kB per job, so 256 MiB is some 10⁵ jobs over
/// any real sweep.
const MAX_SHARD_FILE_BYTES: u64 = 256 << 20;

/// One of N parts of a sweep, 1-based.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// Which part, 1…`count`.
    pub index: usize,
    /// How many parts.
    pub count: usize,
}

impl Shard {
    /// `--shard I/N`; `Err` is one sentence naming the flag.
    pub fn parse(text: &str) -> Result<Shard> {
        let t = text.trim();
        let parsed = t.split_once('/').and_then(|(i, n)| {
            Some((
                i.trim().parse::<usize>().ok()?,
                n.trim().parse::<usize>().ok()?,
            ))
        });
        let Some((index, count)) = parsed else {
            bail!("--shard: \"{t}\" is not I/N, the I-th of N shards (e.g. 1/4)");
        };
        if count == 0 {
            bail!("--shard: \"{t}\" asks for 0 shards; N is at least 1 (e.g. 1/4)");
        }
        if !(1..=count).contains(&index) {
            bail!(
                "--shard: there is no shard {index} of {count}; shards are numbered 1 to {count}"
            );
        }
        Ok(Shard { index, count })
    }

    /// Whether the job at `job` (0-based, in the sweep's order) is this shard's.
    pub fn owns(&self, job: usize) -> bool {
        job % self.count == self.index - 1
    }

    /// The shard's file name in the sweep directory: `shard-I-of-N.json`.
    pub fn file_name(&self) -> String {
        format!("shard-{}-of-{}.json", self.index, self.count)
    }

    /// The shard a file name `shard-I-of-N.json` names.
    fn from_file_name(name: &str) -> Option<Shard> {
        let rest = name.strip_prefix("shard-")?.strip_suffix(".json")?;
        let (i, n) = rest.split_once("-of-")?;
        let (index, count) = (i.parse().ok()?, n.parse().ok()?);
        (index >= 1 && index <= count).then_some(Shard { index, count })
    }
}

/// `shard-I-of-N.json`: the finished points of one shard.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardFile {
    /// The sweep it is a part of.
    pub sweep: SweepKey,
    /// Which shard, 1-based.
    pub shard: usize,
    /// Of how many.
    pub shards: usize,
    /// Points the shard owns.
    pub jobs: usize,
    /// Whether it has every point it owns.
    pub finished: bool,
    /// Its finished points, in the sweep's order.
    pub points: Vec<DonePoint>,
}

/// One finished point of a shard.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DonePoint {
    /// The point's index in the sweep's order, 0-based.
    pub job: usize,
    /// Its directory under the sweep directory.
    pub name: String,
    /// Its figures.
    pub result: PointResult,
}

/// The shard files of the sweep directory `dir`, by (N, I); none when `dir` does not exist.
fn read_shards(dir: &Path) -> Result<Vec<(Shard, PathBuf, ShardFile)>> {
    let entries = match std::fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => bail!("cannot read the sweep directory {}: {e}", dir.display()),
    };
    let mut out = Vec::new();
    for e in entries {
        let e = e.with_context(|| format!("cannot read the sweep directory {}", dir.display()))?;
        let Some(shard) = Shard::from_file_name(&e.file_name().to_string_lossy()) else {
            continue;
        };
        let path = e.path();
        let text = wivi_localizer::io::read_text(&path, MAX_SHARD_FILE_BYTES)
            .map_err(|m| anyhow::anyhow!("{} {m}", path.display()))?;
        let file: ShardFile = serde_json::from_str(&text)
            .with_context(|| format!("{} is not a shard file of wivi sweep", path.display()))?;
        if (file.shard, file.shards) != (shard.index, shard.count) {
            bail!(
                "{} says it is shard {} of {}, its name says {} of {}; it was renamed or edited",
                path.display(),
                file.shard,
                file.shards,
                shard.index,
                shard.count
            );
        }
        out.push((shard, path, file));
    }
    out.sort_by_key(|(s, _, _)| (s.count, s.index));
    Ok(out)
}

/// The finished points of `file` (shard `shard` of the sweep `key`), by job, each checked to
/// be one of the shard's.
fn points_of(
    key: &SweepKey,
    jobs: &[Job],
    (shard, path, file): (&Shard, &Path, &ShardFile),
) -> Result<BTreeMap<usize, PointResult>> {
    let mut out = BTreeMap::new();
    for p in &file.points {
        let ok = jobs.get(p.job).is_some_and(|j| {
            shard.owns(p.job) && j.matches(&p.result) && j.name(&key.day) == p.name
        });
        if !ok {
            bail!(
                "{}: point {} (\"{}\") is not one of shard {} of {}'s; the file was edited",
                path.display(),
                p.job,
                p.name,
                shard.index,
                shard.count
            );
        }
        out.insert(p.job, p.result.clone());
    }
    Ok(out)
}

/// Survey and training, as [`Experiment::train`], under an exclusive lock on `RUN/train.lock`
/// so that shards sharing the run directory record and train once: the first takes the lock,
/// the others wait for it and then keep what it made.
pub fn train_locked(exp: &Experiment, console: &Console) -> Result<Trained> {
    let root = &exp.layout.root;
    std::fs::create_dir_all(root).with_context(|| format!("cannot create {}", root.display()))?;
    let path = root.join("train.lock");
    let lock: File = OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&path)
        .with_context(|| format!("cannot open the lock {}", path.display()))?;
    let locked = match lock.try_lock() {
        Ok(()) => Ok(()),
        Err(TryLockError::WouldBlock) => {
            console.say(format!(
                "training: waiting for another shard's survey and training ({} is locked)",
                path.display()
            ));
            lock.lock()
        }
        Err(TryLockError::Error(e)) => Err(e),
    };
    locked.with_context(|| {
        format!(
            "cannot lock {} (the run directory must be on storage with file locks)",
            path.display()
        )
    })?;
    let trained = exp.train(console, &mut Default::default());
    drop(lock);
    trained
}

/// What a shard did.
#[derive(Debug, Clone, PartialEq)]
pub struct ShardOutcome {
    /// Its file.
    pub path: PathBuf,
    /// Points it owns.
    pub jobs: usize,
    /// Of which an earlier run had finished.
    pub kept: usize,
    /// Points of the whole sweep.
    pub total: usize,
}

/// Runs shard `shard` of the sweep `spec` on the main test day of `exp`: the survey and model
/// trained (or waited for, or kept) first, then each of its points not yet in its shard file,
/// the file rewritten after each.
pub fn run_shard(
    exp: &Experiment,
    spec: &SweepSpec,
    shard: Shard,
    console: &Console,
) -> Result<ShardOutcome> {
    let key = SweepKey::new(exp, spec)?;
    let dir = exp.layout.sweep();
    let jobs = key.jobs();
    let mut done = BTreeMap::new();
    for (s, path, file) in read_shards(&dir)? {
        if s.count != shard.count {
            bail!(
                "{} holds {}, a shard of a sweep in {} shards, not {}; remove it or choose \
                 another --out",
                dir.display(),
                path.display(),
                s.count,
                shard.count
            );
        }
        if let Some(d) = key.difference(&file.sweep) {
            bail!(
                "{} is a shard of another sweep ({d}); remove it or choose another --out",
                path.display()
            );
        }
        if s == shard {
            done = points_of(&key, &jobs, (&s, &path, &file))?;
        }
    }
    let trained = train_locked(exp, console)?;
    let mine: Vec<usize> = (0..jobs.len()).filter(|&j| shard.owns(j)).collect();
    let kept = mine.iter().filter(|j| done.contains_key(j)).count();
    if kept > 0 {
        console.say(format!(
            "shard {}/{}: kept {kept} finished point(s) of {}",
            shard.index,
            shard.count,
            mine.len()
        ));
    }
    let path = dir.join(shard.file_name());
    let write = |done: &BTreeMap<usize, PointResult>| -> Result<()> {
        let file = ShardFile {
            sweep: key.clone(),
            shard: shard.index,
            shards: shard.count,
            jobs: mine.len(),
            finished: mine.iter().all(|j| done.contains_key(j)),
            points: done
                .iter()
                .map(|(&job, result)| DonePoint {
                    job,
                    name: jobs[job].name(&key.day),
                    result: result.clone(),
                })
                .collect(),
        };
        let mut json = serde_json::to_vec_pretty(&file).context("cannot encode a shard file")?;
        json.push(b'\n');
        std::fs::create_dir_all(&dir)
            .with_context(|| format!("cannot create {}", dir.display()))?;
        write_atomic(&path, &json).with_context(|| format!("cannot write {}", path.display()))
    };
    for &j in &mine {
        if done.contains_key(&j) {
            continue;
        }
        let result = run_job((exp, &trained), &key, &jobs[j], console)?;
        done.insert(j, result);
        write(&done)?;
    }
    write(&done)?;
    Ok(ShardOutcome {
        path,
        jobs: mine.len(),
        kept,
        total: jobs.len(),
    })
}

/// Gathers the shards in the sweep directory `dir` into `sweep.json` and its figures there,
/// the bytes an unsharded run writes. Refuses shards of different sweeps or of another wivi
/// version, and missing or unfinished shards unless `partial`, which marks the file.
pub fn merge(dir: &Path, partial: bool) -> Result<SweepFile> {
    let shards = read_shards(dir)?;
    let Some((first, first_path, first_file)) = shards.first() else {
        bail!(
            "{} holds no shard of a sweep (shard-I-of-N.json); run `wivi sweep ... --shard I/N` \
             with --out the run directory first",
            dir.display()
        );
    };
    let key = first_file.sweep.clone();
    let here = env!("CARGO_PKG_VERSION");
    if key.wivi != here {
        bail!(
            "{} was made by wivi {}, this is wivi {here}; merge with the wivi that ran the shards, \
             or run them again",
            first_path.display(),
            key.wivi
        );
    }
    let n = first.count;
    for (s, path, file) in &shards[1..] {
        let why = match key.difference(&file.sweep) {
            _ if s.count != n => Some(format!("{} shards, not {n}", s.count)),
            d => d,
        };
        if let Some(why) = why {
            bail!(
                "{} holds shards of two different sweeps: {} differs from {} ({why}); remove the \
                 stale ones",
                dir.display(),
                name(path),
                name(first_path)
            );
        }
    }
    let jobs = key.jobs();
    let mut results: Vec<Option<PointResult>> = vec![None; jobs.len()];
    let mut finished = vec![false; n];
    for (s, path, file) in &shards {
        let points = points_of(&key, &jobs, (s, path, file))?;
        let owned = (0..jobs.len()).filter(|&j| s.owns(j)).count();
        if file.finished && points.len() != owned {
            bail!(
                "{} says it is finished but has {} of its {owned} points; run its shard again",
                path.display(),
                points.len()
            );
        }
        finished[s.index - 1] = file.finished;
        for (j, r) in points {
            results[j] = Some(r);
        }
    }
    let missing: Vec<usize> = (1..=n).filter(|i| !finished[i - 1]).collect();
    let partial_info = if missing.is_empty() {
        None
    } else if partial {
        Some(Partial {
            shards: n,
            missing_shards: missing,
            missing_points: results.iter().filter(|r| r.is_none()).count(),
            total_points: jobs.len(),
        })
    } else {
        let unfinished: Vec<String> = missing
            .iter()
            .filter(|&&i| shards.iter().any(|(s, _, _)| s.index == i))
            .map(|i| i.to_string())
            .collect();
        let list: Vec<String> = missing.iter().map(|i| i.to_string()).collect();
        let started = match unfinished.is_empty() {
            true => String::new(),
            false => format!(" ({} started but unfinished)", unfinished.join(", ")),
        };
        bail!(
            "{}: shard(s) {} of {n} missing{started}; run them (resubmit only their indices), or \
             give --partial for a sweep.json marked partial",
            dir.display(),
            list.join(", ")
        );
    };
    let file = assemble(&key, &results, partial_info);
    write_sweep(dir, &file)?;
    Ok(file)
}

/// A path's file name, for messages.
fn name(path: &Path) -> String {
    path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_and_refuse_in_one_sentence() {
        assert_eq!(Shard::parse("2/4").unwrap(), Shard { index: 2, count: 4 });
        assert_eq!(Shard::parse(" 1/1 ").unwrap(), Shard { index: 1, count: 1 });
        for (text, expected) in [
            (
                "0/4",
                "--shard: there is no shard 0 of 4; shards are numbered 1 to 4",
            ),
            (
                "5/4",
                "--shard: there is no shard 5 of 4; shards are numbered 1 to 4",
            ),
            ("x", "--shard: \"x\" is not I/N"),
            ("1/", "--shard: \"1/\" is not I/N"),
            ("-1/4", "--shard: \"-1/4\" is not I/N"),
            ("1/0", "--shard: \"1/0\" asks for 0 shards"),
        ] {
            let e = Shard::parse(text).unwrap_err().to_string();
            assert!(e.starts_with(expected), "{text}: {e}");
            assert!(!e.contains('\n'));
        }
    }

    #[test]
    fn every_job_belongs_to_exactly_one_shard_and_shards_are_equal_parts() {
        for n in 1..=7 {
            let shards: Vec<Shard> = (1..=n).map(|index| Shard { index, count: n }).collect();
            let mut sizes = vec![0; n];
            for job in 0..23 {
                let owners: Vec<usize> = shards
                    .iter()
                    .filter(|s| s.owns(job))
                    .map(|s| s.index)
                    .collect();
                assert_eq!(owners.len(), 1, "job {job} of {n} shards: {owners:?}");
                sizes[owners[0] - 1] += 1;
            }
            let (lo, hi) = (sizes.iter().min().unwrap(), sizes.iter().max().unwrap());
            assert!(hi - lo <= 1, "{n} shards: {sizes:?}");
        }
    }

    #[test]
    fn shard_file_names_round_trip() {
        let s = Shard {
            index: 3,
            count: 12,
        };
        assert_eq!(s.file_name(), "shard-3-of-12.json");
        assert_eq!(Shard::from_file_name(&s.file_name()), Some(s));
        for bad in [
            "shard-0-of-2.json",
            "shard-3-of-2.json",
            "shard-1-of-2.json.tmp",
            "sweep.json",
        ] {
            assert_eq!(Shard::from_file_name(bad), None, "{bad}");
        }
    }
}
