//! The bar's pose in the twirling plane from the fingertips alone (joint
//! sensors, no tactile sensing): the paper's "constraints from the finger
//! tip locations in space could be used to determine the attitude and
//! position of the object".
//!
//! The host gives, each tick, the three fingertip centres (forward
//! kinematics of the sensed joint angles, projected into the twirling
//! plane with [`TwirlPlane`]) and each fingertip body's angle about the
//! bar's axis; it says which face each finger holds ([`PoseEstimator::land`],
//! [`PoseEstimator::release`], as the gait puts fingers down and lifts
//! them). The estimator knows the section ([`Section`]: a regular polygon
//! or a rectangle) and r_f.
//!
//! # The model
//!
//! A fingertip is a cylinder of radius r_f along the bar's axis; its
//! centre `p` on face `i` (outward normal `u_i`, at distance `d_i` from
//! the bar's centre `c`) satisfies `u_i . (p - c) = d_i + r_f`: one scalar
//! constraint per touching finger. Its contact's place along the face, `s`
//! (from the face's midpoint along its counter-clockwise tangent `t_i`), is
//! `t_i . (p - c)`. Rolling without slip, a fingertip that turns by
//! `d psi` while the bar turns by `d phi` moves its contact along the face
//! by `r_f (d psi - d phi)`: a pivot whose fingertip turns with the bar
//! keeps its contact; a fingertip held still while the bar turns about it
//! rolls it by `-r_f d phi`.
//!
//! # What is observable when
//!
//! - **Two fingers on one face** (at least
//!   [`PoseEstimatorConfig::min_pair_separation_m`] apart), whatever the
//!   third does: the angle, from the line through their centres (parallel
//!   to the face: r_f shifts both alike), chosen within 90 degrees of the
//!   last estimate.
//! - **Any finger on a face**: given the angle, the position across that
//!   face (along its normal): the centre is `d_i + r_f` behind the
//!   fingertip. A finger on the opposite face gives it again; the estimate
//!   averages them, and [`PoseEstimate::residual_m`] shows how far they
//!   disagree (a face separation other than the section's).
//! - **All fingers on one parallel face pair** (the twirl's usual grasp:
//!   one finger on a face, two on the opposite one): angle and position
//!   across the faces as above; the position **along** the faces is not
//!   observable (sliding the bar along its faces between fixed fingertips
//!   changes no constraint). It is carried: each finger's contact place is
//!   rolled by its fingertip's turn relative to the bar, and the centre
//!   along the faces is the mean of `t . p - s` over the fingers held since
//!   they were anchored. Slip breaks the rolling model; it shows as
//!   [`PoseEstimate::along_spread_m`] (the fingers' reckonings disagree)
//!   and as error along the faces, reported as
//!   [`Observability::along`] = [`Source::Carried`] with
//!   [`PoseEstimate::along_carried_m`], never mixed into the observable
//!   error.
//! - **One finger on each of two parallel faces (1+1)**, the roll of a
//!   regrasp: the position across the faces. The fingertips alone do not
//!   give the angle: their line fixes it only through its tilt from the
//!   face normal, `cos a = (d_i + d_j + 2 r_f) / |p_1 - p_2|`, two
//!   solutions, and none at all (a flat minimum) when the fingertips face
//!   each other, as a pinch's do. With both contacts' places carried
//!   (anchored before this tick), the estimator reckons the angle from the
//!   line's direction instead: in the bar's frame the line runs from one
//!   place to the other and across the faces' separation, the places roll
//!   by `-r_f d phi` with the bar's turn, and the turn that makes the two
//!   directions agree is the bar's (about `1 + 2 r_f / |p_1 - p_2|` per
//!   radian, well conditioned). That rests on the no-slip model, so it is
//!   reported [`Source::Carried`]: a slip of `e` along a face turns it by
//!   about `e / |p_1 - p_2|` until a same-face pair measures it again
//!   (tested: 1 mm over a 60-degree roll, about 0.02 rad). Otherwise (a
//!   finger that has just landed) the angle is held.
//! - **Fingers on faces with non-parallel normals** (a hexagon's
//!   neighbouring faces): given the angle, the whole centre; each contact's
//!   place along its face is re-anchored from it, which ends the drift
//!   along the faces. Three fingers on three different faces would fix the
//!   angle too; the estimator does not solve that case and holds the angle
//!   unless a same-face pair gives it.
//! - **A finger that lands** ([`PoseEstimator::land`]) adds its face
//!   constraint at once; its contact place is anchored from the estimate at
//!   the next update, so a landing carries the place along the faces
//!   forward without adding knowledge of it.
//! - **No finger on a face**: everything is held.
//!
//! # What a fingertip tactile sensor adds
//!
//! Where the fingertip is touched does not move any constraint above: a
//! round fingertip's centre is r_f from its face wherever on the fingertip
//! the contact sits, and the contact's place on the *face* (what the
//! position along the faces needs) is on the bar's surface, which no
//! fingertip sensor sees. What tactile sensing does give the estimator is
//! whether a finger touches at all: the simulator's controller anchors a
//! landing finger only once its sensor feels the bar (twirl-sim's
//! `gait.tactile.estimate_on_touch`), so a fingertip hovering just off its
//! face after an open-loop landing is never taken for a contact.
//!
//! [`PoseEstimate::error_against`] splits an estimate's error against a
//! true pose into the angle, the across and the along parts, so that a
//! run's report can bound the observable error and show the drift apart.
//!
//! ```
//! use nalgebra::Vector2;
//! use twirl_servo::pose_estimate::{PlanarPose, PoseEstimator, PoseEstimatorConfig, Section, Source};
//!
//! // The 40 mm hexagon, r_f 5 mm: finger 0 on face 0 (bottom), 1 and 2 on face 3.
//! let config = PoseEstimatorConfig::new(Section::hexagon(0.04), 0.005);
//! let initial = PlanarPose { centre_m: Vector2::zeros(), angle_rad: 0.0 };
//! let mut estimator = PoseEstimator::new(config, initial, [Some(0), Some(3), Some(3)])?;
//! // The bar has moved 1 mm up: the fingertips show it.
//! let tips = [
//!     Vector2::new(0.0, -0.025 + 0.001),
//!     Vector2::new(-0.005, 0.025 + 0.001),
//!     Vector2::new(0.005, 0.025 + 0.001),
//! ];
//! let e = estimator.update(&tips, &[0.0; 3])?;
//! assert!((e.pose.centre_m.y - 0.001).abs() < 1e-6);
//! assert_eq!(e.observability.along, Source::Carried);
//! # Ok::<(), twirl_servo::pose_estimate::PoseEstimateError>(())
//! ```

mod error;
mod estimator;
mod section;

pub use error::PoseEstimateError;
pub use estimator::{
    Observability, PlanarPose, PoseErrorSplit, PoseEstimate, PoseEstimator, PoseEstimatorConfig,
    Source, TwirlPlane,
};
pub use section::{Section, SectionFace};

/// The most faces a regular section may have.
pub const MAX_FACES: usize = 64;

#[cfg(test)]
mod tests;
