//! Segment queries of the world: every logical AP to every survey point, the radio model's
//! inner loop.

use crate::world::Crossing;
use crate::{Scene, World};

/// Receiver (the robot's WiFi antenna) height above the floor for the benchmark, in metres.
pub const RECEIVER_HEIGHT_M: f32 = 1.0;

/// Segments one worker takes at a time when a sweep is spread over threads.
pub const SEGMENTS_PER_TASK: usize = 256;

/// One segment: AP antenna to receiver, both `[x, y, z]` in metres.
pub type Segment = ([f32; 3], [f32; 3]);

/// The segments of one sweep: each logical AP's antenna to each survey point at receiver
/// height, AP-major.
pub fn sweep_segments(scene: &Scene) -> Vec<Segment> {
    let points = scene.survey_points();
    let mut out = Vec::new();
    for ap in scene.logical_aps() {
        let phys = &scene.access_points[ap.physical];
        let a = [phys.at[0], phys.at[1], phys.height_m];
        for p in &points {
            out.push((a, [p.at[0], p.at[1], RECEIVER_HEIGHT_M]));
        }
    }
    out
}

/// Solid crossings along `segments`, queried one after another with one reused buffer: the
/// work of one task of a sweep (or a whole sweep on one thread).
pub fn crossings(world: &World, segments: &[Segment]) -> usize {
    let mut buf: Vec<Crossing> = Vec::with_capacity(32);
    let mut n = 0;
    for &(a, b) in segments {
        world.segment_crossings(a, b, &mut buf);
        n += buf.len();
    }
    n
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sweep_covers_every_logical_ap_and_survey_point_and_counts_every_crossing() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../scenes/teaching-building.toml");
        let scene = Scene::load(&path).unwrap();
        let world = World::new(&scene);
        let segments = sweep_segments(&scene);
        assert_eq!(segments.len(), 58 * scene.survey_points().len());
        // Segment 0: the first logical AP (AP-01 at 2.7 m) to survey point 0 at 1 m.
        let ap = &scene.access_points[0];
        let p = scene.survey_points()[0].at;
        assert_eq!(segments[0], ([ap.at[0], ap.at[1], 2.7], [p[0], p[1], 1.0]));
        let mut buf = Vec::new();
        let direct: usize = segments
            .iter()
            .map(|&(a, b)| {
                world.segment_crossings(a, b, &mut buf);
                buf.len()
            })
            .sum();
        assert_eq!(crossings(&world, &segments), direct);
        let by_task: usize = segments
            .chunks(SEGMENTS_PER_TASK)
            .map(|c| crossings(&world, c))
            .sum();
        assert_eq!(by_task, direct);
        assert!(direct > segments.len(), "{direct}");
    }
}
