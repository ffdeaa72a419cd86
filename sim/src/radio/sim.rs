//! The radio simulation of one scene on one day: per logical AP, the mean power at a receiver
//! point (geometry, computed once per point), and the card's readings at any time.
//!
//! `RSSI = P_tx − PL(d0) − 10·n·log10(d/d0) − Σ wall losses + shadowing (static + today's)
//! plus drift(t) + 10·log10(fading gain(t)) − people in the way − the robot's body`, then
//! quantized, dropped below the card's sensitivity or when the scan misses the AP.

use super::body::{BodySector, Person};
use super::card::WifiCard;
use super::drift::{DriftSpec, DriftTrack, DAY_S};
use super::fading::{effective_looks, rician_amplitudes, Fading};
use super::noise::{combine, fast_db, key_of, mix};
use super::params::{ParamError, RadioParams};
use super::path_loss::{
    band_index, distance_loss_db, reference_loss_db, wall_loss_db, MaterialLoss,
};
use super::shadowing::ShadowingField;
use crate::scene::{Band, LogicalAp, Scene};
use crate::world::{Crossing, World};
use std::fmt;
use wivi_dataset::DEFAULT_NOT_HEARD;

/// The seeds of a radio simulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RadioSeeds {
    /// The building's radio realization: shadowing (static and per day) and each AP's drift.
    /// Keep it across the days of one experiment, or the survey's fingerprints stop holding.
    pub environment: u64,
    /// The measurement noise: fast fading and missed scans.
    pub measurement: u64,
}

/// A radio simulation that cannot be built: a parameter out of range.
#[derive(Debug, Clone, PartialEq)]
pub enum RadioError {
    /// A field of the scene's `[radio]` table.
    Scene(ParamError),
    /// A field of the robot's WiFi card.
    Card(ParamError),
}

impl fmt::Display for RadioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RadioError::Scene(e) => write!(f, "radio.{e}"),
            RadioError::Card(e) => write!(f, "WiFi card: {e}"),
        }
    }
}

impl std::error::Error for RadioError {}

/// One logical AP as the simulation sees it.
#[derive(Debug, Clone)]
struct Transmitter {
    band: usize,
    physical: usize,
    radio: usize,
    at_m: [f32; 3],
    tx_dbm: f32,
    fading_key: u64,
    miss_key: u64,
}

/// The state of one link (logical AP → receiver point) that does not change with time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Link {
    /// Mean received power before fading, drift and bodies, in dBm.
    pub mean_dbm: f32,
    /// Whether the direct ray crosses no solid.
    pub line_of_sight: bool,
    /// Straight-line distance, in metres.
    pub distance_m: f32,
    /// Total loss of the elements the direct ray crosses, in dB.
    pub wall_loss_db: f32,
    /// Line-of-sight amplitude of the fading.
    los_amplitude: f32,
    /// Diffuse amplitude of the fading.
    diffuse_amplitude: f32,
    /// The highest power fading can bring, before drift and the card, in dBm: a link whose
    /// ceiling stays below the sensitivity is not heard whatever the fading, and skips it.
    pub ceiling_dbm: f32,
    /// Horizontal unit vector from the receiver towards the AP.
    to_ap: [f32; 2],
}

/// Every link at one receiver point, in logical-AP order (the geometry cached for a point).
#[derive(Debug, Clone, PartialEq)]
pub struct Links {
    /// The receiver's antenna `[x, y, z]`, in metres.
    pub rx_m: [f32; 3],
    /// One per logical AP of the scene, in [`Scene::logical_aps`] order.
    pub links: Vec<Link>,
}

/// What every link of one scan shares: the time and where the robot's body is.
struct Instant {
    /// Seconds since the epoch (day 0, 00:00).
    t_abs: f64,
    /// Unit vector from the antenna towards the body's centre.
    body_centre: [f32; 2],
}

/// The radio of one scene on one day, read through one robot's card.
pub struct RadioSim {
    params: RadioParams,
    card: WifiCard,
    day: u32,
    not_heard: i16,
    logical: Vec<LogicalAp>,
    transmitters: Vec<Transmitter>,
    materials: Vec<MaterialLoss>,
    shadowing: Vec<(ShadowingField, ShadowingField)>,
    drift: Vec<DriftTrack>,
    fading: Fading,
    steps_per_s: [f64; 2],
    reference_loss_db: [f32; 2],
    body_loss_db: [f32; 2],
    sector: BodySector,
    miss_threshold: u64,
}

