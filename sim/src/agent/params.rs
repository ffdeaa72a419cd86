//! Settings of the TIAGo-like base: size, speed and turn limits, where its sensors sit, how
//! well it knows its own pose. The `[robot]` table of a scenario.

use crate::camera::{CameraError, CameraParams};
use crate::radio::{ParamError, WifiCard};
use serde::{Deserialize, Serialize};

/// The robot's base and sensor mounts; every field has a documented default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RobotParams {
    /// Radius of the round base, in metres.
    pub radius_m: f32,
    /// Top forward speed, in metres per second.
    pub max_speed_m_s: f64,
    /// Forward acceleration (and braking) limit, in metres per second squared.
    pub max_accel_m_s2: f64,
    /// Top turn rate, in degrees per second.
    pub max_turn_rate_deg_s: f64,
    /// Turn acceleration limit, in degrees per second squared.
    pub max_turn_accel_deg_s2: f64,
    /// Period of the motion controller (one character-controller move each), in seconds.
    pub control_period_s: f64,
    /// Extra distance the planner keeps from walls and furniture beyond the radius, in metres.
    pub planning_clearance_m: f32,
    /// Cell size of the planner's occupancy grid, in metres.
    pub grid_resolution_m: f32,
    /// WiFi antenna position in the robot's frame `[forward, left]`, in metres (its height
    /// is the card's `antenna_height_m`).
    pub antenna_offset_m: [f32; 2],
    /// Head camera position in the robot's frame `[forward, left]`, in metres (its height is
    /// the camera's `height_m`).
    pub camera_offset_m: [f32; 2],
    /// Standard deviation of the ground-truth position error, per axis, in metres (0: the
    /// simulator's exact pose).
    pub pose_noise_m: f64,
    /// Standard deviation of the ground-truth heading error, in degrees.
    pub pose_noise_deg: f64,
    /// The WiFi card (`[robot.wifi]`, the radio's [`WifiCard`]).
    pub wifi: WifiCard,
    /// The head camera (`[robot.camera]`, the camera's [`CameraParams`]).
    pub camera: CameraParams,
}

impl Default for RobotParams {
    fn default() -> Self {
        RobotParams {
            // PAL Robotics, TIAGo datasheet: base diameter 54 cm, max speed 1 m/s.
            radius_m: crate::world::ROBOT_RADIUS_M,
            max_speed_m_s: 1.0,
            // PAL Robotics, pmb2_robot (TIAGo's PMB-2 base), mobile_base_controller.yaml:
            // linear max_acceleration 1.0 m/s², angular max_velocity and max_acceleration 120°/s
            // and 120°/s².
            max_accel_m_s2: 1.0,
            max_turn_rate_deg_s: 120.0,
            max_turn_accel_deg_s2: 120.0,
            // ROS move_base's default controller_frequency, 20 Hz.
            control_period_s: 0.05,
            // A few centimetres of slack for a door frame: a 0.9 m door leaves 0.18 m each side
            // of the 0.54 m base.
            planning_clearance_m: 0.05,
            grid_resolution_m: 0.1,
            // TIAGo's WiFi and head camera both sit above the base's centre (datasheet drawing).
            antenna_offset_m: [0.0, 0.0],
            camera_offset_m: [0.0, 0.0],
            pose_noise_m: 0.0,
            pose_noise_deg: 0.0,
            wifi: WifiCard::default(),
            camera: CameraParams::default(),
        }
    }
}

