use core::f32::consts::{FRAC_PI_3, PI};

use nalgebra::Vector2;
use proptest::prelude::*;
use std::string::ToString;
use std::vec::Vec;

use super::*;

/// The fingertip centre of a finger on `face` at `along` (m from its
/// midpoint along its tangent) of a bar at `pose`.
fn tip(section: &Section, r_f: f32, pose: &PlanarPose, face: usize, along: f32) -> Vector2<f32> {
    let f = section.face(face).unwrap();
    let local = f.outward * (f.offset_m + r_f) + f.tangent * along;
    let (s, c) = (pose.angle_rad.sin(), pose.angle_rad.cos());
    pose.centre_m + Vector2::new(c * local.x - s * local.y, s * local.x + c * local.y)
}

fn tips(
    section: &Section,
    r_f: f32,
    pose: &PlanarPose,
    placements: &[(usize, f32); 3],
) -> [Vector2<f32>; 3] {
    placements.map(|(face, along)| tip(section, r_f, pose, face, along))
}

fn section_strategy() -> impl Strategy<Value = Section> {
    prop_oneof![
        (0.02f32..0.06).prop_map(Section::hexagon),
        (0.01f32..0.04, 0.01f32..0.03).prop_map(|(w, h)| Section::Rectangle {
            half_width_m: w,
            half_height_m: h,
        }),
        (2usize..7, 0.015f32..0.04).prop_map(|(k, r)| Section::Regular {
            faces: 2 * k,
            circumradius_m: r,
        }),
    ]
}

/// A pinch: finger 0 alone on `face`, fingers 1 and 2 on its opposite, at
/// fractions of the half face.
fn pinch(section: &Section, face: usize, fractions: [f32; 3]) -> [(usize, f32); 3] {
    let opposite = section.opposite(face).unwrap();
    let half = |i: usize| section.face(i).unwrap().half_length_m;
    [
        (face, fractions[0] * half(face)),
        (opposite, fractions[1] * half(opposite)),
        (opposite, fractions[2] * half(opposite)),
    ]
}

