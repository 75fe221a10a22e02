use super::*;
use core::f32::consts::FRAC_PI_2;
use nalgebra::{Rotation3, Vector3};
use proptest::prelude::*;
use std::format;
use std::string::ToString;
use twirl_core::finger::{FingerGeometry, HandGeometry, PlanarDimensions, StanfordJplHandLayout};
use twirl_core::proptest_strategies::wild_f32;
use twirl_core::spherical::{
    SphericalCoords, SphericalFrame, SphericalSetpoint, spherical_force, spherical_to_cartesian,
};

/// Three planar fingers (60, 60, 25 mm links, all axes z) pointing along
/// world +x at zero angles, bases well apart.
fn planar_hand() -> HandGeometry {
    let base = |x: f32, y: f32| {
        FingerGeometry::planar(
            Vector3::new(x, y, 0.0),
            Rotation3::identity(),
            &PlanarDimensions::default(),
        )
        .unwrap()
    };
    HandGeometry {
        fingers: [base(0.0, 0.0), base(0.0, 0.3), base(0.3, 0.3)],
    }
}

fn servo(hand: HandGeometry) -> ForceServo {
    ForceServo::new(hand, ServoConfig { max_force_n: 100.0 }).unwrap()
}

fn setpoint(
    r_o: f32,
    theta_o: f32,
    bias: [f32; 3],
    stiffness: [f32; 3],
    damping: f32,
) -> SphericalSetpoint {
    SphericalSetpoint {
        r_o,
        theta_o,
        phi_o: FRAC_PI_2,
        bias: Vector3::from(bias),
        stiffness: Vector3::from(stiffness),
        damping,
    }
}

/// A set point that asks for nothing (fingers 1 and 2 in single-finger
/// tests): no bias, no stiffness.
fn idle() -> FingerSetpoint {
    FingerSetpoint::new(
        Origin::World(Vector3::new(1.0, 1.0, 0.0)),
        setpoint(0.0, 0.0, [0.0; 3], [0.0; 3], 0.0),
    )
}

#[test]
fn torques_match_the_equations_worked_by_hand() {
    // Finger 0 straight along +x: tip (0.145, 0, 0); J's columns are
    // z x (tip - joint i): (0, 0.145, 0), (0, 0.085, 0), (0, 0.025, 0).
    // Origin 5 cm further along x: r = (0.05, 0, 0), theta = 0, phi = 90 deg.
    // r_o = 0.04 m -> dr = 0.01 m; theta_o = 0.1 -> dtheta = -0.1.
    // Eq 16: F_r = 0.5 + 100 * 0.01 = 1.5 N; F_theta = 100 * 0.05 * (-0.1) = -0.5 N.
    // Eq 18 at theta = 0, phi = 90 deg: e_r = x, e_theta = y. Eq 19: with
    // q' = (1, 0, 0) the tip moves at (0, 0.145, 0) m/s, damping 2 N s/m
    // takes 0.29 N off F_y: F = (1.5, -0.79, 0). Eq 20: tau = J^T F.
    let servo = servo(planar_hand());
    let sp = FingerSetpoint::new(
        Origin::World(Vector3::new(0.195, 0.0, 0.0)),
        setpoint(0.04, 0.1, [0.5, 0.0, 0.0], [100.0, 100.0, 0.0], 2.0),
    );
    let mut input = HandInput::new([[0.0; 3]; 3], [[0.0; 3]; 3]);
    input.joint_velocities[0] = [1.0, 0.0, 0.0];
    let out = servo.tick(&input, &[sp, idle(), idle()]).unwrap();
    let f = out.fingers[0].force;
    assert!((f - Vector3::new(1.5, -0.79, 0.0)).amax() < 1e-5, "{f}");
    let expected = Vector3::new(0.145, 0.085, 0.025) * -0.79;
    assert!(
        (out.fingers[0].torques - expected).amax() < 1e-6,
        "{}",
        out.fingers[0].torques
    );
    assert!((out.fingers[0].spherical.error - Vector3::new(0.01, -0.005, 0.0)).amax() < 1e-6);
}

