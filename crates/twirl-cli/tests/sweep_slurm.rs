//! examples/slurm/sweep.sbatch on a real Slurm: a 4-task array job over a small spec,
//! merged, equals the same spec run here in every column but wall time.
//!
//! It needs a running cluster (examples/slurm/local-cluster.sh starts one, as root) and
//! runs only when the build saw `TWIRL_SLURM=1`, as CI sets it; then a Slurm that cannot
//! be reached fails it. `cargo test` itself starts no daemon and writes nothing outside
//! the target directory.

mod support;

use std::path::{Path, PathBuf};
use std::process::Command;

use support::scratch;
use twirl_cli::sweep::table::{self, Row};

/// Eight one-regrasp trials, two a shard.
const SPEC: &str = "\
[sweep]
repeats = 4
seed = 5
max_regrasps = 1
[config.sim.physics]
planar_engine = \"rapier2d\"
[config.sim.hand]
placement_noise_m = 0.0001
[[param]]
field = \"sim.hand.friction\"
values = [0.45, 0.55]
";

fn timeless(results: &Path) -> Vec<Row> {
    let (_, mut rows) = table::read(&results.join("trials.csv")).unwrap();
    for r in &mut rows {
        r.outcome.wall_seconds = 0.0;
    }
    rows
}

fn sbatch_script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/slurm/sweep.sbatch")
}

#[test]
#[cfg_attr(
    not(twirl_slurm),
    ignore = "needs a Slurm cluster: start one with examples/slurm/local-cluster.sh (as root) \
              and build the tests with TWIRL_SLURM=1"
)]
fn the_example_sbatch_as_a_four_task_array_merges_into_the_local_run() {
    let sinfo = Command::new("sinfo").args(["-h", "-o", "%T"]).output();
    let sinfo = sinfo.expect("TWIRL_SLURM=1 but sinfo cannot run: is slurm-wlm installed?");
    assert!(
        sinfo.status.success(),
        "TWIRL_SLURM=1 but Slurm does not answer: {sinfo:?}"
    );
    let dir = scratch("sweep-slurm", "array");
    let spec = dir.join("sweep.toml");
    std::fs::write(&spec, SPEC).unwrap();
    let results = dir.join("results");
    let job = Command::new("sbatch")
        .args(["--wait", "--array=0-3", "--job-name=twirl-sweep-test"])
        .arg(format!("--output={}/task-%a.out", dir.display()))
        .arg(sbatch_script())
        .env("SPEC", &spec)
        .env("RESULTS", &results)
        .env("TWIRL", env!("CARGO_BIN_EXE_twirl"))
        .current_dir(&dir)
        .output()
        .unwrap();
    let logs: String = (0..4)
        .map(|k| std::fs::read_to_string(dir.join(format!("task-{k}.out"))).unwrap_or_default())
        .collect();
    assert!(job.status.success(), "{job:?}\n{logs}");
    for k in 0..4 {
        assert!(
            logs.contains(&format!("shard {k}/4, from the Slurm environment")),
            "{logs}"
        );
    }
    let shards: Vec<PathBuf> = (0..4).map(|k| results.join(format!("shard-{k}"))).collect();
    let merged = results.join("merged");
    let merge = Command::new(env!("CARGO_BIN_EXE_twirl"))
        .args(["sweep", "merge"])
        .args(&shards)
        .arg("--out")
        .arg(&merged)
        .output()
        .unwrap();
    assert!(merge.status.success(), "{merge:?}");
    let local = dir.join("local");
    let here = Command::new(env!("CARGO_BIN_EXE_twirl"))
        .args(["sweep", "--spec"])
        .arg(&spec)
        .arg("--out")
        .arg(&local)
        .output()
        .unwrap();
    assert!(here.status.success(), "{here:?}");
    let rows = timeless(&merged);
    assert_eq!(rows.len(), 8);
    assert_eq!(rows, timeless(&local));
}
