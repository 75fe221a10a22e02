//! Errors of the finger geometry, kinematics and inverse kinematics.

use core::fmt;

use crate::finite::{NotFinite, write_out_of_range};

crate::finite::input_error_enum! {
    /// Why a [`FingerGeometry`](super::FingerGeometry) (or a layout it is
    /// built from) is unusable.
    ///
    /// `field` names the datum as the caller wrote it (`"joints[1].axis.y"`,
    /// `"fingertip_radius"`, ...).
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub enum GeometryError {
        not_finite: "`\"joints[1].axis.y\"`...",
        out_of_range: "a length or angle that must be > 0, or >= 0: see the field's docs",
        /// A joint axis is not of unit length within
        /// [`AXIS_UNIT_TOLERANCE`](super::AXIS_UNIT_TOLERANCE).
        AxisNotUnit {
            /// 1, 2 or 3.
            joint: u8,
            /// The axis' length.
            norm: f32,
        },
        /// The base rotation's matrix is not orthonormal with determinant +1
        /// within [`AXIS_UNIT_TOLERANCE`](super::AXIS_UNIT_TOLERANCE).
        BaseRotationNotProper {
            /// max |R^T R - I| entry, or |det R - 1| if larger.
            deviation: f32,
        },
        /// Joint 3's link (joint 3 to the nominal contact, length l_f) is
        /// shorter than [`MIN_LINK_LENGTH_M`](super::MIN_LINK_LENGTH_M) or runs
        /// along joint 3's axis, so neither the distal direction nor the pad is
        /// defined.
        DegenerateDistalLink {
            /// l_f, m.
            contact_length: f32,
            /// |axis_3 x distal direction| (1 when perpendicular).
            sine_to_axis: f32,
        },
        /// The fingertip (`distal_length`) ends before the nominal contact.
        DistalShorterThanContact {
            /// `distal_length`, m.
            distal_length: f32,
            /// l_f = `|joints[2].link|`, m.
            contact_length: f32,
        },
    }
}

impl fmt::Display for GeometryError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::NotFinite { field, value } => NotFinite { field, value }.fmt(f),
            Self::OutOfRange { field, value } => write_out_of_range(f, field, value),
            Self::AxisNotUnit { joint, norm } => write!(
                f,
                "joints[{}].axis must be a unit vector, its length is {norm}",
                joint - 1
            ),
            Self::BaseRotationNotProper { deviation } => write!(
                f,
                "base_rotation must be a proper rotation, it deviates by {deviation}"
            ),
            Self::DegenerateDistalLink {
                contact_length,
                sine_to_axis,
            } => write!(
                f,
                "joints[2].link must be longer than {} m and not along joints[2].axis, \
                 got length {contact_length} m, sine to the axis {sine_to_axis}",
                super::MIN_LINK_LENGTH_M
            ),
            Self::DistalShorterThanContact {
                distal_length,
                contact_length,
            } => write!(
                f,
                "distal_length must be >= the contact length l_f = {contact_length} m, \
                 got {distal_length} m"
            ),
        }
    }
}

impl core::error::Error for GeometryError {}

/// Why forward kinematics or the Jacobian-transpose map failed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum KinematicsError {
    /// An input is NaN or infinite (`"q[0]"`, `"force.x"`, `"jacobian"`...).
    NotFinite {
        /// The offending input.
        field: &'static str,
        /// Its value.
        value: f32,
    },
    /// Finite inputs gave a result too large for f32.
    Overflow {
        /// The quantity that overflowed.
        field: &'static str,
    },
    /// The finger's geometry is unusable.
    Geometry(GeometryError),
}

impl fmt::Display for KinematicsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::NotFinite { field, value } => NotFinite { field, value }.fmt(f),
            Self::Overflow { field } => write!(f, "{field} overflowed f32"),
            Self::Geometry(e) => write!(f, "finger geometry: {e}"),
        }
    }
}

impl core::error::Error for KinematicsError {}

