//! The stages that make files: the survey, the model, the test runs. Each is kept when an
//! earlier run finished it (after checking that it belongs to this experiment), resumed when
//! an earlier run was interrupted, and made otherwise.

use super::{Console, Experiment};
use crate::cmd::survey::describe;
use anyhow::{bail, Context, Result};
use std::path::Path;
use wivi_localizer::model::{Model, CONFIG_FILE};
use wivi_localizer::train::train_into;
use wivi_localizer::Dataset;
use wivi_sim::scenario::{Scenario, ScenarioFile, TrainingSpec};
use wivi_sim::survey::{record_survey, record_test, SCENARIO_COPY};

/// Whether a dataset directory holds a finished dataset (its manifest is written last).
fn finished(dir: &Path) -> bool {
    dir.join("manifest.json").exists()
}

/// The parts of a scenario file that a recording of `day` depends on: everything but the
/// training table, the other days and, for the survey, the test protocol.
fn recording_inputs(file: &ScenarioFile, day: &str, survey: bool) -> ScenarioFile {
    let mut f = file.clone();
    f.train = TrainingSpec::default();
    f.description.clear();
    f.days.retain(|d| d.name == day);
    if survey {
        f.survey.day = Some(day.to_string());
        f.test = Default::default();
    } else if f.survey.day.is_none() {
        f.survey.day = file.days.first().map(|d| d.name.clone());
    }
    f
}

/// Whether the scenario copy `copy` (the text of a dataset's `scenario.toml`) describes the
/// same recording of `day` as `scenario` does (`survey`: the survey, else a test run).
pub fn same_experiment(copy: &str, scenario: &Scenario, day: &str, survey: bool) -> bool {
    match toml::from_str::<ScenarioFile>(copy) {
        Ok(old) => {
            recording_inputs(&old, day, survey) == recording_inputs(&scenario.file, day, survey)
        }
        Err(_) => false,
    }
}

/// Refuses a finished dataset in `dir` that another scenario (or other settings) made.
fn check_kept(dir: &Path, scenario: &Scenario, day: &str, survey: bool) -> Result<()> {
    let copy = dir.join(SCENARIO_COPY);
    let text = std::fs::read_to_string(&copy).with_context(|| {
        format!(
            "{} holds a dataset without the {SCENARIO_COPY} a recording leaves; remove it or \
             choose another --out",
            dir.display()
        )
    })?;
    if !same_experiment(&text, scenario, day, survey) {
        bail!(
            "{} holds a recording of day \"{day}\" from another scenario than {} (its \
             {SCENARIO_COPY} differs); remove it or choose another --out",
            dir.display(),
            scenario.path.display()
        );
    }
    Ok(())
}

/// The survey dataset: kept, resumed or recorded.
pub fn survey(exp: &Experiment, console: &Console) -> Result<Dataset> {
    let dir = exp.layout.survey();
    let s = &exp.scenario;
    let day = s.survey_day().name.clone();
    if finished(&dir) {
        check_kept(&dir, s, &day, true)?;
        console.say(format!("survey: kept {}", dir.display()));
    } else {
        console.say(format!("survey: day \"{day}\" into {}", dir.display()));
        let mut bar = console.records("points");
        let summary = record_survey(s, &dir, &mut |p| bar.update(p))
            .with_context(|| format!("survey into {}", dir.display()))?;
        bar.finish();
        console.say(format!("  {}", describe(&dir, &summary)));
    }
    Dataset::read(&dir).with_context(|| format!("cannot read the survey {}", dir.display()))
}

/// The query dataset of test day `day` in `dir`: kept, resumed or recorded.
pub fn query(scenario: &Scenario, day: &str, dir: &Path, console: &Console) -> Result<Dataset> {
    if finished(dir) {
        check_kept(dir, scenario, day, false)?;
        console.say(format!("test run {day}: kept {}", dir.display()));
    } else {
        console.say(format!("test run: day \"{day}\" into {}", dir.display()));
        let mut bar = console.records("requests");
        let summary = record_test(scenario, day, dir, &mut |p| bar.update(p))
            .with_context(|| format!("test run of day \"{day}\" into {}", dir.display()))?;
        bar.finish();
        console.say(format!("  {}", describe(dir, &summary)));
    }
    Dataset::read(dir).with_context(|| format!("cannot read the test run {}", dir.display()))
}

/// The model: kept when an earlier run finished it with the same settings on this survey,
/// resumed or trained otherwise.
pub fn model(exp: &Experiment, survey: &Dataset, console: &Console) -> Result<Model> {
    let dir = exp.layout.model();
    if dir.join(CONFIG_FILE).exists() {
        let model = Model::load(&dir).context("cannot load the kept model")?;
        let c = &model.config;
        if c.training != exp.settings {
            bail!(
                "{} holds a model trained with other settings than {}'s [train] and [seeds] \
                 give; remove it or choose another --out",
                dir.display(),
                exp.scenario.path.display()
            );
        }
        let p = &survey.manifest.provenance;
        if c.survey.records != survey.records.len()
            || c.survey.k != survey.k()
            || c.survey.seed != p.seed
            || c.survey.day != p.day
        {
            bail!(
                "{} holds a model trained on another survey than {}; remove it or choose \
                 another --out",
                dir.display(),
                exp.layout.survey().display()
            );
        }
        console.say(format!("training: kept {}", dir.display()));
        return Ok(model);
    }
    let s = &exp.settings;
    console.say(format!(
        "training: {} into {} (at most {} epochs, {} pairs per point, patience {})",
        if s.wifi_only { "f_w" } else { "f_w, f_v, f_wv" },
        dir.display(),
        s.epochs,
        s.pairs_per_point
            .map_or("all".to_string(), |n| n.to_string()),
        s.patience
    ));
    let mut bar = console.training();
    train_into(survey, &exp.layout.survey(), &dir, s, &mut |p| {
        bar.update(p)
    })
    .with_context(|| format!("training into {}", dir.display()))?;
    // The model as saved: a fresh run and a resumed one predict from the same bytes.
    Model::load(&dir).context("cannot load the model just trained")
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn quick() -> (Scenario, String) {
        let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenarios/quick.toml");
        let text = std::fs::read_to_string(&path).unwrap();
        (Scenario::parse(&text, &path).unwrap(), text)
    }

    #[test]
    fn a_recording_is_kept_across_edits_that_do_not_change_it() {
        let (s, text) = quick();
        assert!(same_experiment(&text, &s, "day0", true));
        assert!(same_experiment(&text, &s, "day90", false));
        // Training settings and the description are not part of any recording.
        let edited = text
            .replace("epochs = 10", "epochs = 3")
            .replace("description = \"", "description = \"edited: ");
        assert!(same_experiment(&edited, &s, "day0", true));
        assert!(same_experiment(&edited, &s, "day90", false));
        // A test-day change leaves the survey but not the test run.
        let moved = text.replace("remove = \"AP-07\"", "remove = \"AP-08\"");
        assert!(same_experiment(&moved, &s, "day0", true));
        assert!(!same_experiment(&moved, &s, "day90", false));
        // The test protocol is not part of the survey; the survey's size is part of both.
        let denser = text.replace("request_every_m = 3.0", "request_every_m = 2.0");
        assert!(same_experiment(&denser, &s, "day0", true));
        assert!(!same_experiment(&denser, &s, "day90", false));
        let more = text.replace("scans_per_point = 200", "scans_per_point = 300");
        assert!(!same_experiment(&more, &s, "day0", true));
        assert!(!same_experiment(&more, &s, "day90", false));
        assert!(!same_experiment("not toml [", &s, "day0", true));
    }
}
