use super::*;
use nalgebra::{Matrix3x4, Vector3, Vector4};
use proptest::prelude::*;
use std::string::ToString;

#[test]
fn stanford_jpl_null_vector_is_the_patents() {
    let routing = TendonRouting::stanford_jpl(PulleyRadii::default()).unwrap();
    let t0 = routing.null_tensions();
    let expected = Vector4::new(1.0, 6.0 / 5.0, 6.0 / 5.0, 1.0);
    assert!((t0 - expected).amax() < 1e-5, "{t0}");
    assert!(routing.joint_torques(t0).amax() < 1e-7);
    assert_eq!(routing, TendonRouting::default());
}

#[test]
fn patent_equations_hold_for_a_hand_worked_case() {
    let routing = TendonRouting::default();
    let (r1, r2, r3) = (0.006, 0.005, 0.007);
    let t = Vector4::new(2.0, 3.0, 5.0, 7.0);
    let tau = routing.joint_torques(&t);
    let expected = Vector3::new(
        -r1 * 2.0 + r2 * 3.0 + r2 * 5.0 - r1 * 7.0,
        r3 * 2.0 + r2 * 3.0 - r2 * 5.0 - r3 * 7.0,
        r2 * (3.0 - 5.0),
    );
    assert!((tau - expected).amax() < 1e-7);
}

#[test]
fn zero_torque_is_pure_pretension() {
    let finger = FingerTendons::default();
    let t = finger.tensions(&Vector3::zeros()).unwrap();
    // min_n = 1 N times t0.
    assert!((t - Vector4::new(1.0, 1.2, 1.2, 1.0)).amax() < 1e-5, "{t}");
}

#[test]
fn distal_torque_worked_by_hand() {
    // tau3 = 0.01 N m alone, worked by hand. tau3 = R2 (T2 - T3) gives
    // T2 - T3 = 2 N; tau2 = 0 gives T1 - T4 = -R2 (T2 - T3) / R3 = -10/7 N,
    // so T1 is the slackest and sits at 1 N: T4 = 1 + 10/7; tau1 = 0 gives
    // T2 + T3 = R1 (T1 + T4) / R2 = 1.2 (2 + 10/7).
    let finger = FingerTendons::default();
    let t = finger.tensions(&Vector3::new(0.0, 0.0, 0.01)).unwrap();
    let t4 = 1.0 + 10.0 / 7.0;
    let sum23 = 1.2 * (1.0 + t4);
    let expected = Vector4::new(1.0, (sum23 + 2.0) / 2.0, (sum23 - 2.0) / 2.0, t4);
    assert!((t - expected).amax() < 1e-5, "{t} vs {expected}");
}

#[test]
fn beyond_the_maximum_is_refused() {
    let finger = FingerTendons::default();
    // 0.5 N m at joint 3 needs T2 - T3 = 100 N > 60 N.
    let err = finger.tensions(&Vector3::new(0.0, 0.0, 0.5)).unwrap_err();
    match err {
        TendonError::TensionAboveMax {
            tendon,
            tension_n,
            max_n,
        } => {
            assert_eq!(tendon, 1);
            assert!(tension_n > 100.0);
            assert_eq!(max_n, 60.0);
        }
        other => panic!("{other:?}"),
    }
    assert!(err.to_string().contains("tension[1]"));
    // Just inside: T2 = 59 N, T3 = 1 N.
    assert!(
        finger
            .tensions(&Vector3::new(0.0, 0.0, 0.005 * 58.0))
            .is_ok()
    );
}

