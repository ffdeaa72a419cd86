//! The world: a scene's walls, door leaves, glazing and furniture as static rapier colliders,
//! and the geometric queries the radio, the camera and the robot ask of them.
//!
//! # Adding the robot (agent code)
//!
//! [`World::physics`] is a plain rapier [`PhysicsWorld`] with z up (gravity −z). Every static
//! solid is a collider of the fixed body [`World::building`]. A kinematic robot is added and
//! moved with rapier's own character controller:
//!
//! ```ignore
//! use rapier3d::prelude::*;
//! let body = world.physics.insert_body(
//!     RigidBodyBuilder::kinematic_position_based().translation(Vector::new(x, y, 0.0)));
//! // parry's cylinders stand along y: turn it upright (z) about x.
//! let shape = SharedShape::cylinder(0.55, 0.27);
//! let upright = Pose::new(Vector::new(0.0, 0.0, 0.55), Vector::new(FRAC_PI_2, 0.0, 0.0));
//! world.physics.insert_collider(
//!     ColliderBuilder::new(shape.clone()).position(upright), Some(body));
//! let controller = KinematicCharacterController { up: Vector::Z, ..Default::default() };
//! let filter = QueryFilter::only_fixed(); // the building, not the robot itself
//! let queries = world.physics.query_pipeline_with_filter(filter);
//! let moved = controller.move_shape(dt, &queries, &*shape, &pose, wanted, |_| {});
//! world.physics.bodies[body].set_next_kinematic_translation(..);
//! world.physics.step();
//! ```
//!
//! The radio's queries ([`World::segment_crossings`], [`World::line_of_sight`]) walk a parry
//! BVH of the building's solids alone (built once, binned SAH) with an exact slab test per
//! box and a chord test per cylinder, so a robot body changes nothing there; the footprint
//! test goes through rapier's query pipeline. The building is static: do not remove its
//! colliders (the solid table refers to them); a changed scene makes a new `World`.

mod checks;
mod flat_bvh;
mod solid;

pub use crate::scene::Element;
pub use solid::{Solid, SolidShape};

use crate::geometry::point_in_polygon;
use crate::scene::layout::wall_blocks;
use crate::scene::{Furniture, Material, Scene, SceneError, Shape};
use flat_bvh::{segment_hits_box, FlatBvh};
use parry3d::bounding_volume::Aabb;
use parry3d::partitioning::{Bvh, BvhBuildStrategy, TraversalAction};
use rapier3d::prelude::{
    ColliderBuilder, ColliderHandle, Cylinder, PhysicsWorld, Pose, QueryFilter, RigidBodyBuilder,
    RigidBodyHandle, Vector,
};
use std::f32::consts::FRAC_PI_2;
use std::path::Path;

/// Radius of the robot's footprint, in metres: the TIAGo base is 0.54 m across (PAL
/// Robotics, TIAGo datasheet).
pub const ROBOT_RADIUS_M: f32 = 0.27;
/// Height of the robot's body for footprint tests, in metres (TIAGo with its torso lowered
/// is 1.10 m tall: PAL Robotics, TIAGo datasheet).
pub const ROBOT_BODY_HEIGHT_M: f32 = 1.10;
/// Clearance under the robot's footprint test, in metres: the floor itself is not an obstacle.
const FOOTPRINT_CLEARANCE_M: f32 = 0.02;
/// How many positions `sample_free_position` tries before it gives up.
const SAMPLE_TRIES: usize = 100_000;
/// Candidate leaves a segment query collects before testing them exactly.
const LEAF_BATCH: usize = 64;

/// One solid crossed by a segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    /// What was crossed.
    pub part: Element,
    /// Index into [`World::solids`].
    pub solid: usize,
    /// Index into [`World::materials`].
    pub material: usize,
    /// Distance from the segment's start to where it enters the solid, in metres (0 when it
    /// starts inside).
    pub entry_m: f32,
    /// Length of the segment inside the solid, in metres.
    pub length_m: f32,
    /// The solid's own thickness, in metres (see [`Solid::thickness_m`]).
    pub thickness_m: f32,
}

