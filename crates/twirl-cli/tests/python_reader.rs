//! A log read back by an independent reader: the Python `mcap` package and its protobuf
//! decoder, through tests/read_mcap.py. Skipped, with a note, where python3 or the
//! packages are missing (`python3 -m pip install mcap mcap-protobuf-support`).

mod support;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::json;
use twirl_cli::log::{LogWriter, synthetic};

fn script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/read_mcap.py")
}

fn python_with_mcap() -> bool {
    let found = Command::new("python3")
        .args(["-c", "import mcap.stream_reader, mcap_protobuf.decoder"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !found {
        eprintln!(
            "note: skipping the independent MCAP reader: python3 with the mcap packages is \
             missing (python3 -m pip install mcap mcap-protobuf-support)"
        );
    }
    found
}

fn read_with_python(path: &Path) -> Output {
    Command::new("python3")
        .arg(script())
        .arg(path)
        .output()
        .unwrap()
}

/// A synthetic run turning by `rotation_deg`, its summary claiming `claimed_deg`.
fn write_run(path: &Path, rotation_deg: f64, claimed_deg: f64, tendons: bool) {
    let mut frames = synthetic::rotating_bar(rotation_deg.to_radians(), 300, 6_000_000_000);
    if tendons {
        for frame in &mut frames {
            for finger in &mut frame.fingers {
                finger.tendon_tensions_n = Some(vec![1.0, 2.0, 3.0, 4.0]);
            }
        }
    }
    let mut log = LogWriter::create(path, &json!({ "preset": "paper" }), false).unwrap();
    for frame in &frames {
        log.write_frame(frame).unwrap();
    }
    let mut summary = synthetic::summary(rotation_deg.to_radians(), &frames);
    summary["rotation_deg"] = json!(claimed_deg);
    log.finish(&summary).unwrap();
}

#[test]
fn a_simulated_run_reads_back_and_its_bar_pose_agrees_with_the_summary() {
    if !python_with_mcap() {
        return;
    }
    let dir = support::scratch("python-reader", "sim");
    let path = dir.join("run.mcap");
    let out = support::twirl(&[
        "sim",
        "--regrasps",
        "1",
        "--duration",
        "2.5",
        "--out",
        path.to_str().unwrap(),
        "--json",
    ]);
    assert!(out.status.success(), "{out:?}");
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rotation = summary["rotation_deg"].as_f64().unwrap();
    // Something to compare: a regrasp turns the bar by tens of degrees.
    if summary["regrasps_completed"] == 1 {
        assert!(rotation.abs() > 10.0, "{summary}");
    }
    let read = read_with_python(&path);
    let stdout = String::from_utf8_lossy(&read.stdout);
    assert!(
        read.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&read.stderr)
    );
    // The reader's own unwrapping of /bar/pose, within its 1 degree of the summary.
    assert!(
        stdout.contains(&format!("(summary {rotation:.3})")),
        "{stdout}"
    );
    // The eight channels every log has, the paper gait's pose estimate and, the
    // regrasp done, its record.
    assert!(stdout.contains("ok: 10 channels"), "{stdout}");
}

#[test]
fn the_python_reader_accepts_a_log_and_finds_its_rotation() {
    if !python_with_mcap() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    for (name, tendons) in [("plain.mcap", false), ("tendons.mcap", true)] {
        let path = dir.path().join(name);
        // More than a turn, so the reader must unwrap.
        write_run(&path, 420.0, 420.0, tendons);
        let out = read_with_python(&path);
        assert!(
            out.status.success(),
            "{name}: {}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(String::from_utf8_lossy(&out.stdout).contains("rotation 420.000 deg"));
    }
}

#[test]
fn the_python_reader_rejects_a_wrong_rotation_and_damaged_files() {
    if !python_with_mcap() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let wrong = dir.path().join("wrong.mcap");
    write_run(&wrong, 200.0, 201.5, false);
    let out = read_with_python(&wrong);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("the summary says 201.500"));

    let good = dir.path().join("good.mcap");
    write_run(&good, 200.0, 200.0, false);
    let bytes = std::fs::read(&good).unwrap();
    // A flipped byte in the first chunk, then one in the summary section.
    for at in [bytes.len() / 4, bytes.len() - 60] {
        let mut damaged = bytes.clone();
        damaged[at] ^= 0x5a;
        let path = dir.path().join(format!("damaged-{at}.mcap"));
        std::fs::write(&path, damaged).unwrap();
        let out = read_with_python(&path);
        assert_eq!(
            out.status.code(),
            Some(1),
            "byte {at}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}
