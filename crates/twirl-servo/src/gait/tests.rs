//! The gait driven by a synthetic bar: fingertips in contact ride a rigid
//! hexagon that turns exactly as the sweep commands and creeps its contacts
//! back along the faces by half the landing offset each regrasp (as the
//! simulator's does, which makes the pattern periodic); a free finger sits on
//! its commanded target. Only fingertip positions reach the gait.

use super::*;
use core::f32::consts::{PI, TAU};
use nalgebra::{Rotation3, Vector3};
use std::string::ToString;
use std::vec;
use std::vec::Vec;

use crate::force_servo::{FingerSetpoint, Origin};

const DT: f32 = 0.002;

#[derive(Clone, Copy, Debug)]
enum Tip {
    /// On the bar: a point and its face's outward normal, both in the
    /// bar's frame.
    Contact {
        point: Vector3<f32>,
        normal: Vector3<f32>,
    },
    Free(Vector3<f32>),
}

struct Bar {
    angle: f32,
    tips: [Tip; 3],
    last_positions: [Vector3<f32>; 3],
    creep_per_rad: f32,
}

fn rot(a: f32) -> Rotation3<f32> {
    Rotation3::from_axis_angle(&Vector3::z_axis(), a)
}

impl Bar {
    fn new(config: &GaitConfig) -> Self {
        let y = config.bar_across_flats_m / 2.0 + config.fingertip_radius_m;
        // The pair spacing the landing offset keeps (the simulator's default).
        let s = config.landing_offset_m;
        let up = Vector3::y();
        let tips = [
            Tip::Contact {
                point: Vector3::new(0.0, -y, 0.0),
                normal: -up,
            },
            Tip::Contact {
                point: Vector3::new(-s / 2.0, y, 0.0),
                normal: up,
            },
            Tip::Contact {
                point: Vector3::new(s / 2.0, y, 0.0),
                normal: up,
            },
        ];
        let mut bar = Self {
            angle: 0.0,
            tips,
            last_positions: [Vector3::zeros(); 3],
            creep_per_rad: config.landing_offset_m / 2.0 / config.regrasp_angle_rad,
        };
        bar.last_positions = bar.positions();
        bar
    }

    fn positions(&self) -> [Vector3<f32>; 3] {
        self.tips.map(|t| match t {
            Tip::Contact { point, .. } => rot(self.angle) * point,
            Tip::Free(p) => p,
        })
    }

    fn senses(&mut self) -> Senses {
        let now = self.positions();
        let v = [0, 1, 2].map(|i| (now[i] - self.last_positions[i]) / DT);
        self.last_positions = now;
        Senses::from_fingertips(now, v)
    }

    /// Moves the world on by one tick after the gait's output.
    fn step(&mut self, gait: &Gait, setpoints: &[FingerSetpoint; 3], senses: &Senses) {
        let status = gait.status();
        let Roles { h, q, .. } = status.roles;
        match status.phase {
            Phase::Lift | Phase::Travel => {
                self.tips[h] = Tip::Free(target(&setpoints[h], senses));
            }
            Phase::Roll | Phase::Slip => unreachable!("the sweep gait has no {:?}", status.phase),
            Phase::Land => {
                // H comes down on its target, onto Q's face.
                let Tip::Contact { normal, .. } = self.tips[q] else {
                    panic!("Q must hold")
                };
                let p = target(&setpoints[h], senses);
                self.tips[h] = Tip::Contact {
                    point: rot(-self.angle) * p,
                    normal,
                };
            }
            Phase::Sweep => {
                let turn = gait.config().sweep_rate_rad_per_s * DT;
                self.angle += turn * gait.config().direction.sign();
                let creep = self.creep_per_rad * turn;
                for tip in &mut self.tips {
                    if let Tip::Contact { point, normal } = tip {
                        // Back along the face, against the turn.
                        *point -= Vector3::z().cross(normal) * creep;
                    }
                }
            }
        }
    }
}

fn origin_position(sp: &FingerSetpoint, senses: &Senses) -> Vector3<f32> {
    match sp.origin {
        Origin::World(p) => p,
        Origin::Fingertip(j) => senses.fingertips[j],
        Origin::ObjectCentre => panic!("the gait never asks for the object"),
    }
}

