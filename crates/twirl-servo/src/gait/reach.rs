//! The fingers' reachable workspace, checked before a set point is
//! commanded: a gait's set point whose target no posture within the
//! joint limits reaches is refused, naming the finger and the target,
//! instead of being left to drive a joint into its stop.
//!
//! The check is the finger's closed-form inverse kinematics
//! ([`FingerGeometry::inverse_kinematics_stanford_jpl_within`],
//! [`FingerGeometry::inverse_kinematics_planar_within`]), either elbow, on
//! the point the set point holds the fingertip to
//! ([`FingerSetpoint::held_point`]: eq 14 inverted in the stiff components,
//! the fingertip's own coordinate in the others). What counts as the
//! target:
//! - a set point with no stiffness holds the finger to no place (only its
//!   bias force acts), so it is not checked;
//! - a planar finger cannot leave its plane: the target's component along
//!   its joint axes is a force it presses with, so the target is taken in
//!   the plane through the fingertip, and its distal link at the set
//!   point's distal hold (or where it points now, without one);
//! - a set point whose origin does not resolve (no object estimate for
//!   an object-centre origin, a fingertip origin on the finger itself) is
//!   not checked: the servo refuses it itself
//!   ([`ForceServo::resolve_origin`]).
//!
//! ```
//! use nalgebra::Vector3;
//! use twirl_core::finger::StanfordJplPalmLayout;
//! use twirl_core::spherical::SphericalSetpoint;
//! use twirl_servo::force_servo::{FingerSetpoint, ForceServo, HandInput, Origin, ServoConfig};
//! use twirl_servo::gait::{GaitError, Reach, Workspace};
//!
//! let palm = StanfordJplPalmLayout::default();
//! let servo = ForceServo::new(palm.hand().unwrap(), ServoConfig::default()).unwrap();
//! let q = palm.nominal_joint_angles().unwrap();
//! let pose = servo.sense(&HandInput::new(q, [[0.0; 3]; 3])).unwrap();
//! let workspace = Workspace::new(Reach::StanfordJpl, Some(palm.joint_limits)).unwrap();
//! // Each finger held 1 m from its own fingertip: out of any finger's reach.
//! let far = [0, 1, 2].map(|f| {
//!     let tip = pose.kinematics[f].tip;
//!     let mut s = SphericalSetpoint::IDLE;
//!     s.r_o = 1.0;
//!     s.phi_o = core::f32::consts::FRAC_PI_2;
//!     s.stiffness = Vector3::repeat(100.0);
//!     FingerSetpoint::new(Origin::World(tip), s)
//! });
//! let refused = workspace.check(servo.hand(), &pose, &far, None);
//! assert!(matches!(refused, Err(GaitError::Unreachable { finger: 0, .. })));
//! ```

use core::f32::consts::PI;

use nalgebra::{Rotation3, Vector3};
use twirl_core::finger::{
    ElbowBranch, FingerGeometry, FingerKinematics, GeometryError, HandGeometry,
    InverseKinematicsError, JointLimits,
};

use super::error::GaitError;
use crate::force_servo::{FingerSetpoint, ForceServo, HandPose, ObjectEstimate};

/// Which closed-form inverse kinematics the hand's fingers take.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reach {
    /// Three parallel joints in the twirling plane (the planar stand-in).
    Planar,
    /// Joint 1 across the parallel joints 2 and 3 (the Stanford/JPL
    /// finger, on one palm).
    StanfordJpl,
}

/// The hand's workspace: its fingers' kind and, where the hand has them,
/// its joint limits (the same for every finger).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Workspace {
    reach: Reach,
    limits: JointLimits,
}

