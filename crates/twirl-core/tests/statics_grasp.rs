//! Grasp statics (eqs 1-12): equilibrium, closed forms, verdicts, Figure 2-2, errors.

mod statics_support;

use nalgebra::Vector2;
use proptest::prelude::*;
use statics_support::{Bar, Side, contacts, force_at, residuals};
use twirl_core::proptest_strategies::{contact, grasp};
use twirl_core::statics::{
    Contact, ContactState, Finger, GraspLoad, PolarGrasp, SlideDirection, StaticsError, f3_sweep,
    solve_grasp,
};

fn close(a: f32, b: f32, scale: f32) -> bool {
    (a - b).abs() <= 1e-4 * scale
}

/// The issue's example grasp: a 25 mm bar, fingers 1 and 3 on top.
fn issue_example() -> ([Contact; 3], GraspLoad) {
    let c = |x, y, ny| Contact::new(Vector2::new(x, y), Vector2::new(0.0, ny), 0.4).unwrap();
    (
        [c(0.0, 0.025, -1.0), c(0.0, 0.0, 1.0), c(0.03, 0.025, -1.0)],
        GraspLoad {
            f1r: 2.0,
            f3: Vector2::new(0.2, -0.8),
        },
    )
}

#[test]
fn issue_example_numbers() {
    let (contacts, load) = issue_example();
    let s = solve_grasp(&contacts, &load).unwrap();
    let [f1, f2, f3] = s.fingers;
    assert!((f1.force - Vector2::new(-1.16, -2.0)).norm() < 1e-5);
    assert!((f1.force_angle.to_degrees() + 30.11).abs() < 0.01);
    assert_eq!(f1.state, ContactState::Slips);
    // F1.t = -1.16 N: the finger cannot hold the object back, which slides along +t (+x).
    assert_eq!(f1.slide, Some(SlideDirection::PositiveTangent));
    assert!((f2.force - Vector2::new(0.96, 2.8)).norm() < 1e-5);
    assert!((f2.force_angle.to_degrees() + 18.92).abs() < 0.01);
    assert_eq!(f2.state, ContactState::Sticks);
    assert_eq!(f2.slide, None);
    assert!((f3.force_angle.to_degrees() - 14.04).abs() < 0.01);
    assert_eq!(f3.state, ContactState::Sticks);
    assert!((f1.friction_angle.to_degrees() - 21.80).abs() < 0.01);
    assert!(!s.in_equilibrium());
    assert_eq!(s.breaking_fingers().collect::<Vec<_>>(), [Finger::One]);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn forces_and_moments_balance((contacts, load) in grasp()) {
        let s = solve_grasp(&contacts, &load).unwrap();
        for point in [Vector2::zeros(), contacts[1].position(), Vector2::new(0.1, -0.07)] {
            let (force, moment) = residuals(&contacts, &s, point);
            prop_assert!(force < 1e-5, "force residual {force}");
            prop_assert!(moment < 1e-5, "moment residual {moment}");
        }
        // The specified forces are the ones applied.
        let r1 = (contacts[0].position() - contacts[1].position()).normalize();
        let f1r = -s.fingers[0].force.dot(&r1);
        prop_assert!(close(f1r, load.f1r, load.f1r + s.f1_theta.abs()));
        prop_assert_eq!(s.fingers[2].force, load.f3);
        prop_assert!(close(s.fingers[0].force.dot(&Vector2::new(-r1.y, r1.x)), s.f1_theta, load.f1r + s.f1_theta.abs()));
    }

    #[test]
    fn closed_forms_equal_the_solver((contacts, load) in grasp()) {
        let Ok(polar) = PolarGrasp::new(&contacts, &load) else {
            // Only grasps with finger 2 on the inner side of face 1 have a polar form.
            prop_assert!(contacts[0].normal().dot(&(contacts[1].position() - contacts[0].position())) <= 0.0);
            return Ok(());
        };
        let s = solve_grasp(&contacts, &load).unwrap();
        let scale = s.fingers.iter().map(|f| f.force.norm()).fold(0.0, f32::max);
        prop_assert!(close(polar.f1_theta(), s.f1_theta, scale), "eq 8: {} vs {}", polar.f1_theta(), s.f1_theta);
        let (n1, t1) = polar.finger1_components();
        prop_assert!(close(n1, s.fingers[0].normal, scale) && close(t1, s.fingers[0].tangential, scale),
            "eq 9: ({n1}, {t1}) vs {:?}", s.fingers[0]);
        let (n2, t2) = polar.finger2_components();
        prop_assert!(close(n2, s.fingers[1].normal, scale) && close(t2, s.fingers[1].tangential, scale),
            "eq 10: ({n2}, {t2}) vs {:?}", s.fingers[1]);
        // Eq. 7: finger 3's moment about finger 2.
        let r3 = contacts[2].position() - contacts[1].position();
        let m3 = r3.x * load.f3.y - r3.y * load.f3.x;
        prop_assert!(close(polar.finger3_moment(), m3, scale * r3.norm().max(1e-6)));
    }

    /// Eqs. 10 and 12 on a parallel-edged bar, finger 3 on either face.
    #[test]
    fn closed_forms_on_both_sides_of_the_bar(
        width in 0.005f32..0.05,
        x1 in -0.02f32..0.02,
        x2 in -0.02f32..0.02,
        x3 in -0.04f32..0.04,
        with_finger1: bool,
        f1r in 0.1f32..5.0,
        n3 in 0.0f32..3.0,
        t3 in -3.0f32..3.0,
    ) {
        let side = if with_finger1 { Side::WithFinger1 } else { Side::WithFinger2 };
        let bar = Bar { width, length: 0.1 };
        let contacts = contacts(&bar.grasp(x1, x2, x3, side, 0.5));
        let load = GraspLoad { f1r, f3: force_at(&contacts[2], n3, t3) };
        let polar = PolarGrasp::new(&contacts, &load).unwrap();
        prop_assert!(polar.psi().abs() < 1e-6, "parallel faces oppose directly");
        if side == Side::WithFinger2 && (x3 - x2).abs() > 1e-4 {
            // Eq. 12's case: r_3 lies along finger 2's face.
            prop_assert!((polar.theta3().abs() - core::f32::consts::FRAC_PI_2).abs() < 1e-3);
        }
        let s = solve_grasp(&contacts, &load).unwrap();
        let scale = f1r + n3 + t3.abs() + s.f1_theta.abs();
        let (n2, t2) = polar.finger2_components();
        prop_assert!(close(n2, s.fingers[1].normal, scale) && close(t2, s.fingers[1].tangential, scale));
    }

    /// A force just inside the cone sticks, just outside slips, on either side.
    #[test]
    fn verdicts_on_both_sides_of_the_cone(mu in 0.01f32..2.0, magnitude in 1e-3f32..1e3, plus: bool) {
        let c = Contact::new(Vector2::zeros(), Vector2::new(0.6, 0.8), mu).unwrap();
        let sign = if plus { 1.0 } else { -1.0 };
        let at = |angle: f32| magnitude * (angle.cos() * c.normal() + angle.sin() * c.tangent());
        let edge = mu.atan();
        prop_assert_eq!(c.state(at(sign * (edge - 1e-3))), ContactState::Sticks);
        prop_assert_eq!(c.state(at(sign * (edge + 1e-3))), ContactState::Slips);
        prop_assert_eq!(c.state(at(sign * (core::f32::consts::FRAC_PI_2 + 1e-3))), ContactState::Separates);
    }

    /// The same boundary met through the grasp: on a parallel bar with finger 1
    /// opposite finger 2, finger 3's tangential force T on finger 1's face
    /// gives F1.t = -(x3 N3 / w + T) and F1.n = F1r, so the cone edge is known.
    #[test]
    fn grasp_verdicts_on_both_sides_of_the_cone(
        width in 0.005f32..0.05,
        x3 in -0.04f32..0.04,
        mu in 0.1f32..1.5,
        f1r in 0.1f32..5.0,
        n3 in 0.0f32..3.0,
        plus: bool,
    ) {
        let bar = Bar { width, length: 0.1 };
        let contacts = contacts(&bar.grasp(0.0, 0.0, x3, Side::WithFinger1, mu));
        let sign = if plus { 1.0 } else { -1.0 };
        for (factor, state) in [(0.999, ContactState::Sticks), (1.001, ContactState::Slips)] {
            let t3 = -x3 * n3 / width - sign * mu * f1r * factor;
            let load = GraspLoad { f1r, f3: force_at(&contacts[2], n3, t3) };
            let s = solve_grasp(&contacts, &load).unwrap();
            prop_assert_eq!(s.fingers[0].state, state, "{:?}", s.fingers[0]);
            if state == ContactState::Slips {
                let expected = if plus { SlideDirection::NegativeTangent } else { SlideDirection::PositiveTangent };
                prop_assert_eq!(s.fingers[0].slide, Some(expected));
            }
        }
    }

    /// Figure 2-2: on a parallel-edged bar with finger 1 opposite finger 2 and
    /// equal friction, ramp finger 3's tangential force up from zero: the first
    /// of fingers 1 and 2 to leave its cone is the one on finger 3's face, and
    /// the finger on the other face does not feel the ramp at all.
    #[test]
    fn first_to_slip_is_on_the_side_with_two_fingers(
        width in 0.005f32..0.05,
        x12 in -0.02f32..0.02,
        x3 in -0.04f32..0.04,
        with_finger1: bool,
        mu in 0.1f32..1.2,
        f1r in 0.5f32..5.0,
        n3_fraction in 0.0f32..0.9,
        t_sign: bool,
    ) {
        let side = if with_finger1 { Side::WithFinger1 } else { Side::WithFinger2 };
        let bar = Bar { width, length: 0.1 };
        let contacts = contacts(&bar.grasp(x12, x12, x3, side, mu));
        let n3 = n3_fraction * f1r;
        let start = force_at(&contacts[2], n3, 0.0);
        let s0 = solve_grasp(&contacts, &GraspLoad { f1r, f3: start }).unwrap();
        prop_assume!(s0.fingers[0].state == ContactState::Sticks && s0.fingers[1].state == ContactState::Sticks);
        let t_max = if t_sign { 1.0 } else { -1.0 } * 4.0 * (1.0 + mu) * (f1r + n3) * (1.0 + (x3 - x12).abs() / width);
        let end = force_at(&contacts[2], n3, t_max);
        let mut first = None;
        for sample in f3_sweep(&contacts, f1r, start, end, 2001).unwrap() {
            let s = sample.unwrap().solution;
            let (near, far) = match side {
                Side::WithFinger1 => (0, 1),
                Side::WithFinger2 => (1, 0),
            };
            prop_assert!((s.fingers[far].force - s0.fingers[far].force).norm() <= 1e-4 * (f1r + n3 + t_max.abs()));
            if let Some(f) = [Finger::One, Finger::Two].into_iter().find(|&f| s.finger(f).state != ContactState::Sticks) {
                first = Some(f);
                prop_assert_eq!(f.index(), near);
                break;
            }
        }
        prop_assert!(first.is_some(), "the ramp broke the grasp");
    }

    /// Why Figure 2-2's claim needs finger 1 opposite finger 2: finger 3's
    /// tangential force T on finger 1's face reaches finger 1 as
    /// dF1.t/dT = -cos^2(alpha1) and finger 2 as dF2.t/dT = sin^2(alpha1) (the
    /// faces' tangents are opposed); on finger 2's face it has no moment about
    /// finger 2 and finger 2 takes all of it, dF2.t/dT = -1, for any alpha1.
    #[test]
    fn how_a_tangential_disturbance_divides_between_fingers_1_and_2(
        width in 0.005f32..0.05,
        x1 in -0.02f32..0.02,
        x2 in -0.02f32..0.02,
        x3 in -0.04f32..0.04,
        with_finger1: bool,
        f1r in 0.5f32..5.0,
        n3 in 0.0f32..3.0,
    ) {
        let side = if with_finger1 { Side::WithFinger1 } else { Side::WithFinger2 };
        let bar = Bar { width, length: 0.1 };
        let contacts = contacts(&bar.grasp(x1, x2, x3, side, 0.5));
        let at = |t3: f32| solve_grasp(&contacts, &GraspLoad { f1r, f3: force_at(&contacts[2], n3, t3) }).unwrap();
        let (a, b) = (at(0.0), at(1.0));
        let d1 = b.fingers[0].tangential - a.fingers[0].tangential;
        let d2 = b.fingers[1].tangential - a.fingers[1].tangential;
        let alpha1 = ((x1 - x2) / width).atan();
        let scale = 1e-4 * (1.0 + f1r + n3);
        match side {
            Side::WithFinger1 => {
                prop_assert!((d1 + alpha1.cos().powi(2)).abs() < scale, "{d1}");
                prop_assert!((d2 - alpha1.sin().powi(2)).abs() < scale, "{d2}");
            }
            Side::WithFinger2 => {
                prop_assert!(d1.abs() < scale, "{d1}");
                prop_assert!((d2 + 1.0).abs() < scale, "{d2}");
            }
        }
    }

    /// No input panics or yields NaN: every bit pattern either is refused or
    /// gives finite forces, angles and verdicts.
    #[test]
    fn never_nan_or_panic(values in proptest::array::uniform16(proptest::num::f32::ANY)) {
        let v = values;
        let mut made = Vec::new();
        for i in 0..3 {
            match Contact::new(Vector2::new(v[5 * i], v[5 * i + 1]), Vector2::new(v[5 * i + 2], v[5 * i + 3]), v[5 * i + 4]) {
                Ok(c) => made.push(c),
                Err(e) => prop_assert!(!e.to_string().is_empty()),
            }
        }
        if let Ok(contacts) = <[Contact; 3]>::try_from(made) {
            let load = GraspLoad { f1r: v[15], f3: Vector2::new(v[0], v[1]) };
            match solve_grasp(&contacts, &load) {
                Ok(s) => {
                    for f in s.fingers {
                        prop_assert!(f.force.iter().all(|x| x.is_finite()));
                        prop_assert!(f.normal.is_finite() && f.tangential.is_finite());
                        prop_assert!(f.force_angle.is_finite() && f.friction_angle.is_finite());
                    }
                    prop_assert!(s.f1_theta.is_finite());
                }
                Err(e) => prop_assert!(!e.to_string().is_empty()),
            }
            if let Ok(p) = PolarGrasp::new(&contacts, &load) {
                let (a, b) = p.finger1_components();
                let (c, d) = p.finger2_components();
                prop_assert!(!(a.is_nan() || b.is_nan() || c.is_nan() || d.is_nan() || p.f1_theta().is_nan()));
            }
        }
    }

    /// Valid contacts with tiny to huge coordinates and forces: finite results or an error.
    #[test]
    fn extreme_magnitudes_give_finite_results_or_an_error(
        xs in proptest::array::uniform6(prop_oneof![-1e-3f32..1e-3, -3e38f32..3e38]),
        angles in proptest::array::uniform3(-3.2f32..3.2),
        f1r in prop_oneof![1e-30f32..1e-3, 1.0f32..3e38],
        f3 in proptest::array::uniform2(prop_oneof![-1e-3f32..1e-3, -3e38f32..3e38]),
    ) {
        let c = |i: usize| Contact::new(Vector2::new(xs[2 * i], xs[2 * i + 1]), Vector2::new(angles[i].cos(), angles[i].sin()), 0.5).unwrap();
        let contacts = [c(0), c(1), c(2)];
        let load = GraspLoad { f1r, f3: Vector2::new(f3[0], f3[1]) };
        match solve_grasp(&contacts, &load) {
            Ok(s) => {
                for f in s.fingers {
                    prop_assert!(f.force.iter().all(|x| x.is_finite()) && f.normal.is_finite() && f.tangential.is_finite());
                    prop_assert!(f.force_angle.is_finite());
                }
            }
            Err(e) => prop_assert!(matches!(e, StaticsError::Overflow | StaticsError::FingersCoincide { .. }), "{e:?}"),
        }
    }

    #[test]
    fn contacts_from_any_normal_direction_are_unit(c in contact()) {
        prop_assert!((c.normal().norm() - 1.0).abs() < 1e-6);
        prop_assert!(c.normal().dot(&c.tangent()).abs() < 1e-6);
        prop_assert!((c.normal().x * c.tangent().y - c.normal().y * c.tangent().x - 1.0).abs() < 1e-6);
    }
}

