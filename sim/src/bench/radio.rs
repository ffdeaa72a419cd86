//! RSSI readings once a point's geometry is cached: rounds of scans at every survey point, the
//! survey's and the test days' work on the radio side.

use crate::radio::{Links, Person, RadioError, RadioSeeds, RadioSim, WifiCard};
use crate::{Scene, World};
use std::hint::black_box;

/// Scans per point and round: a query's M = 10.
pub const SCANS_PER_ROUND: usize = 10;

/// Survey time of the first round's first scan, in seconds since the epoch (day 0, 10:00).
const FIRST_SCAN_S: f64 = 36_000.0;

/// Seconds between the first scans of two consecutive points.
const POINT_SPACING_S: f64 = 10.0;

/// Heading of the robot while it scans, in radians.
const HEADING_RAD: f32 = 0.5;

/// The radio of a scene on day 0 through the default card, as the benchmark reads it.
pub struct RadioBench {
    /// The card the readings are made with.
    pub card: WifiCard,
    /// The radio model.
    pub sim: RadioSim,
}

impl RadioBench {
    /// The radio of `scene` (whose solids `world` holds) with the default seeds and card.
    pub fn new(scene: &Scene, world: &World) -> Result<RadioBench, RadioError> {
        let card = WifiCard::default();
        let sim = RadioSim::new(scene, world, &card, RadioSeeds::default(), 0)?;
        Ok(RadioBench { card, sim })
    }

    /// Every link's geometry at each of `points` (antenna at the card's height): the cache
    /// the scans read.
    pub fn links(&self, world: &World, points: &[[f32; 2]]) -> Vec<Links> {
        points
            .iter()
            .map(|p| {
                self.sim
                    .links_at(world, [p[0], p[1], self.card.antenna_height_m])
            })
            .collect()
    }

    /// Share of `links` whose ceiling stays below the card's sensitivity whatever the fading
    /// (the radio skips their fading), from 0 to 1.
    pub fn share_below_sensitivity(&self, links: &[Links]) -> f64 {
        let all: Vec<_> = links.iter().flat_map(|l| &l.links).collect();
        let below = all
            .iter()
            .filter(|l| l.ceiling_dbm + self.card.offset_db < self.card.sensitivity_dbm)
            .count();
        below as f64 / all.len().max(1) as f64
    }
}

/// `people` standing on a spiral of radius 2 m around `p` (deterministic, 1.3 rad apart).
pub fn crowd_around(p: [f32; 2], people: usize) -> Vec<Person> {
    (0..people)
        .map(|i| {
            let t = i as f32 * 1.3;
            Person::at([p[0] + 2.0 * t.cos(), p[1] + 2.0 * t.sin()])
        })
        .collect()
}

/// Rounds of [`SCANS_PER_ROUND`] scans at every cached point, each round later in time than
/// the last.
pub struct ScanRounds<'a> {
    sim: &'a RadioSim,
    links: &'a [Links],
    crowds: Vec<Vec<Person>>,
    out: Vec<i16>,
    rounds: u64,
}

impl<'a> ScanRounds<'a> {
    /// Rounds over `links` with `people` standing around each of `points` (the points the
    /// links were cached at, in the same order).
    pub fn new(
        bench: &'a RadioBench,
        links: &'a [Links],
        points: &[[f32; 2]],
        people: usize,
    ) -> ScanRounds<'a> {
        let k = bench.sim.logical_aps().len();
        ScanRounds {
            sim: &bench.sim,
            links,
            crowds: points.iter().map(|&p| crowd_around(p, people)).collect(),
            out: vec![0; SCANS_PER_ROUND * k],
            rounds: 0,
        }
    }

    /// Readings (one logical AP in one scan) in one round.
    pub fn readings_per_round(&self) -> u64 {
        (self.links.len() * self.out.len()) as u64
    }

    /// Runs the next round and returns the sum of its readings, in dBm (a checksum that keeps
    /// the work from being optimized away and shows two runs read the same).
    pub fn round(&mut self) -> i64 {
        let mut checksum = 0;
        for (i, l) in self.links.iter().enumerate() {
            let t0 = FIRST_SCAN_S
                + (self.rounds as usize * self.links.len() + i) as f64 * POINT_SPACING_S;
            self.sim.scan_series(
                l,
                t0,
                SCANS_PER_ROUND,
                HEADING_RAD,
                &self.crowds[i],
                &mut self.out,
            );
            checksum += black_box(&self.out).iter().map(|&v| v as i64).sum::<i64>();
        }
        self.rounds += 1;
        checksum
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_round_is_ten_scans_at_each_point_and_the_next_round_is_later() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../scenes/teaching-building.toml");
        let scene = Scene::load(&path).unwrap();
        let world = World::new(&scene);
        let bench = RadioBench::new(&scene, &world).unwrap();
        let points: Vec<[f32; 2]> = scene.survey_points().iter().map(|p| p.at).take(5).collect();
        let links = bench.links(&world, &points);
        let share = bench.share_below_sensitivity(&links);
        assert!((0.0..1.0).contains(&share), "{share}");
        let mut a = ScanRounds::new(&bench, &links, &points, 3);
        assert_eq!(a.readings_per_round(), 5 * 10 * 58);
        let (first, second) = (a.round(), a.round());
        assert_ne!(first, second, "the second round is later: other fading");
        let mut b = ScanRounds::new(&bench, &links, &points, 3);
        assert_eq!(b.round(), first);
        // Round 0 is the scans of each point 10 s after the last's, from 10:00 on day 0.
        let mut out = vec![0i16; 10 * 58];
        let mut direct = 0i64;
        for (i, l) in links.iter().enumerate() {
            let t0 = 36_000.0 + 10.0 * i as f64;
            let crowd = crowd_around(points[i], 3);
            bench.sim.scan_series(l, t0, 10, 0.5, &crowd, &mut out);
            direct += out.iter().map(|&v| v as i64).sum::<i64>();
        }
        assert_eq!(first, direct);
    }
}
