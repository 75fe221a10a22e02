//! `twirl statics` end to end: the example, its JSON, and bad files.

mod support;

use std::path::{Path, PathBuf};

use support::twirl;

const EXAMPLE: &str = include_str!("../../../examples/grasp.toml");

fn example_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/grasp.toml")
}

/// Writes `text` to a file named `name` in the test's scratch directory.
fn grasp_file(name: &str, text: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("statics-cli");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// Runs `twirl statics --grasp` on `text` and returns the one stderr line,
/// asserting exit code 2 and an empty stdout.
fn bad_file(name: &str, text: &str) -> (String, String) {
    let path = grasp_file(name, text);
    let path = path.to_str().unwrap().to_string();
    let stderr = support::refused(&["statics", "--grasp", &path], &[]);
    (path, stderr)
}

/// The example with the `n`-th (0-based) occurrence of `from` replaced.
fn edited(from: &str, to: &str, n: usize) -> String {
    let (at, _) = EXAMPLE
        .match_indices(from)
        .nth(n)
        .expect("pattern in example");
    format!("{}{to}{}", &EXAMPLE[..at], &EXAMPLE[at + from.len()..])
}

#[test]
fn example_table() {
    let out = twirl(&["statics", "--grasp", example_path().to_str().unwrap()]);
    assert!(out.status.success(), "{out:?}");
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("not in equilibrium: finger 1 slips"),
        "{text}"
    );
    let row = |finger: &str| {
        text.lines()
            .find(|l| l.split_whitespace().next() == Some(finger))
            .unwrap_or_else(|| panic!("no row for finger {finger} in {text}"))
            .to_string()
    };
    let (r1, r2, r3) = (row("1"), row("2"), row("3"));
    for (row, force, angle, state) in [
        (&r1, "(-1.16, -2.00)", "-30.1 deg", "slips"),
        (&r2, "(0.96, 2.80)", "-18.9 deg", "sticks"),
        (&r3, "(0.20, -0.80)", "14.0 deg", "sticks"),
    ] {
        assert!(row.contains(force), "{row}");
        assert!(row.contains(angle), "{row}");
        assert!(row.contains("21.8 deg"), "{row}");
        assert!(row.contains(state), "{row}");
    }
}

#[test]
fn example_json() {
    let out = twirl(&[
        "statics",
        "--grasp",
        example_path().to_str().unwrap(),
        "--json",
    ]);
    assert!(out.status.success(), "{out:?}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let close = |x: &serde_json::Value, y: f64, tol: f64| (x.as_f64().unwrap() - y).abs() < tol;
    let fingers = v["fingers"].as_array().unwrap();
    assert_eq!(fingers.len(), 3);
    let expected = [
        (1, [-1.16, -2.0], -30.11, "slips"),
        (2, [0.96, 2.8], -18.92, "sticks"),
        (3, [0.2, -0.8], 14.04, "sticks"),
    ];
    for (f, (number, force, angle, state)) in fingers.iter().zip(expected) {
        assert_eq!(f["finger"], number);
        assert!(
            close(&f["force"][0], force[0], 1e-5) && close(&f["force"][1], force[1], 1e-5),
            "{f}"
        );
        assert!(close(&f["force_angle_deg"], angle, 0.01), "{f}");
        assert!(close(&f["friction_angle_deg"], 21.80, 0.01), "{f}");
        assert_eq!(f["state"], state);
        // Components along the inward normal and the tangent t = n + 90 degrees.
        let n = f["normal"].as_f64().unwrap();
        let t = f["tangential"].as_f64().unwrap();
        assert!((t.atan2(n).to_degrees() - angle).abs() < 0.01);
    }
    assert!(
        close(&fingers[0]["normal"], 2.0, 1e-5) && close(&fingers[0]["tangential"], -1.16, 1e-5)
    );
    assert_eq!(fingers[0]["slide"], "+t");
    assert_eq!(v["in_equilibrium"], false);
    assert_eq!(v["breaking_fingers"], serde_json::json!([1]));
}

#[test]
fn a_holding_grasp_says_so() {
    let path = grasp_file(
        "calm.toml",
        &EXAMPLE.replace("f3 = [0.2, -0.8]", "f3 = [0.0, -0.3]"),
    );
    let out = twirl(&["statics", "--grasp", path.to_str().unwrap(), "--json"]);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["in_equilibrium"], true);
    let out = twirl(&["statics", "--grasp", path.to_str().unwrap()]);
    assert!(
        String::from_utf8(out.stdout)
            .unwrap()
            .contains("in equilibrium: every finger sticks")
    );
}

