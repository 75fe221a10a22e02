//! `twirl sweep`: many `twirl sim` runs over a grid or random draws of the configuration's
//! fields, on every core or as the shards of a batch job, recorded as they finish;
//! `twirl sweep merge` joins the shards.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use clap::{Args, Subcommand};
use indicatif::{HumanDuration, ProgressBar, ProgressStyle};
use twirl_cli::log::interrupt_flag;
use twirl_cli::sweep::execute::{KeepLogs, Options, execute};
use twirl_cli::sweep::merge::merge;
use twirl_cli::sweep::plan::{Trial, plan};
use twirl_cli::sweep::report::Report;
use twirl_cli::sweep::results::{ResultsDir, planned};
use twirl_cli::sweep::shard::Shard;
use twirl_cli::sweep::sidecar::Sidecar;
use twirl_cli::sweep::spec::{EXAMPLE, Spec};
use twirl_cli::sweep::table::{self, TrialTable};

use crate::error::CliError;
use crate::figures::{check, print_stdout};

/// Arguments of `twirl sweep`.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SweepArgs {
    #[command(subcommand)]
    pub command: Option<SweepCommand>,
    /// The sweep's spec, TOML (`twirl sweep --example` prints one, every field documented)
    #[arg(long, value_name = "FILE", required_unless_present = "example")]
    pub spec: Option<PathBuf>,
    /// The results directory: trials.csv (a row a trial, appended as each finishes),
    /// sweep.json, summary.txt, plots/; the same command again resumes it
    #[arg(long, value_name = "DIR", required_unless_present = "example")]
    pub out: Option<PathBuf>,
    /// Trials run at once [default: the machine's cores]
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
    /// Run only the K-th (from 0) of N disjoint slices of the trials. Without it, a Slurm
    /// array job's or a Kubernetes Indexed Job's index is read from the environment
    #[arg(long, value_name = "K/N")]
    pub shard: Option<Shard>,
    /// The number of shards of a Kubernetes Indexed Job (its completions), whose
    /// JOB_COMPLETION_INDEX gives the index; overrides the spec's sweep.shards
    #[arg(long, value_name = "N")]
    pub shards: Option<u32>,
    /// Keep the MCAP log of the failed trials, or of all, in DIR/logs/ [default: none]
    #[arg(long, value_enum)]
    pub keep_logs: Option<KeepLogs>,
    /// Replace a results directory made by another spec, twirl build or shard
    #[arg(long)]
    pub force: bool,
    /// Print a documented example spec on stdout
    #[arg(long, conflicts_with_all = ["spec", "out", "shard", "shards", "jobs"])]
    pub example: bool,
}

/// `twirl sweep`'s subcommands.
#[derive(Debug, Subcommand)]
pub enum SweepCommand {
    /// Join the results directories of a sweep's shards into one, sorted by trial id:
    /// refused for shards of different specs or twirl builds, and for trials overlapping
    /// or missing
    Merge(MergeArgs),
}

/// Arguments of `twirl sweep merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The shards' results directories (e.g. results/shard-*)
    #[arg(required = true, value_name = "DIR")]
    pub shards: Vec<PathBuf>,
    /// The merged results directory
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Replace a results directory made by another sweep
    #[arg(long)]
    pub force: bool,
}

