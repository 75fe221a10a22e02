//! The servo tick the harness measures: set points that changed since the
//! last tick (as the gait's do while theta sweeps) checked where they
//! enter, then `ForceServo::tick_torques`: joint angles, rates and set
//! points in, nine torques out.

use twirl_servo::force_servo::{
    CheckedSetpoints, FingerSetpoint, ForceServo, HandInput, ServoError,
};

/// One three-finger tick with new set points, torques written in place.
#[inline(never)]
pub fn tick(
    servo: &ForceServo,
    input: &HandInput,
    setpoints: &[FingerSetpoint; 3],
    torques: &mut [[f32; 3]; 3],
) -> Result<(), ServoError> {
    let checked = CheckedSetpoints::new(setpoints)?;
    servo.tick_torques(input, &checked, torques)
}

/// The set points' checks alone, for the breakdown.
#[inline(never)]
pub fn check(setpoints: &[FingerSetpoint; 3]) -> Result<CheckedSetpoints<'_>, ServoError> {
    CheckedSetpoints::new(setpoints)
}
