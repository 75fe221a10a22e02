//! The closed-form kinematics of the servo's fast tick (`FingerChain`)
//! against the generic chain (`FingerGeometry::kinematics`), for the two
//! layouts it covers, and `None` for the rest.

use nalgebra::Vector3;
use proptest::prelude::*;
use twirl_core::finger::{AxialHandLayout, FingerChain, HandGeometry};
use twirl_core::proptest_strategies::{
    finger_geometry, joint_angles, planar_finger, stanford_jpl_finger, vector3,
};

/// Tip, J q', J^T F and a distal hold's torques of both forms agree, to the
/// generic chain's own rounding (its three rotation products: about 1e-6
/// on a unit axis, tests/finger_kinematics.rs).
fn same_as_generic(
    g: &twirl_core::finger::FingerGeometry,
    q: &[f32; 3],
    qd: &Vector3<f32>,
    f: &Vector3<f32>,
) -> Result<(), TestCaseError> {
    let chain = FingerChain::new(g).expect("a constructor's layout");
    let k = g.kinematics(q).unwrap();
    let p = chain.posture(q);
    prop_assert!((p.tip - k.tip).norm() < 2e-6, "{} vs {}", p.tip, k.tip);
    let rotation = g.base_rotation.matrix();
    prop_assert!((rotation * chain.jacobian(&p) - k.jacobian).amax() < 2e-6);
    let v = chain.tip_velocity(&p, &(*qd).into());
    prop_assert!((v - k.jacobian * qd).amax() < 1e-5);
    let tau = chain.joint_torques(&p, f);
    prop_assert!((tau - k.joint_torques(f).unwrap()).amax() < 1e-5);
    // A distal hold's W^T M, with M from the generic chain's axes.
    let target = Vector3::new(0.3, -0.8, 0.52).normalize();
    let (stiffness, damping) = (0.05, 0.004);
    let omega = k.angular_jacobian() * qd;
    let moment = k.distal_direction.cross(&target) * stiffness - omega * damping;
    let hold = chain.distal_hold_torques(&p, &(*qd).into(), &target, stiffness, damping);
    let generic = k.angular_jacobian().tr_mul(&moment);
    prop_assert!((hold - generic).amax() < 5e-7, "{} vs {}", hold, generic);
    prop_assert!((chain.to_base(&k.tip) - rotation.tr_mul(&k.tip)).amax() < 1e-7);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn stanford_jpl_closed_form_is_the_chain(
        g in stanford_jpl_finger(), q in joint_angles(),
        qd in vector3(-3.0..3.0), f in vector3(-5.0..5.0),
    ) {
        same_as_generic(&g, &q, &qd, &f)?;
    }

    #[test]
    fn planar_closed_form_is_the_chain(
        g in planar_finger(), q in joint_angles(),
        qd in vector3(-3.0..3.0), f in vector3(-5.0..5.0),
    ) {
        same_as_generic(&g, &q, &qd, &f)?;
    }

    /// The default Stanford/JPL hand, whose base rotations take the
    /// chain's four-product form (pad normal horizontal).
    #[test]
    fn default_hand_closed_form_is_the_chain(
        finger in 0..3usize, q in joint_angles(),
        qd in vector3(-3.0..3.0), f in vector3(-5.0..5.0),
    ) {
        same_as_generic(&HandGeometry::default().fingers[finger], &q, &qd, &f)?;
    }

    /// A finger laid out otherwise keeps the generic chain.
    #[test]
    fn other_layouts_have_no_closed_form(g in finger_geometry()) {
        prop_assert!(FingerChain::new(&g).is_none());
    }
}

#[test]
fn every_default_hand_has_a_closed_form() {
    let hands = [
        HandGeometry::default(),
        HandGeometry::planar_default(),
        AxialHandLayout::default().hand().unwrap(),
    ];
    for hand in hands {
        for finger in &hand.fingers {
            assert!(FingerChain::new(finger).is_some(), "{finger:?}");
        }
    }
}
