//! What the controller may read: the hand's own sensors, as on the
//! Stanford/JPL hand: joint angles and velocities, tendon tensions when
//! the tendon model is on, and the fingertips' tactile reports when
//! `hand.tactile` is given. Never the bar's pose.
//!
//! The joint sensors are exact unless `hand.joint_sensors` is given
//! ([`JointSensorConfig`]): then each reading is the true value plus a
//! fixed bias (given per joint, plus a seeded random spread drawn once)
//! and white Gaussian noise drawn afresh each physics step, both from the
//! run's seed through [`crate::rng`], so that the same configuration gives
//! the same readings. Every controller reads through them, so a sweep over
//! them measures any controller's robustness to sensing error.

use serde::{Deserialize, Serialize};

use crate::config_error::{ConfigError, finite, non_negative};
use crate::rng::SplitMix64;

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
    /// The fingertips' tactile sensors' last report, when the hand has
    /// them (`hand.tactile`): where each fingertip is touched, never the
    /// bar's pose ([`crate::tactile`]).
    #[serde(skip)]
    pub tactile: Option<crate::tactile::TactileReport>,
}

/// The joint sensors' errors (`hand.joint_sensors`; absent: exact
/// sensors). Per-joint arrays are thumb first, joint 1 first.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct JointSensorConfig {
    /// Fixed error of each joint's angle reading, degrees (a misplaced
    /// zero, as an uncalibrated encoder or potentiometer has).
    pub angle_bias_deg: [[f32; 3]; 3],
    /// Standard deviation of a further random angle bias of each joint,
    /// degrees, drawn once from the run's seed (0: none).
    pub angle_bias_spread_deg: f32,
    /// Standard deviation of the white noise on each angle reading,
    /// degrees, drawn afresh each physics step (0: none).
    pub angle_noise_deg: f32,
    /// Fixed error of each joint's velocity reading, degrees/s.
    pub velocity_bias_deg_s: [[f32; 3]; 3],
    /// Standard deviation of the white noise on each velocity reading,
    /// degrees/s, each physics step (0: none).
    pub velocity_noise_deg_s: f32,
}

impl JointSensorConfig {
    /// Checks every field: biases finite, spreads and noise finite and
    /// >= 0; errors name `hand.joint_sensors.<field>` and the value.
    pub fn validate(&self) -> Result<(), ConfigError> {
        for (name, biases) in [
            ("angle_bias_deg", &self.angle_bias_deg),
            ("velocity_bias_deg_s", &self.velocity_bias_deg_s),
        ] {
            for (f, finger) in biases.iter().enumerate() {
                for (j, b) in finger.iter().enumerate() {
                    finite(&format!("hand.joint_sensors.{name}[{f}][{j}]"), *b)?;
                }
            }
        }
        for (name, value) in [
            ("angle_bias_spread_deg", self.angle_bias_spread_deg),
            ("angle_noise_deg", self.angle_noise_deg),
            ("velocity_noise_deg_s", self.velocity_noise_deg_s),
        ] {
            non_negative(&format!("hand.joint_sensors.{name}"), value)?;
        }
        Ok(())
    }
}

/// Separates the sensors' random streams from the placement noise's, which
/// uses the seed itself.
const BIAS_STREAM: u64 = 0x6A6F_696E_7462_6961;
const NOISE_STREAM: u64 = 0x6A6F_696E_746E_6F69;

/// The joint sensors of one run: the biases drawn, the noise levels.
#[derive(Debug, Clone, PartialEq)]
pub struct JointSensorModel {
    angle_bias_rad: [[f32; 3]; 3],
    velocity_bias_rad_s: [[f32; 3]; 3],
    angle_noise_rad: f32,
    velocity_noise_rad_s: f32,
    seed: u64,
}

impl JointSensorModel {
    /// The sensors of `config` in a run of seed `seed` (the config is
    /// assumed validated).
    pub fn new(config: &JointSensorConfig, seed: u64) -> Self {
        let mut rng = SplitMix64::new(seed ^ BIAS_STREAM);
        let spread = config.angle_bias_spread_deg;
        let angle_bias_rad = config.angle_bias_deg.map(|finger| {
            finger.map(|b| {
                let random = if spread > 0.0 {
                    spread * rng.next_normal()
                } else {
                    0.0
                };
                (b + random).to_radians()
            })
        });
        Self {
            angle_bias_rad,
            velocity_bias_rad_s: config.velocity_bias_deg_s.map(|f| f.map(f32::to_radians)),
            angle_noise_rad: config.angle_noise_deg.to_radians(),
            velocity_noise_rad_s: config.velocity_noise_deg_s.to_radians(),
            seed,
        }
    }

    /// Each joint's angle bias, rad (the given one plus the drawn spread).
    pub fn angle_bias_rad(&self) -> [[f32; 3]; 3] {
        self.angle_bias_rad
    }

    /// Each joint's velocity bias, rad/s.
    pub fn velocity_bias_rad_s(&self) -> [[f32; 3]; 3] {
        self.velocity_bias_rad_s
    }

    /// What the sensors read of the true joint state `truth` at physics
    /// step `step`: the same step reads the same, every time. Tendon
    /// tensions pass through.
    pub fn read(&self, truth: &JointSensors, step: u64) -> JointSensors {
        let noisy = self.angle_noise_rad > 0.0 || self.velocity_noise_rad_s > 0.0;
        // One stream per step, from the seed and the step, mixed.
        let mut rng = SplitMix64::new(
            SplitMix64::new(self.seed ^ NOISE_STREAM).next_u64()
                ^ step.wrapping_mul(0xD6E8_FEB8_6659_FD93),
        );
        let mut noise = |sigma: f32| {
            if noisy && sigma > 0.0 {
                sigma * rng.next_normal()
            } else {
                0.0
            }
        };
        let mut sensed = *truth;
        for f in 0..3 {
            for j in 0..3 {
                sensed.angles[f][j] += self.angle_bias_rad[f][j] + noise(self.angle_noise_rad);
            }
        }
        for f in 0..3 {
            for j in 0..3 {
                sensed.velocities[f][j] +=
                    self.velocity_bias_rad_s[f][j] + noise(self.velocity_noise_rad_s);
            }
        }
        sensed
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_file_turns_the_sensors_on_and_an_unknown_field_is_refused() {
        let c: crate::SimConfig =
            serde_json::from_str(r#"{"hand":{"joint_sensors":{"angle_noise_deg":0.2}}}"#).unwrap();
        let sensors = c.hand.joint_sensors.clone().unwrap();
        assert_eq!(sensors.angle_noise_deg, 0.2);
        assert_eq!(sensors.angle_bias_deg, [[0.0; 3]; 3]);
        c.validate_fields().unwrap();
        assert!(
            serde_json::from_str::<crate::SimConfig>(r#"{"hand":{"joint_sensors":{"noise":1}}}"#)
                .is_err()
        );
    }
}
