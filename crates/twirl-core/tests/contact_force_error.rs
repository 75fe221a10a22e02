//! Section 4: the contact Jacobian, eq 22, Figures 4-2 and 4-3, divergent
//! and convergent postures, the singular point.

mod finger_support;

use finger_support::*;
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;
use twirl_core::contact::{
    ContactError, ContactLocation, DEFAULT_MAX_CONDITION, ForceErrorAnalysis, StabilityClass,
    actual_force, condition_number,
};
use twirl_core::finger::{ElbowBranch, FingerGeometry, HandGeometry, StanfordJplHandLayout};
use twirl_core::proptest_strategies::{finger_geometry, joint_angles, stanford_jpl_finger};

fn default_thumb() -> (FingerGeometry, [f32; 3], Vector3<f32>) {
    let layout = StanfordJplHandLayout::default();
    let (_, normal) = layout.nominal_contacts()[0];
    (
        HandGeometry::default().fingers[0],
        layout.nominal_joint_angles()[0],
        normal,
    )
}

fn force() -> impl Strategy<Value = Vector3<f32>> {
    (-5.0f32..5.0, -5.0f32..5.0, -5.0f32..5.0)
        .prop_map(|(x, y, z)| Vector3::new(x, y, z))
        .prop_filter("non-zero", |f| f.norm() > 0.1)
}

fn contact() -> impl Strategy<Value = (f64, f64, f64)> {
    (-0.01f64..0.08, -3.1f64..3.1, 0.0f64..0.012)
}

/// f64 J' by finite differences of the independent contact point.
fn contact_jacobian64(g: &FingerGeometry, q: &[f64; 3], (l, th, r): (f64, f64, f64)) -> M64 {
    let cols = [0, 1, 2].map(|i| d_dq(|q| contact64(g, q, l, th, r), q, i));
    M64::from_columns(&cols)
}

/// f64 eq 22 with finite-difference Jacobians: F_a = J'^-T J^T F_d.
fn actual_force64(g: &FingerGeometry, q: &[f64; 3], f: &V64, at: (f64, f64, f64)) -> V64 {
    let lf = f64::from(g.contact_length());
    let j = contact_jacobian64(g, q, (lf, 0.0, 0.0));
    let jp = contact_jacobian64(g, q, at);
    jp.transpose().try_inverse().unwrap() * (j.transpose() * f)
}

