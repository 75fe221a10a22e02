use super::*;
use crate::scheduler::{MonotonicClock, OverrunPolicy, Release, Scheduler, SchedulerConfig};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::vec::Vec;

#[test]
fn percentiles_use_nearest_rank() {
    let mut samples: Vec<u64> = (1..=1000).rev().collect();
    let p = Percentiles::from_samples(&mut samples);
    assert_eq!(
        p,
        Percentiles {
            count: 1000,
            min_ns: 1,
            p50_ns: 500,
            p90_ns: 900,
            p99_ns: 990,
            p999_ns: 999,
            max_ns: 1000
        }
    );
    assert_eq!(Percentiles::from_samples(&mut []), Percentiles::default());
    let one = Percentiles::from_samples(&mut [7]);
    assert_eq!(
        (one.min_ns, one.p50_ns, one.p999_ns, one.max_ns),
        (7, 7, 7, 7)
    );
}

fn fast_runner(max_samples: usize) -> Runner<2> {
    let clock = StdClock::new();
    let mut config = SchedulerConfig::fast();
    config.overrun_policy = OverrunPolicy::Skip;
    let scheduler = Scheduler::new(config, clock, clock.now_ns()).unwrap();
    Runner::new(
        scheduler,
        RunnerConfig {
            spin_ns: 100_000,
            max_samples,
        },
    )
}

#[test]
fn run_ticks_accounts_for_every_release() {
    let mut runner = fast_runner(1000);
    let mut order = Vec::new();
    runner.run_ticks(&mut |r: &Release| order.push((r.tick, r.group)), 40);
    let report = runner.report();
    // A skip on a loaded machine may jump past tick 40; whatever the load,
    // every tick and every release ran or was missed exactly once.
    let ticks = runner.scheduler().next_tick();
    assert!(ticks >= 40);
    assert_eq!(report.ticks_run + report.ticks_skipped, ticks);
    assert_eq!(report.groups[0].runs + report.groups[0].missed, ticks);
    assert_eq!(
        report.groups[1].runs + report.groups[1].missed,
        ticks.div_ceil(4)
    );
    // A sample per run, and runs in tick order with group 0 first.
    for g in &report.groups {
        assert_eq!(g.release_jitter.count as u64, g.runs);
        assert_eq!(g.execution.count as u64, g.runs);
        assert!(g.release_jitter.min_ns <= g.release_jitter.p50_ns);
        assert!(g.release_jitter.p99_ns <= g.release_jitter.max_ns);
    }
    assert_eq!(report.samples_dropped, 0);
    assert!(order.windows(2).all(|w| w[0] < w[1]));
    assert!(report.to_string().contains("group 1: runs"));
}

#[test]
fn sample_cap_is_respected_and_counted() {
    let mut runner = fast_runner(5);
    runner.run_ticks(&mut |_: &Release| {}, 12);
    let report = runner.report();
    assert_eq!(
        report.groups[0].release_jitter.count,
        5.min(report.groups[0].runs as usize)
    );
    let runs: u64 = report.groups.iter().map(|g| g.runs).sum();
    let kept: usize = report.groups.iter().map(|g| g.release_jitter.count).sum();
    assert_eq!(report.samples_dropped, runs - kept as u64);
}

struct StopAt {
    tick: u64,
    flag: Arc<AtomicBool>,
    tendon_runs: u64,
}

impl crate::scheduler::RateGroupTasks for StopAt {
    fn run(&mut self, r: &Release) {
        if r.group == 0 {
            self.tendon_runs += 1;
            if r.tick >= self.tick {
                self.flag.store(true, Ordering::Relaxed);
            }
        }
    }
}

#[test]
fn spawned_runner_stops_on_the_flag_and_hands_back_tasks() {
    let stop = Arc::new(AtomicBool::new(false));
    let tasks = StopAt {
        tick: 20,
        flag: Arc::clone(&stop),
        tendon_runs: 0,
    };
    let (runner, tasks) = fast_runner(1000).spawn(tasks, stop).join().unwrap();
    let report = runner.report();
    let ticks = runner.scheduler().next_tick();
    // It stopped at the first release on or after tick 20.
    assert!(ticks >= 21);
    assert_eq!(tasks.tendon_runs, report.groups[0].runs);
    assert_eq!(report.groups[0].runs + report.groups[0].missed, ticks);
}
