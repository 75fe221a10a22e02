//! The three-finger spherical force servo (eqs 14-20).
//!
//! One servo tick ([`ForceServo::tick`]) takes the joint angles and
//! velocities of the three fingers and one [`FingerSetpoint`] per finger
//! and returns joint torques: forward kinematics and the Jacobian, the
//! origin resolved afresh (a world point, another finger's fingertip, or an
//! object-centre estimate), the spherical error, stiffness and bias, K_s,
//! damping (eqs 14-19, in `twirl_core::spherical`), a force limit, and
//! `tau = J^T F_s` (eq 20). It is stateless, allocation-free and `no_std`:
//! the same call runs on the host, in the simulator and in firmware, and is
//! what `benches/servo.rs` times.
//!
//! The tick splits in two for the gait, which must see the fingertips
//! before it chooses set points: [`ForceServo::sense`] (kinematics only)
//! then [`ForceServo::forces`].
//!
//! Decisions: the servo's fingertip is the paper's nominal contact point
//! (r_f = 0, fixed l_f: the finger module's `tip`); damping acts on the
//! fingertip's world velocity as eq 19 prints it unless the set point asks
//! for velocity relative to its origin ([`DampingReference`]); F_s is
//! scaled down to [`ServoConfig::max_force_n`]. An object-pose estimate is
//! an input ([`HandInput`]), read by [`Origin::ObjectCentre`]; with tactile
//! sensing the force is applied at the sensed contact instead of the
//! assumed one ([`ForceServo::forces_at_contacts`], eq 22's J').
//!
//! ```
//! use nalgebra::Vector3;
//! use twirl_core::finger::{HandGeometry, StanfordJplHandLayout};
//! use twirl_core::spherical::SphericalSetpoint;
//! use twirl_servo::force_servo::{FingerSetpoint, ForceServo, HandInput, Origin, ServoConfig};
//!
//! let layout = StanfordJplHandLayout::default();
//! let servo = ForceServo::new(layout.hand().unwrap(), ServoConfig::default()).unwrap();
//! let input = HandInput::new(layout.nominal_joint_angles(), [[0.0; 3]; 3]);
//! // Each finger pushes 1 N toward the bar's centre, no stiffness.
//! let push = SphericalSetpoint {
//!     r_o: 0.03, theta_o: 0.0, phi_o: core::f32::consts::FRAC_PI_2,
//!     bias: Vector3::new(1.0, 0.0, 0.0), stiffness: Vector3::zeros(), damping: 0.0,
//! };
//! let setpoints = [FingerSetpoint::new(Origin::World(Vector3::zeros()), push); 3];
//! let out = servo.tick(&input, &setpoints).unwrap();
//! let tip = servo.sense(&input).unwrap().fingertips()[0];
//! // The thumb's force points from its tip to the centre, 1 N.
//! assert!((out.fingers[0].force + tip.normalize()).norm() < 1e-5);
//! ```

mod checked;
mod error;
mod fast_tick;
mod sampling;
mod sensing;
mod servo;
mod setpoint;

pub use checked::CheckedSetpoints;
pub use error::{ForceServoSetupError, ServoConfigError, ServoError, ServoErrorKind};
pub use sampling::SampledAxis;
pub use sensing::{ContactLocation, ObjectEstimate};
pub use servo::{FingerOutput, ForceServo, HandInput, HandOutput, HandPose, ServoConfig};
pub use setpoint::{DampingReference, DistalHold, FingerSetpoint, Origin};

#[cfg(test)]
mod tests;