proptest! {
    /// A bar at any pose pinched 2+1 on a parallel pair: one update
    /// recovers the angle and the position across the faces (r_f
    /// included) from a prior off by up to 0.4 rad and 3 mm, and keeps the
    /// prior's error along the faces, reported as carried.
    #[test]
    fn a_pinch_gives_angle_and_across_and_carries_along(
        section in section_strategy(),
        face_pick in 0usize..64,
        r_f in 0.002f32..0.01,
        angle in -PI..PI,
        cx in -0.05f32..0.05, cy in -0.05f32..0.05,
        fractions in [-0.9f32..0.9, -0.9f32..0.9, -0.9f32..0.9],
        prior_turn in -0.4f32..0.4,
        prior_shift in [-0.003f32..0.003, -0.003f32..0.003],
    ) {
        let face = face_pick % section.face_count();
        let placements = pinch(&section, face, fractions);
        let half = section.face(placements[1].0).unwrap().half_length_m;
        prop_assume!((placements[1].1 - placements[2].1).abs() > 0.2 * half.max(0.01));
        let truth = PlanarPose { centre_m: Vector2::new(cx, cy), angle_rad: angle };
        let prior = PlanarPose {
            centre_m: truth.centre_m + Vector2::from(prior_shift),
            angle_rad: angle + prior_turn,
        };
        let config = PoseEstimatorConfig::new(section, r_f);
        let faces = placements.map(|(f, _)| Some(f));
        let mut estimator = PoseEstimator::new(config, prior, faces).unwrap();
        let e = estimator.update(&tips(&section, r_f, &truth, &placements), &[0.0; 3]).unwrap();
        let error = e.error_against(&truth);
        prop_assert_eq!(e.observability, Observability {
            angle: Source::Measured, across: Source::Measured, along: Source::Carried,
        });
        prop_assert!(error.angle_rad.abs() < 1e-4, "angle error {}", error.angle_rad);
        prop_assert!(error.across_m.abs() < 2e-6, "across error {}", error.across_m);
        let prior_along = (prior.centre_m - truth.centre_m).dot(&e.along_direction);
        prop_assert!((error.along_m - prior_along).abs() < 2e-6,
            "along error {} vs the prior's {}", error.along_m, prior_along);
        prop_assert!(e.residual_m < 2e-6, "residual {}", e.residual_m);
        prop_assert_eq!(e.touching, 3);
    }

    /// With fingertip errors up to eps per coordinate, the observable
    /// errors stay within what the geometry allows: the pair's line tilts
    /// by at most asin(2 sqrt2 eps / separation), and the centre across the
    /// faces errs by the fingertips' own error plus that tilt times the
    /// contacts' lever along the face.
    #[test]
    fn fingertip_error_bounds_the_observable_error(
        r_f in 0.003f32..0.008,
        angle in -PI..PI,
        fractions in [-0.8f32..0.8, -0.8f32..-0.3, 0.3f32..0.8],
        noise in proptest::collection::vec(-1.0f32..1.0, 6),
    ) {
        let eps = 1e-4;
        let section = Section::hexagon(0.04);
        let placements = pinch(&section, 0, fractions);
        let truth = PlanarPose { centre_m: Vector2::new(0.001, -0.002), angle_rad: angle };
        let mut measured = tips(&section, r_f, &truth, &placements);
        for (k, t) in measured.iter_mut().enumerate() {
            *t += Vector2::new(noise[2 * k], noise[2 * k + 1]) * eps;
        }
        let config = PoseEstimatorConfig::new(section, r_f);
        let mut estimator = PoseEstimator::new(config, truth, placements.map(|(f, _)| Some(f))).unwrap();
        let error = estimator.update(&measured, &[0.0; 3]).unwrap().error_against(&truth);
        let separation = (placements[1].1 - placements[2].1).abs();
        let tilt = (2.0 * 2f32.sqrt() * eps / (separation - 2.0 * 2f32.sqrt() * eps)).asin();
        prop_assert!(error.angle_rad.abs() <= tilt + 1e-5, "{} > {}", error.angle_rad, tilt);
        let lever = section.face(0).unwrap().half_length_m;
        let across = 2f32.sqrt() * eps + lever * tilt + 0.03 * tilt * tilt + 1e-6;
        prop_assert!(error.across_m.abs() <= across, "{} > {}", error.across_m, across);
    }
}

/// A smooth twirl-like motion with every contact rolling without slip:
/// the bar turns and shifts, each fingertip turns its own way, and each
/// contact moves along its face by r_f times its fingertip's turn
/// relative to the bar.
struct Rolling {
    r_f: f32,
    placements: [(usize, f32); 3],
}

impl Rolling {
    fn at(&self, k: usize) -> (PlanarPose, [f32; 3], [(usize, f32); 3]) {
        let t = k as f32 * 0.01;
        let pose = PlanarPose {
            centre_m: Vector2::new(0.003 * (2.0 * t).sin(), 0.002 * (1.0 - (3.0 * t).cos())),
            angle_rad: 0.4 * t.sin(),
        };
        let psi = [0.7 * (1.5 * t).sin(), -0.5 * t, 0.3 * (2.5 * t).sin()];
        let mut placements = self.placements;
        for (p, turn) in placements.iter_mut().zip(psi) {
            p.1 += self.r_f * (turn - pose.angle_rad);
        }
        (pose, psi, placements)
    }
}

#[test]
fn rolling_contacts_carry_the_position_along_the_faces() {
    let section = Section::hexagon(0.04);
    let r_f = 0.005;
    let motion = Rolling {
        r_f,
        placements: [(0, 0.001), (3, -0.005), (3, 0.005)],
    };
    let (start, _, placements) = motion.at(0);
    let config = PoseEstimatorConfig::new(section, r_f);
    let mut estimator =
        PoseEstimator::new(config, start, placements.map(|(f, _)| Some(f))).unwrap();
    let mut carried = 0.0;
    for k in 0..300 {
        let (truth, psi, placements) = motion.at(k);
        let e = estimator
            .update(&tips(&section, r_f, &truth, &placements), &psi)
            .unwrap();
        let error = e.error_against(&truth);
        assert_eq!(e.observability.along, Source::Carried);
        assert!(error.angle_rad.abs() < 2e-5, "{k}: {error:?}");
        assert!(error.across_m.abs() < 2e-6, "{k}: {error:?}");
        // Not observable, but exact while the contacts roll as modelled.
        assert!(error.along_m.abs() < 5e-6, "{k}: {error:?}");
        assert!(e.along_spread_m < 5e-6, "{k}: {}", e.along_spread_m);
        assert!(e.along_carried_m >= carried);
        carried = e.along_carried_m;
    }
    // The bar moved millimetres along the faces, all of it reckoned.
    assert!(carried > 0.003, "{carried}");
}

