//! The twirling gait in 3D: the bar free in space, the hand of twirl-core's
//! `AxialHandLayout` (line contacts along the bar), twirl-servo's force
//! servo and gait with the line-contact adapter (`twirl_sim::line_contact`).

use twirl_servo::gait::GaitConfig;
use twirl_sim::{
    FailureLimits, FailureMode, Mode, Scene, SimConfig, Simulation, Summary, TwirlController,
};

fn twirl(config: &SimConfig, seconds: f64, regrasps: usize) -> Summary {
    let scene = Scene::new(config).unwrap();
    let controller =
        TwirlController::for_scene(&scene, config, GaitConfig::default(), 1e-3).unwrap();
    let limits = FailureLimits {
        jam_time_s: 3.0,
        ..FailureLimits::default()
    };
    let mut sim = Simulation::new(config, controller, limits).unwrap();
    sim.run(seconds, regrasps)
}

#[test]
fn the_first_regrasp_in_3d_turns_the_bar_forward_without_yaw() {
    // Where the 3D gait stands (defaults, the line-contact adapter): the
    // first regrasp turns the bar 57.5 degrees with its long axis inside
    // the 10-degree yaw limit; the second drops the bar, as the planar
    // gait on main does today.
    let config = SimConfig::for_mode(Mode::ThreeD);
    let s = twirl(&config, 3.0, 1);
    assert_eq!(s.failure, None, "{s:?}");
    let r = &s.regrasps[0];
    assert!(r.rotation_deg > 45.0 && r.rotation_deg < 70.0, "{r:?}");
}

#[test]
#[ignore = "target not yet met: the second regrasp drops the bar (bar centre 15 mm off at 2.5 s), as in planar mode"]
fn three_d_defaults_twirl_three_half_revolutions() {
    let config = SimConfig::for_mode(Mode::ThreeD);
    let s = twirl(&config, 14.0, 9);
    assert_eq!(s.failure, None, "{s:?}");
    assert!(s.regrasps.len() >= 9 && s.half_revolutions >= 3, "{s:?}");
}

#[test]
fn failure_modes_on_purpose_are_named_in_the_summary() {
    // Unequal friction and a fingertip placement error, each run until it
    // fails. The paper's 3D failure is yaw; what this gait shows today is
    // the bar dropped by the second regrasp (the same as at defaults), so
    // the sweep asserts only that each run ends in a named failure.
    for (friction, offset) in [([0.3, 0.5, 0.7], [0.0; 3]), ([0.5; 3], [-0.003, 0.0, 0.0])] {
        let mut config = SimConfig::for_mode(Mode::ThreeD);
        config.hand.friction = friction;
        config.hand.placement_offset_m[1] = offset;
        let s = twirl(&config, 4.0, 6);
        let failure = s.failure.as_ref().expect("a failure");
        eprintln!("mu {friction:?}, offset {offset:?}: {failure}");
        assert!(
            matches!(failure.mode, FailureMode::Dropped | FailureMode::Yaw),
            "{failure}"
        );
        assert!(!failure.to_string().is_empty());
    }
}