/// A scene's floor as static rapier colliders, with its solid and material tables.
pub struct World {
    /// The rapier state (bodies, colliders, broad phase, pipelines), z up: add the robot here.
    pub physics: PhysicsWorld,
    /// The fixed body every static collider of the building hangs on.
    pub building: RigidBodyHandle,
    materials: Vec<(String, Material)>,
    solids: Vec<Solid>,
    colliders: Vec<ColliderHandle>,
    /// Collider index → solid index, or `u32::MAX` for other colliders.
    solid_of_leaf: Vec<u32>,
    /// A parry BVH over the solids' exact bounds (leaf = solid index), built once with the
    /// binned SAH strategy: the radio's segment queries walk it.
    solid_bvh: Bvh,
    /// The same tree flattened for a callback-free walk; `None` for a degenerate (too deep)
    /// tree, which is then walked through parry.
    flat_bvh: Option<FlatBvh>,
    outline: Vec<[f32; 2]>,
    bounds: ([f32; 2], [f32; 2]),
}

impl World {
    /// Builds the world of a validated scene: every wall block, door leaf, glazing and copy of
    /// a piece of furniture becomes a static collider. Checks nothing: the world of a scene
    /// read from a file is built by [`World::checked`].
    pub fn new(scene: &Scene) -> World {
        let materials: Vec<(String, Material)> = scene
            .materials
            .iter()
            .map(|(k, m)| (k.clone(), m.clone()))
            .collect();
        let mut solids = wall_solids(scene, &materials);
        solids.extend(furniture_solids(scene, &materials));
        let (physics, building, colliders) = static_colliders(&solids);
        let solid_of_leaf = leaf_table(&colliders);
        let solid_bvh = solid_bvh(&solids);
        let flat_bvh = FlatBvh::from_parry(&solid_bvh);
        World {
            physics,
            flat_bvh,
            solid_bvh,
            building,
            materials,
            solids,
            colliders,
            solid_of_leaf,
            outline: scene.outline.clone(),
            bounds: scene.bounds(),
        }
    }

    /// Builds the world of `scene`, read from `path` and accepted by [`Scene::parse`], and
    /// checks what only the world can tell: the robot fits at every survey point, no two
    /// points are one place, every AP hangs free of walls and furniture. The first problem is
    /// one sentence naming `path` and the field.
    pub fn checked(scene: &Scene, path: &Path) -> Result<World, SceneError> {
        let world = World::new(scene);
        checks::check_scene(&world, scene, path)?;
        Ok(world)
    }

    /// The checks of [`Scene::parse`] and [`World::checked`] that a change of the access
    /// points alone can fail, on a scene whose walls and furniture are this world's: each
    /// AP's fields ([`Scene::check_access_points`]) and that it hangs free of every solid.
    pub fn check_access_points(&self, scene: &Scene, path: &Path) -> Result<(), SceneError> {
        scene.check_access_points(path)?;
        checks::aps_hang_free(self, scene, path)
    }

    /// Reads a scene file and builds its world, with every check of [`Scene::load`] and
    /// [`World::checked`].
    pub fn load(path: &Path) -> Result<(Scene, World), SceneError> {
        let scene = Scene::load(path)?;
        let world = World::checked(&scene, path)?;
        Ok((scene, world))
    }

    /// The material table, in the scene's (alphabetical) order: index = [`Crossing::material`].
    pub fn materials(&self) -> &[(String, Material)] {
        &self.materials
    }

    /// Every static solid: wall blocks first (in `layout::wall_blocks` order), then furniture.
    pub fn solids(&self) -> &[Solid] {
        &self.solids
    }

    /// The rapier collider of solid `i`.
    pub fn collider(&self, solid: usize) -> ColliderHandle {
        self.colliders[solid]
    }

    /// The solid a collider stands for, if it is one of the building's.
    pub fn solid_of(&self, collider: ColliderHandle) -> Option<usize> {
        let s = *self
            .solid_of_leaf
            .get(collider.into_raw_parts().0 as usize)?;
        (s != u32::MAX && self.colliders[s as usize] == collider).then_some(s as usize)
    }

