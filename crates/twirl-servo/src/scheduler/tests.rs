use super::*;
use proptest::prelude::*;
use std::{boxed::Box, string::ToString, vec::Vec};

const MS: u64 = 1_000_000;

/// Records (tick, group) in the order run; each run advances the clock by
/// the group's configured execution time.
struct Recorder<'a, const N: usize> {
    clock: &'a ManualClock,
    exec_ns: [u64; N],
    log: [(u64, usize); 64],
    len: usize,
}

impl<'a, const N: usize> Recorder<'a, N> {
    fn new(clock: &'a ManualClock, exec_ns: [u64; N]) -> Self {
        Self {
            clock,
            exec_ns,
            log: [(0, 0); 64],
            len: 0,
        }
    }
    fn entries(&self) -> &[(u64, usize)] {
        &self.log[..self.len]
    }
}

impl<const N: usize> RateGroupTasks for Recorder<'_, N> {
    fn run(&mut self, release: &Release) {
        if self.len < self.log.len() {
            self.log[self.len] = (release.tick, release.group);
            self.len += 1;
        }
        self.clock.advance_ns(self.exec_ns[release.group]);
    }
}

fn drive<const N: usize>(
    config: SchedulerConfig<N>,
    exec_ns: [u64; N],
    calls: &[u64],
) -> (
    Scheduler<&ManualClock, N>,
    [(u64, usize); 64],
    usize,
    &ManualClock,
) {
    let clock: &ManualClock = Box::leak(Box::new(ManualClock::new(0)));
    let mut scheduler = Scheduler::new(config, clock, 0).unwrap();
    let mut recorder = Recorder::new(clock, exec_ns);
    for &t in calls {
        if clock.now_ns() < t {
            clock.set_ns(t);
        }
        scheduler.tick(clock.now_ns(), &mut recorder);
    }
    let (log, len) = (recorder.log, recorder.len);
    (scheduler, log, len, clock)
}

#[test]
fn paper_preset_runs_100_hz_and_33_hz_in_index_order() {
    let calls: Vec<u64> = (0..9).map(|k| k * 10 * MS).collect();
    let (s, log, len, _) = drive(SchedulerConfig::paper(), [0, 0], &calls);
    let expected = [
        (0, 0),
        (0, 1),
        (1, 0),
        (2, 0),
        (3, 0),
        (3, 1),
        (4, 0),
        (5, 0),
        (6, 0),
        (6, 1),
        (7, 0),
        (8, 0),
    ];
    assert_eq!(&log[..len], &expected);
    assert_eq!(s.group_stats(TENDON_GROUP).unwrap().runs, 9);
    assert_eq!(s.group_stats(FORCE_GROUP).unwrap().runs, 3);
    assert_eq!(s.ticks_run(), 9);
    assert!((s.config().base_hz() - 100.0).abs() < 1e-3);
    assert!((s.config().groups[1].rate_hz(100.0) - 33.333).abs() < 1e-2);
}

#[test]
fn offsets_place_groups_on_their_ticks_and_releases_carry_period() {
    let config = SchedulerConfig {
        base_period_ns: MS,
        groups: [
            RateGroup {
                divisor: 3,
                offset: 1,
            },
            RateGroup {
                divisor: 2,
                offset: 0,
            },
        ],
        overrun_policy: OverrunPolicy::Skip,
    };
    let calls: Vec<u64> = (0..7).map(|k| k * MS).collect();
    let (_, log, len, _) = drive(config, [0, 0], &calls);
    let g0: Vec<u64> = log[..len]
        .iter()
        .filter(|e| e.1 == 0)
        .map(|e| e.0)
        .collect();
    let g1: Vec<u64> = log[..len]
        .iter()
        .filter(|e| e.1 == 1)
        .map(|e| e.0)
        .collect();
    assert_eq!(g0, [1, 4]);
    assert_eq!(g1, [0, 2, 4, 6]);

    let clock = ManualClock::new(0);
    let mut s = Scheduler::new(config, &clock, 0).unwrap();
    let mut seen = None;
    s.tick(MS, &mut |r: &Release| {
        if r.group == 0 {
            seen = Some(*r)
        }
    });
    // The call at 1 ms is late for tick 0, so Skip drops it and runs tick 1.
    assert_eq!(
        seen,
        Some(Release {
            group: 0,
            tick: 1,
            release_ns: MS,
            period_ns: 3 * MS
        })
    );
}

