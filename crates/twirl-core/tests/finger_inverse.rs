//! Inverse kinematics: round trips, branches, workspace errors; and the
//! default hands.

use nalgebra::Vector3;
use proptest::prelude::*;
use twirl_core::finger::{
    ElbowBranch, FingerGeometry, HandGeometry, InverseKinematicsError, Layout, PlanarHandLayout,
    StanfordJplHandLayout,
};
use twirl_core::proptest_strategies::{
    joint_angles, planar_finger, stanford_jpl_finger, stanford_jpl_structured_finger, unit_vector3,
};

const BRANCHES: [ElbowBranch; 2] = [ElbowBranch::Flexed, ElbowBranch::Extended];

fn tip(g: &FingerGeometry, q: &[f32; 3]) -> Vector3<f32> {
    g.kinematics(q).unwrap().tip
}

/// The bend at the elbow of a straight-at-zero finger is the joint angle.
fn bend_matches(branch: ElbowBranch, bend: f32) -> bool {
    match branch {
        ElbowBranch::Flexed => bend >= -1e-3,
        ElbowBranch::Extended => bend <= 1e-3,
    }
}

proptest! {
    #![proptest_config(ProptestConfig { max_global_rejects: 1 << 20, ..ProptestConfig::with_cases(400) })]

    #[test]
    fn stanford_round_trip_both_branches(g in stanford_jpl_finger(), q in joint_angles()) {
        let target = tip(&g, &q);
        for branch in BRANCHES {
            let q_ik = g.inverse_kinematics_stanford_jpl(&target, branch).unwrap();
            prop_assert!(q_ik.iter().all(|v| v.is_finite()));
            let err = (tip(&g, &q_ik) - target).norm();
            prop_assert!(err < 2e-5, "{branch:?}: {err} m");
            prop_assert!(bend_matches(branch, q_ik[2]), "{branch:?}: q3 = {}", q_ik[2]);
        }
    }

    /// Away from the limits, the posture itself comes back: joint 1 nearer
    /// zero, the branch its joint 3 bend has.
    #[test]
    fn stanford_recovers_the_posture(
        g in stanford_jpl_finger(),
        q1 in -1.4f32..1.4,
        q2 in -3.0f32..3.0,
        q3 in prop_oneof![0.1f32..3.0, -3.0f32..-0.1],
    ) {
        let q = [q1, q2, q3];
        // Joint 1 is ill-conditioned for a tip near its own axis.
        let k = g.kinematics(&q).unwrap();
        let a1 = k.joint_axes[0];
        let r = k.tip - k.joint_positions[0];
        prop_assume!((r - a1 * a1.dot(&r)).norm() > 0.01);
        let branch = if q3 > 0.0 { ElbowBranch::Flexed } else { ElbowBranch::Extended };
        let q_ik = g.inverse_kinematics_stanford_jpl(&tip(&g, &q), branch).unwrap();
        for (a, b) in q_ik.iter().zip(&q) {
            prop_assert!((a - b).abs() < 2e-3, "{q_ik:?} vs {q:?}");
        }
    }

    /// The closed form needs only joints 2 and 3 parallel and joint 1 not:
    /// any axes and links of that kind round-trip.
    #[test]
    fn general_stanford_structure_round_trips(g in stanford_jpl_structured_finger(), q in joint_angles()) {
        let target = tip(&g, &q);
        // Keep 1 mm inside the in-plane annulus: where it coincides with a
        // tangency of joint 1's plane the problem is ill-conditioned in f32.
        let k = g.kinematics(&q).unwrap();
        let a = k.joint_axes[1];
        let flat = |v: Vector3<f32>| (v - a * a.dot(&v)).norm();
        let (l2, l3) = (flat(k.joint_positions[2] - k.joint_positions[1]), flat(target - k.joint_positions[2]));
        let d = flat(target - k.joint_positions[1]);
        prop_assume!(d < l2 + l3 - 1e-3 && d > (l2 - l3).abs() + 1e-3);
        for branch in BRANCHES {
            let q_ik = g.inverse_kinematics_stanford_jpl(&target, branch).unwrap();
            let err = (tip(&g, &q_ik) - target).norm();
            prop_assert!(err < 1e-4, "{branch:?}: {err} m");
        }
    }

    #[test]
    fn planar_round_trip_both_branches(g in planar_finger(), q in joint_angles()) {
        let k = g.kinematics(&q).unwrap();
        for branch in BRANCHES {
            let q_ik = g.inverse_kinematics_planar(&k.tip, &k.distal_direction, branch).unwrap();
            let k_ik = g.kinematics(&q_ik).unwrap();
            prop_assert!((k_ik.tip - k.tip).norm() < 2e-5);
            prop_assert!((k_ik.distal_direction - k.distal_direction).norm() < 1e-4);
            prop_assert!(bend_matches(branch, q_ik[1]), "{branch:?}: q2 = {}", q_ik[1]);
        }
    }

    /// A target farther than the finger can stretch is refused, naming it.
    #[test]
    fn beyond_reach_is_refused(g in stanford_jpl_finger(), dir in unit_vector3(), extra in 0.001f32..1.0) {
        let d = g.joints[1].link.norm() + g.joints[2].link.norm();
        let joint2 = g.kinematics(&[0.0; 3]).unwrap().joint_positions[1];
        let target = joint2 + dir * (d + extra);
        for branch in BRANCHES {
            let e = g.inverse_kinematics_stanford_jpl(&target, branch).unwrap_err();
            let is_reach = matches!(e, InverseKinematicsError::OutOfReach { .. });
            prop_assert!(is_reach, "{e}");
            let named = e.to_string().contains(&format!("{}", target.x));
            prop_assert!(named, "{}", e);
        }
    }

    #[test]
    fn planar_beyond_reach_or_off_plane_is_refused(g in planar_finger(), q in joint_angles(), lift in 1e-4f32..0.1, out in 0.001f32..0.5) {
        let k = g.kinematics(&q).unwrap();
        let axis = k.joint_axes[0];
        let e = g
            .inverse_kinematics_planar(&(k.tip + axis * lift), &k.distal_direction, ElbowBranch::Flexed)
            .unwrap_err();
        let off = matches!(e, InverseKinematicsError::OutOfPlane { .. });
        prop_assert!(off, "{e}");
        // Wrist beyond joints 1 and 2: push the tip out along the line from
        // joint 1 while keeping the heading radial.
        let reach = g.joints[0].link.norm() + g.joints[1].link.norm();
        let radial = (k.tip - g.base_position) - axis * axis.dot(&(k.tip - g.base_position));
        prop_assume!(radial.norm() > 1e-3);
        let dir = radial.normalize();
        let target = g.base_position + axis * axis.dot(&(k.tip - g.base_position))
            + dir * (reach + g.joints[2].link.norm() + out);
        let e = g.inverse_kinematics_planar(&target, &dir, ElbowBranch::Extended).unwrap_err();
        let is_reach = matches!(e, InverseKinematicsError::OutOfReach { .. });
        prop_assert!(is_reach, "{e}");
    }

    /// Whatever the input, an answer is finite angles that reach, or an
    /// error.
    #[test]
    fn never_nan(g in stanford_jpl_finger(), t in [any::<f32>(), any::<f32>(), any::<f32>()], small in [-0.2f32..0.2, -0.2f32..0.2, -0.2f32..0.2]) {
        for target in [Vector3::from(t), Vector3::from(small)] {
            for branch in BRANCHES {
                if let Ok(q) = g.inverse_kinematics_stanford_jpl(&target, branch) {
                    prop_assert!((tip(&g, &q) - target).norm() < 2e-5);
                }
                if let Ok(q) = g.inverse_kinematics_planar(&target, &Vector3::from(small), branch) {
                    prop_assert!(q.iter().all(|v| v.is_finite()));
                }
            }
        }
    }
}

