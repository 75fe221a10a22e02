//! Physics speed at the fixed 1 ms step: one step of the whole scene (bar,
//! three 3-link multibody fingers) with the Jacobian-transpose pinch
//! computed every step, planar and 3D. Steps per second = 1 / time per
//! iteration; the real-time factor at 1 ms is steps/s / 1000.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use twirl_sim::{Mode, PinchGains, PinchHold, Scene, SimConfig};

fn step(c: &mut Criterion) {
    for mode in [Mode::Planar, Mode::ThreeD] {
        let config = SimConfig::for_mode(mode);
        let mut scene = Scene::new(&config).unwrap();
        let hold = PinchHold::new(scene.setup(), config.hand.layout, PinchGains::default());
        // Settle the contacts first: a loaded grasp is the steady state.
        for _ in 0..200 {
            scene.set_joint_torques(&hold.torques(&scene.joint_sensors()));
            scene.step();
        }
        c.bench_function(&format!("scene step with pinch, {mode}"), |b| {
            b.iter(|| {
                scene.set_joint_torques(&hold.torques(&scene.joint_sensors()));
                scene.step();
                black_box(scene.bar_pose())
            })
        });
    }
}

criterion_group!(benches, step);
criterion_main!(benches);
