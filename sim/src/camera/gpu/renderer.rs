//! The GPU side of a render: the texture array, meshes in buffers, and the batched render of
//! many views into supersampled targets (one layer and pass per view, one draw per mesh and view,
//! one submit and one readback per batch).

use super::atlas::Atlas;
use super::device::Gpu;
use super::pipelines::Pipelines;
use super::uniform::ViewUniform;
use crate::camera::math::{box_in_frustum, cross, dot, normalize, sub, Vec3};
use crate::camera::mesh::builder::{Chunk, Mesh};
use crate::camera::mesh::visibility;
use crate::camera::params::FilterSide;
use crate::camera::texture::materials::LAYER_PX;
use crate::camera::texture::texels::Texels;
use crate::camera::CameraError;
use wgpu::util::DeviceExt;

/// A view to draw: its uniform, its frustum planes and potentially visible chunks.
pub struct ViewSetup {
    /// Shader data.
    pub uniform: ViewUniform,
    /// Frustum planes (world), inside ≥ 0.
    pub planes: [[f32; 4]; 6],
    /// The same planes scaled to unit normals (distances in metres).
    pub unit_planes: [[f32; 4]; 6],
    /// Bit set of the chunks that may be seen from the view's position (`None`: all).
    pub visible: Option<Vec<u64>>,
    /// Whether single triangles are culled too (facing away, outside the frustum).
    pub cull_triangles: bool,
    /// Whether the outdoor backdrop may be seen (through windows and doors).
    pub sees_out: bool,
}

/// A mesh: vertices in a GPU buffer, indices kept on the CPU by chunk (each view's visible
/// chunks are gathered into one index run per batch).
pub struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: Vec<u32>,
    chunks: Vec<Chunk>,
    /// Each triangle's corners and plane, for culling on the CPU.
    tris: Vec<CullTri>,
    /// Whether occlusion culling applies (not to the backdrop, seen through openings: it is
    /// drawn whenever the view may see out).
    occludable: bool,
    /// Whether the pipeline culls back faces (so the CPU may drop them first).
    one_sided: bool,
    /// Distances from the camera (to a chunk's centre, metres) at which the mesh is drawn.
    range_m: std::ops::Range<f32>,
}

impl GpuMesh {
    /// Uploads `mesh`, drawn by a pipeline that culls back faces when `one_sided`; `None`
    /// when it has no triangles.
    pub fn new(gpu: &Gpu, mesh: &Mesh, occludable: bool, one_sided: bool) -> Option<GpuMesh> {
        GpuMesh::ranged(gpu, mesh, occludable, one_sided, 0.0..f32::INFINITY)
    }

    /// Uploads `mesh`, drawn only where a chunk's centre lies `range_m` from the camera.
    pub fn ranged(
        gpu: &Gpu,
        mesh: &Mesh,
        occludable: bool,
        one_sided: bool,
        range_m: std::ops::Range<f32>,
    ) -> Option<GpuMesh> {
        if mesh.indices.is_empty() {
            return None;
        }
        let vertices = gpu
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("vertices"),
                contents: bytemuck::cast_slice(&mesh.vertices),
                usage: wgpu::BufferUsages::VERTEX,
            });
        Some(GpuMesh {
            vertices,
            indices: mesh.indices.clone(),
            chunks: mesh.chunks.clone(),
            tris: mesh
                .indices
                .chunks_exact(3)
                .map(|t| CullTri::new(t.iter().map(|&i| mesh.vertices[i as usize].pos)))
                .collect(),
            occludable,
            one_sided,
            range_m,
        })
    }

    /// Appends the indices of the triangles `view` may see to `out`, nearest chunk first (so
    /// that the depth test rejects hidden fragments before they are shaded). Triangles the
    /// GPU would discard anyway — facing away from the camera (one-sided meshes) or wholly
    /// outside one plane of the frustum — are left out here, where that is much cheaper than
    /// in a CPU rasterizer's vertex and setup stages.
    fn gather(&self, view: &ViewSetup, order: &mut Vec<(f32, u32)>, out: &mut Vec<u32>) {
        order.clear();
        if !self.occludable && !view.sees_out {
            return;
        }
        let eye = [view.uniform.eye[0], view.uniform.eye[1]];
        for (k, c) in self.chunks.iter().enumerate() {
            if self.occludable {
                if let Some(bits) = &view.visible {
                    if !visibility::has(bits, c.id) {
                        continue;
                    }
                }
            }
            let d = (c.centre[0] - eye[0]).hypot(c.centre[1] - eye[1]);
            if self.range_m.contains(&d) && box_in_frustum(&view.planes, c.lo, c.hi) {
                order.push((d, k as u32));
            }
        }
        order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let eye = [
            view.uniform.eye[0],
            view.uniform.eye[1],
            view.uniform.eye[2],
        ];
        let mut cutting = Vec::with_capacity(6);
        for &(_, k) in order.iter() {
            let c = &self.chunks[k as usize];
            let (first, count) = (c.first as usize, c.count as usize);
            if !view.cull_triangles {
                out.extend_from_slice(&self.indices[first..first + count]);
                continue;
            }
            // Only the planes the chunk's box crosses can have its triangles outside.
            cutting.clear();
            cutting.extend(
                view.unit_planes
                    .iter()
                    .filter(|p| !box_inside_plane(p, c.lo, c.hi)),
            );
            for (t, tri) in self.tris[first / 3..(first + count) / 3].iter().enumerate() {
                if self.one_sided && tri.faces_away_from(eye) {
                    continue;
                }
                if cutting.iter().any(|p| tri.outside(p)) {
                    continue;
                }
                let at = first + 3 * t;
                out.extend_from_slice(&self.indices[at..at + 3]);
            }
        }
    }
}