#[test]
fn non_finite_targets_are_named() {
    let hand = HandGeometry::default();
    let g = &hand.fingers[0];
    for (i, bad) in [(0, f32::NAN), (1, f32::INFINITY), (2, f32::NEG_INFINITY)] {
        let mut t = Vector3::new(0.0, -0.03, 0.0);
        t[i] = bad;
        let e = g
            .inverse_kinematics_stanford_jpl(&t, ElbowBranch::Extended)
            .unwrap_err();
        let field = ["target.x", "target.y", "target.z"][i];
        assert!(
            matches!(e, InverseKinematicsError::NotFinite { field: f, .. } if f == field),
            "{e}"
        );
        let planar = HandGeometry::planar_default();
        let e = planar.fingers[0]
            .inverse_kinematics_planar(&Vector3::zeros(), &t, ElbowBranch::Flexed)
            .unwrap_err();
        assert!(e.to_string().contains(
            [
                "distal_direction.x",
                "distal_direction.y",
                "distal_direction.z"
            ][i]
        ));
    }
}

#[test]
fn each_closed_form_refuses_the_other_layout() {
    let stanford = HandGeometry::default().fingers[0];
    let planar = HandGeometry::planar_default().fingers[0];
    let e = planar
        .inverse_kinematics_stanford_jpl(&Vector3::zeros(), ElbowBranch::Flexed)
        .unwrap_err();
    assert!(matches!(
        e,
        InverseKinematicsError::WrongLayout {
            expected: Layout::StanfordJpl,
            ..
        }
    ));
    let e = stanford
        .inverse_kinematics_planar(&Vector3::zeros(), &Vector3::x(), ElbowBranch::Flexed)
        .unwrap_err();
    assert!(matches!(
        e,
        InverseKinematicsError::WrongLayout {
            expected: Layout::Planar,
            ..
        }
    ));
}

