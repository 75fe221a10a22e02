//! A point contact with Coulomb friction, and whether a force on it sticks.

use nalgebra::Vector2;

use super::StaticsError;
use super::planar::{length, perp};
use crate::finite::all_finite;

/// How far a normal's length may differ from 1 before it is refused.
pub const NORMAL_TOLERANCE: f32 = 1e-3;

/// How far beyond the friction cone a force may lie, relative to its
/// magnitude, and still count as sticking (absorbs f32 rounding at the edge).
pub const SLIP_RELATIVE_TOLERANCE: f32 = 1e-6;

/// A fingertip touching the object at a point, with friction.
///
/// The normal `n` is the unit inward normal of the object's surface (it
/// points into the object); the tangent is `t = n` rotated by +90 degrees.
/// Fields are private so that every `Contact` is valid: finite, unit normal,
/// `mu >= 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    position: Vector2<f32>,
    normal: Vector2<f32>,
    mu: f32,
}

impl Contact {
    /// A contact at `position` (m) with inward `normal` and friction
    /// coefficient `mu`.
    ///
    /// The normal must have unit length within [`NORMAL_TOLERANCE`]; it is
    /// renormalised.
    ///
    /// # Errors
    /// [`StaticsError::PositionNotFinite`], [`StaticsError::NormalNotFinite`],
    /// [`StaticsError::NormalNotUnit`], [`StaticsError::FrictionNotFinite`],
    /// [`StaticsError::FrictionNegative`].
    pub fn new(
        position: Vector2<f32>,
        normal: Vector2<f32>,
        mu: f32,
    ) -> Result<Self, StaticsError> {
        if !all_finite(&position) {
            return Err(StaticsError::PositionNotFinite {
                position: [position.x, position.y],
            });
        }
        if !all_finite(&normal) {
            return Err(StaticsError::NormalNotFinite {
                normal: [normal.x, normal.y],
            });
        }
        let len = length(normal);
        if !((len - 1.0).abs() <= NORMAL_TOLERANCE) {
            return Err(StaticsError::NormalNotUnit {
                normal: [normal.x, normal.y],
            });
        }
        if !mu.is_finite() {
            return Err(StaticsError::FrictionNotFinite { mu });
        }
        if mu < 0.0 {
            return Err(StaticsError::FrictionNegative { mu });
        }
        Ok(Self {
            position,
            normal: normal / len,
            mu,
        })
    }

    /// The same contact moved to `position` (m), normal and friction kept.
    ///
    /// # Errors
    /// [`StaticsError::PositionNotFinite`].
    pub fn moved_to(&self, position: Vector2<f32>) -> Result<Self, StaticsError> {
        Self::new(position, self.normal, self.mu)
    }

    /// Where the fingertip touches the object (m).
    pub fn position(&self) -> Vector2<f32> {
        self.position
    }

    /// The unit inward normal `n` of the object's surface.
    pub fn normal(&self) -> Vector2<f32> {
        self.normal
    }

    /// The unit tangent `t`: `n` rotated by +90 degrees.
    pub fn tangent(&self) -> Vector2<f32> {
        perp(self.normal)
    }

    /// The friction coefficient.
    pub fn mu(&self) -> f32 {
        self.mu
    }

    /// The friction angle atan(mu) (rad): the half-angle of the friction cone.
    pub fn friction_angle(&self) -> f32 {
        libm::atanf(self.mu)
    }

    /// The normal and tangential components `(F.n, F.t)` of a force on the
    /// object at this contact (N). Plain arithmetic: NaN in gives NaN out.
    pub fn components(&self, force: Vector2<f32>) -> (f32, f32) {
        (force.dot(&self.normal), force.dot(&self.tangent()))
    }

    /// Whether `force` (N, on the object) sticks, slips or separates here.
    pub fn state(&self, force: Vector2<f32>) -> ContactState {
        let (normal, tangential) = self.components(force);
        ContactState::classify(normal, tangential, self.mu)
    }
}

