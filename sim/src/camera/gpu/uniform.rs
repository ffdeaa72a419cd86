//! The data the shaders read for one view, shared by the pipelines (its size in the bind
//! group layout), the renderer (which writes it) and the camera (which fills it).

use crate::camera::math::Mat4;
use bytemuck::{Pod, Zeroable};

/// What the shaders know about one view (WGSL `ViewU`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct ViewUniform {
    /// World to clip space.
    pub view_proj: Mat4,
    /// Eye position (m) and exposure gain.
    pub eye: [f32; 4],
    /// Ceiling-light weight, daylight weight, exterior glass coverage, supersampling.
    pub light: [f32; 4],
    /// Ceiling height (m), backdrop gain, unused, interior glass coverage.
    pub misc: [f32; 4],
}
