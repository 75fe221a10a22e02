//! The spherical force servo's maths (section 3, eqs 14-19).
//!
//! Each fingertip is held in a spherical coordinate system whose origin
//! moves with the task (often another fingertip): a stiffness and a bias
//! force along r, theta and phi (eqs 15-16), turned into a Cartesian force
//! by K_s (eq 18) less velocity damping (eq 19). [`spherical_force`] does
//! it all in one call each servo tick.
//!
//! Decisions where the paper is ambiguous or misprinted (tests in
//! `tests/spherical.rs`):
//! - r runs FROM the fingertip TO the origin, as the text says; eq 14
//!   prints the reverse. With this sign eq 16 as printed restores on every
//!   axis with positive gains, and a positive radial bias pushes the
//!   fingertip toward the origin.
//! - Angles by atan2 (eq 17 prints atan): theta in (-pi, pi], phi in
//!   [0, pi]; angle errors wrapped into (-pi, pi].
//! - K_s from the components of r (sin phi = r_xy / r, ...), no trig; its
//!   columns (r, theta, phi) are orthonormal and left-handed (det -1).
//! - |r| below [`MIN_RADIUS_M`] is an error; on the polar axis, where theta
//!   is undefined, theta is taken as theta_o: the force stays finite.
//! - Damping acts on the fingertip's own velocity (eq 19 as printed) unless
//!   the frame carries an origin velocity, then on the relative velocity.
//! - A [`SphericalFrame`] turns the axes ("a change of orientation turns
//!   twirling into pitching"); its default polar axis is world z, the
//!   bar's axis, so twirling runs at phi = 90 degrees, far from the pole.
//!
//! ```
//! use core::f32::consts::FRAC_PI_2;
//! use nalgebra::Vector3;
//! use twirl_core::spherical::{SphericalFrame, SphericalSetpoint, spherical_force};
//!
//! // Push 1 N toward another fingertip at the origin, stiff across the ray.
//! let setpoint = SphericalSetpoint {
//!     r_o: 0.04,
//!     theta_o: 0.0,
//!     phi_o: FRAC_PI_2,
//!     bias: Vector3::new(1.0, 0.0, 0.0),
//!     stiffness: Vector3::new(0.0, 200.0, 200.0),
//!     damping: 2.0,
//! };
//! let frame = SphericalFrame::at(Vector3::zeros());
//! // The fingertip at (-0.04, 0, 0): r = (0.04, 0, 0), theta = 0.
//! let out = spherical_force(&Vector3::new(-0.04, 0.0, 0.0), &Vector3::zeros(), &frame, &setpoint)?;
//! assert!((out.force - Vector3::new(1.0, 0.0, 0.0)).norm() < 1e-6);
//! # Ok::<(), twirl_core::spherical::SphericalError>(())
//! ```

mod coords;
mod error;
mod frame;
mod kernel;
mod law;
mod setpoint;

pub use coords::{MIN_RADIUS_M, POLE_SIN_PHI, SphericalCoords, displacement};
pub use error::SphericalError;
pub use frame::{SphericalFrame, cartesian_to_spherical, spherical_to_cartesian};
pub use kernel::spherical_force_unchecked;
pub use law::{SphericalForce, cartesian_force, spherical_error, spherical_force, stiffness_force};
pub use setpoint::SphericalSetpoint;
