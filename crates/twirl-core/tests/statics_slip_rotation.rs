//! Rotation with slip (eq 13, Figure 2-3), faces and the figure sweeps.

mod statics_support;

use nalgebra::Vector2;
use proptest::prelude::*;
use statics_support::{Bar, Side, contacts, force_at};
use twirl_core::statics::{
    ContactState, Face, FaceContact, Finger, GraspLoad, RotatedGrasp, SlipRotationError,
    SlipRotationModel, StaticsError, f3_sweep, predict_slip_rotation, rotation_sweep, solve_grasp,
};

/// A grasp of a bar `width` across and `length` long, finger 3 on finger
/// 1's face (fingers at `x` = [x1, x2, x3], m), and its load.
fn bar_case(
    width: f32,
    length: f32,
    x: [f32; 3],
    mu: f32,
    f1r: f32,
    f3: [f32; 2],
) -> ([FaceContact; 3], GraspLoad) {
    let grasp = Bar { width, length }.grasp(x[0], x[1], x[2], Side::WithFinger1, mu);
    let load = GraspLoad {
        f1r,
        f3: Vector2::from(f3),
    };
    (grasp, load)
}

/// The issue's example grasp on a bar 10 cm long: finger 1 slips at the start.
fn issue_example() -> ([FaceContact; 3], GraspLoad) {
    bar_case(0.025, 0.1, [0.0, 0.0, 0.03], 0.4, 2.0, [0.2, -0.8])
}

/// What every successful prediction must satisfy.
fn check_prediction(
    model: &SlipRotationModel,
    grasp: &[FaceContact; 3],
    end: &RotatedGrasp,
) -> Result<(), TestCaseError> {
    let s = &end.solution;
    prop_assert!(s.in_equilibrium(), "{s:?}");
    // Finger 1 stops on its cone's edge: it slipped until then.
    let f1 = s.finger(Finger::One);
    let edge = (f1.tangential.abs() - grasp[0].contact().mu() * f1.normal) / f1.force.norm();
    prop_assert!(edge.abs() < 1e-4, "finger 1 {edge} from its cone edge");
    // It is the first such rotation.
    let start = model.at(0.0).unwrap().solution;
    prop_assert_eq!(start.finger(Finger::One).state, ContactState::Slips);
    for sample in rotation_sweep(model, end.beta * (1.0 - 1e-3), 64) {
        prop_assert!(!sample.unwrap().solution.in_equilibrium());
    }
    // The rotation runs the way finger 1 slides: beta has the sign of F1.t.
    prop_assert_eq!(end.beta > 0.0, start.finger(Finger::One).tangential > 0.0);
    // Eq. 13 is the contact's displacement along face 1 on the object.
    let c1 = grasp[0].contact();
    let moved = (end.finger1_contact - c1.position()).dot(&c1.tangent());
    let r_o = model.r_o();
    let eq13 = r_o * (model.alpha1().tan() - (model.alpha1() - end.beta).tan());
    prop_assert!((end.slip_distance - eq13).abs() < 1e-5 * r_o + 1e-7);
    prop_assert!(
        (moved - eq13).abs() < 1e-4 * r_o + 1e-7,
        "{moved} vs {eq13}"
    );
    // Finger 1 is still on its face and still on the world line it pushes along.
    prop_assert!(grasp[0].face().distance_to(end.finger1_contact) < 1e-6);
    let pivot = grasp[1].contact().position();
    let world = nalgebra::Rotation2::new(end.beta) * (end.finger1_contact - pivot);
    let start_line = c1.position() - pivot;
    prop_assert!((world.normalize() - start_line.normalize()).norm() < 1e-4);
    Ok(())
}

#[test]
fn issue_example_turns_clockwise_until_finger_1_holds() {
    let (grasp, load) = issue_example();
    let model = SlipRotationModel::new(&grasp, &load).unwrap();
    let end = model.predict().unwrap();
    check_prediction(&model, &grasp, &end).unwrap();
    // F1.t = -1.16 N pushes the finger along -x: clockwise about finger 2,
    // and finger 1 stops between 5 and 10 degrees (worked by hand from eq 9).
    assert!(end.beta < 0.0);
    assert!(
        (5.0..10.0).contains(&-end.beta.to_degrees()),
        "{}",
        end.beta.to_degrees()
    );
    assert!(end.slip_distance < 0.0);
    // Finger 3's force angle is carried with the object: unchanged.
    let start = model.at(0.0).unwrap().solution;
    assert_eq!(
        end.solution.finger(Finger::Three).force_angle,
        start.finger(Finger::Three).force_angle
    );
}

