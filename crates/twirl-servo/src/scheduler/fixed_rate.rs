//! The fixed-rate multi-rate scheduler itself.

use super::clock::MonotonicClock;
use super::config::{OverrunPolicy, SchedulerConfig, SchedulerError};
use super::stats::GroupStats;

/// One release of a rate group, handed to the task that runs it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Release {
    /// The group's index.
    pub group: usize,
    /// The base tick this release belongs to (0 is the first release).
    pub tick: u64,
    /// The nominal release time on the base grid, in nanoseconds.
    pub release_ns: u64,
    /// The group's period in nanoseconds: the `dt` its controller steps by.
    pub period_ns: u64,
}

/// The work of the rate groups: statically dispatched, one call per release.
///
/// Implemented for every `FnMut(&Release)`, so a closure with a `match` on
/// `release.group` serves.
pub trait RateGroupTasks {
    /// Runs group `release.group` for this release.
    fn run(&mut self, release: &Release);
}

impl<F: FnMut(&Release)> RateGroupTasks for F {
    #[inline]
    fn run(&mut self, release: &Release) {
        self(release)
    }
}

/// What one `tick` call did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct TickOutcome {
    /// Base ticks run (0 when the call came before the next release; more
    /// than 1 only under [`OverrunPolicy::CatchUp`]).
    pub ticks_run: u32,
    /// Base ticks skipped in this call.
    pub ticks_skipped: u64,
}

/// A fixed-rate scheduler of `N` rate groups over a base tick.
///
/// Call [`Scheduler::tick`] at (or after) each base release with the current
/// time; it runs every group due at that tick, in index order, and measures
/// each against the clock `C`. Nothing allocates and the tasks are a generic
/// parameter, so the hot path has no dynamic dispatch.
#[derive(Debug)]
pub struct Scheduler<C, const N: usize> {
    clock: C,
    config: SchedulerConfig<N>,
    next_release_ns: u64,
    next_tick: u64,
    /// Base ticks until each group's next release.
    countdown: [u32; N],
    groups: [GroupStats; N],
    ticks_run: u64,
    ticks_skipped: u64,
    tick_overruns: u64,
}

impl<C: MonotonicClock, const N: usize> Scheduler<C, N> {
    /// A scheduler whose first base release (tick 0) is at `first_release_ns`.
    pub fn new(
        config: SchedulerConfig<N>,
        clock: C,
        first_release_ns: u64,
    ) -> Result<Self, SchedulerError> {
        config.validate()?;
        let mut countdown = [0; N];
        for (count, group) in countdown.iter_mut().zip(config.groups.iter()) {
            *count = group.offset;
        }
        Ok(Self {
            clock,
            config,
            next_release_ns: first_release_ns,
            next_tick: 0,
            countdown,
            groups: [GroupStats::default(); N],
            ticks_run: 0,
            ticks_skipped: 0,
            tick_overruns: 0,
        })
    }

    /// Runs the base tick(s) due at `now_ns`, applying the overrun policy
    /// when releases were missed. Returns at once, running nothing, before
    /// the next release.
    pub fn tick<T: RateGroupTasks>(&mut self, now_ns: u64, tasks: &mut T) -> TickOutcome {
        if now_ns < self.next_release_ns {
            return TickOutcome::default();
        }
        let base = self.config.base_period_ns;
        // Releases that passed before the latest due one.
        let behind = (now_ns - self.next_release_ns) / base;
        let burst = match self.config.overrun_policy {
            OverrunPolicy::Skip => 1,
            OverrunPolicy::CatchUp { max_burst } => u64::from(max_burst.max(1)),
        };
        let to_run = behind.saturating_add(1).min(burst);
        // to_run >= 1: written so that behind = u64::MAX cannot overflow.
        let skipped = behind - (to_run - 1);
        if skipped > 0 {
            self.skip(skipped);
        }
        for _ in 0..to_run {
            self.run_tick(tasks);
        }
        TickOutcome {
            ticks_run: to_run as u32,
            ticks_skipped: skipped,
        }
    }

