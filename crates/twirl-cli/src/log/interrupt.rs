//! Ctrl-C as a flag, so a run can stop between steps and finish its log.
//!
//! By default SIGINT ends the process on the spot, no destructor runs and the log would
//! stay a temporary file; a handler is the only way to finish it. The `ctrlc` crate installs
//! one portably (SIGINT on Unix, the console handler on Windows) without `unsafe`
//! code here. The first Ctrl-C sets the flag; a second one ends the process at
//! once (exit code 130), for a run that does not look at the flag.
//!
//! ```no_run
//! let stop = twirl_cli::log::interrupt_flag()?;
//! while !stop.load(std::sync::atomic::Ordering::Relaxed) {
//!     // step the simulation, write a frame
//! #   break;
//! }
//! // finish the log and say whether the run was interrupted
//! # Ok::<(), twirl_cli::log::InterruptError>(())
//! ```

use std::fmt;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};

/// The Ctrl-C handler could not be installed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InterruptError(String);

impl fmt::Display for InterruptError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "cannot install the Ctrl-C handler: {}", self.0)
    }
}

impl std::error::Error for InterruptError {}

static FLAG: OnceLock<Result<Arc<AtomicBool>, InterruptError>> = OnceLock::new();

/// The process's interrupt flag, set by Ctrl-C; the handler is installed on the first call.
pub fn interrupt_flag() -> Result<Arc<AtomicBool>, InterruptError> {
    FLAG.get_or_init(|| {
        let flag = Arc::new(AtomicBool::new(false));
        let set = Arc::clone(&flag);
        ctrlc::set_handler(move || {
            if set.swap(true, Ordering::SeqCst) {
                std::process::exit(130);
            }
        })
        .map(|()| flag)
        .map_err(|e| InterruptError(e.to_string()))
    })
    .clone()
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;

    #[test]
    fn sigint_sets_the_flag_instead_of_ending_the_process() {
        let flag = interrupt_flag().unwrap();
        assert!(Arc::ptr_eq(&flag, &interrupt_flag().unwrap()), "one flag");
        let status = std::process::Command::new("kill")
            .args(["-INT", &std::process::id().to_string()])
            .status()
            .unwrap();
        assert!(status.success());
        // The handler runs on ctrlc's thread: wait for it, as long as it takes.
        while !flag.load(Ordering::SeqCst) {
            std::thread::yield_now();
        }
    }
}
