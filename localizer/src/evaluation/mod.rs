//! Running every method on a query dataset: per-method figures and per-query estimates, for
//! `metrics.json`, the table and the report's plots.

mod likelihoods;
mod report;

pub use likelihoods::{CellCentre, LikelihoodsFile, QueryLikelihoods, LIKELIHOODS_SCHEMA, VECTORS};
pub use report::{
    format_table, write_evaluation, write_report, EstimatesFile, MethodEstimates, MetricsFile,
    TruthColumns, EVALUATION, LIKELIHOODS_FILE,
};

use crate::dataset::{Cell, Dataset};
use crate::fusion::{argmax, double_layer, elementwise_median_of, hadamard_f64, p_wvm};
use crate::methods::{self, Estimate, Fingerprints, Method, NamedMethod, PhotoIndex};
use crate::metrics::{area_hit_share, Point, Summary};
use crate::Likelihoods;
use std::fmt;

/// What an evaluation needs besides the methods.
#[derive(Debug, Clone, Copy)]
pub struct EvaluationInput<'a> {
    /// The query dataset: ground-truth poses (and areas, through the records' cells).
    pub queries: &'a Dataset,
    /// The cells the likelihood vectors are over (the model's, from its training manifest).
    pub cells: &'a [Cell],
    /// The networks' likelihoods, one per query record; `None` without a model.
    pub likelihoods: Option<&'a [Likelihoods]>,
    /// The survey's fingerprints, for k-NN; `None` without a survey.
    pub fingerprints: Option<&'a Fingerprints>,
    /// The survey's photo thumbnails, for `visual_nn`; `None` without a survey with photos.
    pub photos: Option<&'a PhotoIndex>,
}

/// One method's results over all queries.
#[derive(Debug, Clone, PartialEq)]
pub struct MethodResult {
    /// The method's name.
    pub name: String,
    /// Its figures.
    pub summary: Summary,
    /// Its estimate per query, in query order.
    pub estimates: Vec<Estimate>,
    /// Error distance per query, in metres.
    pub errors_m: Vec<f64>,
    /// Share of queries whose estimated area (floor) is the true one, where both are known.
    pub area_hit: Option<f64>,
}

/// The results of every method on one query dataset.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// Number of queries.
    pub n_test: usize,
    /// Ground-truth position per query, in metres.
    pub truth: Vec<Point>,
    /// Time of each query, in seconds.
    pub times_s: Vec<f64>,
    /// True area (floor) per query, from its record's cell, when known.
    pub truth_area: Vec<Option<String>>,
    /// Per method, in the order asked for.
    pub methods: Vec<MethodResult>,
}

/// Inputs an evaluation cannot use, said in one sentence.
#[derive(Debug, Clone, PartialEq)]
pub struct EvaluationError(pub String);

impl fmt::Display for EvaluationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for EvaluationError {}

/// Runs every method of `methods` on the queries of `input`.
pub fn evaluate(
    input: EvaluationInput,
    methods: &[NamedMethod],
) -> Result<Evaluation, EvaluationError> {
    let q = input.queries;
    let err = |m: String| Err(EvaluationError(m));
    if q.records.is_empty() {
        return err("the query dataset has no records".into());
    }
    if methods.is_empty() {
        return err("no method to evaluate".into());
    }
    // k-NN refuses queries of another building or survey as the model does (Model::bind).
    let uses_fingerprints = methods
        .iter()
        .any(|m| matches!(m.method, Method::Knn(_) | Method::DoubleLayerKnn { .. }));
    if let Some(fp) = input.fingerprints.filter(|_| uses_fingerprints) {
        if let Some(why) = fp.mismatch(&q.manifest) {
            return err(format!(
                "the survey cannot be used on the query dataset: {why}"
            ));
        }
    }
    if let Some(l) = input.likelihoods {
        if input.cells.is_empty() {
            return err("the model lists no cells".into());
        }
        check_likelihoods(l, q.records.len(), input.cells.len())?;
    }
    let truth: Vec<Point> = q
        .records
        .iter()
        .map(|r| Point {
            x_m: r.pose.x_m,
            y_m: r.pose.y_m,
        })
        .collect();
    let times_s: Vec<f64> = q.records.iter().map(|r| r.pose.t_s).collect();
    let truth_area: Vec<Option<String>> = q
        .records
        .iter()
        .map(|r| r.cell.and_then(|c| q.manifest.cells[c].area.clone()))
        .collect();
    let mut results = Vec::with_capacity(methods.len());
    for m in methods {
        let estimates = run(&input, m, &times_s)?;
        let positions: Vec<Point> = estimates.iter().map(|e| e.position).collect();
        let summary = Summary::of(&positions, &truth).expect("at least one query");
        let errors_m = positions
            .iter()
            .zip(&truth)
            .map(|(e, t)| e.distance(t))
            .collect();
        let areas: Vec<Option<String>> = estimates.iter().map(|e| e.area.clone()).collect();
        results.push(MethodResult {
            name: m.name.clone(),
            summary,
            area_hit: area_hit_share(&areas, &truth_area),
            estimates,
            errors_m,
        });
    }
    Ok(Evaluation {
        n_test: q.records.len(),
        truth,
        times_s,
        truth_area,
        methods: results,
    })
}

