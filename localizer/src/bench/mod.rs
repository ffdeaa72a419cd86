//! The workloads of wivi-localizer's benchmarks, one unit of work each (a training step, a
//! forward pass, one localization's networks, one query's input planes) on seeded synthetic
//! data of the real shapes. The Criterion benchmarks in `localizer/benches/` and
//! `wivi bench train` time these same functions; docs/benchmarks.md says which command gives
//! which figure.

pub mod features;
pub mod lenet;