#[test]
fn bad_inputs_are_errors() {
    let finger = FingerTendons::default();
    assert!(matches!(
        finger.tensions(&Vector3::new(0.0, f32::NAN, 0.0)),
        Err(TendonError::Torque { joint: 1, .. })
    ));
    assert!(matches!(
        finger.tensions(&Vector3::new(0.0, f32::INFINITY, 0.0)),
        Err(TendonError::Torque { joint: 1, .. })
    ));
    let bad = FingerTendons {
        limits: TensionLimits {
            min_n: 5.0,
            max_n: 5.0,
        },
        ..finger
    };
    assert!(matches!(
        bad.tensions(&Vector3::zeros()),
        Err(TendonError::Limits { name: "max_n", .. })
    ));
    let bad = FingerTendons {
        limits: TensionLimits {
            min_n: -1.0,
            max_n: 5.0,
        },
        ..finger
    };
    assert!(matches!(
        bad.tensions(&Vector3::zeros()),
        Err(TendonError::Limits { name: "min_n", .. })
    ));
    let radii = PulleyRadii {
        r2_m: 0.0,
        ..PulleyRadii::default()
    };
    assert_eq!(
        TendonRouting::stanford_jpl(radii),
        Err(TendonError::Radius {
            name: "r2",
            value_m: 0.0
        })
    );
    // Tendon 4 drives nothing: its pretension is free but the others cannot
    // be pretensioned.
    #[rustfmt::skip]
    let not_taut = Matrix3x4::new(
        0.005, 0.0, 0.0, 0.0,
        0.0, 0.005, 0.0, 0.0,
        0.0, 0.0, 0.005, 0.0,
    );
    assert!(matches!(
        TendonRouting::new(not_taut),
        Err(TendonError::RoutingNotTaut { .. })
    ));
    // Rank 2: joint 3 is never driven.
    #[rustfmt::skip]
    let singular = Matrix3x4::new(
        -0.006, 0.005, 0.005, -0.006,
        0.007, 0.005, -0.005, -0.007,
        0.0, 0.0, 0.0, 0.0,
    );
    assert!(matches!(
        TendonRouting::new(singular),
        Err(TendonError::RoutingSingular { .. })
    ));
    assert!(matches!(
        TendonRouting::new(Matrix3x4::from_element(f32::NAN)),
        Err(TendonError::RoutingEntry {
            joint: 0,
            tendon: 0,
            ..
        })
    ));
}

proptest! {
    #[test]
    fn tensions_reach_the_torques_within_limits(
        tau in prop::array::uniform3(-0.25f32..0.25),
        min_n in 0.0f32..5.0,
        r in prop::array::uniform3(0.003f32..0.012),
    ) {
        let radii = PulleyRadii { r1_m: r[0], r2_m: r[1], r3_m: r[2] };
        let routing = TendonRouting::stanford_jpl(radii).unwrap();
        let finger = FingerTendons { routing, limits: TensionLimits { min_n, max_n: 1e4 } };
        let tau = Vector3::from(tau);
        let t = finger.tensions(&tau).unwrap();
        prop_assert!(t.iter().all(|&x| x >= min_n), "{}", t);
        prop_assert!((routing.joint_torques(&t) - tau).amax() < 1e-6);
        // The least tensions: one tendon sits at the minimum.
        prop_assert!((t.min() - min_n).abs() < 1e-3 * (1.0 + t.amax()));
    }

    /// The refusal is exact: tensions within [min, max] exist iff accepted.
    #[test]
    fn refusal_only_when_no_tensions_fit(
        tau in prop::array::uniform3(-0.5f32..0.5),
        max_n in 2.0f32..80.0,
    ) {
        let limits = TensionLimits { min_n: 1.0, max_n };
        let finger = FingerTendons { limits, ..FingerTendons::default() };
        let tau = Vector3::from(tau);
        let unbounded = FingerTendons {
            limits: TensionLimits { min_n: 1.0, max_n: f32::MAX },
            ..finger
        };
        let least = unbounded.tensions(&tau).unwrap();
        match finger.tensions(&tau) {
            Ok(t) => prop_assert!(t.amax() <= max_n),
            Err(TendonError::TensionAboveMax { tension_n, .. }) => {
                prop_assert!(tension_n > max_n);
                prop_assert!(least.amax() > max_n);
            }
            Err(other) => prop_assert!(false, "{:?}", other),
        }
    }
}

#[test]
fn pd_servo_feedforward_and_signs() {
    let mut servo = TensionServo::new(TensionPdGains::default()).unwrap();
    let g = *servo.gains();
    let desired = Vector4::new(10.0, 10.0, 10.0, 10.0);
    // On target: the command is the feedforward r_c T_d.
    let u = servo.step(&desired, &desired, 0.01).unwrap();
    assert!((u - desired * g.capstan_radius_m).amax() < 1e-7);
    // Tendon 0 slack by 1 N: more pull, by r_c (kp e + kd de/dt).
    let measured = Vector4::new(9.0, 10.0, 10.0, 10.0);
    let u = servo.step(&desired, &measured, 0.01).unwrap();
    let expected = g.capstan_radius_m * (10.0 + g.kp * 1.0 + g.kd_s * 1.0 / 0.01);
    assert!((u[0] - expected).abs() < 1e-6, "{u}");
    assert!((u[1] - 0.06).abs() < 1e-7);
    // A huge error is clamped to the motor's limit.
    let u = servo
        .step(&Vector4::from_element(1e4), &Vector4::zeros(), 0.01)
        .unwrap();
    assert!(u.iter().all(|&x| x == g.max_motor_torque_nm));
    // Bad input leaves the state alone.
    let before = servo;
    assert!(matches!(
        servo.step(&desired, &Vector4::new(0.0, 0.0, f32::NAN, 0.0), 0.01),
        Err(TendonError::ServoInput {
            name: "measured_n",
            tendon: 2,
            ..
        })
    ));
    assert!(matches!(
        servo.step(&desired, &desired, 0.0),
        Err(TendonError::ServoInput { name: "dt_s", .. })
    ));
    assert_eq!(servo, before);
    assert!(TensionServo::new(TensionPdGains { kp: -1.0, ..g }).is_err());
    assert!(
        TensionServo::new(TensionPdGains {
            capstan_radius_m: 0.0,
            ..g
        })
        .is_err()
    );
}

