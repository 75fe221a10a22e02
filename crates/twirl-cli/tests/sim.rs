//! `twirl sim` and `twirl config` end to end: the JSON summary, the log, the configuration
//! round trip, Ctrl-C, and bad input. Each run simulates well under two seconds: the
//! tests run the dev profile.

mod support;

use std::path::{Path, PathBuf};

use serde_json::Value;
use support::{refused, scratch, twirl};

fn path_in(dir: &Path, name: &str) -> String {
    dir.join(name).to_str().unwrap().to_owned()
}

/// Runs `twirl sim ARGS --json`, asserting success; the summary.
fn sim_json(args: &[&str]) -> Value {
    let mut all = vec!["sim"];
    all.extend_from_slice(args);
    all.push("--json");
    let out = twirl(&all);
    assert!(out.status.success(), "{all:?}: {out:?}");
    // stdout is exactly one JSON object on one line.
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert_eq!(stdout.lines().count(), 1, "{stdout}");
    serde_json::from_str(&stdout).unwrap()
}

fn files_in(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    files
}

#[test]
fn json_summary_has_the_issue_keys_with_their_types() {
    let dir = scratch("sim-cli", "json");
    let out = path_in(&dir, "run.mcap");
    let s = sim_json(&["--duration", "0.6", "--out", &out]);
    let count = s["regrasps_completed"].as_u64().expect("an integer");
    for key in ["rotation_deg", "net_slip_mm", "sim_seconds", "wall_seconds"] {
        assert!(s[key].is_f64(), "{key}: {s}");
    }
    assert!(s["half_revolutions"].is_u64());
    assert!(s["steps_per_second"].as_f64().unwrap() > 0.0);
    for key in ["per_regrasp_deg", "predicted_slip_deg", "measured_slip_deg"] {
        let a = s[key]
            .as_array()
            .unwrap_or_else(|| panic!("{key} is an array"));
        assert_eq!(a.len() as u64, count, "{key}");
        assert!(
            a.iter()
                .all(|v| v.is_f64() || (key == "predicted_slip_deg" && v.is_null()))
        );
    }
    let failure = &s["failure"];
    assert!(
        failure.is_null()
            || [
                "dropped",
                "yaw",
                "collision",
                "finger_collision",
                "jammed",
                "diverged",
                "unreachable",
            ]
            .contains(&failure.as_str().unwrap()),
        "{failure}"
    );
    // 0.6 s at the 1 ms step, unless a failure came first.
    let sim_seconds = s["sim_seconds"].as_f64().unwrap();
    assert!(sim_seconds <= 0.6 + 1e-6, "{sim_seconds}");
    if failure.is_null() {
        assert!((sim_seconds - 0.6).abs() < 1e-3, "{sim_seconds}");
        assert_eq!(s["steps"].as_u64(), Some(600));
    }

    // twirl info reads the same summary back from the log.
    let info = twirl(&["info", &out]);
    assert!(info.status.success(), "{info:?}");
    let text = String::from_utf8(info.stdout).unwrap();
    // Every log's eight and the paper gait's pose estimate.
    assert!(text.contains("messages on 9 channels"), "{text}");
    let value = s["rotation_deg"].to_string();
    assert!(
        text.lines().any(|l| {
            let words: Vec<&str> = l.split_whitespace().collect();
            words == ["rotation_deg", value.as_str()]
        }),
        "{text}"
    );
}

#[test]
fn without_json_a_table_ends_the_run_and_the_animation_is_written() {
    let dir = scratch("sim-cli", "table");
    let svg = path_in(&dir, "run.svg");
    let out = twirl(&[
        "sim",
        "--duration",
        "0.3",
        "--out",
        &path_in(&dir, "run.mcap"),
        "--animate",
        &svg,
    ]);
    assert!(out.status.success(), "{out:?}");
    let text = String::from_utf8(out.stdout).unwrap();
    for line in [
        " completed, ",
        "rotation     ",
        "log          ",
        "animation    ",
    ] {
        assert!(text.contains(line), "{line:?} in {text}");
    }
    let svg = std::fs::read_to_string(svg).unwrap();
    assert!(
        svg.starts_with("<svg") && svg.contains("<animate"),
        "{}",
        &svg[..100]
    );
}