impl Workspace {
    /// The workspace of fingers of kind `reach`, within `limits` (`None`:
    /// the joints turn freely and only the links' reach counts).
    ///
    /// # Errors
    /// [`GaitError::Config`] naming the first limit that is not finite or
    /// is above its upper bound.
    pub fn new(reach: Reach, limits: Option<JointLimits>) -> Result<Self, GaitError> {
        let limits = limits.unwrap_or(JointLimits::UNLIMITED);
        limits.validate().map_err(|e| match e {
            GeometryError::NotFinite { field, value }
            | GeometryError::OutOfRange { field, value } => GaitError::Config { field, value },
            _ => GaitError::Config {
                field: "joint_limits.lower_rad[0]",
                value: limits.lower_rad[0],
            },
        })?;
        Ok(Self { reach, limits })
    }

    /// Checks every finger's set point against its workspace, at the hand's
    /// pose of this tick (origins resolved as the servo resolves them, with
    /// the object estimate `object` when one is given).
    ///
    /// # Errors
    /// [`GaitError::Unreachable`] for the first finger whose target no
    /// posture within the limits reaches; [`GaitError::SetPoint`] for a set
    /// point whose target cannot be formed.
    pub fn check(
        &self,
        hand: &HandGeometry,
        pose: &HandPose,
        setpoints: &[FingerSetpoint; 3],
        object: Option<&ObjectEstimate>,
    ) -> Result<(), GaitError> {
        for (finger, setpoint) in setpoints.iter().enumerate() {
            if setpoint.spherical.stiffness == Vector3::zeros() {
                continue;
            }
            let Ok((origin, _)) =
                ForceServo::resolve_origin(finger, &setpoint.origin, pose, object)
            else {
                continue;
            };
            let kinematics = &pose.kinematics[finger];
            let target = setpoint
                .held_point(&origin, &kinematics.tip)
                .map_err(|source| GaitError::SetPoint { finger, source })?;
            let geometry = &hand.fingers[finger];
            let reached = match self.reach {
                Reach::StanfordJpl => geometry.inverse_kinematics_stanford_jpl_within(
                    &target,
                    ElbowBranch::Extended,
                    &self.limits,
                ),
                Reach::Planar => self.planar(
                    geometry,
                    &target,
                    kinematics,
                    setpoint.distal.map(|d| d.direction),
                ),
            };
            if let Err(source) = reached {
                return Err(GaitError::Unreachable {
                    finger,
                    target: target.into(),
                    source,
                });
            }
        }
        Ok(())
    }

    /// A planar finger's posture for `target`: its distal link is held
    /// softly (a wrist moment, or nothing), so the target is reachable if
    /// any heading of the distal link places it, tried from the held
    /// heading and the present one out round the circle. The error is the
    /// held (or present) heading's.
    fn planar(
        &self,
        geometry: &FingerGeometry,
        target: &Vector3<f32>,
        kinematics: &FingerKinematics,
        held: Option<Vector3<f32>>,
    ) -> Result<[f32; 3], InverseKinematicsError> {
        let axis = kinematics.joint_axes[0];
        let in_plane = target - axis * axis.dot(&(target - kinematics.tip));
        let first = held.unwrap_or(kinematics.distal_direction);
        let solve = |distal: &Vector3<f32>| {
            geometry.inverse_kinematics_planar_within(
                &in_plane,
                distal,
                ElbowBranch::Extended,
                &self.limits,
            )
        };
        let first_error = match solve(&first) {
            Ok(q) => return Ok(q),
            Err(e) => e,
        };
        let half = PLANAR_HEADINGS as i32 / 2;
        let headings = core::iter::once(kinematics.distal_direction).chain(
            (1..=half).flat_map(|i| [i, -i]).map(|i| {
                let turn = Rotation3::from_axis_angle(
                    &nalgebra::Unit::new_unchecked(axis),
                    i as f32 * (2.0 * PI / PLANAR_HEADINGS as f32),
                );
                turn * first
            }),
        );
        for distal in headings {
            if let Ok(q) = solve(&distal) {
                return Ok(q);
            }
        }
        Err(first_error)
    }
}

/// How many distal headings, evenly round the circle, a planar finger's
/// target is tried with: 5 degrees apart.
const PLANAR_HEADINGS: u32 = 72;