#[test]
fn origin_on_another_fingertip_is_resolved_every_tick() {
    let servo = servo(planar_hand());
    let sp = FingerSetpoint::new(
        Origin::Fingertip(1),
        setpoint(0.1, 2.0, [1.0, 0.2, 0.0], [50.0, 80.0, 0.0], 0.0),
    );
    for q1 in [-FRAC_PI_2, -1.2, -0.4] {
        let mut input = HandInput::new([[0.0; 3]; 3], [[0.0; 3]; 3]);
        input.joint_angles[1] = [q1, 0.3, -0.2];
        let pose = servo.sense(&input).unwrap();
        let out = servo.forces(&pose, None, &[sp, idle(), idle()]).unwrap();
        let other = pose.kinematics[1].tip;
        assert_eq!(out.fingers[0].origin, other);
        let direct = spherical_force(
            &pose.kinematics[0].tip,
            &Vector3::zeros(),
            &SphericalFrame::at(other),
            &sp.spherical,
        )
        .unwrap();
        assert!((out.fingers[0].force - direct.force).amax() < 1e-6);
        let tau = pose.kinematics[0].jacobian.transpose() * direct.force;
        assert!((out.fingers[0].torques - tau).amax() < 1e-6);
    }
}

/// Eq 20's J^T turns each spherical stiffness axis into a restoring joint
/// torque: moving the tip a little along that axis (through J^-1) gives
/// torques doing negative work on the move.
fn restoring_case(q_noise: [f32; 9], origin_dir: Vector3<f32>, axis: usize) {
    let layout = StanfordJplHandLayout::default();
    let servo = servo(layout.hand().unwrap());
    let mut q = layout.nominal_joint_angles();
    for (i, n) in q_noise.iter().enumerate() {
        q[i / 3][i % 3] += n;
    }
    let input = HandInput::new(q, [[0.0; 3]; 3]);
    let pose = servo.sense(&input).unwrap();
    let finger = axis % 3;
    let k = pose.kinematics[finger];
    let Some(j_inv) = k.jacobian.try_inverse() else {
        return;
    };
    if k.jacobian.determinant().abs() < 1e-6 {
        return;
    }
    // Target: the tip itself, about an origin 4 cm away.
    let origin = k.tip + origin_dir.normalize() * 0.04;
    let coords = SphericalCoords::from_displacement(&(origin - k.tip), 0.0).unwrap();
    if coords.sin_phi() < 0.2 {
        return;
    }
    let sp_axis = axis / 3 % 3;
    let mut stiffness = [0.0; 3];
    stiffness[sp_axis] = 300.0;
    let sp = FingerSetpoint::new(
        Origin::World(origin),
        SphericalSetpoint {
            r_o: coords.r(),
            theta_o: coords.theta(),
            phi_o: coords.phi(),
            bias: Vector3::zeros(),
            stiffness: Vector3::from(stiffness),
            damping: 0.0,
        },
    );
    let mut setpoints = [idle(); 3];
    setpoints[finger] = sp;
    let e_axis = spherical_to_cartesian(&coords).column(sp_axis).into_owned();
    for sign in [1.0f32, -1.0] {
        let dq = j_inv * (e_axis * (sign * 1e-3));
        let mut moved = q;
        for j in 0..3 {
            moved[finger][j] += dq[j];
        }
        let out = servo
            .tick(&HandInput::new(moved, [[0.0; 3]; 3]), &setpoints)
            .unwrap();
        let work = out.fingers[finger].torques.dot(&dq);
        assert!(
            work < 0.0,
            "axis {sp_axis} finger {finger} sign {sign}: tau . dq = {work}"
        );
        // About k * 1 mm against the move.
        let along = out.fingers[finger].force.dot(&e_axis) * sign;
        assert!((along + 0.3).abs() < 0.03, "force along the move {along}");
    }
}

