//! The settings of the paper's two protocols: the survey ("Data collecting") and the test
//! ("In-field test").

use crate::agent::Place;
use serde::{Deserialize, Serialize};

/// Shortest distance between two distance-triggered requests, in metres: a tenth of the
/// TIAGo base's 0.54 m footprint (PAL Robotics' datasheet), where two requests are already
/// the same stop; below it the route's plan holds a request per few millimetres (1e-6 m
/// planned about 10⁸ of them before running out of memory).
pub const MIN_REQUEST_EVERY_M: f64 = 0.05;

/// The `[survey]` table: which day, which points, how much data at each.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SurveySettings {
    /// Name of the day the survey runs on (`days[].name`); default: the first day.
    pub day: Option<String>,
    /// Where the robot starts; default: at the first survey point.
    pub start: Option<Place>,
    /// Heading at the start, counter-clockwise from +x, in degrees.
    pub start_yaw_deg: f32,
    /// RSSI scans taken standing at each point.
    pub scans_per_point: usize,
    /// Photos taken at each point, turning 360° / photos between two.
    pub photos_per_point: usize,
    /// Survey every n-th point of the scene's list (1: all).
    pub every: usize,
    /// Only the points in these rooms (empty: every room).
    pub rooms: Vec<String>,
}

impl Default for SurveySettings {
    fn default() -> Self {
        SurveySettings {
            day: None,
            start: None,
            start_yaw_deg: 0.0,
            // The paper, "Data collecting": 1000 WiFi RSSI samples and 100 photos per position,
            // turning 3.6° after each photo.
            scans_per_point: 1000,
            photos_per_point: 100,
            every: 1,
            rooms: Vec::new(),
        }
    }
}

/// The `[test]` table: the trajectory and what the robot takes at each localization request.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TestSettings {
    /// The places the robot drives through, in order (rooms by name or `[x, y]` points); it
    /// starts at the first.
    pub route: Vec<Place>,
    /// Heading at the start, counter-clockwise from +x, in degrees.
    pub start_yaw_deg: f32,
    /// Distance driven between two localization requests, in metres (0: no distance trigger;
    /// otherwise at least [`MIN_REQUEST_EVERY_M`]).
    pub request_every_m: f64,
    /// Time between the end of one request and the next, in seconds (0: no time trigger).
    pub request_every_s: f64,
    /// Whether the robot also takes a request where the route ends.
    pub request_at_end: bool,
    /// RSSI scans per request, M.
    pub scans_per_request: usize,
    /// Photos per request, S, turning 360° / S between two.
    pub photos_per_request: usize,
}

impl Default for TestSettings {
    fn default() -> Self {
        TestSettings {
            route: Vec::new(),
            start_yaw_deg: 0.0,
            request_every_m: 2.0,
            request_every_s: 0.0,
            request_at_end: true,
            // The paper: M = 10 WiFi RSSI samples and S = 4 images per localization.
            scans_per_request: 10,
            photos_per_request: 4,
        }
    }
}