/// What a contact does under a force the equilibrium asks of it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ContactState {
    /// The force lies inside the friction cone: the contact holds.
    Sticks,
    /// The force lies outside the cone (|F.t| > mu F.n): the contact slides.
    Slips,
    /// The force would pull on the object (F.n <= 0): the finger lifts off.
    Separates,
}

impl ContactState {
    /// Classifies a force with normal component `normal` and tangential
    /// component `tangential` (N) on a contact with friction `mu`:
    /// separates if `normal <= 0`; slips if
    /// `|tangential| - mu * normal > SLIP_RELATIVE_TOLERANCE * |F|`; else sticks.
    /// A NaN component counts as separating.
    pub fn classify(normal: f32, tangential: f32, mu: f32) -> Self {
        if !(normal > 0.0) {
            return Self::Separates;
        }
        let excess = tangential.abs() - mu * normal;
        if excess > SLIP_RELATIVE_TOLERANCE * libm::hypotf(normal, tangential) {
            Self::Slips
        } else {
            Self::Sticks
        }
    }

    /// A lower-case word for reports: "sticks", "slips" or "separates".
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Sticks => "sticks",
            Self::Slips => "slips",
            Self::Separates => "separates",
        }
    }
}

/// Which way the object slides relative to a slipping finger, along the
/// contact tangent `t`.
///
/// The finger cannot supply the tangential force equilibrium asks for, so
/// the object moves against that force: a required `F.t > 0` means the object
/// slides toward `-t`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SlideDirection {
    /// The object slides along `+t` relative to the finger.
    PositiveTangent,
    /// The object slides along `-t` relative to the finger.
    NegativeTangent,
}

impl SlideDirection {
    /// The slide direction for a required tangential force `tangential` (N).
    pub fn against(tangential: f32) -> Self {
        if tangential > 0.0 {
            Self::NegativeTangent
        } else {
            Self::PositiveTangent
        }
    }

    /// `+1.0` for `+t`, `-1.0` for `-t`.
    pub fn sign(self) -> f32 {
        match self {
            Self::PositiveTangent => 1.0,
            Self::NegativeTangent => -1.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tangent_is_normal_turned_left() {
        let c = Contact::new(Vector2::zeros(), Vector2::new(0.0, -1.0), 0.4).unwrap();
        assert_eq!(c.tangent(), Vector2::new(1.0, 0.0));
    }

    #[test]
    fn classification_at_the_edges() {
        assert_eq!(
            ContactState::classify(0.0, 0.0, 1.0),
            ContactState::Separates
        );
        assert_eq!(
            ContactState::classify(-1.0, 0.0, 1.0),
            ContactState::Separates
        );
        assert_eq!(
            ContactState::classify(f32::NAN, 0.0, 1.0),
            ContactState::Separates
        );
        assert_eq!(ContactState::classify(1.0, 0.5, 0.5), ContactState::Sticks);
        assert_eq!(
            ContactState::classify(1.0, -0.5001, 0.5),
            ContactState::Slips
        );
        assert_eq!(ContactState::classify(1.0, 0.0, 0.0), ContactState::Sticks);
    }

    #[test]
    fn refuses_bad_contacts() {
        let p = Vector2::zeros();
        let n = Vector2::new(1.0, 0.0);
        assert!(matches!(
            Contact::new(p, Vector2::new(1.01, 0.0), 0.1),
            Err(StaticsError::NormalNotUnit { .. })
        ));
        assert!(matches!(
            Contact::new(p, n, -0.1),
            Err(StaticsError::FrictionNegative { .. })
        ));
        assert!(matches!(
            Contact::new(Vector2::new(f32::NAN, 0.0), n, 0.1),
            Err(StaticsError::PositionNotFinite { .. })
        ));
        assert!(matches!(
            Contact::new(p, n, f32::INFINITY),
            Err(StaticsError::FrictionNotFinite { .. })
        ));
    }
}
