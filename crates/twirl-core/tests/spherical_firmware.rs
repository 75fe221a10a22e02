//! The reference for the firmware harness: an independent f64 evaluation
//! of the tick's equations on the harness's inputs (firmware/src/inputs.rs),
//! which firmware/expected.txt must equal, and the core's f32 maths on the
//! host held within 1e-5 N m of it.
//!
//! The firmware's tick is twirl-servo's `ForceServo::tick`: forward
//! kinematics and Jacobian, J q_dot, eqs 14-19, a force limit (5 N by
//! default; these inputs stay below it, checked here) and J^T F (eq 20).
//! firmware/run.sh checks the torques QEMU prints against expected.txt
//! within 1e-5 N m, so the Cortex-M4F result is held to f64 too. After
//! changing the inputs or the hand, regenerate expected.txt with
//! `TWIRL_BLESS=1 cargo test -p twirl-core --test spherical_firmware`.

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use twirl_core::finger::{FingerGeometry, HandGeometry};
use twirl_core::spherical::{SphericalFrame, spherical_force};

#[path = "../../../firmware/src/inputs.rs"]
mod inputs;

use inputs::{FINGERS, Origin};

const TOLERANCE_NM: f64 = 1e-5;

fn v64(v: &Vector3<f32>) -> Vector3<f64> {
    v.map(f64::from)
}

/// Forward kinematics and Jacobian in f64 from the finger's data
/// (FingerGeometry's documented chain), by axis-angle rotations.
fn kinematics_f64(finger: &FingerGeometry, q: &[f64; 3]) -> (Vector3<f64>, Matrix3<f64>) {
    let mut rotation = finger.base_rotation.matrix().map(f64::from);
    let mut position = v64(&finger.base_position);
    let mut joints = [(Vector3::zeros(), Vector3::zeros()); 3];
    for (i, joint) in finger.joints.iter().enumerate() {
        let axis = rotation * v64(&joint.axis);
        joints[i] = (position, axis);
        let turn = Rotation3::from_axis_angle(&Unit::new_normalize(axis), q[i]);
        rotation = turn.matrix() * rotation;
        position += rotation * v64(&joint.link);
    }
    let columns = joints.map(|(p, a)| a.cross(&(position - p)));
    (position, Matrix3::from_columns(&columns))
}

/// Eqs 14-19 in f64 with the angles' own sines and cosines: r from the
/// fingertip to the origin, atan2 angles, theta error wrapped.
fn spherical_force_f64(
    tip: &Vector3<f64>,
    velocity: &Vector3<f64>,
    origin: &Vector3<f64>,
    f: &inputs::FingerInput,
) -> Vector3<f64> {
    let r = origin - tip;
    let norm = r.norm();
    let theta = r.y.atan2(r.x);
    let phi = r.x.hypot(r.y).atan2(r.z);
    let wrap = |a: f64| {
        let w = a.rem_euclid(core::f64::consts::TAU);
        if w > core::f64::consts::PI {
            w - core::f64::consts::TAU
        } else {
            w
        }
    };
    let [r_o, theta_o, phi_o] = f.target.map(f64::from);
    let error = Vector3::new(
        norm - r_o,
        norm * phi.sin() * wrap(theta - theta_o),
        norm * wrap(phi - phi_o),
    );
    let spherical = Vector3::from(f.bias.map(f64::from))
        + Vector3::from(f.stiffness.map(f64::from)).component_mul(&error);
    let (st, ct, sp, cp) = (theta.sin(), theta.cos(), phi.sin(), phi.cos());
    let k_s = Matrix3::new(sp * ct, -st, ct * cp, sp * st, ct, st * cp, cp, 0.0, -sp);
    k_s * spherical - velocity * f64::from(f.damping)
}

/// The servo's default force limit (twirl-servo's `ServoConfig`), N.
const MAX_FORCE_N: f64 = 5.0;

