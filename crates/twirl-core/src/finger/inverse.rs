//! Closed-form inverse kinematics for the two layouts.
//!
//! *Stanford/JPL* (joints 2 and 3 parallel, joint 1 not parallel to them):
//! joints 2 and 3 move the tip in a plane perpendicular to their axis;
//! joint 1 turns that plane. Joint 1's angle comes from requiring the plane
//! to pass through the target, `A cos q1 + B sin q1 = C`, which has two
//! solutions `q1 = atan2(B, A) +- acos(C / sqrt(A^2 + B^2))`; then joints 2
//! and 3 solve a two-link problem in the plane (law of cosines), with an
//! [`ElbowBranch`] choosing the sign of the joint 3 bend.
//!
//! Of the two joint 1 solutions the one nearer zero (larger cos q1) is
//! used, and the other only if the target is out of reach from the first.
//! With joint 2 on joint 1's axis (the project's constructors) both reach
//! the same set, and the second is the first turned by about half a turn
//! with joint 2 mirrored: a real finger's joint 1 limits exclude it.
//!
//! *Planar* (all axes parallel): three joints for a tip position in the
//! plane are redundant, so the call also takes the distal link's direction.
//! The wrist (joint 3) is then the target less the distal link, joints 1
//! and 2 solve the two-link problem for it, and joint 3 makes up the
//! heading.
//!
//! Targets are world points of the nominal contact (what
//! [`FingerGeometry::kinematics`] returns as `tip`). Returned angles are
//! wrapped into (-pi, pi].

use nalgebra::Vector3;

use super::error::{InverseKinematicsError, Layout};
use super::geometry::{FingerGeometry, MIN_LINK_LENGTH_M};
use super::kinematics::rotation_about;
use crate::angle::wrap_angle;
use crate::finite::check_vector;
use crate::trig::sin_cos;

/// Largest |a x b| for two unit axes counted parallel.
pub const PARALLEL_TOLERANCE: f32 = 1e-4;

/// How far (m) a planar finger's target may lie off the plane its tip
/// sweeps.
pub const PLANE_TOLERANCE_M: f32 = 1e-5;

/// Relative slack at the reach limits: a target this far outside (times the
/// reach) is placed on the boundary rather than refused, so that targets
/// computed by forward kinematics at full stretch round-trip.
const REACH_SLACK: f32 = 1e-5;

/// Which way the two-link part of the finger bends.
///
/// The bend is the angle from the first link's direction to the second's
/// (Stanford/JPL: links 2 and 3, bent at joint 3; planar: links 1 and 2,
/// bent at joint 2), right-handed about the joint axis. For a finger
/// straight at zero angles it is that joint's angle. A positive bend moves
/// the tip toward the pad side, as a finger curls.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ElbowBranch {
    /// Bend in [0, pi]: curled toward the pad.
    Flexed,
    /// Bend in [-pi, 0]: bent back, away from the pad (the Stanford/JPL
    /// default hand's twirling posture).
    Extended,
}

impl ElbowBranch {
    /// The other branch.
    pub fn other(self) -> Self {
        match self {
            Self::Flexed => Self::Extended,
            Self::Extended => Self::Flexed,
        }
    }
}

fn wrong(expected: Layout, reason: &'static str) -> InverseKinematicsError {
    InverseKinematicsError::WrongLayout { expected, reason }
}

fn parallel(a: &Vector3<f32>, b: &Vector3<f32>) -> bool {
    a.cross(b).norm() <= PARALLEL_TOLERANCE && a.dot(b) > 0.0
}

/// Component of `v` perpendicular to unit `axis`.
fn in_plane(v: &Vector3<f32>, axis: &Vector3<f32>) -> Vector3<f32> {
    v - axis * axis.dot(v)
}

/// A reach failure of the two-link solve: (distance, min, max).
type Reach = (f32, f32, f32);

