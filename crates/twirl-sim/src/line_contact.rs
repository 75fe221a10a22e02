//! The 3D hand's line contacts under the twirling gait.
//!
//! twirl-core's [`AxialHandLayout`](twirl_core::finger::AxialHandLayout)
//! keeps a fingertip cylinder flat on a face only in the posture (q1, q2,
//! -q2), the distal link along the bar; the contact's height along the bar
//! then follows from the tip's distance to joint 1's axis. A three-joint
//! finger cannot also hold a height: the gait's set points hold each
//! fingertip's polar angle phi about their origin (its height, for a
//! fingertip level with the origin), and a fingertip held at a fixed height
//! while its distance to joint 1's axis changes tilts its cylinder into or
//! off the face, a point contact again. So in 3D the gait's phi stiffness
//! is dropped (the gait's bias has no phi component for a level
//! fingertip) and a distal-link hold keeps the cylinder along the bar
//! instead; the contact's height drifts by the few millimetres the sector
//! asks (at most 5 mm, tested in `hand_setup`), which a 70 mm line contact
//! does not mind.

use nalgebra::Vector3;
use twirl_servo::force_servo::{DistalHold, FingerSetpoint};

/// Gains of the distal-link hold along the bar.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineContactGains {
    /// N m/rad: 0.05, the planar stand-in's wrist hold. Against a 1 N
    /// contact force 6 cm from joint 3 (0.06 N m) it tilts the cylinder
    /// by well under a degree before the face takes over.
    pub stiffness_nm_per_rad: f32,
    /// N m s/rad: 5e-4 (explicit damping on the light distal link is
    /// stable below about 2e-3 with the default armature, measured in this
    /// simulator).
    pub damping_nms_per_rad: f32,
}

impl Default for LineContactGains {
    fn default() -> Self {
        Self {
            stiffness_nm_per_rad: 0.05,
            damping_nms_per_rad: 5e-4,
        }
    }
}

/// Frees each set point's height (k_phi = 0) and holds the distal link
/// along `along_bar[f]` (each finger's distal direction at rest: along the
/// bar, pointing from its end toward the middle).
pub fn hold_line_contacts(
    setpoints: &mut [FingerSetpoint; 3],
    along_bar: &[Vector3<f32>; 3],
    gains: LineContactGains,
) {
    for (s, direction) in setpoints.iter_mut().zip(along_bar) {
        s.spherical.stiffness.z = 0.0;
        s.distal = Some(DistalHold {
            direction: *direction,
            stiffness_nm_per_rad: gains.stiffness_nm_per_rad,
            damping_nms_per_rad: gains.damping_nms_per_rad,
        });
    }
}
