//! Instruction counts from SysTick.
//!
//! Under QEMU with `-icount shift=0` every guest instruction takes 1 ns of
//! virtual time and SysTick, clocked from the core, advances once per 40
//! instructions ([`calibrate`] measures it each run). Counts are
//! the same run after run. DWT CYCCNT reads 0 under QEMU, so SysTick it is.

use cortex_m::peripheral::SYST;
use cortex_m::peripheral::syst::SystClkSource;

const RELOAD: u32 = 0x00FF_FFFF;

/// Starts SysTick free-running from the core clock, without interrupts.
pub fn start(syst: &mut SYST) {
    syst.set_clock_source(SystClkSource::Core);
    syst.set_reload(RELOAD);
    syst.clear_current();
    syst.enable_counter();
}

/// SysTick counts taken by `f` (the counter runs down and wraps at 2^24),
/// and what `f` returned.
#[inline(never)]
pub fn counts<T>(f: impl FnOnce() -> T) -> (u32, T) {
    let t0 = SYST::get_current();
    let out = f();
    let t1 = SYST::get_current();
    (t0.wrapping_sub(t1) & RELOAD, out)
}

/// Instructions per SysTick count, from a loop of known length:
/// `CALIBRATION_LOOPS` passes of 8 `nop`s, a `subs` and a `bne`.
pub fn calibrate() -> u32 {
    const CALIBRATION_LOOPS: u32 = 100_000;
    let (c, ()) = counts(|| {
        // SAFETY: a register-only countdown loop; touches no memory.
        unsafe {
            core::arch::asm!(
                "2:",
                "nop", "nop", "nop", "nop", "nop", "nop", "nop", "nop",
                "subs {n}, {n}, #1",
                "bne 2b",
                n = inout(reg) CALIBRATION_LOOPS => _,
                options(nomem, nostack),
            );
        }
    });
    (10 * CALIBRATION_LOOPS + c / 2) / c.max(1)
}

/// Instructions per call of `f` over `n` calls, less the loop's own cost
/// (`baseline`, the same loop around a trivial body).
pub fn per_call(ipc: u32, n: u32, body: impl Fn(u32), baseline: impl Fn(u32)) -> u32 {
    let (with, ()) = counts(|| (0..n).for_each(&body));
    let (without, ()) = counts(|| (0..n).for_each(&baseline));
    (with.saturating_sub(without) * ipc + n / 2) / n
}

/// Instructions per call of `f` over `n` calls, rounded: the loop's own
/// few instructions included, on the safe side.
pub fn repeated<T>(ipc: u32, n: u32, mut f: impl FnMut() -> T) -> u32 {
    let (c, ()) = counts(|| {
        for _ in 0..n {
            core::hint::black_box(f());
        }
    });
    (c * ipc + n / 2) / n
}