proptest! {
    #[test]
    fn every_stiffness_axis_restores_at_the_torque_level(
        q_noise in prop::array::uniform9(-0.2f32..0.2),
        dir in prop::array::uniform3(-1.0f32..1.0),
        axis in 0usize..9,
    ) {
        let dir = Vector3::from(dir);
        prop_assume!(dir.norm() > 0.2);
        restoring_case(q_noise, dir, axis);
    }
}

#[test]
fn each_axis_restores_at_the_nominal_posture() {
    for axis in 0..9 {
        restoring_case([0.0; 9], Vector3::new(0.3, 0.8, 0.1), axis);
    }
}

#[test]
fn force_limit_scales_the_force_down() {
    let servo = ForceServo::new(planar_hand(), ServoConfig::default()).unwrap();
    let sp = FingerSetpoint::new(
        Origin::World(Vector3::new(0.195, 0.0, 0.0)),
        setpoint(0.0, 0.3, [0.0; 3], [1e4, 1e4, 0.0], 0.0),
    );
    let out = servo
        .tick(
            &HandInput::new([[0.0; 3]; 3], [[0.0; 3]; 3]),
            &[sp, idle(), idle()],
        )
        .unwrap();
    let f = out.fingers[0];
    assert!((f.force.norm() - 5.0).abs() < 1e-4);
    assert!((f.force.normalize() - f.spherical.force.normalize()).norm() < 1e-5);
}

#[test]
fn damping_relative_to_a_moving_origin() {
    // Fingers 0 and 1 both turning at 1 rad/s about joint 1: finger 0's
    // origin on finger 1 moves with it along y.
    let servo = servo(planar_hand());
    let mut sp = FingerSetpoint::new(
        Origin::Fingertip(1),
        setpoint(0.1, 0.0, [0.0; 3], [0.0; 3], 3.0),
    );
    let mut input = HandInput::new([[0.0; 3]; 3], [[0.0; 3]; 3]);
    input.joint_velocities = [[1.0, 0.0, 0.0]; 3];
    let world = servo.tick(&input, &[sp, idle(), idle()]).unwrap().fingers[0].force;
    // Both tips move at (0, 0.145, 0): damping against the world velocity.
    assert!(
        (world - Vector3::new(0.0, -0.435, 0.0)).amax() < 1e-5,
        "{world}"
    );
    sp.damping_reference = DampingReference::Origin;
    let relative = servo.tick(&input, &[sp, idle(), idle()]).unwrap().fingers[0].force;
    assert!(relative.amax() < 1e-6, "{relative}");
}

#[test]
fn distal_hold_adds_a_moment_through_the_joint_axes() {
    // Distal link along +x, hold toward +y with 0.1 N m/rad: M = 0.1 (x X y)
    // = 0.1 z, and W^T M = 0.1 on every (z) joint. No force asked.
    let servo = servo(planar_hand());
    let mut sp = idle();
    sp.distal = Some(DistalHold {
        direction: Vector3::y(),
        stiffness_nm_per_rad: 0.1,
        damping_nms_per_rad: 0.0,
    });
    let out = servo
        .tick(
            &HandInput::new([[0.0; 3]; 3], [[0.0; 3]; 3]),
            &[sp, idle(), idle()],
        )
        .unwrap();
    assert!((out.fingers[0].torques - Vector3::new(0.1, 0.1, 0.1)).amax() < 1e-6);
    sp.distal = Some(DistalHold {
        direction: Vector3::y(),
        stiffness_nm_per_rad: -1.0,
        damping_nms_per_rad: 0.0,
    });
    let err = servo
        .tick(
            &HandInput::new([[0.0; 3]; 3], [[0.0; 3]; 3]),
            &[sp, idle(), idle()],
        )
        .unwrap_err();
    assert_eq!(err.finger, 0);
    assert!(matches!(
        err.kind,
        ServoErrorKind::Input {
            field: "distal.stiffness_nm_per_rad",
            ..
        }
    ));
}

