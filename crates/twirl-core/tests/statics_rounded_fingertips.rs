//! Figure 2-3's rotation with fingertips of radius r_f
//! (`SlipRotationModel::rounded`) and the solver with F1r along a given line
//! (`solve_grasp_along`).

mod statics_support;

use nalgebra::{Rotation2, Vector2};
use proptest::prelude::*;
use statics_support::{Bar, Side, contacts, force_at, residuals};
use twirl_core::statics::{
    ContactState, FaceContact, Finger, GraspLoad, MIN_PUSH_COSINE, SlipRotationError,
    SlipRotationModel, StaticsError, solve_grasp, solve_grasp_along,
};

/// A bar grasp whose finger 1 slips at the start with point contacts.
fn slipping_case(
    width: f32,
    x: [f32; 3],
    side: Side,
    mu: f32,
    f1r: f32,
    f3: (f32, f32),
) -> Option<([FaceContact; 3], GraspLoad)> {
    let bar = Bar {
        width,
        length: 0.08,
    };
    let grasp = bar.grasp(x[0], x[1], x[2], side, mu);
    let c3 = *grasp[2].contact();
    let load = GraspLoad {
        f1r,
        f3: force_at(&c3, f3.0, f3.1),
    };
    let start = solve_grasp(&contacts(&grasp), &load).ok()?;
    (start.finger(Finger::One).state == ContactState::Slips
        && start.finger(Finger::Two).state == ContactState::Sticks)
        .then_some((grasp, load))
}

/// Finger 1 12 mm behind finger 2 across a 40 mm bar, finger 3 on finger
/// 2's face, mu 0.5.
fn offset_grasp() -> ([FaceContact; 3], GraspLoad) {
    let bar = Bar {
        width: 0.04,
        length: 0.08,
    };
    let grasp = bar.grasp(-0.012, 0.0, 0.02, Side::WithFinger2, 0.5);
    let load = GraspLoad {
        f1r: 1.0,
        f3: Vector2::new(0.0, 1.0),
    };
    (grasp, load)
}

#[test]
fn the_centre_line_is_shallower_than_the_contacts_line() {
    // Finger 1 12 mm behind finger 2 across a 40 mm bar, 5 mm fingertips:
    // the contacts' line leans atan(12/40), the centres' atan(12/50).
    let (grasp, load) = offset_grasp();
    let point = SlipRotationModel::new(&grasp, &load).unwrap();
    let rounded = SlipRotationModel::rounded(&grasp, &load, 0.005).unwrap();
    assert!((point.r_o() - 0.04).abs() < 1e-7);
    assert!((rounded.r_o() - 0.05).abs() < 1e-7, "W + 2 r_f");
    assert!((point.alpha1().abs() - (0.012f32 / 0.04).atan()).abs() < 1e-6);
    assert!((rounded.alpha1().abs() - (0.012f32 / 0.05).atan()).abs() < 1e-6);
    assert_eq!(point.alpha1().signum(), rounded.alpha1().signum());
    assert!((rounded.pivot() - Vector2::new(0.0, -0.005)).norm() < 1e-7);
}

#[test]
fn refuses_a_fingertip_radius_that_is_not_a_length() {
    let (grasp, load) = offset_grasp();
    for r_f in [-1e-3, f32::NAN, f32::INFINITY] {
        let e = SlipRotationModel::rounded(&grasp, &load, r_f).unwrap_err();
        assert!(
            matches!(e, SlipRotationError::FingertipRadiusInvalid { .. }),
            "{e:?}"
        );
        assert!(e.to_string().starts_with("fingertip radius = "), "{e}");
    }
}