fn target(sp: &FingerSetpoint, senses: &Senses) -> Vector3<f32> {
    sp.cartesian_target(&origin_position(sp, senses)).unwrap()
}

/// One tick's record.
#[derive(Clone, Copy)]
struct Tick {
    status: GaitStatus,
    setpoints: [FingerSetpoint; 3],
    targets: [Vector3<f32>; 3],
    biases: [Vector3<f32>; 3],
    tips: [Vector3<f32>; 3],
    bar_angle: f32,
}

fn run(config: GaitConfig, regrasps: u32) -> Vec<Tick> {
    let mut bar = Bar::new(&config);
    let senses = bar.senses();
    let mut gait = Gait::new(config, &senses).unwrap();
    let mut log = Vec::new();
    for _ in 0..200_000 {
        let senses = bar.senses();
        let setpoints = gait.update(DT, &senses).unwrap();
        let status = gait.status();
        if status.regrasp >= regrasps {
            break;
        }
        log.push(Tick {
            status,
            setpoints,
            targets: [0, 1, 2].map(|f| target(&setpoints[f], &senses)),
            biases: setpoints.map(|s| s.cartesian_bias().unwrap()),
            tips: senses.fingertips,
            bar_angle: bar.angle,
        });
        bar.step(&gait, &setpoints, &senses);
    }
    log
}

/// The ticks at which a regrasp or phase began.
fn changes(log: &[Tick]) -> Vec<usize> {
    (1..log.len())
        .filter(|&k| {
            let (a, b) = (&log[k - 1].status, &log[k].status);
            a.phase != b.phase || a.regrasp != b.regrasp
        })
        .collect()
}

#[test]
fn six_regrasps_turn_the_bar_a_revolution_by_the_sensed_stop() {
    let log = run(GaitConfig::default(), 6);
    let mut starts = vec![0];
    starts.extend((1..log.len()).filter(|&k| log[k].status.regrasp != log[k - 1].status.regrasp));
    assert_eq!(starts.len(), 6);
    let angles: Vec<f32> = starts.iter().map(|&k| log[k].bar_angle).collect();
    for (i, w) in angles.windows(2).enumerate() {
        let turned = (w[1] - w[0]).to_degrees();
        assert!(
            (turned - 60.0).abs() < 0.5,
            "regrasp {i} turned {turned} degrees"
        );
        assert_eq!(log[starts[i + 1]].status.last_sweep, Some(SweepEnd::Sensed));
    }
    let last = log.last().unwrap();
    assert!(
        (last.bar_angle - TAU).abs() < 0.01,
        "{}",
        last.bar_angle.to_degrees()
    );
    // A revolution brings each finger back to its own place in the world.
    for f in 0..3 {
        let moved = (last.tips[f] - log[0].tips[f]).norm();
        assert!(moved < 1e-3, "finger {f} is {moved} m from its start");
    }
}

#[test]
fn each_fingertip_stays_in_its_own_sector() {
    // Hand-feasible: no finger circles the bar (157.5 degrees each here;
    // the simulated fingers keep to 146-167).
    let log = run(GaitConfig::default(), 12);
    for f in 0..3 {
        let start = log[0].tips[f].y.atan2(log[0].tips[f].x);
        let (mut lo, mut hi) = (0.0f32, 0.0f32);
        for t in &log {
            let a = t.tips[f].y.atan2(t.tips[f].x);
            let rel = (a - start + PI).rem_euclid(TAU) - PI;
            lo = lo.min(rel);
            hi = hi.max(rel);
        }
        let sector = (hi - lo).to_degrees();
        assert!(sector < 170.0, "finger {f} swept {sector} degrees");
    }
}

