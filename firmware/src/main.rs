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
use twirl_core::finger::HandGeometry;
use twirl_servo::force_servo::{ForceServo, ForceServoSetupError, ServoConfig};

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
}

impl core::fmt::Display for Error {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Setup(e) => write!(f, "servo setup: {e}"),
            Self::Golden(e) => write!(f, "golden.txt line {} does not read", e.line),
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
    Ok(())
}
