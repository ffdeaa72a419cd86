//! The `wivi scene` commands as a user runs them: the built binary, its exit status, its
//! output.

mod cli;

use cli::{one_line_error, repo, succeed, wivi};
use std::path::PathBuf;

fn bad_fixtures() -> Vec<PathBuf> {
    let dir = repo().join("sim/tests/fixtures/scenes");
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    v.sort();
    v
}

#[test]
fn every_bad_scene_fails_with_one_line_naming_the_file_and_no_panic() {
    let fixtures = bad_fixtures();
    assert!(fixtures.len() >= 12);
    let out_dir = tempfile::tempdir().unwrap();
    for f in &fixtures {
        for sub in ["check", "map"] {
            let mut cmd = wivi();
            cmd.args(["scene", sub]).arg(f);
            if sub == "map" {
                cmd.arg("--out").arg(out_dir.path().join("map.png"));
            }
            let out = cmd.output().unwrap();
            let name = f.display().to_string();
            let line = one_line_error(&out);
            assert!(
                line.starts_with(&format!("wivi: {name}: ")),
                "{sub}: {line}"
            );
            assert!(out.stdout.is_empty());
        }
    }
    assert!(
        !out_dir.path().join("map.png").exists(),
        "a bad scene wrote a map"
    );
}

#[test]
fn the_teaching_building_check_reports_its_rooms_aps_and_survey_points() {
    let file = repo().join("scenes/teaching-building.toml");
    let out = succeed(wivi().args(["scene", "check"]).arg(&file));
    let text = String::from_utf8(out.stdout).unwrap();
    let number_before = |what: &str| -> usize {
        let at = text
            .find(what)
            .unwrap_or_else(|| panic!("no {what:?} in {text}"));
        let digits: String = text[..at]
            .trim_end()
            .chars()
            .rev()
            .take_while(|c| c.is_ascii_digit())
            .collect();
        digits
            .chars()
            .rev()
            .collect::<String>()
            .parse()
            .unwrap_or_else(|_| panic!("no number before {what:?} in {text}"))
    };
    assert!(number_before(" classrooms") >= 12, "{text}");
    assert_eq!(number_before(" logical"), 58, "{text}");
    assert_eq!(number_before(" physical"), 20, "{text}");
    let survey: usize = text
        .rsplit("survey points: ")
        .next()
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    assert!(survey >= 90, "{text}");
}

#[test]
fn the_map_of_the_teaching_building_shows_walls_aps_and_survey_points_where_they_are() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("map.png");
    let file = repo().join("scenes/teaching-building.toml");
    succeed(
        wivi()
            .args(["scene", "map"])
            .arg(&file)
            .arg("--out")
            .arg(&png),
    );
    let img = image::open(&png).unwrap().to_rgb8();
    // Default scale 24 px/m, 62 m × 32 m of plan with the pad, plus axes and the legend.
    assert_eq!(
        img.dimensions(),
        (62 * 24 + 44 + 24 + 250, 32 * 24 + 36 + 34 + 24)
    );
    // Floor (x, y) in metres → pixel: the plan's origin is after the margin and y labels, at
    // the top after the margin and title; y grows downwards.
    let px = |x: f32, y: f32| {
        let col = 12.0 + 44.0 + (x + 1.0) * 24.0;
        let row = 12.0 + 34.0 + (31.0 - y) * 24.0;
        *img.get_pixel(col as u32, row as u32)
    };
    let reddish = |p: image::Rgb<u8>| p[0] > 180 && p[1] < 80 && p[2] < 80;
    // AP-01 hangs at (6, 9.5): a red disc.
    assert!(reddish(px(6.0, 9.5)), "{:?}", px(6.0, 9.5));
    // The middle of the south outer wall (x = 10, y = 0) is drawn in a wall colour, not
    // the white page or the pale floor.
    let wall = px(10.0, 0.0);
    assert!(wall[0] < 200 || wall[1] < 200 || wall[2] < 200, "{wall:?}");
    // Inside the hall, between survey points, the pale hall fill.
    let hall = px(28.3, 1.0);
    assert!(hall[0] > 230 && hall[1] > 215 && hall[2] > 180, "{hall:?}");
    // The first survey point of Corridor A (x ≈ 1.74, y = 9.5) is a blue dot.
    let dot = px(1.744, 9.5);
    assert!(dot[2] > 150 && dot[0] < 80, "{dot:?}");
}

#[test]
fn a_bad_map_scale_is_refused_in_one_sentence() {
    let file = repo().join("scenes/teaching-building.toml");
    let out = wivi()
        .args(["scene", "map"])
        .arg(&file)
        .args(["--out", "/nonexistent-dir/map.png", "--px-per-m", "nan"])
        .output()
        .unwrap();
    assert_eq!(
        one_line_error(&out),
        "wivi: --px-per-m must be between 2 and 200, is NaN"
    );
}
