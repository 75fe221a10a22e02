//! [`Sidecar`]: `sweep.json` beside the trial table: the spec that made it (its text, its
//! base file's, their hash), the twirl that ran it (version, git commit, whether the tree
//! had uncommitted changes), the number of trials and the shard.

use std::io::Write;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::shard::Shard;
use super::spec::Spec;
use crate::output::OutputFile;

/// The git commit the binary was built from (`unknown` outside a git checkout).
pub const GIT_COMMIT: &str = env!("TWIRL_GIT_COMMIT");

/// Whether the tree had uncommitted changes at the build: `true`, `false` or `unknown`.
pub const GIT_DIRTY: &str = env!("TWIRL_GIT_DIRTY");

/// What a results directory was made by.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sidecar {
    /// twirl's version.
    pub twirl_version: String,
    /// The git commit of the binary.
    pub commit: String,
    /// Whether the binary's tree had uncommitted changes (`true`, `false`, `unknown`).
    pub dirty: String,
    /// SHA-256 of the spec and its base file ([`Spec::hash`]).
    pub spec_hash: String,
    /// The spec's file, as given.
    pub spec_file: String,
    /// The spec's text.
    pub spec: String,
    /// The base configuration file, as the spec names it.
    pub base_file: Option<String>,
    /// Its text.
    pub base: Option<String>,
    /// Trials in the whole sweep (all shards).
    pub trials: u64,
    /// The slice of them this directory holds (`null`: all of them).
    pub shard: Option<Shard>,
    /// The swept columns of the trial table.
    pub columns: Vec<String>,
}

impl Sidecar {
    /// The sidecar of `spec` with `trials` trials, run by this binary as `shard`.
    pub fn new(spec: &Spec, trials: u64, shard: Option<Shard>) -> Self {
        Self {
            twirl_version: env!("CARGO_PKG_VERSION").to_owned(),
            commit: GIT_COMMIT.to_owned(),
            dirty: GIT_DIRTY.to_owned(),
            spec_hash: spec.hash(),
            spec_file: spec.source.clone(),
            spec: spec.text.clone(),
            base_file: spec.base.as_ref().map(|b| b.given.display().to_string()),
            base: spec.base.as_ref().map(|b| b.text.clone()),
            trials,
            shard,
            columns: spec.columns(),
        }
    }

    /// The twirl that made it: `commit` (with ` (dirty)` if so).
    pub fn made_by(&self) -> String {
        match self.dirty.as_str() {
            "false" => self.commit.clone(),
            "true" => format!("{} (dirty)", self.commit),
            _ => format!("{} (dirty: {})", self.commit, self.dirty),
        }
    }

    /// Reads `path`.
    pub fn read(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// Writes it to `path`, replacing what is there by rename.
    pub fn write(&self, path: &Path) -> Result<(), String> {
        let text = serde_json::to_string_pretty(self).map_err(|e| e.to_string())?;
        let mut output = OutputFile::create(path, true).map_err(|e| e.to_string())?;
        output
            .file_mut()
            .write_all(format!("{text}\n").as_bytes())
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        output.persist().map(drop).map_err(|e| e.to_string())
    }
}
