//! Finger kinematics, the hand geometry and the Jacobian transpose (eq 20).
//!
//! A finger is a three-revolute serial chain described by data
//! ([`FingerGeometry`]: a base pose, and per joint an axis and a link
//! vector), so one code path serves the Stanford/JPL layout (joint 1's axis
//! perpendicular to joints 2 and 3, which are parallel) and the planar
//! stand-in (all axes along z). [`FingerGeometry::kinematics`] gives the
//! nominal contact point and the Jacobian together (the servo needs both
//! every tick), [`joint_torques`] is eq 20, and inverse kinematics is closed
//! form for both layouts ([`inverse`]).
//!
//! The link lengths of the Stanford/JPL hand were never published; the
//! defaults ([`StanfordJplDimensions`], [`HandGeometry::default`]) are
//! chosen and their reasons documented field by field.
//!
//! ```
//! use nalgebra::Vector3;
//! use twirl_core::finger::{ElbowBranch, HandGeometry, StanfordJplHandLayout};
//!
//! let layout = StanfordJplHandLayout::default();
//! let hand = HandGeometry::default();
//! let thumb = &hand.fingers[0];
//! let q = layout.nominal_joint_angles()[0];
//! let k = thumb.kinematics(&q).unwrap();
//! // The pad touches the -y face of the 4 cm bar.
//! let (contact, normal) = layout.nominal_contacts()[0];
//! assert!((k.tip + k.pad_direction * thumb.fingertip_radius - contact).norm() < 1e-6);
//! assert!((k.pad_direction - normal).norm() < 1e-6);
//! // Squeeze the bar with 1 N: eq 20.
//! let tau = k.joint_torques(&(normal * 1.0)).unwrap();
//! // And back: inverse kinematics finds the posture again.
//! let q_back = thumb.inverse_kinematics_stanford_jpl(&k.tip, ElbowBranch::Extended).unwrap();
//! assert!(q_back.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-4));
//! # let _ = tau; let _ = Vector3::<f32>::zeros();
//! ```

mod chain;
mod error;
mod geometry;
mod hand;
pub mod inverse;
mod kinematics;
mod layout;
mod limits;
mod palm;

pub use chain::{ChainPosture, FingerChain, rotate, rotate_back};
pub use error::{GeometryError, InverseKinematicsError, KinematicsError, Layout};
pub use geometry::{
    AXIS_UNIT_TOLERANCE, FingerGeometry, Joint, MIN_DISTAL_SINE, MIN_LINK_LENGTH_M,
};
pub use hand::{HandGeometry, HandGeometryError, PlanarHandLayout, StanfordJplHandLayout};
pub use inverse::ElbowBranch;
pub use kinematics::{FingerKinematics, joint_torques};
pub use layout::{AxialHandLayout, PlanarDimensions, StanfordJplDimensions};
pub use limits::{JointLimitError, JointLimits, LimitSide};
pub use palm::StanfordJplPalmLayout;

pub(crate) use kinematics::point_jacobian;
