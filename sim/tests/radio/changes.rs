//! Environment changes: removed, replaced, re-powered, re-banded APs; the TOML form; random
//! reconfiguration.

use super::*;
use wivi_dataset::align::{column_map, realign};
use wivi_dataset::RssiMatrix;
use wivi_sim::radio::{apply_ap_changes, random_reconfiguration, ApChange};

/// Readings at points around AP-2 from the changed scene, in the original scene's columns
/// (the localizer's realignment): what a model trained on the original sees.
fn heard_in_original_columns(original: &Scene, changed: &Scene) -> (Vec<String>, RssiMatrix, i16) {
    let world = World::new(changed);
    let sim = RadioSim::new(changed, &world, &WifiCard::default(), SEEDS, 90).unwrap();
    let mut values = Vec::new();
    let mut rows = 0;
    for p in [[6.0, 9.0], [12.0, 4.0], [20.0, 20.0]] {
        values.extend(series(&sim, &world, p, 90.0 * 86_400.0, 100));
        rows += 100;
    }
    let cols = |s: &Scene| {
        s.logical_aps()
            .into_iter()
            .map(|l| l.bssid)
            .collect::<Vec<_>>()
    };
    let m = RssiMatrix {
        rows,
        k: sim.logical_aps().len(),
        values,
    };
    let orig = cols(original);
    let map = column_map(&cols(changed), &orig);
    (
        cols(changed),
        realign(&m, &map, sim.not_heard()),
        sim.not_heard(),
    )
}

#[test]
fn a_removed_ap_is_never_heard() {
    let scene = hall("", "", [50.0, 50.0]);
    let changed = apply_ap_changes(&scene, &[ApChange::Remove("AP-2".into())], 1).unwrap();
    let (cols, m, nh) = heard_in_original_columns(&scene, &changed);
    assert!(!cols.iter().any(|c| c.starts_with("00:00:00:00:02")));
    for col in [2, 3] {
        assert!(
            (0..m.rows).all(|r| m.row(r)[col] == nh),
            "AP-2's column {col} heard"
        );
    }
    // The others still are.
    assert!((0..m.rows).any(|r| m.row(r)[0] != nh));
}

#[test]
fn a_replaced_ap_loses_its_old_bssids_and_gains_new_ones() {
    let scene = hall("", "", [50.0, 50.0]);
    let changed = apply_ap_changes(
        &scene,
        &[ApChange::Replace {
            ap: "AP-2".into(),
            bssids: None,
        }],
        1,
    )
    .unwrap();
    let (cols, m, nh) = heard_in_original_columns(&scene, &changed);
    for col in [2, 3] {
        assert!(
            (0..m.rows).all(|r| m.row(r)[col] == nh),
            "old BSSID still heard"
        );
    }
    let new: Vec<&String> = cols.iter().filter(|c| c.starts_with("02:")).collect();
    assert_eq!(new.len(), 2, "{cols:?}");
    // The new BSSIDs are heard near the AP, from the changed scene's own columns.
    let world = World::new(&changed);
    let sim = RadioSim::new(&changed, &world, &WifiCard::default(), SEEDS, 90).unwrap();
    let k = sim.logical_aps().len();
    let v = series(&sim, &world, [8.0, 8.0], 90.0 * 86_400.0, 50);
    for (j, l) in sim.logical_aps().iter().enumerate() {
        if l.bssid.starts_with("02:") {
            assert!(column(&v, k, j, nh).len() > 40, "{} not heard", l.bssid);
        }
    }
    // Same seed, same new BSSIDs.
    let again = apply_ap_changes(
        &scene,
        &[ApChange::Replace {
            ap: "AP-2".into(),
            bssids: None,
        }],
        1,
    )
    .unwrap();
    assert_eq!(again, changed);
}

#[test]
fn power_and_band_changes_move_the_mean_by_what_physics_says() {
    let scene = hall("", "", [50.0, 50.0]);
    let changed = apply_ap_changes(
        &scene,
        &[
            ApChange::SetPower {
                ap: "AP-1".into(),
                tx_2g4_dbm: Some(14.0),
                tx_5g_dbm: None,
            },
            ApChange::ChangeBand {
                bssid: "00:00:00:00:03:01".into(),
                band: wivi_sim::scene::Band::Ghz5,
                channel: Some(36),
            },
        ],
        1,
    )
    .unwrap();
    let rx = [70.0, 60.0, 1.0];
    let (w0, s0) = sim(&scene, 0);
    let (w1, s1) = sim(&changed, 0);
    let (a, b) = (s0.links_at(&w0, rx), s1.links_at(&w1, rx));
    assert!((a.links[0].mean_dbm - b.links[0].mean_dbm - 6.0).abs() < 1e-4);
    assert_eq!(a.links[1], b.links[1]);
    // 2.4 → 5 GHz: the Friis reference grows by 20·log10(5.26/2.437) = 6.68 dB and the EIRP
    // default by 3 dB (20 → 23 dBm is per AP, unchanged here: AP-3 keeps 20 dBm at 2.4 GHz
    // and 23 dBm at 5 GHz).
    let d = a.links[4].mean_dbm - b.links[4].mean_dbm;
    assert!((d - (6.68 - 3.0)).abs() < 0.02, "{d}");
}

