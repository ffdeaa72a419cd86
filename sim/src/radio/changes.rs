//! Changes to a scene's access points, as scenario data: remove, move, re-power, re-band,
//! replace (new BSSIDs) and add; a seeded random reconfiguration of a share of the APs; and
//! seeded changes of one kind to a number of APs ([`changes_of_kind`], the kind sweeps).
//!
//! In a scenario file each change is one entry of an array of tables, keyed by its action
//! (`sim/src/radio/README.md` has the full reference):
//!
//! ```toml
//! [[changes.aps]]
//! remove = "AP-07"
//!
//! [[changes.aps]]
//! move = { ap = "AP-03", to = [12.0, 4.5] }
//!
//! [[changes.aps]]
//! set_power = { ap = "AP-02", tx_2g4_dbm = 17.0 }
//!
//! [[changes.aps]]
//! change_band = { bssid = "00:1a:2b:00:03:01", band = "5GHz", channel = 36 }
//!
//! [[changes.aps]]
//! replace = { ap = "AP-05" }
//!
//! [[changes.aps]]
//! add = { id = "AP-40", at = [30.0, 8.0], bssids = [{ bssid = "02:00:00:00:40:01", band = "2.4GHz" }] }
//! ```

use super::noise::{combine, key_of, mix};
use crate::geometry::point_in_polygon;
use crate::scene::{AccessPoint, Band, Bssid, Scene};
use crate::world::{Crossing, World};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::collections::HashSet;
use std::fmt;
use std::path::Path;

/// One change to the scene's access points.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ApChange {
    /// Switch the physical AP with this id off: none of its BSSIDs is heard any more.
    Remove(String),
    /// Move a physical AP.
    Move {
        /// The AP's id.
        ap: String,
        /// New position `[x, y]`, in metres.
        to: [f32; 2],
        /// New antenna height, in metres; default: unchanged.
        #[serde(default)]
        height_m: Option<f32>,
    },
    /// Change a physical AP's transmit power on one band or both.
    SetPower {
        /// The AP's id.
        ap: String,
        /// New 2.4 GHz EIRP, in dBm; default: unchanged.
        #[serde(default)]
        tx_2g4_dbm: Option<f32>,
        /// New 5 GHz EIRP, in dBm; default: unchanged.
        #[serde(default)]
        tx_5g_dbm: Option<f32>,
    },
    /// Move one BSSID to the other band.
    ChangeBand {
        /// The BSSID.
        bssid: String,
        /// Its new band.
        band: Band,
        /// Its new channel number; default: none.
        #[serde(default)]
        channel: Option<u32>,
    },
    /// Replace a physical AP by new hardware in the same place: every BSSID is new (never
    /// heard before); bands, SSIDs and channels stay.
    Replace {
        /// The AP's id.
        ap: String,
        /// The new BSSIDs; default: locally administered addresses drawn from the seed, one
        /// per old BSSID.
        #[serde(default)]
        bssids: Option<Vec<Bssid>>,
    },
    /// Install a new physical AP (same fields as a scene's `[[access_points]]`).
    Add(AccessPoint),
}

/// A change that cannot be applied: which one, the field, and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct ChangeError {
    /// Position of the change in the list.
    pub index: usize,
    /// The field, relative to the change: `move.to`.
    pub field: String,
    /// What is wrong, as a phrase without a trailing full stop.
    pub message: String,
}

impl fmt::Display for ChangeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "aps[{}].{}: {}", self.index, self.field, self.message)
    }
}

impl std::error::Error for ChangeError {}

impl ApChange {
    /// The action's key in TOML: `remove`, `move`, ….
    pub fn action(&self) -> &'static str {
        match self {
            ApChange::Remove(_) => "remove",
            ApChange::Move { .. } => "move",
            ApChange::SetPower { .. } => "set_power",
            ApChange::ChangeBand { .. } => "change_band",
            ApChange::Replace { .. } => "replace",
            ApChange::Add(_) => "add",
        }
    }
}