    /// Drops `count` base ticks, counting the group releases they held.
    fn skip(&mut self, count: u64) {
        for (left, (group, stats)) in self
            .countdown
            .iter_mut()
            .zip(self.config.groups.iter().zip(self.groups.iter_mut()))
        {
            let divisor = u64::from(group.divisor);
            let c = u64::from(*left);
            if count > c {
                let releases = 1 + (count - c - 1) / divisor;
                stats.missed = stats.missed.saturating_add(releases);
                *left = (divisor - 1 - (count - c - 1) % divisor) as u32;
            } else {
                *left = (c - count) as u32;
            }
        }
        self.ticks_skipped = self.ticks_skipped.saturating_add(count);
        self.next_tick = self.next_tick.saturating_add(count);
        self.next_release_ns = self
            .next_release_ns
            .saturating_add(count.saturating_mul(self.config.base_period_ns));
    }

    /// Runs the groups due at the next base tick, in index order.
    fn run_tick<T: RateGroupTasks>(&mut self, tasks: &mut T) {
        let base = self.config.base_period_ns;
        let release_ns = self.next_release_ns;
        for index in 0..N {
            let (Some(left), Some(group), Some(stats)) = (
                self.countdown.get_mut(index),
                self.config.groups.get(index),
                self.groups.get_mut(index),
            ) else {
                continue;
            };
            if *left > 0 {
                *left -= 1;
                continue;
            }
            *left = group.divisor - 1;
            let period_ns = base.saturating_mul(u64::from(group.divisor));
            let start = self.clock.now_ns();
            tasks.run(&Release {
                group: index,
                tick: self.next_tick,
                release_ns,
                period_ns,
            });
            let end = self.clock.now_ns();
            stats.runs = stats.runs.saturating_add(1);
            stats.execution.record(end.saturating_sub(start));
            stats
                .release_jitter
                .record(start.saturating_sub(release_ns));
            if end > release_ns.saturating_add(period_ns) {
                stats.overruns = stats.overruns.saturating_add(1);
            }
        }
        if self.clock.now_ns() > release_ns.saturating_add(base) {
            self.tick_overruns = self.tick_overruns.saturating_add(1);
        }
        self.ticks_run = self.ticks_run.saturating_add(1);
        self.next_tick = self.next_tick.saturating_add(1);
        self.next_release_ns = release_ns.saturating_add(base);
    }

    /// The time of the next base release in nanoseconds: when to call
    /// [`Scheduler::tick`] next.
    pub fn next_release_ns(&self) -> u64 {
        self.next_release_ns
    }

    /// The index of the next base tick.
    pub fn next_tick(&self) -> u64 {
        self.next_tick
    }

    /// The configuration.
    pub fn config(&self) -> &SchedulerConfig<N> {
        &self.config
    }

    /// The clock.
    pub fn clock(&self) -> &C {
        &self.clock
    }

    /// What was measured for group `index` (`None` past the last group).
    pub fn group_stats(&self, index: usize) -> Option<&GroupStats> {
        self.groups.get(index)
    }

    /// What was measured for every group.
    pub fn all_group_stats(&self) -> &[GroupStats; N] {
        &self.groups
    }

    /// Base ticks run.
    pub fn ticks_run(&self) -> u64 {
        self.ticks_run
    }

    /// Base ticks skipped (missed releases dropped by the overrun policy).
    pub fn ticks_skipped(&self) -> u64 {
        self.ticks_skipped
    }

    /// Base ticks whose groups together finished after the next base release.
    pub fn tick_overruns(&self) -> u64 {
        self.tick_overruns
    }

    /// Clears every count and figure, keeping the release grid.
    pub fn reset_stats(&mut self) {
        self.groups = [GroupStats::default(); N];
        self.ticks_run = 0;
        self.ticks_skipped = 0;
        self.tick_overruns = 0;
    }
}
