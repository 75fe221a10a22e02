//! The tendon layer's errors.

use core::fmt;

/// Why the tendon layer refused a request.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TendonError {
    /// A pulley radius that is not finite and positive.
    Radius {
        /// Which radius (`"r1"`, `"r2"`, `"r3"`).
        name: &'static str,
        /// The value given, in metres.
        value_m: f32,
    },
    /// A routing matrix entry that is not finite.
    RoutingEntry {
        /// The joint (row, 0-based).
        joint: usize,
        /// The tendon (column, 0-based).
        tendon: usize,
        /// The value given, in metres.
        value_m: f32,
    },
    /// A routing whose three joints cannot all be driven (rank below 3).
    RoutingSingular {
        /// `det(A^T A)` relative to the radii's scale.
        relative_det: f32,
    },
    /// A routing with no null vector of all-positive tensions, so the four
    /// tendons cannot all be kept taut (not an n+1 arrangement).
    RoutingNotTaut {
        /// The null-vector component of the offending tendon (scaled so the
        /// largest component is +1).
        tendon: usize,
        /// Its value.
        component: f32,
    },
    /// Tension limits that are not finite with `0 <= min < max`.
    Limits {
        /// Which limit (`"min_n"` or `"max_n"`).
        name: &'static str,
        /// The value given, in newtons.
        value_n: f32,
    },
    /// A requested joint torque that is not finite.
    Torque {
        /// The joint (0-based).
        joint: usize,
        /// The value given, in N m.
        value_nm: f32,
    },
    /// The torques need a tension above the maximum even at the least
    /// tensions the minimum allows: no tensions within the limits exist.
    TensionAboveMax {
        /// The tendon (0-based).
        tendon: usize,
        /// The tension it would need, in newtons.
        tension_n: f32,
        /// The maximum, in newtons.
        max_n: f32,
    },
    /// A tension servo input (desired or measured tension, or the time step)
    /// that is not finite, or a time step not positive.
    ServoInput {
        /// Which input (`"desired_n"`, `"measured_n"`, `"dt_s"`).
        name: &'static str,
        /// The tendon (0-based; 0 for `dt_s`).
        tendon: usize,
        /// The value given.
        value: f32,
    },
    /// The tension servo's command overflowed f32 without a sign (huge
    /// tension errors over a tiny time step): no command is safe to send.
    ServoOverflow {
        /// The tendon (0-based).
        tendon: usize,
    },
    /// Tension servo gains that are not finite and non-negative (the
    /// capstan radius and the motor torque limit must be positive).
    Gain {
        /// Which gain.
        name: &'static str,
        /// The value given.
        value: f32,
    },
}

impl fmt::Display for TendonError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::Radius { name, value_m } => {
                write!(
                    f,
                    "{name} = {value_m} m: a pulley radius must be finite and > 0"
                )
            }
            Self::RoutingEntry {
                joint,
                tendon,
                value_m,
            } => {
                write!(
                    f,
                    "routing[{joint}][{tendon}] = {value_m} m: must be finite"
                )
            }
            Self::RoutingSingular { relative_det } => write!(
                f,
                "routing det = {relative_det} (relative): the tendons cannot drive all three joints"
            ),
            Self::RoutingNotTaut { tendon, component } => write!(
                f,
                "routing null vector[{tendon}] = {component}: not all tendons can be kept taut"
            ),
            Self::Limits { name, value_n } => {
                write!(
                    f,
                    "{name} = {value_n} N: limits must be finite with 0 <= min_n < max_n"
                )
            }
            Self::Torque { joint, value_nm } => {
                write!(f, "torque[{joint}] = {value_nm} N m: must be finite")
            }
            Self::TensionAboveMax {
                tendon,
                tension_n,
                max_n,
            } => write!(
                f,
                "tension[{tendon}] = {tension_n} N exceeds max_n = {max_n} N: the torques are out of reach"
            ),
            Self::ServoInput {
                name,
                tendon,
                value,
            } => {
                write!(f, "{name}[{tendon}] = {value}: must be finite (dt_s > 0)")
            }
            Self::ServoOverflow { tendon } => write!(
                f,
                "motor command[{tendon}] overflowed f32: tension errors too large for dt_s"
            ),
            Self::Gain { name, value } => {
                write!(
                    f,
                    "{name} = {value}: must be finite and >= 0 (radius and limit > 0)"
                )
            }
        }
    }
}

impl core::error::Error for TendonError {}