proptest! {
    #![proptest_config(ProptestConfig { max_global_rejects: 1 << 20, ..ProptestConfig::with_cases(300) })]

    #[test]
    fn contact_jacobian_is_the_derivative_of_the_contact_point(
        g in finger_geometry(), q in joint_angles(), (l, th, r) in contact(),
    ) {
        let k = g.kinematics(&q).unwrap();
        let c = ContactLocation { length: l as f32, angle: th as f32, radius: r as f32 };
        let at = k.contact(&c).unwrap();
        let q = q64(&q);
        prop_assert!((v64(&at.point) - contact64(&g, &q, l, th, r)).norm() < 1e-5);
        let reference = contact_jacobian64(&g, &q, (l, th, r));
        prop_assert!((at.jacobian.map(f64::from) - reference).amax() < 2e-5);
        prop_assert!((at.normal.norm() - 1.0).abs() < 1e-5);
        prop_assert!(at.normal.dot(&k.distal_direction).abs() < 1e-5);
    }

    /// Eq 22 with the actual contact equal to the assumed one returns F_d.
    #[test]
    fn assumed_contact_returns_the_desired_force(g in stanford_jpl_finger(), q in joint_angles(), f in force()) {
        let a = ForceErrorAnalysis::new(&g, &q, &f).unwrap();
        prop_assume!(condition_number(&a.kinematics().jacobian) < DEFAULT_MAX_CONDITION);
        let back = a.actual_force(&ContactLocation::assumed(&g)).unwrap().force;
        prop_assert!((back - f).norm() < 1e-4 * f.norm() * DEFAULT_MAX_CONDITION, "{back} vs {f}");
        let j = a.kinematics().jacobian;
        let free = actual_force(&j, &j, &f, 100.0).unwrap();
        prop_assert!((free - f).norm() < 1e-4 * f.norm() * DEFAULT_MAX_CONDITION);
    }

    /// Eq 22 against an f64 evaluation with independent Jacobians.
    #[test]
    fn actual_force_matches_f64(g in stanford_jpl_finger(), q in joint_angles(), f in force(), (l, th, r) in contact()) {
        let a = ForceErrorAnalysis::new(&g, &q, &f).unwrap();
        let c = ContactLocation { length: l as f32, angle: th as f32, radius: r as f32 };
        if let Ok(actual) = a.actual_force(&c) {
            prop_assert!(actual.condition <= DEFAULT_MAX_CONDITION);
            let reference = actual_force64(&g, &q64(&q), &v64(&f), (l, th, r));
            let tol = 1e-3 * reference.norm().max(1.0);
            prop_assert!((v64(&actual.force) - reference).norm() < tol, "{} vs {reference}", actual.force);
        }
    }

    /// The classification against an independent f64 finite difference of
    /// the tangential force along the fingertip.
    #[test]
    fn stability_is_classified_right(g in stanford_jpl_finger(), q in joint_angles(), f in force(), th in -3.1f64..3.1, r in 0.0f64..0.01) {
        let a = ForceErrorAnalysis::new(&g, &q, &f).unwrap();
        let Ok(s) = a.stability(th as f32, r as f32) else { return Ok(()); };
        let lf = f64::from(g.contact_length());
        let q = q64(&q);
        let d = fk64(&g, &q).distal_rotation * v64(&g.joints[2].link).normalize();
        let h = 1e-5;
        let tangential = |l: f64| actual_force64(&g, &q, &v64(&f), (l, th, r)).dot(&d);
        let reference = (tangential(lf + h) - tangential(lf - h)) / (2.0 * h) / f64::from(f.norm());
        let sensitivity = f64::from(s.sensitivity);
        prop_assert!((sensitivity - reference).abs() < 2e-2 * reference.abs().max(1.0), "{sensitivity} vs {reference}");
        let expected = if reference * lf > 2e-3 {
            Some(StabilityClass::Divergent)
        } else if reference * lf < -2e-3 {
            Some(StabilityClass::Convergent)
        } else {
            None
        };
        if let Some(expected) = expected {
            prop_assert_eq!(s.class, expected);
        }
    }

    /// Centre-line contact, force along the pad: sensitivity = cot(q3) / l_f
    /// (stability module docs): divergent where the cotangent is positive.
    #[test]
    fn pad_force_sensitivity_is_cot_bend_over_lf(
        g in stanford_jpl_finger(), q1 in -3.1f32..3.1, q2 in -3.1f32..3.1,
        q3 in prop_oneof![0.15f32..1.42, 1.72f32..3.0, -3.0f32..-1.72, -1.42f32..-0.15],
        push in 0.1f32..5.0,
    ) {
        let q = [q1, q2, q3];
        let k = g.kinematics(&q).unwrap();
        prop_assume!(condition_number(&k.jacobian) < DEFAULT_MAX_CONDITION);
        let a = ForceErrorAnalysis::new(&g, &q, &(k.pad_direction * push)).unwrap();
        let s = a.stability(0.0, 0.0).unwrap();
        let lf = g.contact_length();
        let expected = libm::cosf(q3) / libm::sinf(q3) / lf;
        prop_assert!((s.sensitivity - expected).abs() < 1e-3 * expected.abs().max(1.0 / lf));
        let cot_positive = (0.0..core::f32::consts::FRAC_PI_2).contains(&q3)
            || q3 < -core::f32::consts::FRAC_PI_2;
        let class = if cot_positive { StabilityClass::Divergent } else { StabilityClass::Convergent };
        prop_assert_eq!(s.class, class);
    }

    /// On the pad of a fingertip bent back by less than a right angle the
    /// singular point is where the pad crosses the line through joints 2
    /// and 3, l = -r_f cot(q3), and eq 22 refuses it.
    #[test]
    fn singular_point_on_a_bent_back_fingertip(
        g in stanford_jpl_finger(), q1 in -3.1f32..3.1, q2 in -3.1f32..3.1, q3 in -1.4f32..-0.2, r in 0.002f32..0.012,
    ) {
        let q = [q1, q2, q3];
        let expected = -r * libm::cosf(q3) / libm::sinf(q3);
        prop_assume!(expected < g.distal_length - 1e-3);
        let a = ForceErrorAnalysis::new(&g, &q, &Vector3::new(0.3, -1.0, 0.5)).unwrap();
        let found = a.singular_point(0.0, r).unwrap().unwrap();
        // The outermost root: this one, or one farther out (the pad line
        // crossing joint 1's axis).
        prop_assert!(found >= expected - 1e-5, "{found} vs {expected}");
        let at = ContactLocation { length: expected, angle: 0.0, radius: r };
        let e = a.actual_force(&at).unwrap_err();
        let singular = matches!(e, ContactError::Singular { contact: Some(c), .. } if c == at);
        prop_assert!(singular, "{e}");
        let at = ContactLocation { length: found, ..at };
        let singular = matches!(a.actual_force(&at), Err(ContactError::Singular { .. }));
        prop_assert!(singular);
    }

    #[test]
    fn bad_inputs_are_errors(g in stanford_jpl_finger(), q in joint_angles(), i in 0usize..3, bad in prop_oneof![Just(f32::NAN), Just(f32::INFINITY), Just(f32::NEG_INFINITY)]) {
        let mut f = Vector3::new(0.0, 1.0, 0.0);
        f[i] = bad;
        let e = ForceErrorAnalysis::new(&g, &q, &f).unwrap_err();
        let named = e.to_string().contains(["desired_force.x", "desired_force.y", "desired_force.z"][i]);
        prop_assert!(named, "{e}");
        let a = ForceErrorAnalysis::new(&g, &q, &Vector3::y()).unwrap();
        let mut c = [0.05f32, 0.0, 0.005];
        c[i] = bad;
        let c = ContactLocation { length: c[0], angle: c[1], radius: c[2] };
        let e = a.actual_force(&c).unwrap_err();
        let named = e.to_string().contains(["contact.length", "contact.angle", "contact.radius"][i]);
        prop_assert!(named, "{e}");
        prop_assert!(a.stability(c.angle, c.radius).is_err() || i == 0);
        prop_assert!(a.singular_point(c.angle, c.radius).is_err() || i == 0);
    }
}

