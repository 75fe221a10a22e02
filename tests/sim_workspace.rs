//! The gait's set points checked against the fingers' reachable workspace
//! before they are commanded (twirl-servo's `gait::Workspace`): a set point
//! no posture within the joint limits reaches stops the run as
//! `unreachable`, naming the finger and the target, instead of driving the
//! finger into a joint stop or its straight, singular posture.

use twirl_core::finger::LimitSide;
use twirl_servo::gait::GaitConfig;
use twirl_sim::{
    FailureLimits, FailureMode, HandLayoutKind, Mode, Scene, SimConfig, Simulation, TwirlController,
};

#[test]
fn the_sweep_on_the_palm_hand_is_refused_before_it_straightens_a_finger() {
    // The sweep gait (the only one this hand runs yet) turns the bar about
    // its centre; on the palm hand it soon asks finger 2's fingertip to sit
    // farther from joint 2 than its two links reach. Unchecked, the finger
    // was driven straight and the bar yawed out of the plane at 0.46 s.
    let config = SimConfig::for_layout(Mode::ThreeD, HandLayoutKind::StanfordJpl);
    let scene = Scene::new(&config).unwrap();
    let controller =
        TwirlController::for_scene(&scene, &config, GaitConfig::default(), 1e-3).unwrap();
    let mut sim = Simulation::new(&config, controller, FailureLimits::default()).unwrap();
    while sim.failure().is_none() && sim.scene().time_s() < 1.0 {
        sim.step();
    }
    let failure = sim.failure().expect("a failure within 1 s").clone();
    assert_eq!(failure.mode, FailureMode::Unreachable, "{failure}");
    assert!(failure.time_s < 0.46, "{failure}");
    assert!(
        failure.detail.starts_with("finger 2 set point refused")
            && failure.detail.contains("out of reach"),
        "{failure}"
    );
    assert!(failure.to_string().starts_with("unreachable"), "{failure}");
    // Refused before commanded: no joint is at a limit and the bar has not
    // yawed.
    for (f, sides) in sim.scene().joints_at_limit().iter().enumerate() {
        assert!(
            sides.iter().all(|s| *s == LimitSide::Free),
            "finger {f}: {sides:?}"
        );
    }
    let tilt = sim.tracker().max_tilt().to_degrees();
    assert!(tilt < 5.0, "tilted {tilt} degrees");
}
