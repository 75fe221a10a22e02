//! Forward kinematics, the Jacobian and eq 20 against an independent f64
//! evaluation.

mod finger_support;

use finger_support::*;
use nalgebra::Vector3;
use proptest::prelude::*;
use twirl_core::finger::{
    FingerGeometry, GeometryError, HandGeometry, KinematicsError, joint_torques,
};
use twirl_core::proptest_strategies::{finger_geometry, joint_angles};

fn scale(g: &FingerGeometry) -> f64 {
    g.joints
        .iter()
        .map(|j| f64::from(j.link.norm()))
        .sum::<f64>()
        + 0.01
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn tip_joints_and_axes_match_f64(g in finger_geometry(), q in joint_angles()) {
        let k = g.kinematics(&q).unwrap();
        let r = fk64(&g, &q64(&q));
        let tol = 2e-6 * (1.0 + scale(&g));
        prop_assert!((v64(&k.tip) - r.tip).norm() < tol);
        for i in 0..3 {
            prop_assert!((v64(&k.joint_positions[i]) - r.joints[i]).norm() < tol);
            prop_assert!((v64(&k.joint_axes[i]) - r.axes[i]).norm() < 1e-5);
        }
        let d = r.distal_rotation * v64(&g.joints[2].link).normalize();
        prop_assert!((v64(&k.distal_direction) - d).norm() < 1e-5);
        // The pad is where joint 3 moves the tip: unit, across the link.
        prop_assert!((k.pad_direction.norm() - 1.0).abs() < 1e-5);
        prop_assert!(k.pad_direction.dot(&k.distal_direction).abs() < 1e-5);
        prop_assert!(k.jacobian.column(2).dot(&k.pad_direction) > 0.0);
    }

    #[test]
    fn jacobian_is_the_derivative_of_the_tip(g in finger_geometry(), q in joint_angles()) {
        let k = g.kinematics(&q).unwrap();
        let q = q64(&q);
        for i in 0..3 {
            let fd = d_dq(|q| fk64(&g, q).tip, &q, i);
            let col = v64(&k.jacobian.column(i).into_owned());
            prop_assert!((col - fd).norm() < 1e-5 * (1.0 + scale(&g)), "column {i}: {col} vs {fd}");
        }
    }

    /// Virtual work: the torques of eq 20 do on the joints the work the
    /// fingertip force does on the tip, tau . qdot = F . xdot, with xdot from
    /// the f64 kinematics.
    #[test]
    fn virtual_work(
        g in finger_geometry(),
        q in joint_angles(),
        qdot in [-2.0f64..2.0, -2.0f64..2.0, -2.0f64..2.0],
        f in (-5.0f32..5.0, -5.0f32..5.0, -5.0f32..5.0),
    ) {
        let force = Vector3::new(f.0, f.1, f.2);
        let k = g.kinematics(&q).unwrap();
        let tau = k.joint_torques(&force).unwrap();
        let q = q64(&q);
        let h = 1e-6;
        let step = |s: f64| fk64(&g, &[q[0] + s * qdot[0], q[1] + s * qdot[1], q[2] + s * qdot[2]]).tip;
        let xdot = (step(h) - step(-h)) / (2.0 * h);
        let power_joints: f64 = (0..3).map(|i| f64::from(tau[i]) * qdot[i]).sum();
        let power_tip = v64(&force).dot(&xdot);
        prop_assert!((power_joints - power_tip).abs() < 1e-4 * (1.0 + scale(&g)), "{power_joints} vs {power_tip}");
    }

    /// The wrench form: tau . qdot = F . v + M . omega, omega from the f64
    /// distal rotation.
    #[test]
    fn wrench_virtual_work(
        g in finger_geometry(),
        q in joint_angles(),
        qdot in [-2.0f64..2.0, -2.0f64..2.0, -2.0f64..2.0],
        f in (-5.0f32..5.0, -5.0f32..5.0, -5.0f32..5.0),
        m in (-0.2f32..0.2, -0.2f32..0.2, -0.2f32..0.2),
    ) {
        let force = Vector3::new(f.0, f.1, f.2);
        let moment = Vector3::new(m.0, m.1, m.2);
        let k = g.kinematics(&q).unwrap();
        let tau = k.wrench_torques(&force, &moment).unwrap();
        let q = q64(&q);
        let h = 1e-6;
        let at = |s: f64| fk64(&g, &[q[0] + s * qdot[0], q[1] + s * qdot[1], q[2] + s * qdot[2]]);
        let (plus, minus, now) = (at(h), at(-h), at(0.0));
        let v = (plus.tip - minus.tip) / (2.0 * h);
        let rdot = (plus.distal_rotation - minus.distal_rotation) / (2.0 * h);
        let w = rdot * now.distal_rotation.transpose();
        let omega = V64::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
        let power_joints: f64 = (0..3).map(|i| f64::from(tau[i]) * qdot[i]).sum();
        let power = v64(&force).dot(&v) + v64(&moment).dot(&omega);
        prop_assert!((power_joints - power).abs() < 1e-4 * (1.0 + scale(&g)));
    }

    #[test]
    fn huge_finite_angles_stay_finite(g in finger_geometry(), q in [any::<f32>(), any::<f32>(), any::<f32>()]) {
        match g.kinematics(&q) {
            Ok(k) => {
                prop_assert!(k.tip.iter().chain(k.jacobian.iter()).all(|v| v.is_finite()));
                prop_assert!(q.iter().all(|v| v.is_finite()));
            }
            Err(e) => {
                let is_not_finite = matches!(e, KinematicsError::NotFinite { .. });
                prop_assert!(is_not_finite, "{e}");
                prop_assert!(q.iter().any(|v| !v.is_finite()));
            }
        }
    }

    #[test]
    fn torques_reject_non_finite_force(g in finger_geometry(), q in joint_angles(), i in 0usize..3, bad in prop_oneof![Just(f32::NAN), Just(f32::INFINITY), Just(f32::NEG_INFINITY)]) {
        let k = g.kinematics(&q).unwrap();
        let mut force = Vector3::new(1.0, 2.0, 3.0);
        force[i] = bad;
        let e = k.joint_torques(&force).unwrap_err();
        let expected = ["force.x", "force.y", "force.z"][i];
        let named = matches!(e, KinematicsError::NotFinite { field, .. } if field == expected);
        prop_assert!(named, "{e}");
        let e = k.wrench_torques(&Vector3::zeros(), &force).unwrap_err();
        let named = matches!(e, KinematicsError::NotFinite { field, .. } if field == ["moment.x", "moment.y", "moment.z"][i]);
        prop_assert!(named, "{e}");
    }
}