#[test]
fn each_finger_runs_its_three_operations_in_the_papers_order() {
    let log = run(GaitConfig::default(), 7);
    for f in 0..3 {
        let mut ops: Vec<Operation> = Vec::new();
        for t in &log {
            let op = t.status.operations[f];
            if ops.last() != Some(&op) {
                ops.push(op);
            }
        }
        assert!(ops.len() >= 6, "finger {f}: {ops:?}");
        for w in ops.windows(2) {
            assert_eq!(w[1], w[0].next(), "finger {f}: {ops:?}");
        }
    }
    // The operations are what the set points do: in Lift P's origin is Q,
    // its next lower finger, with a push toward it; Q's origin is P, its
    // next higher; H's is neither.
    for t in log.iter().filter(|t| t.status.phase == Phase::Lift) {
        let Roles { h, p, q } = t.status.roles;
        assert_eq!(q, (p + 2) % 3, "Q is P's next lower finger");
        assert_eq!(t.setpoints[p].origin, Origin::Fingertip(q));
        assert_eq!(t.setpoints[q].origin, Origin::Fingertip(p));
        assert!(t.setpoints[p].spherical.bias.x > 0.0);
        assert!(!matches!(t.setpoints[h].origin, Origin::Fingertip(_)));
    }
}

/// Section 2's labels read off the set points themselves: the fixed finger
/// is the stiff world hold; the pusher has its origin on the fixed finger
/// with a push toward it and a sideways stiffness (its tangential force a
/// reaction); the disturbance is the third.
fn labels_from_setpoints(sp: &[FingerSetpoint; 3], hold: f32) -> Option<(usize, usize, usize)> {
    let fixed = (0..3).find(|&f| {
        matches!(sp[f].origin, Origin::World(_)) && sp[f].spherical.stiffness.min() >= hold
    })?;
    let pusher = (0..3).find(|&f| {
        sp[f].origin == Origin::Fingertip(fixed)
            && sp[f].spherical.bias.x > 0.0
            && sp[f].spherical.stiffness.y > 0.0
    })?;
    let disturbance = (0..3).find(|&f| f != fixed && f != pusher)?;
    Some((pusher, fixed, disturbance))
}

#[test]
fn roles_of_each_phase_match_the_statics_fingers() {
    for fixed_finger in [FixedFinger::Q, FixedFinger::P] {
        let config = GaitConfig {
            fixed_finger,
            land_disturbance_n: 0.2,
            ..GaitConfig::default()
        };
        let log = run(config, 3);
        let mut seen = [false; 4];
        for t in &log {
            let Roles { h, p, q } = t.status.roles;
            match (t.status.phase, t.status.statics) {
                (Phase::Lift | Phase::Travel, StaticsLabels::Pinch { fingers, free }) => {
                    seen[0] = true;
                    assert_eq!((fingers, free), ([p, q], h));
                    // The pinch: each pushes toward the other.
                    assert_eq!(t.setpoints[p].origin, Origin::Fingertip(q));
                    assert_eq!(t.setpoints[q].origin, Origin::Fingertip(p));
                }
                (
                    Phase::Land,
                    StaticsLabels::ThreeFinger {
                        pusher,
                        fixed,
                        disturbance,
                    },
                ) => {
                    seen[1] = true;
                    // After the ramp the set points say the same.
                    if t.status.phase_time_s > config.ramp_time_s {
                        let derived =
                            labels_from_setpoints(&t.setpoints, config.hold_stiffness_n_per_m);
                        assert_eq!(derived, Some((pusher, fixed, disturbance)));
                    }
                    match fixed_finger {
                        FixedFinger::Q => assert_eq!((pusher, fixed, disturbance), (p, q, h)),
                        // The gait docs' reading of the paper: pusher a, fixed
                        // a + 2, disturbance a + 1, with a = H.
                        FixedFinger::P => {
                            assert_eq!((pusher, fixed, disturbance), (h, p, q));
                            assert_eq!((fixed, disturbance), ((h + 2) % 3, (h + 1) % 3));
                        }
                    }
                }
                (Phase::Sweep, StaticsLabels::CommandedRotation) => {
                    seen[2] = true;
                    for f in 0..3 {
                        assert!(matches!(t.setpoints[f].origin, Origin::World(_)));
                    }
                }
                (phase, labels) => panic!("{phase:?} labelled {labels:?}"),
            }
            seen[3] = true;
        }
        assert_eq!(seen, [true; 4]);
    }
}

fn largest_jumps(log: &[Tick], at: &[usize]) -> (f32, f32) {
    let mut target = 0.0f32;
    let mut bias = 0.0f32;
    for &k in at {
        for f in 0..3 {
            target = target.max((log[k].targets[f] - log[k - 1].targets[f]).norm());
            bias = bias.max((log[k].biases[f] - log[k - 1].biases[f]).norm());
        }
    }
    (target, bias)
}

