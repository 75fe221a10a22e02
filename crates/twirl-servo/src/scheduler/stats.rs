//! Timing figures the scheduler keeps per rate group.

/// Running figures of one measured duration, in nanoseconds.
///
/// No storage grows: percentiles need the samples, which the `std` runner
/// keeps; here are count, last, min, max and mean.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TimingStats {
    /// Samples taken.
    pub count: u64,
    /// The latest sample.
    pub last_ns: u64,
    /// The smallest sample (`u64::MAX` before the first).
    pub min_ns: u64,
    /// The largest sample.
    pub max_ns: u64,
    /// The sum of samples (saturating).
    pub sum_ns: u64,
}

impl Default for TimingStats {
    fn default() -> Self {
        Self::new()
    }
}

impl TimingStats {
    /// No samples yet.
    pub const fn new() -> Self {
        Self {
            count: 0,
            last_ns: 0,
            min_ns: u64::MAX,
            max_ns: 0,
            sum_ns: 0,
        }
    }

    /// Adds one sample.
    #[inline]
    pub fn record(&mut self, ns: u64) {
        self.count = self.count.saturating_add(1);
        self.last_ns = ns;
        self.min_ns = self.min_ns.min(ns);
        self.max_ns = self.max_ns.max(ns);
        self.sum_ns = self.sum_ns.saturating_add(ns);
    }

    /// The mean sample in nanoseconds, or `None` before the first.
    pub fn mean_ns(&self) -> Option<u64> {
        self.sum_ns.checked_div(self.count)
    }
}

/// What the scheduler measured for one rate group.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct GroupStats {
    /// Times the group ran.
    pub runs: u64,
    /// Releases dropped because their base tick was skipped.
    pub missed: u64,
    /// Runs that finished after the group's next release (release + its
    /// period).
    pub overruns: u64,
    /// Execution time: clock after the group ran minus clock before.
    pub execution: TimingStats,
    /// Release jitter: clock when the group started minus its nominal
    /// release time (on the base grid). Never negative: a group starts at or
    /// after its release.
    pub release_jitter: TimingStats,
}