#[test]
fn bad_changes_name_the_change_and_field() {
    let scene = hall("", "", [50.0, 50.0]);
    let e = apply_ap_changes(
        &scene,
        &[
            ApChange::Remove("AP-3".into()),
            ApChange::Move {
                ap: "AP-1".into(),
                to: [150.0, 3.0],
                height_m: None,
            },
        ],
        1,
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "aps[1].move.to: [150, 3] is outside the floor outline"
    );
    let e = apply_ap_changes(&scene, &[ApChange::Remove("AP-9".into())], 1).unwrap_err();
    assert_eq!(e.to_string(), "aps[0].remove: no AP has id \"AP-9\"");
}

#[test]
fn changes_read_from_toml_as_the_readme_writes_them() {
    #[derive(serde::Deserialize)]
    struct Changes {
        aps: Vec<ApChange>,
    }
    let text = r#"
[[aps]]
remove = "AP-3"
[[aps]]
move = { ap = "AP-2", to = [10.0, 12.0] }
[[aps]]
set_power = { ap = "AP-1", tx_5g_dbm = 17.0 }
[[aps]]
replace = { ap = "AP-1" }
[[aps]]
add = { id = "AP-4", at = [30.0, 8.0], bssids = [{ bssid = "02:00:00:00:40:01", band = "2.4GHz" }] }
"#;
    let c: Changes = toml::from_str(text).unwrap();
    let scene = hall("", "", [50.0, 50.0]);
    let changed = apply_ap_changes(&scene, &c.aps, 5).unwrap();
    let ids: Vec<&str> = changed
        .access_points
        .iter()
        .map(|a| a.id.as_str())
        .collect();
    assert_eq!(ids, ["AP-1", "AP-2", "AP-4"]);
    assert_eq!(changed.access_points[1].at, [10.0, 12.0]);
    assert_eq!(changed.access_points[0].tx_5g_dbm, 17.0);
    let bad: Result<Changes, _> = toml::from_str("[[aps]]\nmove = { ap = \"AP-2\", too = [1, 2] }");
    assert!(bad.is_err());
}

#[test]
fn random_reconfiguration_changes_the_asked_share_reproducibly() {
    let scene = hall("", "", [50.0, 50.0]);
    let a = random_reconfiguration(&scene, 2.0 / 3.0, 10.0, 4);
    assert_eq!(a.len(), 2);
    assert_eq!(a, random_reconfiguration(&scene, 2.0 / 3.0, 10.0, 4));
    let changed = apply_ap_changes(&scene, &a, 4).unwrap();
    assert_ne!(changed, scene);
    assert!(random_reconfiguration(&scene, 0.0, 10.0, 4).is_empty());
    assert_eq!(random_reconfiguration(&scene, 1.0, 10.0, 4).len(), 3);
}

#[test]
fn random_moves_land_outside_solids() {
    // Walls 1 m thick every 5 m (x = 2.5, 7.5, …): a fifth of the floor is solid.
    let walls: String = (0..20)
        .map(|i| {
            format!(
                "[[walls]]\npoints = [[{x}, 0], [{x}, 100]]\nthickness_m = 1.0\nmaterial = \"concrete\"\n",
                x = 5.0 * i as f32 + 2.5
            )
        })
        .collect();
    let scene = hall("", &walls, [50.0, 50.0]);
    let mut moves = 0;
    for seed in 0..40 {
        let changes = random_reconfiguration(&scene, 1.0, 20.0, seed);
        moves += changes
            .iter()
            .filter(|c| matches!(c, ApChange::Move { .. }))
            .count();
        apply_ap_changes(&scene, &changes, seed).unwrap();
    }
    assert!(moves > 10, "{moves} moves");
}

#[test]
fn a_change_the_scene_checks_refuse_names_the_change_and_the_problem() {
    let scene = hall("", &wall("concrete"), [20.0, 20.0]);
    let refused = |change: ApChange| {
        apply_ap_changes(&scene, &[change], 1)
            .unwrap_err()
            .to_string()
    };
    let into_the_wall = refused(ApChange::Move {
        ap: "AP-1".into(),
        to: [50.0, 30.0],
        height_m: None,
    });
    let above_the_ceiling = refused(ApChange::Move {
        ap: "AP-2".into(),
        to: [10.0, 10.0],
        height_m: Some(3.5),
    });
    let bssid = |b: &str| {
        toml::from_str::<wivi_sim::scene::AccessPoint>(&format!(
            "id = \"AP-4\"\nat = [30, 8]\nbssids = [{{ bssid = \"{b}\", band = \"2.4GHz\" }}]"
        ))
        .unwrap()
    };
    let a_taken_bssid = refused(ApChange::Add(bssid("00:00:00:00:02:01")));
    let a_malformed_bssid = refused(ApChange::Add(bssid("00:00:00:00:02")));
    // The same sentences as when each step's scene was written out, parsed and its world
    // built again (before the checks were run on the APs alone).
    assert_eq!(
        into_the_wall,
        "aps[0].move: access_points[0] (\"AP-1\").at: AP at [50, 30, 2.7 m high] is inside walls[0]"
    );
    assert_eq!(
        above_the_ceiling,
        "aps[0].move: access_points[1] (\"AP-2\").height_m: AP at 3.5 m is above the 3 m ceiling"
    );
    assert_eq!(
        a_taken_bssid,
        "aps[0].add: access_points[3] (\"AP-4\").bssids[0].bssid: duplicate BSSID 00:00:00:00:02:01"
    );
    assert_eq!(
        a_malformed_bssid,
        "aps[0].add: access_points[3] (\"AP-4\").bssids[0].bssid: \"00:00:00:00:02\" is not a \
         BSSID of the form aa:bb:cc:dd:ee:ff"
    );
}
