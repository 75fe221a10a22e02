//! Where the fingertip sits relative to the spherical origin (eqs 14, 17).

use nalgebra::Vector3;

use super::SphericalError;
use crate::angle::wrap_angle;
use crate::finite::{check_values, check_vector};
use crate::trig::sin_cos;

/// Smallest |r| (m) with a direction: below it the fingertip is taken to
/// sit on the origin. A nanometre is far below any servo's resolution and
/// far above where f32 squares of the components underflow (1e-19 m).
pub const MIN_RADIUS_M: f32 = 1e-9;

/// sin(phi) at and below which r is taken to lie on the polar axis
/// (within a microradian of phi = 0 or pi), where theta is undefined.
pub const POLE_SIN_PHI: f32 = 1e-6;

/// Eq. 14, with r as the text defines it: the vector FROM the fingertip TO
/// the origin, `r = origin - fingertip` (m). The printed equation has the
/// reverse sign; with this one eq 16 restores on every axis and a positive
/// radial bias pushes the fingertip toward the origin. Plain arithmetic:
/// NaN in gives NaN out ([`SphericalCoords::from_displacement`] refuses it).
#[inline]
pub fn displacement(fingertip: &Vector3<f32>, origin: &Vector3<f32>) -> Vector3<f32> {
    origin - fingertip
}

/// The displacement r in spherical coordinates: `r` (m), azimuth `theta`
/// in (-pi, pi] and polar angle `phi` in [0, pi] (rad), with the sines and
/// cosines of both angles.
///
/// Always finite with `r >= MIN_RADIUS_M`; built only by
/// [`from_displacement`](Self::from_displacement) or
/// [`from_angles`](Self::from_angles).
///
/// On the polar axis (`sin phi <= POLE_SIN_PHI`) theta is undefined; there
/// `phi` is exactly 0 or pi, `sin_phi` exactly 0, and theta is the
/// caller's `theta_at_pole` (the servo passes the set point's `theta_o`,
/// so the theta error vanishes and the frame's theta and phi axes are those
/// of the set point's meridian). The force is then finite and continuous
/// along that meridian; nearby, the theta and phi axes turn with theta as
/// spherical coordinates must.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphericalCoords {
    r: f32,
    theta: f32,
    phi: f32,
    sin_theta: f32,
    cos_theta: f32,
    sin_phi: f32,
    cos_phi: f32,
}

impl SphericalCoords {
    /// Eq. 17: `r = |r|`, `r_xy = sqrt(r_x^2 + r_y^2)`,
    /// `phi = atan2(r_xy, r_z)`, `theta = atan2(r_y, r_x)` (atan2, not the
    /// printed atan, so every octant is right).
    ///
    /// The sines and cosines come from the components (`sin phi = r_xy / r`,
    /// `cos theta = r_x / r_xy`, ...), with no trigonometric call. On the
    /// polar axis theta is `theta_at_pole` (wrapped), see the type's docs.
    ///
    /// # Errors
    /// [`SphericalError::NotFinite`] for a non-finite component or
    /// `theta_at_pole`, [`SphericalError::FingertipAtOrigin`] when
    /// `|r| < MIN_RADIUS_M`, [`SphericalError::Overflow`] when `|r|`
    /// overflows f32.
    pub fn from_displacement(r: &Vector3<f32>, theta_at_pole: f32) -> Result<Self, SphericalError> {
        check_vector(r, ["r.x", "r.y", "r.z"])?;
        check_values([("theta_at_pole", theta_at_pole)])?;
        let (rx, ry, rz) = (r.x, r.y, r.z);
        let r_xy_sq = rx * rx + ry * ry;
        let norm = libm::sqrtf(r_xy_sq + rz * rz);
        if !norm.is_finite() {
            return Err(SphericalError::Overflow { field: "r" });
        }
        if norm < MIN_RADIUS_M {
            return Err(SphericalError::FingertipAtOrigin { r: norm });
        }
        let r_xy = libm::sqrtf(r_xy_sq);
        if r_xy <= POLE_SIN_PHI * norm {
            return Ok(Self::on_pole(norm, rz < 0.0, theta_at_pole));
        }
        Ok(Self {
            r: norm,
            theta: libm::atan2f(ry, rx),
            phi: libm::atan2f(r_xy, rz),
            sin_theta: ry / r_xy,
            cos_theta: rx / r_xy,
            sin_phi: r_xy / norm,
            cos_phi: rz / norm,
        })
    }

