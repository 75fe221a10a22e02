//! `twirl sweep` end to end: a small sweep recorded, resumed after a crash and after
//! Ctrl-C without losing or repeating a row, another spec's directory refused, bad specs
//! refused by file, field and value, and shards (by flag and by the Slurm and Kubernetes
//! environments) merged into exactly the rows of one machine's run. Each trial runs one
//! regrasp in rapier2d, about a second in the dev profile.

mod support;

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use support::{refused, scratch};
use twirl_cli::sweep::spec::Spec;
use twirl_cli::sweep::table::{self, Row};

/// Four one-regrasp trials: friction 0.45 and 0.55, two repeats with placement noise.
const SPEC: &str = "\
[sweep]
repeats = 2
seed = 11
max_regrasps = 1
[config.sim.physics]
planar_engine = \"rapier2d\"
[config.sim.hand]
placement_noise_m = 0.0001
[[param]]
field = \"sim.hand.friction\"
values = [0.45, 0.55]
";

/// The batch engines' variables, which a test run inside a batch job must not pass on.
const ENGINE_VARS: [&str; 6] = [
    "SLURM_ARRAY_TASK_ID",
    "SLURM_ARRAY_TASK_MIN",
    "SLURM_ARRAY_TASK_MAX",
    "SLURM_ARRAY_TASK_COUNT",
    "SLURM_ARRAY_TASK_STEP",
    "JOB_COMPLETION_INDEX",
];

fn command(args: &[&str], env: &[(&str, &str)]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_twirl"));
    c.arg("sweep").args(args);
    for var in ENGINE_VARS {
        c.env_remove(var);
    }
    c.envs(env.iter().copied());
    c
}

fn sweep(args: &[&str], env: &[(&str, &str)]) -> Output {
    let out = command(args, env).output().unwrap();
    assert!(out.status.success(), "{args:?}: {out:?}");
    out
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn write_spec(dir: &Path, text: &str) -> PathBuf {
    let path = dir.join("sweep.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn rows(results: &Path) -> Vec<Row> {
    table::read(&results.join("trials.csv")).unwrap().1
}

/// The rows with their wall time, the one column that may differ between two runs, cleared.
fn timeless(mut rows: Vec<Row>) -> Vec<Row> {
    for r in &mut rows {
        r.outcome.wall_seconds = 0.0;
    }
    rows
}

#[test]
fn a_sweep_records_every_trial_and_its_provenance_and_a_rerun_runs_none() {
    let dir = scratch("sweep-cli", "record");
    let spec = write_spec(&dir, SPEC);
    let out = dir.join("results");
    let run = sweep(&["--spec", s(&spec), "--out", s(&out), "--jobs", "2"], &[]);
    let stdout = String::from_utf8(run.stdout).unwrap();
    assert!(
        stdout.contains("4 of 4 recorded; 4 censored at 1 regrasps"),
        "{stdout}"
    );
    assert!(
        stdout.contains("sim.hand.friction  trials  success"),
        "{stdout}"
    );
    // Without a terminal, a progress line stands for the bar.
    let stderr = String::from_utf8(run.stderr).unwrap();
    assert!(
        stderr.contains("trials 4/4 done, 0 failed so far, "),
        "{stderr}"
    );
    let rows = rows(&out);
    assert_eq!(
        rows.iter().map(|r| r.trial).collect::<Vec<_>>(),
        [0, 1, 2, 3]
    );
    for r in &rows {
        // One regrasp turns the bar about 60 degrees: a real run, not a stub.
        assert_eq!(r.outcome.regrasps_completed, 1);
        assert!((50.0..70.0).contains(&r.outcome.rotation_deg), "{r:?}");
        assert!(r.outcome.censored && r.outcome.failure.is_none());
        assert_eq!(r.values, [if r.trial < 2 { "0.45" } else { "0.55" }]);
    }
    // Two repeats differ only by their seed, which moves the fingertips.
    assert_ne!(rows[0].seed, rows[1].seed);
    assert_ne!(rows[0].outcome.rotation_deg, rows[1].outcome.rotation_deg);
    let sidecar: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("sweep.json")).unwrap()).unwrap();
    let parsed = Spec::read(&spec).unwrap();
    assert_eq!(sidecar["spec_hash"], parsed.hash().as_str());
    assert_eq!(sidecar["spec"], SPEC);
    assert_eq!(sidecar["commit"].as_str().unwrap().len(), 40);
    assert!(["true", "false"].contains(&sidecar["dirty"].as_str().unwrap()));
    assert!(out.join("plots/sim.hand.friction.svg").exists());
    assert!(
        std::fs::read_to_string(out.join("summary.txt"))
            .unwrap()
            .contains("4 of 4")
    );
    // No MCAP per trial unless asked.
    assert!(!out.join("logs").exists());
    let table = std::fs::read(out.join("trials.csv")).unwrap();
    let again = sweep(&["--spec", s(&spec), "--out", s(&out)], &[]);
    let stderr = String::from_utf8(again.stderr).unwrap();
    assert!(
        stderr.contains("4 trials: 4 recorded, 0 to run"),
        "{stderr}"
    );
    assert_eq!(std::fs::read(out.join("trials.csv")).unwrap(), table);
}