#[test]
fn the_default_posture_is_convergent_with_its_singular_point_5_mm_from_joint_3() {
    let (g, q, normal) = default_thumb();
    let a = ForceErrorAnalysis::new(&g, &q, &normal).unwrap();
    // Joint 3 bent back by 45 degrees: cot(-45) / 0.05 m = -20 / m.
    let s = a.stability(0.0, 0.0).unwrap();
    assert_eq!(s.class, StabilityClass::Convergent);
    assert!((s.sensitivity + 20.0).abs() < 1e-3);
    assert_eq!(
        a.stability(0.0, g.fingertip_radius).unwrap().class,
        StabilityClass::Convergent
    );
    // r_f cot 45 = 5 mm.
    let l = a.singular_point(0.0, g.fingertip_radius).unwrap().unwrap();
    assert!((l - 0.005).abs() < 1e-6, "{l}");
    let e = a
        .actual_force(&ContactLocation::on_fingertip(&g, l, 0.0))
        .unwrap_err();
    assert!(e.to_string().contains("singular"), "{e}");
    // Toward the base from it the torques push the other way.
    let behind = a
        .actual_force(&ContactLocation::on_fingertip(&g, 0.001, 0.0))
        .unwrap();
    assert!(behind.force.dot(&normal) < 0.0);
}

