//! Whether two fingers alone hold the object (section 2's two-finger condition).
//!
//! Two point contacts squeezing each other are in equilibrium only with
//! colinear, equal and opposite forces along the line between them, so the
//! grasp holds exactly when that line lies inside both friction cones. The
//! paper states the condition through `psi`, how far the two inward normals
//! are from directly opposed: `psi < 2 atan(mu)`, or `psi < atan(mu_a) +
//! atan(mu_b)` with unequal friction. That is necessary (the line makes
//! angles with the two normals that add up to at least `psi`) and, on faces
//! long enough to place the contacts, sufficient: [`two_finger_normals_admit`]
//! is that test, [`two_finger_grasp_holds`] the exact one for given points.

use super::planar::{angle_between, length};
use super::{Contact, ContactState, MIN_FINGER_SEPARATION, StaticsError};

/// `psi` (rad, in [0, pi]): how far the inward normals of `a` and `b` are
/// from directly opposed.
pub fn opposition_angle(a: &Contact, b: &Contact) -> f32 {
    angle_between(a.normal(), -b.normal()).abs()
}

/// The paper's two-finger condition: `psi < atan(mu_a) + atan(mu_b)`. True
/// when some placement of the two contacts on their faces holds the object.
pub fn two_finger_normals_admit(a: &Contact, b: &Contact) -> bool {
    opposition_angle(a, b) < a.friction_angle() + b.friction_angle()
}

/// Whether a squeeze between `a` and `b` holds: the line between them lies
/// inside both friction cones (tolerance as in [`ContactState::classify`]).
///
/// # Errors
/// [`StaticsError::FingersCoincide`] when the contacts are closer than
/// [`MIN_FINGER_SEPARATION`].
pub fn two_finger_grasp_holds(a: &Contact, b: &Contact) -> Result<bool, StaticsError> {
    let line = b.position() - a.position();
    let distance = length(line);
    if !(distance >= MIN_FINGER_SEPARATION) {
        return Err(StaticsError::FingersCoincide { distance });
    }
    let squeeze = line / distance;
    Ok(a.state(squeeze) == ContactState::Sticks && b.state(-squeeze) == ContactState::Sticks)
}
