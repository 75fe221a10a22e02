//! The joint sensors' bias and noise (`hand.joint_sensors`): a bias shows
//! in the sensed angles exactly, the noise has the configured statistics
//! and is the same for the same seed, a controller sees the error, and with
//! the table absent (or all zero) the run is unchanged bit for bit.

use twirl_sim::{
    FailureLimits, JointSensorConfig, JointSensorModel, JointSensors, PinchGains, PinchHold, Scene,
    SimConfig, Simulation,
};

fn pinch(config: &SimConfig) -> PinchHold {
    let scene = Scene::new(config).unwrap();
    PinchHold::new(scene.setup(), config.hand.layout, PinchGains::default())
}

/// The bar's pose and the sensed joints after `steps` of the pinch hold.
fn run(config: &SimConfig, steps: usize) -> (Vec<[f32; 7]>, JointSensors) {
    let mut sim = Simulation::new(config, pinch(config), FailureLimits::default()).unwrap();
    let mut poses = Vec::new();
    for _ in 0..steps {
        sim.step();
        let pose = sim.scene().bar_pose().isometry();
        let (t, r) = (pose.translation.vector, pose.rotation.coords);
        poses.push([t.x, t.y, t.z, r.x, r.y, r.z, r.w]);
    }
    (poses, sim.scene().joint_sensors())
}

#[test]
fn a_bias_shows_in_the_sensed_angles_exactly_and_the_controller_acts_on_it() {
    let mut config = SimConfig::default();
    let mut sensors = JointSensorConfig::default();
    sensors.angle_bias_deg[1][2] = 1.0;
    sensors.velocity_bias_deg_s[0][0] = -2.0;
    config.hand.joint_sensors = Some(sensors);
    let mut sim = Simulation::new(&config, pinch(&config), FailureLimits::default()).unwrap();
    for step in 0..100 {
        let scene = sim.scene();
        let (sensed, truth) = (scene.joint_sensors(), scene.true_joint_state());
        for f in 0..3 {
            for j in 0..3 {
                let angle = if (f, j) == (1, 2) {
                    1.0f32.to_radians()
                } else {
                    0.0
                };
                let speed = if (f, j) == (0, 0) {
                    (-2.0f32).to_radians()
                } else {
                    0.0
                };
                assert_eq!(sensed.angles[f][j], truth.angles[f][j] + angle, "{step}");
                assert_eq!(
                    sensed.velocities[f][j],
                    truth.velocities[f][j] + speed,
                    "{step}"
                );
            }
        }
        sim.step();
    }
    // The hold servoes on what it reads: the bar ends elsewhere.
    let (biased, _) = run(&config, 200);
    let (exact, _) = run(&SimConfig::default(), 200);
    assert_ne!(biased.last(), exact.last());
}

#[test]
fn the_noise_has_its_standard_deviation_and_no_mean_and_repeats_with_the_seed() {
    let config = JointSensorConfig {
        angle_noise_deg: 0.5,
        velocity_noise_deg_s: 3.0,
        ..JointSensorConfig::default()
    };
    let model = JointSensorModel::new(&config, 11);
    let truth = JointSensors::default();
    let steps = 4000u64;
    let (mut angles, mut speeds) = (Vec::new(), Vec::new());
    for step in 0..steps {
        let r = model.read(&truth, step);
        angles.extend(r.angles.iter().flatten().copied());
        speeds.extend(r.velocities.iter().flatten().copied());
        // The same step reads the same.
        assert_eq!(model.read(&truth, step), r);
    }
    for (samples, sigma) in [
        (&angles, 0.5f32.to_radians()),
        (&speeds, 3.0f32.to_radians()),
    ] {
        let n = samples.len() as f64;
        let mean = samples.iter().map(|x| f64::from(*x)).sum::<f64>() / n;
        let var = samples
            .iter()
            .map(|x| (f64::from(*x) - mean).powi(2))
            .sum::<f64>()
            / n;
        let sigma = f64::from(sigma);
        // 36 000 samples: the mean within 4 standard errors, the standard
        // deviation within 2 %.
        assert!(mean.abs() < 4.0 * sigma / n.sqrt(), "{mean} {sigma}");
        assert!(
            (var.sqrt() / sigma - 1.0).abs() < 0.02,
            "{} {sigma}",
            var.sqrt()
        );
    }
    // Successive steps are independent: their correlation is near zero.
    let lag: f64 = angles
        .windows(10)
        .map(|w| f64::from(w[0]) * f64::from(w[9]))
        .sum::<f64>()
        / (angles.len() as f64 * f64::from(0.5f32.to_radians()).powi(2));
    assert!(lag.abs() < 0.03, "{lag}");
    // Same seed, same readings; another seed, others.
    let again = JointSensorModel::new(&config, 11);
    let other = JointSensorModel::new(&config, 12);
    assert_eq!(again.read(&truth, 7), model.read(&truth, 7));
    assert_ne!(other.read(&truth, 7), model.read(&truth, 7));
}