    /// Everything the 3-D segment a→b (metres) crosses, sorted by entry distance from `a`
    /// (ties by solid index). `out` is cleared first. A zero-length segment crosses nothing.
    pub fn segment_crossings(&self, a: [f32; 3], b: [f32; 3], out: &mut Vec<Crossing>) {
        out.clear();
        let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        if len.is_nan() || len <= 0.0 {
            return;
        }
        self.walk_segment(a, d, |s, t0, t1| {
            out.push(Crossing {
                part: s.0.element,
                solid: s.1,
                material: s.0.material,
                entry_m: t0 * len,
                length_m: (t1 - t0) * len,
                thickness_m: s.0.thickness_m,
            });
            false
        });
        out.sort_unstable_by(|x, y| x.entry_m.total_cmp(&y.entry_m).then(x.solid.cmp(&y.solid)));
    }

    /// Whether the segment a→b (metres) crosses no solid at all (glass and open door leaves
    /// included).
    pub fn line_of_sight(&self, a: [f32; 3], b: [f32; 3]) -> bool {
        let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let mut clear = true;
        self.walk_segment(a, d, |_, _, _| {
            clear = false;
            true
        });
        clear
    }

    /// Walks the broad phase's BVH along `a + t·d`, `t` in [0, 1], calling `hit` with each
    /// solid the segment enters and its `(t0, t1)`; `hit` returns true to stop.
    ///
    /// The traversal only collects candidate leaves (a small closure the compiler inlines
    /// into parry's loop); the exact tests run on the batch afterwards.
    #[inline]
    fn walk_segment(
        &self,
        a: [f32; 3],
        d: [f32; 3],
        mut hit: impl FnMut((&Solid, usize), f32, f32) -> bool,
    ) {
        // A zero component would make 0·∞ = NaN in the slab test: a huge finite inverse
        // gives the same answer without NaN.
        let inv = d.map(|v| {
            if v.abs() > 1e-20 {
                1.0 / v
            } else {
                1e30f32.copysign(v)
            }
        });
        if let Some(flat) = &self.flat_bvh {
            flat.walk_segment(a, inv, |leaf| {
                let i = leaf as usize;
                match self.solids.get(i) {
                    Some(solid) => match solid.shape.clip_segment(a, d) {
                        Some((t0, t1)) => hit((solid, i), t0, t1),
                        None => false,
                    },
                    None => false,
                }
            });
            return;
        }
        let bvh = &self.solid_bvh;
        let mut batch = [0u32; LEAF_BATCH];
        let mut n = 0usize;
        let mut stop = false;
        bvh.traverse(|node| {
            let (lo, hi) = (node.mins(), node.maxs());
            if !segment_hits_box(a, inv, [lo.x, lo.y, lo.z], [hi.x, hi.y, hi.z]) {
                return TraversalAction::Prune;
            }
            if let Some(leaf) = node.leaf_data() {
                if n == LEAF_BATCH {
                    n = 0;
                    if self.test_leaves(a, d, &batch, &mut hit) {
                        stop = true;
                        return TraversalAction::EarlyExit;
                    }
                }
                batch[n] = leaf;
                n += 1;
            }
            TraversalAction::Continue
        });
        if !stop {
            self.test_leaves(a, d, &batch[..n], &mut hit);
        }
    }

    /// The exact test of a batch of candidate solids against `a + t·d`; true when `hit`
    /// asked to stop. Kept out of line so that the traversal's node test stays small.
    #[inline(never)]
    fn test_leaves(
        &self,
        a: [f32; 3],
        d: [f32; 3],
        batch: &[u32],
        hit: &mut impl FnMut((&Solid, usize), f32, f32) -> bool,
    ) -> bool {
        for &leaf in batch {
            if let Some(solid) = self.solids.get(leaf as usize) {
                if let Some((t0, t1)) = solid.shape.clip_segment(a, d) {
                    if hit((solid, leaf as usize), t0, t1) {
                        return true;
                    }
                }
            }
        }
        false
    }

    /// The solids that a robot disc of `radius_m` centred at `p` (metres) would touch, from
    /// the floor to [`ROBOT_BODY_HEIGHT_M`], through rapier's shape intersection query.
    pub fn footprint_hits(&self, p: [f32; 2], radius_m: f32) -> Vec<usize> {
        let half = 0.5 * (ROBOT_BODY_HEIGHT_M - FOOTPRINT_CLEARANCE_M);
        let disc = Cylinder::new(half, radius_m);
        let pose = Pose::new(
            Vector::new(p[0], p[1], FOOTPRINT_CLEARANCE_M + half),
            Vector::new(FRAC_PI_2, 0.0, 0.0),
        );
        let queries = self
            .physics
            .query_pipeline_with_filter(QueryFilter::only_fixed());
        let mut hits: Vec<usize> = queries
            .intersect_shape(pose, &disc)
            .filter_map(|(h, _)| self.solid_of(h))
            .collect();
        hits.sort_unstable();
        hits
    }

