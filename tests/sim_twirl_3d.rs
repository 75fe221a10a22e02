//! The twirling gait in 3D: the bar free in space (it can yaw out of the
//! plane and slide along its axis), held by line contacts alone.
//!
//! At the defaults the hand is the three-link stand-in, whose locked
//! fingertips roll along their faces as the bar turns: the creep the gait's
//! landing offset matches. The Stanford/JPL layout (`AxialHandLayout`)
//! turns its fingertips with the bar instead, about joint 1 on or near the
//! bar's axis: they hardly roll, and the second regrasp lands H past the
//! corner of Q's face (`SimConfig::for_mode`'s docs give the reasoning).

use twirl_servo::gait::{GaitConfig, Phase};
use twirl_sim::failure::WRONG_FACE_DEG;
use twirl_sim::{
    FailureLimits, FailureMode, HandLayoutKind, Mode, Scene, SimConfig, Simulation, Summary,
    TwirlController,
};

fn simulation(config: &SimConfig) -> Simulation<TwirlController> {
    let scene = Scene::new(config).unwrap();
    let controller =
        TwirlController::for_scene(&scene, config, GaitConfig::default(), 1e-3).unwrap();
    // The CLI's limits: a landing on the wrong face is named a collision.
    let limits = FailureLimits {
        jam_time_s: 3.0,
        wrong_face_deg: WRONG_FACE_DEG,
        ..FailureLimits::default()
    };
    Simulation::new(config, controller, limits).unwrap()
}

fn twirl(config: &SimConfig, seconds: f64, regrasps: usize) -> Summary {
    simulation(config).run(seconds, regrasps)
}

#[test]
fn three_d_defaults_twirl_three_half_revolutions() {
    let config = SimConfig::for_mode(Mode::ThreeD);
    let mut sim = simulation(&config);
    let s = sim.run(12.0, 9);
    assert_eq!(s.failure, None, "{s:?}");
    assert!(s.regrasps.len() >= 9 && s.half_revolutions >= 3, "{s:?}");
    for r in &s.regrasps {
        assert!((r.rotation_deg - 60.0).abs() < 10.0, "{r:?}");
    }
    // Free to yaw, the bar's long axis stays on the twirl axis: within
    // half the 10-degree yaw limit. This run measures 0.93 degrees, but
    // the tilt is chaotic: with 10 um of placement noise the solver
    // study's 30 runs of 12 regrasps had mean 2.0, sd 0.95, max 4.4
    // degrees at these settings. A bound nearer 0.93 would test luck.
    let tilt = sim.tracker().max_tilt().to_degrees();
    assert!(tilt < 5.0, "yawed {tilt} degrees");
}

/// Each fingertip's contact point in the bar's frame, m.
fn contacts_on_the_bar(sim: &Simulation<TwirlController>) -> [nalgebra::Vector3<f32>; 3] {
    let pose = sim.scene().bar_pose();
    sim.scene()
        .contacts()
        .map(|c| pose.rotation.inverse() * (c.point - pose.position))
}

#[test]
fn stanford_jpl_fingertips_turn_with_the_bar_and_barely_roll() {
    // The axial layout turns the first regrasp, but its locked line
    // contacts move along their faces by under 2 mm in the sweep, a fifth
    // of the 10.5 mm landing offset the grasp needs to repeat.
    let config = SimConfig::for_layout(Mode::ThreeD, HandLayoutKind::Axial);
    let mut sim = simulation(&config);
    let mut sweep_start = None;
    let mut creep = [0.0f32; 3];
    while sim.regrasps().is_empty() && sim.failure().is_none() && sim.scene().time_s() < 3.0 {
        sim.step();
        let sweeping = sim.controller().status().phase == Phase::Sweep;
        match (sweeping, sweep_start) {
            (true, None) => sweep_start = Some(contacts_on_the_bar(&sim)),
            (true, Some(start)) => {
                let now = contacts_on_the_bar(&sim);
                for f in 0..3 {
                    // Along the face: in the twirling plane, not along the bar.
                    let d = now[f] - start[f];
                    creep[f] = creep[f].max(d.x.hypot(d.y));
                }
            }
            _ => {}
        }
    }
    assert_eq!(sim.failure(), None);
    let r = &sim.regrasps()[0];
    assert!(r.rotation_deg > 45.0 && r.rotation_deg < 70.0, "{r:?}");
    assert!(sweep_start.is_some());
    for (f, c) in creep.iter().enumerate() {
        assert!(*c < 0.002, "finger {f} crept {c} m");
    }
    // And so the next regrasp fails: H lands past the corner of Q's face,
    // on the next face, the paper's collision at the wrong place.
    let s = sim.run(3.0, 3);
    let failure = s.failure.as_ref().expect("a failure by the third regrasp");
    assert_eq!(failure.mode, FailureMode::Collision, "{failure}");
    assert_eq!(s.regrasps.len(), 1, "{s:?}");
}

#[test]
fn a_placement_error_along_the_bar_yaws_the_bar_out_of_the_plane() {
    // The paper's 3D failure, on purpose: the thumb's contact 20 mm along
    // the bar from the fingers' (each line contact 20 mm long). Its normal
    // force and theirs make a couple about an axis in the twirling plane
    // that the line contacts cannot balance, and the bar tilts past the
    // 10-degree yaw limit within the first regrasps, either way along.
    for dz in [0.02, -0.02] {
        let mut config = SimConfig::for_mode(Mode::ThreeD);
        config.hand.placement_offset_m[0] = [0.0, 0.0, dz];
        let s = twirl(&config, 3.0, 3);
        let failure = s.failure.as_ref().expect("a failure");
        assert_eq!(
            failure.mode,
            FailureMode::Yaw,
            "thumb {dz} m along: {failure}"
        );
        assert_eq!(failure.to_string().split(' ').next(), Some("yaw"));
    }
}

#[test]
fn unequal_friction_does_not_fail_the_3d_twirl() {
    // Swept in the simulator (crates/twirl-sim/README.md): friction from
    // 0.1 to 0.8 on any finger never failed in 12 regrasps. The harshest
    // spread here, two regrasps.
    let mut config = SimConfig::for_mode(Mode::ThreeD);
    config.hand.friction = [0.2, 0.5, 0.8];
    let s = twirl(&config, 3.0, 2);
    assert_eq!(s.failure, None, "{s:?}");
    assert_eq!(s.regrasps.len(), 2);
}
