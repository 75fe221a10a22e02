//! Build-time facts the binary reports: the git commit it was built from, with a flag for
//! uncommitted changes (`twirl sweep` writes both into each results directory), and the
//! `twirl_slurm` cfg that un-ignores the Slurm integration test when `TWIRL_SLURM=1`.

use std::path::Path;
use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_owned())
}

fn main() {
    let commit = git(&["rev-parse", "HEAD"]).unwrap_or_else(|| "unknown".to_owned());
    // Untracked files count too: a new source file changes the build.
    let dirty = match git(&["status", "--porcelain"]) {
        Some(status) => (!status.is_empty()).to_string(),
        None => "unknown".to_owned(),
    };
    println!("cargo::rustc-env=TWIRL_GIT_COMMIT={commit}");
    println!("cargo::rustc-env=TWIRL_GIT_DIRTY={dirty}");
    // Run again when the commit, the index or any tracked file changes, so that the
    // dirty flag follows the tree.
    if let Some(dir) = git(&["rev-parse", "--absolute-git-dir"]) {
        for file in ["HEAD", "index"] {
            println!(
                "cargo::rerun-if-changed={}",
                Path::new(&dir).join(file).display()
            );
        }
    }
    // A branch's ref lives in the common directory (shared by worktrees), loose or packed.
    if let Some(common) = git(&["rev-parse", "--path-format=absolute", "--git-common-dir"]) {
        let common = Path::new(&common);
        println!(
            "cargo::rerun-if-changed={}",
            common.join("packed-refs").display()
        );
        if let Some(head) = git(&["symbolic-ref", "-q", "HEAD"]) {
            println!("cargo::rerun-if-changed={}", common.join(head).display());
        }
    }
    if let Some(top) = git(&["rev-parse", "--show-toplevel"])
        && let Some(files) = git(&["-C", &top, "ls-files"])
    {
        for file in files.lines() {
            println!(
                "cargo::rerun-if-changed={}",
                Path::new(&top).join(file).display()
            );
        }
    }
    println!("cargo::rerun-if-env-changed=TWIRL_SLURM");
    println!("cargo::rustc-check-cfg=cfg(twirl_slurm)");
    if std::env::var("TWIRL_SLURM").is_ok_and(|v| v == "1") {
        println!("cargo::rustc-cfg=twirl_slurm");
    }
}
