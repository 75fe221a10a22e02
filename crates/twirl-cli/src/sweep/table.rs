//! [`TrialTable`]: `trials.csv`, one row a trial, appended as trials finish.
//!
//! Each row is written whole and synced before the next, so a crash or a second Ctrl-C
//! can leave at most one partial last line; [`TrialTable::open`] cuts it off, and the
//! trial it belonged to runs again. Once every trial of the sweep (or shard) is in, the
//! table is rewritten sorted by trial id, by rename, so it is never half-written.

use std::collections::BTreeSet;
use std::fmt;
use std::fs::{File, OpenOptions};
use std::io::{self, Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use crate::output::OutputFile;
use crate::run::summary::RunSummary;

/// The columns before the swept ones.
pub const ID_COLUMNS: [&str; 2] = ["trial", "seed"];

/// The columns after the swept ones: the trial's outcome.
pub const OUTCOME_COLUMNS: [&str; 10] = [
    "regrasps_completed",
    "half_revolutions",
    "censored",
    "rotation_deg",
    "translation_per_revolution_mm",
    "failure",
    "failure_time_s",
    "failure_detail",
    "sim_seconds",
    "wall_seconds",
];

/// The failure mode of a trial whose scene the simulator refused (for its seed).
pub const REFUSED: &str = "refused";

/// The failure mode of a trial that ran out of simulated time before its cap, without a
/// failure of the simulator's: too slow a gait is not a twirl that lasts.
pub const TIMEOUT: &str = "timeout";

/// How a trial ended.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Regrasps completed.
    pub regrasps_completed: u32,
    /// Whole half-revolutions turned.
    pub half_revolutions: u32,
    /// No failure: the trial reached the cap (its life is a lower bound).
    pub censored: bool,
    /// Total rotation, degrees.
    pub rotation_deg: f64,
    /// Net translation of the bar per revolution, mm (none below one revolution).
    pub translation_per_revolution_mm: Option<f64>,
    /// The failure mode, if it failed.
    pub failure: Option<String>,
    /// When it failed, simulated s.
    pub failure_time_s: Option<f64>,
    /// What was seen at the failure.
    pub failure_detail: Option<String>,
    /// Simulated time, s.
    pub sim_seconds: f64,
    /// Wall time of the trial, s.
    pub wall_seconds: f64,
}

impl Outcome {
    /// The outcome of a finished run whose cap was `cap` regrasps in `duration_s` of
    /// simulated time. Censored only when it reached the cap; a run that used up its
    /// time first, without failing, failed by [`TIMEOUT`].
    pub fn of(summary: &RunSummary, cap: u32, duration_s: f64) -> Self {
        let completed = summary.regrasps_completed as u32;
        let (failure, failure_time_s, failure_detail) = match &summary.failure {
            Some(mode) => (
                Some(mode.clone()),
                summary.failure_time_s,
                summary.failure_detail.clone(),
            ),
            None if completed < cap => (
                Some(TIMEOUT.to_owned()),
                Some(summary.sim_seconds),
                Some(format!(
                    "{completed} of {cap} regrasps in the {duration_s} s of simulated time \
                     allowed (raise [config.run] duration_s for a slower gait)"
                )),
            ),
            None => (None, None, None),
        };
        Self {
            regrasps_completed: completed,
            half_revolutions: summary.half_revolutions,
            censored: failure.is_none(),
            rotation_deg: summary.rotation_deg,
            translation_per_revolution_mm: summary.translation_per_revolution_mm,
            failure,
            failure_time_s,
            failure_detail,
            sim_seconds: summary.sim_seconds,
            wall_seconds: summary.wall_seconds,
        }
    }

    /// The outcome of a trial the simulator refused to build, `why`.
    pub fn refused(why: &str) -> Self {
        Self {
            regrasps_completed: 0,
            half_revolutions: 0,
            censored: false,
            rotation_deg: 0.0,
            translation_per_revolution_mm: None,
            failure: Some(REFUSED.to_owned()),
            failure_time_s: Some(0.0),
            failure_detail: Some(why.to_owned()),
            sim_seconds: 0.0,
            wall_seconds: 0.0,
        }
    }
}

/// One row of the table.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The trial's id.
    pub trial: u64,
    /// Its seed.
    pub seed: u64,
    /// Its swept values, as written.
    pub values: Vec<String>,
    /// How it ended.
    pub outcome: Outcome,
}

