//! Estimates the servo and the gait may be given besides joint angles.

use nalgebra::{Isometry3, Vector3};

/// An estimate of the object's pose, from vision, a model or the
/// simulator's truth (for comparisons only: the gait never needs it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObjectEstimate {
    /// The object's frame in the world: its translation is the centre
    /// [`Origin::ObjectCentre`](super::Origin::ObjectCentre) uses, m.
    pub pose: Isometry3<f32>,
    /// The centre's world velocity, m/s (for damping relative to it).
    pub velocity: Vector3<f32>,
}

/// Where a tactile sensor says a fingertip touches, in the fingertip's own
/// terms (section 4, Figure 4-1): the distance `l_f` along the fingertip's
/// cylinder and the angle `theta_c` round it.
///
/// The gait reads it through [`Senses::tactile`](crate::gait::Senses) (a
/// landing ends when the landing finger's sensor reports its contact); the
/// servo takes the contact as a point
/// ([`ForceServo::forces_at_contacts`](super::ForceServo::forces_at_contacts)),
/// which the caller makes from this with its own forward kinematics and
/// its fingertip's shape.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLocation {
    /// l_f, m.
    pub length_m: f32,
    /// theta_c, rad (0 at the pad).
    pub angle_rad: f32,
}
