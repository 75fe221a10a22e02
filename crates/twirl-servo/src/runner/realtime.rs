//! The real-time loop: sleep until just before each release, then spin.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::{self, JoinHandle};
use std::time::Duration;
use std::vec::Vec;

use super::clock::StdClock;
use super::percentiles::{GroupReport, Percentiles, RunReport};
use crate::scheduler::{MonotonicClock, RateGroupTasks, Scheduler};

/// How the loop waits and how much it records.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunnerConfig {
    /// The loop sleeps until this long before a release, then spins: the
    /// OS wakes threads late by tens of microseconds, a spin does not.
    pub spin_ns: u64,
    /// At most this many samples per group and figure are kept for the
    /// percentiles.
    pub max_samples: usize,
}

impl Default for RunnerConfig {
    fn default() -> Self {
        Self {
            spin_ns: 200_000,
            max_samples: 1_000_000,
        }
    }
}

/// The real-time loop around a [`Scheduler`] on the host.
#[derive(Debug)]
pub struct Runner<const N: usize> {
    scheduler: Scheduler<StdClock, N>,
    config: RunnerConfig,
    jitter: [Vec<u64>; N],
    execution: [Vec<u64>; N],
}

impl<const N: usize> Runner<N> {
    /// A runner around `scheduler` (build it with a [`StdClock`] and a first
    /// release at or after the clock's now).
    pub fn new(scheduler: Scheduler<StdClock, N>, config: RunnerConfig) -> Self {
        Self {
            scheduler,
            config,
            jitter: core::array::from_fn(|_| Vec::new()),
            execution: core::array::from_fn(|_| Vec::new()),
        }
    }

    /// The scheduler.
    pub fn scheduler(&self) -> &Scheduler<StdClock, N> {
        &self.scheduler
    }

    /// Waits for the next release and runs it: sleep until `spin_ns` before
    /// the release, spin to it, then `tick(now)`. Returns the base ticks run.
    pub fn step<T: RateGroupTasks>(&mut self, tasks: &mut T) -> u32 {
        let clock = *self.scheduler.clock();
        let release = self.scheduler.next_release_ns();
        let wake = release.saturating_sub(self.config.spin_ns);
        let now = clock.now_ns();
        if now < wake {
            thread::sleep(Duration::from_nanos(wake - now));
        }
        while clock.now_ns() < release {
            core::hint::spin_loop();
        }
        let before: [u64; N] = core::array::from_fn(|g| self.runs(g));
        let outcome = self.scheduler.tick(clock.now_ns(), tasks);
        for (g, runs_before) in before.into_iter().enumerate() {
            if self.runs(g) > runs_before {
                self.record(g);
            }
        }
        outcome.ticks_run
    }

    fn runs(&self, group: usize) -> u64 {
        self.scheduler.group_stats(group).map_or(0, |s| s.runs)
    }

    /// Keeps the group's latest jitter and execution samples. Under
    /// catch-up a burst runs a group several times in one tick call and
    /// only the last run's figures are visible: the rest count as dropped.
    fn record(&mut self, group: usize) {
        let Some(stats) = self.scheduler.group_stats(group) else {
            return;
        };
        let (jitter, execution) = (stats.release_jitter.last_ns, stats.execution.last_ns);
        let (Some(js), Some(es)) = (self.jitter.get_mut(group), self.execution.get_mut(group))
        else {
            return;
        };
        if js.len() < self.config.max_samples {
            js.push(jitter);
            es.push(execution);
        }
    }

    /// Runs until `base_ticks` more base ticks have run or been skipped (a
    /// skip at the end may pass that count).
    pub fn run_ticks<T: RateGroupTasks>(&mut self, tasks: &mut T, base_ticks: u64) {
        let end = self.scheduler.next_tick().saturating_add(base_ticks);
        while self.scheduler.next_tick() < end {
            self.step(tasks);
        }
    }

    /// Runs until `stop` is set (checked once per release).
    pub fn run_until<T: RateGroupTasks>(&mut self, tasks: &mut T, stop: &AtomicBool) {
        while !stop.load(Ordering::Relaxed) {
            self.step(tasks);
        }
    }

    /// The counts and percentiles so far.
    pub fn report(&self) -> RunReport<N> {
        let s = &self.scheduler;
        let groups = core::array::from_fn(|g| {
            let stats = s.group_stats(g).copied().unwrap_or_default();
            let mut jitter = self.jitter.get(g).cloned().unwrap_or_default();
            let mut execution = self.execution.get(g).cloned().unwrap_or_default();
            GroupReport {
                runs: stats.runs,
                missed: stats.missed,
                overruns: stats.overruns,
                release_jitter: Percentiles::from_samples(&mut jitter),
                execution: Percentiles::from_samples(&mut execution),
            }
        });
        RunReport {
            ticks_run: s.ticks_run(),
            ticks_skipped: s.ticks_skipped(),
            tick_overruns: s.tick_overruns(),
            samples_dropped: s
                .all_group_stats()
                .iter()
                .map(|g| g.runs)
                .sum::<u64>()
                .saturating_sub(self.jitter.iter().map(|v| v.len() as u64).sum()),
            groups,
        }
    }

    /// Runs on a new thread until `stop` is set; the thread hands back the
    /// runner (with its report) and the tasks.
    pub fn spawn<T>(mut self, mut tasks: T, stop: Arc<AtomicBool>) -> JoinHandle<(Self, T)>
    where
        T: RateGroupTasks + Send + 'static,
    {
        thread::spawn(move || {
            self.run_until(&mut tasks, &stop);
            (self, tasks)
        })
    }
}