#[test]
fn a_crashed_sweep_resumes_without_losing_or_repeating_a_row() {
    let dir = scratch("sweep-cli", "crash");
    let spec = write_spec(&dir, SPEC);
    let out = dir.join("results");
    let args = ["--spec", s(&spec), "--out", s(&out), "--keep-logs", "all"];
    sweep(&args, &[]);
    let before = rows(&out);
    assert!(out.join("logs/trial-000003.mcap").exists());
    // A crash while trial 3's row was being written: half of it is on disk.
    let csv = out.join("trials.csv");
    let text = std::fs::read_to_string(&csv).unwrap();
    let cut = text.trim_end().rfind('\n').unwrap() + 1;
    std::fs::write(&csv, &text[..cut + 20]).unwrap();
    std::fs::remove_file(out.join("logs/trial-000003.mcap")).unwrap();
    assert_eq!(rows(&out).len(), 3);
    let resumed = sweep(&args, &[]);
    let stderr = String::from_utf8(resumed.stderr).unwrap();
    assert!(stderr.contains("3 recorded, 1 to run"), "{stderr}");
    // The same four trials, the re-run one identical in all but its wall time.
    assert_eq!(timeless(rows(&out)), timeless(before));
    assert!(out.join("logs/trial-000003.mcap").exists());
}

