//! The Stanford/JPL hand on one palm (`StanfordJplPalmLayout`): the
//! paper's structure (joint 1 across the parallel joints 2 and 3, the thumb
//! opposing two fingers, one palm, l_f = 5 cm of a 6 cm distal cylinder),
//! the twirling posture laying each fingertip along the bar on its face
//! within the joint limits, joint 1 off the bar's axis, the bar clear of
//! the links, and bad fields named.

use nalgebra::Vector3;
use twirl_core::finger::{
    ElbowBranch, GeometryError, InverseKinematicsError, StanfordJplPalmLayout,
};

#[test]
fn the_hand_has_the_papers_structure_on_one_palm() {
    let layout = StanfordJplPalmLayout::default();
    let hand = layout.hand().unwrap();
    let palm_z = layout.contact_height + layout.palm_height;
    for (i, f) in hand.fingers.iter().enumerate() {
        let k = f.kinematics(&[0.0; 3]).unwrap();
        let [a1, a2, a3] = k.joint_axes;
        assert!(
            a1.dot(&a2).abs() < 1e-6,
            "finger {i}: joint 1 across joint 2"
        );
        assert!(
            (a2 - a3).norm() < 1e-6,
            "finger {i}: joints 2 and 3 parallel"
        );
        // Every joint 1 on the palm, pointing out of it toward the bar.
        assert!((f.base_position.z - palm_z).abs() < 1e-6, "finger {i}");
        assert!((a1 - -Vector3::z()).norm() < 1e-6, "finger {i}");
        // The paper's l_f and "about 1 cm" beyond it to the tip.
        assert!((f.contact_length() - 0.05).abs() < 1e-6);
        assert!((f.distal_length - 0.06).abs() < 1e-6);
        // Joint 1 is nowhere near the bar's axis: outside the bar.
        let off_axis = Vector3::new(f.base_position.x, f.base_position.y, 0.0).norm();
        assert!(
            off_axis > 0.5 * layout.bar_across_flats + 0.01,
            "finger {i}: {off_axis}"
        );
    }
    // The thumb on one side of the palm, the two fingers on the other.
    let [t, f2, f3] = hand.fingers.map(|f| f.base_position);
    assert!(t.y < 0.0 && f2.y > 0.0 && f3.y > 0.0);
    assert!((f3.x - f2.x - layout.finger_separation).abs() < 1e-6);
}

#[test]
fn the_twirling_posture_lays_each_fingertip_along_the_bar_on_its_face() {
    let layout = StanfordJplPalmLayout::default();
    let hand = layout.hand().unwrap();
    let q = layout.nominal_joint_angles().unwrap();
    let t = layout.middle_link_tilt().unwrap();
    let contacts = layout.nominal_contacts();
    for (i, f) in hand.fingers.iter().enumerate() {
        // (0, t, -t), within the limits.
        assert!(q[i][0].abs() < 1e-4, "finger {i}: {:?}", q[i]);
        assert!(
            (q[i][1] - t).abs() < 1e-4 && (q[i][2] + t).abs() < 1e-4,
            "{:?}",
            q[i]
        );
        layout.joint_limits.check(&q[i]).unwrap();
        let k = f.kinematics(&q[i]).unwrap();
        let (contact, normal) = contacts[i];
        // The distal link along the bar (-z), its pad pressing into the
        // face, the servo point r_f outside the contact.
        assert!((k.distal_direction - -Vector3::z()).norm() < 1e-4, "{i}");
        assert!(
            (k.pad_direction - normal).norm() < 1e-4,
            "{i}: {}",
            k.pad_direction
        );
        let r_f = layout.dimensions.fingertip_radius;
        assert!((k.tip - (contact - normal * r_f)).norm() < 1e-5, "{i}");
        // The thumb's pad faces the fingers' pads across the bar.
        assert!(normal.dot(&contacts[0].1) * if i == 0 { 1.0 } else { -1.0 } > 0.99);
    }
    // t near 45 degrees: far from the straight, singular finger.
    assert!((t.to_degrees() - 44.43).abs() < 0.01, "{}", t.to_degrees());
}

