//! Segment queries of the world (`wivi_sim::bench::world`): one sweep is every logical AP of
//! the default building to every survey point at receiver height, on one thread and spread
//! over two in tasks of 256 segments like `wivi bench world`. Criterion's `thrpt` is segment
//! queries per second.
//!
//! `cargo bench -p wivi-sim --bench world`

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rayon::prelude::*;
use std::path::Path;
use wivi_sim::bench::world::{crossings, sweep_segments, SEGMENTS_PER_TASK};
use wivi_sim::{Scene, World};

fn world(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/teaching-building.toml");
    let scene = Scene::load(&path).expect("cannot load the default building");
    let world = World::new(&scene);
    let segments = sweep_segments(&scene);
    let mut group = c.benchmark_group("world");
    group.throughput(Throughput::Elements(segments.len() as u64));
    group.bench_function("sweep/1 thread", |b| {
        b.iter(|| crossings(&world, &segments))
    });
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .expect("cannot start two worker threads");
    group.bench_function("sweep/2 threads", |b| {
        b.iter(|| {
            pool.install(|| {
                segments
                    .par_chunks(SEGMENTS_PER_TASK)
                    .map(|chunk| crossings(&world, chunk))
                    .sum::<usize>()
            })
        })
    });
    group.finish();
}

criterion_group!(benches, world);
criterion_main!(benches);
