//! A sweep as a list of jobs: what identifies the sweep ([`SweepKey`]), its points in the
//! one order every run computes the same way ([`SweepKey::jobs`]), one point run
//! ([`run_job`]) and `sweep.json` assembled from the points ([`assemble`]).
//!
//! The order: the share sweep's points share by share, seed by seed, then each kind's points
//! kind by kind (in `ChangeKind::ALL` order, as given), level by level, seed by seed. An
//! unsharded sweep runs them in this order; shard I of N runs those whose 0-based index is
//! I − 1 modulo N (module [`super::shard`]). Every point needs the run's survey and model
//! first: that training is the job every other waits for or reuses.

use super::kinds::{kind_point, kind_sweep, ChangeKind, KindLevels, KindPoint, Level};
use super::{check, point_dir, summarize, variant, SweepFile, SweepPoint, SweepSpec};
use crate::experiment::{stages, Console, Experiment, Trained};
use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};
use wivi_sim::radio::random_reconfiguration;
use wivi_sim::scenario::Seeds;

use super::kinds::PointSettings;

/// Everything that makes two runs parts of the same sweep: the wivi version, the scenario
/// (its name, master seed and a digest of its contents), the day swept and every setting.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepKey {
    /// The version of wivi that ran it.
    pub wivi: String,
    /// The scenario's name.
    pub scenario: String,
    /// FNV-1a 64 of the scenario file as parsed (comments and layout aside), hexadecimal.
    pub scenario_digest: String,
    /// The scenario's master seed.
    pub seed: u64,
    /// The test day swept.
    pub day: String,
    /// Physical APs of the scene.
    pub n_aps: usize,
    /// Shares of the share sweep, in order.
    pub fractions: Vec<f32>,
    /// Seeds per share or level.
    pub seeds: usize,
    /// Farthest a moved AP goes, in metres.
    pub max_move_m: f32,
    /// The kinds swept, each with its levels, in order.
    pub kinds: Vec<KindLevels>,
    /// APs whose power a power sweep steps.
    pub power_aps: usize,
}

/// One point of a sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Job {
    /// A share of the APs reconfigured at random, at one seed.
    Share {
        /// The share.
        fraction: f32,
        /// The seed's index.
        seed_index: usize,
    },
    /// One level of one kind, at one seed.
    Kind {
        /// The kind.
        kind: ChangeKind,
        /// The level.
        level: Level,
        /// The seed's index.
        seed_index: usize,
    },
}

/// A point's figures, as the share sweep or a kind sweep records it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PointResult {
    /// A point of the share sweep.
    Share(SweepPoint),
    /// A point of a kind sweep.
    Kind(KindPoint),
}

/// FNV-1a, 64 bits.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0100_0000_01b3)
    })
}

impl SweepKey {
    /// The sweep `spec` on the main test day of `exp`, its settings checked against the
    /// scene; `Err` is one sentence naming the flag.
    pub fn new(exp: &Experiment, spec: &SweepSpec) -> Result<SweepKey> {
        let sc = &exp.scenario;
        let n_aps = sc.scene.access_points.len();
        let power_aps = check(spec, n_aps)?;
        let day = exp.main_test_day()?;
        let text = toml::to_string(&sc.file).context("cannot write the sweep's scenario")?;
        Ok(SweepKey {
            wivi: env!("CARGO_PKG_VERSION").to_string(),
            scenario: sc.file.name.clone(),
            scenario_digest: format!("{:016x}", fnv1a(text.as_bytes())),
            seed: sc.seeds.master,
            day,
            n_aps,
            fractions: spec.fractions.clone(),
            seeds: spec.seeds,
            max_move_m: spec.max_move_m,
            kinds: spec.kinds.clone(),
            power_aps,
        })
    }

    /// Every point, in the sweep's order.
    pub fn jobs(&self) -> Vec<Job> {
        let mut jobs = Vec::new();
        for &fraction in &self.fractions {
            for seed_index in 0..self.seeds {
                jobs.push(Job::Share {
                    fraction,
                    seed_index,
                });
            }
        }
        for k in &self.kinds {
            for &level in &k.levels {
                for seed_index in 0..self.seeds {
                    jobs.push(Job::Kind {
                        kind: k.kind,
                        level,
                        seed_index,
                    });
                }
            }
        }
        jobs
    }

    /// What the points share besides their kind and level.
    pub fn settings(&self) -> PointSettings {
        PointSettings {
            seeds: self.seeds,
            max_move_m: self.max_move_m,
            power_aps: self.power_aps,
        }
    }

