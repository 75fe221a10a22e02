//! Why a grasp could not be built or solved.

use core::fmt;

use super::{MIN_FACE_LENGTH, MIN_FINGER_SEPARATION, NORMAL_TOLERANCE};

/// An input the planar statics refuse, or a result that is not a finite number.
///
/// The `Display` text starts with the offending field and its value (for
/// example `mu = -0.1: friction coefficient must be >= 0`), so that a caller
/// reading a file can prefix the path of the field (`contact[2].`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StaticsError {
    /// A contact position has a NaN or infinite coordinate (m).
    PositionNotFinite {
        /// The position as given.
        position: [f32; 2],
    },
    /// A contact normal has a NaN or infinite coordinate.
    NormalNotFinite {
        /// The normal as given.
        normal: [f32; 2],
    },
    /// A contact normal's length differs from 1 by more than [`NORMAL_TOLERANCE`].
    NormalNotUnit {
        /// The normal as given.
        normal: [f32; 2],
    },
    /// A friction coefficient is negative.
    FrictionNegative {
        /// The coefficient as given.
        mu: f32,
    },
    /// A friction coefficient is NaN or infinite.
    FrictionNotFinite {
        /// The coefficient as given.
        mu: f32,
    },
    /// Finger 1's applied force F1r (N) is not a finite number above zero.
    AppliedForceNotPositive {
        /// F1r as given (N).
        f1r: f32,
    },
    /// Finger 3's disturbance force (N) has a NaN or infinite component.
    DisturbanceNotFinite {
        /// F3 as given (N).
        f3: [f32; 2],
    },
    /// Fingers 1 and 2 are closer than [`MIN_FINGER_SEPARATION`]: the line
    /// along which F1r acts is undefined.
    FingersCoincide {
        /// Their distance (m).
        distance: f32,
    },
    /// The direction given for F1r is not a finite vector of non-zero length,
    /// or it points less than [`MIN_PUSH_COSINE`](super::MIN_PUSH_COSINE)
    /// toward finger 2.
    PushLineInvalid {
        /// The direction as given.
        direction: [f32; 2],
    },
    /// Finger 2 is not on the inner side of finger 1's face line (r_o <= 0),
    /// so the polar form of eqs 5-9 does not exist.
    PivotNotOpposite {
        /// The signed normal distance r_o from finger 2 to face 1's line (m).
        r_o: f32,
    },
    /// A face end point has a NaN or infinite coordinate (m).
    FaceNotFinite {
        /// The offending end point.
        point: [f32; 2],
    },
    /// A face is shorter than [`MIN_FACE_LENGTH`].
    FaceTooShort {
        /// Its length (m).
        length: f32,
    },
    /// A contact point is not on its face (farther than the tolerance from it).
    ContactOffFace {
        /// The contact point (m).
        point: [f32; 2],
        /// Its distance from the face segment (m).
        distance: f32,
    },
    /// A polygon has fewer than three vertices, is not counterclockwise, or
    /// has a non-finite vertex.
    PolygonInvalid {
        /// Its vertex count.
        vertices: usize,
        /// Its signed area (m^2, positive when counterclockwise).
        area: f32,
    },
    /// Finite inputs so large that a force or moment overflows f32.
    Overflow,
}

impl fmt::Display for StaticsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::PositionNotFinite { position: [x, y] } => {
                write!(f, "position = [{x}, {y}]: coordinates must be finite")
            }
            Self::NormalNotFinite { normal: [x, y] } => {
                write!(f, "normal = [{x}, {y}]: components must be finite")
            }
            Self::NormalNotUnit { normal: [x, y] } => write!(
                f,
                "normal = [{x}, {y}]: length {} is not 1 within {NORMAL_TOLERANCE}",
                libm::hypotf(x, y)
            ),
            Self::FrictionNegative { mu } => {
                write!(f, "mu = {mu}: friction coefficient must be >= 0")
            }
            Self::FrictionNotFinite { mu } => {
                write!(f, "mu = {mu}: friction coefficient must be finite")
            }
            Self::AppliedForceNotPositive { f1r } => write!(
                f,
                "f1r = {f1r}: finger 1's applied force must be a finite number > 0 N"
            ),
            Self::DisturbanceNotFinite { f3: [x, y] } => {
                write!(f, "f3 = [{x}, {y}]: finger 3's force must be finite")
            }
            Self::FingersCoincide { distance } => write!(
                f,
                "distance between fingers 1 and 2 = {distance} m: they must be at least \
                 {MIN_FINGER_SEPARATION} m apart"
            ),
            Self::PushLineInvalid { direction: [x, y] } => write!(
                f,
                "push = [{x}, {y}]: F1r's direction must be finite, non-zero and point toward finger 2"
            ),
            Self::PivotNotOpposite { r_o } => write!(
                f,
                "r_o = {r_o} m: finger 2 must lie on the inner side of finger 1's face"
            ),
            Self::FaceNotFinite { point: [x, y] } => {
                write!(f, "face end = [{x}, {y}]: coordinates must be finite")
            }
            Self::FaceTooShort { length } => write!(
                f,
                "face length = {length} m: a face must be at least {MIN_FACE_LENGTH} m long"
            ),
            Self::ContactOffFace {
                point: [x, y],
                distance,
            } => write!(
                f,
                "contact = [{x}, {y}]: it lies {distance} m from its face"
            ),
            Self::PolygonInvalid { vertices, area } => write!(
                f,
                "polygon of {vertices} vertices, signed area {area} m^2: need at least 3 finite \
                 vertices in counterclockwise order"
            ),
            Self::Overflow => f.write_str("inputs too large: a force or moment overflows f32"),
        }
    }
}

impl core::error::Error for StaticsError {}
