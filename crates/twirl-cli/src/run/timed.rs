//! [`Timed`]: a controller wrapped to keep the servo loop's timing, as the real hand's
//! scheduler would report it.
//!
//! Execution time is the wall time of each tick on this machine. The schedule is simulated
//! time: a tick's jitter is how far its interval from the previous tick differs from the
//! nominal period (the period rounded to whole physics steps shows here), and a tick
//! overruns when its execution took longer than the period, i.e. this machine could not
//! have kept the rate in real time.

use std::time::Instant;

use twirl_sim::{ControllerError, HandController, JointSensors, Progress};

/// The servo loop's timing so far.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ServoTiming {
    /// Wall time of the last tick, s.
    pub execution_time_s: f64,
    /// Deviation of the last tick's interval from the nominal period, simulated s.
    pub jitter_s: f64,
    /// Ticks whose execution took longer than the period.
    pub overruns: u64,
    /// Ticks run.
    pub ticks: u64,
}

/// `C`, timed.
#[derive(Debug, Clone)]
pub struct Timed<C> {
    inner: C,
    timing: ServoTiming,
    last_tick_s: Option<f64>,
}

impl<C> Timed<C> {
    /// Wraps `inner`.
    pub fn new(inner: C) -> Self {
        Self {
            inner,
            timing: ServoTiming::default(),
            last_tick_s: None,
        }
    }

    /// The wrapped controller.
    pub fn inner(&self) -> &C {
        &self.inner
    }

    /// The timing so far.
    pub fn timing(&self) -> ServoTiming {
        self.timing
    }
}

impl<C: HandController> HandController for Timed<C> {
    fn period_s(&self) -> f32 {
        self.inner.period_s()
    }

    fn update(
        &mut self,
        time_s: f64,
        sensors: &JointSensors,
    ) -> Result<[[f32; 3]; 3], ControllerError> {
        let period = f64::from(self.inner.period_s());
        if let Some(last) = self.last_tick_s.replace(time_s) {
            self.timing.jitter_s = (time_s - last) - period;
        }
        let started = Instant::now();
        let out = self.inner.update(time_s, sensors);
        let took = started.elapsed().as_secs_f64();
        self.timing.execution_time_s = took;
        self.timing.ticks += 1;
        if took > period {
            self.timing.overruns += 1;
        }
        out
    }

    fn progress(&self) -> Progress {
        self.inner.progress()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Fixed(f32);

    impl HandController for Fixed {
        fn period_s(&self) -> f32 {
            self.0
        }
        fn update(&mut self, _: f64, _: &JointSensors) -> Result<[[f32; 3]; 3], ControllerError> {
            Ok([[1.0; 3]; 3])
        }
    }

    #[test]
    fn jitter_is_the_interval_less_the_period_and_fast_ticks_do_not_overrun() {
        let mut c = Timed::new(Fixed(0.03));
        let sensors = JointSensors::default();
        assert_eq!(c.update(0.0, &sensors), Ok([[1.0; 3]; 3]));
        assert_eq!(c.timing().jitter_s, 0.0);
        c.update(0.031, &sensors).unwrap();
        assert!((c.timing().jitter_s - 0.001).abs() < 1e-6);
        assert_eq!(c.timing().ticks, 2);
        // A constant torque takes far less than 30 ms.
        assert_eq!(c.timing().overruns, 0);
        assert!(c.timing().execution_time_s < 0.03);
    }
}
