//! Triangle meshes on the CPU: the vertex the shaders read, a builder that subdivides
//! surfaces so baked lighting can vary across them, and spatial chunks for culling.

use crate::camera::lighting::LightField;
use crate::camera::math::{add, cross, normalize, scale, sub, Vec3};
use bytemuck::{Pod, Zeroable};

/// Side of a culling chunk on the floor, in metres.
pub const CHUNK_M: f32 = 2.0;
/// How far a triangle's reference point is moved along its normal before its chunk is
/// looked up, in metres: a wall face belongs to the chunk of the room it faces.
const CHUNK_PROBE_M: f32 = 0.2;
/// Largest irradiance a vertex stores (its bytes span 0 to this).
pub const IRRADIANCE_MAX: f32 = 2.0;
/// Largest emission a vertex stores.
pub const EMISSION_MAX: f32 = 4.0;

/// One vertex: position, texture coordinate, layer, and irradiance baked per light source
/// (ceiling lights and daylight, each premultiplied by the surface's tint).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct Vertex {
    /// Position in world metres.
    pub pos: [f32; 3],
    /// Texture coordinate (tiles; for glass, the surface normal's x and y).
    pub uv: [f32; 2],
    /// Texture array layer (bit 16 set: exterior glass).
    pub layer: u32,
    /// Irradiance from the ceiling lights (rgb, 0–[`IRRADIANCE_MAX`]) and emission while
    /// the lights are on (a, 0–[`EMISSION_MAX`]).
    pub art: [u8; 4],
    /// Irradiance from daylight (rgb) and emission at all times (a).
    pub day: [u8; 4],
}

/// Flag in [`Vertex::layer`] marking exterior glass.
pub const EXTERIOR_GLASS: u32 = 1 << 16;

/// Which pipeline draws a triangle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pass {
    /// Opaque, textured, lit.
    Opaque,
    /// Glass: drawn over part of the pixels (dithered transparency), reflective at night.
    Glass,
    /// The outdoor backdrop, shaded from the view direction.
    Sky,
}

/// How a surface looks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Look {
    /// Texture array layer (with flags).
    pub layer: u32,
    /// Albedo tint multiplying the texture, linear RGB.
    pub tint: [f32; 3],
    /// Emission while the ceiling lights are on (light panels).
    pub emit_with_lights: f32,
    /// Emission at all times (exit signs, vending machines).
    pub emit_always: f32,
}

impl Look {
    /// A plain textured look of `layer`.
    pub fn layer(layer: u32) -> Look {
        Look {
            layer,
            tint: [1.0; 3],
            emit_with_lights: 0.0,
            emit_always: 0.0,
        }
    }

    /// The same look tinted by `tint`.
    pub fn tinted(self, tint: [f32; 3]) -> Look {
        Look { tint, ..self }
    }
}

/// A triangle mesh with its index buffer sorted by chunk.
#[derive(Debug, Clone, Default)]
pub struct Mesh {
    /// Vertices.
    pub vertices: Vec<Vertex>,
    /// Indices, three per triangle, grouped by chunk.
    pub indices: Vec<u32>,
    /// The chunks, in index order.
    pub chunks: Vec<Chunk>,
}

/// The square grid of culling chunks over a floor, one chunk of margin all round.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChunkGrid {
    /// Corner of chunk (0, 0), metres.
    pub origin: [f32; 2],
    /// Chunks along x.
    pub cols: u32,
    /// Chunks along y.
    pub rows: u32,
    /// Side of a chunk, metres.
    pub size_m: f32,
}

impl ChunkGrid {
    /// The grid over the box `lo`–`hi` (metres), its lines on multiples of [`CHUNK_M`].
    pub fn new(lo: [f32; 2], hi: [f32; 2]) -> ChunkGrid {
        let origin = [
            (lo[0] / CHUNK_M).floor() * CHUNK_M - CHUNK_M,
            (lo[1] / CHUNK_M).floor() * CHUNK_M - CHUNK_M,
        ];
        let n = |a: f32, b: f32| ((b - a) / CHUNK_M).ceil().max(1.0) as u32 + 1;
        ChunkGrid {
            origin,
            cols: n(origin[0], hi[0]),
            rows: n(origin[1], hi[1]),
            size_m: CHUNK_M,
        }
    }

