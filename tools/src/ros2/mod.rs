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

/// What went wrong with a bag, a dataset or a topics file: wivi's one file error
/// ([`wivi_localizer::dataset::FileError`]), its message naming the topic or field.
pub type Ros2Error = wivi_localizer::dataset::FileError;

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
