//! Rate groups, the overrun policy and the scheduler's configuration.

use core::fmt;

/// One rate group: it runs on every `divisor`-th base tick, first on tick
/// `offset`.
///
/// An offset spreads groups of equal divisor over different ticks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RateGroup {
    /// The group's period in base ticks (>= 1).
    pub divisor: u32,
    /// The first base tick the group runs on (< `divisor`).
    pub offset: u32,
}

impl RateGroup {
    /// A group running every `divisor`-th tick from tick 0.
    pub const fn every(divisor: u32) -> Self {
        Self { divisor, offset: 0 }
    }

    /// The integer divisor of `base_hz` nearest to `rate_hz` (at least 1).
    ///
    /// This is how the paper's 33 Hz under a 100 Hz base becomes a divisor of
    /// 3 (33.3 Hz): see the module docs for why not a phase accumulator.
    pub fn nearest(base_hz: f32, rate_hz: f32) -> Result<Self, SchedulerError> {
        if !(base_hz.is_finite() && base_hz > 0.0) {
            return Err(SchedulerError::BaseRate { hz: base_hz });
        }
        if !(rate_hz.is_finite() && rate_hz > 0.0 && rate_hz <= base_hz * 1.5) {
            return Err(SchedulerError::GroupRate { hz: rate_hz });
        }
        let divisor = libm::roundf(base_hz / rate_hz);
        // The range check above bounds the ratio below by 2/3, so the cast
        // only saturates for absurdly slow groups, which it clamps.
        let divisor = if divisor >= u32::MAX as f32 {
            u32::MAX
        } else {
            (divisor as u32).max(1)
        };
        Ok(Self::every(divisor))
    }

    /// The group's rate in Hz for a base rate `base_hz`.
    pub fn rate_hz(&self, base_hz: f32) -> f32 {
        base_hz / self.divisor.max(1) as f32
    }
}

/// What the scheduler does when base releases were missed because a tick
/// ran long or `tick(now)` came late.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OverrunPolicy {
    /// Drop every missed base tick (their group releases are counted as
    /// missed) and run only the latest due one, keeping the release grid.
    /// Servo loops want this: a stale control step is worse than none.
    Skip,
    /// Run the missed base ticks back to back, oldest first, at most
    /// `max_burst` of them (the latest included) in one `tick` call; older
    /// ones are skipped as under [`OverrunPolicy::Skip`]. For work that must
    /// not lose steps (logging, integrators counting ticks).
    CatchUp {
        /// The most base ticks one `tick` call runs (0 is taken as 1).
        max_burst: u32,
    },
}

/// The scheduler's configuration: a base period and `N` rate groups.
///
/// Groups run in index order inside a tick: group 0 first.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SchedulerConfig<const N: usize> {
    /// The base tick period in nanoseconds (> 0).
    pub base_period_ns: u64,
    /// The rate groups, in the order they run inside a tick.
    pub groups: [RateGroup; N],
    /// What to do about missed releases.
    pub overrun_policy: OverrunPolicy,
}

/// The paper's tendon-tension servo group in [`SchedulerConfig::paper`].
pub const TENDON_GROUP: usize = 0;
/// The paper's spherical force servo group in [`SchedulerConfig::paper`].
pub const FORCE_GROUP: usize = 1;

impl SchedulerConfig<2> {
    /// The paper's rates: a 100 Hz base running the tendon servo
    /// ([`TENDON_GROUP`]) every tick and the spherical force servo
    /// ([`FORCE_GROUP`]) every third tick (33.3 Hz for the paper's "33 Hz"),
    /// skipping missed ticks.
    ///
    /// The tendon group runs first in a tick (rate-monotonic: the fast loop
    /// gets the least jitter); it picks up torques the force servo computes
    /// at the next base tick, one base period (10 ms) of latency.
    pub const fn paper() -> Self {
        Self {
            base_period_ns: 10_000_000,
            groups: [RateGroup::every(1), RateGroup::every(3)],
            overrun_policy: OverrunPolicy::Skip,
        }
    }