    /// Number of chunks.
    #[allow(clippy::len_without_is_empty)]
    pub fn len(&self) -> usize {
        (self.cols * self.rows) as usize
    }

    /// Column and row of the chunk containing `p`, clamped to the grid.
    pub fn cell_of(&self, p: [f32; 2]) -> (u32, u32) {
        let c = ((p[0] - self.origin[0]) / self.size_m)
            .floor()
            .clamp(0.0, (self.cols - 1) as f32);
        let r = ((p[1] - self.origin[1]) / self.size_m)
            .floor()
            .clamp(0.0, (self.rows - 1) as f32);
        (c as u32, r as u32)
    }

    /// Centre of chunk `id`, metres.
    pub fn centre(&self, id: u32) -> [f32; 2] {
        let (c, r) = (id % self.cols, id / self.cols);
        [
            self.origin[0] + (c as f32 + 0.5) * self.size_m,
            self.origin[1] + (r as f32 + 0.5) * self.size_m,
        ]
    }

    /// Id of the chunk containing `p`.
    pub fn id_of(&self, p: [f32; 2]) -> u32 {
        let (c, r) = self.cell_of(p);
        r * self.cols + c
    }
}

/// A run of triangles in one chunk of the floor, with its bounding box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Chunk {
    /// The chunk's id in its [`ChunkGrid`].
    pub id: u32,
    /// Centre of the chunk's square, metres (where level of detail is decided).
    pub centre: [f32; 2],
    /// First index.
    pub first: u32,
    /// Number of indices.
    pub count: u32,
    /// Lower corner of the bounding box, metres.
    pub lo: Vec3,
    /// Upper corner of the bounding box, metres.
    pub hi: Vec3,
}

impl Mesh {
    /// Number of triangles.
    pub fn triangles(&self) -> usize {
        self.indices.len() / 3
    }
}

#[derive(Default)]
struct Part {
    vertices: Vec<Vertex>,
    tris: Vec<([u32; 3], u32)>,
}

impl Part {
    fn finish(mut self, grid: &ChunkGrid) -> Mesh {
        self.tris.sort_by_key(|t| t.1);
        let mut indices = Vec::with_capacity(self.tris.len() * 3);
        let mut chunks: Vec<Chunk> = Vec::new();
        let mut current = u32::MAX;
        for (tri, chunk) in &self.tris {
            if *chunk != current {
                current = *chunk;
                chunks.push(Chunk {
                    id: *chunk,
                    centre: grid.centre(*chunk),
                    first: indices.len() as u32,
                    count: 0,
                    lo: [f32::INFINITY; 3],
                    hi: [f32::NEG_INFINITY; 3],
                });
            }
            let c = chunks.last_mut().expect("a chunk was just pushed");
            for &i in tri {
                let p = self.vertices[i as usize].pos;
                for (k, v) in p.iter().enumerate() {
                    c.lo[k] = c.lo[k].min(*v);
                    c.hi[k] = c.hi[k].max(*v);
                }
            }
            c.count += 3;
            indices.extend_from_slice(tri);
        }
        Mesh {
            vertices: self.vertices,
            indices,
            chunks,
        }
    }
}

/// Encodes `v` in 0–`max` as a byte.
fn byte(v: f32, max: f32) -> u8 {
    (v / max * 255.0).round().clamp(0.0, 255.0) as u8
}

/// Builds the meshes of the three passes, lighting each vertex from a [`LightField`].
pub struct MeshBuilder<'a> {
    light: &'a LightField,
    grid: ChunkGrid,
    eye_z_m: f32,
    detail: bool,
    parts: [Part; 4],
}

