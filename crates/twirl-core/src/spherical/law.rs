//! The spherical servo's force law: error (eq 15), stiffness and bias
//! (eq 16), the Cartesian force with damping (eq 19), and the one call the
//! servo makes each tick.

use nalgebra::{Matrix3, Vector3};

use super::{
    SphericalCoords, SphericalError, SphericalFrame, SphericalSetpoint, spherical_to_cartesian,
};
use crate::angle::wrap_angle;
use crate::finite::{all_finite, check_entries, check_values, check_vector};

/// One fingertip's spherical force and the steps that led to it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphericalForce {
    /// F_s (eq 19): the force the finger should produce at its tip, world
    /// axes, N; the joint torques follow as tau = J^T F_s (eq 20).
    pub force: Vector3<f32>,
    /// (F_r, F_theta, F_phi) from eq 16, N.
    pub spherical: Vector3<f32>,
    /// The spherical error (Δr, r sin phi Δtheta, r Δphi) from eq 15, m.
    pub error: Vector3<f32>,
    /// r (fingertip to origin) in the frame's spherical coordinates (eq 17).
    pub coords: SphericalCoords,
}

/// Eq. 15: the spherical error vector (m),
/// `(Δr, r sin phi Δtheta, r Δphi)` with `Δr = |r| - r_o`,
/// `Δtheta = theta - theta_o`, `Δphi = phi - phi_o`.
///
/// Both angle errors are wrapped into (-pi, pi], so theta's error takes the
/// short way round. Δphi lies in [-pi, pi] already (both angles in
/// [0, pi]); wrapping maps only the antipodal -pi to pi, where either sense
/// is equally restoring. On the polar axis sin phi = 0 and theta is
/// theta_o, so the theta error is exactly zero.
///
/// # Errors
/// The set point's [validation](SphericalSetpoint::validate) errors, and
/// [`SphericalError::Overflow`] if the error overflows f32.
pub fn spherical_error(
    coords: &SphericalCoords,
    setpoint: &SphericalSetpoint,
) -> Result<Vector3<f32>, SphericalError> {
    setpoint.validate()?;
    finite_or_overflow(eq15(coords, setpoint), "error")
}

/// Eq. 16: the desired force in spherical components (N),
/// `F = F_o + diag(k_r, k_theta, k_phi) Δr`.
///
/// With r from the fingertip to the origin and positive gains this
/// restores on every axis: a fingertip too far out (Δr > 0) gets a positive
/// F_r, along r, back toward the origin; likewise for theta and phi.
///
/// # Errors
/// The set point's [validation](SphericalSetpoint::validate) errors,
/// [`SphericalError::NotFinite`] for a non-finite `error`, and
/// [`SphericalError::Overflow`] if the force overflows f32.
pub fn stiffness_force(
    error: &Vector3<f32>,
    setpoint: &SphericalSetpoint,
) -> Result<Vector3<f32>, SphericalError> {
    setpoint.validate()?;
    check_vector(error, ["error.r", "error.theta", "error.phi"])?;
    finite_or_overflow(eq16(error, setpoint), "spherical force")
}

/// Eq. 19: the Cartesian force (N), `F_s = K_s F - k_v v`, with K_s from
/// eq 18, F from eq 16, k_v the damping (N s/m) and v the velocity (m/s)
/// it acts on, all in one set of axes.
///
/// # Errors
/// [`SphericalError::NotFinite`] for non-finite input,
/// [`SphericalError::Negative`] for negative damping, and
/// [`SphericalError::Overflow`] if the force overflows f32.
pub fn cartesian_force(
    k_s: &Matrix3<f32>,
    spherical: &Vector3<f32>,
    damping: f32,
    velocity: &Vector3<f32>,
) -> Result<Vector3<f32>, SphericalError> {
    check_entries("k_s", k_s.iter())?;
    check_vector(
        spherical,
        ["spherical.r", "spherical.theta", "spherical.phi"],
    )?;
    check_vector(velocity, ["velocity.x", "velocity.y", "velocity.z"])?;
    check_values([("damping", damping)])?;
    if damping < 0.0 {
        return Err(SphericalError::Negative {
            field: "damping",
            value: damping,
        });
    }
    finite_or_overflow(eq19(k_s, spherical, damping, velocity), "force")
}

