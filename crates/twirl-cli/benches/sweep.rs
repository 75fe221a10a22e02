//! `twirl sweep` throughput against the same trials run one `twirl sim` at a time, in
//! trials per second (criterion's elements/s; times 60 for trials per minute).
//!
//! Four trials of the planar twirl in rapier2d, each to its cap of 6 regrasps (checked
//! before timing: all four complete them), with 0.1 mm of placement noise so that the
//! four differ:
//! - `twirl sim, one at a time`: four `twirl sim --config trial-K.toml` processes in turn,
//!   as a shell loop would run them (each writes its MCAP log, as `twirl sim` does);
//! - `twirl sweep --jobs 1` and `--jobs 2`: one `twirl sweep` process into a fresh
//!   results directory, planning (each scene built once to check it) included.
//!
//! The goal: `--jobs 2` at least 1.8 times the trials per second of one `twirl sim` at a
//! time. These are wall times of whole processes, so on a shared machine they carry its
//! load: compare the three on a quiet one.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use criterion::{Criterion, SamplingMode, Throughput, criterion_group, criterion_main};
use twirl_cli::sweep::plan::plan;
use twirl_cli::sweep::spec::Spec;

const TRIALS: u64 = 4;

const SPEC: &str = "\
[sweep]
repeats = 4
seed = 3
max_regrasps = 6
[config.sim.physics]
planar_engine = \"rapier2d\"
[config.sim.hand]
placement_noise_m = 0.0001
";

fn twirl(args: &[&str], dir: &Path) {
    let out = Command::new(env!("CARGO_BIN_EXE_twirl"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{args:?}: {out:?}");
}

/// A scratch directory with the spec and one `twirl sim` configuration per trial.
fn setup() -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("bench-sweep");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("sweep.toml"), SPEC).unwrap();
    let spec = Spec::parse(SPEC, "sweep.toml", &dir).unwrap();
    let plan = plan(&spec).unwrap();
    assert_eq!(plan.trials.len() as u64, TRIALS);
    for t in &plan.trials {
        let text = toml::to_string(&t.config).unwrap();
        std::fs::write(dir.join(format!("trial-{}.toml", t.id)), text).unwrap();
    }
    // Every trial completes the 6 regrasps: the figures are of whole trials.
    twirl(&["sweep", "--spec", "sweep.toml", "--out", "check"], &dir);
    let (_, rows) = twirl_cli::sweep::table::read(&dir.join("check/trials.csv")).unwrap();
    assert!(
        rows.iter().all(|r| r.outcome.regrasps_completed == 6),
        "{rows:?}"
    );
    dir
}

fn bench(c: &mut Criterion) {
    let dir = setup();
    let mut group = c.benchmark_group("sweep throughput, 6-regrasp trials");
    group.throughput(Throughput::Elements(TRIALS));
    // Seconds an iteration: the same iterations in every sample, as criterion advises
    // for long benchmarks, so 10 samples take 10 iterations, not 55.
    group.sampling_mode(SamplingMode::Flat);
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(20));
    group.bench_function("twirl sim, one at a time", |b| {
        b.iter_custom(|iters| {
            let started = Instant::now();
            for _ in 0..iters {
                for k in 0..TRIALS {
                    let config = format!("trial-{k}.toml");
                    let log = format!("trial-{k}.mcap");
                    twirl(
                        &[
                            "sim", "--config", &config, "--out", &log, "--force", "--json",
                        ],
                        &dir,
                    );
                }
            }
            started.elapsed()
        });
    });
    for jobs in ["1", "2"] {
        group.bench_function(format!("twirl sweep --jobs {jobs}"), |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    let out = dir.join("results");
                    let _ = std::fs::remove_dir_all(&out);
                    let started = Instant::now();
                    twirl(
                        &[
                            "sweep",
                            "--spec",
                            "sweep.toml",
                            "--out",
                            "results",
                            "--jobs",
                            jobs,
                        ],
                        &dir,
                    );
                    total += started.elapsed();
                }
                total
            });
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
