//! What the HTML report's script draws, as one JSON value: per test day the floor's extent,
//! the model's cells, every method's figures, estimates and errors, each test point with its
//! photos and its survey cell's, and its likelihood vectors (those of `likelihoods.json`); the
//! photos once, as `data:` URIs.
//! Positions are rounded to the millimetre, errors and figures to 0.1 mm or 0.01 %: the page
//! shows two decimals, and the file stays small.

use super::photos::PhotoStore;
use crate::experiment::{DayResult, Experiment, Trained};
use anyhow::Result;
use serde::Serialize;
use wivi_localizer::dataset::Record;
use wivi_localizer::evaluation::LikelihoodsFile;
use wivi_localizer::Dataset;

/// The figures of the methods table, in report.md's order: (header, is a share).
pub const FIGURES: [(&str, bool); 10] = [
    ("RMSE", false),
    ("MAE", false),
    ("STD", false),
    ("mean", false),
    ("median", false),
    ("p90", false),
    ("max", false),
    ("≤1 m", true),
    ("≤2 m", true),
    ("≤3 m", true),
];

/// The whole page's data.
#[derive(Debug, Serialize)]
pub struct PageData {
    /// The scenario's name.
    pub scenario: String,
    /// Its master seed.
    pub seed: u64,
    /// The survey day's name.
    pub survey_day: String,
    /// Index in `days` of the main test day (the report's).
    pub main: usize,
    /// The table's columns: `[header, is a share]`.
    pub figures: Vec<(&'static str, bool)>,
    /// Every test day, in the scenario's order.
    pub days: Vec<DayData>,
    /// Every photo shown, as a `data:image/png` URI.
    pub photos: Vec<String>,
}

/// One test day.
#[derive(Debug, Serialize)]
pub struct DayData {
    /// The day's name.
    pub name: String,
    /// The floor's extent `[x0, y0, x1, y1]`, in metres.
    pub bounds: [f64; 4],
    /// The model's cells: `[x, y]` in metres.
    pub cells: Vec<[f64; 2]>,
    /// The model's cell ids, in `cells` order.
    pub cell_ids: Vec<String>,
    /// Every method, in evaluation order.
    pub methods: Vec<MethodData>,
    /// Every test point, in query order.
    pub points: Vec<PointData>,
    /// The likelihood vectors (`likelihoods.json`'s); `None` without a model.
    pub likelihoods: Option<LikelihoodData>,
}

/// One method on one day.
#[derive(Debug, Serialize)]
pub struct MethodData {
    /// Its name.
    pub name: String,
    /// Its colour in the figures, `#rrggbb`.
    pub color: String,
    /// Its figures, in [`FIGURES`] order (metres or shares).
    pub figures: Vec<f64>,
    /// Its estimate per test point, `[x, y]` in metres.
    pub estimates: Vec<[f64; 2]>,
    /// Its error per test point, in metres.
    pub errors: Vec<f64>,
}

/// One test point.
#[derive(Debug, Serialize)]
pub struct PointData {
    /// The query record's id.
    pub record: usize,
    /// True position `[x, y]`, in metres.
    pub truth: [f64; 2],
    /// The nearest survey cell: its id and centre, when known.
    pub cell: Option<(String, [f64; 2])>,
    /// The query's photos: `[photo index in PageData::photos, heading in degrees]`.
    pub photos: Vec<(usize, f64)>,
    /// The nearest cell's survey photos nearest in heading to each of `photos`.
    pub survey_photos: Vec<(usize, f64)>,
    /// Index of this point's vectors in [`LikelihoodData::queries`], when there are some.
    pub likelihoods: Option<usize>,
}

/// A day's likelihood vectors.
#[derive(Debug, Serialize)]
pub struct LikelihoodData {
    /// The cells of the vectors, `[x, y]` in metres.
    pub cells: Vec<[f64; 2]>,
    /// The vectors' names.
    pub vectors: Vec<String>,
    /// Per query, one vector per name (`None`: not computed by this model).
    pub queries: Vec<Vec<Option<Vec<f32>>>>,
}

fn mm(v: f64) -> f64 {
    (v * 1000.0).round() / 1000.0
}

fn fine(v: f64) -> f64 {
    (v * 10_000.0).round() / 10_000.0
}

fn at(x: f64, y: f64) -> [f64; 2] {
    [mm(x), mm(y)]
}

/// Heading of photo `i` of `r`, in whole degrees in [0, 360).
fn heading_deg(r: &Record, i: usize) -> f64 {
    r.photo_yaw_rad
        .get(i)
        .map_or(0.0, |y| y.to_degrees().rem_euclid(360.0).round() % 360.0)
}

/// The survey record of the cell with id `cell`.
fn survey_record<'a>(survey: &'a Dataset, cell: &str) -> Option<&'a Record> {
    survey.records.iter().find(|s| {
        s.cell
            .and_then(|c| survey.manifest.cells.get(c))
            .is_some_and(|c| c.id == cell)
    })
}

