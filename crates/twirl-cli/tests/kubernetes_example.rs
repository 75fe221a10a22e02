//! examples/kubernetes/: the Indexed Job manifest is one, its completions are the shard
//! count its command gives `twirl sweep`, its shard index is JOB_COMPLETION_INDEX, its
//! paths are on its volumes, and its image is the Dockerfile's; then its command line
//! runs here, as a pod of index 1 would, and writes that shard.

mod support;

use std::path::Path;
use std::process::Command;

use support::scratch;
use twirl_cli::sweep::table;
use yaml_rust2::{Yaml, YamlLoader};

fn example(name: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/kubernetes")
        .join(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn job() -> Yaml {
    let docs = YamlLoader::load_from_str(&example("sweep-job.yaml")).unwrap();
    assert_eq!(docs.len(), 1);
    docs[0].clone()
}

/// The value after `flag` in a shell command line of plain words.
fn flag<'a>(words: &[&'a str], flag: &str) -> &'a str {
    let i = words
        .iter()
        .position(|w| *w == flag)
        .unwrap_or_else(|| panic!("no {flag}"));
    words[i + 1].trim_matches('"')
}

#[test]
fn the_manifest_is_an_indexed_job_whose_completions_are_the_shard_count() {
    let job = job();
    assert_eq!(job["apiVersion"].as_str(), Some("batch/v1"));
    assert_eq!(job["kind"].as_str(), Some("Job"));
    let spec = &job["spec"];
    assert_eq!(spec["completionMode"].as_str(), Some("Indexed"));
    let completions = spec["completions"].as_i64().unwrap();
    assert!(spec["parallelism"].as_i64().unwrap() <= completions);
    let pod = &spec["template"]["spec"];
    assert_eq!(pod["restartPolicy"].as_str(), Some("Never"));
    let containers = pod["containers"].as_vec().unwrap();
    assert_eq!(containers.len(), 1);
    let c = &containers[0];
    let command: Vec<&str> = c["command"]
        .as_vec()
        .unwrap()
        .iter()
        .filter_map(Yaml::as_str)
        .collect();
    assert_eq!(command, ["sh", "-c"]);
    let script = c["args"][0].as_str().unwrap();
    let words: Vec<&str> = script.split_whitespace().collect();
    assert_eq!(words[..3], ["exec", "twirl", "sweep"]);
    assert_eq!(
        flag(&words, "--shards").parse::<i64>().unwrap(),
        completions
    );
    // The index comes from the environment: no --shard.
    assert!(!words.contains(&"--shard"));
    let out = flag(&words, "--out");
    assert!(out.ends_with("shard-$JOB_COMPLETION_INDEX"), "{out}");
    // --jobs matches the CPUs the pod gets.
    assert_eq!(
        flag(&words, "--jobs"),
        c["resources"]["limits"]["cpu"].as_str().unwrap()
    );
    // --spec and --out lie on the pod's volumes.
    let mounts = c["volumeMounts"].as_vec().unwrap();
    let volumes = pod["volumes"].as_vec().unwrap();
    for path in [flag(&words, "--spec"), out] {
        let mount = mounts
            .iter()
            .find(|m| path.starts_with(m["mountPath"].as_str().unwrap()))
            .unwrap_or_else(|| panic!("{path} is on no volume"));
        let name = mount["name"].as_str().unwrap();
        assert!(
            volumes.iter().any(|v| v["name"].as_str() == Some(name)),
            "{name}"
        );
    }
}

#[test]
fn the_image_is_the_dockerfiles_twirl_with_a_placeholder_name() {
    let job = job();
    let image = job["spec"]["template"]["spec"]["containers"][0]["image"]
        .as_str()
        .unwrap();
    assert!(image.starts_with("registry.example.com/"), "{image}");
    let dockerfile = example("Dockerfile");
    let lines: Vec<&str> = dockerfile.lines().filter(|l| !l.starts_with('#')).collect();
    assert!(
        lines
            .iter()
            .any(|l| l.contains("cargo build --release -p twirl-cli"))
    );
    // The binary the manifest runs as `twirl` is on the final stage's PATH.
    let last_stage = lines.iter().rposition(|l| l.starts_with("FROM ")).unwrap();
    assert!(
        lines[last_stage..]
            .iter()
            .any(|l| l.starts_with("COPY --from=build")
                && l.ends_with("target/release/twirl /usr/local/bin/twirl"))
    );
    assert!(
        dockerfile.contains(&format!("-t {image}")),
        "the build line names the image"
    );
}

#[test]
fn the_manifests_command_runs_its_shard_here() {
    let dir = scratch("kubernetes", "pod");
    let job = job();
    let script = job["spec"]["template"]["spec"]["containers"][0]["args"][0]
        .as_str()
        .unwrap();
    std::fs::create_dir_all(dir.join("spec")).unwrap();
    std::fs::write(
        dir.join("spec/sweep.toml"),
        "[sweep]\nrepeats = 4\nmax_regrasps = 1\n[config.sim.physics]\nplanar_engine = \"rapier2d\"\n",
    )
    .unwrap();
    // The pod's volumes become directories here; `twirl` is the binary under test.
    let bin = Path::new(env!("CARGO_BIN_EXE_twirl")).parent().unwrap();
    let script = script
        .replace("/spec/", &format!("{}/spec/", dir.display()))
        .replace("/results/", &format!("{}/results/", dir.display()));
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let out = Command::new("sh")
        .args(["-c", &script])
        .env("PATH", path)
        .env("JOB_COMPLETION_INDEX", "1")
        .env_remove("SLURM_ARRAY_TASK_ID")
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    assert!(
        String::from_utf8(out.stderr)
            .unwrap()
            .contains("shard 1/4, from the Kubernetes environment")
    );
    let (_, rows) = table::read(&dir.join("results/shard-1/trials.csv")).unwrap();
    assert_eq!(rows.iter().map(|r| r.trial).collect::<Vec<_>>(), [1]);
}
