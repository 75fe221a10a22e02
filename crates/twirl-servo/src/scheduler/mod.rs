//! The fixed-rate multi-rate scheduler.
//!
//! A base tick and `N` rate groups, each running on every `divisor`-th base
//! tick (from tick `offset`). [`Scheduler::tick`] is driven by whoever owns
//! time: a timer interrupt, an RTIC or Embassy task, the `std` runner, or a
//! simulator stepping simulated time. The capacity is a const generic,
//! nothing allocates, and the tasks are a generic [`RateGroupTasks`], so the
//! hot path has no dynamic dispatch.
//!
//! **Order inside a tick.** The groups due at a tick run in index order,
//! group 0 first, then the tick ends. In the paper's preset
//! ([`SchedulerConfig::paper`]) group 0 is the tendon-tension servo and
//! group 1 the spherical force servo: rate-monotonic order, so the fast loop
//! sees the least jitter, and the torques the force servo computes reach the
//! tendon servo at the next base tick (one base period of latency, 10 ms).
//!
//! **33 Hz under 100 Hz.** 33 does not divide 100. A phase accumulator would
//! average exactly 33 Hz by running the force servo every third tick and now
//! and then every fourth, so its period (the `dt` of its damping and of the
//! gait's ramps) would jump between 30 and 40 ms: jitter made on purpose.
//! The nearest divisor, 3, gives a steady 33.3 Hz, which is almost surely
//! what the PDP-11/60 ran (every third pass of a 100 Hz loop). Rates given in
//! Hz are rounded to the nearest divisor ([`RateGroup::nearest`]).
//!
//! **Measurement.** For each group the scheduler reads the
//! [`MonotonicClock`] before and after it runs: the execution time, and the
//! release jitter (start minus the nominal release on the base grid, so a
//! later group's jitter includes the groups run before it in that tick).
//! Count, last, min, max and mean live in [`GroupStats`]; percentiles need
//! the samples, which the `std` runner keeps.
//!
//! **Overruns.** A group overruns when it finishes after its own next
//! release; a tick overruns when its groups finish after the next base
//! release. When `tick(now)` finds whole base periods missed, the
//! [`OverrunPolicy`] decides: `Skip` drops them (counting each group's lost
//! releases as missed) and runs the latest; `CatchUp` runs them back to back,
//! up to a burst limit. Either way the release grid never drifts.
//!
//! ```
//! use twirl_servo::scheduler::{
//!     ManualClock, Release, Scheduler, SchedulerConfig, FORCE_GROUP, TENDON_GROUP,
//! };
//! let clock = ManualClock::new(0);
//! let mut scheduler = Scheduler::new(SchedulerConfig::paper(), &clock, 0).unwrap();
//! let (mut tendon, mut force) = (0, 0);
//! let mut tasks = |release: &Release| match release.group {
//!     TENDON_GROUP => tendon += 1,
//!     FORCE_GROUP => force += 1,
//!     _ => {}
//! };
//! for k in 0..300 {
//!     clock.set_ns(k * 10_000_000);
//!     scheduler.tick(clock.now_ns(), &mut tasks);
//! }
//! assert_eq!((tendon, force), (300, 100));
//! # use twirl_servo::scheduler::MonotonicClock;
//! ```

mod clock;
mod config;
mod fixed_rate;
mod stats;

pub use clock::{ManualClock, MonotonicClock};
pub use config::{
    FORCE_GROUP, OverrunPolicy, RateGroup, SchedulerConfig, SchedulerError, TENDON_GROUP,
};
pub use fixed_rate::{RateGroupTasks, Release, Scheduler, TickOutcome};
pub use stats::{GroupStats, TimingStats};

#[cfg(test)]
mod tests;
