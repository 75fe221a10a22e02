//! Who does what in a regrasp: roles, the paper's operations, and
//! section 2's finger labels.

/// The roles of one regrasp (see the module docs): `h` is brought
/// around, `p` is the other finger on h's face, `q` is alone on the
/// opposite face. Finger indices 0-2.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Roles {
    /// H: the finger brought around to the other side of the object.
    pub h: usize,
    /// P: the finger sharing H's face; applies a force toward Q.
    pub p: usize,
    /// Q: alone on the opposite face; rolls about P.
    pub q: usize,
}

impl Roles {
    /// The roles of the next regrasp: H lands beside Q and becomes P, Q is
    /// brought around next, P is left alone and becomes Q.
    pub const fn next(self) -> Self {
        Self {
            h: self.q,
            p: self.h,
            q: self.p,
        }
    }

    /// True when h, p and q are 0, 1 and 2 in some order.
    pub fn is_permutation(&self) -> bool {
        let mut seen = [false; 3];
        for i in [self.h, self.p, self.q] {
            match seen.get_mut(i) {
                Some(s) if !*s => *s = true,
                _ => return false,
            }
        }
        true
    }

    /// The finger's role.
    pub fn role_of(&self, finger: usize) -> Option<Role> {
        match finger {
            f if f == self.h => Some(Role::H),
            f if f == self.p => Some(Role::P),
            f if f == self.q => Some(Role::Q),
            _ => None,
        }
    }
}

/// A finger's role in a regrasp.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// Brought around.
    H,
    /// On H's face, applying a force toward Q.
    P,
    /// Alone on the opposite face, rolling about P.
    Q,
}

impl Role {
    /// The paper's operation (Figure 3-3) this role carries out.
    pub const fn operation(self) -> Operation {
        match self {
            Self::H => Operation::BringAround,
            Self::P => Operation::ForceTowardNextLower,
            Self::Q => Operation::RollAboutNextHigher,
        }
    }
}

/// The three finger operations of the paper's twirling gait (Figure 3-3),
/// in the order each finger runs them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Operation {
    /// "Bringing a finger around to the other side of the object."
    BringAround,
    /// "Applying a force directed towards the next lower number finger."
    ForceTowardNextLower,
    /// "Rolling about the next higher number finger."
    RollAboutNextHigher,
}

impl Operation {
    /// The operation that follows this one for the same finger.
    pub const fn next(self) -> Self {
        match self {
            Self::BringAround => Self::ForceTowardNextLower,
            Self::ForceTowardNextLower => Self::RollAboutNextHigher,
            Self::RollAboutNextHigher => Self::BringAround,
        }
    }
}

/// The phases of one regrasp, in order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// H lifts off its face; P and Q pinch.
    Lift,
    /// H travels round against the bar's turn, at clearance.
    Travel,
    /// H lands beside Q, pushing; one finger holds position.
    Land,
    /// All three turn the bar about its estimated centre until the sensed
    /// stop (the sweep gait).
    Sweep,
    /// Q rolls the bar about P while H is brought around (the paper gait).
    Roll,
    /// H pushes toward P, Q pushes the bar about P, and the bar turns
    /// about P while H slides, until H's force is back in its cone (the
    /// paper gait's Figure 2-3 motion).
    Slip,
}

/// Which finger holds position while H lands: the one that section 2 calls
/// finger 2, the fixed finger.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FixedFinger {
    /// Q (the sweep gait's default: it worked, 30 of 30 regrasps).
    Q,
    /// P, the paper's reading (H pushes toward P, Q
    /// is the disturbance): for comparing in the simulator.
    P,
}

/// A phase's fingers in section 2's terms.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StaticsLabels {
    /// Two fingers hold (section 2's two-finger case: colinear forces of
    /// equal size inside both cones); the third is off the object.
    Pinch {
        /// The two holding fingers.
        fingers: [usize; 2],
        /// The finger off the object.
        free: usize,
    },
    /// Section 2's three-finger grasp (Figure 2-1).
    ThreeFinger {
        /// Finger 1: its force is specified along the line toward the fixed
        /// finger; the one that slips in Figure 2-3.
        pusher: usize,
        /// Finger 2: the fixed (position-held) finger.
        fixed: usize,
        /// Finger 3: the specified disturbance force.
        disturbance: usize,
    },
    /// All three servo about the bar's estimated centre and the bar turns
    /// by command, not by slip: none of section 2's labels applies.
    CommandedRotation,
}