#[test]
fn early_call_runs_nothing() {
    let clock = ManualClock::new(0);
    let mut s = Scheduler::new(SchedulerConfig::paper(), &clock, 5 * MS).unwrap();
    let mut runs = 0;
    let out = s.tick(4 * MS, &mut |_: &Release| runs += 1);
    assert_eq!(
        out,
        TickOutcome {
            ticks_run: 0,
            ticks_skipped: 0
        }
    );
    assert_eq!(runs, 0);
    assert_eq!(s.next_release_ns(), 5 * MS);
    let out = s.tick(5 * MS, &mut |_: &Release| runs += 1);
    assert_eq!(out.ticks_run, 1);
    assert_eq!(runs, 2);
    assert_eq!(s.next_release_ns(), 15 * MS);
}

#[test]
fn jitter_and_execution_are_measured_per_group() {
    // Tick 0 called 2 us late; group 0 takes 0.5 ms, group 1 takes 1 ms.
    let (s, _, _, _) = drive(SchedulerConfig::paper(), [MS / 2, MS], &[2_000, 10 * MS]);
    let g0 = s.group_stats(0).unwrap();
    let g1 = s.group_stats(1).unwrap();
    assert_eq!(g0.runs, 2);
    assert_eq!(g0.execution.last_ns, MS / 2);
    assert_eq!(g0.execution.mean_ns(), Some(MS / 2));
    assert_eq!(g0.release_jitter.max_ns, 2_000);
    assert_eq!(g0.release_jitter.min_ns, 0);
    assert_eq!(g0.release_jitter.mean_ns(), Some(1_000));
    // Group 1 ran once, after group 0's half millisecond.
    assert_eq!(g1.runs, 1);
    assert_eq!(g1.release_jitter.last_ns, 2_000 + MS / 2);
    assert_eq!(g1.execution.max_ns, MS);
    assert_eq!(s.tick_overruns(), 0);
    assert_eq!(g0.overruns + g1.overruns, 0);
    assert_eq!(s.group_stats(2), None);
}

#[test]
fn overruns_are_counted_and_skip_drops_missed_ticks() {
    // Group 1 (every 3rd tick) takes 25 ms: it overruns the 10 ms base tick
    // but not its own 30 ms period; the next call comes at 25 ms, after the
    // releases of ticks 1 and 2, so Skip drops tick 1 and runs tick 2.
    let (s, _, _, clock) = drive(SchedulerConfig::paper(), [0, 25 * MS], &[0]);
    assert_eq!(clock.now_ns(), 25 * MS);
    assert_eq!(s.tick_overruns(), 1);
    assert_eq!(s.group_stats(1).unwrap().overruns, 0);
    let mut s = s;
    let mut recorder = Recorder::new(clock, [0, 0]);
    let out = s.tick(clock.now_ns(), &mut recorder);
    assert_eq!(
        out,
        TickOutcome {
            ticks_run: 1,
            ticks_skipped: 1
        }
    );
    assert_eq!(recorder.entries(), &[(2, 0)]);
    assert_eq!(s.ticks_skipped(), 1);
    assert_eq!(s.group_stats(0).unwrap().missed, 1);
    assert_eq!(s.group_stats(1).unwrap().missed, 0);
    // The grid holds: the next release is tick 3 at 30 ms; group 1 runs there.
    assert_eq!(s.next_release_ns(), 30 * MS);
    assert_eq!(s.next_tick(), 3);

    // A 40 ms run overruns group 1's own 30 ms period too.
    let (s, _, _, _) = drive(SchedulerConfig::paper(), [0, 40 * MS], &[0]);
    assert_eq!(s.group_stats(1).unwrap().overruns, 1);
    assert_eq!(s.tick_overruns(), 1);
}

