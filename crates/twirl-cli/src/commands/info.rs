//! `twirl info FILE`: a log's channels, message counts, duration and run summary.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use twirl_cli::log::info::read_info;

use crate::error::CliError;

/// Arguments of `twirl info`.
#[derive(Debug, Args)]
pub struct InfoArgs {
    /// The log, an MCAP file written by `twirl sim`.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
}

/// Reads the log through and prints what it holds.
pub fn run(args: &InfoArgs) -> Result<(), CliError> {
    let info = read_info(&args.file).map_err(|e| CliError::BadInput(e.to_string()))?;
    let mut stdout = std::io::stdout().lock();
    write!(stdout, "{info}")
        .and_then(|()| stdout.flush())
        .map_err(|e| CliError::Failed(format!("writing stdout: {e}")))
}
