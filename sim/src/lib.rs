//! wivi-sim: the simulated floor of a teaching building (rapier), its WiFi radio, the robot's
//! head camera (wgpu, headless) and the TIAGo-like robot that surveys it.

pub mod agent;
pub mod bench;
pub mod camera;
pub mod geometry;
pub mod people;
pub mod radio;
pub mod scenario;
pub mod scene;
pub mod seeds;
pub mod survey;
pub mod world;

pub use scene::{Scene, SceneError};
pub use world::World;
