//! The robot's sensors on one day: the radio read through its card, the head camera, and the
//! people both of them see, evaluated at the instants a plan lists.

use super::{RecordPlan, Visibility};
use crate::agent::{mount_position, RobotParams};
use crate::camera::{self, Camera, Conditions, Light, View};
use crate::people::{step_aside, Crowd, PersonAt};
use crate::radio::{self, Links, RadioSim};
use crate::world::World;

/// Least distance from the robot's centre to a person's, beyond the base's radius, in metres:
/// a body of 0.2 m radius (the radio's `Person`) and a 0.3 m step of room.
const ROBOT_GAP_M: f32 = 0.5;

/// A photo to take: the camera pose and the people it may show.
#[derive(Debug, Clone, PartialEq)]
pub struct Shot {
    /// Where the camera is and looks.
    pub view: View,
    /// The people in view, in person order.
    pub people: Vec<camera::Person>,
    /// When the photo is taken, in seconds of the day.
    pub t_s: f64,
}

/// The sensors of one day.
pub struct DaySensors<'a> {
    /// The day's world.
    pub world: &'a World,
    /// The day's radio.
    pub radio: RadioSim,
    /// The day's people.
    pub crowd: Crowd,
    /// The robot (its mounts, card and camera settings).
    pub robot: RobotParams,
    /// The day's light.
    pub light: Light,
    /// Seed of the day's camera noise (with each photo's pose).
    pub frame_seed: u64,
}

impl DaySensors<'_> {
    /// K, the number of logical APs the card can hear today.
    pub fn k(&self) -> usize {
        self.radio.logical_aps().len()
    }

    /// Every scan of `plan`, row-major (`scans × K` readings in dBm or not-heard).
    pub fn rssi(&self, plan: &RecordPlan) -> Vec<i16> {
        let k = self.k();
        let mut out = vec![self.radio.not_heard(); plan.scans.len() * k];
        let mut links: Option<Links> = None;
        let mut around = Vec::new();
        let mut bodies: Vec<radio::Person> = Vec::new();
        let h = self.robot.wifi.antenna_height_m;
        for (scan, row) in plan.scans.iter().zip(out.chunks_exact_mut(k)) {
            let yaw = scan.yaw_rad as f32;
            let a = mount_position(plan.at[0], plan.at[1], yaw, self.robot.antenna_offset_m);
            let rx = [a[0], a[1], h];
            // The geometry of a point is reused while the antenna stays on it (it does when
            // it sits on the turning axis).
            if links.as_ref().is_none_or(|l| l.rx_m != rx) {
                links = Some(self.radio.links_at(self.world, rx));
            }
            self.people_at(plan, scan.t_s, &mut around);
            bodies.clear();
            bodies.extend(around.iter().map(|p| radio::Person {
                height_m: self.crowd.appearance(p.person).height_m,
                ..radio::Person::at(p.at)
            }));
            if let Some(l) = &links {
                self.radio.scan(l, scan.t_s, yaw, &bodies, row);
            }
        }
        out
    }

    /// The photos of `plan`, with the people each may show.
    pub fn shots(&self, plan: &RecordPlan) -> Vec<Shot> {
        let mut vis = Visibility::new(self.world, self.robot.camera.hfov_deg);
        let mut around = Vec::new();
        plan.photos
            .iter()
            .map(|ph| {
                let yaw = ph.yaw_rad as f32;
                let c = mount_position(plan.at[0], plan.at[1], yaw, self.robot.camera_offset_m);
                let eye = [c[0], c[1], self.robot.camera.height_m];
                self.people_at(plan, ph.t_s, &mut around);
                let people = around
                    .iter()
                    .filter_map(|p| {
                        let look = self.crowd.appearance(p.person);
                        vis.may_see(eye, yaw, p.at, look.height_m)
                            .then(|| camera::Person {
                                at: p.at,
                                facing_deg: p.heading_rad.to_degrees(),
                                height_m: look.height_m,
                                shirt: look.shirt.clone(),
                                trousers: look.trousers.clone(),
                                skin: look.skin.clone(),
                                hair: look.hair.clone(),
                            })
                    })
                    .collect();
                Shot {
                    view: View {
                        x: c[0],
                        y: c[1],
                        yaw_rad: yaw,
                    },
                    people,
                    t_s: ph.t_s,
                }
            })
            .collect()
    }

    /// Where the people are at `t_s` while the robot stands for `plan`: those who would walk
    /// into it step round it.
    fn people_at(&self, plan: &RecordPlan, t_s: f64, out: &mut Vec<PersonAt>) {
        self.crowd.at(t_s, out);
        step_aside(out, plan.at, self.robot.radius_m + ROBOT_GAP_M);
    }

    /// The conditions of a photo showing `people`.
    pub fn conditions(&self, people: &[camera::Person]) -> Conditions {
        Conditions {
            light: self.light,
            people: people.to_vec(),
            frame_seed: self.frame_seed,
            ..Conditions::default()
        }
    }
}

/// Renders the photos of `sessions` (each one standing session's shots, in the order taken)
/// with `camera`: shots showing the same people are rendered together, one submit per group
/// (in first-appearance order), then each session's photos are exposed in order
/// ([`Camera::expose`]: auto exposure carries over from one photo to the next); the pixels
/// come back in shot order, session after session.
pub fn render_shots(
    camera: &mut Camera,
    sensors: &DaySensors,
    sessions: &[Vec<Shot>],
) -> Result<Vec<u8>, camera::CameraError> {
    let size = camera.params().size_px as usize;
    let per = size * size * 3;
    let shots: Vec<&Shot> = sessions.iter().flatten().collect();
    let mut out = vec![0u8; shots.len() * per];
    let mut groups: Vec<(&[camera::Person], Vec<usize>)> = Vec::new();
    for (i, s) in shots.iter().enumerate() {
        match groups.iter_mut().find(|(p, _)| *p == s.people.as_slice()) {
            Some((_, members)) => members.push(i),
            None => groups.push((&s.people, vec![i])),
        }
    }
    for (people, members) in groups {
        let views: Vec<View> = members.iter().map(|&i| shots[i].view).collect();
        let pixels = camera.render_raw(&views, &sensors.conditions(people))?;
        for (k, &i) in members.iter().enumerate() {
            out[i * per..(i + 1) * per].copy_from_slice(&pixels[k * per..(k + 1) * per]);
        }
    }
    let mut from = 0;
    for session in sessions {
        let views: Vec<View> = session.iter().map(|s| s.view).collect();
        let times: Vec<f64> = session.iter().map(|s| s.t_s).collect();
        let to = from + session.len() * per;
        camera.expose_timed(&mut out[from..to], &views, &times, sensors.frame_seed)?;
        from = to;
    }
    Ok(out)
}