#[test]
fn bad_input_is_an_error_naming_the_finger() {
    let servo = servo(planar_hand());
    let input = HandInput::new([[0.0; 3]; 3], [[0.0; 3]; 3]);
    let own = FingerSetpoint::new(
        Origin::Fingertip(2),
        setpoint(0.1, 0.0, [1.0, 0.0, 0.0], [0.0; 3], 0.0),
    );
    let err = servo.tick(&input, &[idle(), idle(), own]).unwrap_err();
    assert_eq!(
        err,
        ServoError {
            finger: 2,
            kind: ServoErrorKind::OriginFinger { index: 2 }
        }
    );
    assert!(
        err.to_string()
            .starts_with("fingers[2]: origin = Fingertip(2)")
    );
    let far = FingerSetpoint {
        origin: Origin::Fingertip(7),
        ..own
    };
    assert!(servo.tick(&input, &[idle(), far, idle()]).is_err());
    let object = FingerSetpoint {
        origin: Origin::ObjectCentre,
        ..own
    };
    let err = servo.tick(&input, &[object, idle(), idle()]).unwrap_err();
    assert_eq!(err.kind, ServoErrorKind::NoObjectEstimate);
    let mut nan = input;
    nan.joint_angles[1][2] = f32::NAN;
    assert_eq!(servo.tick(&nan, &[idle(); 3]).unwrap_err().finger, 1);
    let mut nan = input;
    nan.joint_velocities[2][0] = f32::INFINITY;
    let err = servo.tick(&nan, &[idle(); 3]).unwrap_err();
    assert_eq!(err.finger, 2);
    let bad = FingerSetpoint::new(
        Origin::World(Vector3::new(f32::NAN, 0.0, 0.0)),
        own.spherical,
    );
    assert!(servo.tick(&input, &[bad, idle(), idle()]).is_err());
    // The fingertip on its own origin: the spherical maths refuses.
    let on_tip = FingerSetpoint::new(Origin::World(Vector3::new(0.145, 0.0, 0.0)), own.spherical);
    assert!(matches!(
        servo
            .tick(&input, &[on_tip, idle(), idle()])
            .unwrap_err()
            .kind,
        ServoErrorKind::Spherical(_)
    ));
    assert!(ForceServo::new(planar_hand(), ServoConfig { max_force_n: 0.0 }).is_err());
    assert!(
        ForceServo::new(
            planar_hand(),
            ServoConfig {
                max_force_n: f32::NAN
            }
        )
        .is_err()
    );
}

#[test]
fn object_centre_origin_uses_the_estimate() {
    let servo = servo(planar_hand());
    let mut input = HandInput::new([[0.0; 3]; 3], [[0.0; 3]; 3]);
    input.object = Some(ObjectEstimate {
        pose: nalgebra::Isometry3::translation(0.195, 0.0, 0.0),
        velocity: Vector3::zeros(),
    });
    let sp = FingerSetpoint::new(
        Origin::ObjectCentre,
        setpoint(0.05, 0.0, [1.0, 0.0, 0.0], [0.0; 3], 0.0),
    );
    let out = servo.tick(&input, &[sp, idle(), idle()]).unwrap();
    assert!((out.fingers[0].force - Vector3::x()).amax() < 1e-6);
}

#[test]
fn cartesian_target_and_bias_invert_the_set_point() {
    // A set point built from a point about an origin gives that point back,
    // in a turned frame too.
    let origin = Vector3::new(0.01, -0.02, 0.005);
    let point = Vector3::new(0.04, 0.01, -0.01);
    let orientation = Rotation3::from_axis_angle(&Vector3::y_axis(), 0.7);
    let r = orientation * (origin - point);
    let c = SphericalCoords::from_displacement(&r, 0.0).unwrap();
    let mut sp = FingerSetpoint::new(
        Origin::World(origin),
        SphericalSetpoint {
            r_o: c.r(),
            theta_o: c.theta(),
            phi_o: c.phi(),
            bias: Vector3::new(1.0, 0.0, 0.0),
            stiffness: Vector3::zeros(),
            damping: 0.0,
        },
    );
    sp.orientation = orientation;
    assert!((sp.cartesian_target(&origin).unwrap() - point).norm() < 1e-6);
    // A radial bias points from the target to the origin.
    let b = sp.cartesian_bias().unwrap();
    assert!((b - (origin - point).normalize()).norm() < 1e-5);
}