/// The scene after `changes`, applied in order; `seed` draws the BSSIDs of replacements that
/// do not name theirs. The result is validated like a scene file (APs inside the outline and
/// outside solids, BSSIDs well formed and unique).
pub fn apply_ap_changes(
    scene: &Scene,
    changes: &[ApChange],
    seed: u64,
) -> Result<Scene, ChangeError> {
    let mut out = scene.clone();
    if changes.is_empty() {
        return Ok(out);
    }
    // AP changes move no solid: the scene's world checks every step.
    let world = World::new(scene);
    for (index, change) in changes.iter().enumerate() {
        let err = |field: &str, message: String| ChangeError {
            index,
            field: format!("{}{}", change.action(), field),
            message,
        };
        match change {
            ApChange::Remove(id) => {
                let i = find_ap(&out, id).ok_or_else(|| err("", unknown_ap(id)))?;
                out.access_points.remove(i);
            }
            ApChange::Move { ap, to, height_m } => {
                let i = find_ap(&out, ap).ok_or_else(|| err(".ap", unknown_ap(ap)))?;
                inside(&out, *to).map_err(|m| err(".to", m))?;
                out.access_points[i].at = *to;
                if let Some(h) = *height_m {
                    if !(h.is_finite() && h > 0.0) {
                        return Err(err(
                            ".height_m",
                            format!("must be a positive height, is {h}"),
                        ));
                    }
                    out.access_points[i].height_m = h;
                }
            }
            ApChange::SetPower {
                ap,
                tx_2g4_dbm,
                tx_5g_dbm,
            } => {
                let i = find_ap(&out, ap).ok_or_else(|| err(".ap", unknown_ap(ap)))?;
                if tx_2g4_dbm.is_none() && tx_5g_dbm.is_none() {
                    return Err(err(
                        "",
                        "names no power: give tx_2g4_dbm or tx_5g_dbm".into(),
                    ));
                }
                for (name, v) in [("tx_2g4_dbm", tx_2g4_dbm), ("tx_5g_dbm", tx_5g_dbm)] {
                    if let Some(v) = v {
                        if !v.is_finite() {
                            return Err(err(
                                &format!(".{name}"),
                                format!("must be a number, is {v}"),
                            ));
                        }
                    }
                }
                let a = &mut out.access_points[i];
                a.tx_2g4_dbm = tx_2g4_dbm.unwrap_or(a.tx_2g4_dbm);
                a.tx_5g_dbm = tx_5g_dbm.unwrap_or(a.tx_5g_dbm);
            }
            ApChange::ChangeBand {
                bssid,
                band,
                channel,
            } => {
                let wanted = bssid.to_ascii_lowercase();
                let b = out
                    .access_points
                    .iter_mut()
                    .flat_map(|a| a.bssids.iter_mut())
                    .find(|b| b.bssid.to_ascii_lowercase() == wanted)
                    .ok_or_else(|| err(".bssid", format!("no AP broadcasts BSSID {bssid}")))?;
                b.band = *band;
                b.channel = *channel;
            }
            ApChange::Replace { ap, bssids } => {
                let i = find_ap(&out, ap).ok_or_else(|| err(".ap", unknown_ap(ap)))?;
                let new = match bssids {
                    Some(list) => {
                        if list.is_empty() {
                            return Err(err(
                                ".bssids",
                                "an AP must broadcast at least one BSSID".into(),
                            ));
                        }
                        list.clone()
                    }
                    None => {
                        let mut taken = bssid_set(&out);
                        taken.extend(bssid_set(scene));
                        out.access_points[i]
                            .bssids
                            .iter()
                            .enumerate()
                            .map(|(j, b)| Bssid {
                                bssid: fresh_bssid(
                                    combine(combine(seed, key_of(ap)), (index * 64 + j) as u64),
                                    &mut taken,
                                ),
                                ..b.clone()
                            })
                            .collect()
                    }
                };
                let old: HashSet<String> = bssid_set(&out);
                for (j, b) in new.iter().enumerate() {
                    if old.contains(&b.bssid.to_ascii_lowercase()) {
                        return Err(err(
                            &format!(".bssids[{j}]"),
                            format!(
                                "BSSID {} is already on the floor: a replacement's are new",
                                b.bssid
                            ),
                        ));
                    }
                }
                out.access_points[i].bssids = new;
            }
            ApChange::Add(ap) => {
                if find_ap(&out, &ap.id).is_some() {
                    return Err(err(".id", format!("AP id \"{}\" is already used", ap.id)));
                }
                inside(&out, ap.at).map_err(|m| err(".at", m))?;
                out.access_points.push(ap.clone());
            }
        }
        // The scene's own checks of its APs (BSSID form and uniqueness, APs inside the
        // outline, under the ceiling and outside solids) on the result of each step, so the
        // error names the change that broke it.
        world
            .check_access_points(&out, Path::new("<changed scene>"))
            .map_err(|e| err("", e.without_file()))?;
    }
    Ok(out)
}

