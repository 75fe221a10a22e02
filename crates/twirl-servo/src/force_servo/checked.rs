//! Set points checked once, where they enter, for the fast tick.

use nalgebra::{Matrix3, Vector3};
use twirl_core::angle::wrap_angle;
use twirl_core::finite::check_entries;
use twirl_core::spherical::{SphericalError, SphericalSetpoint};

use super::error::{ServoError, ServoErrorKind};
use super::servo::distal_checks;
use super::setpoint::{DistalHold, FingerSetpoint, Origin};

/// Three set points [`ForceServo::tick_torques`](super::ForceServo::tick_torques)
/// may use without checking them again, with what the tick derives from
/// them: each theta_o wrapped into (-pi, pi] and whether each frame is
/// turned.
///
/// Build it when the set points change (the gait's every tick, while theta
/// sweeps) and keep it while they do not. The checks are
/// [`ForceServo::tick`](super::ForceServo::tick)'s own and fail with its
/// errors: a set point [`SphericalSetpoint::validate`] refuses, an origin
/// naming the finger itself or no finger, a non-finite world origin or
/// orientation, a bad distal hold. Each is first tested by a cheap pass that
/// can only err on the safe side (a sum that overflows, a gain of -0.0);
/// the exact checks run when it does, and decide.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CheckedSetpoints<'a> {
    setpoints: &'a [FingerSetpoint; 3],
    pub(super) theta_o: [f32; 3],
    pub(super) rotated: [bool; 3],
}

impl<'a> CheckedSetpoints<'a> {
    /// Checks `setpoints` (fingers 0, 1, 2 in order).
    ///
    /// # Errors
    /// The first bad set point's [`ServoError`], as the tick would report it.
    pub fn new(setpoints: &'a [FingerSetpoint; 3]) -> Result<Self, ServoError> {
        let mut checked = Self {
            setpoints,
            theta_o: [0.0; 3],
            rotated: [false; 3],
        };
        for (finger, s) in setpoints.iter().enumerate() {
            checked.rotated[finger] =
                check_setpoint(finger, s).map_err(|kind| ServoError { finger, kind })?;
            let theta_o = s.spherical.theta_o;
            checked.theta_o[finger] = if theta_o.abs() < core::f32::consts::PI {
                // What wrap_angle returns here, without its remainder.
                theta_o
            } else {
                wrap_angle(theta_o)
            };
        }
        Ok(checked)
    }

    /// The set points.
    pub fn setpoints(&self) -> &'a [FingerSetpoint; 3] {
        self.setpoints
    }
}

/// Whether `m` is the identity bit for bit (a -0.0 entry counts as turned:
/// the tick then turns by the identity, the same result at more cost).
#[inline(always)]
fn is_identity(m: &Matrix3<f32>) -> bool {
    let b = |i: usize| m.as_slice().get(i).map_or(1, |v| v.to_bits());
    let one = 1.0_f32.to_bits();
    ((b(0) ^ one) | b(1) | b(2) | b(3) | (b(4) ^ one) | b(5) | b(6) | b(7) | (b(8) ^ one)) == 0
}

/// `0 == 0` for finite values, NaN otherwise: the one-comparison finiteness
/// test of a sum (an overflowing sum of finite values fails it too, on the
/// safe side).
#[inline(always)]
pub(super) fn sum_is_finite(sum: f32) -> bool {
    sum * 0.0 == 0.0
}

/// Whether every value in `values` has its sign bit clear: `>= 0` and not
/// NaN with the sign set. -0.0 fails it, on the safe side.
#[inline(always)]
fn signs_clear(values: &[f32]) -> bool {
    values.iter().fold(0, |bits, v| bits | v.to_bits()) >> 31 == 0
}

/// Checks finger `finger`'s set point; `Ok(true)` when its frame is turned.
fn check_setpoint(finger: usize, s: &FingerSetpoint) -> Result<bool, ServoErrorKind> {
    match s.origin {
        Origin::World(p) => {
            if !sum_is_finite(p.x + p.y + p.z) {
                check_entries("origin", p.iter())?;
            }
        }
        Origin::Fingertip(index) => {
            if index == finger || index > 2 {
                return Err(ServoErrorKind::OriginFinger { index });
            }
        }
        Origin::ObjectCentre => {}
    }
    check_spherical(&s.spherical).map_err(ServoErrorKind::Spherical)?;
    let m = s.orientation.matrix();
    let rotated = !is_identity(m);
    if rotated && !sum_is_finite(m.iter().sum()) {
        check_entries("orientation", m.iter()).map_err(|e| ServoErrorKind::Spherical(e.into()))?;
    }
    if let Some(hold) = &s.distal {
        check_distal(hold)?;
    }
    Ok(rotated)
}

fn check_spherical(s: &SphericalSetpoint) -> Result<(), SphericalError> {
    let (b, k) = (&s.bias, &s.stiffness);
    let sum = s.r_o + s.theta_o + s.phi_o + s.damping + b.x + b.y + b.z + k.x + k.y + k.z;
    let in_range = signs_clear(&[
        s.r_o,
        s.phi_o,
        core::f32::consts::PI - s.phi_o,
        s.damping,
        k.x,
        k.y,
        k.z,
    ]);
    if sum_is_finite(sum) && in_range {
        Ok(())
    } else {
        s.validate()
    }
}

fn check_distal(hold: &DistalHold) -> Result<(), ServoErrorKind> {
    let d: &Vector3<f32> = &hold.direction;
    let (k, b) = (hold.stiffness_nm_per_rad, hold.damping_nms_per_rad);
    if sum_is_finite(d.x + d.y + d.z + k + b) && signs_clear(&[k, b]) {
        return Ok(());
    }
    distal_checks(hold).map_err(|(field, value)| ServoErrorKind::Input { field, value })
}
