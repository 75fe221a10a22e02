//! The paper gait's behaviour on fixed senses: its refusals, its role
//! cycle, and the continuity of its set points across phase changes.

use nalgebra::Vector3;
use std::vec::Vec;

use super::{GaitError, Operation, PaperConfig, PaperGait, Phase, Roles, Senses};
use crate::force_servo::{FingerSetpoint, Origin};

/// The pattern's first grasp: the thumb alone on the -y face, fingers 1
/// (the pivot) and 2 on +y, fingertips r_f = 5 mm off the 40 mm pinch.
fn pattern() -> Senses {
    let tips = [
        Vector3::new(0.0037, -0.025, 0.0),
        Vector3::new(-0.0037, 0.025, 0.0),
        Vector3::new(0.0073, 0.025, 0.0),
    ];
    Senses::from_fingertips(tips, [Vector3::zeros(); 3])
}

fn origin_at(sp: &FingerSetpoint, senses: &Senses) -> Vector3<f32> {
    match sp.origin {
        Origin::World(w) => w,
        Origin::Fingertip(j) => senses.fingertips[j],
        Origin::ObjectCentre => Vector3::zeros(),
    }
}

/// A change that spoils a configuration, and the field it spoils.
type Spoil = (fn(&mut PaperConfig), &'static str);

#[test]
fn a_bad_configuration_is_refused_naming_its_field() {
    let cases: [Spoil; 8] = [
        (|c| c.push_force_n = f32::NAN, "push_force_n"),
        (|c| c.recentre = 1.5, "recentre"),
        (|c| c.home_learning = 1.5, "home_learning"),
        (|c| c.centre_gain_per_s = -1.0, "centre_gain_per_s"),
        (
            |c| c.centre_correction_max_m = f32::INFINITY,
            "centre_correction_max_m",
        ),
        (|c| c.roller_follow_min = 0.5, "roller_follow_min"),
        (
            |c| c.expected_slip_rad = c.regrasp_angle_rad,
            "expected_slip_rad",
        ),
        (|c| c.pivot_follow_band = -0.1, "pivot_follow_band"),
    ];
    for (spoil, field) in cases {
        let mut c = PaperConfig::default();
        spoil(&mut c);
        match PaperGait::new(c, &pattern()) {
            Err(GaitError::Config { field: f, .. }) => assert_eq!(f, field),
            other => panic!("{field}: {other:?}"),
        }
    }
}

#[test]
fn a_non_finite_sense_is_an_error_and_leaves_the_gait_as_it_was() {
    let mut gait = PaperGait::new(PaperConfig::default(), &pattern()).unwrap();
    gait.update(0.001, &pattern()).unwrap();
    let before = gait;
    let mut bad = pattern();
    bad.fingertips[2].x = f32::NAN;
    assert!(matches!(
        gait.update(0.001, &bad),
        Err(GaitError::Senses { .. })
    ));
    assert_eq!(gait, before);
    assert!(matches!(
        gait.update(f32::INFINITY, &pattern()),
        Err(GaitError::Senses { field: "dt_s", .. })
    ));
    assert_eq!(gait, before);
}

#[test]
fn the_roller_rides_on_the_pivot_and_the_roles_pass_on() {
    let senses = pattern();
    let mut gait = PaperGait::new(PaperConfig::default(), &senses).unwrap();
    let first = gait.roles();
    assert_eq!(first, Roles { h: 2, p: 1, q: 0 });
    let mut phases = Vec::new();
    // On senses that never change, the landing and the slip end by their
    // time limits; the regrasp still runs its four phases in order.
    for _ in 0..5000 {
        let sp = gait.update(0.001, &senses).unwrap();
        if gait.regrasp() > 0 {
            break;
        }
        if phases.last() != Some(&gait.phase()) {
            phases.push(gait.phase());
        }
        let Roles { p, q, .. } = gait.roles();
        // Q rolls about P (its origin on P's fingertip) all regrasp.
        assert_eq!(sp[q].origin, Origin::Fingertip(p), "{:?}", gait.phase());
        assert_eq!(
            gait.operations()[q],
            Operation::RollAboutNextHigher,
            "{:?}",
            gait.phase()
        );
        if gait.phase() == Phase::Slip {
            // Section 2's labels: H pushes toward the fixed P.
            assert_eq!(gait.slip_labels(), Some((2, 1, 0)));
            let (f1r, f3) = gait.slip_load().unwrap();
            assert!(f1r > 0.0 && f3.norm() > 0.0);
        } else {
            assert_eq!(gait.slip_labels(), None);
        }
    }
    assert_eq!(
        phases,
        [Phase::Lift, Phase::Roll, Phase::Land, Phase::Slip],
        "one regrasp's phases"
    );
    assert_eq!(gait.regrasp(), 1);
    assert_eq!(gait.roles(), first.next());
}

#[test]
fn every_target_moves_continuously_across_the_phase_changes() {
    let senses = pattern();
    let mut gait = PaperGait::new(PaperConfig::default(), &senses).unwrap();
    let mut last: Option<[Vector3<f32>; 3]> = None;
    let mut worst = 0.0f32;
    // The first regrasp: on fixed senses no finger ever reaches its target,
    // so later regrasps start from commands far from the fingertips (the
    // pusher's landing point on the other side of the bar), and their
    // blends, continuous still, cover centimetres in a ramp.
    for _ in 0..5000 {
        let sp = gait.update(0.001, &senses).unwrap();
        if gait.regrasp() > 0 {
            break;
        }
        let now = [0, 1, 2].map(|f| sp[f].cartesian_target(&origin_at(&sp[f], &senses)).unwrap());
        for f in 0..3 {
            assert!(now[f].iter().all(|v| v.is_finite()));
            assert!(sp[f].spherical.bias.iter().all(|v| v.is_finite()));
        }
        if let Some(prev) = last {
            for f in 0..3 {
                worst = worst.max((now[f] - prev[f]).norm());
            }
        }
        last = Some(now);
    }
    // 1 ms ticks: the fastest target (H going round, about 0.4 m/s) moves
    // under a millimetre a tick; a jump at a phase change would be
    // centimetres.
    assert!(
        worst < 1e-3,
        "largest step of a target in one tick: {worst} m"
    );
}

/// The pivot's set point through the first regrasp's two-finger phases
/// (lift, roll, landing), on fixed senses, every fingertip `shift` from
/// where the gait started: its origin, and its target.
fn pivot_through_two_finger_phases(
    config: PaperConfig,
    shift: Vector3<f32>,
) -> Vec<(Origin, Vector3<f32>)> {
    let mut gait = PaperGait::new(config, &pattern()).unwrap();
    let mut senses = pattern();
    for tip in senses.fingertips.iter_mut() {
        *tip += shift;
    }
    let mut out = Vec::new();
    while gait.regrasp() == 0 {
        let sp = gait.update(0.001, &senses).unwrap();
        if gait.phase() == Phase::Slip {
            break;
        }
        let p = gait.roles().p;
        out.push((
            sp[p].origin,
            sp[p].cartesian_target(&origin_at(&sp[p], &senses)).unwrap(),
        ));
    }
    out
}

#[test]
fn the_pivot_holds_a_world_point_unless_told_to_hold_its_direction_only() {
    let held = pivot_through_two_finger_phases(PaperConfig::default(), Vector3::zeros());
    assert!(held.len() > 1000);
    // After the first phase's blend from the grasp the gait starts in.
    assert!(
        held[100..]
            .iter()
            .all(|(o, _)| matches!(o, Origin::World(_)))
    );
    let earlier = pivot_through_two_finger_phases(
        PaperConfig {
            pivot_world_hold: false,
            ..PaperConfig::default()
        },
        Vector3::zeros(),
    );
    let q = PaperGait::new(PaperConfig::default(), &pattern())
        .unwrap()
        .roles()
        .q;
    assert!(earlier.iter().all(|(o, _)| *o == Origin::Fingertip(q)));
}

#[test]
fn the_rolls_centre_feedback_moves_the_pivot_and_stays_bounded() {
    // The bar (every fingertip) 1 mm off where the regrasp began and
    // never following the pivot: the integral of the centre estimate's
    // error winds up, moving the pivot's target back against the offset,
    // never by more than its bound.
    let bound = PaperConfig::default().centre_correction_max_m;
    let shift = Vector3::new(0.001, 0.0, 0.0);
    let open = pivot_through_two_finger_phases(
        PaperConfig {
            centre_gain_per_s: 0.0,
            ..PaperConfig::default()
        },
        shift,
    );
    let closed = pivot_through_two_finger_phases(PaperConfig::default(), shift);
    assert_eq!(open.len(), closed.len());
    let moved = open
        .iter()
        .zip(&closed)
        .map(|((_, a), (_, b))| (a - b).norm())
        .fold(0.0, f32::max);
    assert!(moved > 1e-3, "{moved} m");
    assert!(moved <= bound * (1.0 + 1e-4), "{moved} m against {bound} m");
    // Against the offset: the last target is pulled back along -x.
    let (a, b) = (open.last().unwrap().1, closed.last().unwrap().1);
    assert!(b.x < a.x - 1e-3, "{a:?} {b:?}");
}

#[test]
fn the_landing_offset_follows_the_fingertip_below_5_mm() {
    assert_eq!(PaperConfig::landing_offset_for(0.005), 0.014);
    assert_eq!(PaperConfig::landing_offset_for(0.007), 0.014);
    assert_eq!(PaperConfig::default().landing_offset_m, 0.014);
    let at_3 = PaperConfig::landing_offset_for(0.003);
    assert!((at_3 - 0.012).abs() < 1e-6, "{at_3}");
    let at_2 = PaperConfig::landing_offset_for(0.002);
    assert!((at_2 - 0.011).abs() < 1e-6, "{at_2}");
}

#[test]
fn the_rollers_end_follows_the_fingertip_within_its_reach() {
    let at = PaperConfig::roller_end_ahead_for;
    assert!((at(0.005) - 0.0021).abs() < 1e-7, "{}", at(0.005));
    assert_eq!(PaperConfig::default().roller_end_ahead_m, at(0.005));
    assert!((at(0.0045) - 0.0011).abs() < 1e-6, "{}", at(0.0045));
    assert_eq!(at(0.002), 0.0005);
    assert_eq!(at(0.007), 0.0024);
}

#[test]
fn a_slowed_gait_takes_each_phase_longer_with_the_same_forces() {
    let d = PaperConfig::default();
    let slow = d.slowed(4.0).unwrap();
    assert_eq!(slow.roll_time_s, 4.0 * d.roll_time_s);
    assert_eq!(slow.lift_time_s, 4.0 * d.lift_time_s);
    assert_eq!(slow.slip_max_time_s, 4.0 * d.slip_max_time_s);
    assert_eq!(
        slow.slip_stop_rate_rad_per_s,
        d.slip_stop_rate_rad_per_s / 4.0
    );
    assert_eq!(slow.settle_speed_m_per_s, d.settle_speed_m_per_s / 4.0);
    assert_eq!(slow.centre_gain_per_s, d.centre_gain_per_s / 4.0);
    assert_eq!(slow.push_force_n, d.push_force_n);
    assert_eq!(slow.hold_stiffness_n_per_m, d.hold_stiffness_n_per_m);
    assert_eq!(slow.damping_ns_per_m, d.damping_ns_per_m);
    assert!(slow.validate().is_ok());
    assert_eq!(d.slowed(1.0).unwrap(), d);
    for bad in [0.0, -1.0, f32::NAN, f32::INFINITY] {
        assert!(
            matches!(d.slowed(bad), Err(GaitError::Config { field: "pace", .. })),
            "{bad}"
        );
    }
}
