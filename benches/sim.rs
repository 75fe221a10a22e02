//! Simulator speed at the fixed 1 ms step, reported by criterion as steps
//! per second (throughput in elements/s: one element is one step; the
//! real-time factor is that number / 1000).
//!
//! Each bench runs three scenes: `planar` (the default planar scene: the
//! bar locked to the plane in rapier3d), `planar rapier2d` (planar mode in
//! rapier2d, `physics.planar_engine = "rapier2d"`) and `3d`.
//!
//! - `physics step`: `Scene::step` (rapier's pipeline and the joint
//!   torques) on those scenes while the
//!   Jacobian-transpose pinch holds the bar, with the pinch's torques
//!   (under 1 % of a step); and on the two rapier3d scenes with each
//!   fingertip contact solved twice, as before twirl dropped the distal
//!   link's duplicate (`physics.dedupe_fingertip_contacts = false`), so
//!   the lever's ratio is measured in one process.
//! - after criterion (with `--bench`): the same pair in lockstep, each
//!   rapier3d scene with its fingertip contacts solved once and twice
//!   stepped in alternating blocks of 250 steps, 20 blocks each, and the
//!   median of the blocks' time ratios printed: the machine's load moves
//!   both alike, which criterion's one-after-the-other groups do not.
//! - `full loop step`: `Simulation::step` with the same pinch as
//!   controller: joint sensors, controller, physics, bar tracker, contact
//!   ground truth, regrasp record and failure monitor.
//! - `twirl, first second`: the full loop with twirl-servo's force servo
//!   and gait over the first 1,000 steps of the default twirl (lift,
//!   travel and landing), from a freshly built scene each sample; a run
//!   that fails before 1,000 steps (3D, at the time of writing, after
//!   about 560) is timed per step it took.
//!
//! The pinch scenes are settled for 200 steps first: a loaded grasp is the
//! steady state, and the pinch benches assert that the hold did not fail,
//! so that no figure comes from steps a failed run skipped.
//!
//! Time is this thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`) on Unix,
//! wall time elsewhere: the 2-core
//! machines these run on are shared, and at a load average of 13 wall
//! time measured a quarter of the simulator's speed. CPU time still
//! carries the slowdown of caches shared with other work.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::measurement::WallTime;
use criterion::{Criterion, Throughput, criterion_group};
use twirl::servo::gait::GaitConfig;
use twirl::sim::{
    FailureLimits, Mode, PinchGains, PinchHold, PlanarEngine, Scene, SimConfig, Simulation,
    TwirlController,
};

const SETTLE_STEPS: usize = 200;
const TWIRL_STEPS: u64 = 1000;

/// A clock of this thread's CPU time, or of wall time where the system
/// does not report it.
#[derive(Clone, Copy)]
enum Clock {
    ThreadCpu,
    Wall(Instant),
}

impl Clock {
    fn new() -> Self {
        if thread_cpu().is_some() {
            Clock::ThreadCpu
        } else {
            Clock::Wall(Instant::now())
        }
    }

    fn now(self) -> Duration {
        match self {
            Clock::ThreadCpu => thread_cpu().unwrap_or_default(),
            Clock::Wall(origin) => origin.elapsed(),
        }
    }
}

/// Time this thread has run on a CPU.
#[cfg(unix)]
fn thread_cpu() -> Option<Duration> {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid timespec for the call to write.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    let (Ok(s), Ok(ns)) = (u64::try_from(ts.tv_sec), u32::try_from(ts.tv_nsec)) else {
        return None;
    };
    (rc == 0).then(|| Duration::new(s, ns))
}

#[cfg(not(unix))]
fn thread_cpu() -> Option<Duration> {
    None
}

/// The benched scenes, by name: both planar engines and 3D, defaults
/// otherwise.
fn scenes() -> [(&'static str, SimConfig); 3] {
    let mut planar2d = SimConfig::for_mode(Mode::Planar);
    planar2d.physics.planar_engine = PlanarEngine::Rapier2d;
    [
        ("planar", SimConfig::for_mode(Mode::Planar)),
        ("planar rapier2d", planar2d),
        ("3d", SimConfig::for_mode(Mode::ThreeD)),
    ]
}

fn pinch(scene: &Scene, config: &SimConfig) -> PinchHold {
    PinchHold::new(scene.setup(), config.hand.layout, PinchGains::default())
}

/// A group of one-step benches (criterion's default measurement type;
/// `iter_custom` hands it the CPU time).
fn step_group<'a>(c: &'a mut Criterion, name: &str) -> criterion::BenchmarkGroup<'a, WallTime> {
    let mut group = c.benchmark_group(name);
    group.throughput(Throughput::Elements(1));
    group
}

/// `iters` calls of `step`, timed by `clock`.
fn time_steps(clock: Clock, iters: u64, mut step: impl FnMut()) -> Duration {
    let start = clock.now();
    for _ in 0..iters {
        step();
    }
    clock.now() - start
}