#[test]
fn an_eight_cm_bar_clears_the_links_and_carries_the_whole_fingertip() {
    let layout = StanfordJplPalmLayout::default();
    let (above, beyond) = layout.bar_end_clearances(0.08);
    assert!((above - 0.01).abs() < 1e-6, "{above}");
    assert!((beyond - 0.025).abs() < 1e-6, "{beyond}");
    // A 10 cm bar's end would sit at joint 3: the middle link over it.
    assert!(layout.bar_end_clearances(0.1).0 <= 0.0);
    // Too short a bar leaves the fingertip's end hanging past its far end.
    assert!(layout.bar_end_clearances(0.02).1 < 0.0);
}

#[test]
fn a_palm_too_far_or_too_close_leaves_the_fingertip_tilted_or_refused() {
    // A palm 5 mm farther: still a posture, the distal link tilted.
    let mut layout = StanfordJplPalmLayout::default();
    layout.palm_height += 0.005;
    let q = layout.nominal_joint_angles().unwrap();
    let tilt = (q[0][1] + q[0][2]).abs();
    assert!(tilt > 1f32.to_radians(), "{}", tilt.to_degrees());
    // Mounts that the middle link cannot bring to the bar: refused.
    let far = StanfordJplPalmLayout {
        mount_offset: 0.09,
        ..StanfordJplPalmLayout::default()
    };
    assert_eq!(
        far.hand().err(),
        Some(GeometryError::OutOfRange {
            field: "mount_offset",
            value: 0.09
        })
    );
    let near = StanfordJplPalmLayout {
        mount_offset: 0.02,
        ..StanfordJplPalmLayout::default()
    };
    assert!(near.hand().is_err());
    // Joint limits that exclude the twirling posture: refused, not
    // commanded.
    let mut tight = StanfordJplPalmLayout::default();
    tight.joint_limits.upper_rad[1] = 0.3;
    assert!(matches!(
        tight.nominal_joint_angles(),
        Err(InverseKinematicsError::OutsideJointLimits(e)) if e.joint == 2
    ));
    // Non-finite fields are named, never a panic.
    let bad = StanfordJplPalmLayout {
        palm_height: f32::NAN,
        ..StanfordJplPalmLayout::default()
    };
    assert!(matches!(
        bad.hand(),
        Err(GeometryError::NotFinite {
            field: "palm_height",
            ..
        })
    ));
}

#[test]
fn inverse_kinematics_within_the_limits_round_trips_round_the_posture() {
    let layout = StanfordJplPalmLayout::default();
    let hand = layout.hand().unwrap();
    let q0 = layout.nominal_joint_angles().unwrap();
    for (i, f) in hand.fingers.iter().enumerate() {
        for dq in [[0.1, 0.0, 0.0], [-0.2, 0.1, -0.1], [0.0, -0.3, 0.2]] {
            let q = [q0[i][0] + dq[0], q0[i][1] + dq[1], q0[i][2] + dq[2]];
            let target = f.kinematics(&q).unwrap().tip;
            let back = f
                .inverse_kinematics_stanford_jpl_within(
                    &target,
                    ElbowBranch::Extended,
                    &layout.joint_limits,
                )
                .unwrap();
            for (a, b) in back.iter().zip(&q) {
                assert!((a - b).abs() < 1e-3, "finger {i}: {back:?} vs {q:?}");
            }
        }
    }
}

#[test]
fn no_finger_reaches_a_face_across_the_bar() {
    // Figure 3-3's role cycle brings each finger round to the other side of
    // the bar in turn. On this palm no finger can get there: every joint 1
    // stands 60 mm off the palm's centre line on its own side, and a servo
    // point on a face across the bar lies 74-85 mm from its axis and 86 mm
    // below joint 2, 113 mm or more from it, past the 100 mm of the middle
    // link and l_f together, at any joint angles, limits or none. (Each
    // finger reaches its own face; fingers 1 and 2, 6 mm either side of the
    // thumb's line, also the face beside it, their distal links tilted 23
    // degrees off the bar.)
    let layout = StanfordJplPalmLayout::default();
    let hand = layout.hand().unwrap();
    let reach_of = layout.dimensions.fingertip_radius + 0.5 * layout.bar_across_flats;
    for (i, f) in hand.fingers.iter().enumerate() {
        let side = f.base_position.y.signum();
        let mut across = 0;
        for k in 0..6 {
            let angle = (60.0 * k as f32 - 90.0).to_radians();
            let normal = Vector3::new(angle.cos(), angle.sin(), 0.0);
            if normal.y * side >= 0.0 {
                continue;
            }
            across += 1;
            let servo_point = normal * reach_of + Vector3::z() * layout.contact_height;
            for elbow in [ElbowBranch::Flexed, ElbowBranch::Extended] {
                let reached = f.inverse_kinematics_stanford_jpl(&servo_point, elbow);
                assert!(
                    matches!(
                        reached,
                        Err(InverseKinematicsError::OutOfReach { .. }
                            | InverseKinematicsError::OutOfPlane { .. })
                    ),
                    "finger {i}, face at {} degrees: {reached:?}",
                    angle.to_degrees()
                );
            }
        }
        assert_eq!(across, 3, "finger {i}");
    }
}