/// Runs `twirl sweep`.
pub fn run(args: &SweepArgs) -> Result<(), CliError> {
    if let Some(SweepCommand::Merge(m)) = &args.command {
        return run_merge(m);
    }
    if args.example {
        return print_stdout(EXAMPLE);
    }
    let (Some(spec_path), Some(out)) = (&args.spec, &args.out) else {
        return Err(CliError::BadInput("give --spec FILE and --out DIR".into()));
    };
    if let Some(jobs) = args.jobs {
        check("--jobs", jobs, jobs >= 1, "must be >= 1")?;
    }
    if let Some(n) = args.shards {
        check("--shards", n, n >= 1, "must be >= 1")?;
    }
    let spec = Spec::read(spec_path).map_err(|e| CliError::BadInput(e.to_string()))?;
    let shard = shard(args, &spec)?;
    let plan = plan(&spec).map_err(|e| CliError::BadInput(e.to_string()))?;
    let sidecar = Sidecar::new(&spec, plan.trials.len() as u64, shard);
    let results = ResultsDir(out.clone());
    results
        .prepare(&sidecar, args.force)
        .map_err(CliError::BadInput)?;
    let header = table::header(&plan.columns);
    let (mut trial_table, recorded) = TrialTable::open(&results.table(), &header)
        .map_err(|e| CliError::BadInput(e.to_string()))?;
    for row in &recorded {
        let matches = plan
            .trials
            .get(row.trial as usize)
            .is_some_and(|t| t.seed == row.seed && t.values == row.values);
        if !matches || shard.is_some_and(|s| !s.holds(row.trial)) {
            return Err(CliError::BadInput(format!(
                "{}: trial {} is not this sweep's (its seed or values differ); pass --force \
                 to start again",
                results.table().display(),
                row.trial
            )));
        }
    }
    let done: std::collections::BTreeSet<u64> = recorded.iter().map(|r| r.trial).collect();
    let to_run: Vec<&Trial> = plan
        .trials
        .iter()
        .filter(|t| shard.is_none_or(|s| s.holds(t.id)) && !done.contains(&t.id))
        .collect();
    let jobs = args.jobs.unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
    });
    eprintln!(
        "{} trials{}: {} recorded, {} to run on {jobs} threads",
        planned(sidecar.trials, shard),
        shard.map_or_else(String::new, |s| format!(
            " in shard {s} of {}",
            sidecar.trials
        )),
        recorded.len(),
        to_run.len()
    );
    let interrupt = interrupt_flag().map_err(|e| CliError::Failed(e.to_string()))?;
    let terminal = std::io::stderr().is_terminal();
    let bar = progress_bar(to_run.len(), terminal);
    let failed = AtomicUsize::new(recorded.iter().filter(|r| !r.outcome.censored).count());
    let ran = AtomicUsize::new(0);
    let started = Instant::now();
    // Without a terminal (a batch job's output file), a line at most every
    // PROGRESS_LINE_EVERY and one at the end stand for the bar.
    let last_line = Mutex::new(started);
    let options = Options {
        jobs,
        keep_logs: args.keep_logs.unwrap_or_default(),
        logs_dir: results.logs(),
    };
    let executed = execute(&to_run, &mut trial_table, &options, &interrupt, &|row| {
        if !row.outcome.censored {
            failed.fetch_add(1, Ordering::Relaxed);
        }
        let ran = ran.fetch_add(1, Ordering::Relaxed) + 1;
        let minutes = started.elapsed().as_secs_f64() / 60.0;
        let per_minute = if minutes > 0.0 {
            ran as f64 / minutes
        } else {
            0.0
        };
        let failed = failed.load(Ordering::Relaxed);
        bar.inc(1);
        bar.set_message(format!(
            "{failed} failed so far, {per_minute:.1} trials/min"
        ));
        if terminal {
            return;
        }
        let Ok(mut last) = last_line.lock() else {
            return;
        };
        if ran == to_run.len() || last.elapsed() >= PROGRESS_LINE_EVERY {
            *last = Instant::now();
            let left = (to_run.len() - ran) as f64 / per_minute.max(f64::MIN_POSITIVE) * 60.0;
            eprintln!(
                "trials {ran}/{} done, {failed} failed so far, {per_minute:.1} trials/min, {} left",
                to_run.len(),
                HumanDuration(Duration::from_secs_f64(left.min(1e9)))
            );
        }
    })
    .map_err(CliError::Failed)?;
    bar.finish_and_clear();
    drop(trial_table);
    let (_, rows) = table::read(&results.table()).map_err(|e| CliError::Failed(e.to_string()))?;
    let report = results
        .finish(&spec, &sidecar, &rows)
        .map_err(CliError::Failed)?;
    print_report(&report, &results)?;
    if executed.interrupted {
        return Err(CliError::Interrupted(format!(
            "interrupted by Ctrl-C: {} of {} trials are in {}; the same command resumes",
            rows.len(),
            planned(sidecar.trials, shard),
            results.table().display()
        )));
    }
    Ok(())
}

/// The shard to run: `--shard`, or the batch engine's index from the environment.
fn shard(args: &SweepArgs, spec: &Spec) -> Result<Option<Shard>, CliError> {
    if let Some(shard) = args.shard {
        if let Some(n) = args.shards
            && n != shard.count
        {
            return Err(CliError::BadInput(format!(
                "--shards = {n}: --shard {shard} says {}",
                shard.count
            )));
        }
        return Ok(Some(shard));
    }
    let from_env = Shard::from_env(|name| std::env::var(name).ok(), args.shards.or(spec.shards))
        .map_err(CliError::BadInput)?;
    match from_env {
        Some((shard, engine)) => {
            eprintln!("shard {shard}, from the {engine} environment");
            Ok(Some(shard))
        }
        None => match args.shards {
            Some(n) => Err(CliError::BadInput(format!(
                "--shards = {n}: JOB_COMPLETION_INDEX is not set, so there is no shard index \
                 (give --shard K/{n})"
            ))),
            None => Ok(None),
        },
    }
}

/// How often a sweep without a terminal prints its progress line.
const PROGRESS_LINE_EVERY: Duration = Duration::from_secs(60);

fn progress_bar(trials: usize, terminal: bool) -> ProgressBar {
    if !terminal {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(trials as u64);
    let style =
        ProgressStyle::with_template("{spinner} trials {pos}/{len} [{bar:20}] {msg}, {eta} left")
            .map(|s| s.progress_chars("=> "))
            .unwrap_or_else(|_| ProgressStyle::default_bar());
    bar.set_style(style);
    bar.enable_steady_tick(Duration::from_millis(200));
    bar
}

fn print_report(report: &Report, results: &ResultsDir) -> Result<(), CliError> {
    print_stdout(&format!(
        "{report}\n\nresults      {} (trials.csv, sweep.json, summary.txt, plots/)\n",
        results.0.display()
    ))
}

fn run_merge(args: &MergeArgs) -> Result<(), CliError> {
    let (_, _, report) = merge(&args.shards, &args.out, args.force).map_err(CliError::BadInput)?;
    print_report(&report, &ResultsDir(args.out.clone()))
}