#[cfg(test)]
mod tests {
    use super::*;
    use core::f32::consts::FRAC_PI_2;
    use twirl_core::finger::{PlanarHandLayout, StanfordJplPalmLayout};
    use twirl_core::spherical::SphericalSetpoint;

    use crate::force_servo::{HandInput, Origin, ServoConfig};

    /// A servo on `hand` and its pose at the joint angles `q`.
    fn posed(hand: HandGeometry, q: [[f32; 3]; 3]) -> (ForceServo, HandPose) {
        let servo = ForceServo::new(hand, ServoConfig::default()).unwrap();
        let pose = servo.sense(&HandInput::new(q, [[0.0; 3]; 3])).unwrap();
        (servo, pose)
    }

    /// The planar stand-in touching the bar at its nominal contacts.
    fn planar() -> (ForceServo, HandPose) {
        let layout = PlanarHandLayout::default();
        let hand = layout.hand().unwrap();
        let targets = layout.nominal_tip_targets();
        let q = [0, 1, 2].map(|f| {
            let (tip, normal) = targets[f];
            hand.fingers[f]
                .inverse_kinematics_planar(&tip, &normal, ElbowBranch::Extended)
                .unwrap()
        });
        posed(hand, q)
    }

    /// The palm hand in its twirling posture.
    fn palm() -> (StanfordJplPalmLayout, ForceServo, HandPose) {
        let layout = StanfordJplPalmLayout::default();
        let (servo, pose) = posed(
            layout.hand().unwrap(),
            layout.nominal_joint_angles().unwrap(),
        );
        (layout, servo, pose)
    }

    /// Set points holding each fingertip `offset` (world, m) from where it
    /// is, stiff in every direction.
    fn held_at(pose: &HandPose, offset: [Vector3<f32>; 3]) -> [FingerSetpoint; 3] {
        [0, 1, 2].map(|f| {
            let target = pose.kinematics[f].tip + offset[f];
            // The origin 2 cm beyond the target along x: r_o = 0.02, at
            // theta = 0 in the equatorial plane (the target is origin - r).
            let mut s = SphericalSetpoint::IDLE;
            s.r_o = 0.02;
            s.phi_o = FRAC_PI_2;
            s.stiffness = Vector3::repeat(500.0);
            FingerSetpoint::new(Origin::World(target + Vector3::new(0.02, 0.0, 0.0)), s)
        })
    }

    #[test]
    fn set_points_where_the_fingertips_are_pass() {
        let (servo, pose) = planar();
        let w = Workspace::new(Reach::Planar, None).unwrap();
        let sp = held_at(&pose, [Vector3::zeros(); 3]);
        assert_eq!(w.check(servo.hand(), &pose, &sp, None), Ok(()));
        let (layout, servo, pose) = palm();
        let w = Workspace::new(Reach::StanfordJpl, Some(layout.joint_limits)).unwrap();
        let sp = held_at(&pose, [Vector3::zeros(); 3]);
        assert_eq!(w.check(servo.hand(), &pose, &sp, None), Ok(()));
    }

    #[test]
    fn a_target_beyond_the_links_is_refused_naming_the_finger() {
        let (servo, pose) = planar();
        let w = Workspace::new(Reach::Planar, None).unwrap();
        let mut offset = [Vector3::zeros(); 3];
        // Finger 1's base is 0.12 m from the centre: 0.3 m out in the
        // plane is past its 0.12 m of links whichever way they point.
        offset[1] = Vector3::new(0.3, 0.0, 0.0);
        let sp = held_at(&pose, offset);
        let refused = w.check(servo.hand(), &pose, &sp, None).unwrap_err();
        let GaitError::Unreachable {
            finger,
            target,
            source,
        } = refused
        else {
            panic!("{refused:?}");
        };
        assert_eq!(finger, 1);
        let expected = pose.kinematics[1].tip + offset[1];
        assert!(
            (Vector3::from(target) - expected).norm() < 1e-5,
            "{target:?}"
        );
        assert!(
            matches!(source, InverseKinematicsError::OutOfReach { .. }),
            "{source:?}"
        );
        let message = std::string::ToString::to_string(&refused);
        assert!(
            message.starts_with("finger 1 set point refused"),
            "{message}"
        );
        assert!(message.contains("out of reach"), "{message}");
    }

