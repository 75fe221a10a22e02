//! The spherical force maths (eqs 14-19): signs, frames, degenerate input.

use core::f32::consts::{FRAC_PI_2, PI};

use nalgebra::{Rotation3, Vector3};
use proptest::prelude::*;
use twirl_core::proptest_strategies::{
    rotation3, spherical_frame, spherical_setpoint, vector3, wild_f32,
};
use twirl_core::spherical::{
    MIN_RADIUS_M, SphericalCoords, SphericalError, SphericalFrame, SphericalSetpoint,
    cartesian_force, displacement, spherical_error, spherical_force, spherical_to_cartesian,
    stiffness_force,
};

/// The world position where the fingertip meets its set point.
fn target(frame: &SphericalFrame, sp: &SphericalSetpoint) -> Vector3<f32> {
    let r = SphericalCoords::from_angles(sp.r_o, sp.theta_o, sp.phi_o).unwrap();
    frame.origin - frame.to_world(&r.displacement())
}

fn force(p: &Vector3<f32>, frame: &SphericalFrame, sp: &SphericalSetpoint) -> Vector3<f32> {
    spherical_force(p, &Vector3::zeros(), frame, sp)
        .unwrap()
        .force
}

proptest! {
    /// Move the fingertip a little along each spherical axis from its set
    /// point, with only that axis's stiffness on: the force opposes the
    /// move, k times its length. (No bias here: a bias turns with the axes,
    /// which is geometry, not stiffness.)
    #[test]
    fn every_stiffness_axis_restores(frame in spherical_frame(), mut sp in spherical_setpoint(), e in 1e-3f32..1e-2) {
        sp.phi_o = sp.phi_o.clamp(0.2, PI - 0.2);
        sp.bias = Vector3::zeros();
        let p0 = target(&frame, &sp);
        let axes = spherical_to_cartesian(&SphericalCoords::from_angles(sp.r_o, sp.theta_o, sp.phi_o).unwrap());
        let eps = e * sp.r_o * libm::sinf(sp.phi_o);
        for i in 0..3 {
            let k = sp.stiffness[i];
            let one_axis = SphericalSetpoint { stiffness: Vector3::ith(i, k), ..sp };
            let u = frame.to_world(&axes.column(i).into_owned());
            let along = force(&(p0 + u * eps), &frame, &one_axis).dot(&u);
            prop_assert!(along < 0.0, "axis {} did not restore: {}", i, along);
            prop_assert!((along + k * eps).abs() < 0.02 * k * eps + 2e-7 * k,
                "axis {}: {} vs -k eps = {}", i, along, -k * eps);
        }
        // All three together still restore along each axis.
        for i in 0..3 {
            let u = frame.to_world(&axes.column(i).into_owned());
            prop_assert!(force(&(p0 + u * eps), &frame, &sp).dot(&u) < 0.0);
        }
    }

    /// At the set point the force is the bias, along the frame's axes.
    #[test]
    fn at_the_set_point_only_the_bias_acts(frame in spherical_frame(), mut sp in spherical_setpoint()) {
        sp.phi_o = sp.phi_o.clamp(0.01, PI - 0.01);
        let axes = spherical_to_cartesian(&SphericalCoords::from_angles(sp.r_o, sp.theta_o, sp.phi_o).unwrap());
        let f = force(&target(&frame, &sp), &frame, &sp);
        prop_assert!((f - frame.to_world(&(axes * sp.bias))).norm() < 1e-3);
    }

    /// A positive radial bias alone pushes the fingertip straight at the origin.
    #[test]
    fn positive_radial_bias_points_toward_the_origin(
        frame in spherical_frame(), tip in vector3(-0.2..0.2), b in 0.01f32..10.0, sp in spherical_setpoint(),
    ) {
        let to_origin = frame.origin - tip;
        prop_assume!(to_origin.norm() > 1e-3);
        let sp = SphericalSetpoint { bias: Vector3::new(b, 0.0, 0.0), stiffness: Vector3::zeros(), damping: 0.0, ..sp };
        let f = force(&tip, &frame, &sp);
        prop_assert!((f - to_origin.normalize() * b).norm() < 1e-5 * b);
    }

    #[test]
    fn k_s_is_orthonormal_and_left_handed(r in vector3(-1.0..1.0)) {
        prop_assume!(r.norm() > 1e-3);
        let k = spherical_to_cartesian(&SphericalCoords::from_displacement(&r, 0.0).unwrap());
        prop_assert!((k.transpose() * k - nalgebra::Matrix3::identity()).abs().max() < 1e-6);
        prop_assert!((k.determinant() + 1.0).abs() < 1e-5);
    }

    /// K_s's columns are the directions of increasing r-direction, theta
    /// and phi: check against finite differences of the unit vector.
    #[test]
    fn k_s_columns_follow_the_angles(theta in -PI..PI, phi in 0.2f32..(PI - 0.2)) {
        let h = 1e-3;
        let at = |t, p| SphericalCoords::from_angles(1.0, t, p).unwrap().direction();
        let k = spherical_to_cartesian(&SphericalCoords::from_angles(1.0, theta, phi).unwrap());
        let d_theta = (at(theta + h, phi) - at(theta - h, phi)) / (2.0 * h * libm::sinf(phi));
        let d_phi = (at(theta, phi + h) - at(theta, phi - h)) / (2.0 * h);
        prop_assert!((k.column(0) - at(theta, phi)).norm() < 1e-6);
        prop_assert!((k.column(1) - d_theta).norm() < 1e-3);
        prop_assert!((k.column(2) - d_phi).norm() < 1e-3);
    }

    #[test]
    fn coordinates_round_trip(r in vector3(-1.0..1.0), theta_at_pole in -10.0f32..10.0) {
        prop_assume!(r.norm() > 1e-3);
        let c = SphericalCoords::from_displacement(&r, theta_at_pole).unwrap();
        prop_assert!((c.displacement() - r).norm() < 1e-6 * r.norm().max(1e-3) * 4.0);
        prop_assert!(c.theta() > -PI && c.theta() <= PI && (0.0..=PI).contains(&c.phi()));
        let back = SphericalCoords::from_angles(c.r(), c.theta(), c.phi()).unwrap();
        prop_assert!((back.displacement() - r).norm() < 4e-6 * r.norm());
    }

    #[test]
    fn angles_round_trip(r in 1e-3f32..10.0, theta in -PI..PI, phi in 0.01f32..(PI - 0.01)) {
        let c = SphericalCoords::from_angles(r, theta, phi).unwrap();
        let back = SphericalCoords::from_displacement(&c.displacement(), 0.0).unwrap();
        prop_assert!((back.r() - r).abs() < 1e-6 * r);
        prop_assert!(twirl_core::angle::wrap_angle(back.theta() - theta).abs() < 1e-4);
        prop_assert!((back.phi() - phi).abs() < 1e-5);
    }

    /// Any input at all, NaN and infinities included: an error or a
    /// finite force, never a NaN and never a panic.
    #[test]
    fn never_nan(
        tip in prop::array::uniform3(wild_f32()), vel in prop::array::uniform3(wild_f32()),
        origin in prop::array::uniform3(wild_f32()), origin_vel in prop::option::of(prop::array::uniform3(wild_f32())),
        fields in prop::array::uniform10(wild_f32()), rot in rotation3(), bad_rot in any::<bool>(),
    ) {
        let [r_o, theta_o, phi_o, b0, b1, b2, k0, k1, k2, damping] = fields;
        let sp = SphericalSetpoint {
            r_o, theta_o, phi_o,
            bias: Vector3::new(b0, b1, b2),
            stiffness: Vector3::new(k0, k1, k2),
            damping,
        };
        let orientation = if bad_rot { Rotation3::from_matrix_unchecked(rot.matrix() * fields[3]) } else { rot };
        let frame = SphericalFrame { origin: origin.into(), orientation, origin_velocity: origin_vel.map(Vector3::from) };
        match spherical_force(&tip.into(), &vel.into(), &frame, &sp) {
            Ok(out) => {
                prop_assert!(out.force.iter().chain(out.spherical.iter()).chain(out.error.iter()).all(|x| x.is_finite()));
                prop_assert!(out.coords.r() >= MIN_RADIUS_M);
            }
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
        if let Ok(c) = SphericalCoords::from_displacement(&tip.into(), theta_o) {
            prop_assert!([c.r(), c.theta(), c.phi(), c.sin_theta(), c.cos_theta(), c.sin_phi(), c.cos_phi()].iter().all(|x| x.is_finite()));
        }
        if let Ok(c) = SphericalCoords::from_angles(r_o, theta_o, phi_o) {
            prop_assert!(c.displacement().iter().all(|x| x.is_finite()));
        }
    }

    /// On the polar axis theta is undefined; the force is finite, has no
    /// theta error, and equals the limit along the set point's meridian.
    #[test]
    fn pole_is_finite_and_continuous_along_theta_o(mut sp in spherical_setpoint(), above in any::<bool>(), dist in 0.01f32..0.2) {
        sp.damping = 0.0;
        let frame = SphericalFrame::at(Vector3::zeros());
        let phi = if above { 0.0 } else { PI };
        let on_pole = -SphericalCoords::from_angles(dist, 0.0, phi).unwrap().displacement();
        let out = spherical_force(&on_pole, &Vector3::zeros(), &frame, &sp).unwrap();
        prop_assert!(out.coords.is_on_pole());
        prop_assert_eq!(out.error.y, 0.0);
        let near_phi = if above { 1e-4 } else { PI - 1e-4 };
        let near = -SphericalCoords::from_angles(dist, sp.theta_o, near_phi).unwrap().displacement();
        let f_near = force(&near, &frame, &sp);
        let scale = sp.bias.norm() + sp.stiffness.max() * dist * PI;
        prop_assert!((out.force - f_near).norm() < 1e-3 * scale, "{} vs {}", out.force, f_near);
    }

    /// Turning the whole scene and the frame with it turns the force the
    /// same way: the frame's orientation is what turns twirling into pitching.
    #[test]
    fn rotating_scene_and_frame_rotates_the_force(
        frame in spherical_frame(), sp in spherical_setpoint(), tip in vector3(-0.2..0.2), vel in vector3(-1.0..1.0), turn in rotation3(),
    ) {
        prop_assume!((tip - frame.origin).norm() > 1e-2);
        let f = spherical_force(&tip, &vel, &frame, &sp).unwrap().force;
        let turned = SphericalFrame::at(turn * frame.origin).with_orientation(frame.orientation * turn.inverse());
        let g = spherical_force(&(turn * tip), &(turn * vel), &turned, &sp).unwrap().force;
        prop_assert!((g - turn * f).norm() < 1e-4 * (1.0 + f.norm()));
    }

    /// The per-equation functions give what the combined call gives.
    #[test]
    fn equations_compose_into_the_combined_call(frame in spherical_frame(), sp in spherical_setpoint(), tip in vector3(-0.2..0.2), vel in vector3(-1.0..1.0)) {
        prop_assume!((tip - frame.origin).norm() > 1e-3);
        let out = spherical_force(&tip, &vel, &frame, &sp).unwrap();
        let coords = SphericalCoords::from_displacement(&frame.to_frame(&displacement(&tip, &frame.origin)), sp.theta_o).unwrap();
        prop_assert_eq!(coords, out.coords);
        let error = spherical_error(&coords, &sp).unwrap();
        prop_assert_eq!(error, out.error);
        let f = stiffness_force(&error, &sp).unwrap();
        prop_assert_eq!(f, out.spherical);
        let fs = cartesian_force(&spherical_to_cartesian(&coords), &f, sp.damping, &frame.to_frame(&vel)).unwrap();
        prop_assert!((frame.to_world(&fs) - out.force).norm() <= 1e-5 * (1.0 + out.force.norm()));
    }
}

fn hold() -> SphericalSetpoint {
    SphericalSetpoint {
        r_o: 0.05,
        theta_o: 0.0,
        phi_o: FRAC_PI_2,
        bias: Vector3::zeros(),
        stiffness: Vector3::new(200.0, 200.0, 200.0),
        damping: 2.0,
    }
}

#[test]
fn r_runs_from_fingertip_to_origin() {
    let r = displacement(&Vector3::new(1.0, 2.0, 3.0), &Vector3::new(1.5, 2.0, 3.0));
    assert_eq!(r, Vector3::new(0.5, 0.0, 0.0));
}

#[test]
fn atan2_puts_every_octant_right() {
    let c = SphericalCoords::from_displacement(&Vector3::new(-1.0, -1.0, -1.0), 0.0).unwrap();
    assert!((c.theta() + 3.0 * PI / 4.0).abs() < 1e-6);
    assert!((c.phi() - (PI - libm::atanf(2.0f32.sqrt()))).abs() < 1e-6);
    let c = SphericalCoords::from_displacement(&Vector3::new(-1.0, 0.0, 0.0), 0.0).unwrap();
    assert_eq!((c.theta(), c.phi()), (PI, FRAC_PI_2));
}

#[test]
fn theta_error_takes_the_short_way_across_pi() {
    let sp = SphericalSetpoint {
        theta_o: PI - 0.01,
        ..hold()
    };
    let c = SphericalCoords::from_angles(0.05, -PI + 0.01, FRAC_PI_2).unwrap();
    let e = spherical_error(&c, &sp).unwrap();
    assert!((e.y - 0.05 * 0.02).abs() < 1e-6, "{e}");
}

#[test]
fn fingertip_at_origin_is_an_error() {
    let frame = SphericalFrame::at(Vector3::new(0.1, 0.0, 0.0));
    let err = spherical_force(
        &Vector3::new(0.1, 0.0, 0.0),
        &Vector3::zeros(),
        &frame,
        &hold(),
    )
    .unwrap_err();
    assert_eq!(err, SphericalError::FingertipAtOrigin { r: 0.0 });
    assert!(err.to_string().contains("origin"));
    assert!(matches!(
        SphericalCoords::from_displacement(&Vector3::new(1e-10, 0.0, 0.0), 0.0),
        Err(SphericalError::FingertipAtOrigin { .. })
    ));
}

#[test]
fn damping_on_fingertip_velocity_or_relative_to_a_moving_origin() {
    let sp = SphericalSetpoint {
        stiffness: Vector3::zeros(),
        damping: 2.0,
        ..hold()
    };
    let tip = Vector3::new(-0.05, 0.0, 0.0);
    let v = Vector3::new(0.1, -0.2, 0.3);
    let still = SphericalFrame::at(Vector3::zeros());
    let f = spherical_force(&tip, &v, &still, &sp).unwrap().force;
    assert!((f + v * 2.0).norm() < 1e-6);
    let moving = still.moving_at(Vector3::new(0.1, 0.0, 0.0));
    let f = spherical_force(&tip, &v, &moving, &sp).unwrap().force;
    assert!((f + Vector3::new(0.0, -0.2, 0.3) * 2.0).norm() < 1e-6);
}

#[test]
fn default_frame_puts_twirling_on_the_equator() {
    // Fingertips around a bar along world z: phi = 90 degrees.
    let c = SphericalCoords::from_displacement(&Vector3::new(0.02, -0.03, 0.0), 0.0).unwrap();
    assert_eq!(c.phi(), FRAC_PI_2);
    assert!(!c.is_on_pole());
}

#[test]
fn setpoint_validation_names_the_field() {
    let cases = [
        (
            SphericalSetpoint {
                stiffness: Vector3::new(1.0, -1.0, 1.0),
                ..hold()
            },
            SphericalError::Negative {
                field: "stiffness.theta",
                value: -1.0,
            },
        ),
        (
            SphericalSetpoint {
                damping: -0.5,
                ..hold()
            },
            SphericalError::Negative {
                field: "damping",
                value: -0.5,
            },
        ),
        (
            SphericalSetpoint {
                r_o: -0.1,
                ..hold()
            },
            SphericalError::Negative {
                field: "r_o",
                value: -0.1,
            },
        ),
        (
            SphericalSetpoint {
                phi_o: 4.0,
                ..hold()
            },
            SphericalError::PolarAngleOutOfRange {
                field: "phi_o",
                value: 4.0,
            },
        ),
        (
            SphericalSetpoint {
                theta_o: f32::INFINITY,
                ..hold()
            },
            SphericalError::NotFinite {
                field: "theta_o",
                value: f32::INFINITY,
            },
        ),
        (
            SphericalSetpoint {
                bias: Vector3::new(0.0, 0.0, -f32::INFINITY),
                ..hold()
            },
            SphericalError::NotFinite {
                field: "bias.phi",
                value: -f32::INFINITY,
            },
        ),
    ];
    for (sp, expected) in cases {
        assert_eq!(sp.validate(), Err(expected));
        let shown = expected.to_string();
        assert!(
            shown.starts_with(match expected {
                SphericalError::Negative { field, .. }
                | SphericalError::NotFinite { field, .. }
                | SphericalError::PolarAngleOutOfRange { field, .. } => field,
                _ => unreachable!(),
            }),
            "{shown}"
        );
    }
    assert_eq!(hold().validate(), Ok(()));
    assert!(
        SphericalSetpoint {
            stiffness: Vector3::zeros(),
            damping: 0.0,
            r_o: 0.0,
            ..hold()
        }
        .validate()
        .is_ok()
    );
}

#[test]
fn overflow_is_an_error_not_a_nan() {
    let sp = SphericalSetpoint {
        stiffness: Vector3::new(f32::MAX, 0.0, 0.0),
        ..hold()
    };
    let frame = SphericalFrame::at(Vector3::zeros());
    let err =
        spherical_force(&Vector3::new(1e3, 0.0, 0.0), &Vector3::zeros(), &frame, &sp).unwrap_err();
    assert!(matches!(err, SphericalError::Overflow { .. }), "{err}");
    let err = SphericalCoords::from_displacement(&Vector3::new(3e19, 3e19, 0.0), 0.0).unwrap_err();
    assert_eq!(err, SphericalError::Overflow { field: "r" });
}