/// Angles (qa, qb) about unit `axis` such that
/// `Rot(axis, qa) (first + Rot(axis, qb) second)` has the in-plane part of
/// `target`. Both links need an in-plane length of at least
/// `MIN_LINK_LENGTH_M` (checked by the callers).
fn two_link(
    axis: &Vector3<f32>,
    first: &Vector3<f32>,
    second: &Vector3<f32>,
    target: &Vector3<f32>,
    elbow: ElbowBranch,
) -> Result<(f32, f32), Reach> {
    let f = in_plane(first, axis);
    let la = f.norm();
    let e1 = f / la;
    let e2 = axis.cross(&e1);
    let s = in_plane(second, axis);
    let (sx, sy) = (s.dot(&e1), s.dot(&e2));
    let lb = s.norm();
    let (tx, ty) = (target.dot(&e1), target.dot(&e2));
    let distance = libm::sqrtf(tx * tx + ty * ty);
    let (min, max) = ((la - lb).abs(), la + lb);
    let slack = REACH_SLACK * max;
    if distance > max + slack || distance < min - slack {
        return Err((distance, min, max));
    }
    let cos_bend = ((distance * distance - la * la - lb * lb) / (2.0 * la * lb)).clamp(-1.0, 1.0);
    let bend = match elbow {
        ElbowBranch::Flexed => libm::acosf(cos_bend),
        ElbowBranch::Extended => -libm::acosf(cos_bend),
    };
    let (sb, cb) = sin_cos(bend);
    let first_angle = libm::atan2f(ty, tx) - libm::atan2f(lb * sb, la + lb * cb);
    let second_zero = libm::atan2f(sy, sx);
    Ok((wrap_angle(first_angle), wrap_angle(bend - second_zero)))
}

fn out_of_reach(target: &Vector3<f32>, (distance, min, max): Reach) -> InverseKinematicsError {
    InverseKinematicsError::OutOfReach {
        target: (*target).into(),
        distance,
        min,
        max,
    }
}

fn check_links(
    links: [&Vector3<f32>; 2],
    axis: &Vector3<f32>,
    expected: Layout,
) -> Result<(), InverseKinematicsError> {
    if links
        .iter()
        .any(|l| in_plane(l, axis).norm() < MIN_LINK_LENGTH_M)
    {
        return Err(wrong(
            expected,
            "the two links bent by the elbow need a length across their joint axis",
        ));
    }
    Ok(())
}

const TARGET_FIELDS: [&str; 3] = ["target.x", "target.y", "target.z"];

impl FingerGeometry {
    /// Joint angles placing the nominal contact at `target` (world, m), for
    /// a Stanford/JPL-layout finger; closed form, see the module docs for
    /// the branch choices.
    ///
    /// Errors: non-finite target; [`WrongLayout`] unless joints 2 and 3
    /// are parallel (same sense) and joint 1 is not parallel to them;
    /// [`OutOfPlane`] or [`OutOfReach`] outside the workspace; a geometry
    /// [`validate`](Self::validate) rejects.
    ///
    /// [`WrongLayout`]: InverseKinematicsError::WrongLayout
    /// [`OutOfPlane`]: InverseKinematicsError::OutOfPlane
    /// [`OutOfReach`]: InverseKinematicsError::OutOfReach
    pub fn inverse_kinematics_stanford_jpl(
        &self,
        target: &Vector3<f32>,
        elbow: ElbowBranch,
    ) -> Result<[f32; 3], InverseKinematicsError> {
        self.validate()?;
        check_vector(target, TARGET_FIELDS)?;
        let [j1, j2, j3] = &self.joints;
        let layout = Layout::StanfordJpl;
        let a1 = j1.axis;
        let a = j2.axis;
        if !parallel(&a, &j3.axis) {
            return Err(wrong(layout, "joints 2 and 3 must be parallel"));
        }
        if a1.cross(&a).norm() < 1e3 * PARALLEL_TOLERANCE {
            return Err(wrong(layout, "joint 1 must not be parallel to joint 2"));
        }
        check_links([&j2.link, &j3.link], &a, layout)?;

        let p = self
            .base_rotation
            .inverse_transform_vector(&(target - self.base_position));
        let k = a1.dot(&a);
        let along_a1 = a1.dot(&p);
        let h = a.dot(&(j1.link + j2.link + j3.link));
        let ca = a.dot(&p) - k * along_a1;
        let cb = a1.cross(&a).dot(&p);
        let rhs = h - k * along_a1;
        let radius = libm::sqrtf(ca * ca + cb * cb);
        let scale = p.norm() + j1.link.norm() + j2.link.norm() + j3.link.norm();
        let candidates = if radius <= 1e-6 * scale {
            // Target on joint 1's axis (or its plane family degenerate):
            // every q1 turns the plane through it, or none does.
            if rhs.abs() > PLANE_TOLERANCE_M {
                return Err(InverseKinematicsError::OutOfPlane {
                    target: (*target).into(),
                    offset: rhs.abs(),
                });
            }
            [0.0, 0.0]
        } else {
            // Near tangency f32 rounding of a reachable target can leave
            // |rhs| a hair above the radius: accept PLANE_TOLERANCE_M.
            if rhs.abs() > radius + PLANE_TOLERANCE_M {
                return Err(InverseKinematicsError::OutOfPlane {
                    target: (*target).into(),
                    offset: rhs.abs() - radius,
                });
            }
            let centre = libm::atan2f(cb, ca);
            let half = libm::acosf((rhs / radius).clamp(-1.0, 1.0));
            let (q_plus, q_minus) = (wrap_angle(centre + half), wrap_angle(centre - half));
            let (_, c_plus) = sin_cos(q_plus);
            let (_, c_minus) = sin_cos(q_minus);
            if c_plus >= c_minus {
                [q_plus, q_minus]
            } else {
                [q_minus, q_plus]
            }
        };
        let mut failure = None;
        for q1 in candidates {
            let (s, c) = sin_cos(q1);
            let v = rotation_about(&a1, s, c).tr_mul(&p) - j1.link;
            match two_link(&a, &j2.link, &j3.link, &v, elbow) {
                Ok((q2, q3)) => return Ok([q1, q2, q3]),
                Err(reach) => failure = failure.or(Some(reach)),
            }
        }
        // Both candidates failed: report the preferred one.
        Err(out_of_reach(target, failure.unwrap_or((0.0, 0.0, 0.0))))
    }

