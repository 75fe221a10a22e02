//! The closed loop's bookkeeping: a controller at its own rate, failures
//! named, the record cut per regrasp.

mod support;

use twirl_sim::{
    ControllerError, FailureLimits, FailureMode, HandController, JointSensors, Mode, PinchGains,
    PinchHold, Progress, Scene, SimConfig, Simulation, SlipLabels,
};

fn pinch(config: &SimConfig) -> PinchHold {
    let scene = Scene::new(config).unwrap();
    PinchHold::new(scene.setup(), config.hand.layout, PinchGains::default())
}

#[test]
fn a_held_bar_runs_a_second_without_failure() {
    for (mode, layout) in support::HANDS {
        let config = SimConfig::for_layout(mode, layout);
        let mut sim = Simulation::new(&config, pinch(&config), FailureLimits::default()).unwrap();
        let s = sim.run(1.0, usize::MAX);
        assert_eq!(s.failure, None, "{mode}");
        assert!(s.regrasps.is_empty());
        assert_eq!(s.steps, 1000);
        assert!((s.sim_time_s - 1.0).abs() < 1e-6);
        assert!(
            s.rotation_deg.abs() < 0.05 && s.translation_m < 1e-4,
            "{mode}: {s:?}"
        );
        assert!(s.steps_per_s() > 0.0 && s.real_time_factor() > 0.0);
        assert_eq!(s.translation_per_revolution_m, None);
    }
}

/// Lets go at `release_s`; reports a regrasp every 0.1 s (regrasp 1 from
/// the start) with the last 50 ms of each a "slip phase".
struct Scripted {
    hold: PinchHold,
    release_s: f64,
    time_s: f64,
}

impl HandController for Scripted {
    fn period_s(&self) -> f32 {
        1e-3
    }

    fn update(
        &mut self,
        time_s: f64,
        sensors: &JointSensors,
    ) -> Result<[[f32; 3]; 3], ControllerError> {
        self.time_s = time_s;
        Ok(if time_s < self.release_s {
            self.hold.torques(sensors)
        } else {
            [[0.0; 3]; 3]
        })
    }

    fn progress(&self) -> Progress {
        let regrasp = (self.time_s / 0.1).floor() as u32 + 1;
        let in_slip = self.time_s % 0.1 >= 0.05;
        Progress {
            regrasp,
            slip_phase: in_slip.then_some(SlipLabels {
                pusher: 1,
                fixed: 0,
                disturbance: 2,
            }),
            ..Progress::default()
        }
    }
}

#[test]
fn letting_go_under_gravity_is_a_named_drop_and_regrasps_are_recorded() {
    let mut config = SimConfig::for_mode(Mode::Planar);
    // Along the faces, so that friction carries the weight while held.
    config.physics.gravity_m_s2 = [-9.81, 0.0, 0.0];
    let scene = Scene::new(&config).unwrap();
    let gains = PinchGains {
        normal_stiffness: [100.0, 0.0, 0.0],
        tangential_stiffness: 800.0,
        ..PinchGains::default()
    };
    let hold = PinchHold::new(scene.setup(), config.hand.layout, gains);
    let controller = Scripted {
        hold,
        release_s: 0.35,
        time_s: 0.0,
    };
    let mut sim = Simulation::new(&config, controller, FailureLimits::default()).unwrap();
    let s = sim.run(2.0, usize::MAX);
    let failure = s.failure.clone().expect("the bar falls");
    assert_eq!(failure.mode, FailureMode::Dropped, "{failure}");
    assert!(failure.time_s > 0.35 && failure.time_s < 0.6, "{failure}");
    // Regrasps 1-3 completed while held; each had a slip phase, in which
    // the held bar turned nothing and no finger slid.
    assert_eq!(s.regrasps.len(), 4, "{:?}", s.regrasps);
    for (k, r) in s.regrasps.iter().take(3).enumerate() {
        assert_eq!(r.index, k as u32 + 1);
        assert!((r.end_s - r.start_s - 0.1).abs() < 0.011, "{r:?}");
        assert!(
            r.rotation_deg.abs() < 0.5 && r.slip_phase_rotation_deg.abs() < 0.5,
            "{r:?}"
        );
        assert!(r.slide_m.iter().all(|&d| d < 2e-4), "{r:?}");
        assert_eq!(
            r.labels,
            Some(SlipLabels {
                pusher: 1,
                fixed: 0,
                disturbance: 2
            })
        );
        assert_eq!(r.slipped_finger, None, "{r:?}");
        // A still grasp is no Figure 2-3 rotation: the pusher sticks, so
        // eq 13 has nothing to predict.
        assert!(r.predicted_slip_rotation_deg.is_err(), "{r:?}");
    }
    // Regrasp 4 let go in its slip phase: the bar slid out through the
    // fingers (the slide is measured while a finger still touches), more
    // than any held regrasp let it. How far it slides before contact is
    // lost is below SLIP_THRESHOLD_M on some runs, so the test does not
    // ask for a named slipping finger.
    let last = &s.regrasps[3];
    assert!(last.slide_m.iter().any(|&d| d > 3e-4), "{last:?}");
    assert!(last.position_m[0] < -0.005, "{last:?}");
}

#[test]
fn a_zero_controller_period_is_a_configuration_error() {
    struct Bad;
    impl HandController for Bad {
        fn period_s(&self) -> f32 {
            0.0
        }
        fn update(&mut self, _: f64, _: &JointSensors) -> Result<[[f32; 3]; 3], ControllerError> {
            Ok([[0.0; 3]; 3])
        }
    }
    let e = Simulation::new(&SimConfig::default(), Bad, FailureLimits::default())
        .err()
        .unwrap();
    assert_eq!(
        e.to_string(),
        "controller.period_s = 0: must be finite and > 0"
    );
}