/// "For the convergent case, which occurs with the fingers closer
/// together": the default hand's thumb pinching toward the opposing
/// fingers (F_d along +y, the paper's Figure 4-2 force) 2 cm nearer the
/// palm, at a narrow and a wide pinch.
#[test]
fn convergent_with_the_fingers_closer_together() {
    let hand = HandGeometry::default();
    let class = |finger: usize, half_width: f32| {
        let g = hand.fingers[finger];
        let side = if finger == 0 { -1.0 } else { 1.0 };
        let x = [0.0, -0.006, 0.006][finger];
        let target = Vector3::new(x, side * (half_width + g.fingertip_radius), 0.02);
        let q = g
            .inverse_kinematics_stanford_jpl(&target, ElbowBranch::Extended)
            .unwrap();
        let push = Vector3::new(0.0, -side, 0.0);
        let a = ForceErrorAnalysis::new(&g, &q, &push).unwrap();
        a.stability(0.0, g.fingertip_radius).unwrap().class
    };
    for finger in [0, 1] {
        assert_eq!(class(finger, 0.005), StabilityClass::Convergent);
        assert_eq!(class(finger, 0.01), StabilityClass::Convergent);
        assert_eq!(class(finger, 0.04), StabilityClass::Divergent);
        assert_eq!(class(finger, 0.05), StabilityClass::Divergent);
    }
}

/// Figure 4-2 along the fingertip: at r_f = 0 the normal force is F_d l_f /
/// l ("a shorter moment arm can apply more force"), the sweep covers the
/// fingertip, and the singular point shows up as an error, not a number.
#[test]
fn figure_4_2_along_the_fingertip() {
    let (g, q, normal) = default_thumb();
    let a = ForceErrorAnalysis::new(&g, &q, &normal).unwrap();
    let samples = a.along_fingertip(0.0, 61);
    assert_eq!(samples.len(), 61);
    let mut singular = 0;
    let mut previous: Option<(f32, f32)> = None;
    for (i, s) in samples.enumerate() {
        assert!((s.contact.length - g.distal_length * i as f32 / 60.0).abs() < 1e-7);
        assert_eq!(s.result, a.actual_force(&s.contact));
        match s.result {
            Ok(f) => {
                assert!(
                    f.force.iter().all(|v| v.is_finite()) && f.condition <= DEFAULT_MAX_CONDITION
                );
                // Beyond the singular point, nearer the base is more force.
                if s.contact.length > 0.01 {
                    if let Some((l, m)) = previous {
                        assert!(f.force.norm() < m, "at {} vs {l}", s.contact.length);
                    }
                    previous = Some((s.contact.length, f.force.norm()));
                }
            }
            Err(ContactError::Singular {
                contact: Some(c), ..
            }) => {
                assert!((c.length - 0.005).abs() < 3.5e-3);
                singular += 1;
            }
            Err(e) => panic!("{e}"),
        }
    }
    assert!(singular >= 1);
    let r0 = ContactLocation {
        length: 0.025,
        angle: 0.0,
        radius: 0.0,
    };
    let f = a.actual_force(&r0).unwrap().force;
    assert!((f.dot(&normal) - 2.0).abs() < 1e-4);
}

/// Figure 4-3 around the fingertip: the direction stays basically that of
/// F_d and the magnitude about |F_d| all round at the nominal length, and
/// at every angle the magnitude grows toward the base.
#[test]
fn figure_4_3_around_the_fingertip() {
    let (g, q, normal) = default_thumb();
    let a = ForceErrorAnalysis::new(&g, &q, &normal).unwrap();
    let around = a.around_fingertip(g.contact_length(), 24);
    assert_eq!(around.len(), 24);
    for s in around {
        let f = s.result.unwrap().force;
        assert!(f.angle(&normal).to_degrees() < 10.0);
        assert!((f.norm() - 1.0).abs() < 0.02);
    }
    let lengths = [0.02, 0.03, 0.04, 0.05, 0.06];
    for i in 0..24 {
        let magnitudes = lengths.map(|l| {
            a.around_fingertip(l, 24)
                .nth(i)
                .unwrap()
                .result
                .unwrap()
                .force
                .norm()
        });
        assert!(magnitudes.windows(2).all(|w| w[0] > w[1]), "{magnitudes:?}");
    }
    let first = a.around_fingertip(0.05, 4).next().unwrap().contact;
    assert!((first.angle + core::f32::consts::PI).abs() < 1e-6);
    assert_eq!(first.radius, g.fingertip_radius);
}

