//! The servo's cost and results on a Cortex-M4F, measured under QEMU
//! (mps2-an386).
//!
//! Reads the golden cases (`golden.txt`, written by the host's
//! tests/servo_golden.rs), runs one servo tick on each (`tick::tick`: the
//! set points checked as they enter, then `ForceServo::tick_torques`) and
//! prints, by semihosting, each case's torques with fixed decimals or its
//! error, the instructions it took, and the largest count over the cases.
//! `run.sh` compares the torques with the file's f64 ones, the errors
//! with the file's word for word, and the largest count with its budget.
//! It also prints the cost of `sin_cos` (ours and libm's) and of the
//! checked `ForceServo::tick` on the first case, for comparison.

#![no_std]
#![no_main]

use core::hint::black_box;

use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hprintln};
use panic_halt as _;
use twirl_core::finger::{HandGeometry, StanfordJplHandLayout};
use twirl_servo::force_servo::{
    CheckedSetpoints, ForceServo, ForceServoSetupError, HandInput, ServoConfig, ServoError,
};
use twirl_servo::gait::{Gait, GaitConfig, GaitError, Senses};
use twirl_servo::scheduler::{
    FORCE_GROUP, ManualClock, Release, Scheduler, SchedulerConfig, SchedulerError, TENDON_GROUP,
};
use twirl_servo::tendon::FingerTendons;

mod count;
mod golden;
mod tick;

/// The cases, inputs and expected results (the harness reads the inputs).
const GOLDEN: &str = include_str!("../golden.txt");

/// How often each case's tick runs for its count.
const REPEATS: u32 = 50;

#[entry]
fn main() -> ! {
    let code = match cortex_m::Peripherals::take().map(run) {
        Some(Ok(())) => debug::EXIT_SUCCESS,
        Some(Err(e)) => {
            hprintln!("error: harness: {}", e);
            debug::EXIT_FAILURE
        }
        None => debug::EXIT_FAILURE,
    };
    debug::exit(code);
    loop {
        cortex_m::asm::wfi();
    }
}

/// What can stop the harness.
enum Error {
    Setup(ForceServoSetupError),
    Golden(golden::ParseError),
    Servo(ServoError),
    Gait(GaitError),
    Scheduler(SchedulerError),
}

impl core::fmt::Display for Error {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Setup(e) => write!(f, "servo setup: {e}"),
            Self::Golden(e) => write!(f, "golden.txt line {} does not read", e.line),
            Self::Servo(e) => write!(f, "servo: {e}"),
            Self::Gait(e) => write!(f, "gait: {e}"),
            Self::Scheduler(e) => write!(f, "scheduler: {e}"),
        }
    }
}

fn run(mut cp: cortex_m::Peripherals) -> Result<(), Error> {
    count::start(&mut cp.SYST);
    let ipc = count::calibrate();
    hprintln!("systick: {} instructions per count", ipc);

    const N: u32 = 1000;
    let angle = |i: u32| black_box(-10.0 + 0.02 * i as f32);
    let baseline = |i: u32| {
        black_box((angle(i), angle(i)));
    };
    let ours = count::per_call(
        ipc,
        N,
        |i| {
            black_box(twirl_core::trig::sin_cos(angle(i)));
        },
        baseline,
    );
    let libm = count::per_call(
        ipc,
        N,
        |i| {
            black_box(libm::sincosf(angle(i)));
        },
        baseline,
    );
    hprintln!("instructions sin_cos twirl: {}", ours);
    hprintln!("instructions sin_cos libm: {}", libm);

    let servo =
        ForceServo::new(HandGeometry::default(), ServoConfig::default()).map_err(Error::Setup)?;
    let mut largest = 0;
    for case in golden::cases(GOLDEN) {
        let case = case.map_err(Error::Golden)?;
        hprintln!("case {} {}", case.number, case.label);
        let mut torques = [[0.0; 3]; 3];
        let result = tick::tick(&servo, &case.input, &case.setpoints, &mut torques);
        match result {
            Ok(()) => {
                for (i, tau) in torques.iter().enumerate() {
                    hprintln!("torque {}: {:.9} {:.9} {:.9}", i, tau[0], tau[1], tau[2]);
                }
                // The same tick REPEATS times: SysTick's 40-instruction
                // step divided down to one instruction.
                let whole = count::repeated(ipc, REPEATS, || {
                    black_box(tick::tick(
                        &servo,
                        black_box(&case.input),
                        black_box(&case.setpoints),
                        &mut torques,
                    ))
                });
                let checks = count::repeated(ipc, REPEATS, || {
                    black_box(tick::check(black_box(&case.setpoints)))
                });
                hprintln!("instructions case {}: {}", case.number, whole);
                hprintln!(
                    "instructions case {} set point checks: {}",
                    case.number,
                    checks
                );
                largest = largest.max(whole);
            }
            Err(e) => hprintln!("error: {}", e),
        }
        if case.number == 0 {
            let (c, _) = count::counts(|| black_box(servo.tick(&case.input, &case.setpoints)));
            hprintln!("instructions ForceServo::tick: {}", c * ipc);
        }
    }
    hprintln!("instructions tick: {}", largest);
    whole_loop(&servo, ipc)
}

