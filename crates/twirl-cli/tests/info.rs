//! `twirl info` end to end: a log, and files that are not logs.

mod support;

use std::path::{Path, PathBuf};

use support::twirl;
use twirl_cli::log::{LogWriter, synthetic};

/// `name` in this suite's scratch directory, not there yet.
fn scratch(name: &str) -> PathBuf {
    support::scratch("info-cli", name).join(name)
}

/// Runs `twirl info` on `path`, asserting it is refused; returns the error line.
fn refused(path: &Path) -> String {
    support::refused(&["info", path.to_str().unwrap()], &[])
}

#[test]
fn info_lists_channels_counts_duration_and_summary() {
    let path = scratch("run.mcap");
    let frames = synthetic::rotating_bar(1.0, 50, 2_500_000_000);
    let mut log = LogWriter::create(&path, &serde_json::json!({ "mu": 0.5 }), false).unwrap();
    for frame in &frames {
        log.write_frame(frame).unwrap();
    }
    log.finish(&synthetic::summary(1.0, &frames)).unwrap();

    let out = twirl(&["info", path.to_str().unwrap()]);
    assert!(out.status.success(), "{out:?}");
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(
        stdout.contains("2.500 s simulated, 550 messages on 11 channels"),
        "{stdout}"
    );
    for line in [
        "/scene           foxglove.SceneUpdate",
        "/tf              foxglove.FrameTransforms",
        "/bar/pose        foxglove.PoseInFrame",
    ] {
        assert!(stdout.contains(line), "{line:?} in {stdout}");
    }
    assert!(
        stdout.contains("rotation_deg        57.29577951308232"),
        "{stdout}"
    );
}

#[test]
fn a_file_that_is_not_mcap_is_one_line_and_exit_code_2() {
    let path = scratch("notes.txt");
    std::fs::write(&path, "hello\n").unwrap();
    let line = refused(&path);
    assert!(
        line.starts_with("error: ") && line.contains("notes.txt is not an MCAP file"),
        "{line}"
    );

    let line = refused(&scratch("missing.mcap"));
    assert!(
        line.contains("cannot read") && line.contains("missing.mcap"),
        "{line}"
    );

    let path = scratch("magic-only.mcap");
    std::fs::write(
        &path,
        [0x89, b'M', b'C', b'A', b'P', 0x30, b'\r', b'\n', 0xff],
    )
    .unwrap();
    let line = refused(&path);
    assert!(line.contains("not a readable MCAP file"), "{line}");
}