    /// What differs between this sweep and `other`, for messages ("other --seeds"); `None`
    /// when they are the same sweep.
    pub fn difference(&self, other: &SweepKey) -> Option<String> {
        let d = if self.wivi != other.wivi {
            format!("made by wivi {}, not {}", other.wivi, self.wivi)
        } else if self.scenario != other.scenario
            || self.scenario_digest != other.scenario_digest
            || self.seed != other.seed
            || self.n_aps != other.n_aps
        {
            format!(
                "another scenario: \"{}\" with seed {} (digest {})",
                other.scenario, other.seed, other.scenario_digest
            )
        } else if self.day != other.day {
            format!("another test day, \"{}\"", other.day)
        } else if self.fractions != other.fractions {
            "other --ap-change shares".to_string()
        } else if self.seeds != other.seeds {
            format!("--seeds {}, not {}", other.seeds, self.seeds)
        } else if self.max_move_m != other.max_move_m {
            format!("--max-move-m {}, not {}", other.max_move_m, self.max_move_m)
        } else if self.kinds != other.kinds {
            "other kind sweeps (--remove, --move, --replace, --power, --light, --people)"
                .to_string()
        } else if self.power_aps != other.power_aps {
            format!("--power-aps {}, not {}", other.power_aps, self.power_aps)
        } else {
            return None;
        };
        Some(d)
    }
}

impl Job {
    /// The point's directory name under the sweep directory (its query dataset).
    pub fn name(&self, day: &str) -> String {
        match *self {
            Job::Share {
                fraction,
                seed_index,
            } => point_dir(day, fraction, seed_index),
            Job::Kind {
                kind,
                level,
                seed_index,
            } => super::kinds::point_dir(day, kind, level, seed_index),
        }
    }

    /// Whether `result` is this point's (its kind of sweep, share or level and seed).
    pub fn matches(&self, result: &PointResult) -> bool {
        match (*self, result) {
            (
                Job::Share {
                    fraction,
                    seed_index,
                },
                PointResult::Share(p),
            ) => p.fraction == fraction && p.seed_index == seed_index,
            (
                Job::Kind {
                    level, seed_index, ..
                },
                PointResult::Kind(p),
            ) => p.level == level && p.seed_index == seed_index,
            _ => false,
        }
    }
}

/// Runs the point `job` of the sweep `key` with the run's `trained` model: its test run
/// recorded (or kept) under the run's `sweep/`, every method evaluated.
pub fn run_job(
    (exp, trained): (&Experiment, &Trained),
    key: &SweepKey,
    job: &Job,
    console: &Console,
) -> Result<PointResult> {
    let sc = &exp.scenario;
    let dir = exp.layout.sweep();
    let day = &key.day;
    match *job {
        Job::Share {
            fraction,
            seed_index,
        } => {
            let v = variant(sc, day, fraction, key.max_move_m, seed_index)?;
            let qdir = dir.join(point_dir(day, fraction, seed_index));
            let queries = stages::query(&v, day, &qdir, console)?;
            let outcome = exp.evaluate(trained, &queries, &qdir)?;
            let changes = random_reconfiguration(
                &sc.scene,
                fraction,
                key.max_move_m,
                Seeds::for_day(v.seeds.changes, day),
            );
            Ok(PointResult::Share(SweepPoint {
                fraction,
                seed_index,
                changes,
                n_test: outcome.evaluation.n_test,
                methods: outcome.metrics.methods,
            }))
        }
        Job::Kind {
            kind,
            level,
            seed_index,
        } => kind_point(
            (exp, trained),
            (day, &dir),
            (kind, level),
            seed_index,
            &key.settings(),
            console,
        )
        .map(PointResult::Kind),
    }
}

/// `sweep.json` of the sweep `key` from its points' `results`, one per job in the sweep's
/// order (`None`: a point a partial merge lacks; `partial` then says which shards).
pub fn assemble(
    key: &SweepKey,
    results: &[Option<PointResult>],
    partial: Option<super::Partial>,
) -> SweepFile {
    let mut points = Vec::new();
    let mut of_kind: Vec<(ChangeKind, KindPoint)> = Vec::new();
    for (job, r) in key.jobs().iter().zip(results) {
        match (job, r) {
            (_, Some(PointResult::Share(p))) => points.push(p.clone()),
            (Job::Kind { kind, .. }, Some(PointResult::Kind(p))) => {
                of_kind.push((*kind, p.clone()))
            }
            // A kind point at a share job: callers keep only results their job `matches`.
            (Job::Share { .. }, Some(PointResult::Kind(_))) | (_, None) => {}
        }
    }
    let kinds = key
        .kinds
        .iter()
        .map(|k| {
            let mine = of_kind
                .iter()
                .filter(|(kind, _)| *kind == k.kind)
                .map(|(_, p)| p.clone())
                .collect();
            kind_sweep(k, key.power_aps, mine)
        })
        .collect();
    SweepFile {
        scenario: key.scenario.clone(),
        seed: key.seed,
        day: key.day.clone(),
        n_aps: key.n_aps,
        max_move_m: key.max_move_m,
        fractions: key.fractions.clone(),
        seeds: key.seeds,
        summary: summarize(&key.fractions, &points),
        points,
        kinds,
        partial,
    }
}
