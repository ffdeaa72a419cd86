//! Scenario files: the shipped ones load, and bad input gets one sentence naming the file and
//! the field.

use std::path::PathBuf;
use wivi_sim::scenario::size::MAX_RUN_MEMORY_BYTES;
use wivi_sim::scenario::Scenario;
use wivi_sim::survey::check_scenario;

fn scenarios_dir() -> PathBuf {
    wivi_test_support::repo().join("scenarios")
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
            q.replace("request_every_m = 3.0", "request_every_m = 1e-6"),
            "bad.toml: test.request_every_m: must be 0 (no distance trigger) or at least 0.05 m, is 0.000001",
        ),
        (
            q.replace("scans_per_point = 200", "scans_per_point = 1000000000"),
            "bad.toml: survey.scans_per_point: 1000000000 scans and 100 photos at each of 13 points would need about 1.5 TiB of memory to record",
        ),
        (
            q.replace("photos_per_point = 100", "photos_per_point = 100000000"),
            "bad.toml: survey.photos_per_point: 200 scans and 100000000 photos at each of 13 points would need about",
        ),
        (
            q.replace("scans_per_request = 10", "scans_per_request = 1000000000"),
            "bad.toml: test.scans_per_request: 1000000000 scans and 4 photos at one request would need about",
        ),
        (
            q.replace("at = [8.6, 10.7]", "at = [8.6, 10.9]"),
            "bad.toml: days[1].changes.furniture[1].at: puts \"corridor-A-bench\" at [8.6, 10.9], where the piece stands inside walls[",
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

#[test]
fn checking_quick_drives_every_run_and_estimates_what_it_writes() {
    let quick = Scenario::load(&scenarios_dir().join("quick.toml")).unwrap();
    let c = check_scenario(&quick).unwrap();
    assert_eq!((c.survey.day.as_str(), c.survey.records), ("day0", 13));
    assert_eq!(c.tests.len(), 1);
    let t = &c.tests[0];
    assert_eq!(t.day, "day90");
    // The route, hall to [30, 9.5] to [6, 9.5], is about 30 m: a request every 3 m and one at
    // the end.
    assert!((25.0..40.0).contains(&t.driven_m), "{}", t.driven_m);
    assert!((8..=14).contains(&t.records), "{}", t.records);
    // Survey: 13 × 200 scans × 58 APs × 2 B of RSSI and 1300 photos of 58 × 58 × 3 B, at most.
    let rssi = 13.0 * 200.0 * 58.0 * 2.0;
    let photos = 1300.0 * 58.0 * 58.0 * 3.0;
    let survey = c.survey.size.disk_bytes();
    assert!(
        survey > rssi + photos && survey < 1.1 * (rssi + photos),
        "{survey}"
    );
    assert!(c.memory_bytes() < MAX_RUN_MEMORY_BYTES / 100.0);
}

/// `quick.toml` with one edit, checked as `scenarios/bad.toml`.
fn check_error(edit: (&str, &str)) -> (String, String) {
    let q = quick_text();
    let text = q.replace(edit.0, edit.1);
    assert_ne!(text, q, "the edit {edit:?} no longer matches quick.toml");
    let s = Scenario::parse(&text, &scenarios_dir().join("bad.toml")).unwrap();
    let e = check_scenario(&s).unwrap_err();
    assert!(e.file.ends_with("bad.toml"));
    (e.field, e.message)
}

#[test]
fn a_moved_bench_that_blocks_the_corridor_is_named_as_the_cause() {
    // Turned across Corridor A between the survey's points and the hall: 0.6 m is left on
    // each side, less than the robot needs.
    let (field, message) = check_error((
        "id = \"corridor-A-bench\"\nat = [8.6, 10.7]",
        "id = \"corridor-A-bench\"\nat = [15, 9.5]\nyaw_deg = 90",
    ));
    assert_eq!(field, "days[1].changes.furniture[1] (\"corridor-A-bench\")");
    assert_eq!(
        message,
        "blocks test.route[0] (Entrance Hall) on day \"day90\": the robot cannot reach any spot in room \"Entrance Hall\""
    );
}

#[test]
fn a_route_point_in_a_closed_room_names_the_route_point() {
    // C102's only door is closed.
    let (field, message) = check_error(("[6.0, 9.5]]", "[8.7, 1.0]]"));
    assert_eq!(field, "test.route[2]");
    assert_eq!(
        message,
        "on day \"day90\": no free path for the robot from [30.00, 9.50] to [8.70, 1.00]"
    );
}

/// `f()` run on a thread, or a panic naming `what` if it takes over 20 s (a reader waiting on
/// a FIFO, or filling the memory from /dev/zero).
fn within_20_s<T: Send + 'static>(what: &str, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (send, receive) = std::sync::mpsc::channel();
    std::thread::spawn(move || send.send(f()));
    receive
        .recv_timeout(std::time::Duration::from_secs(20))
        .unwrap_or_else(|_| panic!("{what} hung"))
}

