//! `wivi render` as a user runs it: a 58 × 58 PNG from a survey point or a position, a contact
//! sheet, and one clear line (no panic) when the adapter, the point or the conditions file
//! is wrong.

mod cli;

use cli::{one_line_error, repo, succeed, wivi};
use std::path::{Path, PathBuf};

fn floor() -> PathBuf {
    repo().join("sim/tests/fixtures/camera-floor.toml")
}

fn png_size(path: &Path) -> (u32, u32) {
    let img = image::open(path).unwrap();
    (img.width(), img.height())
}

#[test]
fn a_view_from_a_point_and_from_a_position_are_58_pixel_pngs() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a.png");
    succeed(
        wivi()
            .args(["render", "--scene"])
            .arg(floor())
            .args(["--point", "3", "--yaw", "90", "--light", "night", "--out"])
            .arg(&a),
    );
    assert_eq!(png_size(&a), (58, 58));
    let b = dir.path().join("b.png");
    let conditions = dir.path().join("day.toml");
    std::fs::write(
        &conditions,
        "light = \"off\"\n[[people]]\nat = [8.0, 7.2]\n",
    )
    .unwrap();
    succeed(
        wivi()
            .args(["render", "--scene"])
            .arg(floor())
            .args(["--x", "6", "--y", "7.2", "--yaw", "-10", "--conditions"])
            .arg(&conditions)
            .arg("--out")
            .arg(&b),
    );
    assert_eq!(png_size(&b), (58, 58));
    assert_ne!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
}

#[test]
fn a_contact_sheet_is_a_grid_of_upscaled_views() {
    let dir = tempfile::tempdir().unwrap();
    let sheet = dir.path().join("sheet.png");
    succeed(
        wivi()
            .args(["render", "--scene"])
            .arg(floor())
            .args(["--contact-sheet", "--points", "2", "--scale", "3", "--out"])
            .arg(&sheet),
    );
    let (w, h) = png_size(&sheet);
    // 8 tiles of 174 px (+4 px gaps) a row, each with a 16 px caption: 2 points × 4
    // headings, then 2 views of each of the 4 rooms without a survey point: 2 rows.
    assert_eq!(w, 8 * (174 + 4) + 4);
    assert_eq!(h, 2 * (174 + 16 + 4) + 4);
}

#[test]
fn a_machine_without_an_adapter_gets_one_clear_sentence() {
    let dir = tempfile::tempdir().unwrap();
    let out = wivi()
        // The Vulkan loader then finds no driver at all.
        .env("VK_ICD_FILENAMES", dir.path().join("none.json"))
        .env("VK_DRIVER_FILES", dir.path().join("none.json"))
        .args(["render", "--backend", "vulkan", "--point", "0", "--scene"])
        .arg(floor())
        .arg("--out")
        .arg(dir.path().join("v.png"))
        .output()
        .unwrap();
    let line = one_line_error(&out);
    assert!(
        line.contains("no graphics adapter found (tried Vulkan)"),
        "{line}"
    );
    assert!(line.contains("mesa-vulkan-drivers"), "{line}");
    assert!(!dir.path().join("v.png").exists());
}

#[test]
fn a_bad_point_or_conditions_file_gets_one_clear_sentence() {
    let dir = tempfile::tempdir().unwrap();
    let out = wivi()
        .args(["render", "--point", "999", "--scene"])
        .arg(floor())
        .arg("--out")
        .arg(dir.path().join("v.png"))
        .output()
        .unwrap();
    let line = one_line_error(&out);
    assert!(
        line.contains("--point 999") && line.contains("survey points"),
        "{line}"
    );
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "[[furniture_moves]]\nid = \"sofa-9\"\nat = [1, 1]\n").unwrap();
    let out = wivi()
        .args(["render", "--point", "0", "--conditions"])
        .arg(&bad)
        .arg("--scene")
        .arg(floor())
        .arg("--out")
        .arg(dir.path().join("v.png"))
        .output()
        .unwrap();
    let line = one_line_error(&out);
    assert!(
        line.contains("furniture_moves[0].id") && line.contains("sofa-9"),
        "{line}"
    );
    std::fs::write(&bad, "lights = \"day\"\n").unwrap();
    let out = wivi()
        .args(["render", "--point", "0", "--conditions"])
        .arg(&bad)
        .arg("--scene")
        .arg(floor())
        .arg("--out")
        .arg(dir.path().join("v.png"))
        .output()
        .unwrap();
    let line = one_line_error(&out);
    assert!(
        line.contains("bad.toml") && line.contains("lights"),
        "{line}"
    );
}

#[test]
fn the_render_benchmark_prints_its_figures() {
    let out = succeed(
        wivi()
            .args([
                "bench",
                "render",
                "--views",
                "8",
                "--batch",
                "4",
                "--singles",
                "2",
                "--scene",
            ])
            .arg(floor()),
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("adapter: "), "{stdout}");
    assert!(
        stdout.contains("batched: 8 views of 58×58 (supersampled 2×)"),
        "{stdout}"
    );
    assert!(stdout.contains("4 views per submit"), "{stdout}");
    assert!(stdout.contains("single view: median"), "{stdout}");
}