#[test]
fn the_planar_stand_in_is_singular_everywhere() {
    let g = HandGeometry::planar_default().fingers[0];
    let a = ForceErrorAnalysis::new(&g, &[0.2, 0.3, -0.4], &Vector3::new(0.0, 1.0, 0.0)).unwrap();
    let e = a.actual_force(&ContactLocation::assumed(&g)).unwrap_err();
    assert!(matches!(e, ContactError::Singular { .. }), "{e}");
    assert!(matches!(
        a.singular_point(0.0, 0.0),
        Err(ContactError::Singular { .. })
    ));
}

#[test]
fn range_errors() {
    let (g, q, normal) = default_thumb();
    let a = ForceErrorAnalysis::new(&g, &q, &normal).unwrap();
    for bad in [0.5, f32::NAN, -1.0] {
        let e = a.with_max_condition(bad).unwrap_err();
        assert!(e.to_string().contains("max_condition"), "{e}");
    }
    let c = ContactLocation {
        length: 0.05,
        angle: 0.0,
        radius: -0.001,
    };
    assert!(
        a.actual_force(&c)
            .unwrap_err()
            .to_string()
            .contains("contact.radius")
    );
    let zero = ForceErrorAnalysis::new(&g, &q, &Vector3::zeros()).unwrap();
    assert!(
        zero.stability(0.0, 0.0)
            .unwrap_err()
            .to_string()
            .contains("desired_force")
    );
    // The free eq 22 names its singular matrix.
    let e = actual_force(&Matrix3::identity(), &Matrix3::zeros(), &normal, 100.0).unwrap_err();
    assert_eq!(
        e,
        ContactError::Singular {
            contact: None,
            condition: f32::INFINITY
        }
    );
    assert!(condition_number(&Matrix3::from_element(f32::NAN)).is_infinite());
    // A tight threshold refuses even the nominal contact.
    let tight = a.with_max_condition(2.0).unwrap();
    assert!(tight.actual_force(&ContactLocation::assumed(&g)).is_err());
}

/// Section 4's analysis has no length scale of its own: a finger scaled by
/// s (every length, the base too) applies the same force at the scaled
/// contact, its singular point scales by s and its sensitivity (1/m) by
/// 1/s. Checked up to fingers far larger than f32 can invert naively
/// (det J' ~ s^3 overflows near s = 1e12).
#[test]
fn the_analysis_is_scale_free() {
    let (thumb, q, normal) = default_thumb();
    let reference = ForceErrorAnalysis::new(&thumb, &q, &normal).unwrap();
    let r_f = thumb.fingertip_radius;
    let at = |length| ContactLocation::on_fingertip(&thumb, length, 0.3);
    let f_ref = reference.actual_force(&at(0.055)).unwrap().force;
    let l_ref = reference.singular_point(0.0, r_f).unwrap().unwrap();
    let s_ref = reference.stability(0.0, r_f).unwrap().sensitivity;
    for s in [1e-3f32, 1e3, 1e9, 1e15, 1e19] {
        let mut g = thumb;
        g.base_position *= s;
        for j in &mut g.joints {
            j.link *= s;
        }
        g.distal_length *= s;
        g.fingertip_radius *= s;
        let a = ForceErrorAnalysis::new(&g, &q, &normal).unwrap();
        let c = ContactLocation {
            length: 0.055 * s,
            angle: 0.3,
            radius: r_f * s,
        };
        let f = a.actual_force(&c).unwrap().force;
        assert!(
            (f - f_ref).norm() < 1e-4 * f_ref.norm(),
            "s = {s}: {f} vs {f_ref}"
        );
        let l = a.singular_point(0.0, r_f * s).unwrap().unwrap();
        assert!((l / s - l_ref).abs() < 1e-5 * l_ref, "s = {s}: {l}");
        let sensitivity = a.stability(0.0, r_f * s).unwrap().sensitivity;
        assert!(
            (sensitivity * s - s_ref).abs() < 1e-4 * s_ref.abs(),
            "s = {s}: {sensitivity}"
        );
    }
}

