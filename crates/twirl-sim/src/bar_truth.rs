//! Ground truth about the bar over a run: its rotation about its long
//! axis, unwrapped, its translation and its tilt. For the summary and the
//! tests only, never for the controller.
//!
//! The rotation about the long axis is the twist of the bar's orientation
//! about world z (swing-twist decomposition: twist angle 2 atan2(q_z,
//! q_w)); it is exact in planar mode and, in 3D, ignores the swing that
//! tilts the bar's axis. Unwrapping adds each step's wrapped change, so it
//! counts whole revolutions as long as the bar turns less than half a turn
//! per step.

use nalgebra::{UnitQuaternion, Vector3};
use twirl_core::angle::wrap_angle as wrap;

use crate::scene::BarPose;

/// Twist of `pose` about world z, rad, in (-pi, pi].
pub fn twist_about_z(pose: &BarPose) -> f32 {
    let q = UnitQuaternion::from_rotation_matrix(&pose.rotation);
    let twist = 2.0 * q.k.atan2(q.w);
    wrap(twist)
}

/// Angle between the bar's long axis and world z, rad, in [0, pi/2]: a
/// bar turned end over end is still on its axis.
pub fn tilt(pose: &BarPose) -> f32 {
    let axis = pose.rotation * Vector3::z();
    axis.z.abs().min(1.0).acos()
}

/// Follows the bar from its first pose.
#[derive(Debug, Clone, PartialEq)]
pub struct BarTracker {
    start: Vector3<f32>,
    last_twist: f32,
    rotation: f64,
    max_tilt: f32,
    max_translation: f32,
}

impl BarTracker {
    /// Starts at `pose`.
    pub fn new(pose: &BarPose) -> Self {
        Self {
            start: pose.position,
            last_twist: twist_about_z(pose),
            rotation: 0.0,
            max_tilt: tilt(pose),
            max_translation: 0.0,
        }
    }

    /// Takes the pose after a step.
    pub fn update(&mut self, pose: &BarPose) {
        let twist = twist_about_z(pose);
        self.rotation += f64::from(wrap(twist - self.last_twist));
        self.last_twist = twist;
        self.max_tilt = self.max_tilt.max(tilt(pose));
        self.max_translation = self
            .max_translation
            .max((pose.position - self.start).norm());
    }

    /// Rotation about the long axis since the start, unwrapped, rad
    /// (counter-clockwise seen from +z positive).
    pub fn rotation(&self) -> f64 {
        self.rotation
    }

    /// Largest tilt of the long axis seen, rad.
    pub fn max_tilt(&self) -> f32 {
        self.max_tilt
    }

    /// Largest distance of the centre from its start seen, m.
    pub fn max_translation(&self) -> f32 {
        self.max_translation
    }

    /// Where the centre started, m.
    pub fn start(&self) -> Vector3<f32> {
        self.start
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f32::consts::PI;
    use nalgebra::{Rotation3, Unit};

    fn pose(rotation: Rotation3<f32>, position: Vector3<f32>) -> BarPose {
        BarPose {
            position,
            rotation,
            linear_velocity: Vector3::zeros(),
            angular_velocity: Vector3::zeros(),
        }
    }

    #[test]
    fn unwraps_several_revolutions_both_ways() {
        let mut t = BarTracker::new(&pose(Rotation3::identity(), Vector3::zeros()));
        for k in 1..=1000 {
            let a = 0.02 * k as f32;
            t.update(&pose(
                Rotation3::from_axis_angle(&Vector3::z_axis(), a),
                Vector3::zeros(),
            ));
        }
        assert!((t.rotation() - 20.0).abs() < 1e-3, "{}", t.rotation());
        for k in (0..1000).rev() {
            let a = 0.02 * k as f32;
            t.update(&pose(
                Rotation3::from_axis_angle(&Vector3::z_axis(), a),
                Vector3::zeros(),
            ));
        }
        assert!(t.rotation().abs() < 1e-3);
    }

    #[test]
    fn twist_ignores_tilt_and_tilt_ignores_twist() {
        let tilt_only = Rotation3::from_axis_angle(&Vector3::x_axis(), 0.3);
        let twist_only = Rotation3::from_axis_angle(&Vector3::z_axis(), 1.0);
        let p = pose(tilt_only * twist_only, Vector3::zeros());
        assert!((tilt(&p) - 0.3).abs() < 1e-5);
        let p = pose(twist_only, Vector3::new(0.001, 0.0, 0.0));
        assert!((twist_about_z(&p) - 1.0).abs() < 1e-5);
        assert!(tilt(&p) < 1e-3);
        let flipped = pose(
            Rotation3::from_axis_angle(&Unit::new_normalize(Vector3::x()), PI),
            Vector3::zeros(),
        );
        assert!(tilt(&flipped) < 1e-3);
    }
}