proptest! {
    /// Any joint angles, velocities and set point numbers, NaN, infinite
    /// and huge ones included: an error naming a finger, or finite torques
    /// and forces within the limit. Never a panic.
    #[test]
    fn any_input_gives_an_error_or_finite_torques(
        q in prop::array::uniform9(wild_f32()),
        qd in prop::array::uniform9(wild_f32()),
        fields in prop::array::uniform12(wild_f32()),
        origin in prop_oneof![
            prop::array::uniform3(wild_f32()).prop_map(|p| Origin::World(p.into())),
            (0usize..4).prop_map(Origin::Fingertip),
        ],
        damping_reference in prop_oneof![Just(DampingReference::World), Just(DampingReference::Origin)],
    ) {
        let servo = ForceServo::new(StanfordJplHandLayout::default().hand().unwrap(), ServoConfig::default()).unwrap();
        let nominal = StanfordJplHandLayout::default().nominal_joint_angles();
        // Half the time near the nominal posture, so that whole ticks succeed.
        let angles = core::array::from_fn(|f| core::array::from_fn(|j| {
            let v = q[3 * f + j];
            if fields[11] > 0.0 { nominal[f][j] + v.clamp(-0.2, 0.2) } else { v }
        }));
        let velocities = core::array::from_fn(|f| core::array::from_fn(|j| qd[3 * f + j]));
        let input = HandInput::new(angles, velocities);
        let [r_o, theta_o, phi_o, b0, b1, b2, k0, k1, k2, damping, hold, _] = fields;
        let sp = FingerSetpoint {
            damping_reference,
            distal: (hold > 1.0).then_some(DistalHold {
                direction: Vector3::new(b0, b1, b2),
                stiffness_nm_per_rad: k0,
                damping_nms_per_rad: damping,
            }),
            ..FingerSetpoint::new(origin, SphericalSetpoint {
                r_o, theta_o, phi_o,
                bias: Vector3::new(b0, b1, b2),
                stiffness: Vector3::new(k0, k1, k2),
                damping,
            })
        };
        let setpoints = [sp, FingerSetpoint { origin: Origin::World(Vector3::zeros()), ..sp }, sp];
        match servo.tick(&input, &setpoints) {
            Ok(out) => {
                for f in out.fingers {
                    prop_assert!(f.torques.iter().chain(&f.force).all(|v| v.is_finite()), "{f:?}");
                    prop_assert!(f.force.norm() <= servo.config().max_force_n * (1.0 + 1e-5));
                }
            }
            Err(e) => {
                prop_assert!(e.finger < 3);
                prop_assert!(!e.to_string().is_empty());
            }
        }
    }
}

#[test]
fn the_force_limit_holds_for_forces_whose_square_overflows() {
    // 1e30 N of bias: F_s is finite, |F_s|^2 is not.
    let servo = ForceServo::new(planar_hand(), ServoConfig::default()).unwrap();
    let sp = FingerSetpoint::new(
        Origin::World(Vector3::new(0.195, 0.0, 0.0)),
        setpoint(0.05, 0.0, [1e30, 1e30, 0.0], [0.0; 3], 0.0),
    );
    let input = HandInput::new([[0.0; 3]; 3], [[0.0; 3]; 3]);
    let f = servo.tick(&input, &[sp, idle(), idle()]).unwrap().fingers[0];
    assert!((f.force.norm() - 5.0).abs() < 1e-5, "{}", f.force);
    let direction = (f.spherical.force / f.spherical.force.amax()).normalize();
    assert!((f.force.normalize() - direction).norm() < 1e-6);
}