    /// A modern rate pair: 1 kHz tendon servo, 250 Hz force servo.
    pub const fn fast() -> Self {
        Self {
            base_period_ns: 1_000_000,
            groups: [RateGroup::every(1), RateGroup::every(4)],
            overrun_policy: OverrunPolicy::Skip,
        }
    }
}

impl<const N: usize> SchedulerConfig<N> {
    /// A configuration from rates in Hz, each group rounded to the nearest
    /// integer divisor of the base rate ([`RateGroup::nearest`]).
    pub fn from_rates(
        base_hz: f32,
        rates_hz: [f32; N],
        overrun_policy: OverrunPolicy,
    ) -> Result<Self, SchedulerError> {
        let period = libm::round(1e9 / f64::from(base_hz));
        if !(base_hz.is_finite() && base_hz > 0.0 && period >= 1.0 && period < u64::MAX as f64) {
            return Err(SchedulerError::BaseRate { hz: base_hz });
        }
        let mut groups = [RateGroup::every(1); N];
        for (group, hz) in groups.iter_mut().zip(rates_hz) {
            *group = RateGroup::nearest(base_hz, hz)?;
        }
        let config = Self {
            base_period_ns: period as u64,
            groups,
            overrun_policy,
        };
        config.validate()?;
        Ok(config)
    }

    /// The base rate in Hz.
    pub fn base_hz(&self) -> f32 {
        (1e9 / self.base_period_ns.max(1) as f64) as f32
    }

    /// Checks the period and every group.
    pub fn validate(&self) -> Result<(), SchedulerError> {
        if self.base_period_ns == 0 {
            return Err(SchedulerError::BasePeriod { ns: 0 });
        }
        for (index, group) in self.groups.iter().enumerate() {
            if group.divisor == 0 {
                return Err(SchedulerError::Divisor {
                    group: index,
                    divisor: 0,
                });
            }
            if group.offset >= group.divisor {
                return Err(SchedulerError::Offset {
                    group: index,
                    offset: group.offset,
                    divisor: group.divisor,
                });
            }
            if self
                .base_period_ns
                .checked_mul(u64::from(group.divisor))
                .is_none()
            {
                return Err(SchedulerError::Divisor {
                    group: index,
                    divisor: group.divisor,
                });
            }
        }
        Ok(())
    }
}

/// A configuration the scheduler refuses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SchedulerError {
    /// `base_period_ns` is zero.
    BasePeriod {
        /// The period given.
        ns: u64,
    },
    /// A base rate that is not finite and positive, or too fast for 1 ns.
    BaseRate {
        /// The rate given.
        hz: f32,
    },
    /// A group rate that is not finite, positive and at most about the base
    /// rate.
    GroupRate {
        /// The rate given.
        hz: f32,
    },
    /// A group divisor of zero, or one whose period overflows.
    Divisor {
        /// The group's index.
        group: usize,
        /// The divisor given.
        divisor: u32,
    },
    /// A group offset not below its divisor.
    Offset {
        /// The group's index.
        group: usize,
        /// The offset given.
        offset: u32,
        /// The group's divisor.
        divisor: u32,
    },
}

impl fmt::Display for SchedulerError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::BasePeriod { ns } => write!(f, "base_period_ns = {ns}: must be > 0"),
            Self::BaseRate { hz } => {
                write!(f, "base rate = {hz} Hz: must be finite, > 0 and <= 1 GHz")
            }
            Self::GroupRate { hz } => {
                write!(
                    f,
                    "group rate = {hz} Hz: must be finite, > 0 and about the base rate or slower"
                )
            }
            Self::Divisor { group, divisor } => {
                write!(
                    f,
                    "groups[{group}].divisor = {divisor}: must be >= 1 and keep the period in range"
                )
            }
            Self::Offset {
                group,
                offset,
                divisor,
            } => {
                write!(
                    f,
                    "groups[{group}].offset = {offset}: must be < divisor {divisor}"
                )
            }
        }
    }
}

impl core::error::Error for SchedulerError {}
