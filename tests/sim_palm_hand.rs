//! The Stanford/JPL hand on one palm in the simulator
//! (`hand.layout = "stanford_jpl"`): rapier's chains are twirl-core's
//! at the first grasp, every fingertip lies along the bar on its face with
//! the fingers' joint 1 axes outside the bar, the joint limits are on, and
//! the pinch holds the bar.

use nalgebra::Vector3;
use twirl_core::finger::StanfordJplPalmLayout;
use twirl_sim::{
    BarTracker, FailureLimits, HandLayoutKind, Mode, PinchGains, PinchHold, Scene, SimConfig,
    Simulation,
};

fn palm() -> SimConfig {
    SimConfig::for_layout(Mode::ThreeD, HandLayoutKind::StanfordJpl)
}

#[test]
fn the_first_grasp_lays_each_fingertip_along_the_bar_within_the_limits() {
    let config = palm();
    assert_eq!(config.bar.length_m, 0.08);
    let layout = StanfordJplPalmLayout::default();
    let scene = Scene::new(&config).unwrap();
    let setup = scene.setup();
    let t = layout.middle_link_tilt().unwrap();
    let limits = config.hand.joint_limits().unwrap();
    for f in 0..3 {
        let q = setup.initial_joint_angles[f];
        assert!(q[0].abs() < 1e-4 && (q[1] - t).abs() < 1e-4 && (q[2] + t).abs() < 1e-4);
        limits.check(&q).unwrap();
        let finger = &setup.geometry.fingers[f];
        let k = finger.kinematics(&q).unwrap();
        assert!(
            (k.distal_direction + Vector3::z()).norm() < 1e-4,
            "finger {f}"
        );
        // rapier's chain is twirl-core's.
        assert!((scene.tip_position(f) - k.tip).norm() < 1e-5, "finger {f}");
        // One palm, above the bar's end; joint 1 outside the bar.
        assert!((finger.base_position.z - layout.palm_height).abs() < 1e-5);
        assert!(k.joint_positions[2].z > 0.5 * config.bar.length_m);
        let b = finger.base_position;
        assert!(Vector3::new(b.x, b.y, 0.0).norm() > 0.03, "finger {f}");
    }
    assert_eq!(scene.fingers_at_limit(), [false; 3]);
}

/// In both modes: planar mode (rapier3d with the bar held to the twirling
/// plane) takes this hand as it takes any, the bar then unable to yaw.
#[test]
fn the_pinch_holds_the_bar_on_the_palm_hand() {
    for mode in [Mode::ThreeD, Mode::Planar] {
        pinch_holds(SimConfig { mode, ..palm() });
    }
}

fn pinch_holds(config: SimConfig) {
    let scene = Scene::new(&config).unwrap();
    let hold = PinchHold::new(scene.setup(), config.hand.layout, PinchGains::default());
    let mut sim = Simulation::new(&config, hold, FailureLimits::default()).unwrap();
    let mut tracker = BarTracker::new(&sim.scene().bar_pose());
    for _ in 0..500 {
        sim.step();
        tracker.update(&sim.scene().bar_pose());
    }
    assert_eq!(sim.failure(), None);
    for (f, c) in sim.scene().contacts().iter().enumerate() {
        assert!(c.touching, "{}: finger {f}", config.mode);
    }
    assert!(
        tracker.max_translation() < 1e-3,
        "moved {} mm",
        tracker.max_translation() * 1e3
    );
    assert!(tracker.rotation().to_degrees().abs() < 1.0);
    assert_eq!(sim.scene().fingers_at_limit(), [false; 3]);
}
