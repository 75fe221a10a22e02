//! One servo tick of the three-finger spherical force servo (forward
//! kinematics, Jacobian, origin, spherical error, K_s, damping, J^T), and
//! the gait's update and the tendon layer's tension distribution around it.
//!
//! `plain_f32_reference` times the same tick written plainly
//! (reference/plain_f32.rs) on the same hand and inputs, in the same run;
//! `servo_tick_torques` is the fast tick with its set points checked anew
//! each tick (`CheckedSetpoints::new` + `ForceServo::tick_torques`), the
//! one to hold against it.
//!
//! The scheduler's own cost per base tick, with no tasks, on the fake clock
//! and on the `std` clock; then, outside criterion (it is a real-time run,
//! not a repeated measurement), the `std` runner at 1 kHz for
//! `JITTER_TICKS` base ticks with the servo tick as the 250 Hz group and the
//! tension distribution as the 1 kHz one, its release jitter and execution
//! percentiles printed (BENCHMARKS.md).

use std::hint::black_box;

use criterion::{Criterion, criterion_group};
use nalgebra::Vector3;
use twirl::core::finger::StanfordJplHandLayout;
use twirl::core::spherical::SphericalSetpoint;
use twirl::servo::force_servo::{
    CheckedSetpoints, FingerSetpoint, ForceServo, HandInput, Origin, ServoConfig,
};
use twirl::servo::gait::{Gait, GaitConfig, Senses};
use twirl::servo::runner::{Runner, RunnerConfig, StdClock};
use twirl::servo::scheduler::{
    FORCE_GROUP, ManualClock, MonotonicClock, Release, Scheduler, SchedulerConfig, TENDON_GROUP,
};
use twirl::servo::tendon::FingerTendons;

#[path = "reference/plain_f32.rs"]
mod plain_f32;

/// The hand's fingers as the plain reference's arrays.
fn plain_fingers(hand: &twirl::core::finger::HandGeometry) -> [plain_f32::Finger; 3] {
    hand.fingers.map(|f| {
        let m = f.base_rotation.matrix();
        plain_f32::Finger {
            base_position: f.base_position.into(),
            base_rotation: [0, 1, 2].map(|r| [m[(r, 0)], m[(r, 1)], m[(r, 2)]]),
            axes: f.joints.map(|j| j.axis.into()),
            links: f.joints.map(|j| j.link.into()),
        }
    })
}

