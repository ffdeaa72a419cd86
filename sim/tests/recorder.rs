//! The recorder's datasets: what a survey and a test day hold, read back through the
//! localizer's reader; and which people a photo can show.

mod common;

use std::path::Path;
use wivi_dataset::{Dataset, DatasetKind};
use wivi_sim::agent::wrap_angle;
use wivi_sim::scenario::Scenario;
use wivi_sim::survey::{nearest_cell, record_survey, record_test, Visibility, SCENARIO_COPY};
use wivi_sim::World;
use wivi_test_support::small_scenario;

/// quick.toml with 7 points, 40 scans and 8 photos each.
fn small(dir: &Path) -> Scenario {
    Scenario::load(&small_scenario(dir)).unwrap()
}

#[test]
fn a_survey_and_a_test_day_read_back_with_their_scans_photos_and_poses() {
    std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir());
    let tmp = tempfile::tempdir().unwrap();
    let s = small(tmp.path());
    let survey_dir = tmp.path().join("survey");
    let mut reports = Vec::new();
    let sum = record_survey(&s, &survey_dir, &mut |p| reports.push(p)).unwrap();
    assert_eq!((sum.records, sum.resumed, sum.k), (7, 0, 58));
    assert_eq!(reports.last().map(|p| (p.done, p.total)), Some((7, 7)));
    assert!(survey_dir.join(SCENARIO_COPY).exists());
    let d = Dataset::read(&survey_dir).unwrap();
    assert_eq!(d.manifest.kind, DatasetKind::Survey);
    assert_eq!(d.manifest.cells, s.cells());
    let points = s.survey_points();
    let mut errors = Vec::new();
    for (i, r) in d.records.iter().enumerate() {
        assert_eq!(r.cell, Some(i));
        assert_eq!((r.rssi.rows, r.photo_yaw_rad.len()), (40, 8));
        // Photos in the order taken, 45° apart; times never go back.
        for w in r.photo_yaw_rad.windows(2) {
            assert!((wrap_angle(w[1] - w[0]) - 45f64.to_radians()).abs() < 1e-6);
        }
        assert!(r.scan_t_s.windows(2).all(|w| w[1] > w[0]));
        assert_eq!(r.photo_t_s[0], r.scan_t_s[0]);
        // The corridor is heard: a few dozen of the 58 APs in each scan.
        let heard = r
            .rssi
            .values
            .iter()
            .filter(|&&v| v != d.manifest.not_heard)
            .count();
        let per_scan = heard as f64 / 40.0;
        assert!(
            (10.0..58.0).contains(&per_scan),
            "record {i}: {per_scan} APs per scan"
        );
        // The photos are pictures, not a blank: many distinct colours.
        let ph = r.photos.as_ref().unwrap();
        let mut colours: Vec<&[u8]> = ph.pixels.chunks_exact(3).collect();
        colours.sort();
        colours.dedup();
        assert!(colours.len() > 200, "record {i}: {} colours", colours.len());
        errors.push((
            (r.pose.x_m - points[i].at[0] as f64),
            (r.pose.y_m - points[i].at[1] as f64),
        ));
    }
    // The recorded pose carries the scenario's 3 cm of ground-truth error.
    let rms = (errors.iter().map(|(x, y)| x * x + y * y).sum::<f64>()
        / (2.0 * errors.len() as f64))
        .sqrt();
    assert!(rms > 0.005 && rms < 0.08, "pose error RMS {rms} m");
    assert!(errors.iter().all(|(x, y)| x.abs() < 0.15 && y.abs() < 0.15));
    // Day 0 shows every logical AP of the scene; the query run of day 90 the changed ones.
    let q_dir = tmp.path().join("day90");
    let sum = record_test(&s, "day90", &q_dir, &mut |_| {}).unwrap();
    let q = Dataset::read(&q_dir).unwrap();
    assert_eq!(q.manifest.kind, DatasetKind::Query);
    assert_eq!(q.manifest.cells, d.manifest.cells);
    assert_eq!(q.k(), 55);
    assert_eq!(sum.records, q.records.len());
    let new_aps = q
        .manifest
        .aps
        .iter()
        .filter(|a| !d.manifest.aps.contains(a))
        .count();
    assert_eq!(new_aps, 6);
    for r in &q.records {
        assert_eq!((r.rssi.rows, r.photo_yaw_rad.len()), (10, 4));
        assert!(r.pose.t_s >= 90.0 * 86_400.0 + 17.5 * 3600.0);
        // Labelled with the cell nearest where the robot truly stood (within the pose error).
        let c = nearest_cell(&q.manifest.cells, [r.pose.x_m as f32, r.pose.y_m as f32]);
        let cell = &q.manifest.cells[r.cell.unwrap()];
        let here = &q.manifest.cells[c.unwrap()];
        let d_label = (cell.x_m - r.pose.x_m).hypot(cell.y_m - r.pose.y_m);
        let d_best = (here.x_m - r.pose.x_m).hypot(here.y_m - r.pose.y_m);
        assert!(d_label <= d_best + 0.2, "{d_label} vs {d_best}");
    }
}

#[test]
fn a_photo_can_show_people_in_front_and_behind_glass_but_not_behind_walls_or_the_camera() {
    let scene = common::building();
    let world = World::new(&scene);
    let mut vis = Visibility::new(&world, 60.0);
    let eye = [10.0, 9.5, 1.25];
    // Down Corridor A, 5 m ahead: seen; behind the camera: not.
    assert!(vis.may_see(eye, 0.0, [15.0, 9.5], 1.7));
    assert!(!vis.may_see(eye, 0.0, [5.0, 9.5], 1.7));
    // Far off to the side of a 60° view: not.
    assert!(!vis.may_see(eye, 0.0, [12.0, 13.0], 1.7));
    // Across the corridor's north wall, in the toilets: hidden.
    assert!(!vis.may_see(eye, std::f32::consts::FRAC_PI_2, [10.0, 14.0], 1.7));
    // Through the cafeteria's glass screen from Corridor A: seen.
    let front = [28.0, 9.5, 1.25];
    assert!(vis.may_see(front, std::f32::consts::FRAC_PI_2, [28.0, 15.5], 1.7));
    // Right next to the robot: always drawn (no test is sure enough there).
    assert!(vis.may_see(eye, 3.0, [10.3, 9.5], 1.7));
}
