//! The 3D hand (twirl-core's `AxialHandLayout`) in rapier: line contacts
//! hold the bar against a twisting moment about the pinch axis, a point
//! pinch lets it yaw (the paper's failure, section 3).

mod support;

use nalgebra::Vector3;
use support::two_finger_pinch;
use twirl_sim::{
    BarTracker, FingertipShape, HandLayoutKind, Mode, PinchGains, PinchHold, Scene, SimConfig,
};

/// A moment about the pinch axis (world y, thumb on -y, fingers on +y), N m:
/// 2 mN m, a tenth of what the two 70 mm line contacts can resist at 1 N
/// and mu 0.5 (uniform pressure: mu N L / 4 each, 8.75 mN m).
const TWIST_NM: f32 = 2e-3;

/// Holds for `steps` ms under the twist; the tracker of the bar's motion.
fn hold(config: &SimConfig, shape: FingertipShape, gains: PinchGains, steps: usize) -> BarTracker {
    // The shape as a run's configuration gives it, through Scene::new.
    let mut config = config.clone();
    config.hand.fingertip_shape = shape;
    let mut scene = Scene::new(&config).unwrap();
    let hold = PinchHold::new(scene.setup(), config.hand.layout, gains);
    let mut tracker = BarTracker::new(&scene.bar_pose());
    for k in 0..steps {
        // Let the contacts load up before the twist arrives.
        if k == 100 {
            scene.set_bar_moment(Vector3::new(0.0, TWIST_NM, 0.0));
        }
        scene.set_joint_torques(&hold.torques(&scene.joint_sensors()));
        scene.step();
        tracker.update(&scene.bar_pose());
    }
    tracker
}

#[test]
fn three_line_contacts_hold_the_bar_against_a_twist() {
    let config = SimConfig::for_layout(Mode::ThreeD, HandLayoutKind::Axial);
    let t = hold(&config, FingertipShape::Line, PinchGains::default(), 600);
    let tilt = t.max_tilt().to_degrees();
    assert!(tilt < 0.5, "yawed {tilt} degrees");
    assert!(
        t.max_translation() < 5e-4,
        "moved {} mm",
        t.max_translation() * 1e3
    );
}

#[test]
fn a_two_finger_line_pinch_holds_the_bar_against_a_twist() {
    let (config, gains) = two_finger_pinch(Mode::ThreeD, HandLayoutKind::Axial);
    let t = hold(&config, FingertipShape::Line, gains, 600);
    let tilt = t.max_tilt().to_degrees();
    assert!(tilt < 0.5, "yawed {tilt} degrees");
}

#[test]
fn a_two_finger_point_pinch_lets_the_bar_yaw() {
    // The same pinch with ball fingertips: two points carry no moment
    // about the line between them, and the bar turns out of the plane.
    let (config, gains) = two_finger_pinch(Mode::ThreeD, HandLayoutKind::Axial);
    let t = hold(&config, FingertipShape::Point, gains, 400);
    let tilt = t.max_tilt().to_degrees();
    assert!(tilt > 10.0, "yawed only {tilt} degrees");
}
