//! Where a batch of views is drawn: one layer of a 2-D array texture per view (each view
//! drawn in its own render pass at the same layer-local coordinates, so a view's pixels do
//! not depend on its place in the batch), a depth buffer shared by the passes, and the
//! readout: the box filter in a compute pass with one readback of the output pixels (real
//! GPUs), or one readback of the layers and the box filter on the CPU (when the adapter is
//! the CPU itself).

use super::device::Gpu;
use super::pipelines::{Pipelines, COLOR_FORMAT, DEPTH_FORMAT};
use crate::camera::box_filter::{box_filter, AtlasLayout};
use crate::camera::params::FilterSide;
use crate::camera::CameraError;
use bytemuck::{Pod, Zeroable};

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct DownUniform {
    size: u32,
    ss: u32,
    pixels: u32,
    pad: u32,
}

/// How the layers are filtered and read back.
enum Readout {
    /// Compute pass into `out`, copied to `read`.
    Gpu {
        out: wgpu::Buffer,
        read: wgpu::Buffer,
        params: wgpu::Buffer,
        bind: wgpu::BindGroup,
    },
    /// The layers copied to `read` (rows `row_bytes` apart), filtered on the CPU.
    Cpu { read: wgpu::Buffer, row_bytes: u32 },
}

/// The render targets of a batch of at most `capacity` views.
pub struct Atlas {
    /// Views it holds.
    pub capacity: u32,
    /// Side of a view's layer, in rendered pixels.
    pub tile: u32,
    size_px: u32,
    ss: u32,
    color: wgpu::Texture,
    /// One colour target per view.
    pub layers: Vec<wgpu::TextureView>,
    /// The depth target, cleared by every view's pass.
    pub depth_view: wgpu::TextureView,
    readout: Readout,
}

/// Bytes of the packed output of `n` views of `size` pixels: whole 12-byte groups of 4 pixels.
fn out_bytes(n: u32, size: u32) -> u64 {
    let pixels = n as u64 * size as u64 * size as u64;
    pixels.div_ceil(4) * 12
}

