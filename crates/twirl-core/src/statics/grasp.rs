//! The three-finger planar grasp: its load, and the force each finger carries.

use nalgebra::Vector2;

use super::{Contact, ContactState, SlideDirection, StaticsError};
use crate::finite::all_finite;

/// One of the three fingers of section 2, by the paper's numbering.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Finger {
    /// Finger 1: applies F1r along the line toward finger 2; F1theta is a reaction.
    One,
    /// Finger 2: the fixed-position finger; both of its components are reactions.
    Two,
    /// Finger 3: applies the fully specified disturbance force F3.
    Three,
}

impl Finger {
    /// The three fingers in order.
    pub const ALL: [Finger; 3] = [Finger::One, Finger::Two, Finger::Three];

    /// The paper's number: 1, 2 or 3.
    pub fn number(self) -> u8 {
        match self {
            Self::One => 1,
            Self::Two => 2,
            Self::Three => 3,
        }
    }

    /// The index into three-element arrays: 0, 1 or 2.
    pub fn index(self) -> usize {
        usize::from(self.number() - 1)
    }
}

/// The specified forces of a grasp (N).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GraspLoad {
    /// F1r (N, > 0): finger 1's applied force along the line from finger 1
    /// toward finger 2 (a squeeze).
    pub f1r: f32,
    /// F3 (N): finger 3's disturbance force on the object.
    pub f3: Vector2<f32>,
}

impl GraspLoad {
    /// Checks that F1r is finite and positive and F3 finite.
    ///
    /// # Errors
    /// [`StaticsError::AppliedForceNotPositive`], [`StaticsError::DisturbanceNotFinite`].
    pub fn validate(&self) -> Result<(), StaticsError> {
        if !(self.f1r.is_finite() && self.f1r > 0.0) {
            return Err(StaticsError::AppliedForceNotPositive { f1r: self.f1r });
        }
        if !all_finite(&self.f3) {
            return Err(StaticsError::DisturbanceNotFinite {
                f3: [self.f3.x, self.f3.y],
            });
        }
        Ok(())
    }
}

/// The force one finger exerts on the object, resolved at its contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FingerForce {
    /// The force on the object (N).
    pub force: Vector2<f32>,
    /// Its component along the inward normal, F.n (N).
    pub normal: f32,
    /// Its component along the tangent t = n rotated +90 degrees, F.t (N).
    pub tangential: f32,
    /// Eq. 11: the force angle atan2(F.t, F.n) (rad), signed from the normal.
    pub force_angle: f32,
    /// The friction angle atan(mu) (rad).
    pub friction_angle: f32,
    /// Whether the contact sticks, slips or separates under this force.
    pub state: ContactState,
    /// For a slipping finger, which way the object slides relative to it.
    pub slide: Option<SlideDirection>,
}

impl FingerForce {
    /// Eq. 11: resolves `force` (N, on the object) at `contact` into its
    /// normal and tangential components, its force angle and its verdict.
    /// For a finite force (those of [`solve_grasp`](super::solve_grasp)
    /// are); a NaN force gives NaN components and counts as separating.
    pub fn at(contact: &Contact, force: Vector2<f32>) -> Self {
        let (normal, tangential) = contact.components(force);
        let state = ContactState::classify(normal, tangential, contact.mu());
        Self {
            force,
            normal,
            tangential,
            force_angle: libm::atan2f(tangential, normal),
            friction_angle: contact.friction_angle(),
            state,
            slide: (state == ContactState::Slips).then(|| SlideDirection::against(tangential)),
        }
    }
}

/// The equilibrium forces of a three-finger grasp and their verdicts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GraspSolution {
    /// The fingers' forces, `fingers[0]` being finger 1.
    pub fingers: [FingerForce; 3],
    /// Eq. 8: F1theta (N), finger 1's reaction along theta_1 = r_1 rotated
    /// +90 degrees, r_1 pointing from finger 2 to finger 1.
    pub f1_theta: f32,
}

impl GraspSolution {
    /// One finger's force.
    pub fn finger(&self, finger: Finger) -> &FingerForce {
        match finger {
            Finger::One => &self.fingers[0],
            Finger::Two => &self.fingers[1],
            Finger::Three => &self.fingers[2],
        }
    }

    /// True when every finger sticks: the grasp holds the object still.
    pub fn in_equilibrium(&self) -> bool {
        self.fingers.iter().all(|f| f.state == ContactState::Sticks)
    }

    /// The fingers that slip or separate, in order.
    pub fn breaking_fingers(&self) -> impl Iterator<Item = Finger> + '_ {
        Finger::ALL
            .into_iter()
            .filter(|&f| self.finger(f).state != ContactState::Sticks)
    }
}
