//! The spherical frame: where its origin sits, how it is turned, and its
//! local axes at the fingertip (K_s, eq 18).

use nalgebra::{Matrix3, Rotation3, Vector3};

use super::{SphericalCoords, SphericalError, displacement};
use crate::finite::{all_finite, check_entries, check_vector};

/// Eq. 18: K_s, the transformation from spherical (r, theta, phi)
/// components to Cartesian ones in the frame's axes:
///
/// ```text
/// | sin phi cos theta   -sin theta   cos theta cos phi |
/// | sin phi sin theta    cos theta   sin theta cos phi |
/// | cos phi              0           -sin phi          |
/// ```
///
/// Its columns are the unit vectors along r (toward the origin), along
/// increasing theta and along increasing phi. K_s is orthonormal and, in
/// that column order, left-handed: det K_s = -1. Built from the sines and
/// cosines the coordinates carry, with no trigonometric call.
pub fn spherical_to_cartesian(coords: &SphericalCoords) -> Matrix3<f32> {
    let (st, ct) = (coords.sin_theta(), coords.cos_theta());
    let (sp, cp) = (coords.sin_phi(), coords.cos_phi());
    Matrix3::new(sp * ct, -st, ct * cp, sp * st, ct, st * cp, cp, 0.0, -sp)
}

/// Eq. 18 inverted: the (r, theta, phi) components of `v` (given in the
/// frame's axes) at `coords`, `K_s^T v` since K_s is orthonormal. How a
/// Cartesian force is re-expressed as a bias F_o about another origin.
///
/// # Errors
/// [`SphericalError::NotFinite`] for a non-finite component of `v`,
/// [`SphericalError::Overflow`] if the result overflows f32.
pub fn cartesian_to_spherical(
    coords: &SphericalCoords,
    v: &Vector3<f32>,
) -> Result<Vector3<f32>, SphericalError> {
    check_vector(v, ["v.x", "v.y", "v.z"])?;
    let spherical = spherical_to_cartesian(coords).tr_mul(v);
    if all_finite(&spherical) {
        Ok(spherical)
    } else {
        Err(SphericalError::Overflow { field: "v" })
    }
}

/// Where the spherical coordinate system sits and how it is turned.
///
/// The paper moves the origin with the fingers ("can even be attached to a
/// moving finger") and notes that a change of orientation turns twirling
/// into pitching. `orientation` maps world vectors into the frame's axes
/// (`v_frame = orientation * v_world`); the frame's polar axis (phi = 0)
/// is its z axis. The identity puts the polar axis on world z, the bar's
/// axis, so twirling runs at phi = 90 degrees, far from the pole.
///
/// ```
/// use core::f32::consts::FRAC_PI_2;
/// use nalgebra::{Rotation3, Vector3};
/// use twirl_core::spherical::SphericalFrame;
///
/// // Pitching about world x: put the polar axis on world x.
/// let pitch = SphericalFrame::at(Vector3::zeros())
///     .with_orientation(Rotation3::from_axis_angle(&Vector3::y_axis(), -FRAC_PI_2));
/// let polar_in_frame = pitch.to_frame(&Vector3::x());
/// assert!((polar_in_frame - Vector3::z()).norm() < 1e-6);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphericalFrame {
    /// The origin's position in the world, m.
    pub origin: Vector3<f32>,
    /// World to frame rotation.
    pub orientation: Rotation3<f32>,
    /// The origin's world velocity (m/s), when damping should act on the
    /// fingertip's velocity relative to a moving origin. `None` follows
    /// eq 19 as printed: damping on the fingertip's own velocity.
    pub origin_velocity: Option<Vector3<f32>>,
}

impl SphericalFrame {
    /// A frame at `origin` (m) with the world's axes, damping on the
    /// fingertip's own velocity (eq 19 as printed).
    pub fn at(origin: Vector3<f32>) -> Self {
        Self {
            origin,
            orientation: Rotation3::identity(),
            origin_velocity: None,
        }
    }

    /// The same frame turned by `orientation` (world to frame).
    pub fn with_orientation(self, orientation: Rotation3<f32>) -> Self {
        Self {
            orientation,
            ..self
        }
    }

