//! Predictions of a model on the records of a query dataset.

use super::{InputBuilder, Model, ModelError};
use crate::dataset::align::{column_map, mismatch, realign, Reference};
use crate::dataset::{Manifest, Record};
use crate::features::photos::{canonical_order, ring_group};
use crate::likelihood::Likelihoods;
use crate::nets::NetKind;
use candle_core::{Device, Module, Tensor};
use std::path::{Path, PathBuf};

/// Queries per forward pass.
const BATCH: usize = 64;

/// A model matched to one query dataset: the AP column map and what the dataset offers.
#[derive(Debug)]
pub struct Predictor<'m> {
    model: &'m Model,
    map: Vec<Option<usize>>,
    not_heard: i16,
    with_photos: bool,
    records_file: PathBuf,
    ignored: usize,
}

impl<'m> Predictor<'m> {
    pub(super) fn new(
        model: &'m Model,
        manifest: &Manifest,
        dataset: &Path,
    ) -> Result<Self, ModelError> {
        let c = &model.config;
        let mpath = model.dir.join(super::CONFIG_FILE);
        let both = |what: String| {
            Err(ModelError::new(
                &mpath,
                "",
                format!("cannot be used on {}: {what}", dataset.display()),
            ))
        };
        if let Some(why) = mismatch(Reference::Model, &c.cells, &c.aps, manifest) {
            return both(why);
        }
        let map = column_map(&manifest.aps, &c.aps);
        let shared = map.iter().filter(|m| m.is_some()).count();
        let with_photos = match (c.photo, manifest.image) {
            (Some(want), Some(have)) => {
                if want.width != have.width || want.height != have.height {
                    return both(format!(
                        "the model takes {}×{} photos and the dataset's are {}×{}",
                        want.width, want.height, have.width, have.height
                    ));
                }
                true
            }
            _ => false,
        };
        Ok(Predictor {
            model,
            map,
            not_heard: manifest.not_heard,
            with_photos,
            records_file: dataset.join("records.json"),
            ignored: manifest.k() - shared,
        })
    }

    /// Model APs the dataset lists.
    pub fn shared_aps(&self) -> usize {
        self.map.iter().filter(|m| m.is_some()).count()
    }

    /// Model APs the dataset does not list: always "not heard".
    pub fn missing_aps(&self) -> usize {
        self.map.len() - self.shared_aps()
    }

    /// Dataset APs the model never saw: ignored.
    pub fn ignored_aps(&self) -> usize {
        self.ignored
    }

    /// Whether predictions include `p_v` and `p_wv` (a visual model and a dataset with
    /// photos).
    pub fn with_photos(&self) -> bool {
        self.with_photos
    }

    /// The likelihoods of each record: its first M scans, and its first S photos evenly
    /// spread around (all of them when it has S), in heading order.
    pub fn predict_all(&self, records: &[Record]) -> Result<Vec<Likelihoods>, ModelError> {
        let c = &self.model.config;
        let mut input = InputBuilder::for_model(c);
        // The networks this dataset feeds, by kind of input: the members of a network share
        // its input and their outputs are averaged.
        let mut groups: Vec<(NetKind, Vec<usize>)> = Vec::new();
        for (i, n) in self.model.networks.iter().enumerate() {
            if !self.with_photos && n.kind.uses_photos() {
                continue;
            }
            match groups.iter_mut().find(|(k, _)| *k == n.kind) {
                Some((_, members)) => members.push(i),
                None => groups.push((n.kind, vec![i])),
            }
        }
        let kinds: Vec<NetKind> = groups.iter().map(|(k, _)| *k).collect();
        let mut out = Vec::with_capacity(records.len());
        let mut scratch = (Vec::new(), Vec::new());
        for chunk in records.chunks(BATCH) {
            let mut bufs: Vec<Vec<f32>> = kinds
                .iter()
                .map(|&k| vec![0f32; chunk.len() * input.sample_len(k)])
                .collect();
            for (slot, r) in chunk.iter().enumerate() {
                self.fill(&mut input, r, slot, &kinds, &mut bufs, &mut scratch)?;
            }
            let mut per_record: Vec<Likelihoods> = (0..chunk.len())
                .map(|_| Likelihoods {
                    p_w: Vec::new(),
                    p_v: None,
                    p_wv: None,
                })
                .collect();
            for ((kind, members), buf) in groups.iter().zip(&bufs) {
                // An ensemble's likelihood: the mean of its members' (one member: as it is).
                let mut mean = self.forward(members[0], buf, chunk.len(), &input)?;
                for &i in &members[1..] {
                    let probs = self.forward(i, buf, chunk.len(), &input)?;
                    for (m, p) in mean.iter_mut().zip(&probs) {
                        m.iter_mut().zip(p).for_each(|(m, p)| *m += p);
                    }
                }
                if members.len() > 1 {
                    let scale = 1.0 / members.len() as f32;
                    mean.iter_mut().flatten().for_each(|v| *v *= scale);
                }
                for (l, p) in per_record.iter_mut().zip(mean) {
                    match kind {
                        NetKind::Wifi => l.p_w = p,
                        NetKind::Visual => l.p_v = Some(p),
                        NetKind::Joint => l.p_wv = Some(p),
                    }
                }
            }
            out.extend(per_record);
        }
        Ok(out)
    }