#[test]
fn commanded_targets_and_forces_are_continuous_across_phase_changes() {
    let log = run(GaitConfig::default(), 4);
    let at = changes(&log);
    assert!(at.len() >= 15, "{} changes", at.len());
    // Every tick, phase changes included: the fastest motion is H's travel,
    // about 0.3 m/s at its peak (0.6 mm a 2 ms tick); a ramp of 1 N over
    // 50 ms peaks at 0.06 N a tick.
    let every: Vec<usize> = (1..log.len()).collect();
    let (target, bias) = largest_jumps(&log, &every);
    assert!(target < 1.0e-3, "target jumped {target} m in a tick");
    assert!(bias < 0.1, "bias jumped {bias} N in a tick");
    // Across the changes in particular, and also after them (the ramp's
    // first ticks).
    let near: Vec<usize> = at.iter().flat_map(|&k| k..(k + 5).min(log.len())).collect();
    let (target, bias) = largest_jumps(&log, &near);
    assert!(target < 1.0e-3 && bias < 0.1, "{target} m, {bias} N");

    // Without the ramp the same gait jumps: the test can see a jump.
    let log = run(
        GaitConfig {
            ramp_time_s: 0.0,
            ..GaitConfig::default()
        },
        2,
    );
    let (target, bias) = largest_jumps(&log, &changes(&log));
    assert!(target > 4.0e-3, "lift jump {target}");
    assert!(bias > 0.5, "landing push jump {bias}");
}

#[test]
fn origin_jumps_keep_the_target_where_it_was() {
    // At the first tick of a new operation whose origin moved to another
    // point, the target equals the previous command's, carried by the old
    // origin's motion over one tick at most.
    let log = run(GaitConfig::default(), 3);
    let mut jumps = 0;
    for k in changes(&log) {
        for f in 0..3 {
            if log[k].setpoints[f].origin != log[k - 1].setpoints[f].origin
                && !matches!(
                    (log[k].setpoints[f].origin, log[k - 1].setpoints[f].origin),
                    (Origin::World(_), Origin::World(_))
                )
            {
                jumps += 1;
                assert!((log[k].targets[f] - log[k - 1].targets[f]).norm() < 2e-4);
            }
        }
    }
    assert!(jumps >= 6, "{jumps} origin jumps");
}

#[test]
fn clockwise_twirl_with_mirrored_roles() {
    // Direction reversed: the bar turns clockwise when the roles are
    // mirrored (H the finger leading against a clockwise turn).
    let config = GaitConfig {
        direction: TwirlDirection::Clockwise,
        first_roles: Roles { h: 1, p: 2, q: 0 },
        ..GaitConfig::default()
    };
    let log = run(config, 3);
    let last = log.last().unwrap();
    assert!(
        (last.bar_angle + PI).abs() < 0.02,
        "{}",
        last.bar_angle.to_degrees()
    );
}

#[test]
fn bad_config_and_senses_are_errors() {
    let config = GaitConfig::default();
    let bar = Bar::new(&config);
    let senses = Senses::from_fingertips(bar.positions(), [Vector3::zeros(); 3]);
    for bad in [
        GaitConfig {
            bar_across_flats_m: 0.0,
            ..config
        },
        GaitConfig {
            sweep_rate_rad_per_s: f32::NAN,
            ..config
        },
        GaitConfig {
            pinch_force_n: -1.0,
            ..config
        },
        GaitConfig {
            land_min_time_s: 1.0,
            land_max_time_s: 0.5,
            ..config
        },
        GaitConfig {
            first_roles: Roles { h: 0, p: 0, q: 1 },
            ..config
        },
        GaitConfig {
            regrasp_angle_rad: 4.0,
            ..config
        },
    ] {
        assert!(
            matches!(Gait::new(bad, &senses), Err(GaitError::Config { .. })),
            "{bad:?}"
        );
    }
    let mut nan = senses;
    nan.fingertips[1].x = f32::NAN;
    assert!(matches!(
        Gait::new(config, &nan),
        Err(GaitError::Senses {
            field: "fingertips",
            ..
        })
    ));
    let mut same = senses;
    same.fingertips[2] = same.fingertips[1];
    assert!(matches!(
        Gait::new(config, &same),
        Err(GaitError::Degenerate { .. })
    ));
    let mut gait = Gait::new(config, &senses).unwrap();
    assert!(gait.update(-1.0, &senses).is_err());
    assert!(gait.update(f32::INFINITY, &senses).is_err());
    assert!(gait.update(DT, &nan).is_err());
    assert!(gait.update(DT, &senses).is_ok());
}