/// With finger 3's force through finger 2 (no moment about it, F1theta = 0)
/// finger 1's force lies along its line, and the printed eq 13 holds as
/// written: it stops at the friction angle, `ds = r_o (tan alpha1 - tan alpha1'')`.
#[test]
fn printed_eq_13_when_finger_3_has_no_moment_about_finger_2() {
    let bar = Bar {
        width: 0.02,
        length: 0.1,
    };
    let grasp = bar.grasp(0.008, 0.0, -0.004, Side::WithFinger1, 0.3);
    let r3 = grasp[2].contact().position() - grasp[1].contact().position();
    let load = GraspLoad {
        f1r: 1.0,
        f3: -2.0 * r3.normalize(),
    };
    let model = SlipRotationModel::new(&grasp, &load).unwrap();
    let end = model.predict().unwrap();
    check_prediction(&model, &grasp, &end).unwrap();
    let f1 = end.solution.finger(Finger::One);
    let phi = 0.3f32.atan();
    assert!(end.solution.f1_theta.abs() < 1e-5);
    assert!((f1.force_angle.abs() - phi).abs() < 1e-4);
    assert!((f1.force_angle - (model.alpha1() - end.beta)).abs() < 1e-4);
    assert!((end.beta - (model.alpha1() + phi)).abs() < 1e-4);
    let printed = model.r_o() * (model.alpha1().tan() - f1.force_angle.tan());
    assert!((end.slip_distance - printed).abs() < 1e-6);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, max_global_rejects: 100_000, ..ProptestConfig::default() })]

    /// Random bar grasps whose finger 1 slips: either the prediction ends with
    /// every force in its cone, or its error is borne out by the geometry.
    #[test]
    fn prediction_ends_inside_every_cone_or_says_why(
        width in 0.01f32..0.04,
        x2 in -0.01f32..0.01,
        tilt in -0.6f32..0.6,
        x3 in -0.035f32..0.035,
        with_finger1: bool,
        mu in 0.2f32..1.0,
        f1r in 0.3f32..3.0,
        n3 in 0.1f32..3.0,
        t3_fraction in -0.95f32..0.95,
    ) {
        let side = if with_finger1 { Side::WithFinger1 } else { Side::WithFinger2 };
        let bar = Bar { width, length: 0.08 };
        let grasp = bar.grasp(x2 + width * tilt.tan(), x2, x3, side, mu);
        let c3 = *grasp[2].contact();
        let load = GraspLoad { f1r, f3: force_at(&c3, n3, t3_fraction * mu * n3) };
        let start = solve_grasp(&contacts(&grasp), &load).unwrap();
        prop_assume!(start.finger(Finger::One).state == ContactState::Slips);
        prop_assume!(start.finger(Finger::Two).state == ContactState::Sticks);
        let model = SlipRotationModel::new(&grasp, &load).unwrap();
        let outcome = model.predict();
        match outcome {
            Ok(end) => check_prediction(&model, &grasp, &end)?,
            Err(SlipRotationError::FaceExhausted { beta }) => {
                let (lo, hi) = model.beta_limits();
                prop_assert!(beta == lo || beta == hi);
                for sample in rotation_sweep(&model, beta, 64) {
                    prop_assert!(!sample.unwrap().solution.in_equilibrium());
                }
                let beyond = model.at(beta * 1.01);
                prop_assert!(matches!(beyond, Err(SlipRotationError::FaceExhausted { .. })), "{:?}", beyond);
            }
            Err(SlipRotationError::FingerBreaksDuringRotation { finger, beta, state }) => {
                prop_assert_eq!(model.at(beta).unwrap().solution.finger(finger).state, state);
                for sample in rotation_sweep(&model, beta, 32) {
                    prop_assert!(!sample.unwrap().solution.in_equilibrium());
                }
            }
            Err(e) => prop_assert!(false, "unexpected {e:?}"),
        }
    }

    /// Figure 2-3's sweep starts at the grasp itself and follows eq 5.
    #[test]
    fn rotation_sweep_starts_at_the_grasp(beta_end in -0.3f32..0.3, samples in 0usize..20) {
        let (grasp, load) = issue_example();
        let model = SlipRotationModel::new(&grasp, &load).unwrap();
        let sweep: Vec<_> = rotation_sweep(&model, beta_end, samples).collect();
        prop_assert_eq!(sweep.len(), samples);
        if let Some(Ok(first)) = sweep.first() {
            prop_assert_eq!(first.solution, solve_grasp(&contacts(&grasp), &load).unwrap());
        }
        for r in sweep.iter().flatten() {
            let r1 = r.finger1_contact - grasp[1].contact().position();
            let alpha = model.alpha1() - r.beta;
            prop_assert!((r1.norm() - model.r_o() / alpha.cos()).abs() < 1e-6, "eq 5");
        }
    }
}

