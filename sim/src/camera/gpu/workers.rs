//! Devices side by side: on lavapipe (Vulkan on the CPU) each wgpu device runs its vertex
//! work, setup and binning on one thread of its own and waits for its rasterizer threads in
//! between, so one device keeps only about 1.1 cores busy. Several devices, each fed from
//! its own thread with pieces of one call's views, keep them all busy. Each view is drawn
//! alone in its pass on whichever device, so the bytes are the same.

use super::renderer::{DrawList, GpuMesh, Renderer, ViewSetup};
use crate::camera::mesh::builder::{Mesh, Pass};
use crate::camera::CameraError;
use rand_chacha::ChaCha8Rng;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

/// Distance from the camera to a chunk's centre beyond which furniture is drawn without
/// its detail (legs, posts, handles), in metres: there they are under a pixel or two wide.
pub const DETAIL_M: f32 = 4.0;

/// One device with its pipelines, textures and the meshes uploaded to it.
pub struct Worker {
    /// The device and its render targets.
    pub renderer: Renderer,
    /// The building's meshes by pass (opaque, glass, backdrop).
    pub building: Vec<Option<GpuMesh>>,
    /// Furniture and posters: near (with detail) and far.
    pub movable: [Option<GpuMesh>; 2],
    /// The people of the current conditions.
    pub people: Option<GpuMesh>,
    /// Triangles drawn by this worker's share of the last call.
    pub triangles: u64,
}

impl Worker {
    /// A worker drawing with `renderer` the building `meshes`, the movables and people.
    pub fn new(
        renderer: Renderer,
        meshes: &[Mesh],
        movable: &(Mesh, Mesh),
        people: &Mesh,
    ) -> Worker {
        let building = meshes
            .iter()
            .enumerate()
            .map(|(i, m)| {
                GpuMesh::new(
                    &renderer.gpu,
                    m,
                    i != Pass::Sky as usize,
                    i != Pass::Glass as usize,
                )
            })
            .collect();
        let mut w = Worker {
            renderer,
            building,
            movable: [None, None],
            people: None,
            triangles: 0,
        };
        w.upload_movables(movable);
        w.upload_people(people);
        w
    }

    /// Uploads furniture and posters, `(near, far)`.
    pub fn upload_movables(&mut self, (near, far): &(Mesh, Mesh)) {
        let gpu = &self.renderer.gpu;
        self.movable = [
            GpuMesh::ranged(gpu, near, true, true, 0.0..DETAIL_M),
            GpuMesh::ranged(gpu, far, true, true, DETAIL_M..f32::INFINITY),
        ];
    }

    /// Uploads the people.
    pub fn upload_people(&mut self, people: &Mesh) {
        self.people = GpuMesh::new(&self.renderer.gpu, people, true, true);
    }

    /// Renders `views` (at most the batch capacity): RGB8, view after view.
    fn render(&mut self, views: &[ViewSetup]) -> Result<Vec<u8>, CameraError> {
        let mut list = DrawList {
            opaque: Vec::new(),
            sky: Vec::new(),
            glass: Vec::new(),
        };
        list.opaque.extend(self.building[0].as_ref());
        list.opaque.extend(self.movable.iter().flatten());
        list.opaque.extend(self.people.as_ref());
        list.glass.extend(self.building[1].as_ref());
        list.sky.extend(self.building[2].as_ref());
        let pixels = self.renderer.render(views, &list)?;
        self.triangles += self.renderer.last_triangles;
        Ok(pixels)
    }
}

/// One piece of a call: its views and where their pixels go.
type Piece<'a> = (&'a [ViewSetup], &'a mut [ChaCha8Rng], &'a mut [u8]);

/// Renders `views` into `out` (`per_view` bytes each) in pieces of at most `piece` views,
/// which the `workers` take in turn as they finish, the first on the calling thread; each
/// view's pixels then get `noise` with its generator from `rngs`.
pub fn render_pieces(
    workers: &mut [Worker],
    views: &[ViewSetup],
    rngs: &mut [ChaCha8Rng],
    out: &mut [u8],
    per_view: usize,
    piece: usize,
    noise: &(dyn Fn(&mut [u8], &mut ChaCha8Rng) + Sync),
) -> Result<(), CameraError> {
    let piece = piece.max(1);
    let pieces: Vec<Mutex<Option<Piece>>> = views
        .chunks(piece)
        .zip(rngs.chunks_mut(piece))
        .zip(out.chunks_mut(piece * per_view))
        .map(|((v, r), o)| Mutex::new(Some((v, r, o))))
        .collect();
    let next = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let first_error: Mutex<Option<CameraError>> = Mutex::new(None);
    let run = |w: &mut Worker| {
        w.triangles = 0;
        while !failed.load(Ordering::Relaxed) {
            let i = next.fetch_add(1, Ordering::Relaxed);
            let Some(slot) = pieces.get(i) else {
                break;
            };
            let taken = slot.lock().map(|mut s| s.take()).unwrap_or(None);
            let Some((v, r, o)) = taken else {
                continue;
            };
            match w.render(v) {
                Ok(pixels) => {
                    o.copy_from_slice(&pixels[..o.len()]);
                    for (img, rng) in o.chunks_mut(per_view).zip(r.iter_mut()) {
                        noise(img, rng);
                    }
                }
                Err(e) => {
                    failed.store(true, Ordering::Relaxed);
                    if let Ok(mut slot) = first_error.lock() {
                        slot.get_or_insert(e);
                    }
                }
            }
        }
    };
    let used = workers.len().min(pieces.len()).max(1);
    match workers[..used].split_first_mut() {
        None => {}
        Some((first, [])) => run(first),
        Some((first, rest)) => std::thread::scope(|scope| {
            let run = &run;
            for w in rest.iter_mut() {
                scope.spawn(move || run(w));
            }
            run(first);
        }),
    }
    for w in &mut workers[used..] {
        w.triangles = 0;
    }
    match first_error.into_inner() {
        Ok(Some(e)) => Err(e),
        Ok(None) => Ok(()),
        Err(_) => Err(CameraError::Render("a render thread panicked".into())),
    }
}
