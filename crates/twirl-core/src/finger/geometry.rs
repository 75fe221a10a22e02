//! A finger described by data: a base pose and three revolute joints.

use nalgebra::{Matrix3, Rotation3, Vector3};

use super::error::GeometryError;
use crate::finite::{check_entries, check_values, check_vector};

/// How far from 1 a joint axis' length (and the base rotation from
/// orthonormal) may be.
pub const AXIS_UNIT_TOLERANCE: f32 = 1e-5;

/// Shortest usable distal link (joint 3 to the nominal contact), m.
pub const MIN_LINK_LENGTH_M: f32 = 1e-6;

/// Smallest |axis_3 x distal direction| for which the pad direction is
/// defined.
pub const MIN_DISTAL_SINE: f32 = 1e-3;

/// One revolute joint and the link it drives.
///
/// Both vectors are in the frame of the link before the joint (the base
/// frame for joint 1) *at zero joint angles*. Since every link frame
/// coincides with the base frame at zero angles, this is the same as
/// writing them all in the base frame with the finger at zero angles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Joint {
    /// Unit rotation axis; a positive angle turns the link right-handedly
    /// about it.
    pub axis: Vector3<f32>,
    /// Offset from this joint to the next joint, m; for joint 3, from joint
    /// 3 to the nominal contact (the servo's fingertip point, on the distal
    /// link's centre line at l_f).
    pub link: Vector3<f32>,
}

/// A three-revolute serial finger, with a cylindrical fingertip.
///
/// Forward kinematics (`q` the joint angles, `Rot(a, q)` the rotation by `q`
/// about unit axis `a`, `R_0` the base rotation):
///
/// ```text
/// R_i = R_{i-1} Rot(axis_i, q_i)          joint i's axis in world: R_{i-1} axis_i
/// p_1 = base_position                     p_{i+1} = p_i + R_i link_i
/// ```
///
/// and `p_4` is the nominal contact. The distal link (link 3) is a cylinder
/// of radius `fingertip_radius` whose centre line runs from joint 3 along
/// `joints[2].link` for `distal_length`; the nominal contact sits on that
/// centre line at l_f = `|joints[2].link|`.
///
/// The *pad* is the side of the fingertip toward which a positive joint 3
/// angle moves the tip: the direction `axis_3 x link_3` (normalised). The
/// angle theta_c around the fingertip (section 4) is measured from the pad,
/// right-handedly about the distal direction.
///
/// All fields are public so that a simulator can build the same chain; use
/// [`FingerGeometry::validate`] after editing them. The constructors
/// [`FingerGeometry::stanford_jpl`] and [`FingerGeometry::planar`] build the
/// two layouts of the project.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FingerGeometry {
    /// Joint 1's position in world, m.
    pub base_position: Vector3<f32>,
    /// World from base frame.
    pub base_rotation: Rotation3<f32>,
    /// Joints 1, 2, 3 from the base out.
    pub joints: [Joint; 3],
    /// Length of the distal link's centre line from joint 3 to the
    /// fingertip's end, m (>= l_f).
    pub distal_length: f32,
    /// r_f: radius of the cylindrical fingertip, m (>= 0).
    pub fingertip_radius: f32,
}

const AXIS_FIELDS: [[&str; 3]; 3] = [
    ["joints[0].axis.x", "joints[0].axis.y", "joints[0].axis.z"],
    ["joints[1].axis.x", "joints[1].axis.y", "joints[1].axis.z"],
    ["joints[2].axis.x", "joints[2].axis.y", "joints[2].axis.z"],
];
const LINK_FIELDS: [[&str; 3]; 3] = [
    ["joints[0].link.x", "joints[0].link.y", "joints[0].link.z"],
    ["joints[1].link.x", "joints[1].link.y", "joints[1].link.z"],
    ["joints[2].link.x", "joints[2].link.y", "joints[2].link.z"],
];

/// `Ok` if every `(field, value, min, max)` has a finite value in
/// [min, max].
pub(crate) fn check_ranges(fields: &[(&'static str, f32, f32, f32)]) -> Result<(), GeometryError> {
    for &(field, value, min, max) in fields {
        check_values([(field, value)])?;
        if !(min..=max).contains(&value) {
            return Err(GeometryError::OutOfRange { field, value });
        }
    }
    Ok(())
}

impl FingerGeometry {
    /// l_f: distance from joint 3 to the nominal contact along the distal
    /// link, m (`|joints[2].link|`).
    pub fn contact_length(&self) -> f32 {
        self.joints[2].link.norm()
    }

    /// Checks that every number is finite, the axes are unit vectors, the
    /// base rotation is proper, the distal link has a defined direction and
    /// pad, `distal_length >= l_f` and `fingertip_radius >= 0`.
    pub fn validate(&self) -> Result<(), GeometryError> {
        check_vector(
            &self.base_position,
            ["base_position.x", "base_position.y", "base_position.z"],
        )?;
        check_entries("base_rotation", self.base_rotation.matrix().iter())?;
        let m = self.base_rotation.matrix();
        let gram = m.transpose() * m - Matrix3::identity();
        let deviation = gram.amax().max((m.determinant() - 1.0).abs());
        if deviation > AXIS_UNIT_TOLERANCE * 10.0 {
            return Err(GeometryError::BaseRotationNotProper { deviation });
        }
        let names = AXIS_FIELDS.iter().zip(&LINK_FIELDS);
        for (joint_number, (joint, (axis, link))) in (1..).zip(self.joints.iter().zip(names)) {
            check_vector(&joint.axis, *axis)?;
            check_vector(&joint.link, *link)?;
            let norm = joint.axis.norm();
            if (norm - 1.0).abs() > AXIS_UNIT_TOLERANCE {
                return Err(GeometryError::AxisNotUnit {
                    joint: joint_number,
                    norm,
                });
            }
        }
        check_ranges(&[
            ("distal_length", self.distal_length, 0.0, f32::MAX),
            ("fingertip_radius", self.fingertip_radius, 0.0, f32::MAX),
        ])?;
        let distal = self.joints[2].link;
        let contact_length = distal.norm();
        let sine_to_axis = if contact_length > 0.0 {
            self.joints[2].axis.cross(&distal).norm() / contact_length
        } else {
            0.0
        };
        if contact_length < MIN_LINK_LENGTH_M || sine_to_axis < MIN_DISTAL_SINE {
            return Err(GeometryError::DegenerateDistalLink {
                contact_length,
                sine_to_axis,
            });
        }
        if self.distal_length < contact_length * (1.0 - 1e-6) {
            return Err(GeometryError::DistalShorterThanContact {
                distal_length: self.distal_length,
                contact_length,
            });
        }
        Ok(())
    }
}