    /// The same frame with damping on the velocity relative to an origin
    /// moving at `velocity` (m/s, world).
    pub fn moving_at(self, velocity: Vector3<f32>) -> Self {
        Self {
            origin_velocity: Some(velocity),
            ..self
        }
    }

    /// A world vector in the frame's axes (plain arithmetic, NaN in gives
    /// NaN out: [`validate`](Self::validate) the frame first).
    #[inline]
    pub fn to_frame(&self, world: &Vector3<f32>) -> Vector3<f32> {
        self.orientation * world
    }

    /// A vector in the frame's axes back in the world's (plain arithmetic,
    /// as [`to_frame`](Self::to_frame)).
    #[inline]
    pub fn to_world(&self, in_frame: &Vector3<f32>) -> Vector3<f32> {
        self.orientation.inverse_transform_vector(in_frame)
    }

    /// Eqs. 14 and 17: where world point `point` (m) sits in this frame,
    /// r running from the point to the origin, in spherical coordinates.
    /// On the polar axis theta is `theta_at_pole` (see [`SphericalCoords`]).
    ///
    /// # Errors
    /// Those of [`validate`](Self::validate) and of
    /// [`SphericalCoords::from_displacement`].
    #[inline]
    pub fn coords_of(
        &self,
        point: &Vector3<f32>,
        theta_at_pole: f32,
    ) -> Result<SphericalCoords, SphericalError> {
        self.validate()?;
        let r = self.to_frame(&displacement(point, &self.origin));
        SphericalCoords::from_displacement(&r, theta_at_pole)
    }

    /// Eq. 14 inverted: the world point (m) at `coords` in this frame,
    /// `origin - r` with r turned back to world axes. The inverse of
    /// [`coords_of`](Self::coords_of) up to rounding: how a set point
    /// becomes a Cartesian target.
    ///
    /// # Errors
    /// Those of [`validate`](Self::validate), and
    /// [`SphericalError::Overflow`] if the point overflows f32.
    pub fn point_at(&self, coords: &SphericalCoords) -> Result<Vector3<f32>, SphericalError> {
        self.validate()?;
        let point = self.origin - self.to_world(&coords.displacement());
        if all_finite(&point) {
            Ok(point)
        } else {
            Err(SphericalError::Overflow { field: "point" })
        }
    }

    /// Checks every field is finite.
    ///
    /// # Errors
    /// [`SphericalError::NotFinite`] naming the first non-finite field.
    pub fn validate(&self) -> Result<(), SphericalError> {
        check_vector(&self.origin, ["origin.x", "origin.y", "origin.z"])?;
        if let Some(v) = &self.origin_velocity {
            check_vector(
                v,
                [
                    "origin_velocity.x",
                    "origin_velocity.y",
                    "origin_velocity.z",
                ],
            )?;
        }
        check_entries("orientation", self.orientation.matrix().iter())?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Unit;

    #[test]
    fn coords_of_and_point_at_invert_each_other_and_k_s() {
        let axis = Unit::new_normalize(Vector3::new(0.3, -0.5, 0.8));
        let frame = SphericalFrame::at(Vector3::new(0.01, -0.02, 0.03))
            .with_orientation(Rotation3::from_axis_angle(&axis, 0.9));
        for point in [
            Vector3::new(0.05, 0.0, 0.0),
            Vector3::new(-0.03, 0.04, -0.02),
            Vector3::new(0.0, 0.0, 0.1),
        ] {
            let c = frame.coords_of(&point, 0.0).unwrap();
            // r runs from the point to the origin (eq 14 as the text says).
            let r = frame.to_world(&c.displacement());
            assert!((r - (frame.origin - point)).norm() < 1e-7);
            assert!((frame.point_at(&c).unwrap() - point).norm() < 1e-7);
            let f = Vector3::new(1.0, -2.0, 0.5);
            let back = cartesian_to_spherical(&c, &(spherical_to_cartesian(&c) * f)).unwrap();
            assert!((back - f).norm() < 1e-6);
        }
        assert!(matches!(
            frame.coords_of(&frame.origin, 0.0),
            Err(SphericalError::FingertipAtOrigin { .. })
        ));
    }
}
