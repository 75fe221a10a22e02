//! What the gait may sense: only what the controller itself measures.

use nalgebra::{Vector3, Vector4};

use super::error::GaitError;
use crate::force_servo::{ContactLocation, HandPose, ObjectEstimate};

/// The controller's own senses for one tick. Never the bar's ground truth:
/// phases advance on time and on these.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Senses {
    /// Fingertips from the joint angles (forward kinematics), world, m.
    pub fingertips: [Vector3<f32>; 3],
    /// Their velocities `J q'`, m/s.
    pub fingertip_velocities: [Vector3<f32>; 3],
    /// Joint torques, N m (from tendon tensions or the servo), when known.
    /// Unused by the default gait's conditions; here for contact sensing.
    pub joint_torques: Option<[Vector3<f32>; 3]>,
    /// Tendon tensions, N, when known. Unused by the default gait.
    pub tendon_tensions: Option<[Vector4<f32>; 3]>,
    /// An object-pose estimate: when given, its centre replaces the
    /// gait's fingertip estimate of the bar's centre.
    pub object: Option<ObjectEstimate>,
    /// Tactile contact locations: reserved for correcting landings (the
    /// open-loop gait's weak point, FACTS.md); the default gait ignores them.
    pub contacts: [Option<ContactLocation>; 3],
}

impl Senses {
    /// Fingertips and velocities only.
    pub fn from_fingertips(
        fingertips: [Vector3<f32>; 3],
        fingertip_velocities: [Vector3<f32>; 3],
    ) -> Self {
        Self {
            fingertips,
            fingertip_velocities,
            joint_torques: None,
            tendon_tensions: None,
            object: None,
            contacts: [None; 3],
        }
    }

    /// The fingertips and velocities of a servo's [`HandPose`].
    pub fn from_pose(pose: &HandPose) -> Self {
        Self::from_fingertips(pose.fingertips(), pose.fingertip_velocities)
    }

    pub(super) fn validate(&self) -> Result<(), GaitError> {
        let vectors = self.fingertips.iter().map(|v| ("fingertips", v)).chain(
            self.fingertip_velocities
                .iter()
                .map(|v| ("fingertip_velocities", v)),
        );
        for (field, v) in vectors {
            if let Some(&value) = v.iter().find(|x| !x.is_finite()) {
                return Err(GaitError::Senses { field, value });
            }
        }
        if let Some(object) = &self.object {
            let c = object.pose.translation.vector;
            if let Some(&value) = c.iter().find(|x| !x.is_finite()) {
                return Err(GaitError::Senses {
                    field: "object",
                    value,
                });
            }
        }
        Ok(())
    }
}