/// A reconfiguration of `round(fraction × APs)` physical APs chosen at random, each removed,
/// moved, replaced or re-powered with equal odds: as a list of changes (scenario data, so a
/// sweep's report can print what it did). Moves go up to `max_move_m` in a random direction,
/// to a place inside the outline and outside every solid (an AP that finds none in 1000 draws
/// stays); power changes are ±3 or ±6 dB on both bands (the step of enterprise APs' transmit
/// power control, e.g. Cisco RRM's 3 dB levels).
pub fn random_reconfiguration(
    scene: &Scene,
    fraction: f32,
    max_move_m: f32,
    seed: u64,
) -> Vec<ApChange> {
    let mut rng = ChaCha8Rng::seed_from_u64(combine(seed, key_of("reconfigure")));
    let n = scene.access_points.len();
    let count = ((fraction.clamp(0.0, 1.0) * n as f32).round() as usize).min(n);
    let mut order: Vec<usize> = (0..n).collect();
    order.shuffle(&mut rng);
    let mut chosen = order[..count].to_vec();
    chosen.sort_unstable();
    let world = World::new(scene);
    let mut probe = Vec::new();
    let mut out = Vec::with_capacity(count);
    for i in chosen {
        let ap = &scene.access_points[i];
        let change = match rng.random_range(0..4u32) {
            0 => ApChange::Remove(ap.id.clone()),
            1 => ApChange::Move {
                ap: ap.id.clone(),
                to: free_spot_near(scene, &world, ap, max_move_m, &mut rng, &mut probe),
                height_m: None,
            },
            2 => ApChange::Replace {
                ap: ap.id.clone(),
                bssids: None,
            },
            _ => {
                let step = [-6.0f32, -3.0, 3.0, 6.0][rng.random_range(0..4usize)];
                ApChange::SetPower {
                    ap: ap.id.clone(),
                    tx_2g4_dbm: Some(ap.tx_2g4_dbm + step),
                    tx_5g_dbm: Some(ap.tx_5g_dbm + step),
                }
            }
        };
        out.push(change);
    }
    out
}

/// One kind of change applied to `count` physical APs drawn at random ([`changes_of_kind`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum KindOfChange {
    /// `count` APs removed.
    Remove {
        /// Number of APs.
        count: usize,
    },
    /// `count` APs moved, each up to `max_move_m` away to a free spot (as
    /// [`random_reconfiguration`] moves them).
    Move {
        /// Number of APs.
        count: usize,
        /// Farthest an AP goes, in metres.
        max_move_m: f32,
    },
    /// `count` APs replaced by new hardware (new BSSIDs).
    Replace {
        /// Number of APs.
        count: usize,
    },
    /// `count` APs re-powered by `step_db` on both bands, up or down (the sign drawn per AP).
    Power {
        /// Number of APs.
        count: usize,
        /// Size of the power step, in dB (≥ 0).
        step_db: f32,
    },
}

