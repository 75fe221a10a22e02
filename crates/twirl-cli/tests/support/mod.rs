//! What every end-to-end test of the `twirl` binary needs: running it, a scratch
//! directory, and the check that bad input is refused the way the CLI promises.
// Each test binary uses its own subset.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the `twirl` binary with `args`.
pub fn twirl(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_twirl"))
        .args(args)
        .output()
        .expect("run twirl")
}

/// A fresh, empty scratch directory `suite/name` under cargo's test temp dir.
pub fn scratch(suite: &str, name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(suite)
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs twirl and expects bad input refused: exit code 2, nothing on stdout, one stderr
/// line starting `error: `, no panic, containing each of `says`. Returns the line.
pub fn refused(args: &[&str], says: &[&str]) -> String {
    let out = twirl(args);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {out:?}");
    assert!(out.stdout.is_empty(), "{args:?}: {out:?}");
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(stderr.lines().count(), 1, "{args:?}: {stderr:?}");
    assert!(stderr.starts_with("error: "), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    for s in says {
        assert!(stderr.contains(s), "{args:?}: {stderr:?} lacks {s:?}");
    }
    stderr.trim_end().to_owned()
}
