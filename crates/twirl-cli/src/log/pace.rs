//! [`Pace`]: holds a run to a chosen multiple of real time, for watching it live.

use std::time::{Duration, Instant};

/// Keeps simulated time from running ahead of `factor` times the wall time since the start.
#[derive(Debug, Clone, Copy)]
pub struct Pace {
    factor: f64,
    start: Instant,
}

impl Pace {
    /// Starts now; `factor` simulated seconds a wall second (1.0 is real time). A factor
    /// that is not finite and positive never waits.
    pub fn new(factor: f64) -> Self {
        Self {
            factor,
            start: Instant::now(),
        }
    }

    /// Wall time after the start at which simulated time `sim_ns` is due.
    pub fn due(&self, sim_ns: u64) -> Duration {
        if self.factor.is_finite() && self.factor > 0.0 {
            Duration::try_from_secs_f64(sim_ns as f64 * 1e-9 / self.factor).unwrap_or(Duration::MAX)
        } else {
            Duration::ZERO
        }
    }

    /// Sleeps until simulated time `sim_ns` is due (at once if it already is).
    pub fn wait_for(&self, sim_ns: u64) {
        let ahead = self.due(sim_ns).saturating_sub(self.start.elapsed());
        if !ahead.is_zero() {
            std::thread::sleep(ahead);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_simulated_second_is_due_after_one_over_the_factor() {
        assert_eq!(
            Pace::new(1.0).due(1_500_000_000),
            Duration::from_millis(1500)
        );
        assert_eq!(
            Pace::new(4.0).due(2_000_000_000),
            Duration::from_millis(500)
        );
        assert_eq!(Pace::new(0.5).due(1_000_000_000), Duration::from_secs(2));
    }

    #[test]
    fn a_degenerate_factor_never_waits() {
        for factor in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert_eq!(Pace::new(factor).due(u64::MAX), Duration::ZERO, "{factor}");
        }
        assert_eq!(Pace::new(1e-300).due(u64::MAX), Duration::MAX);
    }
}
