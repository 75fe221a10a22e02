//! The force servo's errors.

use core::fmt;

use twirl_core::finger::{HandGeometryError, KinematicsError};
use twirl_core::finite::NotFinite;
use twirl_core::spherical::SphericalError;

/// What went wrong for one finger in a servo tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ServoErrorKind {
    /// Forward kinematics or J^T failed (a non-finite joint angle, ...).
    Kinematics(KinematicsError),
    /// The spherical force failed (a bad set point, the fingertip on its
    /// origin, ...).
    Spherical(SphericalError),
    /// `Origin::Fingertip(index)` names the finger itself or no finger.
    OriginFinger {
        /// The index given.
        index: usize,
    },
    /// `Origin::ObjectCentre` without an object estimate in the input.
    NoObjectEstimate,
    /// A joint velocity, an object estimate or a distal hold that is not
    /// finite, or a negative distal gain.
    Input {
        /// Which input.
        field: &'static str,
        /// Its value.
        value: f32,
    },
}

impl From<NotFinite> for ServoErrorKind {
    fn from(NotFinite { field, value }: NotFinite) -> Self {
        Self::Input { field, value }
    }
}

/// A servo tick failed for `finger`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoError {
    /// 0, 1 or 2.
    pub finger: usize,
    /// Why.
    pub kind: ServoErrorKind,
}

impl fmt::Display for ServoError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "fingers[{}]: ", self.finger)?;
        match self.kind {
            ServoErrorKind::Kinematics(e) => write!(f, "{e}"),
            ServoErrorKind::Spherical(e) => write!(f, "{e}"),
            ServoErrorKind::OriginFinger { index } => {
                write!(
                    f,
                    "origin = Fingertip({index}): must name another finger (0-2)"
                )
            }
            ServoErrorKind::NoObjectEstimate => {
                write!(
                    f,
                    "origin = ObjectCentre but the input has no object estimate"
                )
            }
            ServoErrorKind::Input { field, value } => {
                write!(f, "{field} = {value}: must be finite (gains >= 0)")
            }
        }
    }
}

impl core::error::Error for ServoError {}

/// The servo's configuration is unusable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoConfigError {
    /// Which field.
    pub field: &'static str,
    /// Its value.
    pub value: f32,
}

impl fmt::Display for ServoConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {}: must be finite and > 0", self.field, self.value)
    }
}

impl core::error::Error for ServoConfigError {}

/// Why a [`ForceServo`](super::ForceServo) could not be built.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ForceServoSetupError {
    /// A finger's geometry is unusable.
    Hand(HandGeometryError),
    /// The configuration is unusable.
    Config(ServoConfigError),
}

impl core::fmt::Display for ForceServoSetupError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Hand(e) => write!(f, "hand: {e}"),
            Self::Config(e) => write!(f, "servo config: {e}"),
        }
    }
}

impl core::error::Error for ForceServoSetupError {}
