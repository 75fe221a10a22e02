//! [`execute`]: trials run on a pool of `jobs` threads, in id order as threads come free,
//! each a full `twirl sim` run ([`crate::run::recorder::drive`]); each finished trial's row
//! is appended to the table at once.
//!
//! Ctrl-C (the interrupt flag) stops the running trials between two steps and starts no
//! more; a stopped trial leaves no row, so the table holds only whole trials and a re-run
//! runs the stopped ones again.

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use clap::ValueEnum;
use rayon::prelude::*;

use super::plan::Trial;
use super::table::{Outcome, Row, TrialTable};
use crate::log::LogWriter;
use crate::run::Run;
use crate::run::recorder::{Recorder, drive};

/// Which trials keep their MCAP log (`--keep-logs`), in `logs/trial-<id>.mcap`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub enum KeepLogs {
    /// None: the sweep writes no MCAP.
    #[default]
    None,
    /// The trials that failed.
    Failed,
    /// Every trial.
    All,
}

/// How to run the trials.
#[derive(Debug, Clone)]
pub struct Options {
    /// Threads.
    pub jobs: usize,
    /// Which logs to keep.
    pub keep_logs: KeepLogs,
    /// Where kept logs go.
    pub logs_dir: PathBuf,
}

/// What a call to [`execute`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Executed {
    /// Trials run and recorded.
    pub recorded: usize,
    /// Whether Ctrl-C stopped it.
    pub interrupted: bool,
}

/// The log path of trial `id`.
pub fn log_path(dir: &Path, id: u64) -> PathBuf {
    dir.join(format!("trial-{id:06}.mcap"))
}

/// Runs `trial` to its end, or to `interrupt` (then `None`: nothing is kept).
pub fn run_trial(
    trial: &Trial,
    options: &Options,
    interrupt: &AtomicBool,
) -> Result<Option<Row>, String> {
    let row = |outcome| Row {
        trial: trial.id,
        seed: trial.seed,
        values: trial.values.clone(),
        outcome,
    };
    if let Some(why) = &trial.refused {
        return Ok(Some(row(Outcome::refused(why))));
    }
    let started = Instant::now();
    let mut run = Run::new(&trial.config).map_err(|e| format!("trial {}: {e}", trial.id))?;
    let mut recorder = match options.keep_logs {
        KeepLogs::None => None,
        KeepLogs::Failed | KeepLogs::All => {
            // Written to a temporary file, renamed in only if kept.
            let path = log_path(&options.logs_dir, trial.id);
            let log = LogWriter::create(&path, &trial.config, true).map_err(|e| e.to_string())?;
            Some(Recorder::new(log, trial.config.run.log_rate_hz, None))
        }
    };
    let interrupted =
        drive(&mut run, recorder.as_mut(), interrupt, |_, _| {}).map_err(|e| e.to_string())?;
    if interrupted {
        return Ok(None);
    }
    let summary = run.summary(started.elapsed().as_secs_f64(), false);
    let outcome = Outcome::of(
        &summary,
        trial.config.run.regrasps,
        trial.config.run.duration_s,
    );
    let keep = match options.keep_logs {
        KeepLogs::None => false,
        KeepLogs::Failed => !outcome.censored,
        KeepLogs::All => true,
    };
    if let Some(recorder) = recorder
        && keep
    {
        recorder.finish(&summary).map_err(|e| e.to_string())?;
    }
    Ok(Some(row(outcome)))
}

/// Runs `trials` on `options.jobs` threads, appending each finished trial's row to
/// `table` and handing it to `done`. The first error (a log or the table that cannot be
/// written) sets `interrupt`, which stops the rest.
pub fn execute(
    trials: &[&Trial],
    table: &mut TrialTable,
    options: &Options,
    interrupt: &AtomicBool,
    done: &(dyn Fn(&Row) + Sync),
) -> Result<Executed, String> {
    if options.keep_logs != KeepLogs::None {
        std::fs::create_dir_all(&options.logs_dir)
            .map_err(|e| format!("cannot make {}: {e}", options.logs_dir.display()))?;
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.jobs.max(1))
        .build()
        .map_err(|e| e.to_string())?;
    let table = Mutex::new(table);
    let recorded = Mutex::new(0_usize);
    pool.install(|| {
        trials.iter().par_bridge().try_for_each(|trial| {
            if interrupt.load(Ordering::Relaxed) {
                return Ok(());
            }
            let result = run_trial(trial, options, interrupt).and_then(|row| {
                let Some(row) = row else { return Ok(()) };
                let mut table = table
                    .lock()
                    .map_err(|_| "a trial thread panicked".to_owned())?;
                table.append(&row).map_err(|e| e.to_string())?;
                *recorded
                    .lock()
                    .map_err(|_| "a trial thread panicked".to_owned())? += 1;
                drop(table);
                done(&row);
                Ok(())
            });
            if result.is_err() {
                // Stops the trials running on the other threads.
                interrupt.store(true, Ordering::Relaxed);
            }
            result
        })
    })?;
    let recorded = *recorded
        .lock()
        .map_err(|_| "a trial thread panicked".to_owned())?;
    Ok(Executed {
        recorded,
        interrupted: interrupt.load(Ordering::Relaxed),
    })
}