/// The cell picked by `double_layer_knn`: the argmax of the element-wise median of
/// `p_w ⊙ p_v ⊙ p_wv ⊙ p_k` (renormalized), `p_w`, `p_v` and `p_k`; `None` for a WiFi-only
/// query.
fn double_layer_knn(l: &Likelihoods, p_k: &[f64]) -> Option<usize> {
    let as64 = |v: &[f32]| v.iter().map(|&x| x as f64).collect::<Vec<f64>>();
    let (p_w, p_v, p_wv) = (
        as64(&l.p_w),
        as64(l.p_v.as_deref()?),
        as64(l.p_wv.as_deref()?),
    );
    let product = hadamard_f64(&[&p_w, &p_v, &p_wv, p_k]);
    argmax(&elementwise_median_of(&[&product, &p_w, &p_v, p_k]))
}

fn check_likelihoods(
    l: &[Likelihoods],
    n_queries: usize,
    n_cells: usize,
) -> Result<(), EvaluationError> {
    if l.len() != n_queries {
        return Err(EvaluationError(format!(
            "{} likelihood sets for {n_queries} queries",
            l.len()
        )));
    }
    for (i, q) in l.iter().enumerate() {
        for (name, v) in [
            ("p_w", Some(&q.p_w)),
            ("p_v", q.p_v.as_ref()),
            ("p_wv", q.p_wv.as_ref()),
        ] {
            let Some(v) = v else { continue };
            if v.len() != n_cells {
                return Err(EvaluationError(format!(
                    "query {i}: {name} has {} values for {n_cells} cells",
                    v.len()
                )));
            }
            if let Some(j) = v.iter().position(|p| !(p.is_finite() && *p >= 0.0)) {
                return Err(EvaluationError(format!(
                    "query {i}: {name}[{j}] is {}, not a probability",
                    v[j]
                )));
            }
        }
    }
    Ok(())
}

/// The estimate at cell `c`.
fn at_cell(cells: &[Cell], c: usize) -> Estimate {
    Estimate {
        position: Point {
            x_m: cells[c].x_m,
            y_m: cells[c].y_m,
        },
        cell: Some(c),
        area: cells[c].area.clone(),
    }
}

