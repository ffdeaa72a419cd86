//! The stages that make files: the survey, the model, the test runs. Each is kept when an
//! earlier run finished it (after checking that it belongs to this experiment), resumed when
//! an earlier run was interrupted, and made otherwise.

use super::{Console, Experiment};
use crate::progress::describe;
use anyhow::{bail, Context, Result};
use std::path::Path;
use wivi_localizer::model::{Model, CONFIG_FILE};
use wivi_localizer::train::train_into;
use wivi_localizer::Dataset;
use wivi_sim::scenario::Scenario;
use wivi_sim::survey::{check_recording, record_survey, record_test};

/// Whether a dataset directory holds a finished dataset (its manifest is written last).
fn finished(dir: &Path) -> bool {
    dir.join("manifest.json").exists()
}

/// Refuses a finished dataset in `dir` that another scenario, other settings or another
/// scene made (its `scenario.toml` and `scene.toml` say which).
fn check_kept(dir: &Path, scenario: &Scenario, day: &str, survey: bool) -> Result<()> {
    Ok(check_recording(dir, scenario, day, survey)?)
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
        // A model is trained on a finished survey: one beside a survey still to record was
        // trained on a survey that is gone (removed after an edit of the scenario or scene).
        let model = exp.layout.model();
        if model.join(CONFIG_FILE).exists() || model.join(".partial/plan.json").exists() {
            bail!(
                "{} holds a model trained on a survey that {} no longer holds (it is missing or \
                 unfinished); remove {} too, or choose another --out",
                model.display(),
                dir.display(),
                model.display()
            );
        }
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
    let members = |name: &str, m: usize| match m {
        1 => name.to_string(),
        m => format!("{name} ({m} members)"),
    };
    let nets = if s.wifi_only {
        members("f_w", s.wifi_members)
    } else {
        format!(
            "{}, {}, f_wv",
            members("f_w", s.wifi_members),
            members("f_v", s.visual_members)
        )
    };
    console.say(format!(
        "training: {nets} into {} (at most {} epochs, {} pairs per point, patience {})",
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
