//! `likelihoods.json`: the likelihood vectors behind every query's estimates — the networks'
//! `p_w`, `p_v`, `p_wv`, their Hadamard product `p_wvm` and the double layer's `final` vector
//! after the median step — so that likelihood maps (`wivi explain`, the report) show why a
//! method won or lost. The schema: `docs/metrics.md`.

use crate::dataset::Cell;
use crate::fusion::{argmax, double_layer, p_wvm};
use crate::Likelihoods;
use serde::{Deserialize, Serialize};

/// Version of the `likelihoods.json` schema this wivi writes and reads.
pub const LIKELIHOODS_SCHEMA: u32 = 1;

/// The per-query vectors of `likelihoods.json`, in the order of the maps' panels.
pub const VECTORS: [&str; 5] = ["p_w", "p_v", "p_wv", "p_wvm", "final"];

/// `likelihoods.json`: `{"schema", "cells", "vectors", "queries"}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LikelihoodsFile {
    /// Schema version ([`LIKELIHOODS_SCHEMA`]).
    pub schema: u32,
    /// The model's cells, in the order of the vectors' values.
    pub cells: Vec<CellCentre>,
    /// Names of the per-query vectors, in panel order: always [`VECTORS`].
    pub vectors: Vec<String>,
    /// One per query record, in `estimates.json`'s query order.
    pub queries: Vec<QueryLikelihoods>,
}

/// Where a cell of the model lies.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CellCentre {
    /// Centre, x, in metres.
    pub x_m: f64,
    /// Centre, y, in metres.
    pub y_m: f64,
    /// Floor or area of the cell; `null` when unknown.
    pub area: Option<String>,
}

/// One query's likelihood vectors over the cells, each a probability vector.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct QueryLikelihoods {
    /// The query record's id in the query dataset.
    pub record: usize,
    /// `p_w`, the WiFi network's calibrated output.
    pub p_w: Vec<f32>,
    /// `p_v`, the visual network's; `null` for a WiFi-only model.
    pub p_v: Option<Vec<f32>>,
    /// `p_wv`, the joint network's; `null` for a WiFi-only model.
    pub p_wv: Option<Vec<f32>>,
    /// `p_wvm = p_w ⊙ p_v ⊙ p_wv`, renormalized (what `hadamard` takes the argmax of).
    pub p_wvm: Option<Vec<f32>>,
    /// The double layer's vector after the median step, renormalized (what `double_layer`
    /// takes the argmax of).
    #[serde(rename = "final")]
    pub final_: Option<Vec<f32>>,
}

impl QueryLikelihoods {
    /// The vector named `name` (one of [`VECTORS`]); `None` when absent or unknown.
    pub fn vector(&self, name: &str) -> Option<&[f32]> {
        match name {
            "p_w" => Some(&self.p_w),
            "p_v" => self.p_v.as_deref(),
            "p_wv" => self.p_wv.as_deref(),
            "p_wvm" => self.p_wvm.as_deref(),
            "final" => self.final_.as_deref(),
            _ => None,
        }
    }
}

impl LikelihoodsFile {
    /// The file for queries `records` (record ids, in query order) with the networks'
    /// likelihoods `l` over `cells`: `p_wvm` and `final` computed by the same functions as
    /// the `hadamard` and `double_layer` methods ([`p_wvm`], [`double_layer`]).
    pub fn new(cells: &[Cell], records: &[usize], l: &[Likelihoods]) -> LikelihoodsFile {
        assert_eq!(records.len(), l.len(), "one likelihood set per query");
        let queries = records
            .iter()
            .zip(l)
            .map(|(&record, l)| QueryLikelihoods {
                record,
                p_w: l.p_w.clone(),
                p_v: l.p_v.clone(),
                p_wv: l.p_wv.clone(),
                p_wvm: p_wvm(l).map(|v| to_f32_keeping_argmax(&v)),
                final_: double_layer(l).map(|v| to_f32_keeping_argmax(&v)),
            })
            .collect();
        LikelihoodsFile {
            schema: LIKELIHOODS_SCHEMA,
            cells: cells
                .iter()
                .map(|c| CellCentre {
                    x_m: c.x_m,
                    y_m: c.y_m,
                    area: c.area.clone(),
                })
                .collect(),
            vectors: VECTORS.iter().map(|v| v.to_string()).collect(),
            queries,
        }
    }

