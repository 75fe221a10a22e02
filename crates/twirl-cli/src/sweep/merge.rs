//! [`merge`]: the shards of a batch job joined into one results directory, which then
//! holds what the same spec run on one machine would: the same rows, sorted by trial id,
//! in every column but `wall_seconds`.
//!
//! Shards of different specs or of different twirl builds are refused, as are a trial in
//! two shards, a trial in the wrong shard and a trial missing, each named.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use super::report::Report;
use super::results::{self, ResultsDir};
use super::sidecar::Sidecar;
use super::spec::Spec;
use super::table::Row;

/// How many missing trials a refusal lists before it says how many more.
const LISTED: usize = 10;

/// Joins the results directories `shards` into `out` (refused if `out` holds another
/// sweep, unless `force`). Gives the merged sidecar, the rows by trial id and the report.
pub fn merge(
    shards: &[PathBuf],
    out: &Path,
    force: bool,
) -> Result<(Sidecar, Vec<Row>, Report), String> {
    let Some(first_dir) = shards.first() else {
        return Err("give the shards' results directories to merge".into());
    };
    let mut first: Option<Sidecar> = None;
    let mut owner: BTreeMap<u64, &Path> = BTreeMap::new();
    let mut rows = Vec::new();
    let mut indices: BTreeMap<u32, &Path> = BTreeMap::new();
    for dir in shards {
        let (sidecar, shard_rows) = results::read(dir)?;
        let shown = dir.display();
        let Some(shard) = sidecar.shard else {
            return Err(format!("{shown} holds a whole sweep, not a shard"));
        };
        match &first {
            None => first = Some(sidecar.clone()),
            Some(f) => {
                let first_shown = first_dir.display();
                if f.spec_hash != sidecar.spec_hash {
                    return Err(format!(
                        "{shown} is of another spec than {first_shown} ({} and {}, hashes {} and \
                         {})",
                        sidecar.spec_file, f.spec_file, sidecar.spec_hash, f.spec_hash
                    ));
                }
                if f.made_by() != sidecar.made_by() {
                    return Err(format!(
                        "{shown} was made by twirl {}, {first_shown} by twirl {}",
                        sidecar.made_by(),
                        f.made_by()
                    ));
                }
                if f.shard.map(|s| s.count) != Some(shard.count) {
                    return Err(format!(
                        "{shown} is shard {shard}, {first_shown} is of another count ({})",
                        f.shard.map(|s| s.to_string()).unwrap_or_default()
                    ));
                }
            }
        }
        if let Some(twin) = indices.insert(shard.index, dir) {
            return Err(format!(
                "{shown} and {} are both shard {shard}",
                twin.display()
            ));
        }
        for row in shard_rows {
            if !shard.holds(row.trial) || row.trial >= sidecar.trials {
                return Err(format!(
                    "{shown}: trial {} is not in shard {shard}",
                    row.trial
                ));
            }
            if let Some(other) = owner.insert(row.trial, dir) {
                return Err(format!(
                    "trial {} is in both {} and {shown}",
                    row.trial,
                    other.display()
                ));
            }
            rows.push(row);
        }
    }
    let Some(sidecar) = first else {
        return Err("no shards".into());
    };
    let missing: Vec<u64> = (0..sidecar.trials)
        .filter(|id| !owner.contains_key(id))
        .collect();
    if !missing.is_empty() {
        let count = sidecar.shard.map_or(1, |s| s.count);
        let listed: Vec<String> = missing
            .iter()
            .take(LISTED)
            .map(|id| {
                let index = (id % u64::from(count)) as u32;
                let place = indices.get(&index).map_or_else(
                    || format!("shard {index}/{count}, not given"),
                    |d| format!("shard {index}/{count}, {}", d.display()),
                );
                format!("{id} ({place})")
            })
            .collect();
        let more = missing.len().saturating_sub(LISTED);
        return Err(format!(
            "{} of {} trials are missing: {}{}",
            missing.len(),
            sidecar.trials,
            listed.join(", "),
            if more > 0 {
                format!(" and {more} more")
            } else {
                String::new()
            }
        ));
    }
    rows.sort_by_key(|r| r.trial);
    let merged = Sidecar {
        shard: None,
        ..sidecar
    };
    let spec = Spec::from_sidecar(&merged).map_err(|e| e.to_string())?;
    let results = ResultsDir(out.to_path_buf());
    results.prepare(&merged, force)?;
    let report = results.finish(&spec, &merged, &rows)?;
    Ok((merged, rows, report))
}