    /// Whether a robot disc of `radius_m` (the TIAGo-like base: 0.27 m) fits at `p`: its
    /// centre inside the outline and nothing solid in the way.
    pub fn footprint_fits(&self, p: [f32; 2], radius_m: f32) -> bool {
        point_in_polygon(p, &self.outline) && self.footprint_hits(p, radius_m).is_empty()
    }

    /// A position drawn uniformly from where the robot disc fits, by rejection from the
    /// outline's bounding box; `None` when 100 000 draws found no room.
    pub fn sample_free_position(
        &self,
        rng: &mut impl rand::Rng,
        radius_m: f32,
    ) -> Option<[f32; 2]> {
        let (lo, hi) = self.bounds;
        for _ in 0..SAMPLE_TRIES {
            let p = [
                lo[0] + rng.random::<f32>() * (hi[0] - lo[0]),
                lo[1] + rng.random::<f32>() * (hi[1] - lo[1]),
            ];
            if self.footprint_fits(p, radius_m) {
                return Some(p);
            }
        }
        None
    }
}

/// The index of material `key` in the world's material table.
fn material_index(materials: &[(String, Material)], key: &str) -> Option<usize> {
    materials.iter().position(|(k, _)| k == key)
}

/// The solids of the wall blocks (walls, door leaves, glazing), in `layout::wall_blocks`
/// order; a block of unknown material or of no length is left out.
fn wall_solids(scene: &Scene, materials: &[(String, Material)]) -> Vec<Solid> {
    let mut solids = Vec::new();
    for block in wall_blocks(scene) {
        let Some(material) = material_index(materials, &block.material) else {
            continue;
        };
        let (dx, dy) = (block.b[0] - block.a[0], block.b[1] - block.a[1]);
        let len = (dx * dx + dy * dy).sqrt();
        if len.is_nan() || len <= 0.0 {
            continue;
        }
        solids.push(Solid {
            element: Element::Block(block.part),
            material,
            thickness_m: block.thickness_m,
            shape: SolidShape::Box {
                centre_m: [
                    0.5 * (block.a[0] + block.b[0]),
                    0.5 * (block.a[1] + block.b[1]),
                    0.5 * (block.z0_m + block.z1_m),
                ],
                half_m: [
                    0.5 * len,
                    0.5 * block.thickness_m,
                    0.5 * (block.z1_m - block.z0_m),
                ],
                cos_yaw: dx / len,
                sin_yaw: dy / len,
            },
        });
    }
    solids
}

/// The solids of the furniture, entry by entry, copy by copy.
fn furniture_solids(scene: &Scene, materials: &[(String, Material)]) -> Vec<Solid> {
    let mut solids = Vec::new();
    for (fi, f) in scene.furniture.iter().enumerate() {
        let (Some(geometry), Some(material)) =
            (f.geometry(), material_index(materials, &f.material))
        else {
            continue;
        };
        for (copy, c) in f.centres().into_iter().enumerate() {
            let (shape, thickness_m) = piece_shape(f, geometry, c);
            solids.push(Solid {
                element: Element::Furniture {
                    furniture: fi,
                    copy,
                },
                material,
                thickness_m,
                shape,
            });
        }
    }
    solids
}

/// The shape of one copy of piece `f` centred at `c`, and its thickness in metres (the
/// box's smaller side, the cylinder's diameter).
fn piece_shape(f: &Furniture, geometry: Shape, c: [f32; 2]) -> (SolidShape, f32) {
    let yaw = f.yaw_deg.to_radians();
    match geometry {
        Shape::Box { size_m } => (
            SolidShape::Box {
                centre_m: [c[0], c[1], f.elevation_m + 0.5 * size_m[2]],
                half_m: [0.5 * size_m[0], 0.5 * size_m[1], 0.5 * size_m[2]],
                cos_yaw: yaw.cos(),
                sin_yaw: yaw.sin(),
            },
            size_m[0].min(size_m[1]),
        ),
        Shape::Cylinder { radius_m, height_m } => (
            SolidShape::Cylinder {
                centre_m: c,
                radius_m,
                z0_m: f.elevation_m,
                z1_m: f.elevation_m + height_m,
            },
            2.0 * radius_m,
        ),
    }
}

