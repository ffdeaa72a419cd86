//! The paper's experiment end to end in one directory, stage by stage: the survey on the
//! survey day, training, the test run on each test day, every method evaluated, the report.
//! Each stage's output is kept; a rerun in the same directory skips the finished stages and
//! resumes an interrupted one (the recorder and the training resume to the same bytes). A
//! recording is kept only when its `scenario.toml` and `scene.toml` copies describe the same
//! recording; the run directory and each stage's directory must be new, empty or that
//! stage's own output (scenarios/README.md, "Where wivi writes, and what a resume keeps").
//!
//! ```text
//! OUT/survey/            survey dataset (the survey day)
//! OUT/model/             trained model (f_w, f_v, f_wv)
//! OUT/test/DAY/          query dataset of each test day
//! OUT/results/DAY/       metrics.json, estimates.json and likelihoods.json of each test day
//! OUT/report/            the report on the main (last) test day: metrics.json, report.md, PNGs
//! OUT/sweep/             `wivi sweep`: its query datasets, sweep.json, sweep.png
//! ```

mod console;
pub mod stages;

pub use console::Console;

use crate::evaluate::{evaluate_dataset, TestOutcome};
use anyhow::{anyhow, bail, Context, Result};
use std::path::{Path, PathBuf};
use std::time::Instant;
use wivi_localizer::methods::{Fingerprints, PhotoIndex, DEFAULT_BLOCKS, DEFAULT_FLOOR_DBM};
use wivi_localizer::model::Model;
use wivi_localizer::out_dir::{self, OutputKind};
use wivi_localizer::train::TrainSettings;
use wivi_localizer::Dataset;
use wivi_sim::scenario::Scenario;

/// Where a run keeps each stage's output.
#[derive(Debug, Clone, PartialEq)]
pub struct RunLayout {
    /// The run directory.
    pub root: PathBuf,
}

impl RunLayout {
    /// The survey dataset.
    pub fn survey(&self) -> PathBuf {
        self.root.join("survey")
    }

    /// The model directory.
    pub fn model(&self) -> PathBuf {
        self.root.join("model")
    }

    /// The query dataset of test day `day`.
    pub fn test(&self, day: &str) -> PathBuf {
        self.root.join("test").join(day)
    }

    /// The evaluation files of test day `day`.
    pub fn results(&self, day: &str) -> PathBuf {
        self.root.join("results").join(day)
    }

    /// The report directory.
    pub fn report(&self) -> PathBuf {
        self.root.join("report")
    }

    /// The sweep directory.
    pub fn sweep(&self) -> PathBuf {
        self.root.join("sweep")
    }
}

/// The directories of a run's stages.
const STAGES: [&str; 6] = ["survey", "model", "test", "results", "report", "sweep"];

/// The files a run directory may hold beside its stages: the lock under which the shards of
/// a sharded sweep train once ([`crate::sweep::shard::train_locked`]).
const RUN_FILES: [&str; 1] = ["train.lock"];

/// The directories a run directory may hold beside its stages, unchecked: the Slurm jobs'
/// logs of `deploy/slurm/sweep.sbatch`.
const RUN_LOGS: [&str; 1] = ["slurm"];

/// A run directory: wivi's own when it holds nothing but its stages' directories (each then
/// checked as the output of its stage) and [`RUN_FILES`].
const RUN: OutputKind = OutputKind {
    name: "run directory",
    is_own: |d| {
        std::fs::read_dir(d).is_ok_and(|entries| {
            entries.flatten().all(|e| {
                let name = e.file_name().to_string_lossy().to_string();
                wivi_localizer::io::is_temporary(&name)
                    || (STAGES.contains(&name.as_str()) && e.path().is_dir())
                    || (RUN_FILES.contains(&name.as_str()) && e.path().is_file())
                    || (RUN_LOGS.contains(&name.as_str()) && e.path().is_dir())
            })
        })
    },
    writes: &[
        "survey/manifest.json",
        "model/model.json",
        "report/metrics.json",
        "report/report.md",
    ],
};

/// The directory a run of `scenario` goes to by default: `runs/NAME-SEED`.
pub fn default_out(scenario: &Scenario) -> PathBuf {
    PathBuf::from("runs").join(format!("{}-{}", scenario.file.name, scenario.seeds.master))
}

/// One test day's evaluation.
#[derive(Debug)]
pub struct DayResult {
    /// The day's name.
    pub day: String,
    /// Its query dataset's directory.
    pub dir: PathBuf,
    /// The query dataset.
    pub queries: Dataset,
    /// The evaluation and its files.
    pub outcome: TestOutcome,
}

/// How long each stage took, in seconds (for the terminal, not for the report).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StageTimes {
    /// `(stage, seconds)` in the order run.
    pub stages: Vec<(String, f64)>,
}

impl StageTimes {
    /// Records that `stage` ran from `since` until now.
    pub fn add(&mut self, stage: impl Into<String>, since: Instant) {
        self.stages
            .push((stage.into(), since.elapsed().as_secs_f64()));
    }
}

/// An experiment: a scenario run in one directory.
pub struct Experiment {
    /// The scenario.
    pub scenario: Scenario,
    /// Its directory layout.
    pub layout: RunLayout,
    /// The training settings (the scenario's `[train]` table).
    pub settings: TrainSettings,
}