#[test]
fn refuses_a_push_line_that_cannot_balance_the_moment() {
    let bar = Bar {
        width: 0.04,
        length: 0.08,
    };
    let c = contacts(&bar.grasp(0.0, 0.0, 0.02, Side::WithFinger1, 0.5));
    let load = GraspLoad {
        f1r: 1.0,
        f3: Vector2::new(0.0, -0.5),
    };
    // Finger 2 lies straight below finger 1: a push along the face (cosine
    // 0 with that line), a zero vector or NaN is refused; a push just inside
    // the least cosine is solved.
    for push in [
        Vector2::new(1.0, 0.0),
        Vector2::zeros(),
        Vector2::new(f32::NAN, -1.0),
    ] {
        let e = solve_grasp_along(&c, &load, push).unwrap_err();
        assert!(matches!(e, StaticsError::PushLineInvalid { .. }), "{e:?}");
        assert!(e.to_string().starts_with("push = ["), "{e}");
    }
    let edge = 1.01 * MIN_PUSH_COSINE;
    let ok = Vector2::new((1.0 - edge * edge).sqrt(), -edge);
    assert!(solve_grasp_along(&c, &load, ok).is_ok());
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, max_global_rejects: 100_000, ..ProptestConfig::default() })]

    /// Any push within 60 degrees of the line toward finger 2: the three
    /// forces balance, and F1 has F1r along the push.
    #[test]
    fn a_push_along_any_line_balances(
        width in 0.01f32..0.05,
        x1 in -0.02f32..0.02,
        x3 in -0.035f32..0.035,
        lean in -1.0f32..1.0,
        f1r in 0.3f32..3.0,
        n3 in 0.1f32..3.0,
        t3 in -1.0f32..1.0,
    ) {
        let bar = Bar { width, length: 0.08 };
        let c = contacts(&bar.grasp(x1, 0.0, x3, Side::WithFinger1, 0.5));
        let load = GraspLoad { f1r, f3: force_at(&c[2], n3, 0.5 * t3 * n3) };
        let toward = (c[1].position() - c[0].position()).normalize();
        let push = Rotation2::new(lean) * toward;
        let s = solve_grasp_along(&c, &load, push).unwrap();
        let (force, moment) = residuals(&c, &s, c[1].position());
        prop_assert!(force < 1e-5 && moment < 1e-5, "{force} {moment}");
        prop_assert!((s.fingers[0].force.dot(&push) - f1r).abs() < 1e-4 * f1r);
    }

    /// At r_f = 0 the rounded model is the paper's.
    #[test]
    fn zero_radius_is_the_papers_model(
        width in 0.01f32..0.04,
        x1 in -0.02f32..0.02,
        x3 in -0.035f32..0.035,
        with_finger1: bool,
        mu in 0.2f32..1.0,
        f1r in 0.3f32..3.0,
        n3 in 0.1f32..3.0,
        t3_fraction in -0.95f32..0.95,
    ) {
        let side = if with_finger1 { Side::WithFinger1 } else { Side::WithFinger2 };
        let case = slipping_case(width, [x1, 0.0, x3], side, mu, f1r, (n3, t3_fraction * mu * n3));
        prop_assume!(case.is_some());
        let (grasp, load) = case.unwrap();
        let point = SlipRotationModel::new(&grasp, &load).unwrap().predict();
        let rounded = SlipRotationModel::rounded(&grasp, &load, 0.0).unwrap().predict();
        match (point, rounded) {
            (Ok(a), Ok(b)) => {
                prop_assert!((a.beta - b.beta).abs() < 1e-5, "{} {}", a.beta, b.beta);
                prop_assert_eq!(b.slide, b.slip_distance);
            }
            (a, b) => prop_assert_eq!(
                core::mem::discriminant(&a.unwrap_err()),
                core::mem::discriminant(&b.unwrap_err())
            ),
        }
    }

    /// With rounded fingertips the rotation stops with every force in its
    /// cone and finger 1 on its cone's edge, its fingertip's centre on the
    /// world line through the pivot's centre, its contact on its face, F1r
    /// along that line, and eq 13 (with the rounded r_o, alpha1) the
    /// contact's move; the slide is that less the roll r_f beta.
    #[test]
    fn a_rounded_rotation_ends_in_every_cone_on_the_centre_line(
        width in 0.015f32..0.05,
        x1 in -0.02f32..0.02,
        x3 in -0.035f32..0.035,
        with_finger1: bool,
        mu in 0.2f32..1.0,
        f1r in 0.3f32..3.0,
        n3 in 0.1f32..3.0,
        t3_fraction in -0.95f32..0.95,
        r_f in 0.0005f32..0.008,
    ) {
        let side = if with_finger1 { Side::WithFinger1 } else { Side::WithFinger2 };
        let bar = Bar { width, length: 0.08 };
        let grasp = bar.grasp(x1, 0.0, x3, side, mu);
        let c3 = *grasp[2].contact();
        let load = GraspLoad { f1r, f3: force_at(&c3, n3, t3_fraction * mu * n3) };
        let model = SlipRotationModel::rounded(&grasp, &load, r_f).unwrap();
        let start = model.at(0.0).unwrap().solution;
        prop_assume!(start.finger(Finger::One).state == ContactState::Slips);
        prop_assume!(start.finger(Finger::Two).state == ContactState::Sticks);
        prop_assume!(start.finger(Finger::Three).state == ContactState::Sticks);
        let end = model.predict();
        prop_assume!(end.is_ok());
        let end = end.unwrap();
        let s = &end.solution;
        prop_assert!(s.in_equilibrium(), "{s:?}");
        let f1 = s.finger(Finger::One);
        let edge = (f1.tangential.abs() - mu * f1.normal) / f1.force.norm();
        prop_assert!(edge.abs() < 1e-4, "finger 1 {edge} from its cone edge");
        prop_assert_eq!(end.beta > 0.0, start.finger(Finger::One).tangential > 0.0);
        let c1 = grasp[0].contact();
        prop_assert!(grasp[0].face().distance_to(end.finger1_contact) < 1e-6);
        // Back in the world: the object turned by beta about the pivot centre.
        let pivot = model.pivot();
        let centre_now = end.finger1_contact - r_f * c1.normal();
        let centre_start = c1.position() - r_f * c1.normal();
        let world = Rotation2::new(end.beta) * (centre_now - pivot);
        prop_assert!((world.normalize() - (centre_start - pivot).normalize()).norm() < 1e-4);
        let push = Rotation2::new(-end.beta) * (pivot - centre_start).normalize();
        prop_assert!((f1.force.dot(&push) - f1r).abs() < 1e-4 * f1r);
        let mut now = contacts(&grasp);
        now[0] = c1.moved_to(end.finger1_contact).unwrap();
        let (force, moment) = residuals(&now, s, pivot);
        prop_assert!(force < 1e-5 && moment < 1e-5, "{force} {moment}");
        let moved = (end.finger1_contact - c1.position()).dot(&c1.tangent());
        let eq13 = model.r_o() * (model.alpha1().tan() - (model.alpha1() - end.beta).tan());
        prop_assert!((moved - eq13).abs() < 1e-4 * model.r_o() + 1e-7, "{moved} vs {eq13}");
        prop_assert!((end.slide - (end.slip_distance - r_f * end.beta)).abs() < 1e-9);
    }
}
