//! Evaluating a query dataset: every localization method the inputs allow, with a model's
//! likelihoods, a survey's fingerprints and its photo index, as the files `wivi test` and
//! `wivi run` write (`metrics.json`, `estimates.json`, `likelihoods.json`). Library logic
//! below both commands.

use anyhow::{bail, Result};
use std::path::Path;
use wivi_localizer::dataset::Cell;
use wivi_localizer::evaluation::{
    evaluate, write_evaluation, EstimatesFile, Evaluation, EvaluationInput, LikelihoodsFile,
    MetricsFile,
};
use wivi_localizer::methods::{self, Available, Fingerprints, NamedMethod, PhotoIndex};
use wivi_localizer::model::Model;
use wivi_localizer::{Dataset, Likelihoods};

/// What an evaluation computed.
#[derive(Debug)]
pub struct TestOutcome {
    /// The evaluation.
    pub evaluation: Evaluation,
    /// The metrics written to `metrics.json`.
    pub metrics: MetricsFile,
    /// The per-query estimates written to `estimates.json`.
    pub estimates: EstimatesFile,
    /// The per-query likelihood vectors written to `likelihoods.json`; `None` without a model.
    pub likelihoods: Option<LikelihoodsFile>,
}

/// Evaluates on `queries` (read from `data`) the methods named in `methods` (default: every
/// one that the model and survey given allow), with the model's likelihoods, the survey's
/// fingerprints for k-NN and its photo thumbnails for `visual_nn`.
pub fn evaluate_dataset(
    model: Option<&Model>,
    fingerprints: Option<&Fingerprints>,
    photos: Option<&PhotoIndex>,
    queries: &Dataset,
    data: &Path,
    methods: &[String],
) -> Result<TestOutcome> {
    let (cells, likelihoods) = match model {
        Some(model) => {
            let (cells, l) = model_likelihoods(model, queries, data)?;
            (cells, Some(l))
        }
        None => (queries.manifest.cells.clone(), None),
    };
    if likelihoods.is_none() && fingerprints.is_none() {
        bail!("nothing to evaluate: give --model, --survey or both");
    }
    let has_vision = likelihoods
        .as_ref()
        .is_some_and(|l| l.iter().all(|q| q.p_v.is_some() && q.p_wv.is_some()));
    let methods: Vec<NamedMethod> = if methods.is_empty() {
        methods::default_methods(Available {
            model: likelihoods.is_some(),
            vision: has_vision,
            survey: fingerprints.is_some(),
            photos: photos.is_some() && queries.manifest.image.is_some(),
        })
    } else {
        methods
            .iter()
            .map(|n| methods::parse(n.trim()))
            .collect::<Result<_, _>>()?
    };
    let evaluation = evaluate(
        EvaluationInput {
            queries,
            cells: &cells,
            likelihoods: likelihoods.as_deref(),
            fingerprints,
            photos,
        },
        &methods,
    )?;
    let p = &queries.manifest.provenance;
    let scenario = if p.scenario.is_empty() {
        p.source.clone()
    } else {
        p.scenario.clone()
    };
    let metrics = MetricsFile::new(&scenario, p.seed, &evaluation);
    let ids: Vec<usize> = queries.records.iter().map(|r| r.id).collect();
    let likelihoods = likelihoods
        .as_deref()
        .map(|l| LikelihoodsFile::new(&cells, &ids, l));
    let estimates = EstimatesFile::new(&evaluation, ids);
    Ok(TestOutcome {
        evaluation,
        metrics,
        estimates,
        likelihoods,
    })
}

/// Writes the files of `outcome` into `dir` atomically: `metrics.json`, `estimates.json` and,
/// when a model was used, `likelihoods.json` ([`write_evaluation`]).
pub fn write_outcome(dir: &Path, outcome: &TestOutcome) -> std::io::Result<()> {
    write_evaluation(
        dir,
        &outcome.metrics,
        &outcome.estimates,
        outcome.likelihoods.as_ref(),
    )
}

/// The model's cells and its likelihoods for every record of `queries` (read from
/// `data`): the model checks that the dataset has its cells and aligns the AP columns.
fn model_likelihoods(
    model: &Model,
    queries: &Dataset,
    data: &Path,
) -> Result<(Vec<Cell>, Vec<Likelihoods>)> {
    let predictor = model.bind(&queries.manifest, data)?;
    let likelihoods = predictor.predict_all(&queries.records)?;
    Ok((model.config.cells.clone(), likelihoods))
}
