//! The pose estimate's errors.

use core::fmt;

use twirl_core::finite::NotFinite;

/// Why the pose estimator refused a configuration, a regrasp or a tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PoseEstimateError {
    /// An input is NaN or infinite (`"fingertips[1].y"`,
    /// `"fingertip_angles[2]"`, `"initial.angle_rad"`).
    NotFinite {
        /// The offending input.
        field: &'static str,
        /// Its value.
        value: f32,
    },
    /// A configuration number outside its range
    /// (`"section.circumradius_m"`, `"fingertip_radius_m"`).
    OutOfRange {
        /// The offending field.
        field: &'static str,
        /// Its value.
        value: f32,
    },
    /// A regular section with fewer than 3 or more than
    /// [`MAX_FACES`](super::MAX_FACES) faces (`"section.faces"`).
    FaceCount {
        /// The count given.
        faces: usize,
    },
    /// A finger index that is not 0, 1 or 2 (`"finger"`).
    UnknownFinger {
        /// The index given.
        finger: usize,
    },
    /// A face index the section does not have (`"face"`, or
    /// `"faces[i]"` for an initial grasp).
    UnknownFace {
        /// The finger said to be on it.
        finger: usize,
        /// The face given.
        face: usize,
        /// How many faces the section has.
        faces: usize,
    },
}

impl From<NotFinite> for PoseEstimateError {
    fn from(NotFinite { field, value }: NotFinite) -> Self {
        Self::NotFinite { field, value }
    }
}

impl fmt::Display for PoseEstimateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::NotFinite { field, value } => write!(f, "{field} must be finite, got {value}"),
            Self::OutOfRange { field, value } => {
                write!(f, "{field} is out of its range, got {value}")
            }
            Self::FaceCount { faces } => write!(
                f,
                "section.faces = {faces}: a regular section has 3 to {} faces",
                super::MAX_FACES
            ),
            Self::UnknownFinger { finger } => {
                write!(f, "finger = {finger}: the hand has fingers 0, 1 and 2")
            }
            Self::UnknownFace {
                finger,
                face,
                faces,
            } => write!(
                f,
                "face = {face} (finger {finger}): the section has faces 0 to {}",
                faces.saturating_sub(1)
            ),
        }
    }
}

impl core::error::Error for PoseEstimateError {}
