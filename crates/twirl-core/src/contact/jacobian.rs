//! Where the object touches the cylindrical fingertip, and the contact
//! Jacobian J' there (Figure 4-1).

use nalgebra::{Matrix3, Vector3};

use super::error::ContactError;
use crate::finger::{FingerGeometry, FingerKinematics, point_jacobian};
use crate::finite::{all_finite, check_values};
use crate::trig::sin_cos;

/// A contact on the distal link's cylinder (Figure 4-1).
///
/// The point is `joint_3 + length d + radius (cos(angle) pad + sin(angle)
/// (d x pad))`, with `d` the distal direction and `pad` the pad direction
/// of [`FingerKinematics`]: theta_c = 0 is the pad, the side a positive
/// joint 3 angle curls toward, and theta_c grows right-handedly about `d`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLocation {
    /// l_f: distance along the distal link from joint 3, m (any finite
    /// value; the fingertip spans 0..`distal_length`).
    pub length: f32,
    /// theta_c: angle about the distal link from the pad, rad.
    pub angle: f32,
    /// r_f: the fingertip cylinder's radius, m (>= 0).
    pub radius: f32,
}

impl ContactLocation {
    /// The contact the servo assumes (section 4): r_f = 0 at the finger's
    /// nominal l_f (the `tip` of [`FingerKinematics`]).
    pub fn assumed(finger: &FingerGeometry) -> Self {
        Self {
            length: finger.contact_length(),
            angle: 0.0,
            radius: 0.0,
        }
    }

    /// A contact on the surface of `finger`'s fingertip (its
    /// `fingertip_radius`) at `length` (m) and `angle` (rad).
    pub fn on_fingertip(finger: &FingerGeometry, length: f32, angle: f32) -> Self {
        Self {
            length,
            angle,
            radius: finger.fingertip_radius,
        }
    }

    pub(crate) fn check(&self) -> Result<(), ContactError> {
        check_values([
            ("contact.length", self.length),
            ("contact.angle", self.angle),
            ("contact.radius", self.radius),
        ])?;
        if self.radius < 0.0 {
            return Err(ContactError::OutOfRange {
                field: "contact.radius",
                value: self.radius,
            });
        }
        Ok(())
    }
}

/// The contact point and its Jacobian.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactKinematics {
    /// The contact point (world, m).
    pub point: Vector3<f32>,
    /// J' = d point / d q (m/rad) of eq 22, the point held fixed on the distal link:
    /// column i is `axis_i x (point - joint_i)`.
    pub jacobian: Matrix3<f32>,
    /// Unit outward normal of the fingertip's surface at the contact (the
    /// direction of theta_c from the centre line).
    pub normal: Vector3<f32>,
}

impl FingerKinematics {
    /// Eq. 22's J': the contact Jacobian for a contact at `contact` on this
    /// posture's fingertip (section 4, Figure 4-1). With
    /// [`ContactLocation::assumed`] it equals `self.jacobian`.
    ///
    /// Errors: a non-finite contact coordinate or a negative radius.
    pub fn contact(&self, contact: &ContactLocation) -> Result<ContactKinematics, ContactError> {
        contact.check()?;
        let (s, c) = sin_cos(contact.angle);
        let d = self.distal_direction;
        let normal = self.pad_direction * c + d.cross(&self.pad_direction) * s;
        let point = self.joint_positions[2] + d * contact.length + normal * contact.radius;
        let jacobian = point_jacobian(&self.joint_axes, &self.joint_positions, &point);
        if all_finite(&point) && all_finite(&jacobian) {
            Ok(ContactKinematics {
                point,
                jacobian,
                normal,
            })
        } else {
            Err(ContactError::Overflow {
                field: "contact point",
            })
        }
    }

    /// d J' / d l_f: how the contact Jacobian changes as the contact slides
    /// along the fingertip (column i is `axis_i x d`).
    pub(crate) fn contact_jacobian_along_length(&self) -> Matrix3<f32> {
        let d = self.distal_direction;
        Matrix3::from_columns(&[
            self.joint_axes[0].cross(&d),
            self.joint_axes[1].cross(&d),
            self.joint_axes[2].cross(&d),
        ])
    }
}
