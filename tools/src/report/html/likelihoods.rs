//! Reading a test day's `likelihoods.json` (schema 1, docs/metrics.md): the cells and, per
//! query, the vectors p_w, p_v, p_wv, p_wvm and final that the HTML report draws as maps.

use anyhow::{bail, Context, Result};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

/// The schema version this report reads.
const SCHEMA: u32 = 1;
/// Largest `likelihoods.json` read, in bytes (the default run's is a few MB).
const MAX_BYTES: u64 = 1 << 30;

/// One cell of the vectors, as the file gives it.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct CellEntry {
    /// Centre, x, in metres.
    pub x_m: f64,
    /// Centre, y, in metres.
    pub y_m: f64,
}

#[derive(Debug, Deserialize)]
struct QueryEntry {
    record: usize,
    #[serde(flatten)]
    vectors: BTreeMap<String, serde_json::Value>,
}

#[derive(Debug, Deserialize)]
struct File {
    schema: u32,
    cells: Vec<CellEntry>,
    vectors: Vec<String>,
    queries: Vec<QueryEntry>,
}

/// A day's likelihood vectors.
#[derive(Debug, Clone, PartialEq)]
pub struct Likelihoods {
    /// The cells, in the order of the vectors.
    pub cells: Vec<CellEntry>,
    /// The vectors' names, in the order of [`QueryVectors::values`].
    pub vectors: Vec<String>,
    /// Per query, in the file's order.
    pub queries: Vec<QueryVectors>,
}

/// One query's vectors.
#[derive(Debug, Clone, PartialEq)]
pub struct QueryVectors {
    /// The query record's id.
    pub record: usize,
    /// One per name of [`Likelihoods::vectors`]; `None` where the model has no such vector
    /// (a WiFi-only model's p_v).
    pub values: Vec<Option<Vec<f32>>>,
}

/// Reads `path`; `Ok(None)` when there is no such file (a test without a model).
pub fn read(path: &Path) -> Result<Option<Likelihoods>> {
    let meta = match std::fs::metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(e).with_context(|| format!("cannot read {}", path.display())),
    };
    let p = path.display();
    if !meta.is_file() {
        bail!("{p}: is not a regular file");
    }
    if meta.len() > MAX_BYTES {
        bail!(
            "{p}: is {} bytes, more than the {MAX_BYTES} read",
            meta.len()
        );
    }
    let bytes = std::fs::read(path).with_context(|| format!("cannot read {p}"))?;
    let file: File = serde_json::from_slice(&bytes)
        .with_context(|| format!("{p}: is not a likelihoods file"))?;
    parse(file)
        .map(Some)
        .map_err(|m| anyhow::anyhow!("{p}: {m}"))
}

/// Checks `file` against the schema: a phrase naming the field when it does not fit.
fn parse(file: File) -> Result<Likelihoods, String> {
    if file.schema != SCHEMA {
        return Err(format!(
            "schema: is {}, this wivi reads schema {SCHEMA}",
            file.schema
        ));
    }
    let n = file.cells.len();
    if let Some(i) = file
        .cells
        .iter()
        .position(|c| !c.x_m.is_finite() || !c.y_m.is_finite())
    {
        return Err(format!("cells[{i}]: is not a finite position"));
    }
    let mut queries = Vec::with_capacity(file.queries.len());
    for (q, entry) in file.queries.into_iter().enumerate() {
        let mut values = Vec::with_capacity(file.vectors.len());
        for name in &file.vectors {
            let field = format!("queries[{q}].{name}");
            let v = match entry.vectors.get(name) {
                None => return Err(format!("{field}: is missing")),
                Some(serde_json::Value::Null) => None,
                Some(v) => {
                    let v: Vec<f32> = serde_json::from_value(v.clone())
                        .map_err(|_| format!("{field}: is not a list of numbers"))?;
                    if v.len() != n {
                        return Err(format!("{field}: has {} values for {n} cells", v.len()));
                    }
                    if let Some(i) = v.iter().position(|x| !x.is_finite() || *x < 0.0) {
                        return Err(format!("{field}[{i}]: is not a probability"));
                    }
                    Some(v)
                }
            };
            values.push(v);
        }
        queries.push(QueryVectors {
            record: entry.record,
            values,
        });
    }
    Ok(Likelihoods {
        cells: file.cells,
        vectors: file.vectors,
        queries,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(text: &str) -> (tempfile::TempDir, std::path::PathBuf) {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("likelihoods.json");
        std::fs::write(&p, text).unwrap();
        (d, p)
    }

    #[test]
    fn a_file_in_the_schema_is_read_with_null_vectors_kept() {
        let (_d, p) = write(
            r#"{"schema":1,"cells":[{"x_m":1.5,"y_m":2.0,"area":null},{"x_m":3,"y_m":2,"area":"f"}],
            "vectors":["p_w","p_v"],"queries":[{"record":4,"p_w":[0.25,0.75],"p_v":null}]}"#,
        );
        let l = read(&p).unwrap().unwrap();
        assert_eq!(l.cells.len(), 2);
        assert_eq!(l.cells[1].x_m, 3.0);
        assert_eq!(l.vectors, ["p_w", "p_v"]);
        assert_eq!(l.queries[0].record, 4);
        assert_eq!(l.queries[0].values, vec![Some(vec![0.25, 0.75]), None]);
    }

    #[test]
    fn no_file_is_no_likelihoods() {
        let d = tempfile::tempdir().unwrap();
        assert_eq!(read(&d.path().join("likelihoods.json")).unwrap(), None);
    }

    #[test]
    fn bad_files_are_refused_naming_the_field() {
        for (text, want) in [
            (
                r#"{"schema":2,"cells":[],"vectors":[],"queries":[]}"#,
                "schema: is 2",
            ),
            (
                r#"{"schema":1,"cells":[{"x_m":0,"y_m":0}],"vectors":["p_w"],"queries":[{"record":0,"p_w":[0.5,0.5]}]}"#,
                "queries[0].p_w: has 2 values for 1 cells",
            ),
            (
                r#"{"schema":1,"cells":[{"x_m":0,"y_m":0}],"vectors":["p_w"],"queries":[{"record":0}]}"#,
                "queries[0].p_w: is missing",
            ),
            (
                r#"{"schema":1,"cells":[{"x_m":0,"y_m":0}],"vectors":["p_w"],"queries":[{"record":0,"p_w":[-1]}]}"#,
                "queries[0].p_w[0]: is not a probability",
            ),
            (r#"{"schema":1"#, "is not a likelihoods file"),
        ] {
            let (_d, p) = write(text);
            let e = crate::one_sentence(&read(&p).unwrap_err());
            assert!(e.contains(want) && e.contains("likelihoods.json"), "{e}");
        }
    }
}
