//! Errors of the spherical force maths.

use core::fmt;

use crate::finite::NotFinite;

/// Why a spherical coordinate, set point or force could not be computed.
///
/// `field` names the input as the caller wrote it (`"fingertip.x"`,
/// `"stiffness.theta"`, ...).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SphericalError {
    /// An input is NaN or infinite.
    NotFinite {
        /// The offending input.
        field: &'static str,
        /// Its value.
        value: f32,
    },
    /// A gain, distance or damping that must be >= 0 is negative.
    Negative {
        /// The offending input.
        field: &'static str,
        /// Its value.
        value: f32,
    },
    /// The polar angle set point `phi_o` lies outside [0, pi] (rad), where no
    /// point of the sphere sits.
    PolarAngleOutOfRange {
        /// The offending input.
        field: &'static str,
        /// Its value, rad.
        value: f32,
    },
    /// The fingertip sits on the origin (|r| below
    /// [`MIN_RADIUS_M`](super::MIN_RADIUS_M)): no direction is defined.
    FingertipAtOrigin {
        /// |r|, m.
        r: f32,
    },
    /// Finite inputs gave a result too large for f32 (huge gains or
    /// distances).
    Overflow {
        /// The quantity that overflowed.
        field: &'static str,
    },
}

impl fmt::Display for SphericalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::NotFinite { field, value } => NotFinite { field, value }.fmt(f),
            Self::Negative { field, value } => write!(f, "{field} must be >= 0, got {value}"),
            Self::PolarAngleOutOfRange { field, value } => {
                write!(f, "{field} must lie in [0, pi] rad, got {value}")
            }
            Self::FingertipAtOrigin { r } => write!(
                f,
                "r: the fingertip is at the origin (|r| = {r} m < {} m)",
                super::MIN_RADIUS_M
            ),
            Self::Overflow { field } => write!(f, "{field} overflowed f32"),
        }
    }
}

impl core::error::Error for SphericalError {}

crate::finite::from_not_finite!(SphericalError);