impl Row {
    /// The row as CSV cells, in the table's column order.
    pub fn cells(&self) -> Vec<String> {
        let o = &self.outcome;
        let opt = |v: Option<f64>| v.map_or_else(String::new, |v| v.to_string());
        let mut cells = vec![self.trial.to_string(), self.seed.to_string()];
        cells.extend(self.values.iter().cloned());
        cells.extend([
            o.regrasps_completed.to_string(),
            o.half_revolutions.to_string(),
            o.censored.to_string(),
            o.rotation_deg.to_string(),
            opt(o.translation_per_revolution_mm),
            o.failure.clone().unwrap_or_default(),
            opt(o.failure_time_s),
            o.failure_detail.clone().unwrap_or_default(),
            o.sim_seconds.to_string(),
            o.wall_seconds.to_string(),
        ]);
        cells
    }

    fn parse(cells: &csv::StringRecord, swept: usize, line: u64) -> Result<Self, String> {
        let cell = |i: usize| cells.get(i).unwrap_or("");
        let column = |i: usize| {
            let outcome = i.checked_sub(2 + swept);
            outcome.map_or("trial or seed", |o| OUTCOME_COLUMNS[o])
        };
        let bad =
            |i: usize, why: &str| format!("line {line}: {} = {:?}: {why}", column(i), cell(i));
        let int = |i: usize| {
            cell(i)
                .parse::<u64>()
                .map_err(|_| bad(i, "not a whole number"))
        };
        let float = |i: usize| cell(i).parse::<f64>().map_err(|_| bad(i, "not a number"));
        let opt_float = |i: usize| match cell(i) {
            "" => Ok(None),
            _ => float(i).map(Some),
        };
        let text = |i: usize| Some(cell(i).to_owned()).filter(|s| !s.is_empty());
        let o = 2 + swept;
        let small =
            |i: usize| int(i).and_then(|v| u32::try_from(v).map_err(|_| bad(i, "too large")));
        Ok(Self {
            trial: int(0)?,
            seed: int(1)?,
            values: (2..o).map(|i| cell(i).to_owned()).collect(),
            outcome: Outcome {
                regrasps_completed: small(o)?,
                half_revolutions: small(o + 1)?,
                censored: cell(o + 2)
                    .parse()
                    .map_err(|_| bad(o + 2, "not true or false"))?,
                rotation_deg: float(o + 3)?,
                translation_per_revolution_mm: opt_float(o + 4)?,
                failure: text(o + 5),
                failure_time_s: opt_float(o + 6)?,
                failure_detail: text(o + 7),
                sim_seconds: float(o + 8)?,
                wall_seconds: float(o + 9)?,
            },
        })
    }
}

/// The whole header for `swept` columns.
pub fn header(swept: &[String]) -> Vec<String> {
    ID_COLUMNS
        .iter()
        .map(|c| c.to_string())
        .chain(swept.iter().cloned())
        .chain(OUTCOME_COLUMNS.iter().map(|c| c.to_string()))
        .collect()
}

/// A table that cannot be read or written.
#[derive(Debug)]
pub struct TableError(pub String);

impl fmt::Display for TableError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for TableError {}

fn csv_line(cells: &[String]) -> Result<Vec<u8>, TableError> {
    let mut writer = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    writer
        .write_record(cells)
        .map_err(|e| TableError(e.to_string()))?;
    writer.into_inner().map_err(|e| TableError(e.to_string()))
}