#[test]
fn the_printed_configuration_gives_the_same_run_as_the_defaults() {
    let dir = scratch("sim-cli", "round-trip");
    let printed = twirl(&["config"]);
    assert!(printed.status.success());
    let file = dir.join("twirl.toml");
    std::fs::write(&file, &printed.stdout).unwrap();
    let file = file.to_str().unwrap();
    let plain = sim_json(&["--duration", "0.4", "--out", &path_in(&dir, "a.mcap")]);
    let from_file = sim_json(&[
        "--config",
        file,
        "--duration",
        "0.4",
        "--out",
        &path_in(&dir, "b.mcap"),
    ]);
    let same = |s: &Value| {
        let mut s = s.clone();
        for key in ["wall_seconds", "steps_per_second", "real_time_factor"] {
            s.as_object_mut().unwrap().remove(key);
        }
        s
    };
    // Bit for bit: the same configuration is the same run.
    assert_eq!(same(&plain), same(&from_file));
    // A flag overrides the file.
    let slippery = sim_json(&[
        "--config",
        file,
        "--duration",
        "0.4",
        "--mu",
        "0.3",
        "--out",
        &path_in(&dir, "c.mcap"),
    ]);
    assert_ne!(slippery["rotation_deg"], plain["rotation_deg"]);
    // The 3D defaults print too, with the stand-in fingers unless told otherwise.
    let three_d = twirl(&["config", "--mode", "3d"]);
    let text = String::from_utf8(three_d.stdout).unwrap();
    assert!(text.contains("mode = \"3d\"") && text.contains("layout = \"planar\""));
    let axial = twirl(&["config", "--mode", "3d", "--layout", "axial"]);
    let text = String::from_utf8(axial.stdout).unwrap();
    assert!(text.contains("layout = \"axial\"") && text.contains("finger_spacing_m = 0.012"));
}

#[test]
fn bad_flags_and_files_are_one_line_exit_2_and_write_nothing() {
    let dir = scratch("sim-cli", "bad");
    let out = path_in(&dir, "run.mcap");
    let sim = |extra: &[&'static str]| -> Vec<String> {
        let mut a = vec!["sim".to_owned(), "--out".to_owned(), out.clone()];
        a.extend(extra.iter().map(|s| (*s).to_owned()));
        a
    };
    let check = |args: Vec<String>, says: &[&str]| {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        refused(&args, says);
    };
    check(sim(&["--mu=-0.1"]), &["--mu = -0.1", ">= 0"]);
    check(
        sim(&["--mu", "0.4,0.5"]),
        &["--mu = 0.4,0.5", "one value, or three"],
    );
    check(sim(&["--mu", "0.4,0.5,nan"]), &["--mu = NaN"]);
    check(sim(&["--regrasps", "0"]), &["--regrasps = 0", ">= 1"]);
    check(sim(&["--duration", "0"]), &["--duration = 0"]);
    check(sim(&["--finger-radius", "0"]), &["--finger-radius = 0"]);
    check(
        sim(&["--servo-rate", "5000"]),
        &["--servo-rate = 5000", "physics rate"],
    );
    check(sim(&["--log-rate=-1"]), &["--log-rate = -1"]);
    check(
        sim(&["--tendon-rate", "200"]),
        &["--tendon-rate = 200", "add --tendons"],
    );
    check(sim(&["--pace", "2"]), &["--pace", "only with --live"]);
    check(
        sim(&["--live", "127.0.0.1:0", "--pace", "0"]),
        &["--pace = 0", "> 0"],
    );
    check(
        sim(&["--live", "127.0.0.1:0", "--pace", "inf"]),
        &["--pace = inf"],
    );
    // Flags that pass alone but give a hand that cannot be built: the error says so.
    check(
        sim(&["--finger-radius", "0.02"]),
        &[
            "the defaults with --finger-radius: sim.hand.fingertip_radius_m = 0.02",
            "paper gait",
        ],
    );
    // The paper gait refuses a bar without parallel faces and a hand it cannot start on,
    // saying why and what to use instead.
    check(
        sim(&["--shape", "tri"]),
        &[
            "sim.bar.shape = a section of 3 faces, none parallel",
            "gait.kind = \"sweep\"",
        ],
    );
    check(
        sim(&[
            "--mode",
            "3d",
            "--layout",
            "stanford-jpl",
            "--gait",
            "paper",
        ]),
        &["gait.kind = paper", "planar layout"],
    );
    check(
        sim(&["--finger-radius", "0.02", "--gait", "sweep"]),
        &["the defaults with --gait, --finger-radius: sim.hand.finger_spacing_m = 0.0105"],
    );

    let bad_field = dir.join("bad-field.toml");
    std::fs::write(&bad_field, "[sim.bar]\nmass_kg = -2.0\n").unwrap();
    let bad_field = bad_field.to_str().unwrap().to_owned();
    let line = refused(
        &["sim", "--out", &out, "--config", &bad_field],
        &["sim.bar.mass_kg = -2"],
    );
    assert!(line.starts_with(&format!("error: {bad_field}: ")), "{line}");
    let truncated = dir.join("cut.toml");
    let printed = twirl(&["config"]).stdout;
    // Cut inside a table header, as a write stopped half way would.
    let text = String::from_utf8(printed).unwrap();
    let cut = text.find("[sim.hand]").unwrap() + "[sim.ha".len();
    std::fs::write(&truncated, &text[..cut]).unwrap();
    refused(
        &[
            "sim",
            "--out",
            &out,
            "--config",
            truncated.to_str().unwrap(),
        ],
        &["cut.toml: line "],
    );
    refused(
        &[
            "sim",
            "--out",
            &out,
            "--config",
            &path_in(&dir, "missing.toml"),
        ],
        &["cannot read", "missing.toml"],
    );
    // An --out that cannot be written: a directory that does not exist.
    refused(
        &[
            "sim",
            "--duration",
            "0.01",
            "--out",
            &path_in(&dir, "no/such/dir.mcap"),
        ],
        &["--out", "no/such/dir.mcap"],
    );
    // Nothing but the inputs is left.
    let names: Vec<String> = files_in(&dir)
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["bad-field.toml", "cut.toml"]);
}