/// Changes of one kind to APs of `scene` drawn from `seed`. The APs are the first `count` of
/// a seeded order of all the physical APs, and what happens to each (a move's destination, a
/// power step's sign) is drawn from the seed and the AP's id alone, so for one seed a larger
/// count changes a superset of the APs of a smaller one, the shared ones alike. A power step
/// of 0 dB changes nothing (no change listed). `Err` when `count` exceeds the scene's APs or
/// the step is not a number ≥ 0.
pub fn changes_of_kind(
    scene: &Scene,
    kind: KindOfChange,
    seed: u64,
) -> Result<Vec<ApChange>, String> {
    let count = match kind {
        KindOfChange::Remove { count }
        | KindOfChange::Move { count, .. }
        | KindOfChange::Replace { count }
        | KindOfChange::Power { count, .. } => count,
    };
    let n = scene.access_points.len();
    if count > n {
        return Err(format!(
            "{count} APs asked for, the scene has {n} physical APs"
        ));
    }
    let mut order: Vec<usize> = (0..n).collect();
    order.shuffle(&mut ChaCha8Rng::seed_from_u64(combine(
        seed,
        key_of("kind/order"),
    )));
    let per_ap = |ap: &AccessPoint| ChaCha8Rng::seed_from_u64(combine(seed, key_of(&ap.id)));
    let drawn = order[..count].iter().map(|&i| &scene.access_points[i]);
    Ok(match kind {
        KindOfChange::Remove { .. } => drawn.map(|ap| ApChange::Remove(ap.id.clone())).collect(),
        KindOfChange::Replace { .. } => drawn
            .map(|ap| ApChange::Replace {
                ap: ap.id.clone(),
                bssids: None,
            })
            .collect(),
        KindOfChange::Move { max_move_m, .. } => {
            if !(max_move_m.is_finite() && max_move_m >= 0.0) {
                return Err(format!("a move distance must be ≥ 0 m, is {max_move_m}"));
            }
            let world = World::new(scene);
            let mut probe = Vec::new();
            drawn
                .map(|ap| ApChange::Move {
                    ap: ap.id.clone(),
                    to: free_spot_near(scene, &world, ap, max_move_m, &mut per_ap(ap), &mut probe),
                    height_m: None,
                })
                .collect()
        }
        KindOfChange::Power { step_db, .. } => {
            if !(step_db.is_finite() && step_db >= 0.0) {
                return Err(format!("a power step must be ≥ 0 dB, is {step_db}"));
            }
            if step_db == 0.0 {
                return Ok(Vec::new());
            }
            drawn
                .map(|ap| {
                    let step = if per_ap(ap).random::<bool>() {
                        step_db
                    } else {
                        -step_db
                    };
                    ApChange::SetPower {
                        ap: ap.id.clone(),
                        tx_2g4_dbm: Some(ap.tx_2g4_dbm + step),
                        tx_5g_dbm: Some(ap.tx_5g_dbm + step),
                    }
                })
                .collect()
        }
    })
}

/// A random place up to `max_move_m` from `ap`, uniform over the disc, inside the outline and
/// outside every solid; `ap.at` when 1000 draws find none.
fn free_spot_near(
    scene: &Scene,
    world: &World,
    ap: &AccessPoint,
    max_move_m: f32,
    rng: &mut ChaCha8Rng,
    probe: &mut Vec<Crossing>,
) -> [f32; 2] {
    for _ in 0..1000 {
        let r = max_move_m * rng.random::<f32>().sqrt();
        let a = rng.random::<f32>() * std::f32::consts::TAU;
        let p = [ap.at[0] + r * a.cos(), ap.at[1] + r * a.sin()];
        if !point_in_polygon(p, &scene.outline) {
            continue;
        }
        // The scene's own test: a 2 cm vertical probe through the antenna.
        let h = ap.height_m;
        world.segment_crossings([p[0], p[1], h - 0.01], [p[0], p[1], h + 0.01], probe);
        if probe.is_empty() {
            return p;
        }
    }
    ap.at
}

fn find_ap(scene: &Scene, id: &str) -> Option<usize> {
    scene.access_points.iter().position(|a| a.id == id)
}

fn unknown_ap(id: &str) -> String {
    format!("no AP has id \"{id}\"")
}

fn inside(scene: &Scene, p: [f32; 2]) -> Result<(), String> {
    if !(p[0].is_finite() && p[1].is_finite()) {
        return Err(format!(
            "coordinates must be numbers, found [{}, {}]",
            p[0], p[1]
        ));
    }
    if !point_in_polygon(p, &scene.outline) {
        return Err(format!("[{}, {}] is outside the floor outline", p[0], p[1]));
    }
    Ok(())
}

fn bssid_set(scene: &Scene) -> HashSet<String> {
    scene
        .access_points
        .iter()
        .flat_map(|a| a.bssids.iter().map(|b| b.bssid.to_ascii_lowercase()))
        .collect()
}

