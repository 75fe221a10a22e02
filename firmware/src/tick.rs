//! One three-finger tick of the force servo, `ForceServo::tick`: forward
//! kinematics and Jacobian, fingertip velocity J q_dot, the origins
//! resolved, the spherical force (eqs 14-19), the servo's force limit, and
//! tau = J^T F_s (eq 20).

use nalgebra::Vector3;
use twirl_core::finger::HandGeometry;
use twirl_servo::force_servo::{
    FingerSetpoint, ForceServo, ForceServoSetupError, HandInput, Origin, ServoConfig, ServoError,
};

use crate::inputs::{self, FINGERS};

/// The resources a tick reads, built once by [`init`].
pub struct Resources {
    /// The servo for the default Stanford/JPL hand, default configuration.
    pub servo: ForceServo,
    /// Joint angles and rates.
    pub input: HandInput,
    /// The set points.
    pub setpoints: [FingerSetpoint; 3],
}

/// Builds the fixed inputs of `inputs.rs`.
pub fn init() -> Result<Resources, ForceServoSetupError> {
    Ok(Resources {
        servo: ForceServo::new(HandGeometry::default(), ServoConfig::default())?,
        input: HandInput::new(inputs::joint_angles(), FINGERS.map(|f| f.q_dot)),
        setpoints: FINGERS.map(|f| {
            let origin = match f.origin {
                inputs::Origin::Point(p) => Origin::World(p.into()),
                inputs::Origin::Fingertip(j) => Origin::Fingertip(j),
            };
            FingerSetpoint::new(origin, f.setpoint())
        }),
    })
}

/// The joint torques of all three fingers, N m.
pub fn tick(res: &Resources) -> Result<[Vector3<f32>; 3], ServoError> {
    Ok(res.servo.tick(&res.input, &res.setpoints)?.torques())
}
