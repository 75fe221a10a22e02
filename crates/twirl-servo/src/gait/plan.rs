//! A finger's operation in one phase as a spherical set point that moves
//! with time: an origin and profiles of r_o, theta_o and phi_o.

use nalgebra::{Rotation3, Vector3};
use twirl_core::spherical::{SphericalCoords, SphericalFrame, SphericalSetpoint};

use super::error::GaitError;
use crate::force_servo::{FingerSetpoint, Origin};

/// How one spherical coordinate of the set point moves over a plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Profile {
    /// Held.
    Const(f32),
    /// From `from` to `to` over `duration`, eased at both ends, then held.
    Ramp { from: f32, to: f32, duration: f32 },
    /// From `from` at `rate` per second, without end.
    Rate { from: f32, rate: f32 },
    /// From `from` to `to` over `duration` like a ramp, but raised to at
    /// least `peak` over the middle, rising over the first `rise` of the
    /// way and falling over the last: a radius that clears the corners.
    Bump {
        from: f32,
        to: f32,
        peak: f32,
        rise: f32,
        duration: f32,
    },
}

/// 3s^2 - 2s^3 of s clamped to [0, 1]: zero slope at both ends.
pub(super) fn smoothstep(s: f32) -> f32 {
    let s = s.clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

/// The fraction of the way through a plan of `duration`, 1 when it is zero.
fn progress(t: f32, duration: f32) -> f32 {
    if duration > 0.0 {
        (t / duration).clamp(0.0, 1.0)
    } else {
        1.0
    }
}

impl Profile {
    pub fn at(&self, t: f32) -> f32 {
        match *self {
            Self::Const(v) => v,
            Self::Ramp { from, to, duration } => {
                from + (to - from) * smoothstep(progress(t, duration))
            }
            Self::Rate { from, rate } => from + rate * t,
            Self::Bump {
                from,
                to,
                peak,
                rise,
                duration,
            } => {
                let s = progress(t, duration);
                let base = from + (to - from) * smoothstep(s);
                let raise = if rise > 0.0 {
                    smoothstep((s / rise).min((1.0 - s) / rise))
                } else {
                    1.0
                };
                base + (peak - base).max(0.0) * raise
            }
        }
    }
}

/// Where a plan's origin sits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum PlanOrigin {
    /// Another finger's fingertip.
    Finger(usize),
    /// A fixed world point.
    World(Vector3<f32>),
    /// The gait's estimate of the bar's centre, each tick.
    Centre,
}

impl PlanOrigin {
    pub fn position(&self, fingertips: &[Vector3<f32>; 3], centre: &Vector3<f32>) -> Vector3<f32> {
        match *self {
            Self::Finger(j) => fingertips.get(j).copied().unwrap_or(*centre),
            Self::World(p) => p,
            Self::Centre => *centre,
        }
    }

    pub fn servo_origin(&self, centre: &Vector3<f32>) -> Origin {
        match *self {
            Self::Finger(j) => Origin::Fingertip(j),
            Self::World(p) => Origin::World(p),
            Self::Centre => Origin::World(*centre),
        }
    }
}

/// The forces and gains of a plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Load {
    /// F_o, spherical components, N.
    pub bias: Vector3<f32>,
    /// (k_r, k_theta, k_phi), N/m.
    pub stiffness: Vector3<f32>,
    /// k_v, N s/m.
    pub damping: f32,
}

/// One finger's operation for a phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Plan {
    pub origin: PlanOrigin,
    pub r: Profile,
    pub theta: Profile,
    pub phi: Profile,
    pub load: Load,
}

impl Plan {
    /// The spherical set point `t` seconds into the plan.
    pub fn spherical(&self, t: f32) -> SphericalSetpoint {
        SphericalSetpoint {
            r_o: self.r.at(t).max(0.0),
            theta_o: self.theta.at(t),
            phi_o: self.phi.at(t).clamp(0.0, core::f32::consts::PI),
            bias: self.load.bias,
            stiffness: self.load.stiffness,
            damping: self.load.damping,
        }
    }
}

/// The spherical coordinates of world point `point` about `origin` in the
/// frame of `orientation` (eqs 14 and 17, r from the point to the origin);
/// `what` names the point for the error when it sits on the origin.
pub(super) fn coords_of(
    point: &Vector3<f32>,
    origin: &Vector3<f32>,
    orientation: &Rotation3<f32>,
    what: &'static str,
) -> Result<SphericalCoords, GaitError> {
    SphericalFrame::at(*origin)
        .with_orientation(*orientation)
        .coords_of(point, 0.0)
        .map_err(|_| GaitError::Degenerate { what })
}

/// A plan holding world point `point` about `origin` (the origin's position
/// now).
pub(super) fn hold_point(
    origin: PlanOrigin,
    origin_now: &Vector3<f32>,
    point: &Vector3<f32>,
    orientation: &Rotation3<f32>,
    load: Load,
) -> Result<Plan, GaitError> {
    let c = coords_of(point, origin_now, orientation, "set point on its origin")?;
    Ok(Plan {
        origin,
        r: Profile::Const(c.r()),
        theta: Profile::Const(c.theta()),
        phi: Profile::Const(c.phi()),
        load,
    })
}

/// A plan holding `point` about the fixed world point `anchor`.
pub(super) fn world_hold(
    anchor: Vector3<f32>,
    point: &Vector3<f32>,
    orientation: &Rotation3<f32>,
    load: Load,
) -> Result<Plan, GaitError> {
    hold_point(PlanOrigin::World(anchor), &anchor, point, orientation, load)
}

/// The set point sent to the servo.
pub(super) fn finger_setpoint(
    origin: Origin,
    spherical: SphericalSetpoint,
    orientation: &Rotation3<f32>,
) -> FingerSetpoint {
    FingerSetpoint {
        orientation: *orientation,
        ..FingerSetpoint::new(origin, spherical)
    }
}