    /// Eq. 17 inverted: the point at distance `r` (m), azimuth `theta` and
    /// polar angle `phi` (rad); theta is wrapped into (-pi, pi]. The inverse of
    /// [`from_displacement`](Self::from_displacement) (up to rounding), for
    /// turning a set point into a target position.
    ///
    /// # Errors
    /// [`SphericalError::NotFinite`] for non-finite input,
    /// [`SphericalError::FingertipAtOrigin`] for `r < MIN_RADIUS_M`,
    /// [`SphericalError::PolarAngleOutOfRange`] for `phi` outside [0, pi].
    pub fn from_angles(r: f32, theta: f32, phi: f32) -> Result<Self, SphericalError> {
        check_values([("r", r), ("theta", theta), ("phi", phi)])?;
        if r < MIN_RADIUS_M {
            return Err(SphericalError::FingertipAtOrigin { r });
        }
        super::setpoint::check_polar_angle("phi", phi)?;
        let (sin_phi, cos_phi) = sin_cos(phi);
        if sin_phi <= POLE_SIN_PHI {
            return Ok(Self::on_pole(r, cos_phi < 0.0, theta));
        }
        let theta = wrap_angle(theta);
        let (sin_theta, cos_theta) = sin_cos(theta);
        Ok(Self {
            r,
            theta,
            phi,
            sin_theta,
            cos_theta,
            sin_phi,
            cos_phi,
        })
    }

    /// On the polar axis: phi exactly 0 (or pi when `below`), theta given.
    fn on_pole(r: f32, below: bool, theta: f32) -> Self {
        let theta = wrap_angle(theta);
        let (sin_theta, cos_theta) = sin_cos(theta);
        let (phi, cos_phi) = if below {
            (core::f32::consts::PI, -1.0)
        } else {
            (0.0, 1.0)
        };
        Self {
            r,
            theta,
            phi,
            sin_theta,
            cos_theta,
            sin_phi: 0.0,
            cos_phi,
        }
    }

    /// Eq. 17 inverted: the displacement r back in Cartesian components (m):
    /// `r (sin phi cos theta, sin phi sin theta, cos phi)`.
    pub fn displacement(&self) -> Vector3<f32> {
        self.direction() * self.r
    }

    /// The unit vector along r (from the fingertip toward the origin): the
    /// first column of K_s (eq 18).
    pub fn direction(&self) -> Vector3<f32> {
        Vector3::new(
            self.sin_phi * self.cos_theta,
            self.sin_phi * self.sin_theta,
            self.cos_phi,
        )
    }

    /// |r|, m (>= `MIN_RADIUS_M`).
    pub fn r(&self) -> f32 {
        self.r
    }
    /// Azimuth theta, rad, in (-pi, pi].
    pub fn theta(&self) -> f32 {
        self.theta
    }
    /// Polar angle phi from the frame's z axis, rad, in [0, pi].
    pub fn phi(&self) -> f32 {
        self.phi
    }
    /// sin theta.
    pub fn sin_theta(&self) -> f32 {
        self.sin_theta
    }
    /// cos theta.
    pub fn cos_theta(&self) -> f32 {
        self.cos_theta
    }
    /// sin phi (>= 0; exactly 0 on the polar axis).
    pub fn sin_phi(&self) -> f32 {
        self.sin_phi
    }
    /// cos phi.
    pub fn cos_phi(&self) -> f32 {
        self.cos_phi
    }
    /// Whether r lies on the polar axis, where theta is undefined.
    pub fn is_on_pole(&self) -> bool {
        self.sin_phi == 0.0
    }
}