/// A servo set point as the plain reference's (world axes, world damping).
fn plain_setpoint(s: &FingerSetpoint) -> plain_f32::Setpoint {
    let sp = &s.spherical;
    plain_f32::Setpoint {
        origin: match s.origin {
            Origin::World(p) => plain_f32::Origin::World(p.into()),
            Origin::Fingertip(j) => plain_f32::Origin::Fingertip(j),
            Origin::ObjectCentre => unreachable!("the benchmark's set points have no object"),
        },
        target: [sp.r_o, sp.theta_o, sp.phi_o],
        bias: sp.bias.into(),
        stiffness: sp.stiffness.into(),
        damping: sp.damping,
    }
}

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
    let mut fast = [[0.0; 3]; 3];
    let checked = CheckedSetpoints::new(&setpoints).expect("valid set points");
    servo
        .tick_torques(&input, &checked, &mut fast)
        .expect("fast tick");
    let servo_torques = servo.tick(&input, &setpoints).expect("tick").torques();
    for (a, b) in fast.iter().zip(&servo_torques) {
        assert!((Vector3::from(*a) - b).amax() < 1e-6, "{a:?} vs {b}");
    }
    c.bench_function("servo_tick_torques", |b| {
        b.iter(|| {
            let setpoints = black_box(&setpoints);
            let checked = CheckedSetpoints::new(setpoints)?;
            servo.tick_torques(black_box(&input), &checked, &mut fast)
        })
    });
    let fingers = plain_fingers(servo.hand());
    let plain_setpoints = setpoints.map(|s| plain_setpoint(&s));
    let max_force = servo.config().max_force_n;
    let plain = plain_f32::tick(
        &fingers,
        &input.joint_angles,
        &input.joint_velocities,
        &plain_setpoints,
        max_force,
    )
    .expect("finite torques");
    for (a, b) in plain.iter().zip(&servo_torques) {
        assert!((Vector3::from(*a) - b).amax() < 1e-5, "{a:?} vs {b}");
    }
    c.bench_function("plain_f32_reference", |b| {
        b.iter(|| {
            plain_f32::tick(
                black_box(&fingers),
                black_box(&input.joint_angles),
                black_box(&input.joint_velocities),
                black_box(&plain_setpoints),
                black_box(max_force),
            )
        })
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

/// The scheduler's cost per base tick with no tasks: the paper's two
/// groups, released on the grid (`now` the next release), on the fake
/// clock and on the `std` clock (whose reads for execution time and
/// jitter are most of it).
fn scheduler_overhead(c: &mut Criterion) {
    let mut none = |_: &Release| {};
    let manual = ManualClock::new(0);
    let mut scheduler = Scheduler::new(SchedulerConfig::paper(), &manual, 0).expect("paper");
    c.bench_function("scheduler_base_tick_fake_clock", |b| {
        b.iter(|| {
            let now = scheduler.next_release_ns();
            manual.set_ns(now);
            scheduler.tick(black_box(now), &mut none)
        })
    });
    let clock = StdClock::new();
    let mut scheduler = Scheduler::new(SchedulerConfig::paper(), clock, 0).expect("paper");
    c.bench_function("scheduler_base_tick_std_clock", |b| {
        b.iter(|| {
            let now = scheduler.next_release_ns();
            scheduler.tick(black_box(now), &mut none)
        })
    });
}

/// Base ticks of the 1 kHz real-time run (3 s).
const JITTER_TICKS: u64 = 3_000;

/// The `std` runner at 1 kHz (`SchedulerConfig::fast`: tension
/// distribution every tick, the servo tick every 4th), its percentiles
/// printed.
fn runner_jitter() {
    let layout = StanfordJplHandLayout::default();
    let servo = ForceServo::new(layout.hand().expect("default hand"), ServoConfig::default())
        .expect("default servo");
    let input = HandInput::new(layout.nominal_joint_angles(), [[0.1, -0.2, 0.3]; 3]);
    let setpoints = setpoints();
    let tendons = FingerTendons::default();
    let mut torques = [[0.0; 3]; 3];
    let mut tensions = 0.0;
    let mut tasks = |release: &Release| match release.group {
        FORCE_GROUP => {
            if let Ok(checked) = CheckedSetpoints::new(&setpoints) {
                black_box(servo.tick_torques(&input, &checked, &mut torques).is_ok());
            }
        }
        TENDON_GROUP => {
            for tau in &torques {
                if let Ok(t) = tendons.tensions(&Vector3::from(*tau)) {
                    tensions += black_box(t).sum();
                }
            }
        }
        _ => {}
    };
    let clock = StdClock::new();
    let first = clock.now_ns() + 1_000_000;
    let scheduler = Scheduler::new(SchedulerConfig::fast(), clock, first).expect("fast");
    let mut runner = Runner::new(scheduler, RunnerConfig::default());
    runner.run_ticks(&mut tasks, JITTER_TICKS);
    black_box(tensions);
    println!(
        "std runner at 1 kHz, {JITTER_TICKS} base ticks (group 0 tension distribution 1 kHz, group 1 servo tick 250 Hz):"
    );
    println!("{}", runner.report());
}

criterion_group!(benches, bench, scheduler_overhead);

fn main() {
    benches();
    if std::env::args().any(|a| a == "--bench") {
        runner_jitter();
    }
    Criterion::default().configure_from_args().final_summary();
}