#[test]
fn an_existing_file_is_kept_unless_forced() {
    let dir = scratch("sim-cli", "clobber");
    let out = path_in(&dir, "run.mcap");
    std::fs::write(&out, "precious").unwrap();
    refused(
        &["sim", "--duration", "0.01", "--out", &out],
        &["already exists", "--force"],
    );
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "precious");
    let svg = path_in(&dir, "run.svg");
    std::fs::write(&svg, "precious").unwrap();
    refused(
        &[
            "sim",
            "--duration",
            "0.01",
            "--out",
            &path_in(&dir, "new.mcap"),
            "--animate",
            &svg,
        ],
        &["--animate", "already exists"],
    );
    assert_eq!(std::fs::read_to_string(&svg).unwrap(), "precious");
    assert!(!dir.join("new.mcap").exists());
    sim_json(&["--duration", "0.01", "--out", &out, "--force"]);
    assert!(std::fs::read(&out).unwrap().starts_with(b"\x89MCAP"));
}

#[cfg(unix)]
#[test]
fn ctrl_c_finishes_the_log_with_what_was_simulated() {
    let dir = scratch("sim-cli", "interrupt");
    let out = path_in(&dir, "run.mcap");
    // Far longer than the test waits.
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_twirl"))
        .args([
            "sim",
            "--duration",
            "600",
            "--regrasps",
            "1000",
            "--out",
            &out,
            "--json",
        ])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until the run has started (its temporary log is in the directory).
    while files_in(&dir).is_empty() {
        if let Some(status) = child.try_wait().unwrap() {
            panic!("twirl sim ended before it was interrupted: {status}");
        }
        std::thread::yield_now();
    }
    std::thread::sleep(std::time::Duration::from_millis(300));
    let killed = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let done = child.wait_with_output().unwrap();
    assert_eq!(done.status.code(), Some(130), "{done:?}");
    let stderr = String::from_utf8(done.stderr).unwrap();
    assert!(
        stderr.contains("interrupted by Ctrl-C") && stderr.contains("run.mcap"),
        "{stderr}"
    );
    let summary: Value = serde_json::from_slice(&done.stdout).unwrap();
    assert_eq!(summary["interrupted"], Value::Bool(true));
    let info = twirl(&["info", &out]);
    assert!(info.status.success(), "{info:?}");
}