    /// Joint angles placing the nominal contact at `target` (world, m) with
    /// the distal link pointing along `distal_direction` (world; only its
    /// part across the joint axes counts), for a planar-layout finger.
    ///
    /// Errors: non-finite inputs; [`WrongLayout`] unless all three axes
    /// are parallel (same sense); [`HeadingAlongAxis`] for a direction
    /// along the axes; [`OutOfPlane`] for a target more than
    /// [`PLANE_TOLERANCE_M`] off the tip's plane; [`OutOfReach`] when the
    /// wrist point is outside joints 1 and 2's annulus; a geometry
    /// [`validate`](Self::validate) rejects.
    ///
    /// [`WrongLayout`]: InverseKinematicsError::WrongLayout
    /// [`HeadingAlongAxis`]: InverseKinematicsError::HeadingAlongAxis
    /// [`OutOfPlane`]: InverseKinematicsError::OutOfPlane
    /// [`OutOfReach`]: InverseKinematicsError::OutOfReach
    pub fn inverse_kinematics_planar(
        &self,
        target: &Vector3<f32>,
        distal_direction: &Vector3<f32>,
        elbow: ElbowBranch,
    ) -> Result<[f32; 3], InverseKinematicsError> {
        self.validate()?;
        check_vector(target, TARGET_FIELDS)?;
        check_vector(
            distal_direction,
            [
                "distal_direction.x",
                "distal_direction.y",
                "distal_direction.z",
            ],
        )?;
        let [j1, j2, j3] = &self.joints;
        let layout = Layout::Planar;
        let a = j1.axis;
        if !parallel(&a, &j2.axis) || !parallel(&a, &j3.axis) {
            return Err(wrong(layout, "all three joint axes must be parallel"));
        }
        check_links([&j1.link, &j2.link], &a, layout)?;

        let p = self
            .base_rotation
            .inverse_transform_vector(&(target - self.base_position));
        let offset = a.dot(&p) - a.dot(&(j1.link + j2.link + j3.link));
        if offset.abs() > PLANE_TOLERANCE_M {
            return Err(InverseKinematicsError::OutOfPlane {
                target: (*target).into(),
                offset: offset.abs(),
            });
        }
        // Scaled by its largest component first, so that huge finite
        // directions do not overflow.
        let largest = distal_direction.amax();
        let dir = in_plane(
            &self
                .base_rotation
                .inverse_transform_vector(&(distal_direction / largest)),
            &a,
        );
        let dir_norm = dir.norm();
        if largest == 0.0 || dir_norm <= 1e-3 || !dir_norm.is_finite() {
            return Err(InverseKinematicsError::HeadingAlongAxis {
                distal_direction: (*distal_direction).into(),
            });
        }
        let distal = in_plane(&j3.link, &a);
        let heading = libm::atan2f(distal.cross(&dir).dot(&a), distal.dot(&dir));
        let (s, c) = sin_cos(heading);
        let wrist = p - rotation_about(&a, s, c) * j3.link;
        let (q1, q2) = two_link(&a, &j1.link, &j2.link, &wrist, elbow)
            .map_err(|reach| out_of_reach(target, reach))?;
        Ok([q1, q2, wrap_angle(heading - q1 - q2)])
    }
}