impl From<GeometryError> for KinematicsError {
    fn from(e: GeometryError) -> Self {
        Self::Geometry(e)
    }
}

/// Which closed form an inverse-kinematics call needed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// Joints 2 and 3 parallel, joint 1 not parallel to them.
    StanfordJpl,
    /// All three joint axes parallel.
    Planar,
}

impl fmt::Display for Layout {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::StanfordJpl => "Stanford/JPL (joint 1 not parallel to joints 2 and 3, which are)",
            Self::Planar => "planar (all joint axes parallel)",
        })
    }
}

/// Why inverse kinematics found no joint angles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InverseKinematicsError {
    /// An input is NaN or infinite (`"target.x"`, `"distal_direction.z"`).
    NotFinite {
        /// The offending input.
        field: &'static str,
        /// Its value.
        value: f32,
    },
    /// The target lies outside the annulus joints 2 and 3 (planar: joints 1
    /// and 2) can reach in their plane.
    OutOfReach {
        /// The fingertip target (world, m).
        target: [f32; 3],
        /// In-plane distance from the reach centre (joint 2's position;
        /// planar: joint 1's) to the point to place (the tip; planar: joint
        /// 3), m.
        distance: f32,
        /// Smallest reachable distance, m.
        min: f32,
        /// Largest reachable distance, m.
        max: f32,
    },
    /// No joint 1 angle turns the finger's plane through the target
    /// (Stanford/JPL), or the target is off the finger's plane (planar).
    OutOfPlane {
        /// The fingertip target (world, m).
        target: [f32; 3],
        /// How far it misses, m.
        offset: f32,
    },
    /// The requested distal direction (planar layout) is parallel to the
    /// joint axes, so it sets no heading in the plane.
    HeadingAlongAxis {
        /// The requested distal direction (world).
        distal_direction: [f32; 3],
    },
    /// The finger's axes do not have the structure the closed form needs.
    WrongLayout {
        /// The layout the call solves for.
        expected: Layout,
        /// Which structural condition failed.
        reason: &'static str,
    },
    /// The posture that reaches the target puts a joint outside its
    /// limits (and so does the other elbow's).
    OutsideJointLimits(super::limits::JointLimitError),
    /// The finger's geometry is unusable.
    Geometry(GeometryError),
}

fn xyz(v: &[f32; 3]) -> impl fmt::Display + '_ {
    struct P<'a>(&'a [f32; 3]);
    impl fmt::Display for P<'_> {
        fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            write!(f, "({}, {}, {})", self.0[0], self.0[1], self.0[2])
        }
    }
    P(v)
}

impl fmt::Display for InverseKinematicsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            &Self::NotFinite { field, value } => NotFinite { field, value }.fmt(f),
            Self::OutOfReach {
                target,
                distance,
                min,
                max,
            } => write!(
                f,
                "target {} m is out of reach: distance {distance} m, reachable {min}..{max} m",
                xyz(target)
            ),
            Self::OutOfPlane { target, offset } => write!(
                f,
                "target {} m is out of reach: no joint 1 angle brings the finger's plane \
                 through it (misses by {offset} m)",
                xyz(target)
            ),
            Self::HeadingAlongAxis { distal_direction } => write!(
                f,
                "distal_direction {} is parallel to the joint axes and sets no heading",
                xyz(distal_direction)
            ),
            Self::WrongLayout { expected, reason } => {
                write!(f, "the finger is not of the {expected} layout: {reason}")
            }
            Self::OutsideJointLimits(e) => write!(f, "target out of reach: {e}"),
            Self::Geometry(e) => write!(f, "finger geometry: {e}"),
        }
    }
}

impl core::error::Error for InverseKinematicsError {}

impl From<GeometryError> for InverseKinematicsError {
    fn from(e: GeometryError) -> Self {
        Self::Geometry(e)
    }
}

crate::finite::from_not_finite!(KinematicsError, InverseKinematicsError);