/// The rapier3d scenes with the distal link's contacts inside the
/// fingertip kept: each fingertip contact solved twice.
fn duplicate_contact_scenes() -> [(&'static str, SimConfig); 2] {
    let twice = |mode| {
        let mut c = SimConfig::for_mode(mode);
        c.physics.dedupe_fingertip_contacts = Some(false);
        c
    };
    [
        (
            "planar, fingertip contacts solved twice",
            twice(Mode::Planar),
        ),
        ("3d, fingertip contacts solved twice", twice(Mode::ThreeD)),
    ]
}

fn physics_step(c: &mut Criterion) {
    let mut group = step_group(c, "physics step");
    let clock = Clock::new();
    for (name, config) in scenes().into_iter().chain(duplicate_contact_scenes()) {
        let mut scene = Scene::new(&config).expect("default scene");
        let hold = pinch(&scene, &config);
        let start = scene.bar_pose().position;
        for _ in 0..SETTLE_STEPS {
            scene.set_joint_torques(&hold.torques(&scene.joint_sensors()));
            scene.step();
        }
        group.bench_function(name, |b| {
            b.iter_custom(|iters| {
                time_steps(clock, iters, || {
                    scene.set_joint_torques(&hold.torques(&scene.joint_sensors()));
                    scene.step();
                })
            })
        });
        let moved = (scene.bar_pose().position - start).norm();
        assert!(moved < 1e-3, "{name}: the bar left the grasp");
    }
    group.finish();
}

fn full_loop_step(c: &mut Criterion) {
    let mut group = step_group(c, "full loop step");
    let clock = Clock::new();
    for (name, config) in scenes() {
        let scene = Scene::new(&config).expect("default scene");
        let hold = pinch(&scene, &config);
        let mut sim =
            Simulation::new(&config, hold, FailureLimits::default()).expect("default scene");
        for _ in 0..SETTLE_STEPS {
            sim.step();
        }
        group.bench_function(name, |b| {
            b.iter_custom(|iters| time_steps(clock, iters, || sim.step()))
        });
        assert_eq!(sim.failure(), None, "{name}");
    }
    group.finish();
}

fn twirl_first_second(c: &mut Criterion) {
    let mut group = c.benchmark_group("twirl, first second");
    let clock = Clock::new();
    group.throughput(Throughput::Elements(TWIRL_STEPS));
    group.sample_size(10);
    for (name, config) in scenes() {
        let build = || {
            let scene = Scene::new(&config).expect("default scene");
            let controller =
                TwirlController::for_scene(&scene, &config, GaitConfig::default(), 1e-3)
                    .expect("default controller");
            Simulation::new(&config, controller, FailureLimits::default()).expect("default scene")
        };
        group.bench_function(name, |b| {
            b.iter_custom(|iters| {
                let mut timed = Duration::ZERO;
                for _ in 0..iters {
                    let mut sim = build();
                    let start = clock.now();
                    while sim.failure().is_none() && sim.scene().steps() < TWIRL_STEPS {
                        sim.step();
                    }
                    let elapsed = clock.now() - start;
                    black_box(sim.tracker().rotation());
                    // A run that fails early is timed per step it took.
                    let steps = sim.scene().steps().max(1);
                    timed += elapsed.mul_f64(TWIRL_STEPS as f64 / steps as f64);
                }
                timed
            })
        });
    }
    group.finish();
}

/// A settled pinch scene: the scene and its hold.
fn settled(config: &SimConfig) -> (Scene, PinchHold) {
    let mut scene = Scene::new(config).expect("default scene");
    let hold = pinch(&scene, config);
    for _ in 0..SETTLE_STEPS {
        scene.set_joint_torques(&hold.torques(&scene.joint_sensors()));
        scene.step();
    }
    (scene, hold)
}

/// The lockstep ratio of one physics step with each fingertip contact
/// solved once to one with it solved twice (see the module docs).
fn dedupe_lockstep() {
    const BLOCK: usize = 250;
    const BLOCKS: usize = 20;
    let clock = Clock::new();
    let rapier3d =
        |c: &SimConfig| c.mode == Mode::ThreeD || c.physics.planar_engine == PlanarEngine::Rapier3d;
    for (name, once_config) in scenes().into_iter().filter(|(_, c)| rapier3d(c)) {
        let mut twice_config = once_config.clone();
        twice_config.physics.dedupe_fingertip_contacts = Some(false);
        let mut once = settled(&once_config);
        let mut twice = settled(&twice_config);
        let block = |(scene, hold): &mut (Scene, PinchHold)| {
            time_steps(clock, BLOCK as u64, || {
                scene.set_joint_torques(&hold.torques(&scene.joint_sensors()));
                scene.step();
            })
        };
        let mut ratios = Vec::with_capacity(BLOCKS);
        let (mut t_once, mut t_twice) = (Duration::ZERO, Duration::ZERO);
        for _ in 0..BLOCKS {
            let a = block(&mut once);
            let b = block(&mut twice);
            t_once += a;
            t_twice += b;
            ratios.push(b.as_secs_f64() / a.as_secs_f64());
        }
        ratios.sort_by(f64::total_cmp);
        let per_step = |t: Duration| t.as_secs_f64() * 1e6 / (BLOCK * BLOCKS) as f64;
        println!(
            "physics step/{name}, lockstep: solved once {:.1} us, twice {:.1} us; \
             twice/once median {:.3} (blocks {:.3} to {:.3})",
            per_step(t_once),
            per_step(t_twice),
            ratios[BLOCKS / 2],
            ratios[0],
            ratios[BLOCKS - 1]
        );
    }
}

criterion_group!(benches, physics_step, full_loop_step, twirl_first_second);

fn main() {
    benches();
    if std::env::args().any(|a| a == "--bench") {
        dedupe_lockstep();
    }
    Criterion::default().configure_from_args().final_summary();
}