    #[test]
    fn a_planar_target_off_the_plane_is_its_press_and_counts_in_the_plane() {
        let (servo, pose) = planar();
        let w = Workspace::new(Reach::Planar, None).unwrap();
        let sp = held_at(&pose, [Vector3::new(0.0, 0.0, 0.05); 3]);
        assert_eq!(w.check(servo.hand(), &pose, &sp, None), Ok(()));
    }

    #[test]
    fn only_the_stiff_components_of_a_target_count() {
        let (servo, pose) = planar();
        let w = Workspace::new(Reach::Planar, None).unwrap();
        let mut sp = held_at(&pose, [Vector3::new(0.3, 0.0, 0.0); 3]);
        // No stiffness at all: a pure force, held to no place.
        for s in &mut sp {
            s.spherical.stiffness = Vector3::zeros();
            s.spherical.bias = Vector3::new(1.0, 0.0, 0.0);
        }
        assert_eq!(w.check(servo.hand(), &pose, &sp, None), Ok(()));
        // A radius far off with no radial stiffness: the fingertip's own
        // radius is held, and the angles point at where it is.
        let mut sp = held_at(&pose, [Vector3::zeros(); 3]);
        for s in &mut sp {
            s.spherical.r_o = 0.5;
            s.spherical.stiffness.x = 0.0;
        }
        assert_eq!(w.check(servo.hand(), &pose, &sp, None), Ok(()));
        for s in &mut sp {
            s.spherical.stiffness.x = 500.0;
        }
        assert!(matches!(
            w.check(servo.hand(), &pose, &sp, None),
            Err(GaitError::Unreachable { finger: 0, .. })
        ));
    }

    #[test]
    fn the_palm_hand_refuses_a_target_outside_its_joint_limits() {
        let (layout, servo, pose) = palm();
        // Finger 2's fingertip swung round its joint 1 axis by 60 degrees,
        // past the +-40 degree range: reachable without the limits.
        let f = 2;
        let k = &pose.kinematics[f];
        let axis = k.joint_axes[0];
        let turn =
            Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), 60f32.to_radians());
        let swung = k.joint_positions[0] + turn * (k.tip - k.joint_positions[0]);
        let mut offset = [Vector3::zeros(); 3];
        offset[f] = swung - k.tip;
        let sp = held_at(&pose, offset);
        let free = Workspace::new(Reach::StanfordJpl, None).unwrap();
        assert_eq!(free.check(servo.hand(), &pose, &sp, None), Ok(()));
        let limited = Workspace::new(Reach::StanfordJpl, Some(layout.joint_limits)).unwrap();
        let refused = limited.check(servo.hand(), &pose, &sp, None);
        assert!(
            matches!(
                refused,
                Err(GaitError::Unreachable {
                    finger: 2,
                    source: InverseKinematicsError::OutsideJointLimits(_),
                    ..
                })
            ),
            "{refused:?}"
        );
    }

    #[test]
    fn bad_limits_are_a_configuration_error_naming_the_field() {
        let mut limits = JointLimits::UNLIMITED;
        limits.lower_rad[1] = f32::NAN;
        let e = Workspace::new(Reach::Planar, Some(limits)).unwrap_err();
        assert!(
            matches!(e, GaitError::Config { field, .. } if field.contains("lower_rad[1]")),
            "{e:?}"
        );
        let mut limits = JointLimits::UNLIMITED;
        limits.lower_rad[2] = 1.0;
        limits.upper_rad[2] = 0.5;
        let e = Workspace::new(Reach::Planar, Some(limits)).unwrap_err();
        assert!(
            matches!(e, GaitError::Config { field, .. } if field.contains("upper_rad[2]")),
            "{e:?}"
        );
    }
}