// Found by sim/tests/fuzz_readers.rs: `scene = "/dev/zero"` read until the memory ran out
// (22 GB, then the OOM killer).
#[test]
fn a_scene_or_scenario_that_is_a_device_or_a_fifo_is_refused_not_read() {
    let q = quick_text();
    let text = q.replace(
        "scene = \"../scenes/teaching-building.toml\"",
        "scene = \"/dev/zero\"",
    );
    assert_ne!(text, q);
    let got = within_20_s("scene = /dev/zero", move || error_of(&text));
    assert!(
        got.ends_with("bad.toml: scene: /dev/zero: is a device, not a regular file"),
        "{got}"
    );
    let tmp = tempfile::tempdir().unwrap();
    let fifo = tmp.path().join("fifo.toml");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(made.success());
    let (scenario, scene) = (fifo.clone(), fifo.clone());
    let got = within_20_s("a FIFO scenario", move || {
        Scenario::load(&scenario).unwrap_err().to_string()
    });
    assert_eq!(
        got,
        format!("{}: is a FIFO, not a regular file", fifo.display())
    );
    let got = within_20_s("a FIFO scene", move || {
        wivi_sim::Scene::load(&scene).unwrap_err().to_string()
    });
    assert_eq!(
        got,
        format!("{}: is a FIFO, not a regular file", fifo.display())
    );
}

#[test]
fn a_cached_scene_is_the_parsed_one_and_an_edited_scene_file_is_read_again() {
    use wivi_sim::scenario::SceneCache;
    let tmp = tempfile::tempdir().unwrap();
    let scene_dir = tmp.path().join("scenes");
    std::fs::create_dir_all(&scene_dir).unwrap();
    std::fs::create_dir_all(tmp.path().join("scenarios")).unwrap();
    let scene_file = scene_dir.join("teaching-building.toml");
    let original = std::fs::read_to_string(wivi_test_support::building_toml()).unwrap();
    std::fs::write(&scene_file, &original).unwrap();
    let path = tmp.path().join("scenarios/quick.toml");
    let text = quick_text();

    let mut cache = SceneCache::default();
    let plain = Scenario::parse(&text, &path).unwrap();
    let first = Scenario::parse_cached(&text, &path, &mut cache).unwrap();
    let again = Scenario::parse_cached(&text, &path, &mut cache).unwrap();
    assert_eq!(first.scene, plain.scene);
    assert_eq!(again.scene, plain.scene);
    assert_eq!(
        again.day_scene(&again.file.days[1]).unwrap(),
        plain.day_scene(&plain.file.days[1]).unwrap()
    );

    // An AP's power edited in the scene file: the cache must not give the old scene back.
    let edited = original.replacen("tx_2g4_dbm = 20", "tx_2g4_dbm = -30", 1);
    assert_ne!(edited, original, "the scene has an AP at 20 dBm to edit");
    std::fs::write(&scene_file, &edited).unwrap();
    let changed = Scenario::parse_cached(&text, &path, &mut cache).unwrap();
    assert_ne!(changed.scene, plain.scene);
    assert_eq!(changed.scene, Scenario::parse(&text, &path).unwrap().scene);

    // A scene that fails its checks is refused through the cache as without it.
    let broken = original.replacen("ceiling_height_m = 3.0", "ceiling_height_m = 0.5", 1);
    assert_ne!(broken, original, "the scene sets its ceiling height");
    std::fs::write(&scene_file, &broken).unwrap();
    let cached_error = Scenario::parse_cached(&text, &path, &mut cache).unwrap_err();
    assert_eq!(cached_error, Scenario::parse(&text, &path).unwrap_err());
    assert!(cached_error.to_string().contains("scene"), "{cached_error}");
}