#[test]
fn refuses_degenerate_and_non_finite_inputs() {
    let (contacts, load) = issue_example();
    let n = Vector2::new(0.0, 1.0);
    let p = Vector2::zeros();
    assert_eq!(
        Contact::new(p, Vector2::new(0.0, 0.998), 0.4),
        Err(StaticsError::NormalNotUnit {
            normal: [0.0, 0.998]
        })
    );
    assert!(Contact::new(p, Vector2::new(0.0, 0.9995), 0.4).is_ok());
    assert!(matches!(
        Contact::new(p, Vector2::new(f32::INFINITY, 0.0), 0.4),
        Err(StaticsError::NormalNotFinite { .. })
    ));
    assert!(matches!(
        Contact::new(p, n, f32::NAN),
        Err(StaticsError::FrictionNotFinite { .. })
    ));
    assert_eq!(
        Contact::new(p, n, -0.1),
        Err(StaticsError::FrictionNegative { mu: -0.1 })
    );
    for f1r in [0.0, -1.0, f32::NAN, f32::INFINITY] {
        assert!(matches!(
            solve_grasp(&contacts, &GraspLoad { f1r, ..load }),
            Err(StaticsError::AppliedForceNotPositive { .. })
        ));
    }
    assert!(matches!(
        solve_grasp(
            &contacts,
            &GraspLoad {
                f3: Vector2::new(f32::NAN, 0.0),
                ..load
            }
        ),
        Err(StaticsError::DisturbanceNotFinite { .. })
    ));
    // Fingers 1 and 2 0.9 um apart: refused; 1.1 um apart: solved.
    for (gap, ok) in [(0.9e-6, false), (1.1e-6, true), (0.0, false)] {
        let mut near = contacts;
        near[0] = Contact::new(Vector2::new(0.0, gap), Vector2::new(0.0, -1.0), 0.4).unwrap();
        let r = solve_grasp(&near, &load);
        assert_eq!(r.is_ok(), ok, "{gap}: {r:?}");
        if !ok {
            assert!(matches!(r, Err(StaticsError::FingersCoincide { .. })));
        }
    }
    // Finite but huge: refused as overflow rather than returning inf or NaN.
    let mut far = contacts;
    far[2] = Contact::new(Vector2::new(3e38, 0.0), n, 0.4).unwrap();
    let r = solve_grasp(
        &far,
        &GraspLoad {
            f1r: 1.0,
            f3: Vector2::new(0.0, 3e38),
        },
    );
    assert!(matches!(r, Err(StaticsError::Overflow)), "{r:?}");
}

#[test]
fn error_messages_name_the_field_and_value() {
    let p = Vector2::zeros();
    let e = Contact::new(p, Vector2::new(0.0, 1.0), -0.1).unwrap_err();
    assert_eq!(
        e.to_string(),
        "mu = -0.1: friction coefficient must be >= 0"
    );
    let e = Contact::new(p, Vector2::new(0.0, 0.9), 0.1).unwrap_err();
    assert!(e.to_string().starts_with("normal = [0, 0.9]: "), "{e}");
    let (contacts, load) = issue_example();
    let e = solve_grasp(&contacts, &GraspLoad { f1r: 0.0, ..load }).unwrap_err();
    assert!(e.to_string().starts_with("f1r = 0: "), "{e}");
}
