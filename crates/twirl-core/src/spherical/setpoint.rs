//! What the spherical servo holds a fingertip to: the set point of eqs
//! 15-16 and the damping of eq 19.

use nalgebra::Vector3;

use super::SphericalError;
use crate::finite::{check_values, check_vector};

/// A fingertip's spherical set point, bias force and gains: r_o, theta_o,
/// phi_o of eq 15, F_o and the diagonal stiffness of eq 16, k_v of eq 19.
///
/// The bias and stiffness are (r, theta, phi) components. A positive radial
/// bias `bias.x` pushes the fingertip toward the origin ("apply a force
/// toward finger j" is the origin on finger j with `bias.x > 0`); with
/// zero stiffness on an axis, that axis is a pure force command.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphericalSetpoint {
    /// Nominal distance from the origin, m (>= 0).
    pub r_o: f32,
    /// Nominal azimuth, rad (any finite value; errors are wrapped).
    pub theta_o: f32,
    /// Nominal polar angle, rad, in [0, pi].
    pub phi_o: f32,
    /// Bias force F_o as (r, theta, phi) components, N.
    pub bias: Vector3<f32>,
    /// Diagonal stiffness (k_r, k_theta, k_phi), N/m, each >= 0.
    pub stiffness: Vector3<f32>,
    /// Velocity damping k_v, N s/m (>= 0).
    pub damping: f32,
}

impl SphericalSetpoint {
    /// The set point that asks for nothing: no bias, no stiffness, no
    /// damping (a placeholder, or a finger left limp).
    pub const IDLE: Self = Self {
        r_o: 0.0,
        theta_o: 0.0,
        phi_o: 0.0,
        bias: Vector3::new(0.0, 0.0, 0.0),
        stiffness: Vector3::new(0.0, 0.0, 0.0),
        damping: 0.0,
    };

    /// Checks every field is finite, the distance and gains are >= 0 and
    /// `phi_o` lies in [0, pi].
    ///
    /// # Errors
    /// [`SphericalError::NotFinite`], [`SphericalError::Negative`] or
    /// [`SphericalError::PolarAngleOutOfRange`] naming the first bad field.
    pub fn validate(&self) -> Result<(), SphericalError> {
        check_values([
            ("r_o", self.r_o),
            ("theta_o", self.theta_o),
            ("phi_o", self.phi_o),
            ("damping", self.damping),
        ])?;
        check_nonnegative("r_o", self.r_o)?;
        check_polar_angle("phi_o", self.phi_o)?;
        check_vector(&self.bias, ["bias.r", "bias.theta", "bias.phi"])?;
        let gains = ["stiffness.r", "stiffness.theta", "stiffness.phi"];
        check_vector(&self.stiffness, gains)?;
        for (&value, field) in self.stiffness.iter().zip(gains) {
            check_nonnegative(field, value)?;
        }
        check_nonnegative("damping", self.damping)
    }
}

fn check_nonnegative(field: &'static str, value: f32) -> Result<(), SphericalError> {
    if value < 0.0 {
        return Err(SphericalError::Negative { field, value });
    }
    Ok(())
}

/// `Ok` for a finite polar angle in [0, pi] rad.
pub(crate) fn check_polar_angle(field: &'static str, value: f32) -> Result<(), SphericalError> {
    if !(0.0..=core::f32::consts::PI).contains(&value) {
        return Err(SphericalError::PolarAngleOutOfRange { field, value });
    }
    Ok(())
}
