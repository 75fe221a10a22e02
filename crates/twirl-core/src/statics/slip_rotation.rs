//! Rotation with slip (eq 13, Figure 2-3): how far the object turns about
//! finger 2 while finger 1 slips, and how far finger 1 slides.
//!
//! # Model
//! Quasi-static, in the object's frame at the instant finger 1 starts to
//! slip (`beta = 0`); `beta` is the object's rotation about finger 2's
//! contact, counterclockwise positive (eq 5's beta).
//!
//! - Finger 2 is the pivot: its contact stays put on the object and in the
//!   world.
//! - Finger 1 keeps pushing F1r toward finger 2 along the world-fixed line it
//!   started on (the spherical servo holds its angle about finger 2) and
//!   slides along face 1. By eq 5 its contact is where that line meets face 1:
//!   `|r_1| = r_o / cos(alpha1 - beta)`, at `r_o tan(alpha1 - beta)` along the
//!   face from the foot of the normal through finger 2.
//! - Finger 3's contact moves with the object and its force is fixed in the
//!   object's frame (its polar components about finger 2 do not change, as
//!   with a spherical servo centred on finger 2). Its force angle is constant.
//!
//! At each `beta` the grasp is solved ([`solve_grasp_along`], F1r along the
//! world-fixed line turned into the object's frame) with finger 1 moved
//! along its face. The rotation runs in the direction finger 1 slides (its
//! contact moves along `sign(F1.t) t_1` on the object) and stops at the first
//! `beta` where every finger sticks. Eq. 13 then gives the slide:
//! `ds = r_o (tan(alpha1) - tan(alpha1 - beta))`. The printed eq 13 writes
//! `alpha1''` (finger 1's force angle) for the final `alpha1 - beta` (the
//! geometric angle of the line to finger 2); the two agree when finger 3's
//! moment about finger 2 vanishes (F1theta = 0). twirl uses the geometric
//! angle, which is what the distance along the face is.
//!
//! Fingertips of radius r_f ([`SlipRotationModel::rounded`]): the servo
//! pushes finger 1's fingertip centre toward finger 2's, so F1r's line joins
//! the centres, and finger 2's fingertip turns with the object, which turns
//! about that centre. The same construction then runs on the centres: `r_o`
//! from the pivot centre to face 1's line moved r_f outward, `alpha1` the
//! centre line's angle, finger 1's contact r_f inside its centre, and the
//! statics solved with F1r along the centre line ([`solve_grasp_along`]).
//! Its slide on the face is eq 13's move less the roll `r_f beta` of a
//! fingertip that keeps its world orientation ([`RotatedGrasp::slide`]).
//!
//! The prediction fails when finger 1's contact reaches the end of its face
//! first (the only contact that moves on the object), or when finger 2 or
//! finger 1 leaves its cone the wrong way (slips or separates) on the way.
//!
//! Inputs the simulator has: the bar polygon in the object frame, the three
//! contact points and the forces, all transformed into the object frame; to
//! compare world quantities, rotate the results by `beta` about finger 2.

use core::fmt;

use nalgebra::Vector2;

use super::planar::{angle_between, rotate};
use super::{
    ContactState, FaceContact, Finger, GraspLoad, GraspSolution, StaticsError, solve_grasp_along,
};

/// The largest step (rad) of the scan for the stopping angle; the crossing
/// is then refined by bisection.
pub const SCAN_STEP: f32 = 0.25 * core::f32::consts::PI / 180.0;

/// Why the eq 13 prediction has no answer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SlipRotationError {
    /// The grasp itself is invalid.
    Statics(StaticsError),
    /// The fingertip radius is negative or not finite (m).
    FingertipRadiusInvalid {
        /// The radius as given (m).
        radius_m: f32,
    },
    /// Finger 1 does not slip at `beta = 0`: there is no Figure 2-3 rotation.
    Finger1DoesNotSlip {
        /// Finger 1's state at the start.
        state: ContactState,
    },
    /// Finger 2 or 3 does not stick at `beta = 0`: the pivot model does not apply.
    FingerBreaksAtStart {
        /// The finger.
        finger: Finger,
        /// Its state.
        state: ContactState,
    },
    /// On the way, before finger 1 is back in its cone, a finger breaks the
    /// model: finger 2 slips or separates, or finger 1 separates.
    FingerBreaksDuringRotation {
        /// The finger.
        finger: Finger,
        /// The rotation at which it was seen (rad).
        beta: f32,
        /// Its state there.
        state: ContactState,
    },
    /// Finger 1's contact reaches the end of its face at `beta` while it
    /// still slips (or `beta` asked of [`SlipRotationModel::at`] lies beyond).
    FaceExhausted {
        /// The rotation (rad).
        beta: f32,
    },
}