#[test]
fn skip_counts_group_releases_lost_in_a_long_gap() {
    // A call at 95 ms after tick 0: ticks 1..=8 are dropped, tick 9 runs.
    let (s, log, len, _) = drive(SchedulerConfig::paper(), [0, 0], &[0, 95 * MS]);
    assert_eq!(&log[..len], &[(0, 0), (0, 1), (9, 0), (9, 1)]);
    assert_eq!(s.ticks_skipped(), 8);
    assert_eq!(s.group_stats(0).unwrap().missed, 8);
    // Group 1's releases at ticks 3 and 6 were lost.
    assert_eq!(s.group_stats(1).unwrap().missed, 2);
    assert_eq!(s.next_release_ns(), 100 * MS);
}

#[test]
fn catch_up_runs_missed_ticks_in_order_up_to_the_burst() {
    let mut config = SchedulerConfig::paper();
    config.overrun_policy = OverrunPolicy::CatchUp { max_burst: 10 };
    let (s, log, len, _) = drive(config, [0, 0], &[0, 35 * MS]);
    assert_eq!(
        &log[..len],
        &[(0, 0), (0, 1), (1, 0), (2, 0), (3, 0), (3, 1)]
    );
    assert_eq!(s.ticks_skipped(), 0);
    assert_eq!(s.ticks_run(), 4);
    // The caught-up ticks started late: tick 1 by 25 ms.
    assert_eq!(s.group_stats(0).unwrap().release_jitter.max_ns, 25 * MS);

    config.overrun_policy = OverrunPolicy::CatchUp { max_burst: 2 };
    let (s, log, len, _) = drive(config, [0, 0], &[0, 35 * MS]);
    assert_eq!(&log[..len], &[(0, 0), (0, 1), (2, 0), (3, 0), (3, 1)]);
    assert_eq!(s.ticks_skipped(), 1);
    assert_eq!(s.group_stats(0).unwrap().missed, 1);
}

#[test]
fn bad_configurations_are_refused() {
    let mut config = SchedulerConfig::paper();
    config.base_period_ns = 0;
    assert_eq!(config.validate(), Err(SchedulerError::BasePeriod { ns: 0 }));
    let mut config = SchedulerConfig::paper();
    config.groups[1].divisor = 0;
    assert_eq!(
        config.validate(),
        Err(SchedulerError::Divisor {
            group: 1,
            divisor: 0
        })
    );
    let mut config = SchedulerConfig::paper();
    config.groups[1].offset = 3;
    let err = Scheduler::new(config, ManualClock::new(0), 0).unwrap_err();
    assert_eq!(
        err,
        SchedulerError::Offset {
            group: 1,
            offset: 3,
            divisor: 3
        }
    );
    assert!(err.to_string().contains("groups[1].offset = 3"));
    assert!(RateGroup::nearest(100.0, f32::NAN).is_err());
    assert!(RateGroup::nearest(f32::INFINITY, 33.0).is_err());
    assert!(RateGroup::nearest(100.0, 0.0).is_err());
    assert!(SchedulerConfig::from_rates(0.0, [1.0], OverrunPolicy::Skip).is_err());
    assert!(SchedulerConfig::from_rates(1e12, [1.0], OverrunPolicy::Skip).is_err());
}