    /// Writes record `r`'s inputs into slot `slot` of each network's batch buffer.
    fn fill(
        &self,
        input: &mut InputBuilder,
        r: &Record,
        slot: usize,
        kinds: &[NetKind],
        bufs: &mut [Vec<f32>],
        scratch: &mut (Vec<f32>, Vec<f32>),
    ) -> Result<(), ModelError> {
        let c = &self.model.config;
        let m = c.scans_per_query;
        let field = |f: &str| format!("records[{}].{f}", r.id);
        if r.rssi.rows < m {
            return Err(ModelError::new(
                &self.records_file,
                field("scans"),
                format!(
                    "has {} scans where the model needs M = {m} per query",
                    r.rssi.rows
                ),
            ));
        }
        let rssi = realign(&r.rssi.rows_slice(0, m), &self.map, self.not_heard);
        let side2 = input.side() * input.side();
        let wifi_len = crate::features::WIFI_PLANES * side2;
        let (wifi, photo) = scratch;
        wifi.resize(wifi_len, 0.0);
        input.wifi(&rssi.values, self.not_heard, wifi);
        if self.with_photos {
            let s = c.photos_per_query.unwrap_or(0);
            let p = r.photos.as_ref().ok_or_else(|| {
                ModelError::new(&self.records_file, field("image_file"), "has no photos")
            })?;
            let mut idx = ring_group(p.count, s, 0).ok_or_else(|| {
                ModelError::new(
                    &self.records_file,
                    field("photo_yaw_rad"),
                    format!(
                        "lists {} photos where the model needs S = {s} per query",
                        p.count
                    ),
                )
            })?;
            canonical_order(
                &mut idx,
                &r.photo_yaw_rad,
                c.training.photo_order_from_deg.to_radians(),
            );
            photo.resize(3 * s * side2, 0.0);
            input.photos(p, &idx, photo);
        }
        for (&k, buf) in kinds.iter().zip(bufs.iter_mut()) {
            let n = input.sample_len(k);
            let dst = &mut buf[slot * n..(slot + 1) * n];
            match k {
                NetKind::Wifi => dst.copy_from_slice(wifi),
                NetKind::Visual => dst.copy_from_slice(photo),
                NetKind::Joint => {
                    dst[..wifi_len].copy_from_slice(wifi);
                    dst[wifi_len..].copy_from_slice(photo);
                }
            }
        }
        Ok(())
    }

    /// Softmax outputs of the model's network `i` on a batch `buf` of `n` samples.
    fn forward(
        &self,
        i: usize,
        buf: &[f32],
        n: usize,
        input: &InputBuilder,
    ) -> Result<Vec<Vec<f32>>, ModelError> {
        let c = &self.model.config;
        let net = &self.model.networks[i];
        let file = self.model.dir.join(net.kind.member_file_name(net.member));
        let side = input.side();
        let ch = net.kind.in_channels(c.photos_per_query.unwrap_or(0));
        let temperature = c.networks.get(i).map_or(1.0, |e| e.result.temperature());
        let run = || -> candle_core::Result<Vec<Vec<f32>>> {
            let x = Tensor::from_slice(buf, (n, ch, side, side), &Device::Cpu)?;
            let mut logits = net.net.forward(&x)?;
            // Calibrated networks: softmax(z / T) (train::calibrate).
            if temperature != 1.0 {
                logits = (logits / temperature)?;
            }
            candle_nn::ops::softmax_last_dim(&logits)?.to_vec2::<f32>()
        };
        run().map_err(|e| crate::model::net_failure(&file, e))
    }
}