/// How far a triangle's plane must pass from the eye, behind it, before the CPU calls the
/// triangle back-facing, in metres: margin enough that the GPU, snapping projected corners
/// to its sub-pixel grid, can never see such a triangle front-facing.
const BACK_FACE_MARGIN_M: f32 = 0.02;
/// How far outside a frustum plane all three corners must lie before a triangle is dropped,
/// in metres.
const OUTSIDE_MARGIN_M: f32 = 1e-3;

/// A triangle as the CPU culls it: its corners and its plane.
#[derive(Debug, Clone, Copy)]
struct CullTri {
    corners: [Vec3; 3],
    /// Unit normal towards the front (counter-clockwise side) and offset: `n·p + d = 0`.
    plane: [f32; 4],
}

impl CullTri {
    fn new(mut corners: impl Iterator<Item = Vec3>) -> CullTri {
        let mut c = [[0.0; 3]; 3];
        for v in c.iter_mut() {
            *v = corners.next().unwrap_or_default();
        }
        let n = normalize(cross(sub(c[1], c[0]), sub(c[2], c[0])));
        CullTri {
            corners: c,
            plane: [n[0], n[1], n[2], -dot(n, c[0])],
        }
    }

    /// Whether the camera at `eye` sees the triangle's back (degenerate ones never).
    fn faces_away_from(&self, eye: Vec3) -> bool {
        let p = self.plane;
        p[0] * eye[0] + p[1] * eye[1] + p[2] * eye[2] + p[3] < -BACK_FACE_MARGIN_M
    }

    /// Whether all corners lie outside the unit-normal plane `p`.
    fn outside(&self, p: &[f32; 4]) -> bool {
        self.corners
            .iter()
            .all(|q| p[0] * q[0] + p[1] * q[1] + p[2] * q[2] + p[3] < -OUTSIDE_MARGIN_M)
    }
}

/// Whether the box `lo`–`hi` lies wholly on the inner side of plane `p`.
fn box_inside_plane(p: &[f32; 4], lo: Vec3, hi: Vec3) -> bool {
    // The box corner farthest against the plane's normal.
    let x = if p[0] >= 0.0 { lo[0] } else { hi[0] };
    let y = if p[1] >= 0.0 { lo[1] } else { hi[1] };
    let z = if p[2] >= 0.0 { lo[2] } else { hi[2] };
    p[0] * x + p[1] * y + p[2] * z + p[3] >= 0.0
}

/// The meshes of one render, by pipeline.
pub struct DrawList<'a> {
    /// Opaque meshes.
    pub opaque: Vec<&'a GpuMesh>,
    /// Backdrop meshes.
    pub sky: Vec<&'a GpuMesh>,
    /// Glass meshes.
    pub glass: Vec<&'a GpuMesh>,
}

