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
//!
//! ```
//! use twirl_core::contact::{ForceErrorAnalysis, StabilityClass};
//! use twirl_core::finger::{HandGeometry, StanfordJplHandLayout};
//!
//! // The default thumb pressing the bar with 1 N along the face normal.
//! let layout = StanfordJplHandLayout::default();
//! let thumb = HandGeometry::default().fingers[0];
//! let (_, normal) = layout.nominal_contacts()[0];
//! let a = ForceErrorAnalysis::new(&thumb, &layout.nominal_joint_angles()[0], &normal)?;
//! // Bent back by 45 degrees: a contact offset is pulled back (Figure 4-2).
//! let pad = thumb.fingertip_radius;
//! assert_eq!(a.stability(0.0, pad)?.class, StabilityClass::Convergent);
//! // The singular point, r_f cot 45 deg = 5 mm from joint 3, is far behind
//! // the nominal contact at l_f = 50 mm.
//! let singular = a.singular_point(0.0, pad)?.unwrap();
//! assert!((singular - 0.005).abs() < 1e-4);
//! # Ok::<(), twirl_core::contact::ContactError>(())
//! ```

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