#[test]
fn heading_along_the_axes_is_refused() {
    let layout = PlanarHandLayout::default();
    let g = HandGeometry::planar_default().fingers[0];
    let (t, _) = layout.nominal_tip_targets()[0];
    let e = g
        .inverse_kinematics_planar(&t, &Vector3::z(), ElbowBranch::Flexed)
        .unwrap_err();
    assert!(
        matches!(e, InverseKinematicsError::HeadingAlongAxis { .. }),
        "{e}"
    );
    let e = g
        .inverse_kinematics_planar(&t, &Vector3::zeros(), ElbowBranch::Flexed)
        .unwrap_err();
    assert!(
        matches!(e, InverseKinematicsError::HeadingAlongAxis { .. }),
        "{e}"
    );
}

#[test]
fn stanford_default_hand_touches_the_bar() {
    let layout = StanfordJplHandLayout::default();
    let hand = layout.hand().unwrap();
    assert_eq!(hand, HandGeometry::default());
    hand.validate().unwrap();
    let half = 0.02;
    for ((g, q), (contact, normal)) in hand
        .fingers
        .iter()
        .zip(layout.nominal_joint_angles())
        .zip(layout.nominal_contacts())
    {
        let k = g.kinematics(&q).unwrap();
        // Pad on the face, fingertip along the bar, joint 1 along it too.
        assert!((contact.y.abs() - half).abs() < 1e-7);
        assert!((k.tip + k.pad_direction * g.fingertip_radius - contact).norm() < 1e-6);
        assert!((k.pad_direction - normal).norm() < 1e-6);
        assert!((k.distal_direction + Vector3::z()).norm() < 1e-6);
        assert!((k.joint_axes[0] + Vector3::z()).norm() < 1e-6);
        // Every joint outside the bar's cross-section.
        for j in &k.joint_positions {
            assert!(j.y.abs() > half, "joint inside the bar: {j}");
        }
        let q_ik = g
            .inverse_kinematics_stanford_jpl(&k.tip, ElbowBranch::Extended)
            .unwrap();
        assert!(q_ik.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-4));
    }
    // A thumb opposing two fingers.
    let [(thumb, _), (f2, _), (f3, _)] = layout.nominal_contacts();
    assert!(thumb.y < 0.0 && f2.y > 0.0 && f3.y > 0.0 && f2.x < f3.x);
}

#[test]
fn planar_default_hand_reaches_the_bar() {
    let layout = PlanarHandLayout::default();
    let hand = layout.hand().unwrap();
    assert_eq!(hand, HandGeometry::planar_default());
    for (g, (t, dir)) in hand.fingers.iter().zip(layout.nominal_tip_targets()) {
        assert!((g.base_position.norm() - 0.12).abs() < 1e-6);
        // At zero angles the finger points at the bar centre.
        let k0 = g.kinematics(&[0.0; 3]).unwrap();
        assert!((k0.distal_direction + g.base_position.normalize()).norm() < 1e-6);
        for branch in BRANCHES {
            let q = g.inverse_kinematics_planar(&t, &dir, branch).unwrap();
            let k = g.kinematics(&q).unwrap();
            assert!((k.tip - t).norm() < 1e-5);
            // End-on: the capsule's end touches the face.
            assert!(((k.tip + dir * g.fingertip_radius).y.abs() - 0.02).abs() < 1e-5);
        }
    }
}

#[test]
fn layouts_reject_bad_numbers() {
    let stanford = |f: fn(&mut StanfordJplHandLayout)| {
        let mut layout = StanfordJplHandLayout::default();
        f(&mut layout);
        layout.hand().map(|_| ()).map_err(|e| e.to_string())
    };
    assert!(
        stanford(|l| l.bar_across_flats = f32::NAN)
            .unwrap_err()
            .contains("bar_across_flats")
    );
    assert!(stanford(|l| l.dimensions.contact_length = 0.0).is_err());
    assert!(
        stanford(|l| l.dimensions.distal_length = 0.04)
            .unwrap_err()
            .contains("distal_length")
    );
    assert!(
        stanford(|l| l.middle_link_tilt = 2.0)
            .unwrap_err()
            .contains("middle_link_tilt")
    );
    let mut planar = PlanarHandLayout::default();
    planar.dimensions.link_lengths[1] = -0.01;
    assert!(
        planar
            .hand()
            .unwrap_err()
            .to_string()
            .contains("link_lengths[1]")
    );
    let mut hand = HandGeometry::default();
    hand.fingers[2].joints[0].axis *= 2.0;
    assert!(
        hand.validate()
            .unwrap_err()
            .to_string()
            .starts_with("fingers[2]")
    );
}