#[test]
fn with_tendons_the_log_has_the_tensions() {
    let dir = scratch("sim-cli", "tendons");
    let out = path_in(&dir, "run.mcap");
    let s = sim_json(&["--tendons", "--duration", "0.2", "--out", &out]);
    assert!(s["sim_seconds"].as_f64().unwrap() > 0.0, "{s}");
    let info = twirl(&["info", &out]);
    let text = String::from_utf8(info.stdout).unwrap();
    assert!(text.contains("on 10 channels"), "{text}");
    assert!(text.contains("/tendons         twirl.Tendons"), "{text}");
}

/// `examples/short-slips.toml`, the paper gait's earlier design that the
/// README's robustness section compares with the default, loads and gives
/// the shorter slip it says: the first regrasp's (measured 3.8 degrees)
/// against the default's (6.6).
#[test]
fn the_short_slips_example_slips_less_than_the_default() {
    let dir = scratch("sim-cli", "short-slips");
    let config = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/short-slips.toml");
    let first_slip = |extra: &[&str]| {
        let out = path_in(&dir, "run.mcap");
        let mut args = vec!["--regrasps", "1", "--out", &out, "--force"];
        args.extend_from_slice(extra);
        let s = sim_json(&args);
        assert_eq!(s["regrasps_completed"], 1, "{s}");
        s["measured_slip_deg"][0].as_f64().unwrap()
    };
    let short = first_slip(&["--config", config.to_str().unwrap()]);
    let default = first_slip(&[]);
    assert!(short > 2.0 && short < 4.0, "{short}");
    assert!(default > 5.0, "{default}");
}

/// A start pattern off the faces is refused before the run, naming the
/// `[gait]` field (not as a `[sim]` one) and its value; nothing is written.
#[test]
fn a_pivot_start_off_the_faces_is_refused_by_its_name() {
    let dir = scratch("sim-cli", "pivot-start");
    let config = dir.join("start.toml");
    std::fs::write(&config, "[gait.paper]\npivot_start_m = 0.02\n").unwrap();
    let out = path_in(&dir, "run.mcap");
    refused(
        &["sim", "--config", config.to_str().unwrap(), "--out", &out],
        &["gait.paper.pivot_start_m = 0.02", "off them"],
    );
    assert!(!dir.join("run.mcap").exists());
}

/// The roller's end is refused by its name: below zero as a bad number,
/// and too far for the held faces with the pattern's span.
#[test]
fn a_roller_end_off_the_faces_is_refused_by_its_name() {
    let dir = scratch("sim-cli", "roller-end");
    let out = path_in(&dir, "run.mcap");
    for (value, says) in [("-0.001", "must be finite and >= 0"), ("0.01", "of face")] {
        let config = dir.join("end.toml");
        std::fs::write(
            &config,
            format!("[gait.paper]\nroller_end_ahead_m = {value}\n"),
        )
        .unwrap();
        refused(
            &["sim", "--config", config.to_str().unwrap(), "--out", &out],
            &[&format!("gait.paper.roller_end_ahead_m = {value}"), says],
        );
    }
    assert!(!dir.join("run.mcap").exists());
}

/// `twirl sim` refuses each of `values` for the `[gait.paper]` field
/// `field`, naming it as "must be finite and > 0", and writes no log.
fn refuses_every_value_of_a_paper_field(field: &str, values: &[&str]) {
    let dir = scratch("sim-cli", field);
    let out = path_in(&dir, "run.mcap");
    for value in values {
        let config = dir.join("paper.toml");
        std::fs::write(&config, format!("[gait.paper]\n{field} = {value}\n")).unwrap();
        refused(
            &["sim", "--config", config.to_str().unwrap(), "--out", &out],
            &[&format!("gait.paper.{field}"), "must be finite and > 0"],
        );
    }
    assert!(!dir.join("run.mcap").exists());
}

#[test]
fn a_pace_that_is_not_a_slowdown_is_refused_by_its_name() {
    refuses_every_value_of_a_paper_field("pace", &["0.0", "-2.0", "inf"]);
}

#[test]
fn an_approach_clearance_that_is_not_outside_the_face_is_refused_by_its_name() {
    refuses_every_value_of_a_paper_field("approach_clearance_radii", &["0.0", "-1.0", "nan"]);
}
