//! Force errors from cylindrical fingertips and unknown contact location
//! (section 4, eqs 21-22).
//!
//! The servo assumes the object touches each finger at a point fixed on the
//! distal link's centre line (r_f = 0, l_f = 5 cm) and sets joint torques
//! for a desired force there (eq 21). The real fingertip is a cylinder of
//! radius r_f and the object may touch it anywhere along and around it
//! ([`ContactLocation`]: l_f, theta_c, r_f). Those torques then apply
//! another force (eq 22), found with the contact Jacobian J'
//! ([`FingerKinematics::contact`](crate::finger::FingerKinematics::contact)).
//!
//! [`ForceErrorAnalysis`] holds one posture's torques and answers: the
//! actual force at a contact; sweeps along and around the fingertip for
//! Figures 4-2 and 4-3; whether the posture is divergent or convergent and
//! where the fingertip's singular point is ([`stability`]).
//!
//! The planar stand-in cannot push along its joint axes, so its 3x3 J' is
//! singular everywhere and eq 22 reports [`ContactError::Singular`] for it:
//! section 4 is an analysis of the Stanford/JPL finger.

mod error;
mod force_error;
mod jacobian;
mod sampling;
pub mod stability;

pub use error::ContactError;
pub use force_error::{
    ActualForce, DEFAULT_MAX_CONDITION, ForceErrorAnalysis, actual_force, condition_number,
};
pub use jacobian::{ContactKinematics, ContactLocation};
pub use sampling::{ForceSample, ForceSweep};
pub use stability::{FingertipStability, NEUTRAL_BAND, StabilityClass};
