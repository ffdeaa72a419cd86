//! `topics.toml`: which topics of a bag `wivi import mcap` reads, and how it groups their
//! messages into records. Unknown fields are refused.
//!
//! ```toml
//! kind = "survey"                          # or "query" (then --survey is needed)
//! [topics]
//! image = "/camera/image/compressed"       # CompressedImage (png, jpeg) or Image; optional
//! pose = "/tf"                             # PoseStamped, or tf2_msgs/msg/TFMessage (then [tf])
//! wifi = "/wifi/scan"                      # wivi_msgs/msg/WifiScan
//! request = "/wivi/request"                # rule "request": any type, one per request
//! [tf]
//! parent = "map"
//! child = "base_link"
//! [group]
//! rule = "stop"                            # or "request"
//! radius_m = 0.05                          # stop: the pose stays within this of where it stopped
//! min_duration_s = 5.0                     # stop: ... for at least this long
//! max_duration_s = 30.0                    # request: a record ends this long after it began
//! ```

use super::Ros2Error;
use serde::Deserialize;
use std::path::Path;

/// The whole file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TopicsFile {
    /// What the records are: `survey` (one per stop, each its own cell) or `query`.
    pub kind: Kind,
    /// The topics read.
    pub topics: Topics,
    /// Which transform is the robot's pose, when `topics.pose` is a TF topic.
    #[serde(default)]
    pub tf: Option<TfPair>,
    /// How messages are grouped into records.
    pub group: Group,
    /// Name of the frame of every pose (the manifest's `frame.name`); default `map`.
    #[serde(default = "default_frame")]
    pub frame: String,
}

fn default_frame() -> String {
    "map".into()
}

/// `kind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    /// A survey dataset.
    Survey,
    /// A query dataset.
    Query,
}

/// `[topics]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Topics {
    /// Camera topic; none for a WiFi-only dataset.
    #[serde(default)]
    pub image: Option<String>,
    /// The robot's pose: PoseStamped, or TF.
    pub pose: String,
    /// WiFi scans.
    pub wifi: String,
    /// Localization requests (rule `request`).
    #[serde(default)]
    pub request: Option<String>,
}

/// `[tf]`: the transform parent → child that is the robot's pose.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TfPair {
    /// The fixed frame (`map`).
    pub parent: String,
    /// The robot's frame (`base_link`, `base_footprint`).
    pub child: String,
}

/// `[group]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Group {
    /// `stop` or `request`.
    pub rule: Rule,
    /// Stop: largest distance from where the robot stopped, in metres.
    #[serde(default = "default_radius")]
    pub radius_m: f64,
    /// Stop: shortest stop that makes a record, in seconds (shorter ones are travel).
    #[serde(default)]
    pub min_duration_s: f64,
    /// Request: longest record, in seconds from its request (default: until the next one).
    #[serde(default)]
    pub max_duration_s: Option<f64>,
}

fn default_radius() -> f64 {
    0.05
}

/// `group.rule`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Rule {
    /// A record per stop of the robot.
    Stop,
    /// A record per message on `topics.request`.
    Request,
}

impl TopicsFile {
    /// Reads and checks `path`.
    pub fn read(path: &Path) -> Result<TopicsFile, Ros2Error> {
        let text =
            wivi_localizer::io::read_text(path, 1 << 20).map_err(|m| Ros2Error::about(path, m))?;
        let t: TopicsFile = toml::from_str(&text).map_err(|e| {
            let line = e
                .span()
                .map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1);
            let what = e.message().trim_end_matches('\n').replace('\n', " ");
            match line {
                Some(l) => Ros2Error::about(path, format!("line {l}: {what}")),
                None => Ros2Error::about(path, what),
            }
        })?;
        let bad = |m: &str| Err(Ros2Error::about(path, m));
        if t.group.rule == Rule::Request && t.topics.request.is_none() {
            return bad("group.rule is \"request\" but topics.request names no topic");
        }
        if !(t.group.radius_m.is_finite() && t.group.radius_m > 0.0) {
            return bad("group.radius_m must be a positive number of metres");
        }
        if !(t.group.min_duration_s.is_finite() && t.group.min_duration_s >= 0.0) {
            return bad("group.min_duration_s must be a number of seconds ≥ 0");
        }
        if t.group
            .max_duration_s
            .is_some_and(|d| !(d.is_finite() && d > 0.0))
        {
            return bad("group.max_duration_s must be a positive number of seconds");
        }
        Ok(t)
    }
}
