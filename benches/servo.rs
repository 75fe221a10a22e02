//! One servo tick of the three-finger spherical force servo (forward
//! kinematics, Jacobian, origin, spherical error, K_s, damping, J^T), and
//! the gait's update and the tendon layer's tension distribution around it.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector3;
use twirl::core::finger::StanfordJplHandLayout;
use twirl::core::spherical::SphericalSetpoint;
use twirl::servo::force_servo::{FingerSetpoint, ForceServo, HandInput, Origin, ServoConfig};
use twirl::servo::gait::{Gait, GaitConfig, Senses};
use twirl::servo::tendon::FingerTendons;

/// The pinch of the gait's travel phase: the thumb and finger 1 push toward
/// each other's fingertips, finger 2 holds about the bar's centre.
fn setpoints() -> [FingerSetpoint; 3] {
    let pinch = SphericalSetpoint {
        r_o: 0.06,
        theta_o: 1.5,
        phi_o: core::f32::consts::FRAC_PI_2,
        bias: Vector3::new(1.0, 0.0, 0.0),
        stiffness: Vector3::new(0.0, 800.0, 800.0),
        damping: 2.0,
    };
    let hold = SphericalSetpoint {
        r_o: 0.035,
        stiffness: Vector3::new(200.0, 200.0, 200.0),
        ..pinch
    };
    [
        FingerSetpoint::new(Origin::Fingertip(1), pinch),
        FingerSetpoint::new(Origin::Fingertip(0), pinch),
        FingerSetpoint::new(Origin::World(Vector3::zeros()), hold),
    ]
}

fn bench(c: &mut Criterion) {
    let layout = StanfordJplHandLayout::default();
    let servo = ForceServo::new(layout.hand().expect("default hand"), ServoConfig::default())
        .expect("default servo");
    let mut input = HandInput::new(layout.nominal_joint_angles(), [[0.1, -0.2, 0.3]; 3]);
    input.joint_angles[2][0] += 0.05;
    let setpoints = setpoints();
    c.bench_function("servo_tick_three_fingers", |b| {
        b.iter(|| servo.tick(black_box(&input), black_box(&setpoints)))
    });
    let pose = servo.sense(&input).expect("sense");
    let senses = Senses::from_pose(&pose);
    let config = GaitConfig {
        fingertip_radius_m: layout.dimensions.fingertip_radius,
        ..GaitConfig::default()
    };
    let gait = Gait::new(config, &senses).expect("gait");
    c.bench_function("gait_update", |b| {
        b.iter_batched_ref(
            || gait,
            |g| g.update(black_box(0.001), black_box(&senses)),
            criterion::BatchSize::SmallInput,
        )
    });
    let out = servo.tick(&input, &setpoints).expect("tick");
    let tendons = FingerTendons::default();
    c.bench_function("tendon_tensions_three_fingers", |b| {
        b.iter(|| out.torques().map(|tau| tendons.tensions(black_box(&tau))))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
