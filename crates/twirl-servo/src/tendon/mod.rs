//! The tendon layer: n+1 tendons per finger and the tension PD servo.
//!
//! Each finger's three joints are driven by four tendons (the n+1
//! arrangement): `tau = A^T T` ([`TendonRouting`]). Tendons only pull, so a
//! joint torque request maps to tensions in two steps
//! ([`FingerTendons::tensions`]): the minimum-norm tensions (some negative),
//! then just enough of the routing's null vector `t0` (tensions that make no
//! torque, all positive) to lift the slackest tendon to the minimum tension.
//! Those are the least tensions reaching the torques, so when they exceed the
//! maximum, nothing within the limits does and the request is refused.
//!
//! The default routing is the Stanford/JPL hand's (US 4,921,293), with
//! pulley radii R1 = 6 mm, R2 = 5 mm, R3 = 7 mm chosen (never published;
//! R3 > R1 > R2 as the patent draws them); then `t0 = (1, R1/R2, R1/R2, 1)`.
//!
//! Below that, a [`TensionServo`] per finger turns desired and measured
//! tensions into motor torque commands, each tendon on its own PD loop.
//!
//! ```
//! use nalgebra::Vector3;
//! use twirl_servo::tendon::FingerTendons;
//! let finger = FingerTendons::default();
//! let torques = Vector3::new(0.05, -0.02, 0.01);
//! let tensions = finger.tensions(&torques).unwrap();
//! assert!(tensions.iter().all(|&t| t >= finger.limits.min_n));
//! assert!((finger.routing.joint_torques(&tensions) - torques).amax() < 1e-6);
//! ```

mod distribution;
mod error;
mod routing;
mod tension_pd;

pub use distribution::{FingerTendons, TensionLimits};
pub use error::TendonError;
pub use routing::{PulleyRadii, TendonRouting};
pub use tension_pd::{TensionPdGains, TensionServo};

#[cfg(test)]
mod tests;
