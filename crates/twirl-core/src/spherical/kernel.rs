//! Eqs 14-19 on inputs already checked: the servo tick's fast path.

use nalgebra::Vector3;

use super::{MIN_RADIUS_M, POLE_SIN_PHI, SphericalSetpoint};
use crate::trig::{atan2_finite, atan2_upper};

/// 2 pi in two parts: the f32 rounding and the rest (their sum is within
/// 7.2e-15 of 2 pi). `d - TAU_HI` is exact for d in [pi, 2 pi] (Sterbenz),
/// so a wrap costs one rounding.
const TAU_HI: f32 = core::f32::consts::TAU;
const TAU_LO: f32 = -1.748_455_5e-7;

/// [`spherical_force`](super::spherical_force)'s equations without its
/// checks, for a caller that has checked its inputs: the set point
/// validated ([`SphericalSetpoint::validate`]) and `theta_o` its azimuth
/// wrapped into (-pi, pi]; `r` (eq 14, fingertip to origin) finite and in
/// the frame's axes. Returns `K_s F`, eq 19's force before its damping, in
/// the frame's axes (N): the caller subtracts `k_v v` in whichever axes it
/// has v (turning both back to the world gives the same `k_v v`), and
/// turns the rest. `None` where the checked call must
/// decide: the fingertip within [`MIN_RADIUS_M`] of the origin, or r on the
/// polar axis (`sin phi <= POLE_SIN_PHI`), or within [`MIN_RADIUS_M`] of
/// either (one comparison tests both: `r_xy > POLE_SIN_PHI |r| +
/// MIN_RADIUS_M`). A result may overflow to
/// infinity or NaN for huge finite inputs: the caller checks it.
///
/// The same equations as the checked call, arranged to cost less:
/// - eq 17's sines and cosines from the components (`sin phi = r_xy / r`,
///   `cos theta = r_x / r_xy`, ...), the angles by [`atan2`](crate::trig::atan2);
/// - eq 15's `r sin phi` is `r_xy`; the theta error (both angles in
///   (-pi, pi]) wraps by one compare and a two-part 2 pi; the phi error
///   needs no wrap off the pole (both in (0, pi));
/// - eq 19's `K_s F` as `F_r r / |r| + F_theta e_theta + F_phi e_phi`, the
///   columns of eq 18 written from the components; its damping left to
///   the caller.
///
/// Its results agree with the checked call to rounding
/// (twirl-servo's force_servo tests) and with an f64 evaluation to 1e-5 N m
/// in torque over the golden cases (tests/servo_golden.rs).
#[inline(always)]
pub fn spherical_force_unchecked(
    r: &Vector3<f32>,
    setpoint: &SphericalSetpoint,
    theta_o: f32,
) -> Option<Vector3<f32>> {
    let (rx, ry, rz) = (r.x, r.y, r.z);
    let r_xy_sq = rx * rx + ry * ry;
    let norm = twirl_fpu::sqrt(r_xy_sq + rz * rz);
    let r_xy = twirl_fpu::sqrt(r_xy_sq);
    // One comparison for both: r_xy > POLE_SIN_PHI |r| + MIN_RADIUS_M puts
    // r off the polar axis and, as |r| >= r_xy, off the origin (the
    // rounded sum is no smaller than either term). Also false for NaN: the
    // checked call names what is wrong, and decides the few cases within
    // MIN_RADIUS_M of the threshold.
    let clear = r_xy > POLE_SIN_PHI * norm + MIN_RADIUS_M;
    if !clear {
        return None;
    }
    let theta = atan2_finite(ry, rx);
    // r_xy >= +0 (a square root of a sum of squares).
    let phi = atan2_upper(r_xy, rz);
    let mut d_theta = theta - theta_o;
    // One comparison on the common path: |d| < pi needs no wrap.
    if d_theta.abs() >= core::f32::consts::PI {
        if d_theta > core::f32::consts::PI {
            d_theta = (d_theta - TAU_HI) - TAU_LO;
        } else if d_theta <= -core::f32::consts::PI {
            d_theta = (d_theta + TAU_HI) + TAU_LO;
        }
    }
    let d_phi = phi - setpoint.phi_o;
    // Eqs 15 and 16.
    let k = &setpoint.stiffness;
    let f_r = setpoint.bias.x + k.x * (norm - setpoint.r_o);
    let f_theta = setpoint.bias.y + k.y * (r_xy * d_theta);
    let f_phi = setpoint.bias.z + k.z * (norm * d_phi);
    // Eqs 18 and 19.
    // e_theta = (-r_y, r_x, 0) / r_xy and e_phi's horizontal part
    // (r_x, r_y) cos phi / r_xy share the divisor: F_theta and F_phi cos phi
    // are divided by r_xy once, then scale the components.
    let (inv_norm, inv_xy) = (1.0 / norm, 1.0 / r_xy);
    let along_r = f_r * inv_norm;
    let across = f_theta * inv_xy;
    let horizontal = along_r + f_phi * (rz * inv_norm) * inv_xy;
    Some(Vector3::new(
        rx * horizontal - ry * across,
        ry * horizontal + rx * across,
        rz * along_r - (r_xy * inv_norm) * f_phi,
    ))
}
