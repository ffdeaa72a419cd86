//! Camera views of the default building (`wivi_sim::bench::render`): the survey's photos
//! (58 × 58, supersampled 2×, day light) rendered in submits of 256 views, readback
//! included, and one view alone. Criterion's `thrpt` is views per second; the single view's
//! time is its latency.
//!
//! `XDG_RUNTIME_DIR=/tmp cargo bench -p wivi-sim --bench render`

use criterion::{criterion_group, criterion_main, Criterion, SamplingMode, Throughput};
use std::path::Path;
use std::time::Duration;
use wivi_sim::bench::render::{render_batched, survey_views};
use wivi_sim::camera::{Camera, CameraParams, Conditions, Light};
use wivi_sim::Scene;

/// Views per batched iteration: four submits of 256.
const VIEWS: usize = 1024;

fn render(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/teaching-building.toml");
    let scene = Scene::load(&path).expect("cannot load the default building");
    let params = CameraParams {
        max_views_per_submit: 256,
        ..CameraParams::default()
    };
    let mut camera = Camera::new(&scene, params).expect("cannot start the camera");
    let conditions = Conditions::with_light(Light::Day);
    let views = survey_views(&scene.survey_points(), VIEWS);
    let mut group = c.benchmark_group("render");
    // A batch takes about half a second on lavapipe: ten of them, equally long.
    group
        .sample_size(10)
        .sampling_mode(SamplingMode::Flat)
        .measurement_time(Duration::from_secs(10));
    group.throughput(Throughput::Elements(views.len() as u64));
    group.bench_function("batched/256 per submit", |b| {
        b.iter(|| render_batched(&mut camera, &views, &conditions).expect("render"))
    });
    group.throughput(Throughput::Elements(1));
    group.bench_function("single view", |b| {
        b.iter(|| camera.render(&views[..1], &conditions).expect("render"))
    });
    group.finish();
}

criterion_group!(benches, render);
criterion_main!(benches);
