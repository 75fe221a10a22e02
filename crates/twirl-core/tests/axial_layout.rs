//! The 3D hand of `AxialHandLayout`: the line-contact posture lays each
//! distal link along the bar exactly, touches the nominal contacts, and
//! fails cleanly out of reach.

use nalgebra::Vector3;
use proptest::prelude::*;
use twirl_core::finger::{
    AxialHandLayout, ElbowBranch, FingerGeometry, GeometryError, InverseKinematicsError,
};

#[test]
fn nominal_posture_lays_each_fingertip_flat_on_its_face() {
    let layout = AxialHandLayout::default();
    let hand = layout.hand().unwrap();
    let q = layout.nominal_joint_angles();
    for (i, (finger, (contact, normal))) in hand
        .fingers
        .iter()
        .zip(layout.nominal_contacts())
        .enumerate()
    {
        let k = finger.kinematics(&q[i]).unwrap();
        // Touching: the cylinder's side at the contact, the pad facing the
        // face's inward normal within the angle the axis offset allows.
        let touching = k.tip + normal * finger.fingertip_radius;
        assert!((touching - contact).norm() < 1e-6, "finger {i}");
        assert!(k.pad_direction.dot(&normal) > 0.97, "finger {i}");
        // The distal link along the bar, pointing from its finger's end
        // toward the middle: a line contact.
        let end = layout.ends[i];
        assert!(
            (k.distal_direction - Vector3::z() * -end).norm() < 1e-5,
            "finger {i}: {:?}",
            k.distal_direction
        );
        // Joint 3 sits 10 mm beyond the 10 cm bar's end.
        assert!((k.joint_positions[2].z * end - 0.06).abs() < 1e-6);
    }
}

#[test]
fn the_thumb_turns_a_full_circle_at_constant_height() {
    // Joint 1 on the bar's axis: the tip's distance from it is its
    // distance from the bar, so the height never changes.
    let hand = AxialHandLayout::default().hand().unwrap();
    let thumb = &hand.fingers[0];
    for step in 0..36 {
        let a = (step as f32 * 10.0).to_radians();
        let point = Vector3::new(a.cos(), a.sin(), 0.0) * 0.025;
        let (q, tip) = thumb
            .posture_along_joint_1(&point, ElbowBranch::Flexed)
            .unwrap();
        assert!(tip.z.abs() < 1e-6 && (tip.xy() - point.xy()).norm() < 1e-6);
        let k = thumb.kinematics(&q).unwrap();
        assert!((k.distal_direction - Vector3::z()).norm() < 1e-5);
        assert!(k.pad_direction.dot(&-point.normalize()) > 0.9999);
    }
}

proptest! {
    #[test]
    fn posture_along_joint_1_round_trips_through_forward_kinematics(
        finger in 0usize..3,
        r in 0.001f32..0.045,
        angle in -3.1f32..3.1,
        height in -0.1f32..0.1,
        flexed in any::<bool>(),
    ) {
        let hand = AxialHandLayout::default().hand().unwrap();
        let f = &hand.fingers[finger];
        let axis = f.base_rotation * Vector3::x();
        let foot = Vector3::new(f.base_position.x, f.base_position.y, height);
        let point = foot + Vector3::new(angle.cos(), angle.sin(), 0.0) * r;
        let elbow = if flexed { ElbowBranch::Flexed } else { ElbowBranch::Extended };
        let (q, tip) = f.posture_along_joint_1(&point, elbow).unwrap();
        let k = f.kinematics(&q).unwrap();
        prop_assert!((k.tip - tip).norm() < 2e-6);
        prop_assert!(k.distal_direction.cross(&axis).norm() < 1e-5);
        prop_assert!((q[1] + q[2]).abs() < 1e-6);
        prop_assert!(q[1] * sign_of(flexed) <= 0.0);
        // Only the offset from joint 1's axis is placed.
        prop_assert!((tip.xy() - point.xy()).norm() < 2e-6);
        // Flexed puts the pad toward joint 1's axis.
        let inward = (foot - point).normalize();
        let sign = if flexed { 1.0 } else { -1.0 };
        prop_assert!(k.pad_direction.dot(&inward) * sign > 0.999);
    }
}

#[test]
fn out_of_reach_and_bad_input_are_errors() {
    let hand = AxialHandLayout::default().hand().unwrap();
    let thumb = &hand.fingers[0];
    let far = Vector3::new(0.06, 0.0, 0.0);
    assert!(matches!(
        thumb.posture_along_joint_1(&far, ElbowBranch::Flexed),
        Err(InverseKinematicsError::OutOfReach { max, .. }) if (max - 0.05).abs() < 1e-7
    ));
    assert!(matches!(
        thumb.posture_along_joint_1(&Vector3::new(f32::NAN, 0.0, 0.0), ElbowBranch::Flexed),
        Err(InverseKinematicsError::NotFinite {
            field: "point.x",
            ..
        })
    ));
    let planar = FingerGeometry::planar_default_finger();
    assert!(matches!(
        planar.posture_along_joint_1(&Vector3::zeros(), ElbowBranch::Flexed),
        Err(InverseKinematicsError::WrongLayout { .. })
    ));
}

#[test]
fn a_bad_layout_names_its_field() {
    let bad = AxialHandLayout {
        ends: [-1.0, 0.5, 1.0],
        ..AxialHandLayout::default()
    };
    assert_eq!(
        bad.hand(),
        Err(GeometryError::OutOfRange {
            field: "ends[1]",
            value: 0.5
        })
    );
    let far = AxialHandLayout {
        base_offsets: [0.0, 0.08, 0.006],
        ..AxialHandLayout::default()
    };
    assert!(matches!(
        far.hand(),
        Err(GeometryError::OutOfRange {
            field: "dimensions.middle_length",
            ..
        })
    ));
    let nan = AxialHandLayout {
        contact_height: f32::NAN,
        ..AxialHandLayout::default()
    };
    assert!(nan.hand().is_err());
}

/// +1 for the flexed branch (q2 <= 0), -1 for the extended.
fn sign_of(flexed: bool) -> f32 {
    if flexed { 1.0 } else { -1.0 }
}
