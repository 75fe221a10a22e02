//! What the controller may read: the hand's own sensors, as on the
//! Stanford/JPL hand. Never the bar's pose.

use serde::{Deserialize, Serialize};

/// Joint sensor readings of the three fingers (thumb first, joint 1
/// first).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct JointSensors {
    /// Joint angles, rad.
    pub angles: [[f32; 3]; 3],
    /// Joint velocities, rad/s.
    pub velocities: [[f32; 3]; 3],
}
