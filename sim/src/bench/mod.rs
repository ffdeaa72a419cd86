//! The workloads of wivi-sim's benchmarks: one unit of work each (a sweep of segment queries,
//! a round of scans, a batch of views), set up the way the simulator meets them. The Criterion
//! benchmarks in `sim/benches/` and `wivi bench world|radio|render` time these same functions;
//! docs/benchmarks.md says which command gives which figure.

pub mod radio;
pub mod render;
pub mod world;
