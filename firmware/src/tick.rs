//! One three-finger servo tick in the core's f32: forward kinematics and
//! Jacobian (crate::finger), fingertip velocity J q_dot, the spherical
//! force (eqs 14-19), and tau = J^T F_s (eq 20).
//!
//! Also compiled on the host by crates/twirl-core/tests/spherical_firmware.rs,
//! which checks it against an f64 evaluation.

use nalgebra::Vector3;
use twirl_core::finger::{FingerKinematics, HandGeometry, KinematicsError};
use twirl_core::spherical::{SphericalError, SphericalFrame, SphericalSetpoint, spherical_force};

use crate::inputs::{FINGERS, Origin};

/// What a tick can fail on (never, for the fixed inputs).
#[derive(Debug)]
pub enum TickError {
    /// Kinematics or eq 20.
    Kinematics(KinematicsError),
    /// Eqs 14-19.
    Spherical(SphericalError),
}

impl core::fmt::Display for TickError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Kinematics(e) => write!(f, "kinematics: {e}"),
            Self::Spherical(e) => write!(f, "spherical force: {e}"),
        }
    }
}

/// The resources a tick reads, built once by `init`.
pub struct Resources {
    /// The hand.
    pub hand: HandGeometry,
    /// Joint angles, rad.
    pub q: [[f32; 3]; 3],
    /// Joint rates, rad/s.
    pub q_dot: [Vector3<f32>; 3],
    /// Set points.
    pub setpoints: [SphericalSetpoint; 3],
}

/// Builds the fixed inputs.
pub fn init() -> Resources {
    let layout = twirl_core::finger::StanfordJplHandLayout::default();
    let nominal = layout.nominal_joint_angles();
    let q =
        core::array::from_fn(|i| core::array::from_fn(|j| nominal[i][j] + FINGERS[i].q_offset[j]));
    Resources {
        hand: HandGeometry::default(),
        q,
        q_dot: FINGERS.map(|f| f.q_dot.into()),
        setpoints: FINGERS.map(|f| SphericalSetpoint {
            r_o: f.target[0],
            theta_o: f.target[1],
            phi_o: f.target[2],
            bias: f.bias.into(),
            stiffness: f.stiffness.into(),
            damping: f.damping,
        }),
    }
}

/// The joint torques of all three fingers, N m.
pub fn tick(res: &Resources) -> Result<[Vector3<f32>; 3], TickError> {
    let fk = |i: usize| -> Result<FingerKinematics, TickError> {
        res.hand.fingers[i]
            .kinematics(&res.q[i])
            .map_err(TickError::Kinematics)
    };
    let kin = [fk(0)?, fk(1)?, fk(2)?];
    let mut tau = [Vector3::zeros(); 3];
    for (i, t) in tau.iter_mut().enumerate() {
        let k = &kin[i];
        let origin = match FINGERS[i].origin {
            Origin::Point(p) => p.into(),
            Origin::Fingertip(j) => kin[j].tip,
        };
        let velocity = k.jacobian * res.q_dot[i];
        let force = spherical_force(
            &k.tip,
            &velocity,
            &SphericalFrame::at(origin),
            &res.setpoints[i],
        )
        .map_err(TickError::Spherical)?
        .force;
        *t = k.joint_torques(&force).map_err(TickError::Kinematics)?;
    }
    Ok(tau)
}
