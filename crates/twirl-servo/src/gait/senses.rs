//! What the gait may sense: only what the controller itself measures.

use nalgebra::{Vector3, Vector4};
use twirl_core::finite::{NotFinite, check_entries};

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
    /// A direction fixed to each fingertip's body, world (unit): the
    /// distal link's direction where it crosses the bar's axis, else its
    /// pad direction. How it turns about the bar's axis is how far the
    /// fingertip cylinder turns, which sets how far a contact rolls.
    pub fingertip_references: [Vector3<f32>; 3],
    /// Joint torques, N m (from tendon tensions or the servo), when known.
    /// Unused by the default gait's conditions; here for contact sensing.
    pub joint_torques: Option<[Vector3<f32>; 3]>,
    /// Tendon tensions, N, when known. Unused by the default gait.
    pub tendon_tensions: Option<[Vector4<f32>; 3]>,
    /// An object-pose estimate: when given, its centre replaces the
    /// gait's fingertip estimate of the bar's centre.
    pub object: Option<ObjectEstimate>,
    /// The fingertips' tactile sensors, when the hand has them: each
    /// finger's sensed contact, `None` where nothing presses above the
    /// sensor's threshold. With `PaperConfig::land_on_touch` the paper
    /// gait ends a landing when the landing finger's sensor reports its
    /// contact, instead of when its fingertip reaches the face where the
    /// dead reckoning puts it.
    pub tactile: Option<[Option<ContactLocation>; 3]>,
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
            fingertip_references: [Vector3::x(); 3],
            joint_torques: None,
            tendon_tensions: None,
            object: None,
            tactile: None,
        }
    }

    /// The fingertips and velocities of a servo's [`HandPose`].
    pub fn from_pose(pose: &HandPose) -> Self {
        let references = pose.kinematics.map(|k| {
            // A distal link along the bar (the Stanford/JPL twirling pose)
            // turns about the axis as its pad does.
            if k.distal_direction.z.abs() < 0.9 {
                k.distal_direction
            } else {
                k.pad_direction
            }
        });
        Self {
            fingertip_references: references,
            ..Self::from_fingertips(pose.fingertips(), pose.fingertip_velocities)
        }
    }

    pub(super) fn validate(&self) -> Result<(), GaitError> {
        let senses = |NotFinite { field, value }| GaitError::Senses { field, value };
        check_entries("fingertips", self.fingertips.iter().flatten()).map_err(senses)?;
        let velocities = self.fingertip_velocities.iter().flatten();
        check_entries("fingertip_velocities", velocities).map_err(senses)?;
        let references = self.fingertip_references.iter().flatten();
        check_entries("fingertip_references", references).map_err(senses)?;
        if let Some(object) = &self.object {
            check_entries("object", object.pose.translation.vector.iter()).map_err(senses)?;
        }
        Ok(())
    }

    /// [`Senses::validate`] for a tick `dt_s` after the last, which must be
    /// finite and not negative.
    pub(super) fn validate_tick(&self, dt_s: f32) -> Result<(), GaitError> {
        if !(dt_s.is_finite() && dt_s >= 0.0) {
            return Err(GaitError::Senses {
                field: "dt_s",
                value: dt_s,
            });
        }
        self.validate()
    }
}