/// Base ticks of the whole loop counted: 3 s of the paper's 100 Hz grid.
const LOOP_TICKS: u64 = 300;

/// The whole loop on the paper's scheduler (`SchedulerConfig::paper`, a
/// fake clock stepped 10 ms a base tick): the tendon group (every base
/// tick) turns the latest torques into tensions; the force group (every
/// third) senses the hand, runs the gait's update, checks its set points
/// and runs the fast tick. Prints the instructions per base tick (mean
/// and largest) and per force-group tick.
fn whole_loop(servo: &ForceServo, ipc: u32) -> Result<(), Error> {
    let layout = StanfordJplHandLayout::default();
    let input = HandInput::new(layout.nominal_joint_angles(), [[0.1, -0.2, 0.3]; 3]);
    let pose = servo.sense(&input).map_err(Error::Servo)?;
    let config = GaitConfig {
        fingertip_radius_m: layout.dimensions.fingertip_radius,
        ..GaitConfig::default()
    };
    let mut gait = Gait::new(config, &Senses::from_pose(&pose)).map_err(Error::Gait)?;
    let tendons = FingerTendons::default();
    let mut torques = [[0.0; 3]; 3];
    let mut failures = 0u32;
    let dt = SchedulerConfig::<2>::paper().base_period_ns as f32 * 3e-9;
    let mut tasks = |release: &Release| match release.group {
        TENDON_GROUP => {
            for tau in &torques {
                failures += u32::from(black_box(tendons.tensions(&(*tau).into())).is_err());
            }
        }
        FORCE_GROUP => {
            let ok = servo.sense(black_box(&input)).ok().and_then(|pose| {
                let setpoints = gait.update(dt, &Senses::from_pose(&pose)).ok()?;
                let checked = CheckedSetpoints::new(&setpoints).ok()?;
                servo.tick_torques(&input, &checked, &mut torques).ok()
            });
            failures += u32::from(ok.is_none());
        }
        _ => {}
    };
    let clock = ManualClock::new(0);
    let mut scheduler =
        Scheduler::new(SchedulerConfig::paper(), &clock, 0).map_err(Error::Scheduler)?;
    let (mut total, mut largest, mut largest_force) = (0, 0, 0);
    for k in 0..LOOP_TICKS {
        let now = k * SchedulerConfig::<2>::paper().base_period_ns;
        clock.set_ns(now);
        let force_due = k % 3 == 0;
        let (c, _) = count::counts(|| scheduler.tick(black_box(now), &mut tasks));
        let n = c * ipc;
        total += n;
        largest = largest.max(n);
        if force_due {
            largest_force = largest_force.max(n);
        }
    }
    hprintln!(
        "loop: {} base ticks, {} task failures, gait phase {:?}",
        LOOP_TICKS,
        failures,
        gait.status().phase
    );
    hprintln!("instructions base tick mean: {}", total / LOOP_TICKS as u32);
    hprintln!("instructions base tick largest: {}", largest);
    hprintln!(
        "instructions base tick with the force group largest: {}",
        largest_force
    );
    Ok(())
}