#[test]
fn a_random_bias_is_drawn_once_from_the_seed() {
    let config = JointSensorConfig {
        angle_bias_spread_deg: 1.0,
        ..JointSensorConfig::default()
    };
    let model = JointSensorModel::new(&config, 3);
    let bias = model.angle_bias_rad();
    assert!(
        bias.iter()
            .flatten()
            .all(|b| *b != 0.0 && b.abs() < 5f32.to_radians())
    );
    // Fixed through the run: every step reads the same bias.
    let truth = JointSensors::default();
    assert_eq!(model.read(&truth, 0).angles, bias);
    assert_eq!(model.read(&truth, 999).angles, bias);
    assert_eq!(JointSensorModel::new(&config, 3).angle_bias_rad(), bias);
    assert_ne!(JointSensorModel::new(&config, 4).angle_bias_rad(), bias);
}

#[test]
fn off_or_all_zero_the_run_is_unchanged_bit_for_bit() {
    let off = SimConfig::default();
    assert_eq!(off.hand.joint_sensors, None);
    let mut zero = off.clone();
    zero.hand.joint_sensors = Some(JointSensorConfig::default());
    let (a, sa) = run(&off, 200);
    let (b, sb) = run(&zero, 200);
    assert_eq!(a, b);
    assert_eq!(sa, sb);
    let scene = Scene::new(&off).unwrap();
    assert_eq!(scene.joint_sensors(), scene.true_joint_state());
    // The seed alone changes nothing without noise.
    let mut seeded = zero.clone();
    seeded.seed = 99;
    assert_eq!(run(&seeded, 200).0, a);
}

#[test]
fn bad_fields_are_named_with_their_value() {
    type Edit = fn(&mut JointSensorConfig);
    let cases: [(Edit, &str, &str); 4] = [
        (
            |c| c.angle_bias_deg[2][1] = f32::NAN,
            "hand.joint_sensors.angle_bias_deg[2][1]",
            "NaN",
        ),
        (
            |c| c.angle_noise_deg = -0.1,
            "hand.joint_sensors.angle_noise_deg",
            "-0.1",
        ),
        (
            |c| c.velocity_noise_deg_s = f32::INFINITY,
            "hand.joint_sensors.velocity_noise_deg_s",
            "inf",
        ),
        (
            |c| c.angle_bias_spread_deg = -1.0,
            "hand.joint_sensors.angle_bias_spread_deg",
            "-1",
        ),
    ];
    for (edit, field, value) in cases {
        let mut sensors = JointSensorConfig::default();
        edit(&mut sensors);
        let mut config = SimConfig::default();
        config.hand.joint_sensors = Some(sensors);
        let e = config.validate_fields().unwrap_err();
        assert_eq!((e.field.as_str(), e.value.as_str()), (field, value), "{e}");
        assert!(Scene::new(&config).is_err());
    }
}