/// A locally administered unicast BSSID (`02:…`) drawn from `key`, not in `taken` (added).
fn fresh_bssid(key: u64, taken: &mut HashSet<String>) -> String {
    let mut h = mix(key);
    loop {
        let b = h.to_le_bytes();
        let s = format!(
            "02:{:02x}:{:02x}:{:02x}:{:02x}:{:02x}",
            b[0], b[1], b[2], b[3], b[4]
        );
        if taken.insert(s.clone()) {
            return s;
        }
        h = mix(h);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn building() -> Scene {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/teaching-building.toml");
        Scene::load(&path).unwrap()
    }

    fn ids(changes: &[ApChange]) -> Vec<String> {
        changes
            .iter()
            .map(|c| match c {
                ApChange::Remove(id) => id.clone(),
                ApChange::Move { ap, .. }
                | ApChange::SetPower { ap, .. }
                | ApChange::Replace { ap, .. } => ap.clone(),
                other => panic!("unexpected change {other:?}"),
            })
            .collect()
    }

    #[test]
    fn a_kind_changes_exactly_count_distinct_aps_and_more_includes_fewer() {
        let scene = building();
        let n = scene.access_points.len();
        for seed in [1, 2, 3] {
            let remove = |count| changes_of_kind(&scene, KindOfChange::Remove { count }, seed);
            let two = remove(2).unwrap();
            assert_eq!(two.len(), 2);
            let named = ids(&two);
            assert_ne!(named[0], named[1]);
            assert_eq!(ids(&remove(1).unwrap()), named[..1]);
            assert_eq!(ids(&remove(4).unwrap())[..2], named[..]);
            assert_eq!(remove(2).unwrap(), two, "the same seed draws the same APs");
            assert!(remove(0).unwrap().is_empty());
            assert_eq!(remove(n).unwrap().len(), n);
            let err = remove(n + 1).unwrap_err();
            assert!(
                err.contains(&format!("the scene has {n} physical APs")),
                "{err}"
            );
            let changed = apply_ap_changes(&scene, &two, seed).unwrap();
            assert_eq!(changed.access_points.len(), n - 2);
        }
        let a = changes_of_kind(&scene, KindOfChange::Replace { count: 4 }, 1).unwrap();
        let b = changes_of_kind(&scene, KindOfChange::Replace { count: 4 }, 2).unwrap();
        assert_ne!(ids(&a), ids(&b), "another seed draws other APs");
        assert!(matches!(a[0], ApChange::Replace { bssids: None, .. }));
    }

    #[test]
    fn kind_moves_go_to_free_spots_within_reach_the_same_at_every_count() {
        let scene = building();
        let mv = |count| {
            changes_of_kind(
                &scene,
                KindOfChange::Move {
                    count,
                    max_move_m: 5.0,
                },
                7,
            )
            .unwrap()
        };
        let four = mv(4);
        assert_eq!(mv(2)[..], four[..2]);
        let mut moved = 0;
        for c in &four {
            let ApChange::Move { ap, to, height_m } = c else {
                panic!("{c:?}");
            };
            assert_eq!(*height_m, None);
            let from = scene.access_points.iter().find(|a| &a.id == ap).unwrap().at;
            let d = ((to[0] - from[0]).powi(2) + (to[1] - from[1]).powi(2)).sqrt();
            assert!(d <= 5.0 + 1e-4, "{ap} moved {d} m");
            moved += (d > 0.0) as usize;
        }
        assert!(moved >= 3, "most APs find a free spot within 5 m: {four:?}");
        // The scene's validation (inside the outline, outside solids) accepts every move.
        apply_ap_changes(&scene, &four, 7).unwrap();
    }

    #[test]
    fn kind_power_steps_are_signed_per_ap_and_zero_changes_nothing() {
        let scene = building();
        let power =
            |count, step_db| changes_of_kind(&scene, KindOfChange::Power { count, step_db }, 5);
        let five = power(5, 3.0).unwrap();
        assert_eq!(five.len(), 5);
        let mut signs = Vec::new();
        for c in &five {
            let ApChange::SetPower {
                ap,
                tx_2g4_dbm,
                tx_5g_dbm,
            } = c
            else {
                panic!("{c:?}");
            };
            let a = scene.access_points.iter().find(|a| &a.id == ap).unwrap();
            let d = tx_2g4_dbm.unwrap() - a.tx_2g4_dbm;
            assert_eq!(d.abs(), 3.0);
            assert_eq!(tx_5g_dbm.unwrap() - a.tx_5g_dbm, d, "both bands alike");
            signs.push(d > 0.0);
        }
        // The same APs with the same signs at 6 dB.
        let six = power(5, 6.0).unwrap();
        assert_eq!(ids(&six), ids(&five));
        for (c, up) in six.iter().zip(&signs) {
            let ApChange::SetPower { ap, tx_2g4_dbm, .. } = c else {
                panic!("{c:?}");
            };
            let a = scene.access_points.iter().find(|a| &a.id == ap).unwrap();
            assert_eq!(
                tx_2g4_dbm.unwrap() - a.tx_2g4_dbm,
                if *up { 6.0 } else { -6.0 }
            );
        }
        assert!(power(5, 0.0).unwrap().is_empty());
        assert!(power(5, f32::NAN).is_err());
        assert!(power(5, -3.0).is_err());
    }
}
