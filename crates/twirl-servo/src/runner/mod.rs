//! The host runner: a real-time loop on a thread (std only).
//!
//! [`Runner`] wraps a [`Scheduler`](crate::scheduler::Scheduler) on a
//! [`StdClock`]: for each release it sleeps until [`RunnerConfig::spin_ns`]
//! before it (the OS wakes late by tens of microseconds), spins to the
//! release, then calls `tick(now)`. It keeps every group's release jitter
//! and execution time and reports percentiles ([`RunReport`]). Run it on the
//! caller's thread ([`Runner::run_ticks`], [`Runner::run_until`]) or on its
//! own ([`Runner::spawn`]).
//!
//! ```
//! use twirl_servo::runner::{Runner, RunnerConfig, StdClock};
//! use twirl_servo::scheduler::{MonotonicClock, Release, Scheduler, SchedulerConfig};
//! let clock = StdClock::new();
//! let scheduler = Scheduler::new(SchedulerConfig::fast(), clock, clock.now_ns()).unwrap();
//! let mut runner = Runner::new(scheduler, RunnerConfig::default());
//! runner.run_ticks(&mut |_: &Release| {}, 8);
//! let report = runner.report();
//! assert_eq!(report.ticks_run + report.ticks_skipped, runner.scheduler().next_tick());
//! println!("{report}");
//! ```

mod clock;
mod percentiles;
mod realtime;

pub use clock::StdClock;
pub use percentiles::{GroupReport, Percentiles, RunReport};
pub use realtime::{Runner, RunnerConfig};

#[cfg(test)]
mod tests;