#[test]
fn bad_files_exit_2_with_one_line_naming_field_and_value() {
    let without_mu3 = {
        let (at, _) = EXAMPLE.match_indices("mu = 0.4").nth(2).unwrap();
        format!("{}{}", &EXAMPLE[..at], &EXAMPLE[at + "mu = 0.4".len()..])
    };
    let two_contacts = {
        let third = EXAMPLE.match_indices("[[contact]]").nth(2).unwrap().0;
        let load = EXAMPLE.find("[load]").unwrap();
        format!("{}{}", &EXAMPLE[..third], &EXAMPLE[load..])
    };
    let cases: Vec<(&str, String, &str)> = vec![
        ("missing.toml", without_mu3, "contact[3].mu: missing"),
        (
            "two.toml",
            two_contacts,
            "contact: 2 [[contact]] tables: need exactly three",
        ),
        (
            "normal.toml",
            edited("normal = [0.0, 1.0]", "normal = [0.0, 0.998]", 0),
            "contact[2].normal = [0, 0.998]: length",
        ),
        (
            "mu.toml",
            edited("mu = 0.4", "mu = -0.1", 1),
            "contact[2].mu = -0.1: friction coefficient must be >= 0",
        ),
        (
            "nan.toml",
            edited("mu = 0.4", "mu = nan", 0),
            "contact[1].mu = NaN: friction coefficient must be finite",
        ),
        (
            "f1r0.toml",
            edited("f1r = 2.0", "f1r = 0.0", 0),
            "load.f1r = 0: finger 1's applied force must be",
        ),
        (
            "f1rneg.toml",
            edited("f1r = 2.0", "f1r = -1", 0),
            "load.f1r = -1: ",
        ),
        (
            "close.toml",
            edited("position = [0.0, 0.025]", "position = [0.0, 5e-7]", 0),
            "contact[1].position = [0, 0.0000005]: distance between fingers 1 and 2 = 0.0000005 m",
        ),
        (
            "type.toml",
            edited("position = [0.0, 0.0]", "position = \"origin\"", 0),
            "contact[2].position = \"origin\": need an array of two numbers",
        ),
        (
            "unknown.toml",
            edited("mu = 0.4", "mu = 0.4\nmue = 0.5", 2),
            "contact[3].mue = 0.5: unknown key",
        ),
        (
            "syntax.toml",
            edited("f1r = 2.0", "f1r = = 2.0", 0),
            "invalid TOML at line 26, column 7",
        ),
        ("empty.toml", String::new(), "contact: missing"),
    ];
    for (name, text, expected) in cases {
        let (path, line) = bad_file(name, &text);
        let prefix = format!("error: {path}: ");
        assert!(
            line.starts_with(&prefix),
            "{line:?} should start with {prefix:?}"
        );
        assert!(
            line[prefix.len()..].starts_with(expected),
            "{line:?} should say {expected:?}"
        );
    }
}

#[test]
fn unreadable_and_missing_files_exit_2() {
    let missing = Path::new(env!("CARGO_TARGET_TMPDIR")).join("no-such-grasp.toml");
    let missing = missing.to_str().unwrap();
    let out = twirl(&["statics", "--grasp", missing]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(stderr.lines().count(), 1);
    assert!(
        stderr.starts_with(&format!("error: {missing}: cannot read the file")),
        "{stderr}"
    );
    // A directory is not a grasp either.
    let out = twirl(&["statics", "--grasp", env!("CARGO_TARGET_TMPDIR")]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(String::from_utf8(out.stderr).unwrap().lines().count(), 1);
    // No --grasp at all: a usage error, also code 2.
    assert_eq!(twirl(&["statics"]).status.code(), Some(2));
}
