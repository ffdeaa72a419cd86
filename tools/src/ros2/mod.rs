//! ROS 2 bags: a wivi run or dataset as an MCAP file ROS 2 tools read (Foxglove, RViz through
//! `ros2 bag play`), and a robot's MCAP recording as a wivi dataset. `docs/ros2.md` is the
//! user's documentation.
//!
//! Messages are ROS 2's own in CDR ([`cdr`], [`msg`]), with `ros2msg` schemas as
//! `ros2 bag record -s mcap` writes them; WiFi scans are `wivi_msgs/msg/WifiScan`
//! (`ros2/wivi_msgs/msg/WifiScan.msg`).

pub mod cdr;
pub mod export;
mod grouping;
pub mod import;
pub mod msg;
mod plan;
pub mod topics;

use std::fmt;
use std::path::{Path, PathBuf};

/// What went wrong with a bag, a dataset or a topics file: the file and one sentence.
#[derive(Debug)]
pub struct Ros2Error {
    /// The file (or directory) at fault.
    pub path: PathBuf,
    /// What is wrong with it, naming the topic or field.
    pub message: String,
}

impl Ros2Error {
    /// An error about `path`.
    pub fn new(path: &Path, message: impl Into<String>) -> Self {
        Ros2Error {
            path: path.to_path_buf(),
            message: message.into(),
        }
    }
}

impl fmt::Display for Ros2Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.path.display(), self.message)
    }
}

impl std::error::Error for Ros2Error {}

impl Ros2Error {
    /// The error of a file, with the field at fault (if any) before the message.
    fn located(path: std::path::PathBuf, field: &str, message: String) -> Self {
        let message = if field.is_empty() {
            message
        } else {
            format!("{field}: {message}")
        };
        Ros2Error { path, message }
    }
}

impl From<wivi_localizer::dataset::DatasetError> for Ros2Error {
    fn from(e: wivi_localizer::dataset::DatasetError) -> Self {
        Ros2Error::located(e.file, &e.field, e.message)
    }
}

impl From<wivi_sim::scene::SceneError> for Ros2Error {
    fn from(e: wivi_sim::scene::SceneError) -> Self {
        Ros2Error::located(e.file, &e.field, e.message)
    }
}

/// Seconds since the epoch as nanoseconds (ROS time), rounded to the nearest.
pub fn ns_of(t_s: f64) -> u64 {
    (t_s * 1e9).round().max(0.0) as u64
}

/// Nanoseconds since the epoch as seconds.
pub fn s_of(ns: u64) -> f64 {
    ns as f64 / 1e9
}

/// A ROS time for people: `1700000017.100000000 s`, exact to the nanosecond.
pub fn fmt_ns(ns: u64) -> String {
    format!("{}.{:09} s", ns / 1_000_000_000, ns % 1_000_000_000)
}

/// A ROS name from a wivi one: `day0-control` → `day0_control` (ROS names allow letters,
/// digits and `_` only).
pub fn ros_name(s: &str) -> String {
    s.chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect()
}