/// The fast tick's result for `setpoints`, checked first as a caller would.
fn fast(
    servo: &ForceServo,
    input: &HandInput,
    setpoints: &[FingerSetpoint; 3],
) -> Result<[[f32; 3]; 3], ServoError> {
    let checked = CheckedSetpoints::new(setpoints)?;
    let mut torques = [[f32::NAN; 3]; 3];
    servo.tick_torques(input, &checked, &mut torques)?;
    Ok(torques)
}

/// A set point of a servo's size about any of the three kinds of origin,
/// in a turned frame or not, with or without a distal hold.
fn servo_setpoint() -> impl Strategy<Value = FingerSetpoint> {
    use twirl_core::proptest_strategies::{rotation3, spherical_setpoint, unit_vector3};
    (
        spherical_setpoint(),
        prop_oneof![
            prop::array::uniform3(-0.1f32..0.1).prop_map(|p| Origin::World(p.into())),
            (0usize..3).prop_map(Origin::Fingertip),
            Just(Origin::ObjectCentre),
        ],
        prop_oneof![Just(None), rotation3().prop_map(Some)],
        prop_oneof![
            Just(DampingReference::World),
            Just(DampingReference::Origin)
        ],
        prop_oneof![
            Just(None),
            (unit_vector3(), 0.0f32..0.1, 0.0f32..0.01).prop_map(|(direction, k, b)| Some(
                DistalHold {
                    direction,
                    stiffness_nm_per_rad: k,
                    damping_nms_per_rad: b,
                }
            )),
        ],
    )
        .prop_map(
            |(spherical, origin, orientation, damping_reference, distal)| FingerSetpoint {
                origin,
                orientation: orientation.unwrap_or_else(Rotation3::identity),
                spherical,
                damping_reference,
                distal,
            },
        )
}

proptest! {
    /// The fast tick gives the checked tick's torques on every hand layout
    /// it has a closed form for: to rounding, relative to the 5 N limit's
    /// torque scale; and the same error where the checked tick errs.
    #[test]
    fn fast_tick_is_the_tick(
        layout in 0usize..3,
        dq in prop::array::uniform9(-0.3f32..0.3),
        qd in prop::array::uniform9(-2.0f32..2.0),
        setpoints in prop::array::uniform3(servo_setpoint()),
        object in prop::array::uniform6(-0.05f32..0.05),
    ) {
        let (hand, nominal) = match layout {
            0 => (HandGeometry::default(), StanfordJplHandLayout::default().nominal_joint_angles()),
            1 => (
                twirl_core::finger::AxialHandLayout::default().hand().unwrap(),
                twirl_core::finger::AxialHandLayout::default().nominal_joint_angles(),
            ),
            _ => (planar_hand(), [[0.3, -0.4, 0.2]; 3]),
        };
        let servo = ForceServo::new(hand, ServoConfig::default()).unwrap();
        let mut input = HandInput::new(
            core::array::from_fn(|f| core::array::from_fn(|j| nominal[f][j] + dq[3 * f + j])),
            core::array::from_fn(|f| core::array::from_fn(|j| qd[3 * f + j])),
        );
        input.object = Some(ObjectEstimate {
            pose: nalgebra::Isometry3::translation(object[0], object[1], object[2]),
            velocity: Vector3::new(object[3], object[4], object[5]),
        });
        let slow = servo.tick(&input, &setpoints).map(|o| o.torques());
        match (fast(&servo, &input, &setpoints), slow) {
            (Ok(a), Ok(b)) => {
                for (a, b) in a.iter().zip(&b) {
                    prop_assert!((Vector3::from(*a) - b).amax() < 2e-5, "{a:?} vs {b}");
                }
            }
            (a, b) => prop_assert_eq!(a.map(|_| ()), b.map(|_| ())),
        }
    }

    /// Any input at all, NaN, infinite and huge numbers included: the fast
    /// tick errs exactly where the checked tick does, with its error, and
    /// otherwise gives finite torques.
    #[test]
    fn fast_tick_errs_as_the_tick(
        q in prop::array::uniform9(wild_f32()),
        qd in prop::array::uniform9(wild_f32()),
        fields in prop::array::uniform12(wild_f32()),
        origin in prop_oneof![
            prop::array::uniform3(wild_f32()).prop_map(|p| Origin::World(p.into())),
            (0usize..4).prop_map(Origin::Fingertip),
            Just(Origin::ObjectCentre),
        ],
    ) {
        let servo = ForceServo::new(HandGeometry::default(), ServoConfig::default()).unwrap();
        let nominal = StanfordJplHandLayout::default().nominal_joint_angles();
        let angles = core::array::from_fn(|f| core::array::from_fn(|j| {
            let v = q[3 * f + j];
            if fields[11] > 0.0 { nominal[f][j] + v.clamp(-0.2, 0.2) } else { v }
        }));
        let velocities = core::array::from_fn(|f| core::array::from_fn(|j| qd[3 * f + j]));
        let input = HandInput::new(angles, velocities);
        let [r_o, theta_o, phi_o, b0, b1, b2, k0, k1, k2, damping, hold, _] = fields;
        let sp = FingerSetpoint {
            distal: (hold > 1.0).then_some(DistalHold {
                direction: Vector3::new(b0, b1, b2),
                stiffness_nm_per_rad: k0,
                damping_nms_per_rad: damping,
            }),
            ..FingerSetpoint::new(origin, SphericalSetpoint {
                r_o, theta_o, phi_o,
                bias: Vector3::new(b0, b1, b2),
                stiffness: Vector3::new(k0, k1, k2),
                damping,
            })
        };
        let setpoints = [sp, FingerSetpoint { origin: Origin::World(Vector3::zeros()), ..sp }, sp];
        let slow = servo.tick(&input, &setpoints);
        let quick = fast(&servo, &input, &setpoints);
        match (&quick, &slow) {
            (Ok(t), Ok(_)) => prop_assert!(t.iter().flatten().all(|v| v.is_finite())),
            (Err(_), Err(_)) if CheckedSetpoints::new(&setpoints).is_err() => {
                // Refused where it entered, before the sensors: the tick
                // refuses these set points with good sensors too.
                let still = HandInput::new(nominal, [[0.0; 3]; 3]);
                prop_assert!(servo.tick(&still, &setpoints).is_err());
            }
            _ => prop_assert_eq!(format!("{:?}", quick.map(|_| ())), format!("{:?}", slow.map(|_| ()))),
        }
    }
}

