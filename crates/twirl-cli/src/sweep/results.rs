//! [`ResultsDir`]: a sweep's `--out` directory: `sweep.json` (the [`Sidecar`]),
//! `trials.csv` (the [`super::table`]), `summary.txt` (the [`Report`]), `plots/` (one SVG
//! per swept column) and `logs/` (the kept MCAP logs).
//!
//! A directory is reused only by the sweep that made it: same spec, same twirl, same
//! shard; anything else is refused, naming what differs, unless `force` clears it.

use std::io::Write;
use std::path::{Path, PathBuf};

use super::plots;
use super::report::Report;
use super::shard::Shard;
use super::sidecar::Sidecar;
use super::spec::Spec;
use super::table::{self, Row};
use crate::output::OutputFile;

/// A results directory.
#[derive(Debug, Clone)]
pub struct ResultsDir(pub PathBuf);

/// Trials of a sweep of `trials` in `shard` (all without one).
pub fn planned(trials: u64, shard: Option<Shard>) -> u64 {
    match shard {
        None => trials,
        Some(s) => (0..trials).filter(|id| s.holds(*id)).count() as u64,
    }
}

fn describe(shard: Option<Shard>) -> String {
    shard.map_or_else(|| "the whole sweep".into(), |s| format!("shard {s}"))
}

impl ResultsDir {
    /// The sidecar's path.
    pub fn sidecar(&self) -> PathBuf {
        self.0.join("sweep.json")
    }

    /// The trial table's path.
    pub fn table(&self) -> PathBuf {
        self.0.join("trials.csv")
    }

    /// The kept logs' directory.
    pub fn logs(&self) -> PathBuf {
        self.0.join("logs")
    }

    /// The plots' directory.
    pub fn plots(&self) -> PathBuf {
        self.0.join("plots")
    }

    /// The summary's path.
    pub fn summary(&self) -> PathBuf {
        self.0.join("summary.txt")
    }

    /// Makes the directory ready for `sidecar`'s sweep: new, or holding that same sweep's
    /// rows (which are kept). Another sweep's directory is refused, or with `force`
    /// cleared.
    pub fn prepare(&self, sidecar: &Sidecar, force: bool) -> Result<(), String> {
        let dir = self.0.display();
        std::fs::create_dir_all(&self.0).map_err(|e| format!("cannot make {dir}: {e}"))?;
        let conflict = if self.sidecar().exists() {
            let old = Sidecar::read(&self.sidecar())?;
            if old.spec_hash != sidecar.spec_hash {
                Some(format!(
                    "{dir} holds the results of another spec ({} with hash {}; {} has {})",
                    old.spec_file,
                    short(&old.spec_hash),
                    sidecar.spec_file,
                    short(&sidecar.spec_hash)
                ))
            } else if old.made_by() != sidecar.made_by() {
                Some(format!(
                    "{dir} was made by twirl {}, this is twirl {}: its rows would mix two \
                     versions",
                    old.made_by(),
                    sidecar.made_by()
                ))
            } else if old.shard != sidecar.shard {
                Some(format!(
                    "{dir} holds {}, this run is {}",
                    describe(old.shard),
                    describe(sidecar.shard)
                ))
            } else {
                None
            }
        } else if self.table().exists() {
            Some(format!("{dir} holds a trials.csv without its sweep.json"))
        } else {
            None
        };
        match conflict {
            Some(why) if !force => {
                return Err(format!(
                    "--out: {why}; pass --force to replace them, or choose another --out"
                ));
            }
            Some(_) => self.clear()?,
            None => {}
        }
        sidecar.write(&self.sidecar())
    }

    fn clear(&self) -> Result<(), String> {
        for file in [self.table(), self.summary(), self.sidecar()] {
            if file.exists() {
                std::fs::remove_file(&file)
                    .map_err(|e| format!("cannot remove {}: {e}", file.display()))?;
            }
        }
        for dir in [self.logs(), self.plots()] {
            if dir.exists() {
                std::fs::remove_dir_all(&dir)
                    .map_err(|e| format!("cannot remove {}: {e}", dir.display()))?;
            }
        }
        Ok(())
    }

    /// Summarises `rows` of `spec`'s sweep into `summary.txt` and `plots/`; when they are
    /// every planned trial, rewrites the table sorted by trial id first.
    pub fn finish(&self, spec: &Spec, sidecar: &Sidecar, rows: &[Row]) -> Result<Report, String> {
        let planned = planned(sidecar.trials, sidecar.shard);
        if rows.len() as u64 == planned {
            table::write_sorted(&self.table(), &table::header(&sidecar.columns), rows)
                .map_err(|e| e.to_string())?;
        }
        let report = Report::new(spec, planned, rows);
        let mut output = OutputFile::create(&self.summary(), true).map_err(|e| e.to_string())?;
        output
            .file_mut()
            .write_all(format!("{report}\n").as_bytes())
            .map_err(|e| format!("cannot write {}: {e}", self.summary().display()))?;
        output.persist().map_err(|e| e.to_string())?;
        plots::write_all(&report, &self.plots())?;
        Ok(report)
    }
}

/// The first 12 hex digits of a hash, enough to tell two apart in a message.
fn short(hash: &str) -> &str {
    hash.get(..12).unwrap_or(hash)
}

/// Reads a results directory's sidecar and rows, checking that the rows are its sweep's.
pub fn read(dir: &Path) -> Result<(Sidecar, Vec<Row>), String> {
    let results = ResultsDir(dir.to_path_buf());
    let sidecar = Sidecar::read(&results.sidecar())?;
    let (header, rows) = table::read(&results.table()).map_err(|e| e.to_string())?;
    if header != table::header(&sidecar.columns) {
        return Err(format!(
            "{}: its columns are not those of its sweep.json",
            results.table().display()
        ));
    }
    Ok((sidecar, rows))
}