#[test]
fn slip_shows_as_drift_along_the_faces_and_spread_not_as_observable_error() {
    let section = Section::hexagon(0.04);
    let r_f = 0.005;
    let motion = Rolling {
        r_f,
        placements: [(0, 0.0), (3, -0.005), (3, 0.005)],
    };
    let (start, _, placements) = motion.at(0);
    let config = PoseEstimatorConfig::new(section, r_f);
    let mut estimator =
        PoseEstimator::new(config, start, placements.map(|(f, _)| Some(f))).unwrap();
    let slip = 0.001;
    let mut last = None;
    for k in 0..100 {
        let (truth, psi, mut placements) = motion.at(k);
        if k >= 50 {
            // Finger 0's contact slid 1 mm along its face at tick 50.
            placements[0].1 += slip;
        }
        let e = estimator
            .update(&tips(&section, r_f, &truth, &placements), &psi)
            .unwrap();
        let error = e.error_against(&truth);
        assert!(error.angle_rad.abs() < 2e-5 && error.across_m.abs() < 2e-6);
        last = Some((e, error));
    }
    let (e, error) = last.unwrap();
    // One of three reckonings is off by the slip: the mean drifts by a
    // third of it (finger 0's face tangent runs against the reported
    // direction's sign or with it), and the fingers disagree by all of it.
    assert!((error.along_m.abs() - slip / 3.0).abs() < 5e-6, "{error:?}");
    assert!(
        (e.along_spread_m - slip).abs() < 5e-6,
        "{}",
        e.along_spread_m
    );
}

/// Figure 3-3's regrasp in miniature: H (finger 2) lifts, the bar rolls
/// 60 degrees between P (finger 1, its fingertip turning with the bar) and
/// Q (finger 0, its fingertip still, rolling its contact), then H lands
/// beside P. While only P and Q hold (1+1) the angle is reckoned from
/// their line and their rolled contacts (`slip` at Q breaks that; the
/// estimate is carried, not measured); when H lands the pair measures the
/// angle again, and the contacts' rolling, summed over the roll, gives the
/// position along the faces.
fn regrasp(slip: f32) -> [PoseErrorSplit; 2] {
    let section = Section::hexagon(0.04);
    let r_f = 0.005;
    let config = PoseEstimatorConfig::new(section, r_f);
    let start = PlanarPose {
        centre_m: Vector2::zeros(),
        angle_rad: 0.0,
    };
    let (q0, p0, h0) = (0.002, 0.004, -0.006);
    let mut estimator = PoseEstimator::new(config, start, [Some(0), Some(3), Some(3)]).unwrap();
    let first = tips(&section, r_f, &start, &[(0, q0), (3, p0), (3, h0)]);
    estimator.update(&first, &[0.0; 3]).unwrap();
    estimator.release(2).unwrap();
    // The bar turns about P's contact point.
    let pivot = tip(&section, r_f, &start, 3, p0) - Vector2::new(0.0, r_f);
    let steps = 60;
    let mut truth = start;
    let mut worst_roll = 0.0f32;
    let q_at = |phi: f32, k: usize| q0 - r_f * phi + slip * k as f32 / steps as f32;
    for k in 1..=steps {
        let phi = FRAC_PI_3 * k as f32 / steps as f32;
        let (s, c) = (phi.sin(), phi.cos());
        let arm = start.centre_m - pivot;
        truth = PlanarPose {
            centre_m: pivot + Vector2::new(c * arm.x - s * arm.y, s * arm.x + c * arm.y),
            angle_rad: phi,
        };
        // Q's fingertip stands still in angle: its contact rolls back.
        let q = tip(&section, r_f, &truth, 0, q_at(phi, k));
        let p = tip(&section, r_f, &truth, 3, p0);
        let h = Vector2::new(0.05, 0.05); // away, lifted
        let e = estimator.update(&[q, p, h], &[0.0, phi, 0.0]).unwrap();
        assert_eq!(e.observability.angle, Source::Carried);
        assert_eq!(e.observability.across, Source::Measured);
        assert_eq!(e.touching, 2);
        worst_roll = worst_roll.max(e.error_against(&truth).angle_rad.abs());
    }
    // H lands on P's face, 10 mm behind it.
    estimator.land(2, 3).unwrap();
    let placements = [(0, q_at(FRAC_PI_3, steps)), (3, p0), (3, p0 - 0.01)];
    let e = estimator
        .update(
            &tips(&section, r_f, &truth, &placements),
            &[0.0, FRAC_PI_3, 0.0],
        )
        .unwrap();
    assert_eq!(e.observability.angle, Source::Measured);
    assert_eq!(estimator.faces(), [Some(0), Some(3), Some(3)]);
    let landed = e.error_against(&truth);
    let roll = PoseErrorSplit {
        angle_rad: worst_roll,
        ..landed
    };
    [roll, landed]
}

