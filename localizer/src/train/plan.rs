//! What model a survey and settings make: its APs, cells, input shapes and networks, before
//! any weight is trained.

use super::TrainSettings;
use crate::dataset::{cell_problem, Dataset, DatasetError, DatasetKind};
use crate::features::{natural_side, ColumnStats, Standardize};
use crate::model::MODEL_SCHEMA_VERSION;
use crate::model::{
    ModelConfig, NetworkEntry, SurveyInfo, TrainResult, MAX_INPUT_SIDE, MIN_INPUT_SIDE,
};
use crate::nets::NetKind;
use std::path::Path;

/// A planned model: its configuration and, per model AP, its column in the survey.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The configuration, with empty training results.
    pub config: ModelConfig,
    /// For each of the model's APs, its column in the survey dataset.
    pub columns: Vec<usize>,
}

/// Plans the model that `settings` train from the survey `data` (read from `dir`, for
/// messages): keeps the survey's APs (the `max_aps` heard in the most scans when there are
/// more), takes the photos' side as input side (for WiFi-only, max(M, K) and at least 16),
/// and refuses what cannot be trained: a dataset that is not a survey, a record without a
/// cell, photos that are not square, a visual model on a dataset without photos, an input
/// side beyond [`MAX_INPUT_SIDE`].
pub fn plan(data: &Dataset, dir: &Path, settings: &TrainSettings) -> Result<Plan, DatasetError> {
    let m = &data.manifest;
    let mpath = dir.join("manifest.json");
    let rpath = dir.join("records.json");
    if m.kind != DatasetKind::Survey {
        return Err(DatasetError::new(
            &mpath,
            "kind",
            "is \"query\": a model is trained on a survey dataset (kind \"survey\"), one \
             record per surveyed point",
        ));
    }
    for r in &data.records {
        if let Some(why) = cell_problem(m.kind, r.cell, m.cells.len()) {
            return Err(DatasetError::new(
                &rpath,
                format!("records[{}].cell", r.id),
                why,
            ));
        }
    }
    if settings.scans_per_query == 0 || settings.photos_per_query == 0 {
        return Err(DatasetError::new(
            dir,
            "",
            "scans and photos per query must be at least 1",
        ));
    }
    if data.records.is_empty() {
        return Err(DatasetError::new(
            &rpath,
            "",
            "holds no records to train on",
        ));
    }
    let columns = select_aps(data, settings.max_aps.max(1));
    let k = columns.len();
    let aps: Vec<String> = columns.iter().map(|&j| m.aps[j].clone()).collect();
    let visual = !settings.wifi_only;
    let (photos_per_query, photo, side) = match (visual, m.image) {
        (false, _) => {
            let side = settings
                .input_side
                .unwrap_or(natural_side(settings.scans_per_query, k).max(MIN_INPUT_SIDE));
            (None, None, side)
        }
        (true, None) => {
            return Err(DatasetError::new(
                &mpath,
                "image",
                "is null: this dataset has no photos; train a WiFi-only model (--wifi-only)",
            ))
        }
        (true, Some(spec)) => {
            if spec.width != spec.height {
                return Err(DatasetError::new(
                    &mpath,
                    "image",
                    format!(
                        "photos are {}×{}; the networks take square photos",
                        spec.width, spec.height
                    ),
                ));
            }
            let side = spec.width as usize;
            if let Some(s) = settings.input_side.filter(|&s| s != side) {
                return Err(DatasetError::new(
                    &mpath,
                    "image",
                    format!("photos are {side}×{side} but an input side of {s} was asked"),
                ));
            }
            (Some(settings.photos_per_query), Some(spec), side)
        }
    };
    if side < MIN_INPUT_SIDE {
        return Err(DatasetError::new(
            &mpath,
            "image",
            format!("input side {side} is below LeNet's smallest, {MIN_INPUT_SIDE}"),
        ));
    }
    if side > MAX_INPUT_SIDE {
        let field = if visual { "image" } else { "aps" };
        return Err(DatasetError::new(
            &mpath,
            field,
            format!(
                "would make inputs of side {side}, beyond the largest, {MAX_INPUT_SIDE} \
                 (fewer APs, --max-aps, or smaller photos)"
            ),
        ));
    }
    let standardize = settings.features.standardize;
    let ap_stats = (standardize != Standardize::PerQuery).then(|| {
        let selected: Vec<Vec<i16>> = data
            .records
            .iter()
            .map(|r| {
                r.rssi
                    .values
                    .chunks_exact(m.k())
                    .flat_map(|row| columns.iter().map(move |&j| row[j]))
                    .collect()
            })
            .collect();
        let per_ap = ColumnStats::from_scans(
            selected.iter().map(|v| v.as_slice()),
            k,
            m.not_heard,
            settings.features.floor_dbm,
        );
        if standardize == Standardize::Pooled {
            per_ap.pooled()
        } else {
            per_ap
        }
    });
    let kinds: &[NetKind] = if visual {
        &NetKind::ALL
    } else {
        &[NetKind::Wifi]
    };
    let networks = kinds
        .iter()
        .flat_map(|&kind| {
            let members = match kind {
                NetKind::Visual => settings.visual_members,
                NetKind::Wifi => settings.wifi_members,
                NetKind::Joint => 1,
            };
            (0..members).map(move |member| NetworkEntry {
                name: kind,
                member,
                file: kind.member_file_name(member),
                in_channels: kind.in_channels(photos_per_query.unwrap_or(0)),
                result: TrainResult::default(),
            })
        })
        .collect();
    let config = ModelConfig {
        schema_version: MODEL_SCHEMA_VERSION,
        wivi_version: env!("CARGO_PKG_VERSION").to_string(),
        k,
        aps,
        n_cells: m.cells.len(),
        cells: m.cells.clone(),
        features: settings.features,
        ap_stats,
        scans_per_query: settings.scans_per_query,
        photos_per_query,
        photo,
        input_side: side,
        networks,
        training: settings.clone(),
        survey: SurveyInfo {
            source: m.provenance.source.clone(),
            scenario: m.provenance.scenario.clone(),
            day: m.provenance.day.clone(),
            seed: m.provenance.seed,
            k: m.k(),
            records: data.records.len(),
        },
    };
    Ok(Plan { config, columns })
}

/// The survey columns a model keeps: all, in order, when there are at most `max_aps`; else
/// the `max_aps` heard in the most scans (ties to the earlier column), in survey order.
fn select_aps(data: &Dataset, max_aps: usize) -> Vec<usize> {
    let k = data.k();
    if k <= max_aps {
        return (0..k).collect();
    }
    let nh = data.manifest.not_heard;
    let mut heard = vec![0usize; k];
    for r in &data.records {
        for row in r.rssi.values.chunks_exact(k) {
            for (h, &v) in heard.iter_mut().zip(row) {
                *h += usize::from(v != nh);
            }
        }
    }
    let mut order: Vec<usize> = (0..k).collect();
    order.sort_by(|&a, &b| heard[b].cmp(&heard[a]).then(a.cmp(&b)));
    let mut keep = order[..max_aps].to_vec();
    keep.sort_unstable();
    keep
}