#[test]
fn refuses_grasps_outside_the_model() {
    let (grasp, load) = issue_example();
    // Finger 1 sticks: nothing to predict.
    let calm = GraspLoad {
        f3: Vector2::new(0.0, -0.3),
        ..load
    };
    assert!(matches!(
        predict_slip_rotation(&grasp, &calm),
        Err(SlipRotationError::Finger1DoesNotSlip {
            state: ContactState::Sticks
        })
    ));
    // Finger 3 slips: its fixed force would not be carried by the object.
    let wild = GraspLoad {
        f3: Vector2::new(1.0, -0.8),
        ..load
    };
    assert!(matches!(
        predict_slip_rotation(&grasp, &wild),
        Err(SlipRotationError::FingerBreaksAtStart {
            finger: Finger::Three,
            ..
        })
    ));
    // A face 8 mm long runs out after 4 mm of slide; this grasp needs about 7.6.
    let (grasp_short, pushy) = bar_case(0.025, 0.008, [0.0, 0.0, 0.003], 0.4, 0.5, [0.3, -1.0]);
    let err = predict_slip_rotation(&grasp_short, &pushy).unwrap_err();
    assert!(
        matches!(err, SlipRotationError::FaceExhausted { beta } if beta < 0.0),
        "{err:?}"
    );
    assert!(err.to_string().starts_with("beta = "), "{err}");
    // Bad inputs are errors, not NaN.
    for f1r in [0.0, f32::NAN] {
        assert!(matches!(
            predict_slip_rotation(&grasp, &GraspLoad { f1r, ..load }),
            Err(SlipRotationError::Statics(
                StaticsError::AppliedForceNotPositive { .. }
            ))
        ));
    }
    let model = SlipRotationModel::new(&grasp, &load).unwrap();
    for beta in [f32::NAN, f32::INFINITY, 2.0] {
        assert!(matches!(
            model.at(beta),
            Err(SlipRotationError::FaceExhausted { .. })
        ));
    }
    // Finger 2 behind face 1's line.
    let face = Face::new(Vector2::new(-0.05, 0.0), Vector2::new(0.05, 0.0)).unwrap();
    let upside = [
        face.contact(Vector2::new(0.0, 0.0), 0.4, 1e-6).unwrap(),
        Face::new(Vector2::new(0.05, -0.02), Vector2::new(-0.05, -0.02))
            .unwrap()
            .contact(Vector2::new(0.0, -0.02), 0.4, 1e-6)
            .unwrap(),
        grasp[2],
    ];
    assert!(matches!(
        SlipRotationModel::new(&upside, &load),
        Err(SlipRotationError::Statics(
            StaticsError::PivotNotOpposite { .. }
        ))
    ));
}

#[test]
fn contacts_find_their_face_on_a_hexagon() {
    // 4 cm across flats, counterclockwise.
    let apothem = 0.02f32;
    let circum = apothem / (30f32.to_radians()).cos();
    let hexagon: Vec<_> = (0..6)
        .map(|i| {
            let a = (30.0 + 60.0 * i as f32).to_radians();
            Vector2::new(circum * a.cos(), circum * a.sin())
        })
        .collect();
    for i in 0..6 {
        let a = (60.0 * i as f32).to_radians();
        let mid = apothem * Vector2::new(a.cos(), a.sin());
        let c = FaceContact::on_polygon(&hexagon, mid * 1.0001, 0.5, 1e-5).unwrap();
        assert!(
            (c.contact().normal() + mid / apothem).norm() < 1e-5,
            "inward"
        );
        assert!((c.contact().position() - mid).norm() < 1e-6);
        assert!((c.face().length() - 2.0 * circum * 30f32.to_radians().sin()).abs() < 1e-6);
    }
    let far = FaceContact::on_polygon(&hexagon, Vector2::new(0.0, 0.0), 0.5, 1e-4);
    assert!(matches!(far, Err(StaticsError::ContactOffFace { .. })));
    let clockwise: Vec<_> = hexagon.iter().rev().copied().collect();
    assert!(matches!(
        FaceContact::on_polygon(&clockwise, hexagon[0], 0.5, 1e-4),
        Err(StaticsError::PolygonInvalid { .. })
    ));
    assert!(matches!(
        FaceContact::on_polygon(&hexagon[..2], hexagon[0], 0.5, 1e-4),
        Err(StaticsError::PolygonInvalid { .. })
    ));
    assert!(matches!(
        Face::new(Vector2::zeros(), Vector2::new(1e-7, 0.0)),
        Err(StaticsError::FaceTooShort { .. })
    ));
}

#[test]
fn f3_sweep_spans_its_ends() {
    let (grasp, load) = issue_example();
    let contacts = contacts(&grasp);
    let samples: Vec<_> = f3_sweep(&contacts, load.f1r, Vector2::zeros(), load.f3, 5)
        .unwrap()
        .map(Result::unwrap)
        .collect();
    assert_eq!(samples.len(), 5);
    assert_eq!(samples[0].f3, Vector2::zeros());
    assert_eq!(samples[4].f3, load.f3);
    assert_eq!(samples[4].solution, solve_grasp(&contacts, &load).unwrap());
    // Finger 1's force angle grows in magnitude with the disturbance (Figure 2-2).
    let angles: Vec<f32> = samples
        .iter()
        .map(|s| s.solution.finger(Finger::One).force_angle.abs())
        .collect();
    assert!(angles.windows(2).all(|w| w[1] > w[0]), "{angles:?}");
    assert!(matches!(
        f3_sweep(
            &contacts,
            load.f1r,
            Vector2::zeros(),
            Vector2::new(f32::NAN, 0.0),
            3
        ),
        Err(StaticsError::DisturbanceNotFinite { .. })
    ));
}