#[test]
fn a_regrasp_reckons_the_angle_through_the_roll_and_measures_it_at_the_landing() {
    let [roll, landed] = regrasp(0.0);
    assert!(roll.angle_rad < 1e-4, "{roll:?}");
    assert!(landed.angle_rad.abs() < 2e-5, "{landed:?}");
    assert!(landed.across_m.abs() < 2e-6, "{landed:?}");
    assert!(landed.along_m.abs() < 5e-6, "{landed:?}");
}

#[test]
fn slip_in_the_roll_errs_the_reckoned_angle_until_the_landing_measures_it() {
    // Q slides 1 mm over the roll, which the rolling model does not know.
    let [roll, landed] = regrasp(0.001);
    // The line between P and Q is 50 mm long: 1 mm of unmodelled place
    // turns the reckoned angle by about 1/50 rad.
    assert!(roll.angle_rad > 0.01 && roll.angle_rad < 0.04, "{roll:?}");
    // The landing measures the angle and the across position again; the
    // slip stays in the position along the faces (about a third of it).
    assert!(landed.angle_rad.abs() < 2e-5, "{landed:?}");
    assert!(landed.across_m.abs() < 2e-6, "{landed:?}");
    assert!(landed.along_m.abs() > 1e-4, "{landed:?}");
}

#[test]
fn wrong_fingertip_radius_shows_in_the_residual() {
    let section = Section::hexagon(0.04);
    let truth = PlanarPose {
        centre_m: Vector2::zeros(),
        angle_rad: 0.2,
    };
    let placements = [(0, 0.0), (3, -0.005), (3, 0.005)];
    let measured = tips(&section, 0.005, &truth, &placements);
    let mut ignoring = PoseEstimator::new(
        PoseEstimatorConfig::new(section, 0.0),
        truth,
        placements.map(|(f, _)| Some(f)),
    )
    .unwrap();
    let e = ignoring.update(&measured, &[0.0; 3]).unwrap();
    // Two fingers say the centre is r_f one way, one says r_f the other:
    // the mean is off by r_f / 3 and every face misses by about r_f.
    assert!((e.error_against(&truth).across_m.abs() - 0.005 / 3.0).abs() < 1e-6);
    assert!(e.residual_m > 0.004, "{}", e.residual_m);
}