impl<'a> MeshBuilder<'a> {
    /// A builder lighting from `light`, chunking on `grid`, for a camera at `eye_z_m` above
    /// the floor: horizontal faces that can never face it (the undersides of things below
    /// it, the tops of things above it) are left out.
    pub fn new(light: &'a LightField, grid: ChunkGrid, eye_z_m: f32) -> MeshBuilder<'a> {
        MeshBuilder {
            light,
            grid,
            eye_z_m,
            detail: false,
            parts: Default::default(),
        }
    }

    /// Marks what is added from now on as detail (legs, handles): drawn near the camera only,
    /// left out of the coarse copy of the opaque mesh used farther away.
    pub fn set_detail(&mut self, detail: bool) {
        self.detail = detail;
    }

    /// Copies the opaque vertices and triangles added since `(v0, t0)` into the coarse part.
    fn mirror(&mut self, pass: Pass, v0: usize, t0: usize) {
        if pass != Pass::Opaque || self.detail {
            return;
        }
        let [opaque, _, _, coarse] = &mut self.parts;
        let offset = coarse.vertices.len() as u32 - v0 as u32;
        coarse.vertices.extend_from_slice(&opaque.vertices[v0..]);
        coarse.tris.extend(
            opaque.tris[t0..]
                .iter()
                .map(|(t, c)| (t.map(|i| i + offset), *c)),
        );
    }

    fn chunk_of(&self, p: Vec3, n: Vec3) -> u32 {
        self.grid
            .id_of([p[0] + n[0] * CHUNK_PROBE_M, p[1] + n[1] * CHUNK_PROBE_M])
    }

    /// Whether a face at height `z` with normal `n` can never face the camera.
    fn hidden(&self, z: f32, n: Vec3) -> bool {
        n[2].abs() > 0.999 && (self.eye_z_m - z) * n[2] <= 0.0
    }

    /// Adds the quad `c[0..4]` (counter-clockwise seen from its front), texture coordinates
    /// `uv` at its corners, split into cells no longer than `cell_m` each way.
    pub fn quad(&mut self, pass: Pass, c: [Vec3; 4], uv: [[f32; 2]; 4], look: &Look, cell_m: f32) {
        let e1 = sub(c[1], c[0]);
        let e2 = sub(c[3], c[0]);
        // The diagonals' cross product: defined even when one edge collapses (poles).
        let n = normalize(cross(sub(c[2], c[0]), sub(c[3], c[1])));
        let len = |v: Vec3| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        let us = self.cuts(c[0], e1, len(e1), cell_m, pass);
        let vs = self.cuts(c[0], e2, len(e2), cell_m, pass);
        let (nu, nv) = (us.len() - 1, vs.len() - 1);
        let centre = scale(add(add(c[0], c[1]), add(c[2], c[3])), 0.25);
        if pass != Pass::Sky && self.hidden(centre[2], n) {
            return;
        }
        let room = self.light.room_near(centre, n);
        let (v0, t0) = (
            self.parts[pass as usize].vertices.len(),
            self.parts[pass as usize].tris.len(),
        );
        let bilerp = |s: f32, t: f32| -> (Vec3, [f32; 2]) {
            let a = add(scale(c[0], 1.0 - s), scale(c[1], s));
            let b = add(scale(c[3], 1.0 - s), scale(c[2], s));
            let p = add(scale(a, 1.0 - t), scale(b, t));
            let ua = [
                uv[0][0] * (1.0 - s) + uv[1][0] * s,
                uv[0][1] * (1.0 - s) + uv[1][1] * s,
            ];
            let ub = [
                uv[3][0] * (1.0 - s) + uv[2][0] * s,
                uv[3][1] * (1.0 - s) + uv[2][1] * s,
            ];
            (
                p,
                [ua[0] * (1.0 - t) + ub[0] * t, ua[1] * (1.0 - t) + ub[1] * t],
            )
        };
        let base = self.parts[pass as usize].vertices.len() as u32;
        for &t in &vs {
            for &s in &us {
                let (p, t) = bilerp(s, t);
                let v = self.vertex(pass, p, n, t, look, room);
                self.parts[pass as usize].vertices.push(v);
            }
        }
        let row = nu as u32 + 1;
        for j in 0..nv as u32 {
            for i in 0..nu as u32 {
                let a = base + j * row + i;
                let tri1 = [a, a + 1, a + row + 1];
                let tri2 = [a, a + row + 1, a + row];
                for tri in [tri1, tri2] {
                    let chunk = self.chunk_of(self.centroid(pass, tri), n);
                    self.parts[pass as usize].tris.push((tri, chunk));
                }
            }
        }
        self.mirror(pass, v0, t0);
    }

    /// Where to cut an edge from `p` along `e` (length `len`): at most `cell_m` apart, and
    /// wherever it crosses a chunk boundary (so that no triangle straddles two chunks), as
    /// fractions of the edge from 0 to 1.
    fn cuts(&self, p: Vec3, e: Vec3, len: f32, cell_m: f32, pass: Pass) -> Vec<f32> {
        let mut knots = vec![0.0f32, 1.0];
        if pass != Pass::Sky {
            let g = &self.grid;
            for axis in 0..2 {
                if e[axis].abs() < 1e-6 {
                    continue;
                }
                let (a, b) = (p[axis], p[axis] + e[axis]);
                let (lo, hi) = (a.min(b), a.max(b));
                let mut k = ((lo - g.origin[axis]) / g.size_m).ceil();
                while g.origin[axis] + k * g.size_m < hi {
                    knots.push((g.origin[axis] + k * g.size_m - a) / e[axis]);
                    k += 1.0;
                }
            }
        }
        knots.sort_by(f32::total_cmp);
        knots.dedup_by(|x, y| (*x - *y).abs() * len < 1e-3);
        if let Some(last) = knots.last_mut() {
            *last = 1.0;
        }
        // Each span between chunk boundaries cut evenly into cells.
        let mut out = Vec::new();
        for w in knots.windows(2) {
            let n = (((w[1] - w[0]) * len / cell_m).ceil() as usize).clamp(1, 64);
            for i in 0..n {
                out.push(w[0] + (w[1] - w[0]) * i as f32 / n as f32);
            }
        }
        out.push(1.0);
        out
    }

    /// Adds a flat convex or concave polygon already cut into triangles (`tris` index
    /// `points`), all with normal `n`; texture coordinates from `uv_of`.
    pub fn triangles(
        &mut self,
        pass: Pass,
        points: &[Vec3],
        tris: &[[usize; 3]],
        n: Vec3,
        uv_of: impl Fn(Vec3) -> [f32; 2],
        look: &Look,
    ) {
        if points.is_empty() {
            return;
        }
        let centre = scale(
            points.iter().fold([0.0; 3], |a, &p| add(a, p)),
            1.0 / points.len() as f32,
        );
        let room = self.light.room_near(centre, n);
        let (v0, t0) = (
            self.parts[pass as usize].vertices.len(),
            self.parts[pass as usize].tris.len(),
        );
        let base = v0 as u32;
        for &p in points {
            let v = self.vertex(pass, p, n, uv_of(p), look, room);
            self.parts[pass as usize].vertices.push(v);
        }
        for t in tris {
            let tri = [base + t[0] as u32, base + t[1] as u32, base + t[2] as u32];
            let chunk = self.chunk_of(self.centroid(pass, tri), n);
            self.parts[pass as usize].tris.push((tri, chunk));
        }
        self.mirror(pass, v0, t0);
    }

    fn centroid(&self, pass: Pass, tri: [u32; 3]) -> Vec3 {
        let v = &self.parts[pass as usize].vertices;
        let s = add(
            add(v[tri[0] as usize].pos, v[tri[1] as usize].pos),
            v[tri[2] as usize].pos,
        );
        scale(s, 1.0 / 3.0)
    }

    fn vertex(
        &self,
        pass: Pass,
        p: Vec3,
        n: Vec3,
        uv: [f32; 2],
        look: &Look,
        room: Option<usize>,
    ) -> Vertex {
        let (art, day) = match pass {
            Pass::Sky => ([0.0; 3], [0.0; 3]),
            _ => self.light.irradiance(room, p, n),
        };
        let t = look.tint;
        let enc = |e: [f32; 3], emit: f32| {
            [
                byte(e[0] * t[0], IRRADIANCE_MAX),
                byte(e[1] * t[1], IRRADIANCE_MAX),
                byte(e[2] * t[2], IRRADIANCE_MAX),
                byte(emit, EMISSION_MAX),
            ]
        };
        let uv = if pass == Pass::Glass {
            [n[0], n[1]]
        } else {
            uv
        };
        Vertex {
            pos: p,
            uv,
            layer: look.layer,
            art: enc(art, look.emit_with_lights),
            day: enc(day, look.emit_always),
        }
    }

    /// The room a surface at `p` facing `n` lies in.
    pub fn room_near(&self, p: Vec3, n: Vec3) -> Option<usize> {
        self.light.room_near(p, n)
    }

    /// The finished meshes: opaque, glass, sky, and the opaque one without detail.
    pub fn finish(self) -> [Mesh; 4] {
        let g = self.grid;
        self.parts.map(|p| p.finish(&g))
    }
}