/// Every query's estimate by method `m`.
fn run(
    input: &EvaluationInput,
    m: &NamedMethod,
    times_s: &[f64],
) -> Result<Vec<Estimate>, EvaluationError> {
    let missing = |what: &str| Err(EvaluationError(format!("method {} needs {what}", m.name)));
    if let Method::Knn(s) = m.method {
        let Some(fp) = input.fingerprints else {
            return missing("a survey dataset (--survey) for its fingerprints");
        };
        let q = input.queries;
        let map = fp.column_map(&q.manifest.aps);
        return q
            .records
            .iter()
            .map(|r| {
                fp.locate(r, &map, q.manifest.not_heard, s)
                    .ok_or_else(|| EvaluationError("the survey dataset has no scans".into()))
            })
            .collect();
    }
    if let Method::VisualNn { .. } = m.method {
        let Some(index) = input.photos else {
            return missing("a survey dataset with photos (--survey)");
        };
        return input
            .queries
            .records
            .iter()
            .map(|r| {
                index.locate(r).ok_or_else(|| {
                    EvaluationError(format!(
                        "method {}: query record {} has no photos of the survey's size",
                        m.name, r.id
                    ))
                })
            })
            .collect();
    }
    let Some(all) = input.likelihoods else {
        return missing("a model's likelihoods");
    };
    let cells = input.cells;
    if m.method.needs_vision() && all.iter().any(|l| l.p_v.is_none() || l.p_wv.is_none()) {
        return missing("the visual likelihoods p_v and p_wv, which a WiFi-only model lacks");
    }
    let by_cell = |pick: &dyn Fn(&Likelihoods) -> Option<usize>| -> Vec<Estimate> {
        all.iter()
            .map(|l| at_cell(cells, pick(l).unwrap_or(0)))
            .collect()
    };
    let est = match m.method {
        Method::Wifi => by_cell(&|l| argmax(&l.p_w)),
        Method::WifiMean => all
            .iter()
            .map(|l| {
                let total: f64 = l.p_w.iter().map(|&p| p as f64).sum();
                let mean = |f: &dyn Fn(&Cell) -> f64| {
                    cells
                        .iter()
                        .zip(&l.p_w)
                        .map(|(c, &p)| p as f64 * f(c))
                        .sum::<f64>()
                        / total
                };
                Estimate {
                    position: Point {
                        x_m: mean(&|c| c.x_m),
                        y_m: mean(&|c| c.y_m),
                    },
                    cell: None,
                    area: cells[argmax(&l.p_w).unwrap_or(0)].area.clone(),
                }
            })
            .collect(),
        Method::Visual => by_cell(&|l| argmax(l.p_v.as_deref()?)),
        Method::FirstLayer => by_cell(&|l| argmax(l.p_wv.as_deref()?)),
        Method::Hadamard => by_cell(&|l| argmax(&p_wvm(l)?)),
        Method::DoubleLayer => by_cell(&|l| argmax(&double_layer(l)?)),
        Method::DoubleLayerTrajectory(t) => {
            let h = by_cell(&|l| argmax(&p_wvm(l)?));
            let pos: Vec<Point> = h.iter().map(|e| e.position).collect();
            t.filter(&pos, times_s)
                .into_iter()
                .zip(h)
                .map(|(position, e)| Estimate {
                    position,
                    cell: None,
                    area: e.area,
                })
                .collect()
        }
        Method::DoubleLayerKnn { k } => {
            let Some(fp) = input.fingerprints else {
                return missing("a survey dataset (--survey) for its fingerprints");
            };
            if fp.cells().len() != cells.len() {
                return Err(EvaluationError(format!(
                    "method {}: the survey has {} cells and the model {}",
                    m.name,
                    fp.cells().len(),
                    cells.len()
                )));
            }
            let q = input.queries;
            let map = fp.column_map(&q.manifest.aps);
            let mut out = Vec::with_capacity(all.len());
            for (l, r) in all.iter().zip(&q.records) {
                let p_k = fp
                    .likelihood(r, &map, q.manifest.not_heard, k)
                    .ok_or_else(|| EvaluationError("the survey dataset has no scans".into()))?;
                let c = double_layer_knn(l, &p_k).unwrap_or(0);
                out.push(at_cell(cells, c));
            }
            out
        }
        Method::DistanceThreshold { radius_m } => by_cell(&|l| {
            let c = methods::within_radius_of_wifi(cells, &l.p_w, radius_m);
            Some(methods::pick_visual(&c, l.p_v.as_deref().unwrap_or(&[])))
        }),
        Method::ProbabilityThreshold { gamma } => by_cell(&|l| {
            let c = methods::wifi_probability_mass(&l.p_w, gamma);
            Some(methods::pick_visual(&c, l.p_v.as_deref().unwrap_or(&[])))
        }),
        Method::TopK { k } => by_cell(&|l| {
            let c = methods::wifi_top_k(&l.p_w, k);
            Some(methods::pick_visual(&c, l.p_v.as_deref().unwrap_or(&[])))
        }),
        Method::Tang(s) => by_cell(&|l| {
            let c = methods::tang_candidates(cells, &l.p_w, s);
            Some(methods::pick_visual(&c, l.p_v.as_deref().unwrap_or(&[])))
        }),
        Method::Knn(_) | Method::VisualNn { .. } => unreachable!("handled above"),
    };
    Ok(est)
}
