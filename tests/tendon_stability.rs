//! The tension servo's stability limit: the simulated motor and tendon under
//! twirl-servo's PD servo (no derivative term, frictionless motors, no
//! torque limit) ring down just inside
//! [`MotorTendonParams::stability_limit_kp`] and ring up just outside it,
//! with and without the rotor's inertia, at 1 kHz and at the paper's 100 Hz.

use nalgebra::Vector4;
use twirl_servo::tendon::{TensionPdGains, TensionServo};
use twirl_sim::{FingerMotors, MotorTendonParams, TendonConfig};

/// Frictionless motors with rotor inertia `j`, the rest the defaults.
fn motor(j: f32) -> MotorTendonParams {
    MotorTendonParams {
        stiction_nm: 0.0,
        coulomb_friction_nm: 0.0,
        rotor_inertia_kgm2: j,
        ..TendonConfig::default().motor()
    }
}

/// The tension error after a 1 N step of the desired tension from a 50 N
/// rest, tick by tick, under gain `kp` at period `h`.
fn step_errors(p: &MotorTendonParams, kp: f32, h: f32, ticks: usize) -> Vec<f32> {
    let mut servo = TensionServo::new(TensionPdGains {
        capstan_radius_m: p.capstan_radius_m,
        kp,
        kd_s: 0.0,
        max_motor_torque_nm: 1e3,
    })
    .unwrap();
    let mut motors = FingerMotors::new(Vector4::repeat(50.0));
    let desired = Vector4::repeat(51.0);
    let mut errors = Vec::with_capacity(ticks);
    for _ in 0..ticks {
        let measured = *motors.tensions();
        errors.push(desired[0] - measured[0]);
        let command = servo.step(&desired, &measured, h).unwrap();
        motors.advance(p, &command, &Vector4::zeros(), h);
    }
    errors
}

/// Ticks of each step response: enough for the heavy rotor's slowest ring
/// (|z| within 0.3 % of one) to grow or decay tenfold.
const TICKS: usize = 2000;

/// The largest error over a window of ticks.
fn peak(errors: &[f32]) -> f32 {
    errors.iter().fold(0.0f32, |m, e| m.max(e.abs()))
}

#[test]
fn the_simulated_step_response_turns_unstable_at_the_derived_limit() {
    // Massless, the default rotor, and a heavy one (its complex roots).
    for j in [0.0, 2e-6, 2e-5] {
        for h in [1e-3f32, 1e-2] {
            let p = motor(j);
            let limit = p.stability_limit_kp(h).unwrap();
            assert!(limit.is_finite() && limit > 0.0, "{j} {h}: {limit}");
            let inside = step_errors(&p, 0.95 * limit, h, TICKS);
            let outside = step_errors(&p, 1.05 * limit, h, TICKS);
            // Inside: the error rings down to nothing, never far past the
            // 1 N step.
            let late_in = peak(&inside[TICKS - 100..]);
            assert!(
                late_in < 0.1 * peak(&inside[..100]) && peak(&inside) < 5.0,
                "J {j}, h {h}: kp {} should settle: peak {} -> {late_in}",
                0.95 * limit,
                peak(&inside)
            );
            // Outside: it rings up, to ten times the step and on to slack.
            assert!(
                peak(&outside) > 10.0,
                "J {j}, h {h}: kp {} should grow: {:?}",
                1.05 * limit,
                &outside[TICKS - 5..]
            );
        }
    }
}

#[test]
fn the_massless_limit_is_the_first_order_formula_and_the_default_gains_sit_inside() {
    let p = motor(0.0);
    for h in [1e-3f32, 1e-2] {
        let a = (-h / p.tension_time_constant_s()).exp();
        let formula = (1.0 + a) / (1.0 - a);
        assert!((p.stability_limit_kp(h).unwrap() - formula).abs() < 1e-3 * formula);
    }
    // The 1 kHz defaults, with the rotor: kp = 16 under a limit near 24,
    // a gain margin of at least 1.4 (TendonConfig::kp says why this high).
    let defaults = TendonConfig::default();
    let limit = defaults.stability_limit_kp().unwrap();
    assert!(
        1.4 * defaults.kp < limit,
        "kp {} limit {limit}",
        defaults.kp
    );
}

#[test]
fn the_default_armature_stands_for_the_rotors_seen_through_the_tendons() {
    // hand.joint_armature_kgm2's justification: the rotors reflected to
    // each joint, the largest rounded up.
    let reflected = TendonConfig::default()
        .reflected_joint_inertia_kgm2()
        .unwrap();
    let armature = twirl_sim::HandConfig::default().joint_armature_kgm2;
    let largest = reflected.iter().fold(0.0f32, |m, j| m.max(*j));
    assert!(
        largest <= armature && armature < 1.5 * largest,
        "{reflected:?} {armature}"
    );
}
