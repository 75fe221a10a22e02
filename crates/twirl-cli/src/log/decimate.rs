//! [`Decimator`]: keep one frame an interval of simulated time.
//!
//! The simulator steps far faster than a log or an animation needs; the kept frames sit on
//! a fixed grid of the interval (not "interval after the last kept"), so the log rate does
//! not drift with the step size.

/// Decides which frames to keep.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Decimator {
    interval_ns: u64,
    next_ns: Option<u64>,
}

impl Decimator {
    /// Keeps the first frame and then one each `interval_ns` (every frame if 0).
    pub fn new(interval_ns: u64) -> Self {
        Self {
            interval_ns,
            next_ns: None,
        }
    }

    /// Keeps about `rate_hz` frames a second of simulated time (every frame for a rate that
    /// is not positive and finite).
    pub fn from_rate_hz(rate_hz: f64) -> Self {
        let interval = 1e9 / rate_hz;
        Self::new(if interval.is_finite() && interval > 0.0 {
            interval as u64
        } else {
            0
        })
    }

    /// Whether to keep the frame at `time_ns`.
    pub fn keep(&mut self, time_ns: u64) -> bool {
        match self.next_ns {
            Some(next) if time_ns < next => false,
            Some(next) => {
                let steps = match self.interval_ns {
                    0 => 1,
                    i => (time_ns - next) / i + 1,
                };
                self.next_ns = Some(next.saturating_add(steps.saturating_mul(self.interval_ns)));
                true
            }
            None => {
                self.next_ns = Some(time_ns.saturating_add(self.interval_ns));
                true
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_1khz_stream_at_100hz_keeps_every_tenth_frame_on_the_grid() {
        let mut d = Decimator::from_rate_hz(100.0);
        let kept: Vec<u64> = (0..100_u64)
            .map(|i| i * 1_000_000)
            .filter(|&t| d.keep(t))
            .collect();
        assert_eq!(kept, (0..10).map(|i| i * 10_000_000).collect::<Vec<_>>());
    }

    #[test]
    fn irregular_steps_do_not_drift() {
        let mut d = Decimator::new(10);
        let kept: Vec<u64> = [0, 7, 13, 19, 26, 31, 55, 60]
            .into_iter()
            .filter(|&t| d.keep(t))
            .collect();
        // Grid 0, 10, 20, 30, ...: 13 is the first at or after 10, 26 after 20, 31 after 30,
        // 55 after 50, 60 after 60.
        assert_eq!(kept, vec![0, 13, 26, 31, 55, 60]);
    }

    #[test]
    fn degenerate_rates_keep_everything() {
        for rate in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let mut d = Decimator::from_rate_hz(rate);
            assert!((0..5).all(|t| d.keep(t)), "rate {rate}");
        }
    }
}