/// Reads the table at `path`: its header and its complete rows (a partial last line, from
/// a crash, is left out). A row twice is an error.
pub fn read(path: &Path) -> Result<(Vec<String>, Vec<Row>), TableError> {
    let shown = path.display();
    let error = |e: String| TableError(format!("{shown}: {e}"));
    let mut bytes = Vec::new();
    File::open(path)
        .and_then(|mut f| f.read_to_end(&mut bytes))
        .map_err(|e| error(format!("cannot read it: {e}")))?;
    let complete = bytes.iter().rposition(|b| *b == b'\n').map_or(0, |i| i + 1);
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(&bytes[..complete]);
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| error(e.to_string()))?
        .iter()
        .map(str::to_owned)
        .collect();
    if header.len() < ID_COLUMNS.len() + OUTCOME_COLUMNS.len()
        || header[..2] != ID_COLUMNS
        || header[header.len() - OUTCOME_COLUMNS.len()..] != OUTCOME_COLUMNS
    {
        return Err(error("not a twirl sweep trial table (its header)".into()));
    }
    let swept = header.len() - ID_COLUMNS.len() - OUTCOME_COLUMNS.len();
    let mut rows = Vec::new();
    let mut seen = BTreeSet::new();
    for (i, record) in reader.records().enumerate() {
        let line = i as u64 + 2;
        let record = record.map_err(|e| error(format!("line {line}: {e}")))?;
        let row = Row::parse(&record, swept, line).map_err(error)?;
        if !seen.insert(row.trial) {
            return Err(error(format!(
                "line {line}: trial {} is there twice",
                row.trial
            )));
        }
        rows.push(row);
    }
    Ok((header, rows))
}

/// `trials.csv` open for appending.
#[derive(Debug)]
pub struct TrialTable {
    path: PathBuf,
    file: File,
}

impl TrialTable {
    /// Opens the table at `path` with `header`, creating it if it is not there, and gives
    /// the rows it holds. A partial last line is cut off; a header other than `header` is
    /// an error.
    pub fn open(path: &Path, header: &[String]) -> Result<(Self, Vec<Row>), TableError> {
        let shown = path.display();
        let io = |e: io::Error| TableError(format!("{shown}: {e}"));
        let rows = if path.exists() {
            let (found, rows) = read(path)?;
            if found != header {
                return Err(TableError(format!(
                    "{shown}: its columns ({}) are not this sweep's ({})",
                    found.join(","),
                    header.join(",")
                )));
            }
            let mut file = OpenOptions::new().write(true).open(path).map_err(io)?;
            let mut bytes = Vec::new();
            File::open(path)
                .and_then(|mut f| f.read_to_end(&mut bytes))
                .map_err(io)?;
            let complete = bytes.iter().rposition(|b| *b == b'\n').map_or(0, |i| i + 1);
            if complete < bytes.len() {
                file.set_len(complete as u64).map_err(io)?;
                file.sync_all().map_err(io)?;
            }
            file.seek(SeekFrom::End(0)).map_err(io)?;
            rows
        } else {
            let mut output =
                OutputFile::create(path, false).map_err(|e| TableError(e.to_string()))?;
            output
                .file_mut()
                .write_all(&csv_line(header)?)
                .map_err(io)?;
            output.persist().map_err(|e| TableError(e.to_string()))?;
            Vec::new()
        };
        let file = OpenOptions::new().append(true).open(path).map_err(io)?;
        Ok((
            Self {
                path: path.to_path_buf(),
                file,
            },
            rows,
        ))
    }

    /// Appends `row` in one write and syncs it to disk.
    pub fn append(&mut self, row: &Row) -> Result<(), TableError> {
        let line = csv_line(&row.cells())?;
        let io = |e: io::Error| TableError(format!("{}: {e}", self.path.display()));
        self.file.write_all(&line).map_err(io)?;
        self.file.sync_data().map_err(io)
    }
}