#[test]
fn an_object_estimate_replaces_the_centre_estimate() {
    let config = GaitConfig::default();
    let bar = Bar::new(&config);
    let mut senses = Senses::from_fingertips(bar.positions(), [Vector3::zeros(); 3]);
    let mut gait = Gait::new(config, &senses).unwrap();
    gait.update(DT, &senses).unwrap();
    assert!(gait.status().centre_estimate.norm() < 1e-6);
    senses.object = Some(crate::force_servo::ObjectEstimate {
        pose: nalgebra::Isometry3::translation(0.001, 0.002, 0.0),
        velocity: Vector3::zeros(),
    });
    gait.update(DT, &senses).unwrap();
    assert!((gait.status().centre_estimate - Vector3::new(0.001, 0.002, 0.0)).norm() < 1e-7);
}

proptest::proptest! {
    /// Fingertips jolted anywhere (wild numbers included) and any time
    /// step, at any point of a run: an error that leaves the gait as it
    /// was, or finite set points that the servo accepts. Never a panic.
    #[test]
    fn any_senses_give_an_error_or_valid_setpoints(
        jolts in proptest::collection::vec(
            (0usize..3, proptest::array::uniform3(twirl_core::proptest_strategies::wild_f32()), twirl_core::proptest_strategies::wild_f32()),
            1..6,
        ),
        ticks_before in 0usize..1500,
    ) {
        let config = GaitConfig::default();
        let mut bar = Bar::new(&config);
        let mut gait = Gait::new(config, &bar.senses()).unwrap();
        for _ in 0..ticks_before {
            let senses = bar.senses();
            let setpoints = gait.update(DT, &senses).unwrap();
            bar.step(&gait, &setpoints, &senses);
        }
        for (finger, jolt, dt) in jolts {
            let mut senses = bar.senses();
            senses.fingertips[finger] += Vector3::from(jolt);
            let before = gait;
            match gait.update(dt, &senses) {
                Ok(setpoints) => {
                    for sp in &setpoints {
                        proptest::prop_assert!(sp.spherical.validate().is_ok(), "{sp:?}");
                        if let Origin::World(p) = sp.origin {
                            proptest::prop_assert!(p.iter().all(|v| v.is_finite()));
                        }
                    }
                }
                Err(e) => {
                    proptest::prop_assert!(!e.to_string().is_empty());
                    proptest::prop_assert_eq!(gait, before);
                }
            }
        }
    }
}

#[test]
fn a_phase_change_that_fails_leaves_the_gait_as_it_was() {
    // Found by the proptest below: at the end of the first sweep a jolt of
    // 3.4e38 m along the bar with a step of 3.4e38 s timed the sweep out,
    // turned the roles, then failed to plan the lift. The next, sane tick
    // ran the old sweep plans at t = 3.4e38 s: theta_o = inf.
    let config = GaitConfig::default();
    let mut bar = Bar::new(&config);
    let mut gait = Gait::new(config, &bar.senses()).unwrap();
    while gait.status().phase != Phase::Sweep {
        let senses = bar.senses();
        let setpoints = gait.update(DT, &senses).unwrap();
        bar.step(&gait, &setpoints, &senses);
    }
    let before = gait;
    let mut jolted = bar.senses();
    jolted.fingertips[0].z += f32::MAX;
    assert!(gait.update(f32::MAX, &jolted).is_err());
    assert_eq!(gait, before);
    let setpoints = gait.update(0.0, &bar.senses()).unwrap();
    assert_eq!(gait.status().phase, Phase::Sweep);
    for sp in &setpoints {
        assert!(sp.spherical.validate().is_ok(), "{sp:?}");
    }
}
