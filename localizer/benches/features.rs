//! The localizer's input making, one query at a time on one thread
//! (`wivi_localizer::bench::features`): the WiFi planes of each measured shape and the photo
//! planes of four 58 × 58 photos. Criterion's `thrpt` is queries per second.
//!
//! `cargo bench -p wivi-localizer --bench features`

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use wivi_localizer::bench::features::{PhotoPlanes, WifiPlanes, WIFI_CASES};

fn features(c: &mut Criterion) {
    let mut group = c.benchmark_group("features");
    group.throughput(Throughput::Elements(1));
    for case in WIFI_CASES {
        let mut planes = WifiPlanes::new(case);
        group.bench_function(format!("wifi planes {}", case.label()), |b| {
            b.iter(|| planes.run().len())
        });
    }
    let mut photos = PhotoPlanes::new();
    group.bench_function("photo planes S=4 58x58", |b| b.iter(|| photos.run().len()));
    group.finish();
}

criterion_group!(benches, features);
criterion_main!(benches);