#[test]
fn non_finite_angles_are_named() {
    let g = FingerGeometry::planar_default_finger();
    for (i, bad) in [(0, f32::NAN), (1, f32::INFINITY), (2, f32::NEG_INFINITY)] {
        let mut q = [0.1, 0.2, 0.3];
        q[i] = bad;
        let e = g.kinematics(&q).unwrap_err();
        let field = ["q[0]", "q[1]", "q[2]"][i];
        assert!(
            matches!(e, KinematicsError::NotFinite { field: f, .. } if f == field),
            "{e}"
        );
        assert!(e.to_string().contains(field));
    }
}

#[test]
fn broken_geometry_is_an_error_not_nan() {
    let mut g = FingerGeometry::planar_default_finger();
    g.joints[1].link.y = f32::NAN;
    let e = g.kinematics(&[0.1, 0.2, 0.3]).unwrap_err();
    assert!(
        matches!(
            e,
            KinematicsError::Geometry(GeometryError::NotFinite {
                field: "joints[1].link.y",
                ..
            })
        ),
        "{e}"
    );
    assert!(e.to_string().contains("joints[1].link.y"));
}

#[test]
fn overflowing_torques_are_an_error() {
    let j = nalgebra::Matrix3::from_element(1e30f32);
    let e = joint_torques(&j, &Vector3::new(1e30, 1e30, 1e30)).unwrap_err();
    assert!(matches!(e, KinematicsError::Overflow { .. }));
    let mut j = nalgebra::Matrix3::identity();
    j[(1, 2)] = f32::NAN;
    let e = joint_torques(&j, &Vector3::zeros()).unwrap_err();
    assert!(matches!(
        e,
        KinematicsError::NotFinite {
            field: "jacobian",
            ..
        }
    ));
}

/// Planar fingers exert no force along their axes, and a moment about the
/// axis loads every joint equally.
#[test]
fn planar_force_and_moment() {
    let hand = HandGeometry::planar_default();
    let k = hand.fingers[1].kinematics(&[0.3, -0.8, 0.5]).unwrap();
    assert!(k.jacobian.row(2).norm() < 1e-7);
    let tau = k.joint_torques(&Vector3::new(0.0, 0.0, 7.0)).unwrap();
    assert!(tau.norm() < 1e-6);
    let tau = k
        .wrench_torques(&Vector3::zeros(), &Vector3::new(0.0, 0.0, 0.1))
        .unwrap();
    assert!((tau - Vector3::repeat(0.1)).norm() < 1e-6);
}