impl Atlas {
    /// Targets for `capacity` views of `size_px × ss` rendered pixels (fewer if the device
    /// allows fewer array layers).
    pub fn new(
        gpu: &Gpu,
        pipes: &Pipelines,
        size_px: u32,
        ss: u32,
        capacity: u32,
        filter: FilterSide,
    ) -> Atlas {
        let device = &gpu.device;
        let tile = size_px * ss;
        // A GL texture of 1 or 6·k layers would be taken for a plain or cube texture.
        let mut capacity = capacity.clamp(2, gpu.limits.max_texture_array_layers.max(2));
        if capacity.is_multiple_of(6) {
            capacity -= 1;
        }
        let texture = |label, format, usage, layers| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d {
                    width: tile,
                    height: tile,
                    depth_or_array_layers: layers,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let color = texture(
            "views",
            COLOR_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC,
            capacity,
        );
        let layers = (0..capacity)
            .map(|k| {
                color.create_view(&wgpu::TextureViewDescriptor {
                    dimension: Some(wgpu::TextureViewDimension::D2),
                    base_array_layer: k,
                    array_layer_count: Some(1),
                    ..Default::default()
                })
            })
            .collect();
        let depth = texture(
            "view depth",
            DEPTH_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
            1,
        );
        let depth_view = depth.create_view(&Default::default());
        let buffer = |label, size, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage,
                mapped_at_creation: false,
            })
        };
        // A CPU adapter filters several times faster in plain code than in its compute shaders.
        let on_cpu = match filter {
            FilterSide::Auto => gpu.info.device_type == wgpu::DeviceType::Cpu,
            FilterSide::Cpu => true,
            FilterSide::Gpu => false,
        };
        let readout = if on_cpu {
            let row_bytes = (tile * 4).div_ceil(256) * 256;
            Readout::Cpu {
                read: buffer(
                    "views readback",
                    row_bytes as u64 * tile as u64 * capacity as u64,
                    wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                ),
                row_bytes,
            }
        } else {
            let bytes = out_bytes(capacity, size_px);
            let out = buffer(
                "pixels",
                bytes,
                wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            );
            let read = buffer(
                "readback",
                bytes,
                wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            );
            let params = buffer(
                "box filter",
                std::mem::size_of::<DownUniform>() as u64,
                wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            );
            let all = color.create_view(&wgpu::TextureViewDescriptor {
                dimension: Some(wgpu::TextureViewDimension::D2Array),
                ..Default::default()
            });
            let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("box filter"),
                layout: &pipes.down.get_bind_group_layout(0),
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: wgpu::BindingResource::TextureView(&all),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: out.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 2,
                        resource: params.as_entire_binding(),
                    },
                ],
            });
            Readout::Gpu {
                out,
                read,
                params,
                bind,
            }
        };
        Atlas {
            capacity,
            tile,
            size_px,
            ss,
            color,
            layers,
            depth_view,
            readout,
        }
    }

    /// Filters views `0..n` just drawn by `enc` (on the CPU on up to `threads` threads),
    /// submits, waits and returns their pixels (RGB8, view after view).
    pub fn read(
        &self,
        gpu: &Gpu,
        pipes: &Pipelines,
        mut enc: wgpu::CommandEncoder,
        n: u32,
        threads: usize,
    ) -> Result<Vec<u8>, CameraError> {
        match &self.readout {
            Readout::Gpu {
                out,
                read,
                params,
                bind,
            } => {
                let pixels = n * self.size_px * self.size_px;
                gpu.queue.write_buffer(
                    params,
                    0,
                    bytemuck::bytes_of(&DownUniform {
                        size: self.size_px,
                        ss: self.ss,
                        pixels,
                        pad: 0,
                    }),
                );
                {
                    let mut pass = enc.begin_compute_pass(&Default::default());
                    pass.set_pipeline(&pipes.down);
                    pass.set_bind_group(0, bind, &[]);
                    pass.dispatch_workgroups(pixels.div_ceil(4).div_ceil(64), 1, 1);
                }
                let bytes = out_bytes(n, self.size_px);
                enc.copy_buffer_to_buffer(out, 0, read, 0, bytes);
                gpu.queue.submit([enc.finish()]);
                read_back(gpu, read, bytes, |data| {
                    data[..(pixels * 3) as usize].to_vec()
                })
            }
            Readout::Cpu { read, row_bytes } => {
                enc.copy_texture_to_buffer(
                    wgpu::TexelCopyTextureInfo {
                        texture: &self.color,
                        mip_level: 0,
                        origin: wgpu::Origin3d::ZERO,
                        aspect: wgpu::TextureAspect::All,
                    },
                    wgpu::TexelCopyBufferInfo {
                        buffer: read,
                        layout: wgpu::TexelCopyBufferLayout {
                            offset: 0,
                            bytes_per_row: Some(*row_bytes),
                            rows_per_image: Some(self.tile),
                        },
                    },
                    wgpu::Extent3d {
                        width: self.tile,
                        height: self.tile,
                        depth_or_array_layers: n,
                    },
                );
                gpu.queue.submit([enc.finish()]);
                // The layers stacked one under the other: one tall atlas one view wide.
                let layout = AtlasLayout {
                    row_bytes: *row_bytes as usize,
                    cols: 1,
                    size: self.size_px,
                    ss: self.ss,
                };
                let bytes = *row_bytes as u64 * self.tile as u64 * n as u64;
                read_back(gpu, read, bytes, |data| {
                    box_filter(data, layout, n, threads)
                })
            }
        }
    }
}

/// Waits for the GPU, maps `bytes` of `buf` and hands them to `f`.
fn read_back<T>(
    gpu: &Gpu,
    buf: &wgpu::Buffer,
    bytes: u64,
    f: impl FnOnce(&[u8]) -> T,
) -> Result<T, CameraError> {
    let slice = buf.slice(..bytes);
    let (tx, rx) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    gpu.device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| CameraError::Render(e.to_string()))?;
    match rx.recv() {
        Ok(Ok(())) => {}
        Ok(Err(e)) => return Err(CameraError::Render(e.to_string())),
        Err(e) => return Err(CameraError::Render(e.to_string())),
    }
    let out = {
        let data = slice
            .get_mapped_range()
            .map_err(|e| CameraError::Render(e.to_string()))?;
        f(&data)
    };
    buf.unmap();
    Ok(out)
}
