//! `wivi camera aliasing` as a user runs it: on a floor with two identical rooms 24 m apart,
//! each is the other's nearest look-alike at 24 m, the only far ones; the JSON and PNG files
//! come out the same byte for byte on a second run; bad input gets one clear line.

mod cli;

use cli::{one_line_error, repo, succeed, wivi};
use image::GenericImageView;
use std::path::{Path, PathBuf};

fn twins() -> PathBuf {
    repo().join("tools/tests/fixtures/aliasing-twins.toml")
}

fn aliasing(scene: &Path, light: &str, out: &Path) -> std::process::Command {
    let mut c = wivi();
    c.args(["camera", "aliasing", "--scene"])
        .arg(scene)
        .args(["--light", light, "--photos", "12", "--out"])
        .arg(out);
    c
}

#[test]
fn identical_rooms_far_apart_are_each_others_look_alikes_and_files_reproduce() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let out = succeed(&mut aliasing(&twins(), "night", &a));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("2 of 5 survey points have their nearest look-alike more than 5 m away"),
        "{stdout}"
    );
    succeed(&mut aliasing(&twins(), "night", &b));

    let json_a = std::fs::read(a.join("aliasing-night.json")).unwrap();
    let png_a = std::fs::read(a.join("aliasing-night.png")).unwrap();
    assert_eq!(
        json_a,
        std::fs::read(b.join("aliasing-night.json")).unwrap()
    );
    assert_eq!(png_a, std::fs::read(b.join("aliasing-night.png")).unwrap());
    let img = image::load_from_memory(&png_a).unwrap();
    assert!(
        img.width() > 1000 && img.height() > 560,
        "{:?}",
        img.dimensions()
    );

    let map: serde_json::Value = serde_json::from_slice(&json_a).unwrap();
    assert_eq!(map["light"], "night");
    assert_eq!(map["photos_per_point"], 12);
    let points = map["points"].as_array().unwrap();
    assert_eq!(points.len(), 5);
    let nearest = |i: usize| &points[i]["look_alikes"][0];
    // West (point 0) and East (point 4): each other's nearest, 24 m apart, nearly the same
    // photos, much nearer to each other than to any hall point.
    for (i, j) in [(0, 4), (4, 0)] {
        assert_eq!(nearest(i)["point"], j, "{}", points[i]);
        assert_eq!(nearest(i)["distance_m"], 24.0);
        let same = nearest(i)["image_distance"].as_f64().unwrap();
        let next = points[i]["look_alikes"][1]["image_distance"]
            .as_f64()
            .unwrap();
        assert!(same * 100.0 < next, "twins {same}, then {next}");
    }
    // The hall points, 2 m apart, look most like a neighbour; the twins have none within
    // 5 m.
    for p in &points[1..4] {
        let first = &p["look_alikes"][0];
        assert!(first["distance_m"].as_f64().unwrap() <= 4.0, "{p}");
        assert_eq!(p["nearest_near"], *first);
    }
    assert!(points[0]["nearest_near"].is_null() && points[4]["nearest_near"].is_null());
    assert_eq!(map["summary"]["far"], serde_json::json!([0, 4]));
    assert_eq!(
        map["summary"]["groups"],
        serde_json::json!([{ "points": [0, 4], "rooms": ["West", "East"], "span_m": 24.0 }])
    );
}

#[test]
fn bad_light_scene_or_out_is_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");

    let e = one_line_error(&aliasing(&twins(), "dusk", &out).output().unwrap());
    assert!(
        e.contains("--light \"dusk\"") && e.contains("day, night or off"),
        "{e}"
    );

    let missing = dir.path().join("no-such-scene.toml");
    let e = one_line_error(&aliasing(&missing, "day", &out).output().unwrap());
    assert!(e.contains("no-such-scene.toml"), "{e}");

    let bad = repo().join("sim/tests/fixtures/scenes/unknown_material.toml");
    let e = one_line_error(&aliasing(&bad, "day", &out).output().unwrap());
    assert!(e.contains("unknown_material.toml"), "{e}");

    // A file where the output directory should be.
    let blocker = dir.path().join("blocker");
    std::fs::write(&blocker, "").unwrap();
    let e = one_line_error(
        &aliasing(&twins(), "day", &blocker.join("maps"))
            .output()
            .unwrap(),
    );
    assert!(
        e.contains("cannot create the directory") && e.contains("blocker"),
        "{e}"
    );
    assert!(!out.exists());
}