impl RadioSim {
    /// The radio of `scene` (whose solids `world` holds) on day `day` of the experiment
    /// (0 = the first), read through `card`. The day picks the day's shadowing and where the
    /// drift is tabulated: scans from the day's start to [`super::drift::DRIFT_HORIZON_DAYS`] later
    /// (later ones hold the last drift value).
    pub fn new(
        scene: &Scene,
        world: &World,
        card: &WifiCard,
        seeds: RadioSeeds,
        day: u32,
    ) -> Result<RadioSim, RadioError> {
        let params = scene.radio.clone();
        params.check().map_err(RadioError::Scene)?;
        card.check().map_err(RadioError::Card)?;
        let logical = scene.logical_aps();

        let env = seeds.environment;
        let shadowing = scene
            .access_points
            .iter()
            .map(|ap| {
                // The field belongs to the AP's place: a moved AP sees other shadowing, a
                // replaced one (same place) the same.
                let place = combine(
                    key_of(&ap.id),
                    combine(
                        ((ap.at[0].to_bits() as u64) << 32) | ap.at[1].to_bits() as u64,
                        ap.height_m.to_bits() as u64,
                    ),
                );
                let fixed = combine(combine(env, key_of("shadowing")), place);
                let today = combine(combine(fixed, key_of("day")), day as u64);
                (
                    ShadowingField::new(
                        fixed,
                        params.shadowing_sigma_db,
                        params.shadowing_decorrelation_m,
                    ),
                    ShadowingField::new(
                        today,
                        params.shadowing_day_sigma_db,
                        params.shadowing_decorrelation_m,
                    ),
                )
            })
            .collect();

        // One radio per physical AP and band, keyed by its first BSSID on that band: a
        // replaced AP is new hardware with its own drift.
        let spec = DriftSpec {
            slow_sigma_db: params.drift_sigma_db,
            slow_tau_s: params.drift_time_constant_days as f64 * DAY_S,
            fast_sigma_db: params.drift_hourly_sigma_db,
            fast_tau_s: params.drift_hourly_time_constant_h as f64 * 3600.0,
        };
        let mut radios: Vec<(usize, usize)> = Vec::new();
        let mut drift = Vec::new();
        let mut transmitters = Vec::with_capacity(logical.len());
        for l in &logical {
            let ap = &scene.access_points[l.physical];
            let band = band_index(l.band);
            let radio = match radios.iter().position(|&r| r == (l.physical, band)) {
                Some(r) => r,
                None => {
                    let seed = combine(
                        combine(env, key_of("drift")),
                        combine(key_of(&ap.id), key_of(&l.bssid)),
                    );
                    drift.push(DriftTrack::new(seed, spec, day));
                    radios.push((l.physical, band));
                    radios.len() - 1
                }
            };
            let link_key = combine(key_of(&l.bssid), band as u64);
            transmitters.push(Transmitter {
                band,
                physical: l.physical,
                radio,
                at_m: [ap.at[0], ap.at[1], ap.height_m],
                tx_dbm: ap.tx_dbm(l.band),
                fading_key: combine(combine(seeds.measurement, key_of("fading")), link_key),
                miss_key: combine(combine(seeds.measurement, key_of("miss")), link_key),
            });
        }

        let tc = params.coherence_time_s as f64;
        let ratio = Band::Ghz5.centre_hz() / Band::Ghz2_4.centre_hz();
        let p = card.miss_probability as f64;
        Ok(RadioSim {
            fading: Fading::new(effective_looks(params.rms_delay_spread_ns)),
            steps_per_s: [Fading::steps_per_s(tc), Fading::steps_per_s(tc / ratio)],
            reference_loss_db: [
                reference_loss_db(Band::Ghz2_4.centre_hz()),
                reference_loss_db(Band::Ghz5.centre_hz()),
            ],
            body_loss_db: [params.body_loss_2g4_db, params.body_loss_5g_db],
            sector: BodySector {
                loss_db: card.body_loss_db,
                bearing_rad: card.body_bearing_deg.to_radians(),
                cos_half_width: (0.5 * card.body_sector_deg).to_radians().cos(),
            },
            miss_threshold: if p >= 1.0 {
                u64::MAX
            } else {
                (p * 18_446_744_073_709_551_616.0) as u64
            },
            materials: world
                .materials()
                .iter()
                .map(|(_, m)| MaterialLoss::of(m))
                .collect(),
            params,
            card: card.clone(),
            day,
            not_heard: DEFAULT_NOT_HEARD,
            logical,
            transmitters,
            shadowing,
            drift,
        })
    }

