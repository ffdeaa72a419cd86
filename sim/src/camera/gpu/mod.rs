//! The GPU side of the camera, through wgpu: [`device`] opens a headless device, [`pipelines`]
//! holds the shader programs (`shader.wgsl`, `downsample.wgsl`) and [`uniform`] the data they
//! read per view, [`renderer`] draws batches of views from the meshes in buffers into the
//! [`atlas`] of supersampled targets and reads them back, and [`workers`] runs several
//! devices side by side.

pub mod atlas;
pub mod device;
pub mod pipelines;
pub mod renderer;
pub mod uniform;
pub mod workers;
