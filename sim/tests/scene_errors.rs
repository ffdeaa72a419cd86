//! Every bad scene fixture is refused with one sentence naming its file, the field and what is
//! wrong, by `World::load` (the scene's checks, then its world's). Each fixture is
//! `fixtures/two-rooms.toml` with one thing broken.

use std::path::{Path, PathBuf};
use wivi_sim::{Scene, World};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/scenes")
        .join(format!("{name}.toml"))
}

/// (fixture, field, message).
const CASES: &[(&str, &str, &str)] = &[
    ("unknown_material", "walls[1] (\"partition\").material", "unknown material \"granite\""),
    ("zero_length_wall", "walls[1] (\"partition\").points", "wall has a segment of zero length at [4, 3]"),
    ("ap_outside_outline", "access_points[1] (\"AP-2\").at", "AP at [12, 4.5] is outside the floor outline"),
    ("duplicate_bssid", "access_points[1] (\"AP-2\").bssids[0].bssid", "duplicate BSSID 02:00:00:00:00:01"),
    ("survey_point_in_wall", "survey.points[1]", "the robot (radius 0.27 m) does not fit at [8, 2.9]: it hits walls[1] (\"partition\")"),
    ("survey_point_in_furniture", "survey.points[1]", "the robot (radius 0.27 m) does not fit at [2.5, 5.5]: it hits furniture[0] (\"lockers\"), copy 1 and 1 more"),
    ("survey_area_hits_door_leaf", "survey.areas[0] (room \"North\")", "the robot (radius 0.27 m) does not fit at grid point [4.52, 3.633]: it hits the open leaf of doors[0] (\"D1\")"),
    ("negative_thickness", "walls[0] (\"outer\").thickness_m", "must be a positive length, is -0.2"),
    ("missing_field", "line 23", "missing field `thickness_m`"),
    ("malformed_toml", "line 6", "missing comma between array elements, expected `,`"),
    ("unknown_field", "line 34", "unknown field `colour`, expected one of `id`, `at`, `width_m`, `height_m`, `leaf`, `state`, `exterior`"),
    ("unknown_room_in_survey", "survey.areas[0].room", "unknown room \"Lab 9\""),
    ("door_not_on_wall", "doors[0] (\"D1\").at", "[5, 4.5] is not on a wall long enough for an opening 0.9 m wide"),
    ("nan_coordinate", "furniture[0] (\"lockers\").at", "coordinates must be numbers, found [NaN, 5.6]"),
    ("ap_inside_wall", "access_points[1] (\"AP-2\").at", "AP at [7, 3.02, 2.7 m high] is inside walls[1] (\"partition\")"),
    ("ap_above_ceiling", "access_points[1] (\"AP-2\").height_m", "AP at 3.5 m is above the 3 m ceiling"),
    ("huge_repeat", "furniture[0] (\"lockers\").repeat.count", "makes 1000000 copies, more than 10000"),
    ("duplicate_survey_point", "survey.points[1]", "survey point [5, 1.5] is the same place as survey.points[0] [5, 1.5]"),
    ("bad_band", "line 69", "unknown variant `6GHz`, expected `2.4GHz` or `5GHz`"),
    ("infinite_yaw", "furniture[0] (\"lockers\").yaw_deg", "must be a number of degrees, is inf"),
    ("bad_bssid", "access_points[1] (\"AP-2\").bssids[1].bssid", "\"02:00:00:00:12\" is not a BSSID of the form aa:bb:cc:dd:ee:ff"),
    ("string_for_number", "line 26", "invalid type: string \"thin\", expected f32"),
    ("empty", "line 1", "missing field `name`"),
    ("not_utf8", "", "cannot read the file (stream did not contain valid UTF-8)"),
    ("outline_bow_tie", "outline", "crosses itself: edges 0 ([0, 0] to [10, 6]) and 2 ([10, 0] to [0, 6]) meet (a polygon's edges may meet only at their shared corners)"),
    ("outline_asymmetric_bow_tie", "outline", "crosses itself: edges 0 ([0, 0] to [10, 6]) and 2 ([10, 0] to [0, 5]) meet (a polygon's edges may meet only at their shared corners)"),
    ("room_crosses_itself", "rooms[1] (\"North\").polygon", "crosses itself: edges 0 ([0, 3] to [10, 6]) and 2 ([10, 3] to [0, 6]) meet (a polygon's edges may meet only at their shared corners)"),
    ("room_outside_outline", "rooms[0] (\"South\").polygon", "reaches outside the floor outline at [12, 0] (a room lies within the outline)"),
    ("poster_on_no_wall", "posters[0] (\"P1\").at", "[5, 1.5] is on no wall's face (a poster hangs within 0.05 m of a wall's face)"),
    ("poster_faces_into_wall", "posters[0] (\"P1\").facing_deg", "faces into walls[1] (\"partition\") at [8, 3.05]: a poster faces away from the wall it hangs on"),
    ("furniture_outside_outline", "furniture[0] (\"lockers\").at", "the piece reaches outside the floor outline at [10.8, 2.775]"),
    ("furniture_in_wall", "furniture[0] (\"lockers\").at", "the piece stands inside walls[1] (\"partition\") (it may touch a wall, not reach into it)"),
    ("furniture_copy_in_wall", "furniture[0] (\"lockers\").repeat", "copy 3 at [9.76, 5.6]: the piece stands inside walls[0] (\"outer\") (it may touch a wall, not reach into it)"),
    ("stacked_copies", "furniture[0] (\"lockers\").repeat.step_m", "stacks its 10000 copies into one another: neighbours along x are 0 m apart, closer than the piece's size (each step must be at least the piece's width or depth)"),
    ("door_cuts_two_walls", "doors[1] (\"D2\").at", "[9.9, 3] lies on walls[0] (\"outer\") (segment 1) and on walls[1] (\"partition\"), so an opening would be cut into both (move it along its wall, away from the joint)"),
    ("two_doors_one_spot", "doors[1] (\"D2\").at", "its opening at [5.2, 3] overlaps that of doors[0] (\"D1\") at [5, 3] in walls[1] (\"partition\")"),
    ("window_overlaps_door", "windows[0] (\"W1\").at", "its opening at [5.5, 3] overlaps that of doors[0] (\"D1\") at [5, 3] in walls[1] (\"partition\")"),
    ("wall_above_ceiling", "walls[1] (\"partition\").height_m", "a wall of 3.5 m is higher than the 3 m ceiling"),
];

