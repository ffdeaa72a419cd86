//! Writes a synthetic survey dataset of the paper's shapes (K = 58 APs, rings of 100 photos
//! of 58×58, long RSSI series), for measuring `wivi train` before the simulator exists:
//!
//! `cargo run --release -p wivi --example synthetic_survey -- OUT [CELLS] [SCANS] [PHOTOS]`
//!
//! Cells differ in RSSI means (plus noise) and in photo colours and patterns.

use wivi_test_support::synthetic::{self, Synth};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let Some(out) = args.get(1) else {
        eprintln!("usage: synthetic_survey OUT [CELLS] [SCANS] [PHOTOS]");
        std::process::exit(2);
    };
    let num = |i: usize, d: usize| args.get(i).and_then(|v| v.parse().ok()).unwrap_or(d);
    let s = Synth {
        cells: num(2, 20),
        k: 58,
        scans: num(3, 200),
        photos: num(4, 100),
        side: 58,
        ..Default::default()
    };
    let d = synthetic::dataset(&s);
    if let Err(e) = d.write(std::path::Path::new(out)) {
        eprintln!("synthetic_survey: {e}");
        std::process::exit(1);
    }
    println!("{out}: {}", d.summary());
}
