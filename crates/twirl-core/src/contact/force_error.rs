//! The force a finger actually applies when the contact is not where the
//! servo assumes (eqs 21-22).

use nalgebra::{Matrix3, Vector3};

use super::error::ContactError;
use super::jacobian::ContactLocation;
use crate::finger::{FingerGeometry, FingerKinematics, KinematicsError, joint_torques};
use crate::finite::{all_finite, check_entries};

/// Default largest condition number of J' for which eq 22 is evaluated.
///
/// Near the fingertip's singular point the actual force grows like the
/// condition number. At the default hand's posture cond(J') is 7 at the
/// nominal contact and passes 30 within about 3 mm of the singular point,
/// where the force is already about 20 times F_d; nearer contacts report
/// [`ContactError::Singular`] instead of such numbers.
pub const DEFAULT_MAX_CONDITION: f32 = 30.0;

/// The 2-norm condition number of `m`: largest over smallest singular
/// value; infinite for a singular matrix, and for a non-finite one.
pub fn condition_number(m: &Matrix3<f32>) -> f32 {
    if !all_finite(m) {
        return f32::INFINITY;
    }
    let sv = m.singular_values_unordered();
    let (max, min) = (sv.max(), sv.min());
    if min > 0.0 && max.is_finite() {
        max / min
    } else {
        f32::INFINITY
    }
}

fn check_max_condition(max_condition: f32) -> Result<(), ContactError> {
    if max_condition.is_nan() || max_condition < 1.0 {
        return Err(ContactError::OutOfRange {
            field: "max_condition",
            value: max_condition,
        });
    }
    Ok(())
}

/// F = J'^-T tau, refused when cond(J') > `max_condition`; returns the
/// force and the condition number.
fn force_from_torques(
    actual_jacobian: &Matrix3<f32>,
    torques: &Vector3<f32>,
    max_condition: f32,
    contact: Option<ContactLocation>,
) -> Result<(Vector3<f32>, f32), ContactError> {
    let condition = condition_number(actual_jacobian);
    let singular = ContactError::Singular { contact, condition };
    if condition > max_condition {
        return Err(singular);
    }
    // LU with pivoting rather than an inverse: the inverse's determinant
    // overflows f32 for fingers far larger than a hand's, LU does not.
    let force = actual_jacobian
        .transpose()
        .lu()
        .solve(torques)
        .ok_or(singular)?;
    if all_finite(&force) {
        Ok((force, condition))
    } else {
        Err(ContactError::Overflow {
            field: "actual force",
        })
    }
}

/// Eq. 22: the force F_a = J'^-T J^T F_d a finger actually applies at a
/// contact with Jacobian `actual_jacobian` (J', at the actual posture and
/// contact) when its joints carry the torques of eq 21, J^T F_d, computed
/// for `desired_force` (F_d, N) with `assumed_jacobian` (J, at the
/// commanded posture and the assumed contact); N.
///
/// Errors: non-finite inputs; `max_condition` < 1 or NaN;
/// [`ContactError::Singular`] (with `contact: None`) when cond(J') exceeds
/// `max_condition`.
pub fn actual_force(
    assumed_jacobian: &Matrix3<f32>,
    actual_jacobian: &Matrix3<f32>,
    desired_force: &Vector3<f32>,
    max_condition: f32,
) -> Result<Vector3<f32>, ContactError> {
    check_max_condition(max_condition)?;
    check_entries("actual_jacobian", actual_jacobian.iter())?;
    let torques = joint_torques(assumed_jacobian, desired_force).map_err(desired_field)?;
    force_from_torques(actual_jacobian, &torques, max_condition, None).map(|(f, _)| f)
}

/// Names the force argument as the analysis' callers wrote it.
fn desired_field(e: KinematicsError) -> ContactError {
    match e {
        KinematicsError::NotFinite { field, value } => ContactError::NotFinite {
            field: match field {
                "force.x" => "desired_force.x",
                "force.y" => "desired_force.y",
                "force.z" => "desired_force.z",
                "jacobian" => "assumed_jacobian",
                other => other,
            },
            value,
        },
        other => ContactError::Kinematics(other),
    }
}

/// The actual force at one contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActualForce {
    /// The contact point (world, m).
    pub point: Vector3<f32>,
    /// F_a, the force the fingertip applies there (world, N).
    pub force: Vector3<f32>,
    /// cond(J') at the contact.
    pub condition: f32,
}

