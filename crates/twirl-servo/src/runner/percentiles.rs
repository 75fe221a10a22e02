//! Jitter and execution-time percentiles from recorded samples.

use core::fmt;

/// Nearest-rank percentiles of a set of durations, in nanoseconds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Percentiles {
    /// Samples summarised.
    pub count: usize,
    /// The smallest sample.
    pub min_ns: u64,
    /// The median.
    pub p50_ns: u64,
    /// The 90th percentile.
    pub p90_ns: u64,
    /// The 99th percentile.
    pub p99_ns: u64,
    /// The 99.9th percentile.
    pub p999_ns: u64,
    /// The largest sample.
    pub max_ns: u64,
}

impl Percentiles {
    /// Summarises `samples` (sorted in place); all zero when empty.
    pub fn from_samples(samples: &mut [u64]) -> Self {
        samples.sort_unstable();
        let n = samples.len();
        // Nearest rank: the smallest sample with at least p of them at or below.
        // Integer per-mille, so 99.9 % of 1000 is rank 999 exactly.
        let rank = |per_mille: usize| {
            let rank = (per_mille * n).div_ceil(1000);
            samples
                .get(rank.clamp(1, n.max(1)) - 1)
                .copied()
                .unwrap_or(0)
        };
        Self {
            count: n,
            min_ns: samples.first().copied().unwrap_or(0),
            p50_ns: rank(500),
            p90_ns: rank(900),
            p99_ns: rank(990),
            p999_ns: rank(999),
            max_ns: samples.last().copied().unwrap_or(0),
        }
    }
}

impl fmt::Display for Percentiles {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let us = |ns: u64| ns as f64 / 1e3;
        write!(
            f,
            "n={} min={:.1}us p50={:.1}us p90={:.1}us p99={:.1}us p99.9={:.1}us max={:.1}us",
            self.count,
            us(self.min_ns),
            us(self.p50_ns),
            us(self.p90_ns),
            us(self.p99_ns),
            us(self.p999_ns),
            us(self.max_ns)
        )
    }
}

/// One rate group's figures over a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct GroupReport {
    /// Times the group ran.
    pub runs: u64,
    /// Releases the overrun policy dropped.
    pub missed: u64,
    /// Runs that finished after the group's next release.
    pub overruns: u64,
    /// Release jitter percentiles.
    pub release_jitter: Percentiles,
    /// Execution time percentiles.
    pub execution: Percentiles,
}

/// What a run of the real-time loop measured, one entry per rate group.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunReport<const N: usize> {
    /// Base ticks run.
    pub ticks_run: u64,
    /// Base ticks skipped.
    pub ticks_skipped: u64,
    /// Ticks whose groups finished after the next base release.
    pub tick_overruns: u64,
    /// Group runs whose samples were not kept: past the runner's cap, or
    /// all but the last of a catch-up burst (counts still include them).
    pub samples_dropped: u64,
    /// Per group, in the scheduler's order.
    pub groups: [GroupReport; N],
}

impl<const N: usize> fmt::Display for RunReport<N> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "ticks run {} skipped {} overrun {}",
            self.ticks_run, self.ticks_skipped, self.tick_overruns
        )?;
        for (index, g) in self.groups.iter().enumerate() {
            writeln!(
                f,
                "group {index}: runs {} missed {} overruns {}\n  jitter    {}\n  execution {}",
                g.runs, g.missed, g.overruns, g.release_jitter, g.execution
            )?;
        }
        Ok(())
    }
}
