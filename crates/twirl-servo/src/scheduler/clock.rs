//! The pluggable monotonic clock the scheduler measures against.

use core::cell::Cell;

/// A monotonic clock in nanoseconds.
///
/// The scheduler reads it just before and just after each rate group runs,
/// to measure release jitter and execution time. On a microcontroller wrap a
/// free-running timer (SysTick, a TIM counter, Embassy's `Instant`); on a
/// host use `std::time::Instant` (the `std` runner has one); in a simulator
/// or a test use [`ManualClock`] driven by simulated time.
///
/// The value must never decrease. The scheduler tolerates a clock that does
/// (it saturates its differences at zero) but its figures are then wrong.
pub trait MonotonicClock {
    /// The current time in nanoseconds since an arbitrary fixed epoch.
    fn now_ns(&self) -> u64;
}

impl<C: MonotonicClock + ?Sized> MonotonicClock for &C {
    #[inline]
    fn now_ns(&self) -> u64 {
        (**self).now_ns()
    }
}

/// A clock that reads whatever it was last set to: simulated time, or a
/// test's fake time.
///
/// Interior mutability lets the scheduler hold `&ManualClock` while the
/// rate-group tasks advance the same clock to model their execution time.
///
/// ```
/// use twirl_servo::scheduler::{ManualClock, MonotonicClock};
/// let clock = ManualClock::new(5);
/// clock.advance_ns(10);
/// assert_eq!(clock.now_ns(), 15);
/// ```
#[derive(Debug, Default)]
pub struct ManualClock {
    now_ns: Cell<u64>,
}

impl ManualClock {
    /// A clock reading `now_ns`.
    pub const fn new(now_ns: u64) -> Self {
        Self {
            now_ns: Cell::new(now_ns),
        }
    }

    /// Sets the reading (the caller keeps it monotonic).
    pub fn set_ns(&self, now_ns: u64) {
        self.now_ns.set(now_ns);
    }

    /// Moves the reading forward by `dt_ns` (saturating).
    pub fn advance_ns(&self, dt_ns: u64) {
        self.now_ns.set(self.now_ns.get().saturating_add(dt_ns));
    }
}

impl MonotonicClock for ManualClock {
    #[inline]
    fn now_ns(&self) -> u64 {
        self.now_ns.get()
    }
}