#[test]
fn high_gain_shrinks_the_stiction_error() {
    // A quasi-static motor with Coulomb stiction s (in newtons at the
    // tendon): the tension lags the commanded pull by s. With gain kp the
    // steady error is s / (1 + kp): the reason the paper sets it high.
    let stiction_n = 2.0;
    let steady_error = |kp: f32| {
        let gains = TensionPdGains {
            kp,
            kd_s: 0.0,
            ..TensionPdGains::default()
        };
        let mut servo = TensionServo::new(gains).unwrap();
        let desired = Vector4::from_element(10.0);
        let mut tension = Vector4::from_element(10.0);
        for _ in 0..400 {
            let u = servo.step(&desired, &tension, 0.01).unwrap();
            let pull = u / gains.capstan_radius_m;
            // Relax a tenth of the way to the stiction-limited tension.
            tension += (pull.add_scalar(-stiction_n) - tension) * 0.1;
        }
        desired[0] - tension[0]
    };
    assert!((steady_error(0.0) - stiction_n).abs() < 1e-3);
    assert!((steady_error(4.0) - stiction_n / 5.0).abs() < 1e-3);
}

proptest! {
    /// Any torques and tensions, huge and non-finite ones included: an
    /// error, or tensions within the limits and commands within the motor
    /// limit. Never a NaN, never a panic; an error leaves the servo as it was.
    #[test]
    fn any_input_gives_an_error_or_bounded_output(
        tau in prop::array::uniform3(twirl_core::proptest_strategies::wild_f32()),
        desired in prop::array::uniform4(twirl_core::proptest_strategies::wild_f32()),
        measured in prop::array::uniform4(twirl_core::proptest_strategies::wild_f32()),
        dts in prop::array::uniform2(twirl_core::proptest_strategies::wild_f32()),
        kd_s in prop_oneof![Just(0.0f32), 0.0f32..1.0],
    ) {
        let finger = FingerTendons::default();
        if let Ok(t) = finger.tensions(&Vector3::from(tau)) {
            prop_assert!(t.iter().all(|&x| x >= finger.limits.min_n && x <= finger.limits.max_n));
        }
        let gains = TensionPdGains { kd_s, ..TensionPdGains::default() };
        let mut servo = TensionServo::new(gains).unwrap();
        let (desired, measured) = (Vector4::from(desired), Vector4::from(measured));
        for dt in dts {
            let before = servo;
            match servo.step(&desired, &measured, dt) {
                Ok(command) => prop_assert!(
                    command.iter().all(|c| c.abs() <= gains.max_motor_torque_nm),
                    "{command}"
                ),
                Err(e) => {
                    prop_assert_eq!(servo, before);
                    prop_assert!(!e.to_string().is_empty());
                }
            }
        }
    }
}

#[test]
fn an_overflowing_command_is_an_error_not_a_nan() {
    // The tension error overflows to +inf and kd = 0: inf * 0 has no sign.
    let gains = TensionPdGains {
        kd_s: 0.0,
        ..TensionPdGains::default()
    };
    let mut servo = TensionServo::new(gains).unwrap();
    let desired = Vector4::repeat(f32::MAX);
    let measured = Vector4::repeat(-f32::MAX);
    servo.step(&desired, &measured, 0.01).unwrap_or_default();
    let before = servo;
    assert_eq!(
        servo.step(&desired, &measured, 0.01),
        Err(TendonError::ServoOverflow { tendon: 0 })
    );
    assert_eq!(servo, before);
}