#[test]
fn bad_sensor_values_and_set_points_are_the_ticks_errors() {
    let servo = servo(planar_hand());
    let input = HandInput::new([[0.0; 3]; 3], [[0.0; 3]; 3]);
    let own = FingerSetpoint::new(
        Origin::Fingertip(2),
        setpoint(0.1, 0.0, [1.0, 0.0, 0.0], [0.0; 3], 0.0),
    );
    let err = CheckedSetpoints::new(&[idle(), idle(), own]).unwrap_err();
    assert_eq!(err, servo.tick(&input, &[idle(), idle(), own]).unwrap_err());
    let mut negative = idle();
    negative.spherical.stiffness.y = -1.0;
    let err = CheckedSetpoints::new(&[idle(), negative, idle()]).unwrap_err();
    assert_eq!(
        err.to_string(),
        "fingers[1]: stiffness.theta must be >= 0, got -1"
    );
    // -0.0 is a gain of zero: the cheap pass doubts it, the exact check
    // takes it.
    let mut zero = idle();
    zero.spherical.stiffness.x = -0.0;
    assert!(CheckedSetpoints::new(&[zero, idle(), idle()]).is_ok());
    let mut turned = idle();
    turned.orientation =
        Rotation3::from_matrix_unchecked(nalgebra::Matrix3::from_element(f32::NAN));
    let err = CheckedSetpoints::new(&[idle(), idle(), turned]).unwrap_err();
    assert_eq!(
        err.to_string(),
        "fingers[2]: orientation must be finite, got NaN"
    );
    let checked_idle = [idle(); 3];
    let checked = CheckedSetpoints::new(&checked_idle).unwrap();
    let mut torques = [[7.0; 3]; 3];
    for (f, j, bad) in [
        (1, 2, f32::NAN),
        (2, 0, f32::INFINITY),
        (0, 1, f32::NEG_INFINITY),
    ] {
        let mut nan = input;
        nan.joint_velocities[f][j] = bad;
        let err = servo
            .tick_torques(&nan, &checked, &mut torques)
            .unwrap_err();
        let slow = servo.tick(&nan, &checked_idle).unwrap_err();
        // Debug, so that a NaN value compares equal.
        assert_eq!(format!("{err:?}"), format!("{slow:?}"));
        assert!(err.to_string().contains("joint_velocities"), "{err}");
        let mut nan = input;
        nan.joint_angles[f][j] = bad;
        let fast = servo.tick_torques(&nan, &checked, &mut torques);
        let slow = servo.tick(&nan, &checked_idle);
        assert_eq!(
            format!("{:?}", fast.map(|_| ())),
            format!("{:?}", slow.map(|_| ()))
        );
    }
    // A finite angle beyond the bounded sine's range is no error: the
    // checked tick takes it.
    let mut far = input;
    far.joint_angles[0][1] = 1e30;
    let mut t = torques;
    servo.tick_torques(&far, &checked, &mut t).unwrap();
    let slow = servo.tick(&far, &checked_idle).unwrap().torques();
    assert_eq!(t, slow.map(|v| [v.x, v.y, v.z]));
    // Nothing written on an error.
    assert_eq!(torques, [[7.0; 3]; 3]);
}

