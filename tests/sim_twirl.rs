//! The closed loop with twirl-servo's force servo and twirling gait.

mod support;

use twirl_servo::gait::GaitConfig;
use twirl_sim::{
    FailureLimits, FailureMode, Mode, Scene, SimConfig, Simulation, Summary, TwirlController,
    WRONG_FACE_DEG,
};

fn twirl(config: &SimConfig, gait: GaitConfig, seconds: f64, regrasps: usize) -> Summary {
    let scene = Scene::new(config).unwrap();
    let controller = TwirlController::for_scene(&scene, config, gait, 1e-3).unwrap();
    let limits = FailureLimits {
        jam_time_s: 3.0,
        ..FailureLimits::default()
    };
    let mut sim = Simulation::new(config, controller, limits).unwrap();
    sim.run(seconds, regrasps)
}

#[test]
fn the_gait_completes_a_first_regrasp_turning_the_bar_forward() {
    // Planar defaults, servo and gait at 1 kHz: the first regrasp turns
    // the bar 60 degrees, its sweep ending on the sensed stop, and the bar
    // stays within half a millimetre of its start.
    let config = SimConfig::for_mode(Mode::Planar);
    let s = twirl(&config, GaitConfig::default(), 3.0, 1);
    assert_eq!(s.failure, None, "{s:?}");
    let r = &s.regrasps[0];
    assert_eq!(r.index, 1);
    // Counter-clockwise, the gait's default direction.
    assert!((r.rotation_deg - 60.0).abs() < 2.0, "{r:?}");
    let moved = (r.position_m[0].powi(2) + r.position_m[1].powi(2)).sqrt();
    assert!(moved < 5e-4, "{r:?}");
    // Its Land phase is section 2's three-finger grasp: pusher P (finger
    // 1), fixed Q (the thumb), disturbance H (finger 2).
    let labels = r.labels.expect("a three-finger phase");
    assert_eq!((labels.pusher, labels.fixed, labels.disturbance), (1, 0, 2));
}

#[test]
fn planar_defaults_twirl_two_revolutions() {
    // Issue 4's planar target. Measured: 12 regrasps in 13.3 s simulated,
    // 55-65 degrees each, 0.5 mm net translation per revolution.
    let config = SimConfig::for_mode(Mode::Planar);
    let s = twirl(&config, GaitConfig::default(), 30.0, 12);
    support::assert_planar_target(&s);
    // Which finger slips in the Land phase, section 2's three-finger grasp
    // (pusher P, fixed Q, disturbance H): the paper says the pusher. Here
    // the bar pivots about the pusher by a degree or two and the fixed
    // finger, a position hold, is the one that slides (0.3-1 mm); the
    // pusher and the landing finger stay put.
    for r in &s.regrasps {
        let l = r.labels.expect("every regrasp has a Land phase");
        let [fixed, pusher, landing] = [l.fixed, l.pusher, l.disturbance].map(|f| r.slide_m[f]);
        assert!(fixed > 2e-4 && pusher < 1e-4 && landing < 1e-4, "{r:?}");
        assert!(r.slip_phase_rotation_deg.abs() < 3.0, "{r:?}");
    }
}

/// The largest distance, over the fingers, between where a contact sits
/// along its face in `a` and in `b` at the end of regrasp `k` (fingers on
/// different faces, as at a corner, are left out).
fn placement_error(a: &Summary, b: &Summary, k: usize) -> f32 {
    let (ra, rb) = (&a.regrasps[k], &b.regrasps[k]);
    (0..3)
        .filter_map(
            |f| match (ra.contacts_on_faces[f], rb.contacts_on_faces[f]) {
                (Some((fa, xa)), Some((fb, xb))) if fa == fb => Some((xa - xb).abs()),
                _ => None,
            },
        )
        .fold(0.0, f32::max)
}