/// Test point `i` of `r`: its truth, cell and photos (added to `photos`).
fn point(
    r: &DayResult,
    i: usize,
    survey: &Dataset,
    lk: Option<&LikelihoodsFile>,
    photos: &mut PhotoStore,
) -> Result<PointData> {
    let e = &r.outcome.evaluation;
    let truth = e.truth[i];
    let q = r.queries.records.get(i);
    let record = q.map_or(i, |q| q.id);
    let cell = q
        .and_then(|q| q.cell)
        .and_then(|c| r.queries.manifest.cells.get(c));
    let mut own = Vec::new();
    let mut theirs = Vec::new();
    if let Some(q) = q {
        if let Some(p) = q.photos.as_ref() {
            for k in 0..p.count {
                own.push((photos.add(p, k)?, heading_deg(q, k)));
            }
        }
        let s = cell.and_then(|c| survey_record(survey, &c.id));
        if let (Some(s), Some(_)) = (s, q.photos.as_ref()) {
            if let Some(sp) = s.photos.as_ref() {
                for k in crate::report::views::nearest_headings(q, s) {
                    theirs.push((photos.survey(s.id, sp, k)?, heading_deg(s, k)));
                }
            }
        }
    }
    Ok(PointData {
        record,
        truth: at(truth.x_m, truth.y_m),
        cell: cell.map(|c| (c.id.clone(), at(c.x_m, c.y_m))),
        photos: own,
        survey_photos: theirs,
        likelihoods: lk.and_then(|l| l.queries.iter().position(|v| v.record == record)),
    })
}

/// The data of test day `r`, on the floor of its scene.
fn day(
    exp: &Experiment,
    trained: &Trained,
    r: &DayResult,
    lk: Option<&LikelihoodsFile>,
    photos: &mut PhotoStore,
) -> Result<DayData> {
    let scenario = &exp.scenario;
    let scene = scenario.day_scene(scenario.day(&r.day)?)?;
    let (lo, hi) = scene.bounds();
    let e = &r.outcome.evaluation;
    let cells = &trained.model.config.cells;
    let methods = e
        .methods
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let s = &m.summary;
            MethodData {
                name: m.name.clone(),
                color: super::floor::css(crate::report::method_color(&m.name, i)),
                figures: [
                    s.rmse_m, s.mae_m, s.std_m, s.mean_m, s.median_m, s.p90_m, s.max_m, s.under_1m,
                    s.under_2m, s.under_3m,
                ]
                .into_iter()
                .map(fine)
                .collect(),
                estimates: m
                    .estimates
                    .iter()
                    .map(|e| at(e.position.x_m, e.position.y_m))
                    .collect(),
                errors: m.errors_m.iter().copied().map(fine).collect(),
            }
        })
        .collect();
    let points = (0..e.truth.len())
        .map(|i| point(r, i, &trained.survey, lk, photos))
        .collect::<Result<Vec<_>>>()?;
    Ok(DayData {
        name: r.day.clone(),
        bounds: [lo[0] as f64, lo[1] as f64, hi[0] as f64, hi[1] as f64],
        cells: cells.iter().map(|c| at(c.x_m, c.y_m)).collect(),
        cell_ids: cells.iter().map(|c| c.id.clone()).collect(),
        methods,
        points,
        likelihoods: lk.map(|l| LikelihoodData {
            cells: l.cells.iter().map(|c| at(c.x_m, c.y_m)).collect(),
            vectors: l.vectors.clone(),
            queries: l
                .queries
                .iter()
                .map(|q| {
                    l.vectors
                        .iter()
                        .map(|n| q.vector(n).map(<[f32]>::to_vec))
                        .collect()
                })
                .collect(),
        }),
    })
}

/// The page's data: every day of `results`, with its likelihood vectors when it has some.
pub fn page_data(
    exp: &Experiment,
    trained: &Trained,
    results: &[DayResult],
    main: usize,
) -> Result<PageData> {
    let mut photos = PhotoStore::default();
    let days = results
        .iter()
        .map(|r| day(exp, trained, r, r.outcome.likelihoods.as_ref(), &mut photos))
        .collect::<Result<Vec<_>>>()?;
    Ok(PageData {
        scenario: exp.scenario.file.name.clone(),
        seed: exp.scenario.seeds.master,
        survey_day: exp.scenario.survey_day().name.clone(),
        main,
        figures: FIGURES.to_vec(),
        days,
        photos: photos.uris,
    })
}
