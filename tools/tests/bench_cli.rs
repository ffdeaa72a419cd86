//! `wivi bench world|radio|train` as BENCHMARKS.md runs them, at the shortest settings: each
//! prints its figures in one go, and a bad setting is one clear line.

mod cli;

use cli::{one_line_error, succeed, wivi};

fn stdout_of(args: &[&str]) -> String {
    let out = succeed(wivi().current_dir(cli::repo()).args(args));
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn the_train_benchmark_prints_every_figure_of_both_kernels_and_the_localization() {
    let text = stdout_of(&[
        "bench",
        "train",
        "--nets",
        "w",
        "--batch",
        "2",
        "--classes",
        "5",
        "--min-time-s",
        "0",
        "--threads",
        "1",
        "--tsv",
    ]);
    let rows: Vec<Vec<&str>> = text.lines().map(|l| l.split('\t').collect()).collect();
    let keys: Vec<String> = rows.iter().map(|r| r[..3].join(" ")).collect();
    assert_eq!(
        keys,
        [
            "f_w stock train",
            "f_w stock infer_b1",
            "f_w stock infer_batch",
            "f_w fast train",
            "f_w fast infer_b1",
            "f_w fast infer_batch",
            "localization fast ms",
            "localization fast cpu_ms",
        ],
        "{text}"
    );
    for r in &rows {
        let v: f64 = r[3].parse().unwrap();
        assert!(v > 0.0, "{text}");
    }
}

#[test]
fn the_radio_benchmark_prints_readings_per_second_alone_and_among_people() {
    let text = stdout_of(&["bench", "radio", "--seconds", "0.01", "--people", "2"]);
    assert!(
        text.contains("scenes/teaching-building.toml: 58 logical APs, 100 survey points"),
        "{text}"
    );
    for people in [0, 2] {
        let line = text
            .lines()
            .find(|l| l.starts_with(&format!("{people} people around each point: ")))
            .unwrap_or_else(|| panic!("{text}"));
        // Each round is 10 scans of 58 APs at 100 points.
        let readings: u64 = line.split_whitespace().nth(5).unwrap().parse().unwrap();
        assert!(readings > 0 && readings.is_multiple_of(58_000), "{line}");
        assert!(line.contains("million RSSI readings per second"), "{line}");
    }
}

#[test]
fn the_world_benchmark_prints_one_sweeps_size_and_its_rate() {
    let text = stdout_of(&["bench", "world", "--seconds", "0", "--threads", "1"]);
    assert!(
        text.contains("58 logical APs × 100 survey points = 5800 segments per sweep"),
        "{text}"
    );
    assert!(text.contains("on 1 threads: "), "{text}");
    assert!(
        text.contains("million segment queries per second"),
        "{text}"
    );
}

#[test]
fn a_train_benchmark_without_threads_is_one_line() {
    let out = wivi()
        .current_dir(cli::repo())
        .args(["bench", "train", "--threads", "0"])
        .output()
        .unwrap();
    assert_eq!(
        one_line_error(&out),
        "wivi: --batch, --classes, --threads and --photos must be at least 1"
    );
}