/// What the stages up to training produce: the survey, its directory and the model.
pub struct Trained {
    /// The survey dataset.
    pub survey: Dataset,
    /// The model.
    pub model: Model,
    /// The survey's fingerprints, for k-NN.
    pub fingerprints: Fingerprints,
    /// The survey's photo thumbnails, for `visual_nn`; `None` without photos.
    pub photos: Option<PhotoIndex>,
}

/// What [`Experiment::run`] made: the trained model, every test day's result, which of
/// them is the main one, and how long each stage took.
pub struct RunOutcome {
    /// The model, fingerprints and photo index trained on the survey.
    pub trained: Trained,
    /// Every test day's result, in file order.
    pub results: Vec<DayResult>,
    /// Index into `results` of the main test day.
    pub main: usize,
    /// Seconds of each stage.
    pub times: StageTimes,
}

impl Experiment {
    /// The experiment of `scenario` in `out`.
    pub fn new(scenario: Scenario, out: &Path) -> Experiment {
        let settings = crate::training_table::train_settings(&scenario);
        Experiment {
            scenario,
            layout: RunLayout {
                root: out.to_path_buf(),
            },
            settings,
        }
    }

    /// The main test day: the last test day of the scenario.
    pub fn main_test_day(&self) -> Result<String> {
        match self.scenario.test_days().last() {
            Some(d) => Ok(d.name.clone()),
            None => bail!(
                "{}: days: has no test day besides the survey's (\"{}\"); add a [[days]] table",
                self.scenario.path.display(),
                self.scenario.survey_day().name
            ),
        }
    }

    /// Refuses a run directory, or a stage's directory in it, that holds something other
    /// than wivi's output of that stage ([`wivi_localizer::out_dir`]), before anything is
    /// written.
    pub fn check_dirs(&self) -> Result<()> {
        let l = &self.layout;
        let mut dirs = vec![
            (l.root.clone(), &RUN),
            (l.survey(), &out_dir::DATASET),
            (l.model(), &out_dir::MODEL),
            (l.report(), &out_dir::EVALUATION),
        ];
        for day in self.scenario.test_days() {
            dirs.push((l.test(&day.name), &out_dir::DATASET));
            dirs.push((l.results(&day.name), &out_dir::EVALUATION));
        }
        for (dir, kind) in dirs {
            out_dir::check_out_dir(&dir, kind).map_err(|m| anyhow!("{}: {m}", dir.display()))?;
        }
        Ok(())
    }

    /// Survey and training, each kept from an earlier run when finished there.
    pub fn train(&self, console: &Console, times: &mut StageTimes) -> Result<Trained> {
        self.check_dirs()?;
        let t = Instant::now();
        let survey = stages::survey(self, console)?;
        times.add("survey", t);
        let t = Instant::now();
        let model = stages::model(self, &survey, console)?;
        times.add("training", t);
        let fingerprints = Fingerprints::new(&survey, DEFAULT_FLOOR_DBM);
        let photos = PhotoIndex::new(&survey, DEFAULT_BLOCKS);
        Ok(Trained {
            survey,
            model,
            fingerprints,
            photos,
        })
    }

    /// Every stage: survey, training, each test day recorded and evaluated. The report is
    /// the caller's ([`crate::report::write`] over the run's outcome).
    pub fn run(&self, console: &Console) -> Result<RunOutcome> {
        let main_day = self.main_test_day()?;
        let mut times = StageTimes::default();
        // Before any stage: a scenario that cannot be recorded fails here, in seconds, naming
        // its field, not hours into a stage.
        let t = Instant::now();
        wivi_sim::survey::check_scenario(&self.scenario)?;
        times.add("scenario check", t);
        let trained = self.train(console, &mut times)?;
        let mut results = Vec::new();
        for day in self.scenario.test_days() {
            let t = Instant::now();
            let dir = self.layout.test(&day.name);
            let queries = stages::query(&self.scenario, &day.name, &dir, console)?;
            times.add(format!("test run {}", day.name), t);
            let t = Instant::now();
            let outcome = self.evaluate(&trained, &queries, &dir)?;
            let res = self.layout.results(&day.name);
            crate::evaluate::write_outcome(&res, &outcome)
                .with_context(|| format!("cannot write {}", res.display()))?;
            times.add(format!("evaluation {}", day.name), t);
            results.push(DayResult {
                day: day.name.clone(),
                dir,
                queries,
                outcome,
            });
        }
        let main = results
            .iter()
            .position(|r| r.day == main_day)
            .unwrap_or(results.len() - 1);
        Ok(RunOutcome {
            trained,
            results,
            main,
            times,
        })
    }

    /// Every method on `queries` (read from `dir`) with the trained model and fingerprints.
    pub fn evaluate(
        &self,
        trained: &Trained,
        queries: &Dataset,
        dir: &Path,
    ) -> Result<TestOutcome> {
        evaluate_dataset(
            Some(&trained.model),
            Some(&trained.fingerprints),
            trained.photos.as_ref(),
            queries,
            dir,
            &[],
        )
        .with_context(|| format!("cannot evaluate on {}", dir.display()))
    }
}