impl From<StaticsError> for SlipRotationError {
    fn from(e: StaticsError) -> Self {
        Self::Statics(e)
    }
}

impl fmt::Display for SlipRotationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::Statics(e) => e.fmt(f),
            Self::FingertipRadiusInvalid { radius_m } => write!(
                f,
                "fingertip radius = {radius_m} m: it must be finite and >= 0"
            ),
            Self::Finger1DoesNotSlip { state } => write!(
                f,
                "finger 1 state = {}: it must slip for a rotation about finger 2",
                state.as_str()
            ),
            Self::FingerBreaksAtStart { finger, state } => write!(
                f,
                "finger {} state = {} at beta = 0: it must stick",
                finger.number(),
                state.as_str()
            ),
            Self::FingerBreaksDuringRotation {
                finger,
                beta,
                state,
            } => write!(
                f,
                "finger {} state = {} at beta = {beta} rad, before finger 1 is back in its cone",
                finger.number(),
                state.as_str()
            ),
            Self::FaceExhausted { beta } => write!(
                f,
                "beta = {beta} rad: finger 1's contact reaches the end of its face while it slips"
            ),
        }
    }
}

impl core::error::Error for SlipRotationError {}

/// The grasp after the object has turned by `beta` about finger 2, in the
/// object frame of `beta = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotatedGrasp {
    /// The rotation about finger 2 (rad, counterclockwise positive).
    pub beta: f32,
    /// Eq. 5: finger 1's contact on face 1 (m).
    pub finger1_contact: Vector2<f32>,
    /// Eq. 13: how far finger 1's contact has moved along `t_1` (m, signed).
    pub slip_distance: f32,
    /// How far finger 1 has slid along `t_1` (m, signed): eq 13's move less
    /// the part its fingertip rolls, `r_f beta`, for a fingertip that keeps
    /// its orientation in the world while the object turns (twirl's gait
    /// holds the pusher's distal link so). Equal to `slip_distance` at r_f = 0.
    pub slide: f32,
    /// The forces at this `beta` (N).
    pub solution: GraspSolution,
}

/// The geometry of a Figure 2-3 rotation, ready to be evaluated at any `beta`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlipRotationModel {
    grasp: [FaceContact; 3],
    load: GraspLoad,
    /// Unit direction of F1r (from finger 1 toward the pivot point) at `beta = 0`.
    push: Vector2<f32>,
    /// The point the object turns about, on F1r's line: finger 2's contact,
    /// or its fingertip's centre (object frame, m).
    pivot: Vector2<f32>,
    /// The fingertips' radius r_f (m); 0 for the paper's point contacts.
    fingertip_radius: f32,
    r_o: f32,
    alpha1: f32,
}

impl SlipRotationModel {
    /// The model for contacts in the order finger 1, 2, 3 (object frame) and
    /// their load: the paper's point contacts ([`rounded`](Self::rounded)
    /// with r_f = 0).
    ///
    /// # Errors
    /// [`SlipRotationError::Statics`] with the errors of [`solve_grasp`](super::solve_grasp), or
    /// [`StaticsError::PivotNotOpposite`] when finger 2 is not on the inner
    /// side of face 1.
    pub fn new(grasp: &[FaceContact; 3], load: &GraspLoad) -> Result<Self, SlipRotationError> {
        Self::rounded(grasp, load, 0.0)
    }