#[test]
fn ctrl_c_leaves_whole_rows_and_the_same_command_finishes_the_sweep() {
    let dir = scratch("sweep-cli", "interrupt");
    // Longer trials, so that Ctrl-C comes while they run.
    let spec = write_spec(
        &dir,
        &SPEC
            .replace("max_regrasps = 1", "max_regrasps = 3")
            .replace("repeats = 2", "repeats = 3"),
    );
    let out = dir.join("results");
    let args = ["--spec", s(&spec), "--out", s(&out), "--jobs", "1"];
    let child = command(&args, &[])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait for the first row, then interrupt the second trial.
    let csv = out.join("trials.csv");
    let started = std::time::Instant::now();
    while !csv.exists() || rows(&out).is_empty() {
        assert!(started.elapsed().as_secs() < 120, "no row after 2 minutes");
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let done = child.wait_with_output().unwrap();
    assert_eq!(done.status.code(), Some(130), "{done:?}");
    let stderr = String::from_utf8(done.stderr).unwrap();
    assert!(stderr.contains("interrupted by Ctrl-C"), "{stderr}");
    let kept = rows(&out);
    assert!(!kept.is_empty() && kept.len() < 6, "{}", kept.len());
    // Every row on disk is whole: the file ends with its newline.
    assert!(std::fs::read_to_string(&csv).unwrap().ends_with('\n'));
    sweep(&args, &[]);
    let all = rows(&out);
    assert_eq!(
        all.iter().map(|r| r.trial).collect::<Vec<_>>(),
        [0, 1, 2, 3, 4, 5]
    );
    for k in &kept {
        assert_eq!(all[k.trial as usize], *k);
    }
}

#[test]
fn another_specs_results_are_refused_without_force() {
    let dir = scratch("sweep-cli", "other-spec");
    let one = write_spec(&dir, &SPEC.replace("repeats = 2", "repeats = 1"));
    let out = dir.join("results");
    sweep(
        &["--spec", s(&one), "--out", s(&out), "--shard", "0/2"],
        &[],
    );
    let other = dir.join("other.toml");
    std::fs::write(
        &other,
        SPEC.replace("repeats = 2", "repeats = 1")
            .replace("seed = 11", "seed = 12"),
    )
    .unwrap();
    refused(
        &[
            "sweep",
            "--spec",
            s(&other),
            "--out",
            s(&out),
            "--shard",
            "0/2",
        ],
        &["holds the results of another spec", "pass --force"],
    );
    refused(
        &[
            "sweep",
            "--spec",
            s(&one),
            "--out",
            s(&out),
            "--shard",
            "1/2",
        ],
        &["holds shard 0/2, this run is shard 1/2"],
    );
    sweep(
        &[
            "--spec",
            s(&other),
            "--out",
            s(&out),
            "--shard",
            "0/2",
            "--force",
        ],
        &[],
    );
    assert_eq!(rows(&out).len(), 1);
}

#[test]
fn bad_specs_and_flags_name_the_file_the_field_and_the_value() {
    let dir = scratch("sweep-cli", "bad");
    let out = dir.join("results");
    let case = |name: &str, text: &str, says: &[&str]| {
        let spec = dir.join(name);
        std::fs::write(&spec, text).unwrap();
        let mut all = vec![s(&spec)];
        all.extend_from_slice(says);
        refused(&["sweep", "--spec", s(&spec), "--out", s(&out)], &all);
    };
    case(
        "unknown.toml",
        "[[param]]\nfield = \"sim.hand.fingertip_radius\"\nvalues = [0.004]\n",
        &[
            "trial 0 (sim.hand.fingertip_radius = 0.004)",
            "unknown field `fingertip_radius`",
        ],
    );
    case(
        "empty.toml",
        "[[param]]\nfield = \"sim.hand.friction[0]\"\nuniform = [0.6, 0.6]\n",
        &[
            "param 1 (sim.hand.friction[0])",
            "uniform = [0.6, 0.6]: an empty range",
        ],
    );
    case(
        "refused.toml",
        "[[param]]\nfield = \"sim.bar.mass_kg\"\nvalues = [0.05, -1.0]\n",
        &[
            "trial 1 (sim.bar.mass_kg = -1.0)",
            "sim.bar.mass_kg = -1: must be finite and > 0",
        ],
    );
    // Nothing was written for a refused spec.
    assert!(!out.exists());
    let spec = write_spec(&dir, SPEC);
    let gaps = [
        ("SLURM_ARRAY_TASK_ID", "3"),
        ("SLURM_ARRAY_TASK_MIN", "1"),
        ("SLURM_ARRAY_TASK_MAX", "5"),
        ("SLURM_ARRAY_TASK_COUNT", "3"),
    ];
    let e = command(&["--spec", s(&spec), "--out", s(&out)], &gaps)
        .output()
        .unwrap();
    assert_eq!(e.status.code(), Some(2));
    assert!(
        String::from_utf8(e.stderr)
            .unwrap()
            .contains("SLURM_ARRAY_TASK_COUNT = 3: the array has gaps")
    );
    let e = command(
        &["--spec", s(&spec), "--out", s(&out)],
        &[("JOB_COMPLETION_INDEX", "1")],
    )
    .output()
    .unwrap();
    assert_eq!(e.status.code(), Some(2));
    assert!(
        String::from_utf8(e.stderr)
            .unwrap()
            .contains("the number of shards is not known")
    );
    refused(
        &["sweep", "--spec", s(&spec), "--out", s(&out), "--jobs", "0"],
        &["--jobs = 0"],
    );
}

#[test]
fn shards_from_flags_and_batch_environments_merge_into_one_machines_rows() {
    let dir = scratch("sweep-cli", "shards");
    let spec = write_spec(&dir, SPEC);
    let local = dir.join("local");
    sweep(&["--spec", s(&spec), "--out", s(&local)], &[]);
    let shard = |k: usize| dir.join(format!("shard-{k}"));
    // Shard 0 by flag, 1 as task 8 of a Slurm array 7-9, 2 as a Kubernetes index.
    sweep(
        &["--spec", s(&spec), "--out", s(&shard(0)), "--shard", "0/3"],
        &[],
    );
    let slurm = [
        ("SLURM_ARRAY_TASK_ID", "8"),
        ("SLURM_ARRAY_TASK_MIN", "7"),
        ("SLURM_ARRAY_TASK_MAX", "9"),
        ("SLURM_ARRAY_TASK_COUNT", "3"),
        ("SLURM_ARRAY_TASK_STEP", "1"),
    ];
    sweep(&["--spec", s(&spec), "--out", s(&shard(1))], &slurm);
    sweep(
        &["--spec", s(&spec), "--out", s(&shard(2)), "--shards", "3"],
        &[("JOB_COMPLETION_INDEX", "2")],
    );
    assert_eq!(
        rows(&shard(1)).iter().map(|r| r.trial).collect::<Vec<_>>(),
        [1]
    );
    let merged = dir.join("merged");
    let m = Command::new(env!("CARGO_BIN_EXE_twirl"))
        .args([
            "sweep",
            "merge",
            s(&shard(2)),
            s(&shard(0)),
            s(&shard(1)),
            "--out",
            s(&merged),
        ])
        .output()
        .unwrap();
    assert!(m.status.success(), "{m:?}");
    assert!(
        String::from_utf8(m.stdout)
            .unwrap()
            .contains("4 of 4 recorded")
    );
    assert_eq!(timeless(rows(&merged)), timeless(rows(&local)));
    // The merged directory is the local run's: the same command finds nothing to do.
    let again = sweep(&["--spec", s(&spec), "--out", s(&merged)], &[]);
    assert!(
        String::from_utf8(again.stderr)
            .unwrap()
            .contains("4 recorded, 0 to run")
    );
    let merge = |dirs: &[&Path], says: &[&str]| {
        let mut args = vec!["sweep", "merge"];
        args.extend(dirs.iter().map(|d| s(d)));
        let out = dir.join("refused");
        args.extend(["--out", s(&out)]);
        refused(&args, says);
    };
    merge(
        &[&shard(0), &shard(1)],
        &["1 of 4 trials are missing: 2 (shard 2/3, not given)"],
    );
    merge(&[&shard(0), &shard(0)], &["are both shard 0/3"]);
    merge(&[&shard(0), &local], &["holds a whole sweep, not a shard"]);
    let other = dir.join("other.toml");
    std::fs::write(&other, SPEC.replace("seed = 11", "seed = 5")).unwrap();
    sweep(
        &[
            "--spec",
            s(&other),
            "--out",
            s(&dir.join("other-1")),
            "--shard",
            "1/3",
        ],
        &[],
    );
    merge(
        &[&shard(0), &dir.join("other-1")],
        &["is of another spec than"],
    );
    // Shard 1 as another twirl build would have made it: its rows could differ.
    let rebuilt = dir.join("rebuilt-1");
    std::fs::create_dir_all(&rebuilt).unwrap();
    std::fs::copy(shard(1).join("trials.csv"), rebuilt.join("trials.csv")).unwrap();
    let mut sidecar: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(shard(1).join("sweep.json")).unwrap())
            .unwrap();
    sidecar["commit"] = "0123456789abcdef0123456789abcdef01234567".into();
    sidecar["dirty"] = "false".into();
    std::fs::write(rebuilt.join("sweep.json"), sidecar.to_string()).unwrap();
    merge(
        &[&shard(0), &rebuilt, &shard(2)],
        &["was made by twirl 0123456789abcdef0123456789abcdef01234567,"],
    );
}

