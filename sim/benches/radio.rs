//! RSSI readings once each point's geometry is cached (`wivi_sim::bench::radio`): rounds of
//! 10 scans of the default building's 58 logical APs at its 100 survey points, on one
//! thread, with nobody around and with 5 people around each point. Criterion's `thrpt` is
//! readings (one logical AP in one scan) per second.
//!
//! `cargo bench -p wivi-sim --bench radio`

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::path::Path;
use wivi_sim::bench::radio::{RadioBench, ScanRounds};
use wivi_sim::{Scene, World};

fn radio(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/teaching-building.toml");
    let scene = Scene::load(&path).expect("cannot load the default building");
    let world = World::new(&scene);
    let bench = RadioBench::new(&scene, &world).expect("cannot build the radio");
    let points: Vec<[f32; 2]> = scene.survey_points().iter().map(|p| p.at).collect();
    let links = bench.links(&world, &points);
    let mut group = c.benchmark_group("radio");
    for people in [0, 5] {
        let mut rounds = ScanRounds::new(&bench, &links, &points, people);
        group.throughput(Throughput::Elements(rounds.readings_per_round()));
        group.bench_function(format!("scan round/{people} people"), |b| {
            b.iter(|| rounds.round())
        });
    }
    group.finish();
}

criterion_group!(benches, radio);
criterion_main!(benches);
