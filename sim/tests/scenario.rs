//! Scenario files: the shipped ones load, and bad input gets one sentence naming the file and
//! the field.

use std::path::{Path, PathBuf};
use wivi_sim::scenario::Scenario;

fn scenarios_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios")
}

fn quick_text() -> String {
    std::fs::read_to_string(scenarios_dir().join("quick.toml")).unwrap()
}

/// Parses `text` as if it were `scenarios/bad.toml` and returns the error's sentence.
fn error_of(text: &str) -> String {
    let path = scenarios_dir().join("bad.toml");
    match Scenario::parse(text, &path) {
        Ok(_) => panic!("accepted a bad scenario"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn the_shipped_scenarios_load_with_their_days_and_changes() {
    let s = Scenario::load(&scenarios_dir().join("three-months.toml")).unwrap();
    assert_eq!(s.survey_points().len(), 100);
    assert_eq!(s.survey_day().name, "day0");
    let day90 = s.day("day90").unwrap();
    assert_eq!(day90.start_s(), Some(90.0 * 86_400.0 + 17.5 * 3600.0));
    let changed = s.day_scene(day90).unwrap();
    // AP-07 removed (3 BSSIDs gone); replacements keep the count.
    assert_eq!(changed.logical_aps().len(), s.scene.logical_aps().len() - 3);
    let old: Vec<String> = s.scene.logical_aps().into_iter().map(|l| l.bssid).collect();
    let new_bssids = changed
        .logical_aps()
        .into_iter()
        .filter(|l| !old.contains(&l.bssid))
        .count();
    assert_eq!(new_bssids, 6, "AP-05 and AP-16 replaced, three BSSIDs each");
    let bench = changed
        .furniture
        .iter()
        .find(|f| f.id.as_deref() == Some("hall-bench-1"))
        .unwrap();
    assert_eq!((bench.at, bench.yaw_deg), ([33.6, 6.6], 90.0));
    let quick = Scenario::load(&scenarios_dir().join("quick.toml")).unwrap();
    assert_eq!(quick.survey_points().len(), 13);
    assert!(quick
        .cells()
        .iter()
        .all(|c| c.area.as_deref() == Some("Corridor A")));
    // Sub-seeds differ by part and follow the master.
    assert_ne!(s.seeds.people, s.seeds.camera);
    assert_eq!(s.seeds, quick.seeds);
}

#[test]
fn bad_scenarios_name_the_file_and_the_field() {
    let q = quick_text();
    let cases: Vec<(String, &str)> =
        vec![
        (
            q.replace("scans_per_point = 200", "scans_per_point = 0"),
            "bad.toml: survey.scans_per_point: must be at least 1",
        ),
        (
            q.replace("scan_period_s = 1.0", "scan_period_s = -1.0"),
            "bad.toml: robot.wifi.scan_period_s: must be a positive number, is -1",
        ),
        (
            q.replace("height_m = 1.25", "height_m = 40.0"),
            "bad.toml: robot.camera.height_m: must lie in 0.05–10 m, is 40",
        ),
        (
            q.replace(
                "height_m = 1.25",
                "height_m = 1.25\n[robot.camera.exposure]\ntarget_mean = -0.2",
            ),
            "bad.toml: robot.camera.exposure.target_mean: must lie between 0 and 1 (a mean linear luminance), is -0.2",
        ),
        (
            q.replace(
                "height_m = 1.25",
                "height_m = 1.25\n[robot.camera.exposure]\ntime_constant_frames = 0",
            ),
            "bad.toml: robot.camera.exposure.time_constant_frames: must lie in 0–10000 frames (above 0), is 0",
        ),
        (
            q.replace(
                "height_m = 1.25",
                "height_m = 1.25\n[robot.camera.exposure]\nmin_gain = 4.0\nmax_gain = 2.0",
            ),
            "bad.toml: robot.camera.exposure.max_gain: must not be below exposure.min_gain (4), is 2",
        ),
        (
            q.replace(
                "height_m = 1.25",
                "height_m = 1.25\n[robot.camera.exposure]\nmode = \"manual\"",
            ),
            "bad.toml: line",
        ),
        (
            q.replace("pose_noise_m = 0.03", "pose_noise_m = -0.03"),
            "bad.toml: robot.pose_noise_m: must be a number ≥ 0, is -0.03",
        ),
        (
            q.replace("pose_noise_m = 0.03", "pose_noise_m = 1e6"),
            "bad.toml: robot.pose_noise_m: must be at most 5, is 1000000",
        ),
        (
            q.replace("remove = \"AP-07\"", "remove = \"AP-99\""),
            "bad.toml: days[1].changes.aps[0].remove: no AP has id \"AP-99\"",
        ),
        (
            q.replace("id = \"vending-A\"", "id = \"vending-Z\""),
            "bad.toml: days[1].changes.furniture[2].id: the scene has no furniture \"vending-Z\"",
        ),
        (
            q.replace("id = \"P11\"", "id = \"P99\""),
            "bad.toml: days[1].changes.posters[1].id: the scene has no poster \"P99\"",
        ),
        (
            q.replace("start_time = \"17:30\"", "start_time = \"5pm\""),
            "bad.toml: days[1].start_time: must be a time of day HH:MM or HH:MM:SS, is \"5pm\"",
        ),
        (
            q.replace("name = \"day90\"", "name = \"day0\""),
            "bad.toml: days[1].name: day \"day0\" is listed twice",
        ),
        (
            q.replacen("name = \"quick\"", "name = \"../../escape\"", 1),
            "bad.toml: name: \"../../escape\" is not a plain name (letters, digits, \"-\", \"_\", \".\", not starting with \".\"; it names a directory)",
        ),
        (
            q.replacen("name = \"quick\"", "name = \"/tmp/escape\"", 1),
            "bad.toml: name: \"/tmp/escape\" is not a plain name",
        ),
        (
            q.replacen("name = \"quick\"", "name = \"..\"", 1),
            "bad.toml: name: \"..\" is not a plain name",
        ),
        (
            q.replacen("name = \"quick\"", &format!("name = \"{}\"", "q".repeat(101)), 1),
            "bad.toml: name: is 101 characters long, more than 100 (it names a directory)",
        ),
        (
            q.replace("name = \"day90\"", "name = \"../../../dayescape\""),
            "bad.toml: days[1].name: \"../../../dayescape\" is not a plain name (letters, digits, \"-\", \"_\", \".\", not starting with \".\"; it names a directory)",
        ),
        (
            q.replace("name = \"day90\"", "name = \".day90\""),
            "bad.toml: days[1].name: \".day90\" is not a plain name",
        ),
        (
            q.replace("name = \"day90\"", "name = \"day 90\""),
            "bad.toml: days[1].name: \"day 90\" is not a plain name",
        ),
        (
            q.replace("day = \"day0\"", "day = \"day1\""),
            "bad.toml: survey.day: has no day \"day1\" (days: day0, day90)",
        ),
        (
            q.replace("rooms = [\"Corridor A\"]", "rooms = [\"Corridor Z\"]"),
            "bad.toml: survey.rooms[0]: the scene has no room \"Corridor Z\"",
        ),
        (
            q.replace("route = [\"Entrance Hall\"", "route = [\"Great Hall\""),
            "bad.toml: test.route[0]: the scene has no room \"Great Hall\"",
        ),
        (
            q.replace("people = { count = 10 }", "people = { count = 10, speed_m_s = 9 }"),
            "bad.toml: days[1].people.speed_m_s: must be a walking speed in (0, 3] m/s, is 9",
        ),
        (
            q.replace("scene = \"../scenes/teaching-building.toml\"", "scene = \"nowhere.toml\""),
            "bad.toml: scene: ",
        ),
    ];
    for (text, want) in &cases {
        assert_ne!(
            text, &q,
            "the edit for «{want}» no longer matches quick.toml"
        );
        let got = error_of(text);
        let got = got
            .split_once("scenarios/")
            .map_or(got.as_str(), |(_, tail)| tail);
        assert!(got.starts_with(want), "wanted «{want}», got «{got}»");
        assert!(!got.contains('\n'), "{got}");
    }
    // Unknown fields and wrong types name the line.
    let typo_text = q.replace("scans_per_point = 200", "scans_per_pt = 200");
    assert_ne!(typo_text, q);
    let line = 1 + q
        .lines()
        .position(|l| l.starts_with("scans_per_point"))
        .unwrap();
    let typo = error_of(&typo_text);
    assert!(
        typo.contains(&format!(
            "bad.toml: line {line}: unknown field `scans_per_pt`"
        )),
        "{typo}"
    );
}
