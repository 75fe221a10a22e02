//! The servo's cost on a Cortex-M4F, measured under QEMU (mps2-an386).
//!
//! RTIC-style: `init` builds the resources once (the servo for the hand,
//! joint states, set points); the tick, `twirl_servo`'s
//! `ForceServo::tick`, is then a task that reads them and returns joint
//! torques. Prints, by semihosting, the instruction counts of
//! `sin_cos` (ours and libm's), of the tick's parts and of one three-finger
//! tick, and the tick's torques with fixed decimals, then exits. `run.sh`
//! compares the torques with `expected.txt` and the tick's count with its
//! budget.

#![no_std]
#![no_main]

use core::hint::black_box;

use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hprintln};
use nalgebra::Vector3;
use panic_halt as _;
use twirl_core::spherical::{SphericalFrame, spherical_force};
use twirl_servo::force_servo::{ForceServoSetupError, ServoError};

mod count;
mod inputs;
mod tick;

#[entry]
fn main() -> ! {
    let code = match cortex_m::Peripherals::take().map(run) {
        Some(Ok(())) => debug::EXIT_SUCCESS,
        Some(Err(e)) => {
            hprintln!("error: {}", e);
            debug::EXIT_FAILURE
        }
        None => debug::EXIT_FAILURE,
    };
    debug::exit(code);
    loop {
        cortex_m::asm::wfi();
    }
}

/// What can stop the harness (nothing, for the fixed inputs).
enum Error {
    Setup(ForceServoSetupError),
    Servo(ServoError),
    Kinematics(twirl_core::finger::KinematicsError),
}

impl core::fmt::Display for Error {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Setup(e) => write!(f, "servo setup: {e}"),
            Self::Servo(e) => write!(f, "servo tick: {e}"),
            Self::Kinematics(e) => write!(f, "kinematics: {e}"),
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

    let res = tick::init().map_err(Error::Setup)?;
    let finger = &res.servo.hand().fingers[1];
    let q = black_box(res.input.joint_angles[1]);
    let (fk, kin) = count::counts(|| black_box(finger.kinematics(&q)));
    hprintln!("instructions finger kinematics: {}", fk * ipc);
    let kin = kin.map_err(Error::Kinematics)?;
    let frame = SphericalFrame::at(black_box(Vector3::new(0.0, -0.025, 0.0)));
    let velocity = black_box(Vector3::new(0.01, 0.0, 0.0));
    let (sph, _) = count::counts(|| {
        black_box(spherical_force(
            &kin.tip,
            &velocity,
            &frame,
            &res.setpoints[1].spherical,
        ))
    });
    hprintln!("instructions spherical_force: {}", sph * ipc);

    let (t, torques) = count::counts(|| black_box(tick::tick(black_box(&res))));
    hprintln!("instructions tick: {}", t * ipc);
    for (i, tau) in torques.map_err(Error::Servo)?.iter().enumerate() {
        hprintln!("torque {}: {:.9} {:.9} {:.9}", i, tau.x, tau.y, tau.z);
    }
    Ok(())
}