#[test]
fn one_finger_on_each_of_a_pair_gives_the_position_across_only() {
    let section = Section::Rectangle {
        half_width_m: 0.02,
        half_height_m: 0.01,
    };
    let r_f = 0.004;
    let truth = PlanarPose {
        centre_m: Vector2::new(0.0, 0.001),
        angle_rad: 0.0,
    };
    let placements = [(0, 0.0), (2, 0.003), (2, 0.0)];
    let mut estimator = PoseEstimator::new(
        PoseEstimatorConfig::new(section, r_f),
        PlanarPose {
            centre_m: Vector2::new(0.002, 0.0),
            angle_rad: 0.0,
        },
        [Some(0), Some(2), None],
    )
    .unwrap();
    let e = estimator
        .update(&tips(&section, r_f, &truth, &placements), &[0.0; 3])
        .unwrap();
    assert_eq!(
        e.observability,
        Observability {
            angle: Source::Carried,
            across: Source::Measured,
            along: Source::Carried,
        }
    );
    let error = e.error_against(&truth);
    assert!(error.across_m.abs() < 1e-6, "{error:?}");
    assert!((error.along_m.abs() - 0.002).abs() < 1e-6, "{error:?}");
}

#[test]
fn fingers_on_neighbouring_faces_fix_the_whole_centre() {
    let section = Section::hexagon(0.04);
    let r_f = 0.005;
    let truth = PlanarPose {
        centre_m: Vector2::new(0.004, -0.003),
        angle_rad: -0.3,
    };
    // A pair on face 1, one finger on face 0, the prior 3 mm off along.
    let placements = [(0, 0.002), (1, -0.004), (1, 0.005)];
    let mut estimator = PoseEstimator::new(
        PoseEstimatorConfig::new(section, r_f),
        PlanarPose {
            centre_m: truth.centre_m + Vector2::new(0.003, 0.0),
            angle_rad: -0.1,
        },
        placements.map(|(f, _)| Some(f)),
    )
    .unwrap();
    let e = estimator
        .update(&tips(&section, r_f, &truth, &placements), &[0.0; 3])
        .unwrap();
    assert_eq!(e.observability.along, Source::Measured);
    assert_eq!(e.along_carried_m, 0.0);
    assert!((e.pose.centre_m - truth.centre_m).norm() < 2e-6, "{e:?}");
    assert!((e.pose.angle_rad - truth.angle_rad).abs() < 2e-5);
}

#[test]
fn bad_input_is_refused_naming_the_field_and_changes_nothing() {
    let section = Section::hexagon(0.04);
    let config = PoseEstimatorConfig::new(section, 0.005);
    let start = PlanarPose {
        centre_m: Vector2::zeros(),
        angle_rad: 0.0,
    };
    let mut estimator = PoseEstimator::new(config, start, [Some(0), Some(3), Some(3)]).unwrap();
    let mut tips = [
        Vector2::new(0.0, -0.025),
        Vector2::new(-0.005, 0.025),
        Vector2::new(0.005, 0.025),
    ];
    tips[1].y = f32::NAN;
    let e = estimator.update(&tips, &[0.0; 3]).unwrap_err();
    assert!(
        matches!(
            e,
            PoseEstimateError::NotFinite {
                field: "fingertips[1].y",
                ..
            }
        ),
        "{e}"
    );
    assert_eq!(e.to_string(), "fingertips[1].y must be finite, got NaN");
    tips[1].y = 0.025;
    let e = estimator
        .update(&tips, &[0.0, 0.0, f32::INFINITY])
        .unwrap_err();
    assert_eq!(e.to_string(), "fingertip_angles[2] must be finite, got inf");
    assert_eq!(estimator.pose(), start);

    let e = estimator.land(1, 6).unwrap_err();
    assert_eq!(
        e,
        PoseEstimateError::UnknownFace {
            finger: 1,
            face: 6,
            faces: 6
        }
    );
    assert_eq!(
        e.to_string(),
        "face = 6 (finger 1): the section has faces 0 to 5"
    );
    assert_eq!(estimator.faces(), [Some(0), Some(3), Some(3)]);
    assert_eq!(
        estimator.land(3, 0).unwrap_err().to_string(),
        "finger = 3: the hand has fingers 0, 1 and 2"
    );
    assert!(estimator.release(5).is_err());
    let e = PoseEstimator::new(config, start, [Some(0), Some(9), None]).unwrap_err();
    assert!(matches!(
        e,
        PoseEstimateError::UnknownFace {
            finger: 1,
            face: 9,
            ..
        }
    ));

    let bad: Vec<(PoseEstimatorConfig, &str)> = std::vec![
        (
            PoseEstimatorConfig::new(
                Section::Regular {
                    faces: 6,
                    circumradius_m: -0.01
                },
                0.005
            ),
            "section.circumradius_m is out of its range, got -0.01"
        ),
        (
            PoseEstimatorConfig::new(
                Section::Regular {
                    faces: 2,
                    circumradius_m: 0.01
                },
                0.005
            ),
            "section.faces = 2: a regular section has 3 to 64 faces"
        ),
        (
            PoseEstimatorConfig::new(
                Section::Rectangle {
                    half_width_m: 0.01,
                    half_height_m: f32::NAN
                },
                0.005
            ),
            "section.half_height_m is out of its range, got NaN"
        ),
        (
            PoseEstimatorConfig::new(section, -0.001),
            "fingertip_radius_m is out of its range, got -0.001"
        ),
        (
            PoseEstimatorConfig {
                min_pair_separation_m: 0.0,
                ..config
            },
            "min_pair_separation_m is out of its range, got 0"
        ),
    ];
    for (c, message) in bad {
        assert_eq!(
            PoseEstimator::new(c, start, [None; 3])
                .unwrap_err()
                .to_string(),
            message
        );
    }
    let nan_start = PlanarPose {
        angle_rad: f32::NAN,
        ..start
    };
    assert_eq!(
        PoseEstimator::new(config, nan_start, [None; 3])
            .unwrap_err()
            .to_string(),
        "initial.angle_rad must be finite, got NaN"
    );
}

