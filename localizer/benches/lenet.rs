//! LeNet training and inference speed on seeded synthetic data of the real shapes
//! (`wivi_localizer::bench::lenet`): `f_w`, `f_v` and `f_wv` (4 photos) at batch 64 over
//! N = 100 cells, stock candle and the fast kernels; training and batch-64 inference on 2
//! threads, batch-1 inference and one localization on one. Criterion's `thrpt` is samples
//! per second (localizations per second for `localization`).
//!
//! `RAYON_NUM_THREADS=2 cargo bench -p wivi-localizer --bench lenet` (add `-- fast` to skip
//! stock candle, which takes about a second a training step).

use criterion::{criterion_group, criterion_main, Criterion, SamplingMode, Throughput};
use std::time::Duration;
use wivi_localizer::bench::lenet::{path_name, Localization, NetBench, NetBenchSettings, NetSpec};
use wivi_localizer::nets::{ConvPath, NetKind};

/// Photos per query S.
const PHOTOS: usize = 4;

fn lenet(c: &mut Criterion) {
    let s = NetBenchSettings::default();
    for kind in NetKind::ALL {
        let spec = NetSpec::new(kind, PHOTOS);
        let mut group = c.benchmark_group(format!("lenet/{}", spec.name()));
        // A stock training step takes up to seconds: few samples of equal length.
        group
            .sample_size(10)
            .sampling_mode(SamplingMode::Flat)
            .measurement_time(Duration::from_secs(10));
        for path in [ConvPath::Stock, ConvPath::Fast] {
            let name = path_name(path);
            let mut bench = NetBench::new(spec, path, s).expect("cannot build the network");
            group.throughput(Throughput::Elements(s.batch as u64));
            group.bench_function(format!("train/{name}"), |b| {
                b.iter(|| bench.train_step().expect("training step"))
            });
            group.bench_function(format!("infer_batch/{name}"), |b| {
                b.iter(|| bench.infer_batch().expect("batched inference"))
            });
            group.throughput(Throughput::Elements(1));
            group.bench_function(format!("infer_b1/{name}"), |b| {
                b.iter(|| bench.infer_one().expect("single inference"))
            });
        }
        group.finish();
    }
    let loc = Localization::new(PHOTOS, s.classes, s.seed).expect("cannot build the networks");
    let mut group = c.benchmark_group("lenet");
    group.throughput(Throughput::Elements(1));
    group.bench_function("localization/fast", |b| {
        b.iter(|| loc.run().expect("localization"))
    });
    group.finish();
}

criterion_group!(benches, lenet);
criterion_main!(benches);
