//! The gait's errors.

use core::fmt;

use nalgebra::Rotation3;
use twirl_core::finger::InverseKinematicsError;
use twirl_core::finite::{NotFinite, check_entries};
use twirl_core::spherical::SphericalError;

use super::roles::Roles;

/// Why the gait refused a configuration or a tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GaitError {
    /// A configuration field out of its documented range.
    Config {
        /// The field.
        field: &'static str,
        /// Its value.
        value: f32,
    },
    /// A sensed value that is not finite.
    Senses {
        /// The field.
        field: &'static str,
        /// Its value.
        value: f32,
    },
    /// The fingertips are placed so that a needed direction is undefined
    /// (two fingertips on one spot, a chord along the bar's axis).
    Degenerate {
        /// What could not be found.
        what: &'static str,
    },
    /// A finite tick gave a set point the force servo would refuse, such
    /// as an angle overflowing f32 after a huge time step.
    SetPoint {
        /// The finger (0, 1, 2).
        finger: usize,
        /// What is wrong with its set point.
        source: SphericalError,
    },
    /// A set point's target lies outside its finger's reachable workspace
    /// (no posture within the joint limits reaches it): refused before it
    /// is commanded ([`Workspace::check`](super::Workspace::check)).
    Unreachable {
        /// The finger (0, 1, 2).
        finger: usize,
        /// The set point's Cartesian target, world, m.
        target: [f32; 3],
        /// Why the inverse kinematics found no posture.
        source: InverseKinematicsError,
    },
}

/// The checks both gaits' configurations share: the least landing time
/// within the most, the first roles a permutation of the fingers, a finite
/// orientation.
pub(super) fn check_shared(
    land_min_time_s: f32,
    land_max_time_s: f32,
    first_roles: &Roles,
    orientation: &Rotation3<f32>,
) -> Result<(), GaitError> {
    refuse_config_if(
        land_min_time_s > land_max_time_s,
        "land_min_time_s",
        land_min_time_s,
    )?;
    refuse_config_if(
        !first_roles.is_permutation(),
        "first_roles.h",
        first_roles.h as f32,
    )?;
    check_entries("orientation", orientation.matrix().iter())
        .map_err(|NotFinite { field, value }| GaitError::Config { field, value })
}

/// The configuration error naming `field` and its `value` when `refused`.
pub(super) fn refuse_config_if(
    refused: bool,
    field: &'static str,
    value: f32,
) -> Result<(), GaitError> {
    if refused {
        Err(GaitError::Config { field, value })
    } else {
        Ok(())
    }
}

impl fmt::Display for GaitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::Config { field, value } => write!(f, "{field} = {value}: out of range"),
            Self::Senses { field, value } => write!(f, "{field} = {value}: must be finite"),
            Self::Degenerate { what } => {
                write!(f, "{what}: undefined for these fingertip positions")
            }
            Self::SetPoint { finger, source } => write!(f, "finger {finger} set point: {source}"),
            Self::Unreachable {
                finger,
                target: [x, y, z],
                source,
            } => write!(
                f,
                "finger {finger} set point refused: its target ({x}, {y}, {z}) m is outside \
                 the finger's workspace: {source}"
            ),
        }
    }
}

impl core::error::Error for GaitError {
    fn source(&self) -> Option<&(dyn core::error::Error + 'static)> {
        match self {
            Self::SetPoint { source, .. } => Some(source),
            Self::Unreachable { source, .. } => Some(source),
            _ => None,
        }
    }
}