    /// The model for fingertips of radius `fingertip_radius_m` (r_f, m), as
    /// a spherical servo centred on finger 2's fingertip sees them: finger
    /// 2's fingertip turns with the object (its contact does not roll), so
    /// the object turns about that fingertip's centre, r_f outside its
    /// contact; finger 1's servo pushes its fingertip's centre along the
    /// world-fixed line through that centre, so F1r's line joins the
    /// centres, not the contacts, and finger 1's contact is where its
    /// fingertip, centred on that line, touches face 1. In eq 5 and eq 13
    /// this puts `r_o` at the normal distance from the pivot centre to face
    /// 1's line moved r_f outward (W + 2 r_f for parallel faces W apart)
    /// and `alpha1` at the centre line's angle, which is less than the
    /// contacts' (their line runs across only W). At r_f = 0 it is the
    /// paper's model.
    ///
    /// # Errors
    /// Those of [`new`](Self::new), and [`SlipRotationError::FingertipRadiusInvalid`]
    /// for a radius that is negative or not finite.
    pub fn rounded(
        grasp: &[FaceContact; 3],
        load: &GraspLoad,
        fingertip_radius_m: f32,
    ) -> Result<Self, SlipRotationError> {
        if !(fingertip_radius_m >= 0.0 && fingertip_radius_m.is_finite()) {
            return Err(SlipRotationError::FingertipRadiusInvalid {
                radius_m: fingertip_radius_m,
            });
        }
        let contacts = grasp.map(|g| *g.contact());
        // The polar form has checked that fingers 1 and 2 are apart and
        // finger 2 lies inside face 1 (r_o > 0).
        super::PolarGrasp::new(&contacts, load)?;
        let [c1, c2, _] = contacts;
        let r_f = fingertip_radius_m;
        let centre1 = c1.position() - r_f * c1.normal();
        let pivot = c2.position() - r_f * c2.normal();
        let r_o = c1.normal().dot(&(pivot - c1.position())) + r_f;
        if !(r_o > 0.0) {
            return Err(StaticsError::PivotNotOpposite { r_o }.into());
        }
        let push = (pivot - centre1)
            .try_normalize(0.0)
            .ok_or(StaticsError::FingersCoincide { distance: 0.0 })?;
        Ok(Self {
            grasp: *grasp,
            load: *load,
            push,
            pivot,
            fingertip_radius: r_f,
            r_o,
            alpha1: angle_between(c1.normal(), push),
        })
    }

    /// The point the object turns about: finger 2's contact, or for rounded
    /// fingertips its fingertip's centre (object frame, m).
    pub fn pivot(&self) -> Vector2<f32> {
        self.pivot
    }

    /// Eq. 5: `r_o` (m), the normal distance from finger 2 to face 1 (for
    /// rounded fingertips, from the pivot centre to face 1's line moved r_f
    /// outward, where finger 1's fingertip centre runs).
    pub fn r_o(&self) -> f32 {
        self.r_o
    }

    /// Eq. 5: `alpha1` (rad), the angle from `n_1` to F1r's line at `beta = 0`
    /// (for rounded fingertips, the line between the centres).
    pub fn alpha1(&self) -> f32 {
        self.alpha1
    }

    /// Eq. 13: finger 1's slide along `t_1` at rotation `beta` (m),
    /// `r_o (tan(alpha1) - tan(alpha1 - beta))`.
    ///
    /// # Errors
    /// [`SlipRotationError::FaceExhausted`] for a `beta` that
    /// [`at`](Self::at) refuses (beyond the face, or not finite).
    pub fn slip_distance(&self, beta: f32) -> Result<f32, SlipRotationError> {
        self.check_beta(beta)?;
        Ok(self.eq13(beta))
    }

    /// Eq. 13, for a `beta` already checked.
    fn eq13(&self, beta: f32) -> f32 {
        self.r_o * (libm::tanf(self.alpha1) - libm::tanf(self.alpha1 - beta))
    }

    /// `Ok` when finger 1's contact stays on its face at `beta` (within
    /// rounding of its ends).
    fn check_beta(&self, beta: f32) -> Result<(), SlipRotationError> {
        let (lo, hi) = self.beta_limits();
        let slack = 1e-6 * (1.0 + hi - lo);
        if beta >= lo - slack && beta <= hi + slack {
            Ok(())
        } else {
            Err(SlipRotationError::FaceExhausted { beta })
        }
    }

    /// Eq. 5 inverted: the rotations (rad) at which finger 1's contact
    /// reaches either end of face 1, as `(negative, positive)`.
    pub fn beta_limits(&self) -> (f32, f32) {
        let c1 = self.grasp[0].contact();
        let face = self.grasp[0].face();
        let t1 = c1.tangent();
        let beta_at = |s: f32| self.alpha1 - libm::atanf((t1.dot(&self.pivot) - s) / self.r_o);
        // t_1 runs from the face's end toward its start.
        (beta_at(t1.dot(&face.end())), beta_at(t1.dot(&face.start())))
    }

