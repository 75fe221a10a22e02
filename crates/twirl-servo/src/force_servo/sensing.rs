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
/// terms (section 4, Figure 4-1): the distance `l_f` along the distal link
/// from joint 3 and the angle `theta_c` round its cylinder.
///
/// Reserved for later: the servo assumes the paper's fixed contact
/// (r_f = 0, constant l_f) and the default gait ignores this. It is here so
/// that tactile sensing can correct the landing of a finger (the open-loop
/// gait's weak point) without changing any signature.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLocation {
    /// l_f, m.
    pub length_m: f32,
    /// theta_c, rad (0 at the pad).
    pub angle_rad: f32,
}