#[test]
fn sections_match_the_simulators_numbering() {
    let hex = Section::hexagon(0.04);
    let bottom = hex.face(0).unwrap();
    assert!((bottom.outward - Vector2::new(0.0, -1.0)).norm() < 1e-6);
    assert!((bottom.tangent - Vector2::new(1.0, 0.0)).norm() < 1e-6);
    assert!((bottom.offset_m - 0.02).abs() < 1e-6);
    assert!((2.0 * bottom.half_length_m - 0.04 / 3f32.sqrt()).abs() < 1e-6);
    assert_eq!(hex.opposite(0), Some(3));
    assert!((hex.face(3).unwrap().outward - Vector2::new(0.0, 1.0)).norm() < 1e-6);
    assert_eq!(
        Section::Regular {
            faces: 3,
            circumradius_m: 0.01
        }
        .opposite(0),
        None
    );
    let rect = Section::Rectangle {
        half_width_m: 0.02,
        half_height_m: 0.01,
    };
    assert_eq!(rect.face(1).unwrap().outward, Vector2::new(1.0, 0.0));
    assert_eq!(rect.face(1).unwrap().offset_m, 0.02);
    assert_eq!(rect.face(4), None);
}

#[test]
fn faces_toward_directions_follow_the_estimated_angle_and_the_pose_lifts_to_the_world() {
    let config = PoseEstimatorConfig::new(Section::hexagon(0.04), 0.005);
    let pose = PlanarPose {
        centre_m: Vector2::new(0.002, -0.001),
        angle_rad: FRAC_PI_3,
    };
    let estimator = PoseEstimator::new(config, pose, [None; 3]).unwrap();
    // Turned 60 degrees, face 0's outward normal points at -30 degrees
    // from +x and face 2's at 90 degrees: the top.
    assert_eq!(estimator.face_toward(&Vector2::new(0.0, 1.0)), 2);
    assert_eq!(estimator.face_toward(&Vector2::new(0.0, -1.0)), 5);
    // A plane whose frame is the world turned a quarter turn about x.
    let plane = TwirlPlane {
        orientation: nalgebra::Rotation3::from_axis_angle(&nalgebra::Vector3::x_axis(), 0.5 * PI),
    };
    let iso = plane.isometry(&pose, 0.01);
    let back = plane.point(&iso.translation.vector);
    assert!((back - pose.centre_m).norm() < 1e-6);
    assert!((plane.axial(&iso.translation.vector) - 0.01).abs() < 1e-6);
    // The bar's x axis, seen in the plane, is turned by the pose's angle.
    let x = iso.rotation * nalgebra::Vector3::x();
    assert!((plane.angle(&x) - FRAC_PI_3).abs() < 1e-5);
}
