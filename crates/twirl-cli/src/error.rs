//! The one error type of the command line, and its exit codes.

use std::fmt;
use std::process::ExitCode;

/// A failure to report on one line of stderr.
#[derive(Debug)]
pub enum CliError {
    /// The user's input is wrong (a file, a field, a value): exit code 2.
    BadInput(String),
    /// Something failed while running (e.g. writing stdout): exit code 1.
    Failed(String),
    /// Ctrl-C stopped a run that still finished its outputs: exit code 130, as a shell
    /// reports SIGINT.
    Interrupted(String),
}

impl CliError {
    /// 2 for bad input, as for a bad command line; 1 otherwise.
    pub fn exit_code(&self) -> ExitCode {
        match self {
            Self::BadInput(_) => ExitCode::from(2),
            Self::Failed(_) => ExitCode::from(1),
            Self::Interrupted(_) => ExitCode::from(130),
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // One line whatever the source said.
        let (Self::BadInput(m) | Self::Failed(m) | Self::Interrupted(m)) = self;
        f.write_str(&m.replace(['\n', '\r'], " "))
    }
}

impl std::error::Error for CliError {}
