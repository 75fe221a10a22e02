//! Forward kinematics, the Jacobian and the Jacobian-transpose map (eq 20).

use nalgebra::{Matrix3, Vector3};

use super::error::KinematicsError;
use super::geometry::FingerGeometry;
use crate::finite::{all_finite, check_entries, check_vector};
use crate::trig::sin_cos;

/// Rotation by the angle with sine `s` and cosine `c` about unit axis `a`
/// (Rodrigues).
pub(crate) fn rotation_about(a: &Vector3<f32>, s: f32, c: f32) -> Matrix3<f32> {
    let t = 1.0 - c;
    let (x, y, z) = (a.x, a.y, a.z);
    Matrix3::new(
        c + t * x * x,
        t * x * y - s * z,
        t * x * z + s * y,
        t * x * y + s * z,
        c + t * y * y,
        t * y * z - s * x,
        t * x * z - s * y,
        t * y * z + s * x,
        c + t * z * z,
    )
}

/// Jacobian of a point fixed on the distal link: column i is `axes[i] x
/// (point - positions[i])`.
pub(crate) fn point_jacobian(
    axes: &[Vector3<f32>; 3],
    positions: &[Vector3<f32>; 3],
    point: &Vector3<f32>,
) -> Matrix3<f32> {
    Matrix3::from_columns(&[
        axes[0].cross(&(point - positions[0])),
        axes[1].cross(&(point - positions[1])),
        axes[2].cross(&(point - positions[2])),
    ])
}

/// Everything the servo needs from one posture, computed together.
///
/// All vectors are in world coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FingerKinematics {
    /// The nominal contact (the servo's fingertip point: on the distal
    /// link's centre line at l_f from joint 3), m.
    pub tip: Vector3<f32>,
    /// J = d tip / d q (m/rad), the Jacobian of eq 20: column i is `joint_axes[i] x (tip -
    /// joint_positions[i])`.
    pub jacobian: Matrix3<f32>,
    /// Positions of joints 1, 2, 3, m (joint 1 is the base).
    pub joint_positions: [Vector3<f32>; 3],
    /// Unit axes of joints 1, 2, 3; also the columns of the distal link's
    /// angular-velocity Jacobian.
    pub joint_axes: [Vector3<f32>; 3],
    /// Unit direction of the distal link, from joint 3 toward the tip.
    pub distal_direction: Vector3<f32>,
    /// Unit direction from the distal centre line to the pad (theta_c = 0),
    /// perpendicular to `distal_direction`: `axis_3 x distal`, normalised.
    pub pad_direction: Vector3<f32>,
}

const Q_FIELDS: [&str; 3] = ["q[0]", "q[1]", "q[2]"];
const FORCE_FIELDS: [&str; 3] = ["force.x", "force.y", "force.z"];
const MOMENT_FIELDS: [&str; 3] = ["moment.x", "moment.y", "moment.z"];

impl FingerGeometry {
    /// Forward kinematics and the Jacobian J of eq 20 at joint angles `q`
    /// (rad), with one sine/cosine evaluation per joint.
    ///
    /// Errors: a non-finite angle (`"q[i]"`), or a geometry that
    /// [`validate`](Self::validate) rejects (checked only when the result
    /// comes out non-finite, to keep the servo tick cheap).
    ///
    /// ```
    /// use twirl_core::finger::FingerGeometry;
    /// let finger = FingerGeometry::planar_default_finger();
    /// let k = finger.kinematics(&[0.0, 0.0, 0.0]).unwrap();
    /// // Straight out along the base's x axis: 60 + 60 + 25 mm.
    /// assert!((k.tip.x - finger.base_position.x - 0.145).abs() < 1e-6);
    /// ```
    pub fn kinematics(&self, q: &[f32; 3]) -> Result<FingerKinematics, KinematicsError> {
        check_vector(&Vector3::from(*q), Q_FIELDS)?;
        let mut rotation = *self.base_rotation.matrix();
        let mut position = self.base_position;
        let mut joint_positions = [Vector3::zeros(); 3];
        let mut joint_axes = [Vector3::zeros(); 3];
        for (i, (joint, &angle)) in self.joints.iter().zip(q).enumerate() {
            let axis = rotation * joint.axis;
            joint_positions[i] = position;
            joint_axes[i] = axis;
            let (s, c) = sin_cos(angle);
            rotation = rotation_about(&axis, s, c) * rotation;
            position += rotation * joint.link;
        }
        let tip = position;
        let jacobian = point_jacobian(&joint_axes, &joint_positions, &tip);
        let distal = tip - joint_positions[2];
        let pad = joint_axes[2].cross(&distal);
        let k = FingerKinematics {
            tip,
            jacobian,
            joint_positions,
            joint_axes,
            distal_direction: distal / distal.norm(),
            pad_direction: pad / pad.norm(),
        };
        // One call per vector: a Chain of nalgebra iterators is not
        // unrolled and cost the servo tick about 10 % (callgrind, x86-64).
        let finite = all_finite(&k.tip)
            && all_finite(&k.jacobian)
            && all_finite(&k.distal_direction)
            && all_finite(&k.pad_direction);
        if finite {
            Ok(k)
        } else {
            self.validate()?;
            Err(KinematicsError::Overflow { field: "tip" })
        }
    }
}