    /// Sets the value written for an AP not heard (the dataset's `not_heard`).
    pub fn with_not_heard(mut self, not_heard: i16) -> Self {
        self.not_heard = not_heard;
        self
    }

    /// The value written for an AP not heard.
    pub fn not_heard(&self) -> i16 {
        self.not_heard
    }

    /// The logical APs, in column order.
    pub fn logical_aps(&self) -> &[LogicalAp] {
        &self.logical
    }

    /// The card the readings go through.
    pub fn card(&self) -> &WifiCard {
        &self.card
    }

    /// The propagation parameters in use.
    pub fn params(&self) -> &RadioParams {
        &self.params
    }

    /// The day this simulation is for.
    pub fn day(&self) -> u32 {
        self.day
    }

    /// Number of frequency branches the fading sums (see [`super::fading`]).
    pub fn fading_branches(&self) -> usize {
        self.fading.branches()
    }

    /// The link from logical AP `index` to the antenna at `rx_m` (metres); `crossings` is
    /// scratch space.
    pub fn link(
        &self,
        world: &World,
        rx_m: [f32; 3],
        index: usize,
        crossings: &mut Vec<Crossing>,
    ) -> Link {
        let t = &self.transmitters[index];
        world.segment_crossings(t.at_m, rx_m, crossings);
        let d = [
            t.at_m[0] - rx_m[0],
            t.at_m[1] - rx_m[1],
            t.at_m[2] - rx_m[2],
        ];
        let distance_m = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let horizontal = (d[0] * d[0] + d[1] * d[1]).sqrt();
        let to_ap = if horizontal > 0.0 {
            [d[0] / horizontal, d[1] / horizontal]
        } else {
            [0.0, 0.0]
        };
        let walls = wall_loss_db(crossings, &self.materials, t.band);
        let (fixed, today) = &self.shadowing[t.physical];
        let p = [rx_m[0], rx_m[1]];
        let mean_dbm = t.tx_dbm
            - self.reference_loss_db[t.band]
            - distance_loss_db(self.params.path_loss_exponent, distance_m)
            - walls
            + fixed.at(p)
            + today.at(p);
        let line_of_sight = crossings.is_empty();
        let (s, a) = rician_amplitudes(line_of_sight.then_some(self.params.los_k_factor_db));
        Link {
            mean_dbm,
            line_of_sight,
            distance_m,
            wall_loss_db: walls,
            los_amplitude: s,
            diffuse_amplitude: a,
            // 0.01 dB above the bound: fast_db's own error is 1e-5 dB.
            ceiling_dbm: mean_dbm + self.fading.max_gain_db(s, a) + 0.01,
            to_ap,
        }
    }

    /// Every link to the antenna at `rx_m` (metres): the geometry of a point, to reuse for
    /// every scan taken there.
    pub fn links_at(&self, world: &World, rx_m: [f32; 3]) -> Links {
        let mut crossings = Vec::new();
        Links {
            rx_m,
            links: (0..self.transmitters.len())
                .map(|j| self.link(world, rx_m, j, &mut crossings))
                .collect(),
        }
    }

    /// The received power of every link at time `t_s` (seconds since the experiment's epoch,
    /// day 0 at 00:00, like a dataset record's `t_s`), with the robot facing `heading_rad` and
    /// `people` on the floor, in dBm, before the card (`out` holds one value per logical AP).
    pub fn power_dbm(
        &self,
        links: &Links,
        t_s: f64,
        heading_rad: f32,
        people: &[Person],
        out: &mut [f32],
    ) {
        let at = self.instant(t_s, heading_rad);
        for ((p, l), t) in out.iter_mut().zip(&links.links).zip(&self.transmitters) {
            let gain = self.fading.power(
                t.fading_key,
                self.steps_per_s[t.band],
                l.los_amplitude,
                l.diffuse_amplitude,
                at.t_abs,
            );
            let drift_db = self.drift[t.radio].at(at.t_abs);
            *p = self.received_dbm(l, t, &at, gain, drift_db, links.rx_m, people);
        }
    }