/// Writes `rows` sorted by trial id as the table at `path`, replacing it by rename.
pub fn write_sorted(path: &Path, header: &[String], rows: &[Row]) -> Result<(), TableError> {
    let mut sorted: Vec<&Row> = rows.iter().collect();
    sorted.sort_by_key(|r| r.trial);
    let mut bytes = csv_line(header)?;
    for row in sorted {
        bytes.extend(csv_line(&row.cells())?);
    }
    let mut output = OutputFile::create(path, true).map_err(|e| TableError(e.to_string()))?;
    output
        .file_mut()
        .write_all(&bytes)
        .map_err(|e| TableError(format!("{}: {e}", path.display())))?;
    output.persist().map_err(|e| TableError(e.to_string()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(trial: u64, failure: Option<&str>) -> Row {
        Row {
            trial,
            seed: 99 + trial,
            values: vec!["0.001".into(), "paper, \"quoted\"".into()],
            outcome: Outcome {
                regrasps_completed: 3,
                half_revolutions: 1,
                censored: failure.is_none(),
                rotation_deg: 181.25,
                translation_per_revolution_mm: None,
                failure: failure.map(str::to_owned),
                failure_time_s: failure.map(|_| 4.5),
                failure_detail: failure.map(|_| "thumb, 3 N".to_owned()),
                sim_seconds: 4.5,
                wall_seconds: 0.25,
            },
        }
    }

    fn swept() -> Vec<String> {
        vec!["a[0]".into(), "b".into()]
    }

    #[test]
    fn rows_read_back_as_appended_and_a_partial_line_is_cut() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("trials.csv");
        let header = header(&swept());
        let (mut table, rows) = TrialTable::open(&path, &header).unwrap();
        assert!(rows.is_empty());
        table.append(&row(4, None)).unwrap();
        table.append(&row(1, Some("dropped"))).unwrap();
        drop(table);
        // A crash in the middle of the third row.
        let mut f = OpenOptions::new().append(true).open(&path).unwrap();
        f.write_all(b"7,106,0.001,x,3").unwrap();
        drop(f);
        let (mut table, rows) = TrialTable::open(&path, &header).unwrap();
        assert_eq!(rows, [row(4, None), row(1, Some("dropped"))]);
        table.append(&row(7, None)).unwrap();
        let (_, rows) = read(&path).unwrap();
        assert_eq!(rows.len(), 3);
        assert_eq!(rows[2], row(7, None));
        write_sorted(&path, &header, &rows).unwrap();
        let (_, sorted) = read(&path).unwrap();
        assert_eq!(
            sorted.iter().map(|r| r.trial).collect::<Vec<_>>(),
            [1, 4, 7]
        );
    }

    fn summary(regrasps: usize, failure: Option<&str>) -> RunSummary {
        RunSummary {
            regrasps_completed: regrasps,
            rotation_deg: 60.0 * regrasps as f64,
            half_revolutions: regrasps as u32 / 3,
            per_regrasp_deg: vec![60.0; regrasps],
            predicted_slip_deg: vec![None; regrasps],
            measured_slip_deg: vec![0.0; regrasps],
            net_slip_mm: 0.5,
            failure: failure.map(str::to_owned),
            failure_detail: failure.map(|_| "thumb off the face".to_owned()),
            failure_time_s: failure.map(|_| 3.25),
            sim_seconds: 15.0,
            wall_seconds: 2.0,
            steps_per_second: 7500.0,
            real_time_factor: 7.5,
            translation_per_revolution_mm: None,
            max_excursion_mm: 1.0,
            pose_estimate_error: None,
            displacement_per_revolution_mm: Vec::new(),
            steps: 15_000,
            interrupted: false,
            regrasps: Vec::new(),
        }
    }

    #[test]
    fn only_a_trial_at_its_cap_is_censored_and_one_out_of_time_is_a_timeout() {
        let capped = Outcome::of(&summary(6, None), 6, 15.0);
        assert!(capped.censored && capped.failure.is_none());
        assert_eq!(capped.failure_time_s, None);
        let failed = Outcome::of(&summary(2, Some("dropped")), 6, 15.0);
        assert!(!failed.censored);
        assert_eq!(failed.failure.as_deref(), Some("dropped"));
        assert_eq!(failed.failure_time_s, Some(3.25));
        // No failure, but 4 of 6 regrasps when the 15 s ran out.
        let slow = Outcome::of(&summary(4, None), 6, 15.0);
        assert!(!slow.censored);
        assert_eq!(slow.failure.as_deref(), Some(TIMEOUT));
        assert_eq!(slow.failure_time_s, Some(15.0));
        assert!(
            slow.failure_detail
                .as_deref()
                .unwrap()
                .starts_with("4 of 6 regrasps in the 15 s"),
            "{slow:?}"
        );
    }

    #[test]
    fn another_sweeps_columns_and_a_duplicate_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("trials.csv");
        let (mut table, _) = TrialTable::open(&path, &header(&swept())).unwrap();
        table.append(&row(2, None)).unwrap();
        let e = TrialTable::open(&path, &header(&["c".to_owned()])).unwrap_err();
        assert!(e.0.contains("are not this sweep's"), "{e}");
        table.append(&row(2, None)).unwrap();
        let e = read(&path).unwrap_err();
        assert!(e.0.ends_with("line 3: trial 2 is there twice"), "{e}");
    }
}