/// A rapier world (z up) with `solids` as colliders of one fixed body, solid `i`'s collider
/// carrying `i` as user data, after one collision pass (which fills the broad phase's BVH
/// that every query walks).
fn static_colliders(solids: &[Solid]) -> (PhysicsWorld, RigidBodyHandle, Vec<ColliderHandle>) {
    let mut physics = PhysicsWorld::new();
    physics.gravity = Vector::new(0.0, 0.0, -9.81);
    let building = physics.insert_body(RigidBodyBuilder::fixed());
    let mut colliders = Vec::with_capacity(solids.len());
    for (i, s) in solids.iter().enumerate() {
        let builder = collider_of(&s.shape);
        colliders.push(physics.insert_collider(builder.user_data(i as u128), Some(building)));
    }
    physics.detect_collisions(&(), &());
    (physics, building, colliders)
}

/// The rapier collider of a solid's shape, placed in the world (parry's cylinders stand along
/// y: turned upright about x).
fn collider_of(shape: &SolidShape) -> ColliderBuilder {
    match *shape {
        SolidShape::Box {
            centre_m: c,
            half_m: h,
            cos_yaw,
            sin_yaw,
        } => ColliderBuilder::cuboid(h[0], h[1], h[2]).position(Pose::new(
            Vector::new(c[0], c[1], c[2]),
            Vector::new(0.0, 0.0, sin_yaw.atan2(cos_yaw)),
        )),
        SolidShape::Cylinder {
            centre_m: c,
            radius_m,
            z0_m,
            z1_m,
        } => ColliderBuilder::cylinder(0.5 * (z1_m - z0_m), radius_m).position(Pose::new(
            Vector::new(c[0], c[1], 0.5 * (z0_m + z1_m)),
            Vector::new(FRAC_PI_2, 0.0, 0.0),
        )),
    }
}

/// Collider index → solid index (`u32::MAX` for a collider that is no solid's).
fn leaf_table(colliders: &[ColliderHandle]) -> Vec<u32> {
    let mut solid_of_leaf = Vec::new();
    for (i, h) in colliders.iter().enumerate() {
        let leaf = h.into_raw_parts().0 as usize;
        if solid_of_leaf.len() <= leaf {
            solid_of_leaf.resize(leaf + 1, u32::MAX);
        }
        solid_of_leaf[leaf] = i as u32;
    }
    solid_of_leaf
}

/// A parry BVH over the solids' exact bounds (leaf = solid index), binned SAH.
fn solid_bvh(solids: &[Solid]) -> Bvh {
    Bvh::from_iter(
        BvhBuildStrategy::Binned,
        solids.iter().enumerate().map(|(i, s)| {
            let (lo, hi) = s.shape.aabb();
            (
                i,
                Aabb::new(
                    Vector::new(lo[0], lo[1], lo[2]),
                    Vector::new(hi[0], hi[1], hi[2]),
                ),
            )
        }),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn the_fallback_walk_through_parry_answers_like_the_flat_walk() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../scenes/teaching-building.toml");
        let scene = Scene::load(&path).unwrap();
        let mut world = World::new(&scene);
        assert!(
            world.flat_bvh.is_some(),
            "the default scene's tree is flattened"
        );
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let segments: Vec<([f32; 3], [f32; 3])> = (0..500)
            .map(|_| {
                let mut p = || {
                    [
                        rng.random_range(-1.0..61.0),
                        rng.random_range(-1.0..31.0),
                        rng.random_range(0.1..2.9),
                    ]
                };
                (p(), p())
            })
            .collect();
        let answers = |w: &World| -> Vec<(Vec<Crossing>, bool)> {
            segments
                .iter()
                .map(|&(a, b)| {
                    let mut out = Vec::new();
                    w.segment_crossings(a, b, &mut out);
                    (out, w.line_of_sight(a, b))
                })
                .collect()
        };
        let flat = answers(&world);
        world.flat_bvh = None;
        let parry = answers(&world);
        assert_eq!(flat, parry);
        assert!(flat.iter().map(|(c, _)| c.len()).sum::<usize>() > 1000);
    }
}