/// Section 4's error removed: the servo that puts the true contact's
/// Jacobian J' in eq 21's J^T (what a tactile sensor makes possible)
/// applies F_d there, by eq 22 (twirl-core's `actual_force`), where the
/// assumed contact's torques err; along the fingertip (Figure 4-2's
/// sweep, clear of the singular point) and round it.
#[test]
fn the_true_contact_in_j_transpose_removes_the_force_error() {
    let (g, q, normal) = default_thumb();
    let a = ForceErrorAnalysis::new(&g, &q, &normal).unwrap();
    let k = a.kinematics();
    let mut worst_assumed = 0.0f32;
    for (length, angle) in [
        (0.03, 0.0),
        (0.04, 0.3),
        (0.06, 0.0),
        (0.065, -0.4),
        (0.05, 0.8),
    ] {
        let contact = ContactLocation::on_fingertip(&g, length, angle);
        let assumed = a.actual_force(&contact).unwrap().force;
        let error = (assumed - normal).norm();
        worst_assumed = worst_assumed.max(error);
        let true_jacobian = k.contact(&contact).unwrap().jacobian;
        let corrected = actual_force(
            &true_jacobian,
            &true_jacobian,
            &normal,
            DEFAULT_MAX_CONDITION,
        )
        .unwrap();
        assert!(
            (corrected - normal).norm() < 1e-4 * normal.norm(),
            "at l_f {length}, theta_c {angle}: {corrected} vs {normal}"
        );
        // The torques differ: the correction is not a no-op.
        let assumed_torques = k.jacobian.transpose() * normal;
        let true_torques = true_jacobian.transpose() * normal;
        assert!(
            (assumed_torques - true_torques).norm() > 1e-4,
            "{length} {angle}"
        );
    }
    // The assumed contact errs by tens of percent somewhere on the tip.
    assert!(worst_assumed > 0.2, "{worst_assumed}");
}

proptest! {
    #![proptest_config(ProptestConfig { max_global_rejects: 1 << 20, ..ProptestConfig::with_cases(300) })]

    /// For any Stanford/JPL finger, posture, force and contact on its
    /// fingertip where J' is well conditioned, eq 22 with the true
    /// contact's J' in J^T returns F_d, while the assumed contact's
    /// torques give the force `ForceErrorAnalysis` reports.
    #[test]
    fn any_true_contact_in_j_transpose_applies_the_desired_force(
        g in stanford_jpl_finger(), q in joint_angles(), f in force(),
        l in 0.0f32..1.0, th in -3.1f32..3.1,
    ) {
        let contact = ContactLocation::on_fingertip(&g, l * g.distal_length, th);
        let a = ForceErrorAnalysis::new(&g, &q, &f).unwrap();
        let true_jacobian = a.kinematics().contact(&contact).unwrap().jacobian;
        let condition = condition_number(&true_jacobian);
        prop_assume!(condition < DEFAULT_MAX_CONDITION);
        let corrected = actual_force(&true_jacobian, &true_jacobian, &f, DEFAULT_MAX_CONDITION).unwrap();
        prop_assert!((corrected - f).norm() < 1e-4 * f.norm() * condition, "{corrected} vs {f}");
        if let Ok(assumed) = a.actual_force(&contact) {
            let direct = actual_force(&a.kinematics().jacobian, &true_jacobian, &f, DEFAULT_MAX_CONDITION).unwrap();
            prop_assert!((assumed.force - direct).norm() < 1e-4 * direct.norm().max(f.norm()) * condition);
        }
    }
}
