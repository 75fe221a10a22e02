//! What the controller may read: the hand's own sensors, as on the
//! Stanford/JPL hand: joint angles and velocities, and tendon tensions
//! when the tendon model is on. Never the bar's pose.

use serde::{Deserialize, Serialize};

/// Joint sensor readings of the three fingers (thumb first, joint 1
/// first).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct JointSensors {
    /// Joint angles, rad.
    pub angles: [[f32; 3]; 3],
    /// Joint velocities, rad/s.
    pub velocities: [[f32; 3]; 3],
    /// Tendon tensions, N (tendon 1 first), when the tendon model is on:
    /// the real hand's tension sensors.
    #[serde(default)]
    pub tendon_tensions_n: Option<[[f32; 4]; 3]>,
}
