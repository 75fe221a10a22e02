//! Joint limits in the simulator (`hand.joint_limits_deg`): a finger driven
//! past a limit stops at it in rapier, in every engine, and is reported at
//! it; a first grasp outside the limits, or a bad limit, is refused naming
//! the field.

use twirl_core::finger::LimitSide;
use twirl_sim::{HandLayoutKind, JOINT_LIMIT_TOLERANCE_RAD, Mode, PlanarEngine, Scene, SimConfig};

/// The scenes: planar in rapier3d and rapier2d, the 3D Stanford/JPL finger.
fn scenes() -> Vec<(&'static str, SimConfig)> {
    let planar = SimConfig::default();
    let mut planar2d = SimConfig::default();
    planar2d.physics.planar_engine = PlanarEngine::Rapier2d;
    let spatial = SimConfig::for_layout(Mode::ThreeD, HandLayoutKind::Axial);
    vec![
        ("rapier3d planar", planar),
        ("rapier2d planar", planar2d),
        ("3d axial", spatial),
    ]
}

/// Fingertips 5 mm off the bar: free fingers.
fn free(mut c: SimConfig) -> SimConfig {
    c.hand.placement_offset_m = [[0.0, -0.005, 0.0], [0.0, 0.005, 0.0], [0.0, 0.005, 0.0]];
    c
}

/// Drives finger `f`'s joint `j` with `torque` for `steps`; its last angle.
fn drive(config: &SimConfig, f: usize, j: usize, torque: f32, steps: usize) -> (Scene, f32) {
    let mut scene = Scene::new(config).unwrap();
    let mut tau = [[0.0; 3]; 3];
    tau[f][j] = torque;
    scene.set_joint_torques(&tau);
    for _ in 0..steps {
        scene.step();
    }
    let q = scene.true_joint_state().angles[f][j];
    (scene, q)
}

/// The finger whose joint `j` starts highest (`highest`) or lowest.
fn extreme(q0: &[[f32; 3]; 3], j: usize, highest: bool) -> usize {
    let mut order = [0, 1, 2];
    order.sort_by(|a, b| q0[*a][j].total_cmp(&q0[*b][j]));
    if highest { order[2] } else { order[0] }
}

#[test]
fn a_finger_driven_past_a_limit_stops_at_it_and_is_reported() {
    for (name, config) in scenes() {
        let config = free(config);
        let q0 = Scene::new(&config).unwrap().setup().initial_joint_angles;
        for j in [0usize, 1, 2] {
            // The same limits for every finger: 5 degrees past the highest
            // and the lowest start.
            let (top, bottom) = (extreme(&q0, j, true), extreme(&q0, j, false));
            let upper = q0[top][j].to_degrees() + 5.0;
            let lower = q0[bottom][j].to_degrees() - 5.0;
            // Unlimited, the torque turns the joint well past 5 degrees.
            let (_, unlimited) = drive(&config, top, j, 5e-3, 300);
            assert!(
                unlimited - q0[top][j] > 10f32.to_radians(),
                "{name} joint {}: only {} deg",
                j + 1,
                (unlimited - q0[top][j]).to_degrees()
            );
            let mut limits = [[-180.0f32, 180.0]; 3];
            limits[j] = [lower, upper];
            let mut limited = config.clone();
            limited.hand.joint_limits_deg = Some(limits);
            let (scene, q) = drive(&limited, top, j, 5e-3, 300);
            let past = q.to_degrees() - upper;
            assert!(
                past.abs() < 0.1,
                "{name} finger {top} joint {}: {past} deg from the limit",
                j + 1
            );
            assert!(past.to_radians() < JOINT_LIMIT_TOLERANCE_RAD);
            assert_eq!(scene.joints_at_limit()[top][j], LimitSide::Upper, "{name}");
            let mut at = [false; 3];
            at[top] = true;
            assert_eq!(scene.fingers_at_limit(), at, "{name}");
            // The other way, to the lower limit.
            let (scene, q) = drive(&limited, bottom, j, -5e-3, 300);
            assert!(
                (q.to_degrees() - lower).abs() < 0.1,
                "{name} finger {bottom} joint {}: {} deg from the limit",
                j + 1,
                q.to_degrees() - lower
            );
            assert_eq!(
                scene.joints_at_limit()[bottom][j],
                LimitSide::Lower,
                "{name}"
            );
        }
        // At rest inside its limits, nothing is reported.
        let mut limited = config.clone();
        limited.hand.joint_limits_deg = Some([[-180.0, 180.0]; 3]);
        let scene = Scene::new(&limited).unwrap();
        assert_eq!(scene.fingers_at_limit(), [false; 3], "{name}");
    }
}

#[test]
fn a_first_grasp_outside_the_limits_and_bad_limits_are_refused() {
    let mut config = SimConfig::default();
    let q0 = Scene::new(&config).unwrap().setup().initial_joint_angles[0];
    let mut limits = [[-180.0f32, 180.0]; 3];
    limits[2] = [q0[2].to_degrees() + 1.0, 180.0];
    config.hand.joint_limits_deg = Some(limits);
    let e = Scene::new(&config).err().unwrap();
    assert_eq!(e.field, "hand.joint_limits_deg[2]", "{e}");
    assert!(e.to_string().contains("first grasp"), "{e}");
    for (limits, field, value) in [
        (
            [[-190.0, 0.0], [0.0, 1.0], [0.0, 1.0]],
            "hand.joint_limits_deg[0][0]",
            "-190",
        ),
        (
            [[0.0, 1.0], [5.0, 1.0], [0.0, 1.0]],
            "hand.joint_limits_deg[1][1]",
            "1",
        ),
        (
            [[0.0, 1.0], [0.0, 1.0], [0.0, f32::NAN]],
            "hand.joint_limits_deg[2][1]",
            "NaN",
        ),
    ] {
        let mut c = SimConfig::default();
        c.hand.joint_limits_deg = Some(limits);
        let e = c.validate_fields().unwrap_err();
        assert_eq!((e.field.as_str(), e.value.as_str()), (field, value), "{e}");
    }
}
