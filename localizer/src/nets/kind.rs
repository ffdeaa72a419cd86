//! Which of the paper's three networks: `f_w`, `f_v` or `f_wv`.

use serde::{Deserialize, Serialize};

/// One of the three networks of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum NetKind {
    /// `f_w` on the WiFi planes (eq. `likelihood_wifi`).
    #[serde(rename = "f_w")]
    Wifi,
    /// `f_v` on the photos (eq. `likelihood_vision`).
    #[serde(rename = "f_v")]
    Visual,
    /// `f_wv` on both, stacked as channels (eq. `likelihood_wifi_vision`).
    #[serde(rename = "f_wv")]
    Joint,
}

impl NetKind {
    /// All three, in training order.
    pub const ALL: [NetKind; 3] = [NetKind::Wifi, NetKind::Visual, NetKind::Joint];

    /// The paper's name: `f_w`, `f_v`, `f_wv`.
    pub fn name(self) -> &'static str {
        match self {
            NetKind::Wifi => "f_w",
            NetKind::Visual => "f_v",
            NetKind::Joint => "f_wv",
        }
    }

    /// Name of ensemble member `member` (0-based) in messages and file names: the network's
    /// for the first (`f_v`), then `f_v.1`, `f_v.2`…
    pub fn member_name(self, member: usize) -> String {
        match member {
            0 => self.name().to_string(),
            m => format!("{}.{m}", self.name()),
        }
    }

    /// Weights file of ensemble member `member`: `f_v.safetensors`, `f_v.1.safetensors`…
    pub fn member_file_name(self, member: usize) -> String {
        format!("{}.safetensors", self.member_name(member))
    }

    /// Input channels for `photos` photos per query.
    pub fn in_channels(self, photos: usize) -> usize {
        match self {
            NetKind::Wifi => super::WIFI_CHANNELS,
            NetKind::Visual => super::visual_channels(photos),
            NetKind::Joint => super::joint_channels(photos),
        }
    }

    /// Whether the network reads the WiFi planes.
    pub fn uses_wifi(self) -> bool {
        self != NetKind::Visual
    }

    /// Whether the network reads the photos.
    pub fn uses_photos(self) -> bool {
        self != NetKind::Wifi
    }
}

impl std::fmt::Display for NetKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