#[test]
fn a_thumb_placed_2_mm_off_nominal_leaves_an_error_that_does_not_grow() {
    // The paper: a finger displaced from nominal is brought back by the
    // following regrasps. Measured here, against the nominal run: the
    // largest contact offset is 2.1 mm over regrasps 1-3 and 1.6 mm over
    // 7-9 with the thumb 2 mm forward (2.0 and 1.3 mm with it 2 mm back):
    // it shrinks a little, it does not grow. Not every finger is as
    // forgiving: finger 1 placed 2 mm back meets a landing finger on the
    // next face in regrasp 12 (see the failure sweep).
    let nominal = twirl(
        &SimConfig::for_mode(Mode::Planar),
        GaitConfig::default(),
        12.0,
        9,
    );
    let mut config = SimConfig::for_mode(Mode::Planar);
    config.hand.placement_offset_m[0][0] = 0.002;
    let s = twirl(&config, GaitConfig::default(), 12.0, 9);
    assert_eq!(s.failure, None, "{s:?}");
    assert_eq!((nominal.regrasps.len(), s.regrasps.len()), (9, 9));
    let first = (0..3)
        .map(|k| placement_error(&s, &nominal, k))
        .fold(0.0, f32::max);
    let last = (6..9)
        .map(|k| placement_error(&s, &nominal, k))
        .fold(0.0, f32::max);
    assert!(first > 1.5e-3, "the error is there at first: {first}");
    assert!(last <= first, "grew from {first} to {last} m");
}

#[test]
fn placement_error_fails_by_collision_unequal_friction_does_not() {
    // Failure modes on purpose, swept (README, "Failure sweep"). A
    // fingertip placed 3-4 mm off its nominal contact leaves the bar
    // translating a few mm each regrasp until a landing finger meets it on
    // the next face instead of the pinched pair: the paper's "translation
    // of the bar so that it collides with the finger at an inappropriate
    // location", named collision some 0.7 s before the bar, forced out of
    // the grasp, is 15 mm off. Unequal friction, from 0.05 to 1.0 in any
    // finger, never failed: the sweep turns the bar by command.
    let limits = FailureLimits {
        jam_time_s: 3.0,
        wrong_face_deg: WRONG_FACE_DEG,
        ..FailureLimits::default()
    };
    let run = |friction: [f32; 3], finger: usize, offset_m: f32, seconds: f64, regrasps| {
        let mut config = SimConfig::for_mode(Mode::Planar);
        config.hand.friction = friction;
        config.hand.placement_offset_m[finger][0] = offset_m;
        let scene = Scene::new(&config).unwrap();
        let controller =
            TwirlController::for_scene(&scene, &config, GaitConfig::default(), 1e-3).unwrap();
        Simulation::new(&config, controller, limits)
            .unwrap()
            .run(seconds, regrasps)
    };
    // (what, finger, offset, the regrasps completed before the collision):
    // measured 1, 5 and 4 (6 with the distal links' duplicate fingertip
    // contacts solved too, before `physics.dedupe_fingertip_contacts`).
    let cases = [
        ("finger 1 placed 4 mm back", 1, -0.004, 1..=2),
        ("finger 1 placed 3 mm back", 1, -0.003, 4..=6),
        ("the thumb placed 4 mm forward", 0, 0.004, 3..=7),
    ];
    for (name, finger, offset, completed) in cases {
        let s = run([0.5; 3], finger, offset, 9.0, 12);
        let f = s
            .failure
            .as_ref()
            .unwrap_or_else(|| panic!("{name}: {s:?}"));
        assert_eq!(f.mode, FailureMode::Collision, "{name}: {f}");
        assert!(completed.contains(&s.regrasps.len()), "{name}: {s:?}");
        // A fingertip on the next face, not a link, and the bar translated
        // but still inside the grasp.
        assert!(f.detail.contains("off the faces first held"), "{name}: {f}");
        assert!(
            s.translation_m > 1e-3 && s.translation_m < 0.01,
            "{name}: {f}"
        );
    }
    let s = run([0.2, 0.5, 0.8], 1, 0.0, 8.0, 6);
    assert_eq!(s.failure, None, "{s:?}");
    assert_eq!(s.regrasps.len(), 6);
}