    /// What makes the file unusable, as `field: problem` (`queries[3].p_v: has 99 values for
    /// the 100 cells`): another schema, vectors of the wrong length or not probabilities, a
    /// WiFi-only query among visual ones; `None` when it is sound.
    pub fn problem(&self) -> Option<String> {
        if self.schema != LIKELIHOODS_SCHEMA {
            return Some(format!(
                "schema: is {}, this wivi reads schema {LIKELIHOODS_SCHEMA}",
                self.schema
            ));
        }
        if self.vectors != VECTORS {
            return Some(format!("vectors: is {:?}, not {VECTORS:?}", self.vectors));
        }
        let n = self.cells.len();
        if n == 0 {
            return Some("cells: is empty".into());
        }
        let visual = self.queries.first().is_some_and(|q| q.p_v.is_some());
        for (i, q) in self.queries.iter().enumerate() {
            for name in VECTORS {
                let field = format!("queries[{i}].{name}");
                let Some(v) = q.vector(name) else {
                    if name == "p_w" || visual {
                        return Some(format!("{field}: is null, queries[0].p_v is not"));
                    }
                    continue;
                };
                if name != "p_w" && !visual {
                    return Some(format!("{field}: is given, queries[0].p_v is null"));
                }
                if v.len() != n {
                    return Some(format!("{field}: has {} values for the {n} cells", v.len()));
                }
                if let Some(j) = v.iter().position(|p| !(p.is_finite() && *p >= 0.0)) {
                    return Some(format!("{field}[{j}]: is {}, not a probability", v[j]));
                }
                let sum: f64 = v.iter().map(|&p| p as f64).sum();
                if (sum - 1.0).abs() > 1e-3 {
                    return Some(format!("{field}: sums to {sum:.6}, not 1"));
                }
            }
        }
        None
    }
}

/// `v` in f32 (what the file stores), with its argmax kept: where rounding would make the
/// largest value equal to an earlier one (and so move the argmax to that cell), the largest
/// is raised by one unit in the last place, so that the argmax of the stored vector is the
/// cell the method picked.
fn to_f32_keeping_argmax(v: &[f64]) -> Vec<f32> {
    let mut out: Vec<f32> = v.iter().map(|&x| x as f32).collect();
    if let Some(best) = argmax(v) {
        if argmax(&out) != Some(best) && out[best].is_finite() && out[best] >= 0.0 {
            out[best] = f32::from_bits(out[best].to_bits() + 1);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cells(n: usize) -> Vec<Cell> {
        (0..n)
            .map(|i| Cell {
                id: format!("C{i}"),
                x_m: i as f64,
                y_m: 0.5,
                area: None,
            })
            .collect()
    }

    #[test]
    fn the_stored_vectors_are_the_methods_own_and_final_keeps_double_layers_argmax() {
        let l = Likelihoods {
            p_w: vec![0.6, 0.3, 0.1],
            p_v: Some(vec![0.25, 0.05, 0.7]),
            p_wv: Some(vec![0.5, 0.2, 0.3]),
        };
        let f = LikelihoodsFile::new(&cells(3), &[7], std::slice::from_ref(&l));
        assert_eq!(f.problem(), None);
        let q = &f.queries[0];
        assert_eq!(q.record, 7);
        let want: Vec<f32> = double_layer(&l)
            .unwrap()
            .iter()
            .map(|&x| x as f32)
            .collect();
        assert_eq!(q.final_.as_deref(), Some(&want[..]));
        let want: Vec<f32> = p_wvm(&l).unwrap().iter().map(|&x| x as f32).collect();
        assert_eq!(q.p_wvm.as_deref(), Some(&want[..]));
        let json = serde_json::to_string(&f).unwrap();
        assert!(
            json.contains("\"final\":[") && json.contains("\"area\":null"),
            "{json}"
        );
        assert_eq!(serde_json::from_str::<LikelihoodsFile>(&json).unwrap(), f);
    }

    #[test]
    fn rounding_to_f32_does_not_move_the_argmax_to_an_earlier_cell() {
        // Cell 1 is larger in f64, but both round to the same f32.
        let v = [0.3, 0.3 + 1e-12, 0.1];
        let naive: Vec<f32> = v.iter().map(|&x| x as f32).collect();
        assert_eq!(naive[0], naive[1]);
        assert_eq!((argmax(&v), argmax(&naive)), (Some(1), Some(0)));
        let kept = to_f32_keeping_argmax(&v);
        assert_eq!(argmax(&kept), Some(1));
        assert!(kept[1] > kept[0] && (kept[1] - kept[0]) < 1e-7);
    }

    #[test]
    fn a_wifi_only_query_has_null_visual_vectors_and_bad_files_are_named_by_field() {
        let l = Likelihoods {
            p_w: vec![0.5, 0.5],
            p_v: None,
            p_wv: None,
        };
        let mut f = LikelihoodsFile::new(&cells(2), &[0, 1], &[l.clone(), l]);
        assert_eq!(f.problem(), None);
        assert!(f.queries[1].p_wvm.is_none() && f.queries[1].final_.is_none());
        f.queries[1].p_w.push(0.0);
        assert_eq!(
            f.problem().as_deref(),
            Some("queries[1].p_w: has 3 values for the 2 cells")
        );
        f.queries[1].p_w = vec![0.5, f32::NAN];
        assert_eq!(
            f.problem().as_deref(),
            Some("queries[1].p_w[1]: is NaN, not a probability")
        );
        f.queries[1].p_w = vec![0.5, 0.2];
        assert_eq!(
            f.problem().as_deref(),
            Some("queries[1].p_w: sums to 0.700000, not 1")
        );
        f.queries[1].p_w = vec![0.5, 0.5];
        f.queries[1].p_v = Some(vec![0.5, 0.5]);
        assert_eq!(
            f.problem().as_deref(),
            Some("queries[1].p_v: is given, queries[0].p_v is null")
        );
        f.schema = 2;
        assert_eq!(
            f.problem().as_deref(),
            Some("schema: is 2, this wivi reads schema 1")
        );
    }
}