impl RobotParams {
    /// Checks every field's range, the card's and the camera's; the error names the field
    /// relative to `[robot]` (`max_speed_m_s`, `wifi.scan_period_s`, `camera.height_m`).
    pub fn check(&self) -> Result<(), ParamError> {
        let positive = |field: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(ParamError {
                    field: field.into(),
                    message: format!("must be a positive number, is {v}"),
                })
            }
        };
        let non_negative = |field: &str, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(ParamError {
                    field: field.into(),
                    message: format!("must be a number ≥ 0, is {v}"),
                })
            }
        };
        positive("radius_m", self.radius_m as f64)?;
        positive("max_speed_m_s", self.max_speed_m_s)?;
        positive("max_accel_m_s2", self.max_accel_m_s2)?;
        positive("max_turn_rate_deg_s", self.max_turn_rate_deg_s)?;
        positive("max_turn_accel_deg_s2", self.max_turn_accel_deg_s2)?;
        positive("control_period_s", self.control_period_s)?;
        non_negative("planning_clearance_m", self.planning_clearance_m as f64)?;
        positive("grid_resolution_m", self.grid_resolution_m as f64)?;
        if self.grid_resolution_m > self.radius_m {
            return Err(ParamError {
                field: "grid_resolution_m".into(),
                message: format!(
                    "must not exceed the radius ({} m) or the planner misses doorways, is {}",
                    self.radius_m, self.grid_resolution_m
                ),
            });
        }
        for (field, v) in [
            ("antenna_offset_m", self.antenna_offset_m),
            ("camera_offset_m", self.camera_offset_m),
        ] {
            if !(v[0].is_finite() && v[1].is_finite()) || v[0].hypot(v[1]) > self.radius_m {
                return Err(ParamError {
                    field: field.into(),
                    message: format!(
                        "must lie on the base (within {} m of its centre), is [{}, {}]",
                        self.radius_m, v[0], v[1]
                    ),
                });
            }
        }
        non_negative("pose_noise_m", self.pose_noise_m)?;
        non_negative("pose_noise_deg", self.pose_noise_deg)?;
        // The recorded pose is the ground truth every figure is measured against: an error
        // beyond a few metres (survey points are 1–3 m apart) or a quarter turn no longer
        // says where the robot was (TIAGo's LiDAR localization: centimetres, Kümmerle et al.
        // 2009).
        for (field, v, most) in [
            ("pose_noise_m", self.pose_noise_m, 5.0),
            ("pose_noise_deg", self.pose_noise_deg, 90.0),
        ] {
            if v > most {
                return Err(ParamError {
                    field: field.into(),
                    message: format!("must be at most {most}, is {v}"),
                });
            }
        }
        self.wifi.check().map_err(|e| ParamError {
            field: format!("wifi.{}", e.field),
            message: e.message,
        })?;
        self.camera.validate().map_err(|e| match e {
            CameraError::Param { field, message } => ParamError {
                field: format!("camera.{field}"),
                message,
            },
            other => ParamError {
                field: "camera".into(),
                message: other.to_string(),
            },
        })?;
        Ok(())
    }

    /// Top turn rate, in radians per second.
    pub fn max_turn_rate_rad_s(&self) -> f64 {
        self.max_turn_rate_deg_s.to_radians()
    }

    /// Turn acceleration limit, in radians per second squared.
    pub fn max_turn_accel_rad_s2(&self) -> f64 {
        self.max_turn_accel_deg_s2.to_radians()
    }

    /// Radius the planner keeps free around the base's centre, in metres.
    pub fn planning_radius_m(&self) -> f32 {
        self.radius_m + self.planning_clearance_m
    }

    /// The in-place turn through `angle_rad` (either sign) under the turn limits.
    pub fn turn(&self, angle_rad: f64) -> super::Trapezoid {
        super::Trapezoid::new(
            angle_rad,
            self.max_turn_rate_rad_s(),
            self.max_turn_accel_rad_s2(),
        )
    }
}

/// A point fixed on the robot `[forward, left]` (metres), in the world frame for the base at
/// `(x, y)` facing `yaw_rad`.
pub fn mount_position(x: f32, y: f32, yaw_rad: f32, offset: [f32; 2]) -> [f32; 2] {
    let (s, c) = yaw_rad.sin_cos();
    [
        x + c * offset[0] - s * offset[1],
        y + s * offset[0] + c * offset[1],
    ]
}