#[test]
fn the_example_is_documented_and_plans() {
    let out = Command::new(env!("CARGO_BIN_EXE_twirl"))
        .args(["sweep", "--example"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.starts_with("# A twirl sweep"), "{text}");
    let spec = Spec::parse(&text, "example.toml", Path::new(".")).unwrap();
    let plan = twirl_cli::sweep::plan::plan(&spec).unwrap();
    assert_eq!(plan.trials.len(), 80);
    assert_eq!(plan.trials[0].config.run.regrasps, 30);
}

/// Every spec the README's robustness section runs reads and plans: each trial drawn and
/// its configuration validated, as `twirl sweep` does before the first trial.
#[test]
fn every_shipped_robustness_spec_plans() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/robustness");
    let list = |dir: &Path| -> Vec<PathBuf> {
        std::fs::read_dir(dir)
            .unwrap()
            .map(|entry| entry.unwrap().path())
            .collect()
    };
    let mut specs: Vec<PathBuf> = list(&dir)
        .into_iter()
        .flat_map(|p| if p.is_dir() { list(&p) } else { vec![p] })
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    specs.sort();
    assert!(specs.len() >= 14, "{specs:?}");
    for path in specs {
        let spec = Spec::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let plan = twirl_cli::sweep::plan::plan(&spec)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(!plan.trials.is_empty(), "{}", path.display());
    }
}
