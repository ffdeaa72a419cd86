//! The `wivi radio` commands as a user runs them: the built binary, its exit status, its
//! output.

mod cli;

use cli::{one_line_error, succeed, wivi};

/// Two 10 m × 10 m rooms side by side, a concrete wall between them, one AP in the west room,
/// two survey points.
const SCENE: &str = r##"
name = "two rooms"
outline = [[0, 0], [20, 0], [20, 10], [0, 10]]
[materials.concrete]
radio = { loss_2g4_db = 12, loss_5g_db = 17 }
[[walls]]
points = [[10, 0], [10, 10]]
thickness_m = 0.2
material = "concrete"
[[access_points]]
id = "AP-1"
at = [4, 5]
bssids = [{ bssid = "00:00:00:00:01:01", band = "2.4GHz" }, { bssid = "00:00:00:00:01:02", band = "5GHz" }]
[survey]
points = [[3, 3], [15, 6]]
"##;

#[test]
fn map_writes_a_png_and_stats_print_the_figures() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("two-rooms.toml");
    std::fs::write(&scene, SCENE).unwrap();
    let png = dir.path().join("rssi.png");
    let out = succeed(
        wivi()
            .args(["radio", "map", "--ap", "1", "--scene"])
            .arg(&scene)
            .arg("--out")
            .arg(&png),
    );
    let img = image::open(&png).unwrap();
    assert!(img.width() > 400 && img.height() > 200);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("mean RSSI of logical AP 1"), "{stdout}");

    let out = succeed(
        wivi()
            .args(["radio", "stats", "--scans", "20", "--scene"])
            .arg(&scene),
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("2 logical APs, 2 survey points × 20 scans"),
        "{stdout}"
    );
    assert!(stdout.contains("APs heard per scan"), "{stdout}");
}

#[test]
fn a_bad_ap_index_is_one_sentence_and_a_failure() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("two-rooms.toml");
    std::fs::write(&scene, SCENE).unwrap();
    let out = wivi()
        .args(["radio", "map", "--ap", "7", "--scene"])
        .arg(&scene)
        .arg("--out")
        .arg(dir.path().join("x.png"))
        .output()
        .unwrap();
    let line = one_line_error(&out);
    assert!(
        line.contains("two-rooms.toml")
            && line.contains("--ap must be a logical AP index from 0 to 1, is 7"),
        "{line}"
    );
}