/// Eq. 20 (and eq 21): joint torques tau = J^T F that make the fingertip
/// exert force `force` (N) on what it touches, for Jacobian `jacobian`
/// (m/rad); N m.
///
/// Errors: a non-finite force component (`"force.x"`...) or Jacobian entry
/// (`"jacobian"`), or a result too large for f32.
pub fn joint_torques(
    jacobian: &Matrix3<f32>,
    force: &Vector3<f32>,
) -> Result<Vector3<f32>, KinematicsError> {
    check_vector(force, FORCE_FIELDS)?;
    check_entries("jacobian", jacobian.iter())?;
    let tau = jacobian.tr_mul(force);
    if all_finite(&tau) {
        Ok(tau)
    } else {
        Err(KinematicsError::Overflow {
            field: "joint torques",
        })
    }
}

impl FingerKinematics {
    /// This posture with its contact moved to `point` (world, m), a point
    /// fixed on the distal link: `tip` becomes `point` and `jacobian` eq
    /// 22's J' there, so that [`joint_torques`](Self::joint_torques) and
    /// [`wrench_torques`](Self::wrench_torques) apply the force at the
    /// contact a tactile sensor found instead of at the assumed one (the
    /// force error of eqs 21-22 removed). Axes, joints and directions are
    /// unchanged.
    ///
    /// Errors: a non-finite coordinate of `point` (`"point"`).
    ///
    /// ```
    /// use twirl_core::finger::FingerGeometry;
    /// let finger = FingerGeometry::planar_default_finger();
    /// let k = finger.kinematics(&[0.3, 0.5, 0.4]).unwrap();
    /// // At the assumed contact, J' is J.
    /// assert_eq!(k.at_contact_point(&k.tip).unwrap().jacobian, k.jacobian);
    /// ```
    pub fn at_contact_point(&self, point: &Vector3<f32>) -> Result<Self, KinematicsError> {
        check_entries("point", point.iter())?;
        let jacobian = point_jacobian(&self.joint_axes, &self.joint_positions, point);
        if !all_finite(&jacobian) {
            return Err(KinematicsError::Overflow { field: "jacobian" });
        }
        Ok(Self {
            tip: *point,
            jacobian,
            ..*self
        })
    }

    /// Eq. 20 at this posture: tau = J^T F, N m (see [`joint_torques`]).
    pub fn joint_torques(&self, force: &Vector3<f32>) -> Result<Vector3<f32>, KinematicsError> {
        joint_torques(&self.jacobian, force)
    }

    /// The distal link's angular-velocity Jacobian, rad/s per rad/s: its
    /// columns are the joint axes.
    pub fn angular_jacobian(&self) -> Matrix3<f32> {
        Matrix3::from_columns(&self.joint_axes)
    }

    /// Eq. 20 extended to a wrench: tau = J^T F + W^T M, the torques that
    /// make the fingertip exert force `force` (N) at the tip and moment
    /// `moment` (N m) on what it touches, W being
    /// [`angular_jacobian`](Self::angular_jacobian). The planar stand-in
    /// uses M along the joint axes to steer its distal link.
    pub fn wrench_torques(
        &self,
        force: &Vector3<f32>,
        moment: &Vector3<f32>,
    ) -> Result<Vector3<f32>, KinematicsError> {
        check_vector(moment, MOMENT_FIELDS)?;
        let tau = self.joint_torques(force)? + self.angular_jacobian().tr_mul(moment);
        if all_finite(&tau) {
            Ok(tau)
        } else {
            Err(KinematicsError::Overflow {
                field: "joint torques",
            })
        }
    }
}