/// Section 4's experiment for one finger posture: the torques that the
/// servo computes for a desired force at the assumed contact (eq 21), and
/// the forces those torques apply at other contacts (eq 22), assuming fixed
/// point contacts without slip and the same joint angles throughout.
///
/// ```
/// use nalgebra::Vector3;
/// use twirl_core::contact::{ContactLocation, ForceErrorAnalysis};
/// use twirl_core::finger::{HandGeometry, StanfordJplHandLayout};
///
/// let layout = StanfordJplHandLayout::default();
/// let finger = HandGeometry::default().fingers[0];
/// let (_, normal) = layout.nominal_contacts()[0];
/// // Press the bar with 1 N at the nominal posture.
/// let analysis =
///     ForceErrorAnalysis::new(&finger, &layout.nominal_joint_angles()[0], &normal).unwrap();
/// // The real contact is on the pad, 1 cm nearer the tip.
/// let contact = ContactLocation::on_fingertip(&finger, 0.06, 0.0);
/// let f = analysis.actual_force(&contact).unwrap().force;
/// assert!(f.dot(&normal) < 1.0); // a longer lever: less force
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceErrorAnalysis {
    kinematics: FingerKinematics,
    desired_force: Vector3<f32>,
    joint_torques: Vector3<f32>,
    max_condition: f32,
    nominal_length: f32,
    fingertip_radius: f32,
    distal_length: f32,
}

impl ForceErrorAnalysis {
    /// Eq. 21 at joint angles `q` (rad): the joint torques J^T F_d for
    /// `desired_force` (F_d, N) at `finger`'s assumed contact (r_f = 0 at
    /// its nominal l_f), with [`DEFAULT_MAX_CONDITION`].
    ///
    /// Errors: non-finite angles or force (`"desired_force.x"`...), or a
    /// geometry the finger's kinematics rejects.
    pub fn new(
        finger: &FingerGeometry,
        q: &[f32; 3],
        desired_force: &Vector3<f32>,
    ) -> Result<Self, ContactError> {
        let kinematics = finger.kinematics(q)?;
        let joint_torques = kinematics
            .joint_torques(desired_force)
            .map_err(desired_field)?;
        Ok(Self {
            kinematics,
            desired_force: *desired_force,
            joint_torques,
            max_condition: DEFAULT_MAX_CONDITION,
            nominal_length: finger.contact_length(),
            fingertip_radius: finger.fingertip_radius,
            distal_length: finger.distal_length,
        })
    }

    /// The same analysis refusing contacts whose cond(J') exceeds
    /// `max_condition` (>= 1).
    pub fn with_max_condition(self, max_condition: f32) -> Result<Self, ContactError> {
        check_max_condition(max_condition)?;
        Ok(Self {
            max_condition,
            ..self
        })
    }

    /// The posture's kinematics (J is its `jacobian`).
    pub fn kinematics(&self) -> &FingerKinematics {
        &self.kinematics
    }

    /// F_d, N.
    pub fn desired_force(&self) -> Vector3<f32> {
        self.desired_force
    }

    /// The joint torques of eq 21, N m.
    pub fn joint_torques(&self) -> Vector3<f32> {
        self.joint_torques
    }

    /// The largest cond(J') evaluated.
    pub fn max_condition(&self) -> f32 {
        self.max_condition
    }

    /// The finger's nominal l_f, m.
    pub fn nominal_length(&self) -> f32 {
        self.nominal_length
    }

    /// The finger's r_f, m.
    pub fn fingertip_radius(&self) -> f32 {
        self.fingertip_radius
    }

    /// The finger's distal length (the fingertip spans l in
    /// 0..`distal_length`), m.
    pub fn distal_length(&self) -> f32 {
        self.distal_length
    }

    /// Eq. 22 at this posture: the force the torques of eq 21 apply at
    /// `contact`.
    ///
    /// Errors: a bad contact (non-finite, negative radius) or
    /// [`ContactError::Singular`] naming it.
    pub fn actual_force(&self, contact: &ContactLocation) -> Result<ActualForce, ContactError> {
        let at = self.kinematics.contact(contact)?;
        let (force, condition) = force_from_torques(
            &at.jacobian,
            &self.joint_torques,
            self.max_condition,
            Some(*contact),
        )?;
        Ok(ActualForce {
            point: at.point,
            force,
            condition,
        })
    }
}
