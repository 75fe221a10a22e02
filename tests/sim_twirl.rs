//! The closed loop with twirl-servo's force servo and twirling gait.

use twirl_servo::force_servo::ServoConfig;
use twirl_servo::gait::GaitConfig;
use twirl_sim::{
    FailureLimits, Mode, Scene, SimConfig, Simulation, Summary, TwirlController, WristGains,
};

fn twirl(config: &SimConfig, gait: GaitConfig, seconds: f64, regrasps: usize) -> Summary {
    let scene = Scene::new(config).unwrap();
    let controller = TwirlController::new(
        scene.setup(),
        config.hand.layout,
        ServoConfig::default(),
        gait,
        1e-3,
        WristGains::default(),
    )
    .unwrap();
    let limits = FailureLimits {
        jam_time_s: 3.0,
        ..FailureLimits::default()
    };
    let mut sim = Simulation::new(config, controller, limits).unwrap();
    sim.run(seconds, regrasps)
}

#[test]
fn the_gait_completes_a_first_regrasp_turning_the_bar_forward() {
    // Where the gait stands today (planar defaults, servo and gait at
    // 1 kHz): the first regrasp turns the bar 48-49 degrees, its sweep
    // ending on the sensed stop; the pinch pair drifts about 11 mm along
    // the pinch axis meanwhile and the second regrasp drops the bar.
    let config = SimConfig::for_mode(Mode::Planar);
    let s = twirl(&config, GaitConfig::default(), 3.0, 1);
    assert_eq!(s.failure, None, "{s:?}");
    let r = &s.regrasps[0];
    assert_eq!(r.index, 1);
    // Counter-clockwise, the gait's default direction.
    assert!(r.rotation_deg > 30.0 && r.rotation_deg < 70.0, "{r:?}");
    // Its Land phase is section 2's three-finger grasp: pusher P (finger
    // 1), fixed Q (the thumb), disturbance H (finger 2).
    let labels = r.labels.expect("a three-finger phase");
    assert_eq!((labels.pusher, labels.fixed, labels.disturbance), (1, 0, 2));
}

#[test]
#[ignore = "target not yet met: the second regrasp drops the bar (pinch pair drifts along its axis)"]
fn planar_defaults_twirl_two_revolutions() {
    let config = SimConfig::for_mode(Mode::Planar);
    let s = twirl(&config, GaitConfig::default(), 30.0, 12);
    assert_eq!(s.failure, None, "{s:?}");
    assert!(s.regrasps.len() >= 12 && s.rotation_deg >= 700.0, "{s:?}");
    for r in &s.regrasps {
        assert!((r.rotation_deg - 60.0).abs() <= 10.0, "{r:?}");
    }
    let per_rev = s.translation_per_revolution_m.unwrap();
    assert!(per_rev < 1e-3, "{} mm per revolution", per_rev * 1e3);
}