/// Eqs 20-22: at a sensed contact on the cylindrical fingertip, the
/// servo's torques make the fingertip exert the commanded force there
/// (J'^T F inverted through J'^T gives F back), while the assumed contact's
/// J^T F exerts a different force at the same true contact (eq 21's error);
/// a finger without a sensed contact keeps eq 20.
#[test]
fn a_force_at_the_sensed_contact_is_the_commanded_one() {
    let layout = StanfordJplHandLayout::default();
    let hand = layout.hand().unwrap();
    let servo = servo(hand);
    let input = HandInput::new(layout.nominal_joint_angles(), [[0.0; 3]; 3]);
    let pose = servo.sense(&input).unwrap();
    let k = pose.kinematics[0];
    let finger = hand.fingers[0];
    // 8 mm short of the nominal l_f, 40 degrees round from the pad.
    let truth = twirl_core::contact::ContactLocation::on_fingertip(
        &finger,
        finger.contact_length() - 0.008,
        40f32.to_radians(),
    );
    let at = k.contact(&truth).unwrap();
    let origin = k.tip + Vector3::new(0.0, 0.03, 0.01);
    let coords = SphericalCoords::from_displacement(&(origin - k.tip), 0.0).unwrap();
    let push = SphericalSetpoint {
        r_o: coords.r(),
        theta_o: coords.theta(),
        phi_o: coords.phi(),
        bias: Vector3::new(1.0, 0.2, -0.1),
        stiffness: Vector3::zeros(),
        damping: 0.0,
    };
    let setpoints = [FingerSetpoint::new(Origin::World(origin), push); 3];
    let assumed = servo.forces(&pose, None, &setpoints).unwrap();
    let sensed = servo
        .forces_at_contacts(&pose, None, &setpoints, &[Some(at.point), None, None])
        .unwrap();
    let commanded = sensed.fingers[0].force;
    assert_eq!(commanded, assumed.fingers[0].force, "the law is unchanged");
    let exerted = |tau: &Vector3<f32>| at.jacobian.transpose().try_inverse().unwrap() * tau;
    let error = |tau| (exerted(tau) - commanded).norm();
    assert!(error(&sensed.fingers[0].torques) < 1e-4);
    assert!(error(&assumed.fingers[0].torques) > 0.05);
    assert_eq!(sensed.fingers[1..], assumed.fingers[1..]);
    let nan = Vector3::new(f32::NAN, 0.0, 0.0);
    assert!(
        servo
            .forces_at_contacts(&pose, None, &setpoints, &[None, Some(nan), None])
            .is_err()
    );
}