#[test]
fn rates_round_to_the_nearest_divisor() {
    assert_eq!(RateGroup::nearest(100.0, 33.0), Ok(RateGroup::every(3)));
    assert_eq!(RateGroup::nearest(1000.0, 250.0), Ok(RateGroup::every(4)));
    assert_eq!(RateGroup::nearest(100.0, 100.0), Ok(RateGroup::every(1)));
    assert_eq!(RateGroup::nearest(100.0, 140.0), Ok(RateGroup::every(1)));
    let config = SchedulerConfig::from_rates(100.0, [100.0, 33.0], OverrunPolicy::Skip).unwrap();
    assert_eq!(config, SchedulerConfig::paper());
    assert_eq!(
        SchedulerConfig::from_rates(1000.0, [1000.0, 250.0], OverrunPolicy::Skip),
        Ok(SchedulerConfig::fast())
    );
}

proptest! {
    /// Whatever the call times and execution times: every base tick is run
    /// or skipped exactly once, every group release is run or missed exactly
    /// once, and the grid never drifts.
    #[test]
    fn every_release_is_run_or_missed_once(
        gaps in proptest::collection::vec(0u64..40 * MS, 1..60),
        exec in proptest::collection::vec(0u64..15 * MS, 2),
        catch_up in any::<bool>(),
        burst in 1u32..5,
    ) {
        let mut config = SchedulerConfig::paper();
        if catch_up {
            config.overrun_policy = OverrunPolicy::CatchUp { max_burst: burst };
        }
        let clock = ManualClock::new(0);
        let mut s = Scheduler::new(config, &clock, 0).unwrap();
        let mut recorder = Recorder::new(&clock, [exec[0], exec[1]]);
        for gap in gaps {
            clock.advance_ns(gap);
            let before = s.next_tick();
            let out = s.tick(clock.now_ns(), &mut recorder);
            prop_assert_eq!(s.next_tick() - before, u64::from(out.ticks_run) + out.ticks_skipped);
            if !catch_up {
                prop_assert!(out.ticks_run <= 1);
            }
        }
        let ticks = s.next_tick();
        prop_assert_eq!(s.ticks_run() + s.ticks_skipped(), ticks);
        prop_assert_eq!(s.next_release_ns(), ticks * 10 * MS);
        for (g, divisor) in [(0usize, 1u64), (1, 3)] {
            let st = s.group_stats(g).unwrap();
            prop_assert_eq!(st.runs + st.missed, ticks.div_ceil(divisor));
        }
    }
}

proptest! {
    /// Extreme clocks (a 1 ns base, calls up to u64::MAX ns late, a clock
    /// that jumps back): no panic or overflow, at most one burst run per
    /// call, and the next release never moves backward.
    #[test]
    fn extreme_times_never_panic(
        times in proptest::collection::vec(prop_oneof![any::<u64>(), Just(u64::MAX), Just(0u64)], 1..8),
        base_period_ns in prop_oneof![Just(1u64), 1u64..1000, Just(u64::MAX / 4)],
        divisor in prop_oneof![Just(1u32), 2u32..7, Just(u32::MAX)],
        burst in prop_oneof![Just(0u32), 1u32..5, Just(u32::MAX)],
        catch_up in any::<bool>(),
    ) {
        let config = SchedulerConfig {
            base_period_ns,
            groups: [RateGroup::every(1), RateGroup::every(divisor)],
            overrun_policy: if catch_up {
                OverrunPolicy::CatchUp { max_burst: burst.min(64) }
            } else {
                OverrunPolicy::Skip
            },
        };
        let clock = ManualClock::new(0);
        let Ok(mut s) = Scheduler::new(config, &clock, 0) else {
            // Only a divisor whose period overflows u64 is refused.
            prop_assert!(base_period_ns.checked_mul(u64::from(divisor)).is_none());
            return Ok(());
        };
        let mut runs = 0u64;
        for now in times {
            clock.set_ns(now);
            let release = s.next_release_ns();
            let out = s.tick(now, &mut |_: &Release| runs += 1);
            prop_assert!(out.ticks_run <= burst.clamp(1, 64));
            prop_assert!(s.next_release_ns() >= release);
        }
        prop_assert!(runs <= 2 * s.ticks_run());
    }
}