/// Eqs. 14-19, the servo's per-tick call: the force (world axes, N) that
/// holds a fingertip at `fingertip` (m, world) moving at
/// `fingertip_velocity` (m/s, world) to `setpoint` about `frame`.
///
/// r (eq 14) runs from the fingertip to `frame.origin` and is expressed in
/// the frame's axes for eqs 15-18; the result is turned back to world axes.
/// Damping acts on the fingertip's velocity as eq 19 prints it, or on its
/// velocity relative to the origin when `frame.origin_velocity` is set.
/// On the polar axis theta is taken as theta_o (see [`SphericalCoords`]).
///
/// # Errors
/// [`SphericalError::NotFinite`] (naming the field) for any non-finite
/// input, the set point's [validation](SphericalSetpoint::validate)
/// errors, [`SphericalError::FingertipAtOrigin`] when the fingertip is
/// within [`MIN_RADIUS_M`](super::MIN_RADIUS_M) of the origin, and
/// [`SphericalError::Overflow`] when finite input overflows f32.
pub fn spherical_force(
    fingertip: &Vector3<f32>,
    fingertip_velocity: &Vector3<f32>,
    frame: &SphericalFrame,
    setpoint: &SphericalSetpoint,
) -> Result<SphericalForce, SphericalError> {
    check_vector(fingertip, ["fingertip.x", "fingertip.y", "fingertip.z"])?;
    check_vector(
        fingertip_velocity,
        [
            "fingertip_velocity.x",
            "fingertip_velocity.y",
            "fingertip_velocity.z",
        ],
    )?;
    setpoint.validate()?;

    let coords = frame.coords_of(fingertip, setpoint.theta_o)?;
    let error = finite_or_overflow(eq15(&coords, setpoint), "error")?;
    let spherical = finite_or_overflow(eq16(&error, setpoint), "spherical force")?;
    let velocity = match &frame.origin_velocity {
        Some(v) => fingertip_velocity - v,
        None => *fingertip_velocity,
    };
    let k_s = spherical_to_cartesian(&coords);
    let in_frame = eq19(
        &k_s,
        &spherical,
        setpoint.damping,
        &frame.to_frame(&velocity),
    );
    let force = finite_or_overflow(frame.to_world(&in_frame), "force")?;
    Ok(SphericalForce {
        force,
        spherical,
        error,
        coords,
    })
}

/// Eq. 15, unchecked; see [`spherical_error`].
fn eq15(coords: &SphericalCoords, setpoint: &SphericalSetpoint) -> Vector3<f32> {
    let r = coords.r();
    let d_theta = wrap_angle(coords.theta() - setpoint.theta_o);
    let d_phi = wrap_angle(coords.phi() - setpoint.phi_o);
    Vector3::new(r - setpoint.r_o, r * coords.sin_phi() * d_theta, r * d_phi)
}

/// Eq. 16, unchecked; see [`stiffness_force`].
fn eq16(error: &Vector3<f32>, setpoint: &SphericalSetpoint) -> Vector3<f32> {
    setpoint.bias + setpoint.stiffness.component_mul(error)
}

/// Eq. 19, unchecked; see [`cartesian_force`].
fn eq19(
    k_s: &Matrix3<f32>,
    spherical: &Vector3<f32>,
    damping: f32,
    velocity: &Vector3<f32>,
) -> Vector3<f32> {
    k_s * spherical - velocity * damping
}

fn finite_or_overflow(
    v: Vector3<f32>,
    field: &'static str,
) -> Result<Vector3<f32>, SphericalError> {
    if all_finite(&v) {
        Ok(v)
    } else {
        Err(SphericalError::Overflow { field })
    }
}
