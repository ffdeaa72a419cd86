//! How `wivi import mcap` groups a bag's messages into records (`topics.toml`'s `[group]`):
//! a record per stop of the robot, or per request. docs/ros2.md says it for users.

use super::msg;
use super::topics::{Rule, TopicsFile};
use super::Ros2Error;
use std::path::Path;

/// A pose message: time (nanoseconds) and planar pose.
pub type Stamped = (u64, msg::PlanarPose);

/// One record's time window `[start, end)` and its pose.
#[derive(Debug, Clone, Copy)]
pub struct Window {
    /// Start, in nanoseconds.
    pub start: u64,
    /// End (not included), in nanoseconds.
    pub end: u64,
    /// The record's pose.
    pub pose: msg::PlanarPose,
}

/// The records' windows by the file's rule.
pub fn group(
    bag: &Path,
    t: &TopicsFile,
    poses: &[Stamped],
    requests: &[u64],
) -> Result<Vec<Window>, Ros2Error> {
    let mut out = Vec::new();
    match t.group.rule {
        Rule::Stop => {
            let min_ns = (t.group.min_duration_s * 1e9) as u64;
            let mut i = 0;
            while i < poses.len() {
                let (t0, p0) = poses[i];
                let mut j = i + 1;
                while j < poses.len()
                    && (poses[j].1.x_m - p0.x_m).hypot(poses[j].1.y_m - p0.y_m) <= t.group.radius_m
                {
                    j += 1;
                }
                let last = poses[j - 1].0;
                if last - t0 >= min_ns && (j > i + 1 || min_ns == 0) {
                    out.push(Window {
                        start: t0,
                        end: poses.get(j).map_or(u64::MAX, |p| p.0),
                        pose: p0,
                    });
                }
                i = j;
            }
        }
        Rule::Request => {
            let topic = t.topics.request.as_deref().unwrap_or("");
            if requests.is_empty() {
                return Err(Ros2Error::about(
                    bag,
                    format!("topic {topic} has no request"),
                ));
            }
            let max_ns = t.group.max_duration_s.map(|d| (d * 1e9) as u64);
            for (k, &r) in requests.iter().enumerate() {
                let mut end = requests.get(k + 1).copied().unwrap_or(u64::MAX);
                if let Some(m) = max_ns {
                    end = end.min(r.saturating_add(m));
                }
                out.push(Window {
                    start: r,
                    end,
                    pose: pose_at(poses, r),
                });
            }
        }
    }
    if out.is_empty() {
        return Err(Ros2Error::about(
            bag,
            format!(
                "topic {}: the robot never stops within {} m for {} s (topics.toml group.radius_m, group.min_duration_s), so there is no record",
                t.topics.pose, t.group.radius_m, t.group.min_duration_s
            ),
        ));
    }
    Ok(out)
}

/// The pose at time `t`: the latest one not after it, else the first.
pub fn pose_at(poses: &[Stamped], t: u64) -> msg::PlanarPose {
    let k = poses.partition_point(|p| p.0 <= t);
    poses[k.saturating_sub(1)].1
}

/// Indices `a..b` of the sorted times `ts` inside window `w`.
pub fn inside(ts: impl Fn(usize) -> u64, n: usize, w: &Window) -> std::ops::Range<usize> {
    let lo = partition(&ts, n, w.start);
    let hi = partition(&ts, n, w.end);
    lo..hi
}

fn partition(ts: &impl Fn(usize) -> u64, n: usize, t: u64) -> usize {
    let (mut lo, mut hi) = (0, n);
    while lo < hi {
        let mid = (lo + hi) / 2;
        if ts(mid) < t {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    lo
}