/// Pipelines, textures and render targets of one camera.
pub struct Renderer {
    /// The device.
    pub gpu: Gpu,
    pipes: Pipelines,
    texture: wgpu::Texture,
    view_buf: wgpu::Buffer,
    view_stride: u64,
    bind: wgpu::BindGroup,
    /// The render targets of a batch.
    atlas: Atlas,
    index_buf: Option<wgpu::Buffer>,
    gathered: Vec<u32>,
    /// Most views per batch.
    pub capacity: u32,
    /// Triangles drawn by the last batch (all views), for profiling.
    pub last_triangles: u64,
    /// Threads the box filter runs on when it runs on the CPU.
    pub filter_threads: usize,
}

/// Layers the texture array gets for `n` wanted: never 1 nor a multiple of 6 (the GL
/// backend would guess a 2-D or cube texture).
pub fn padded_layers(n: u32) -> u32 {
    let mut k = n.max(2);
    while k.is_multiple_of(6) {
        k += 1;
    }
    k
}

impl Renderer {
    /// Builds pipelines for views of `size_px` pixels supersampled `ss` times, at most
    /// `capacity` per batch, and uploads `layers`.
    pub fn new(
        gpu: Gpu,
        layers: &[Texels],
        size_px: u32,
        ss: u32,
        capacity: u32,
        filter: FilterSide,
    ) -> Result<Renderer, CameraError> {
        let device = &gpu.device;
        let n_layers = padded_layers(layers.len() as u32);
        if n_layers > gpu.limits.max_texture_array_layers {
            return Err(CameraError::TooManyTextures {
                needed: n_layers,
                limit: gpu.limits.max_texture_array_layers,
            });
        }
        let pipes = Pipelines::new(device);
        let mip_count = (LAYER_PX as f32).log2() as u32 + 1;
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("materials"),
            size: wgpu::Extent3d {
                width: LAYER_PX as u32,
                height: LAYER_PX as u32,
                depth_or_array_layers: n_layers,
            },
            mip_level_count: mip_count,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            // Square roots of linear light (`Texels::mips`), squared by the shader.
            format: wgpu::TextureFormat::Rgba8Unorm,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        let tex_view = texture.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::D2Array),
            ..Default::default()
        });
        // Nearest texels from the nearest mip level: the supersampling's box filter smooths
        // them, and on a CPU rasterizer it is the cheaper fetch.
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("materials"),
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::Repeat,
            address_mode_w: wgpu::AddressMode::ClampToEdge,
            mag_filter: wgpu::FilterMode::Nearest,
            min_filter: wgpu::FilterMode::Nearest,
            mipmap_filter: wgpu::MipmapFilterMode::Nearest,
            ..Default::default()
        });
        // The render targets fix the batch capacity.
        let largest = Atlas::new(&gpu, &pipes, size_px, ss, capacity.max(2), filter);
        let capacity = largest.capacity.min(capacity.max(1));
        let align = gpu.limits.min_uniform_buffer_offset_alignment.max(1) as u64;
        let view_stride = (std::mem::size_of::<ViewUniform>() as u64).div_ceil(align) * align;
        let view_buf = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("views"),
            size: view_stride * capacity as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("camera"),
            layout: &pipes.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                        buffer: &view_buf,
                        offset: 0,
                        size: wgpu::BufferSize::new(std::mem::size_of::<ViewUniform>() as u64),
                    }),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&tex_view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Sampler(&sampler),
                },
            ],
        });
        let r = Renderer {
            gpu,
            pipes,
            texture,
            view_buf,
            view_stride,
            bind,
            atlas: largest,
            index_buf: None,
            gathered: Vec::new(),
            capacity,
            last_triangles: 0,
            filter_threads: wivi_dataset::threads::thread_count().min(8),
        };
        for (i, t) in layers.iter().enumerate() {
            r.write_layer(i as u32, t);
        }
        r.check()?;
        Ok(r)
    }

    fn check(&self) -> Result<(), CameraError> {
        match self.gpu.take_error() {
            Some(e) => Err(CameraError::Render(e)),
            None => Ok(()),
        }
    }

    /// Uploads texture layer `layer` with its mip chain.
    pub fn write_layer(&self, layer: u32, t: &Texels) {
        for (level, bytes) in t.mips().iter().enumerate() {
            let side = (t.size >> level).max(1) as u32;
            self.gpu.queue.write_texture(
                wgpu::TexelCopyTextureInfo {
                    texture: &self.texture,
                    mip_level: level as u32,
                    origin: wgpu::Origin3d {
                        x: 0,
                        y: 0,
                        z: layer,
                    },
                    aspect: wgpu::TextureAspect::All,
                },
                bytes,
                wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(4 * side),
                    rows_per_image: Some(side),
                },
                wgpu::Extent3d {
                    width: side,
                    height: side,
                    depth_or_array_layers: 1,
                },
            );
        }
    }

    /// Renders `views` (at most [`Renderer::capacity`]) and returns their pixels: RGB8,
    /// row-major, view after view.
    pub fn render(&mut self, views: &[ViewSetup], draw: &DrawList) -> Result<Vec<u8>, CameraError> {
        let n = views.len() as u32;
        if n == 0 {
            return Ok(Vec::new());
        }
        if n > self.capacity {
            return Err(CameraError::Render(format!(
                "{n} views exceed the batch capacity {}",
                self.capacity
            )));
        }
        let mut uniforms = vec![0u8; (self.view_stride * n as u64) as usize];
        for (k, v) in views.iter().enumerate() {
            let at = k * self.view_stride as usize;
            uniforms[at..at + std::mem::size_of::<ViewUniform>()]
                .copy_from_slice(bytemuck::bytes_of(&v.uniform));
        }
        self.gpu.queue.write_buffer(&self.view_buf, 0, &uniforms);

        // Each view's visible triangles, mesh by mesh, in one index buffer.
        let passes = [
            (&self.pipes.opaque, &draw.opaque),
            (&self.pipes.sky, &draw.sky),
            (&self.pipes.glass, &draw.glass),
        ];
        let mut runs: Vec<Vec<Vec<(u32, u32)>>> = Vec::new();
        self.gathered.clear();
        let mut order = Vec::new();
        for (_, meshes) in &passes {
            let mut per_mesh = Vec::new();
            for mesh in meshes.iter() {
                let mut per_view = Vec::with_capacity(views.len());
                for v in views {
                    let start = self.gathered.len() as u32;
                    mesh.gather(v, &mut order, &mut self.gathered);
                    per_view.push((start, self.gathered.len() as u32 - start));
                }
                per_mesh.push(per_view);
            }
            runs.push(per_mesh);
        }
        self.last_triangles = self.gathered.len() as u64 / 3;
        if self.gathered.is_empty() {
            self.gathered.extend_from_slice(&[0, 0, 0]);
        }
        let needed = (self.gathered.len() * 4) as u64;
        if self.index_buf.as_ref().is_none_or(|b| b.size() < needed) {
            self.index_buf = Some(self.gpu.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("gathered indices"),
                size: needed.next_power_of_two(),
                usage: wgpu::BufferUsages::INDEX | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }));
        }
        let atlas = &self.atlas;
        let Some(index_buf) = self.index_buf.as_ref() else {
            return Err(CameraError::Render("no index buffer".into()));
        };
        self.gpu
            .queue
            .write_buffer(index_buf, 0, bytemuck::cast_slice(&self.gathered));
        let mut enc = self.gpu.device.create_command_encoder(&Default::default());
        for (k, layer) in atlas.layers.iter().take(views.len()).enumerate() {
            let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("view"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: layer,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &atlas.depth_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_index_buffer(index_buf.slice(..), wgpu::IndexFormat::Uint32);
            pass.set_bind_group(0, &self.bind, &[(k as u64 * self.view_stride) as u32]);
            for ((pipeline, meshes), per_mesh) in passes.iter().zip(&runs) {
                let mut bound = false;
                for (mesh, per_view) in meshes.iter().zip(per_mesh) {
                    let (start, count) = per_view[k];
                    if count == 0 {
                        continue;
                    }
                    if !bound {
                        pass.set_pipeline(pipeline);
                        bound = true;
                    }
                    pass.set_vertex_buffer(0, mesh.vertices.slice(..));
                    pass.draw_indexed(start..start + count, 0, 0..1);
                }
            }
        }
        let out = atlas.read(&self.gpu, &self.pipes, enc, n, self.filter_threads)?;
        self.check()?;
        Ok(out)
    }
}