/// The signed angle about +z from `a` to `b` (both in the x-y plane).
fn turn_about_z(a: &Vector3<f32>, b: &Vector3<f32>) -> f32 {
    (a.x * b.y - a.y * b.x).atan2(a.x * b.x + a.y * b.y)
}

#[test]
fn a_line_contact_that_rolls_along_its_face_moves_along_the_bar() {
    // Why no twirl runs on this hand (twirl-sim's README, "The paper's
    // hand"): the paper gait's role cycle keeps its pattern on the faces
    // only if the pinch's contacts roll along their faces by more than a
    // fingertip's width each regrasp. With the distal link along joint 1
    // and the bar (the line-contact posture), the fingertip's turn about
    // its own axis is its joint 1 turn, and its height along the bar is
    // set by its distance from joint 1's axis. Rolling relative to the
    // face needs that turn to differ from the bar's, so the distance and
    // the height change. Over mounts from just outside the contacts'
    // circle to the middle link's reach, three middle links and 60-degree
    // carries round the bar from every start, each contact that rolls
    // 10.5 mm along its face (2 r_f and 0.5 mm) also moves at least 0.8
    // mm along the bar, half of them over 2.5 mm: a regrasp's travel, which
    // differs between the pinch's two fingers and shears the bar.
    let base = StanfordJplPalmLayout::default();
    let r_f = base.dimensions.fingertip_radius;
    let radius = 0.5 * base.bar_across_flats + r_f;
    let needed = 2.0 * r_f + 0.0005;
    let mut travels = Vec::new();
    let mut carries = 0;
    for middle in [0.05_f32, 0.07, 0.1] {
        for mm in (26..=(25 + (middle * 1000.0) as i32)).step_by(2) {
            let mut layout = base;
            layout.dimensions.middle_length = middle;
            layout.mount_offset = mm as f32 * 1e-3;
            let Ok(hand) = layout.hand() else { continue };
            // The thumb: joint 1 at (0, -mount_offset), above the bar.
            let thumb = &hand.fingers[0];
            for start in (0..360).step_by(6) {
                let mut posed = Vec::new();
                for step in 0..=30 {
                    let a = (start as f32 + 2.0 * step as f32).to_radians();
                    let point = Vector3::new(a.cos(), a.sin(), 0.0) * radius;
                    let Ok((q, tip)) = thumb.posture_along_joint_1(&point, ElbowBranch::Extended)
                    else {
                        break;
                    };
                    let k = thumb.kinematics(&q).unwrap();
                    // The posture: the tip over the point, the distal link
                    // along the bar, its turn about it joint 1's.
                    assert!((tip.xy() - point.xy()).norm() < 1e-5, "{tip} {point}");
                    assert!((k.distal_direction - -Vector3::z()).norm() < 1e-4);
                    posed.push((a, k.pad_direction, tip.z));
                }
                if posed.len() < 31 {
                    continue;
                }
                carries += 1;
                let rolled: f32 = posed
                    .windows(2)
                    .map(|w| r_f * ((w[1].0 - w[0].0) - turn_about_z(&w[0].1, &w[1].1)))
                    .sum();
                let heights = posed.iter().map(|p| p.2);
                let low = heights.clone().fold(f32::INFINITY, f32::min);
                let high = heights.fold(f32::NEG_INFINITY, f32::max);
                if rolled.abs() >= needed {
                    travels.push(high - low);
                }
            }
        }
    }
    assert!(carries > 1000, "{carries}");
    travels.sort_by(f32::total_cmp);
    let (least, median) = (travels[0], travels[travels.len() / 2]);
    assert!(
        (0.0008..0.002).contains(&least) && median > 0.0025,
        "travel along the bar: least {least} m, median {median} m of {} rolling carries",
        travels.len()
    );
}
