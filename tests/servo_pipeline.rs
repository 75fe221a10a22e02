//! The controller's layers together, as firmware or the simulator would
//! run them: fingertips from joint angles, the gait's set points, the
//! spherical servo's torques, tendon tensions.

use nalgebra::Vector3;
use twirl::core::finger::{ElbowBranch, PlanarHandLayout};
use twirl::servo::force_servo::{ForceServo, HandInput, ServoConfig};
use twirl::servo::gait::{Gait, GaitConfig, Phase, Roles, Senses};
use twirl::servo::tendon::FingerTendons;

#[test]
fn gait_servo_and_tendons_compose_on_the_planar_hand() {
    let layout = PlanarHandLayout::default();
    let hand = layout.hand().unwrap();
    let targets = layout.nominal_tip_targets();
    let q = [0, 1, 2].map(|f| {
        let (tip, dir) = targets[f];
        let finger = &hand.fingers[f];
        finger
            .inverse_kinematics_planar(&tip, &dir, ElbowBranch::Flexed)
            .or_else(|_| finger.inverse_kinematics_planar(&tip, &dir, ElbowBranch::Extended))
            .unwrap()
    });
    let servo = ForceServo::new(hand, ServoConfig::default()).unwrap();
    let input = HandInput::new(q, [[0.0; 3]; 3]);
    let pose = servo.sense(&input).unwrap();
    for (k, (tip, _)) in pose.kinematics.iter().zip(&targets) {
        assert!((k.tip - tip).norm() < 1e-5);
    }
    let senses = Senses::from_pose(&pose);
    let config = GaitConfig {
        fingertip_radius_m: layout.dimensions.fingertip_radius,
        ..GaitConfig::default()
    };
    let mut gait = Gait::new(config, &senses).unwrap();
    let tendons = FingerTendons::default();
    let dt = 0.002;
    // The hand held still: 0.2 s takes the gait through Lift into Travel.
    for tick in 1..=100 {
        let setpoints = gait.update(dt, &senses).unwrap();
        let out = servo.forces(&pose, None, &setpoints).unwrap();
        for torques in out.torques() {
            let tensions = tendons.tensions(&torques).unwrap();
            assert!(tensions.iter().all(|&t| t >= tendons.limits.min_n));
        }
        let status = gait.status();
        let Roles { h, p, q } = status.roles;
        if tick * 2 > 60 && status.phase == Phase::Lift {
            // Past the ramp: P and Q push 1 N toward each other, H pulls
            // off its (+y) face toward its lift target 6 mm up.
            let x = pose.fingertips();
            let chord = (x[q] - x[p]).normalize();
            assert!((out.fingers[p].force.dot(&chord) - 1.0).abs() < 1e-3);
            assert!((out.fingers[q].force.dot(&chord) + 1.0).abs() < 1e-3);
            let up = out.fingers[h].force.dot(&Vector3::y());
            assert!((up - 200.0 * 0.006).abs() < 0.05, "H pulls up {up} N");
        }
    }
    assert_eq!(gait.status().phase, Phase::Travel);
}
