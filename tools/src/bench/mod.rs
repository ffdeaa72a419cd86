//! Benchmarks behind `wivi bench`: its one timing loop, and the world's sweeps on a thread
//! pool, which tests call directly and the command prints. The workloads themselves are
//! `wivi_sim::bench` and `wivi_localizer::bench`, which the crates' Criterion benchmarks time
//! too (docs/benchmarks.md).

pub mod timing;
pub mod world;