#[test]
fn the_fixtures_differ_from_a_scene_that_loads() {
    let good = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/two-rooms.toml");
    let scene = Scene::load(&good).unwrap();
    assert_eq!(scene.survey_points().len(), 7);
}

#[test]
fn the_checks_that_need_the_world_run_where_the_world_is_built() {
    let path = fixture("survey_point_in_wall");
    let scene = Scene::load(&path).expect("the scene's own checks pass");
    let e = World::checked(&scene, &path)
        .err()
        .expect("the world's checks refuse it");
    assert_eq!(e.file, path);
    assert_eq!(e.field, "survey.points[1]");
    assert!(
        e.message.contains("does not fit at [8, 2.9]"),
        "{}",
        e.message
    );

    let good = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/two-rooms.toml");
    let (scene, checked) = World::load(&good).unwrap();
    let built = World::new(&scene);
    assert_eq!(checked.solids(), built.solids());
    assert_eq!(checked.materials(), built.materials());
    assert!(checked.solids().len() > 5);
}

#[test]
fn every_bad_fixture_is_refused_naming_the_file_the_field_and_what_is_wrong() {
    let mut failures = Vec::new();
    for &(name, field, message) in CASES {
        let path = fixture(name);
        match World::load(&path) {
            Ok(_) => failures.push(format!("{name}: loaded")),
            Err(e) => {
                if e.file != path || e.field != field || e.message != message {
                    failures.push(format!(
                        "{name}: got field {:?}, message {:?}",
                        e.field, e.message
                    ));
                }
                let line = e.to_string();
                if line.contains('\n') || !line.starts_with(&path.display().to_string()) {
                    failures.push(format!("{name}: not one line naming the file: {line}"));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_fixture_in_the_directory_has_a_case() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/scenes");
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let mut cases: Vec<&str> = CASES.iter().map(|c| c.0).collect();
    cases.sort();
    assert_eq!(names, cases);
    assert!(names.len() >= 12);
}

#[test]
fn a_missing_file_is_refused_with_its_name() {
    let path = fixture("does-not-exist");
    let e = Scene::load(&path).unwrap_err();
    assert_eq!(e.field, "");
    assert!(
        e.message.starts_with("cannot read the file ("),
        "{}",
        e.message
    );
}
