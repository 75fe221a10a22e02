//! Joint limits: the range each joint may turn through, checked before a
//! posture is commanded and reported when a finger reaches one.
//!
//! Angles are those of [`FingerGeometry::kinematics`] and inverse
//! kinematics, wrapped to (-pi, pi]; a range is `lower..=upper` in that
//! interval.

use core::f32::consts::PI;
use core::fmt;

use nalgebra::Vector3;

use super::error::{GeometryError, InverseKinematicsError};
use super::geometry::FingerGeometry;
use super::inverse::ElbowBranch;

/// Field names of the limits, for errors.
const LOWER_FIELDS: [&str; 3] = ["lower_rad[0]", "lower_rad[1]", "lower_rad[2]"];
const UPPER_FIELDS: [&str; 3] = ["upper_rad[0]", "upper_rad[1]", "upper_rad[2]"];

/// The range of each of a finger's three joints, rad (joint 1 first).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// Least angle of each joint, rad (>= -pi).
    pub lower_rad: [f32; 3],
    /// Greatest angle of each joint, rad (<= pi, >= the lower).
    pub upper_rad: [f32; 3],
}

/// Which end of its range a joint is at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LimitSide {
    /// Inside its range.
    #[default]
    Free,
    /// At (or past) its lower limit.
    Lower,
    /// At (or past) its upper limit.
    Upper,
}

/// A joint angle outside its range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimitError {
    /// The joint, 1, 2 or 3.
    pub joint: usize,
    /// Its angle, rad.
    pub angle: f32,
    /// Its range, rad.
    pub lower: f32,
    /// Its range, rad.
    pub upper: f32,
}

impl fmt::Display for JointLimitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "joint {} angle {} rad is outside its limits {}..{} rad",
            self.joint, self.angle, self.lower, self.upper
        )
    }
}

impl core::error::Error for JointLimitError {}

impl Default for JointLimits {
    /// No limit: every joint free through (-pi, pi].
    fn default() -> Self {
        Self::UNLIMITED
    }
}

impl JointLimits {
    /// Every joint free through [-pi, pi].
    pub const UNLIMITED: Self = Self {
        lower_rad: [-PI; 3],
        upper_rad: [PI; 3],
    };

    /// Checks every limit is finite, within [-pi, pi], and no lower above
    /// its upper; the error names `lower_rad[j]` or `upper_rad[j]`.
    pub fn validate(&self) -> Result<(), GeometryError> {
        for j in 0..3 {
            let (lo, hi) = (self.lower_rad[j], self.upper_rad[j]);
            super::geometry::check_ranges(&[
                (LOWER_FIELDS[j], lo, -PI, PI),
                (UPPER_FIELDS[j], hi, lo, PI),
            ])?;
        }
        Ok(())
    }

    /// `Ok` if every angle is within its range (a NaN angle is not).
    pub fn check(&self, q: &[f32; 3]) -> Result<(), JointLimitError> {
        for (j, &angle) in q.iter().enumerate() {
            let (lower, upper) = (self.lower_rad[j], self.upper_rad[j]);
            if !(lower..=upper).contains(&angle) {
                return Err(JointLimitError {
                    joint: j + 1,
                    angle,
                    lower,
                    upper,
                });
            }
        }
        Ok(())
    }

    /// The angles clamped into their ranges, with the first joint that
    /// needed it as an error (`None` when none did). A NaN angle clamps to
    /// the middle of its range.
    pub fn clamp(&self, q: &[f32; 3]) -> ([f32; 3], Option<JointLimitError>) {
        let first = self.check(q).err();
        let clamped = core::array::from_fn(|j| {
            let (lo, hi) = (self.lower_rad[j], self.upper_rad[j]);
            if q[j].is_nan() {
                0.5 * (lo + hi)
            } else {
                q[j].clamp(lo, hi)
            }
        });
        (clamped, first)
    }

    /// Which joints are within `tolerance_rad` of (or past) a limit.
    pub fn at_limit(&self, q: &[f32; 3], tolerance_rad: f32) -> [LimitSide; 3] {
        core::array::from_fn(|j| {
            if q[j] <= self.lower_rad[j] + tolerance_rad {
                LimitSide::Lower
            } else if q[j] >= self.upper_rad[j] - tolerance_rad {
                LimitSide::Upper
            } else {
                LimitSide::Free
            }
        })
    }
}

impl FingerGeometry {
    /// [`FingerGeometry::inverse_kinematics_stanford_jpl`] within joint
    /// limits: the posture of `elbow` if it lies within `limits`, else the
    /// other elbow's if that does, else
    /// [`InverseKinematicsError::OutsideJointLimits`] naming the preferred
    /// posture's first joint out of range. Never commands a posture the
    /// joints cannot take.
    pub fn inverse_kinematics_stanford_jpl_within(
        &self,
        target: &Vector3<f32>,
        elbow: ElbowBranch,
        limits: &JointLimits,
    ) -> Result<[f32; 3], InverseKinematicsError> {
        limits.validate()?;
        let preferred = self.inverse_kinematics_stanford_jpl(target, elbow)?;
        let Err(outside) = limits.check(&preferred) else {
            return Ok(preferred);
        };
        match self.inverse_kinematics_stanford_jpl(target, elbow.other()) {
            Ok(q) if limits.check(&q).is_ok() => Ok(q),
            _ => Err(InverseKinematicsError::OutsideJointLimits(outside)),
        }
    }

    /// [`FingerGeometry::inverse_kinematics_planar`] within joint limits,
    /// as [`FingerGeometry::inverse_kinematics_stanford_jpl_within`].
    pub fn inverse_kinematics_planar_within(
        &self,
        target: &Vector3<f32>,
        distal_direction: &Vector3<f32>,
        elbow: ElbowBranch,
        limits: &JointLimits,
    ) -> Result<[f32; 3], InverseKinematicsError> {
        limits.validate()?;
        let preferred = self.inverse_kinematics_planar(target, distal_direction, elbow)?;
        let Err(outside) = limits.check(&preferred) else {
            return Ok(preferred);
        };
        match self.inverse_kinematics_planar(target, distal_direction, elbow.other()) {
            Ok(q) if limits.check(&q).is_ok() => Ok(q),
            _ => Err(InverseKinematicsError::OutsideJointLimits(outside)),
        }
    }
}