    /// Eq. 5: the grasp after a rotation `beta` (rad) about the pivot, finger
    /// 1's contact where the line of F1r meets face 1,
    /// `|r_1| = r_o / cos(alpha1 - beta)` (for rounded fingertips, where
    /// finger 1's fingertip centred on that line touches it).
    ///
    /// # Errors
    /// [`SlipRotationError::FaceExhausted`] when finger 1's contact would lie
    /// beyond its face (or `beta` is not finite), and the errors of
    /// [`solve_grasp`](super::solve_grasp).
    pub fn at(&self, beta: f32) -> Result<RotatedGrasp, SlipRotationError> {
        self.check_beta(beta)?;
        let [g1, g2, g3] = &self.grasp;
        let c1 = g1.contact();
        let push = rotate(self.push, -beta);
        let along_normal = c1.normal().dot(&push);
        if !(along_normal > 0.0) {
            return Err(SlipRotationError::FaceExhausted { beta });
        }
        let centre1 = self.pivot - (self.r_o / along_normal) * push;
        let finger1_contact = centre1 + self.fingertip_radius * c1.normal();
        let contacts = [c1.moved_to(finger1_contact)?, *g2.contact(), *g3.contact()];
        let solution = solve_grasp_along(&contacts, &self.load, push)?;
        let slip_distance = self.eq13(beta);
        Ok(RotatedGrasp {
            beta,
            finger1_contact,
            slip_distance,
            slide: slip_distance - self.fingertip_radius * beta,
            solution,
        })
    }

    /// Eq. 13 and Figure 2-3: the rotation at which every force is back inside
    /// its friction cone, for a grasp whose finger 1 slips at `beta = 0`.
    ///
    /// # Errors
    /// [`SlipRotationError::Finger1DoesNotSlip`],
    /// [`SlipRotationError::FingerBreaksAtStart`],
    /// [`SlipRotationError::FingerBreaksDuringRotation`],
    /// [`SlipRotationError::FaceExhausted`] (no such `beta` before finger 1's
    /// contact leaves its face), and the errors of [`SlipRotationModel::at`].
    pub fn predict(&self) -> Result<RotatedGrasp, SlipRotationError> {
        let start = self.at(0.0)?.solution;
        let f1 = start.finger(Finger::One);
        if f1.state != ContactState::Slips {
            return Err(SlipRotationError::Finger1DoesNotSlip { state: f1.state });
        }
        for finger in [Finger::Two, Finger::Three] {
            let state = start.finger(finger).state;
            if state != ContactState::Sticks {
                return Err(SlipRotationError::FingerBreaksAtStart { finger, state });
            }
        }
        // beta > 0 moves finger 1's contact along +t_1 (ds/dbeta = r_o / cos^2 > 0);
        // the finger slides where its excess tangential force points.
        let (lo, hi) = self.beta_limits();
        let limit = if f1.tangential > 0.0 { hi } else { lo };
        let steps = libm::ceilf(limit.abs() / SCAN_STEP).clamp(1.0, 4096.0) as u16;
        let mut previous = 0.0;
        for i in 1..=steps {
            let beta = limit * f32::from(i) / f32::from(steps);
            let here = self.at(beta)?;
            if here.solution.in_equilibrium() {
                return self.refine(previous, here);
            }
            check_model(&here)?;
            previous = beta;
        }
        Err(SlipRotationError::FaceExhausted { beta: limit })
    }

    /// Bisects between `outside` (some finger breaks) and `inside` (all stick).
    fn refine(
        &self,
        mut outside: f32,
        mut inside: RotatedGrasp,
    ) -> Result<RotatedGrasp, SlipRotationError> {
        for _ in 0..40 {
            let mid = 0.5 * (outside + inside.beta);
            if mid == outside || mid == inside.beta {
                break;
            }
            let here = self.at(mid)?;
            if here.solution.in_equilibrium() {
                inside = here;
            } else {
                outside = mid;
            }
        }
        Ok(inside)
    }
}

/// During the rotation finger 1 may slip, but the pivot must hold and finger 1 stay on.
fn check_model(here: &RotatedGrasp) -> Result<(), SlipRotationError> {
    let s = &here.solution;
    let f1 = s.finger(Finger::One).state;
    let f2 = s.finger(Finger::Two).state;
    if f2 != ContactState::Sticks {
        return Err(SlipRotationError::FingerBreaksDuringRotation {
            finger: Finger::Two,
            beta: here.beta,
            state: f2,
        });
    }
    if f1 == ContactState::Separates {
        return Err(SlipRotationError::FingerBreaksDuringRotation {
            finger: Finger::One,
            beta: here.beta,
            state: f1,
        });
    }
    Ok(())
}

/// Eq. 13 and Figure 2-3 in one call: [`SlipRotationModel::new`] then
/// [`SlipRotationModel::predict`].
///
/// # Errors
/// Those of both.
pub fn predict_slip_rotation(
    grasp: &[FaceContact; 3],
    load: &GraspLoad,
) -> Result<RotatedGrasp, SlipRotationError> {
    SlipRotationModel::new(grasp, load)?.predict()
}
