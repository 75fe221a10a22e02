//! Joint limits in the finger kinematics: inverse kinematics within limits
//! returns the posture when it fits, the other elbow's when only that fits,
//! and an error naming the joint otherwise; limits are checked, clamped and
//! reported without a panic for any input.

use core::f32::consts::PI;

use proptest::prelude::*;
use twirl_core::finger::{
    ElbowBranch, GeometryError, HandGeometry, InverseKinematicsError, JointLimits, LimitSide,
};
use twirl_core::proptest_strategies::{joint_angles, stanford_jpl_finger};

/// Limits of half-width `half` round `q`.
fn around(q: &[f32; 3], half: f32) -> JointLimits {
    JointLimits {
        lower_rad: q.map(|v| (v - half).max(-PI)),
        upper_rad: q.map(|v| (v + half).min(PI)),
    }
}

#[test]
fn the_posture_within_limits_comes_back_and_one_outside_is_refused() {
    let finger = HandGeometry::default().fingers[0];
    let q = [0.2, 0.6, -0.9];
    let target = finger.kinematics(&q).unwrap().tip;
    let branch = ElbowBranch::Extended;
    let free = finger
        .inverse_kinematics_stanford_jpl(&target, branch)
        .unwrap();
    let within = finger
        .inverse_kinematics_stanford_jpl_within(&target, branch, &around(&free, 0.1))
        .unwrap();
    assert_eq!(within, free);
    // Joint 3 may not bend back that far, nor may the other elbow's joint
    // 2 turn where it must: refused, naming joint 3 of the preferred one.
    let mut limits = JointLimits::UNLIMITED;
    limits.lower_rad[2] = free[2] + 0.2;
    limits.lower_rad[1] = free[1] - 0.01;
    let flexed = finger
        .inverse_kinematics_stanford_jpl(&target, ElbowBranch::Flexed)
        .unwrap();
    assert!(limits.check(&flexed).is_err(), "{flexed:?}");
    match finger.inverse_kinematics_stanford_jpl_within(&target, branch, &limits) {
        Err(InverseKinematicsError::OutsideJointLimits(e)) => {
            assert_eq!(e.joint, 3);
            assert_eq!(e.angle, free[2]);
            assert_eq!(e.lower, limits.lower_rad[2]);
            assert!(e.to_string().contains("joint 3"), "{e}");
        }
        other => panic!("{other:?}"),
    }
    // Joint 3 kept from bending forward: asked for the flexed elbow, the
    // extended one reaches the same target.
    let mut limits = JointLimits::UNLIMITED;
    limits.upper_rad[2] = 0.0;
    let q_other = finger
        .inverse_kinematics_stanford_jpl_within(&target, ElbowBranch::Flexed, &limits)
        .unwrap();
    assert!(q_other[2] <= 0.0);
    let reached = finger.kinematics(&q_other).unwrap().tip;
    assert!((reached - target).norm() < 2e-5);
}

#[test]
fn the_planar_finger_is_held_to_its_limits_too() {
    let finger = HandGeometry::planar_default().fingers[0];
    let q = [0.3, 0.8, 0.4];
    let k = finger.kinematics(&q).unwrap();
    let distal = k.joint_positions[2] - k.tip;
    let branch = ElbowBranch::Flexed;
    let free = finger
        .inverse_kinematics_planar(&k.tip, &(-distal), branch)
        .unwrap();
    let mut limits = JointLimits::UNLIMITED;
    limits.upper_rad[0] = free[0] - 0.05;
    limits.lower_rad[0] = -0.05;
    let e = finger.inverse_kinematics_planar_within(&k.tip, &(-distal), branch, &limits);
    assert!(
        matches!(e, Err(InverseKinematicsError::OutsideJointLimits(l)) if l.joint == 1),
        "{e:?}"
    );
}

#[test]
fn clamping_and_reporting_name_the_side() {
    let limits = JointLimits {
        lower_rad: [-1.0, 0.0, -0.5],
        upper_rad: [1.0, 2.0, 0.5],
    };
    limits.validate().unwrap();
    let (q, e) = limits.clamp(&[1.5, f32::NAN, -0.2]);
    assert_eq!(q, [1.0, 1.0, -0.2]);
    assert_eq!(e.unwrap().joint, 1);
    assert_eq!(limits.clamp(&[0.0, 1.0, 0.0]).1, None);
    assert_eq!(
        limits.at_limit(&[1.0, 0.001, 0.2], 0.01),
        [LimitSide::Upper, LimitSide::Lower, LimitSide::Free]
    );
    assert!(limits.check(&[0.0, f32::NAN, 0.0]).is_err());
    // Bad limits name the field.
    let mut bad = limits;
    bad.upper_rad[1] = -0.1;
    assert_eq!(
        bad.validate(),
        Err(GeometryError::OutOfRange {
            field: "upper_rad[1]",
            value: -0.1
        })
    );
    bad = limits;
    bad.lower_rad[2] = f32::NEG_INFINITY;
    assert!(bad.validate().is_err());
    let finger = HandGeometry::default().fingers[0];
    let target = finger.kinematics(&[0.0, 0.5, -0.5]).unwrap().tip;
    assert!(matches!(
        finger.inverse_kinematics_stanford_jpl_within(&target, ElbowBranch::Extended, &bad),
        Err(InverseKinematicsError::Geometry(_))
    ));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Any finger, any posture, any limits round it: never a panic, and a
    /// posture returned lies within the limits and reaches the target.
    #[test]
    fn a_posture_returned_is_within_its_limits(
        g in stanford_jpl_finger(),
        q in joint_angles(),
        half in 0.0f32..1.0,
        shift in prop::array::uniform3(-1.0f32..1.0),
    ) {
        let target = g.kinematics(&q).unwrap().tip;
        let centre = [q[0] + shift[0], q[1] + shift[1], q[2] + shift[2]];
        let limits = around(&centre.map(|v| v.clamp(-PI, PI)), half);
        for branch in [ElbowBranch::Flexed, ElbowBranch::Extended] {
            if let Ok(q_ik) = g.inverse_kinematics_stanford_jpl_within(&target, branch, &limits) {
                prop_assert!(limits.check(&q_ik).is_ok());
                let err = (g.kinematics(&q_ik).unwrap().tip - target).norm();
                prop_assert!(err < 2e-5, "{err}");
            }
        }
    }
}