/// The tick in f64: the fingertip forces (N) and torques (N m) of the
/// three fingers.
fn tick_f64() -> [(Vector3<f64>, Vector3<f64>); 3] {
    let hand = HandGeometry::default();
    let q = inputs::joint_angles();
    let kin: [(Vector3<f64>, Matrix3<f64>); 3] =
        core::array::from_fn(|i| kinematics_f64(&hand.fingers[i], &q[i].map(f64::from)));
    core::array::from_fn(|i| {
        let (tip, jacobian) = &kin[i];
        let origin = match FINGERS[i].origin {
            Origin::Point(p) => Vector3::from(p.map(f64::from)),
            Origin::Fingertip(j) => kin[j].0,
        };
        let velocity = jacobian * Vector3::from(FINGERS[i].q_dot.map(f64::from));
        let force = spherical_force_f64(tip, &velocity, &origin, &FINGERS[i]);
        (force, jacobian.tr_mul(&force))
    })
}

/// The same tick with the core's f32 calls (what the servo calls).
fn tick_f32() -> [Vector3<f32>; 3] {
    let hand = HandGeometry::default();
    let q = inputs::joint_angles();
    let kin: [_; 3] = core::array::from_fn(|i| hand.fingers[i].kinematics(&q[i]).unwrap());
    core::array::from_fn(|i| {
        let f = &FINGERS[i];
        let origin = match f.origin {
            Origin::Point(p) => Vector3::from(p),
            Origin::Fingertip(j) => kin[j].tip,
        };
        let setpoint = f.setpoint();
        let velocity = kin[i].jacobian * Vector3::from(f.q_dot);
        let out = spherical_force(
            &kin[i].tip,
            &velocity,
            &SphericalFrame::at(origin),
            &setpoint,
        );
        kin[i].joint_torques(&out.unwrap().force).unwrap()
    })
}

fn torque_lines(tick: &[(Vector3<f64>, Vector3<f64>); 3]) -> String {
    tick.iter()
        .enumerate()
        .map(|(i, (_, t))| format!("torque {i}: {:.9} {:.9} {:.9}\n", t.x, t.y, t.z))
        .collect()
}

#[test]
fn f32_tick_matches_f64_within_1e_5_nm() {
    let reference = tick_f64();
    for (i, (a, (force, b))) in tick_f32().iter().zip(&reference).enumerate() {
        let diff = (v64(a) - b).amax();
        assert!(
            diff < TOLERANCE_NM,
            "finger {i}: {a} vs {b} (diff {diff:e})"
        );
        // Torques of a servo's size: the comparison is not vacuous.
        assert!(b.amax() > 1e-3, "finger {i}: {b}");
        // The servo's force limit stays inactive, as the reference assumes.
        assert!(
            force.norm() < MAX_FORCE_N,
            "finger {i}: |F| = {}",
            force.norm()
        );
    }
}

#[test]
fn expected_txt_is_the_f64_evaluation() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../firmware/expected.txt");
    let lines = torque_lines(&tick_f64());
    if std::env::var_os("TWIRL_BLESS").is_some() {
        std::fs::write(path, &lines).unwrap();
    }
    let stored = std::fs::read_to_string(path).unwrap();
    assert_eq!(
        stored, lines,
        "regenerate with TWIRL_BLESS=1 (see the module docs)"
    );
}

/// The f64 reference is itself right: the inputs keep every origin off
/// its fingertip and off the pole, and the rolling finger's theta error
/// really wraps across +-pi.
#[test]
fn reference_inputs_exercise_the_wrap() {
    let hand = HandGeometry::default();
    let q = inputs::joint_angles();
    let tip = |i: usize| kinematics_f64(&hand.fingers[i], &q[i].map(f64::from)).0;
    let r = tip(1) - tip(2);
    let theta = r.y.atan2(r.x);
    assert!(
        theta < 0.0 && f64::from(FINGERS[2].target[1]) > 0.0,
        "theta {theta}"
    );
    for (i, finger) in FINGERS.iter().enumerate() {
        let origin = match finger.origin {
            Origin::Point(p) => Vector3::from(p.map(f64::from)),
            Origin::Fingertip(j) => tip(j),
        };
        let r = origin - tip(i);
        assert!(r.norm() > 5e-3 && r.x.hypot(r.y) > 0.5 * r.norm());
    }
}