    /// What a scan at `t_s` (seconds since the epoch) facing `heading_rad` shares.
    #[inline(always)]
    fn instant(&self, t_s: f64, heading_rad: f32) -> Instant {
        Instant {
            t_abs: t_s.max(0.0),
            body_centre: self.sector.centre(heading_rad),
        }
    }

    /// The received power of link `l` from transmitter `t` at `at` with fading gain `gain`
    /// and drift `drift_db`, in dBm.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn received_dbm(
        &self,
        l: &Link,
        t: &Transmitter,
        at: &Instant,
        gain: f32,
        drift_db: f32,
        rx_m: [f32; 3],
        people: &[Person],
    ) -> f32 {
        let mut dbm = l.mean_dbm + drift_db + fast_db(gain);
        if self.sector.loss_db > 0.0 {
            dbm -= self.sector.loss_db(at.body_centre, l.to_ap);
        }
        for person in people {
            if person.blocks(t.at_m, rx_m) {
                dbm -= self.body_loss_db[t.band];
            }
        }
        dbm
    }

    /// One scan at time `t_s` (seconds since the experiment's epoch, day 0 at 00:00): the
    /// card's reading of every logical AP, in dBm, or the not-heard value (`out` holds one
    /// value per logical AP). A pure function of its inputs: any order, any thread.
    pub fn scan(
        &self,
        links: &Links,
        t_s: f64,
        heading_rad: f32,
        people: &[Person],
        out: &mut [i16],
    ) {
        match self.fading.branches() {
            1 => self.scan_with::<1>(links, t_s, heading_rad, people, out),
            2 => self.scan_with::<2>(links, t_s, heading_rad, people, out),
            3 => self.scan_with::<3>(links, t_s, heading_rad, people, out),
            4 => self.scan_with::<4>(links, t_s, heading_rad, people, out),
            5 => self.scan_with::<5>(links, t_s, heading_rad, people, out),
            _ => self.scan_with::<6>(links, t_s, heading_rad, people, out),
        }
    }

    /// [`RadioSim::scan`] with the fading's branch count `B` as a constant.
    #[inline(always)]
    fn scan_with<const B: usize>(
        &self,
        links: &Links,
        t_s: f64,
        heading_rad: f32,
        people: &[Person],
        out: &mut [i16],
    ) {
        let at = self.instant(t_s, heading_rad);
        let t_bits = at.t_abs.to_bits();
        // Every link of a band shares the time's place on the fading lattice.
        let lattices = [
            Fading::lattice(self.steps_per_s[0], at.t_abs),
            Fading::lattice(self.steps_per_s[1], at.t_abs),
        ];
        for ((o, l), t) in out.iter_mut().zip(&links.links).zip(&self.transmitters) {
            let drift_db = self.drift[t.radio].at(at.t_abs);
            *o = if mix(t.miss_key ^ t_bits) < self.miss_threshold
                || l.ceiling_dbm + drift_db + self.card.offset_db < self.card.sensitivity_dbm
            {
                self.not_heard
            } else {
                let gain = self.fading.power_at::<B>(
                    &lattices[t.band],
                    t.fading_key,
                    l.los_amplitude,
                    l.diffuse_amplitude,
                );
                let dbm = self.received_dbm(l, t, &at, gain, drift_db, links.rx_m, people);
                self.card.report(dbm).unwrap_or(self.not_heard)
            };
        }
    }

    /// `count` scans one scan period apart from `t0_s` (seconds since the epoch), row after
    /// row into `out` (`count` × K values, row-major like a dataset's RSSI matrix).
    pub fn scan_series(
        &self,
        links: &Links,
        t0_s: f64,
        count: usize,
        heading_rad: f32,
        people: &[Person],
        out: &mut [i16],
    ) {
        let k = links.links.len();
        for (i, row) in out.chunks_exact_mut(k).take(count).enumerate() {
            let t = t0_s + i as f64 * self.card.scan_period_s;
            self.scan(links, t, heading_rad, people, row);
        }
    }
}
