//! `wivi test`: every localization method on a query dataset; `metrics.json`,
//! `estimates.json`, `likelihoods.json` (with a model) and a table of methods × figures.

use crate::evaluate::{evaluate_dataset, write_outcome, TestOutcome};
use anyhow::{bail, Context, Result};
use clap::Args;
use std::io::Write;
use std::path::PathBuf;
use wivi_localizer::dataset::align::{mismatch, Reference};
use wivi_localizer::dataset::DatasetKind;
use wivi_localizer::evaluation::{format_table, LIKELIHOODS_FILE};
use wivi_localizer::features::floor_dbm_problem;
use wivi_localizer::methods::{Fingerprints, PhotoIndex, DEFAULT_BLOCKS, DEFAULT_FLOOR_DBM};
use wivi_localizer::model::Model;
use wivi_localizer::out_dir::{check_apart, check_out_dir, EVALUATION};
use wivi_localizer::Dataset;

/// Arguments of `wivi test`.
#[derive(Args, Debug, Clone)]
pub struct TestArgs {
    /// Model directory (from `wivi train`); without it only k-NN runs (needs --survey).
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// Query dataset directory.
    #[arg(long)]
    pub data: PathBuf,
    /// Report directory: metrics.json, estimates.json and (with --model) likelihoods.json
    /// are written there.
    #[arg(long)]
    pub out: PathBuf,
    /// Survey dataset directory, for the k-NN fingerprinting baseline.
    #[arg(long)]
    pub survey: Option<PathBuf>,
    /// Methods to run, comma-separated (e.g. wifi,double_layer,top_k_5); default: every one
    /// the inputs allow.
    #[arg(long, value_delimiter = ',')]
    pub methods: Vec<String>,
    /// RSSI given to an AP not heard, for k-NN, in dBm (the UJI README's k-NN uses -105).
    #[arg(long, default_value_t = DEFAULT_FLOOR_DBM, allow_hyphen_values = true)]
    pub knn_floor_dbm: f64,
    /// Take a survey dataset's own records as the queries (--data): how well the networks
    /// fit their training data; without it --data must be a query dataset.
    #[arg(long)]
    pub survey_as_queries: bool,
}

/// Runs `wivi test`: evaluates, writes the report files, prints the table.
pub fn run(args: TestArgs) -> Result<()> {
    let e = evaluate_args(&args)?;
    let mut files = vec![
        args.out.join("metrics.json"),
        args.out.join("estimates.json"),
    ];
    if e.likelihoods.is_some() {
        files.push(args.out.join(LIKELIHOODS_FILE));
    }
    let names: Vec<String> = files.iter().map(|f| f.display().to_string()).collect();
    let (last, rest) = names.split_last().expect("two files at least");
    let text = format!(
        "{}wrote {} and {last}\n",
        format_table(&e.evaluation),
        rest.join(", ")
    );
    // A closed pipe (`wivi test ... | head`) is not an error of the evaluation.
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(e.into()),
        _ => Ok(()),
    }
}

/// Evaluates the methods `args` asks for and writes the report files.
pub fn evaluate_args(args: &TestArgs) -> Result<TestOutcome> {
    // NaN would make every distance NaN and k-NN pick cells at random.
    if let Some(why) = floor_dbm_problem(args.knn_floor_dbm) {
        bail!("--knn-floor-dbm {why}");
    }
    let inputs = [
        (Some(&args.data), "the query dataset"),
        (args.model.as_ref(), "the model"),
        (args.survey.as_ref(), "the survey dataset"),
    ];
    for (input, what) in inputs {
        if let Some(input) = input {
            check_apart(&args.out, input, what).map_err(anyhow::Error::msg)?;
        }
    }
    // Refused before the evaluation, not after it.
    check_out_dir(&args.out, &EVALUATION)
        .map_err(|m| anyhow::anyhow!("{}: {m}", args.out.display()))?;
    let queries = Dataset::read(&args.data)
        .with_context(|| format!("cannot read the query dataset {}", args.data.display()))?;
    if queries.manifest.kind == DatasetKind::Survey && !args.survey_as_queries {
        bail!(
            "{}: kind: is \"survey\": wivi test localizes the records of a query dataset \
             (kind \"query\"); give --survey-as-queries to evaluate on a survey's own records",
            args.data.join("manifest.json").display()
        );
    }
    let survey = match &args.survey {
        Some(dir) => {
            let s = Dataset::read(dir)
                .with_context(|| format!("cannot read the survey dataset {}", dir.display()))?;
            let manifest = dir.join("manifest.json");
            if s.manifest.kind != DatasetKind::Survey {
                bail!(
                    "{}: kind: is \"query\": --survey takes a survey dataset (kind \"survey\"), \
                     whose records are the surveyed points k-NN and visual_nn compare with",
                    manifest.display()
                );
            }
            // As a model refuses them (Model::bind): another building, another survey.
            let m = &s.manifest;
            if let Some(why) = mismatch(Reference::Survey, &m.cells, &m.aps, &queries.manifest) {
                bail!(
                    "{}: cannot be used on {}: {why}",
                    manifest.display(),
                    args.data.display()
                );
            }
            Some(s)
        }
        None => None,
    };
    let fingerprints = survey
        .as_ref()
        .map(|s| Fingerprints::new(s, args.knn_floor_dbm));
    let photos = survey
        .as_ref()
        .and_then(|s| PhotoIndex::new(s, DEFAULT_BLOCKS));
    let model = match &args.model {
        Some(dir) => Some(Model::load(dir).context("cannot load the model")?),
        None => None,
    };
    let outcome = evaluate_dataset(
        model.as_ref(),
        fingerprints.as_ref(),
        photos.as_ref(),
        &queries,
        &args.data,
        &args.methods,
    )?;
    write_outcome(&args.out, &outcome)
        .with_context(|| format!("cannot write the report into {}", args.out.display()))?;
    Ok(outcome)
}
