//! Errors of the contact-location force analysis.

use core::fmt;

use super::jacobian::ContactLocation;
use crate::finger::KinematicsError;
use crate::finite::{NotFinite, write_out_of_range};

crate::finite::input_error_enum! {
    /// Why an actual contact force (eq 22) or its analysis could not be
    /// computed.
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub enum ContactError {
        not_finite: "`\"contact.length\"`, `\"desired_force.y\"`...",
        out_of_range: "`\"contact.radius\"` < 0, `\"max_condition\"` < 1",
        /// The contact Jacobian J' is singular, or nearly: its condition number
        /// (largest over smallest singular value; infinite when exactly
        /// singular) exceeds the analysis' `max_condition`. Near such a contact
        /// the joint torques fix no finite force; this is the singular point of
        /// section 4, reported instead of huge numbers.
        Singular {
            /// The contact, when the call knew it.
            contact: Option<ContactLocation>,
            /// The condition number of J'.
            condition: f32,
        },
        /// Finite inputs gave a result too large for f32.
        Overflow {
            /// The quantity that overflowed.
            field: &'static str,
        },
        /// The finger's kinematics failed.
        Kinematics(KinematicsError),
    }
}

impl fmt::Display for ContactError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::NotFinite { field, value } => NotFinite { field, value }.fmt(f),
            Self::OutOfRange { field, value } => write_out_of_range(f, field, value),
            Self::Singular {
                contact: Some(c),
                condition,
            } => write!(
                f,
                "the fingertip is singular at the contact l_f = {} m, theta_c = {} rad, \
                 r_f = {} m (condition number {condition})",
                c.length, c.angle, c.radius
            ),
            Self::Singular {
                contact: None,
                condition,
            } => write!(
                f,
                "actual_jacobian is singular (condition number {condition})"
            ),
            Self::Overflow { field } => write!(f, "{field} overflowed f32"),
            Self::Kinematics(e) => write!(f, "{e}"),
        }
    }
}

impl core::error::Error for ContactError {}

impl From<KinematicsError> for ContactError {
    fn from(e: KinematicsError) -> Self {
        Self::Kinematics(e)
    }
}
