//! Planar grasp statics in the polar representation (section 2, eqs 1-13).
//!
//! Three point contacts with friction on a polygonal cross-section (Figure
//! 2-1). Finger 2 holds its position; finger 1 applies F1r > 0 along the line
//! toward finger 2, its perpendicular component F1theta being a reaction;
//! finger 3 applies a fully specified disturbance F3. Three equilibrium
//! equations, three unknowns: [`solve_grasp`].
//!
//! Conventions (twirl's, not always the printed ones): normals point into
//! the object; tangents are normals rotated +90 degrees; angles are
//! counterclockwise positive; force angles are `atan2(F.t, F.n)`; `r_i`
//! points from finger 2 to finger i. The closed forms of eqs 8-12 are
//! re-derived in this convention in [`PolarGrasp`] (the printed eq 9 uses
//! outward normals, and eq 10 is garbled: finger 2 there comes from eq 3,
//! `F2 = -(F1 + F3)`).
//!
//! Figure 2-2's claim, "with equal coefficients of friction, the first
//! finger to slip will be on the side of the object with two fingers", is
//! exact for the paper's example, a parallel-edged bar with finger 1
//! directly opposite finger 2: a tangential disturbance at finger 3 then
//! reaches only the finger on finger 3's face. With finger 1 offset by
//! `alpha1` and finger 3 on its face, finger 2 takes `sin^2(alpha1)` of the
//! disturbance and finger 1 `cos^2(alpha1)`, so the claim can fail (it did
//! at `alpha1` = 20 degrees, mu = 0.85). The tests check both statements.
//!
//! ```
//! use nalgebra::Vector2;
//! use twirl_core::statics::{Contact, ContactState, Finger, GraspLoad, solve_grasp};
//!
//! let c = |x, y, ny| Contact::new(Vector2::new(x, y), Vector2::new(0.0, ny), 0.4);
//! // A parallel-edged bar 25 mm thick: fingers 1 and 3 on top, finger 2 below.
//! let contacts = [c(0.0, 0.025, -1.0)?, c(0.0, 0.0, 1.0)?, c(0.03, 0.025, -1.0)?];
//! let s = solve_grasp(&contacts, &GraspLoad { f1r: 2.0, f3: Vector2::new(0.2, -0.8) })?;
//! assert!((s.finger(Finger::One).force_angle.to_degrees() + 30.1).abs() < 0.05);
//! assert_eq!(s.finger(Finger::Two).state, ContactState::Sticks);
//! assert_eq!(s.breaking_fingers().collect::<Vec<_>>(), [Finger::One]);
//! # Ok::<(), twirl_core::statics::StaticsError>(())
//! ```

// `!(x > 0.0)` is deliberate throughout: it refuses NaN along with the rest.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod closed_form;
mod contact;
mod error;
mod face;
mod grasp;
mod grasp_solve;
mod planar;
mod slip_rotation;
mod sweep;
mod two_finger;

pub use closed_form::PolarGrasp;
pub use contact::{
    Contact, ContactState, NORMAL_TOLERANCE, SLIP_RELATIVE_TOLERANCE, SlideDirection,
};
pub use error::StaticsError;
pub use face::{Face, FaceContact, MIN_FACE_LENGTH};
pub use grasp::{Finger, FingerForce, GraspLoad, GraspSolution};
pub use grasp_solve::{MIN_FINGER_SEPARATION, MIN_PUSH_COSINE, solve_grasp, solve_grasp_along};
pub use slip_rotation::{
    RotatedGrasp, SCAN_STEP, SlipRotationError, SlipRotationModel, predict_slip_rotation,
};
pub use sweep::{F3Sample, f3_sweep, rotation_sweep};
pub use two_finger::{opposition_angle, two_finger_grasp_holds, two_finger_normals_admit};
