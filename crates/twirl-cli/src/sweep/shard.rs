//! [`Shard`]: the K-th of N disjoint slices of a sweep's trials, for a batch job's tasks:
//! trial `id` is in shard `id % N`, so each shard gets every part of the grid.
//!
//! Given no `--shard K/N`, the index comes from the batch engine's environment:
//! a Slurm array job (`SLURM_ARRAY_TASK_ID` less `SLURM_ARRAY_TASK_MIN`, of
//! `SLURM_ARRAY_TASK_COUNT`; an array with a step other than 1 or with gaps is refused,
//! since its indices do not cover 0..N) or a Kubernetes Indexed Job
//! (`JOB_COMPLETION_INDEX`, of the count given by `--shards` or the spec's
//! `sweep.shards`).

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// One slice of the trials.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// Which slice, from 0.
    pub index: u32,
    /// Of how many.
    pub count: u32,
}

impl Shard {
    /// Whether trial `id` is in this slice.
    pub fn holds(&self, id: u64) -> bool {
        id % u64::from(self.count) == u64::from(self.index)
    }

    fn new(index: i64, count: i64, what: &str) -> Result<Self, String> {
        if count < 1 {
            return Err(format!("{what}: the count {count} must be >= 1"));
        }
        if !(0..count).contains(&index) {
            return Err(format!("{what}: the index {index} must be in 0..{count}"));
        }
        Ok(Self {
            index: u32::try_from(index).map_err(|e| format!("{what}: {e}"))?,
            count: u32::try_from(count).map_err(|e| format!("{what}: {e}"))?,
        })
    }

    /// The shard of this process from a batch engine's environment (`var` reads one
    /// variable), `None` outside an array or indexed job. `count` is the shard count
    /// given by a flag or the spec, which a Kubernetes Indexed Job needs.
    pub fn from_env(
        var: impl Fn(&str) -> Option<String>,
        count: Option<u32>,
    ) -> Result<Option<(Self, &'static str)>, String> {
        let int = |name: &str| -> Result<Option<i64>, String> {
            var(name)
                .map(|v| {
                    v.trim()
                        .parse::<i64>()
                        .map_err(|_| format!("{name} = {v}: not an integer"))
                })
                .transpose()
        };
        let need = |name: &str| -> Result<i64, String> {
            int(name)?.ok_or_else(|| {
                format!("{name} is not set, but SLURM_ARRAY_TASK_ID is: not a Slurm array job?")
            })
        };
        let slurm = int("SLURM_ARRAY_TASK_ID")?;
        let kubernetes = int("JOB_COMPLETION_INDEX")?;
        match (slurm, kubernetes) {
            (Some(_), Some(_)) => Err(
                "both SLURM_ARRAY_TASK_ID and JOB_COMPLETION_INDEX are set: give --shard K/N"
                    .into(),
            ),
            (Some(id), None) => {
                let min = need("SLURM_ARRAY_TASK_MIN")?;
                let max = need("SLURM_ARRAY_TASK_MAX")?;
                let tasks = need("SLURM_ARRAY_TASK_COUNT")?;
                if let Some(step) = int("SLURM_ARRAY_TASK_STEP")?
                    && step != 1
                {
                    return Err(format!(
                        "SLURM_ARRAY_TASK_STEP = {step}: the array must have step 1 \
                         (--array=0-{}), so that its tasks are the shards 0..N",
                        tasks - 1
                    ));
                }
                if tasks != max - min + 1 {
                    return Err(format!(
                        "SLURM_ARRAY_TASK_COUNT = {tasks}: the array has gaps (its indices run \
                         {min}..={max}); submit one range with step 1 (--array=0-{})",
                        tasks - 1
                    ));
                }
                if let Some(count) = count
                    && i64::from(count) != tasks
                {
                    return Err(format!(
                        "SLURM_ARRAY_TASK_COUNT = {tasks}: the shard count given is {count}"
                    ));
                }
                let what = format!("SLURM_ARRAY_TASK_ID = {id} (SLURM_ARRAY_TASK_MIN = {min})");
                Ok(Some((Self::new(id - min, tasks, &what)?, "Slurm")))
            }
            (None, Some(index)) => {
                let Some(count) = count else {
                    return Err(format!(
                        "JOB_COMPLETION_INDEX = {index}: the number of shards is not known \
                         (give --shards N, the Indexed Job's completions, or sweep.shards in \
                         the spec)"
                    ));
                };
                let what = format!("JOB_COMPLETION_INDEX = {index}");
                let shard = Self::new(index, i64::from(count), &what)?;
                Ok(Some((shard, "Kubernetes")))
            }
            (None, None) => Ok(None),
        }
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = String;

    /// `K/N`, K from 0.
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("--shard = {s}: give K/N, the K-th (from 0) of N shards, e.g. 0/4");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let k: i64 = k.trim().parse().map_err(|_| bad())?;
        let n: i64 = n.trim().parse().map_err(|_| bad())?;
        Self::new(k, n, &format!("--shard = {s}"))
    }
}

#[cfg(test)]
mod tests {
    use std::collections::HashMap;

    use super::*;

    fn env(
        vars: &[(&str, &str)],
        count: Option<u32>,
    ) -> Result<Option<(Shard, &'static str)>, String> {
        let vars: HashMap<String, String> = vars
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        Shard::from_env(|name| vars.get(name).cloned(), count)
    }

    #[test]
    fn shards_partition_the_trials() {
        let shards: Vec<Shard> = (0..4).map(|k| format!("{k}/4").parse().unwrap()).collect();
        for id in 0..100 {
            assert_eq!(shards.iter().filter(|s| s.holds(id)).count(), 1);
        }
        for bad in ["4/4", "1", "a/b", "-1/3", "0/0"] {
            assert!(
                bad.parse::<Shard>().unwrap_err().starts_with("--shard = "),
                "{bad}"
            );
        }
    }

    #[test]
    fn a_slurm_array_gives_its_index_from_its_minimum() {
        let array = [
            ("SLURM_ARRAY_TASK_ID", "7"),
            ("SLURM_ARRAY_TASK_MIN", "5"),
            ("SLURM_ARRAY_TASK_MAX", "8"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
            ("SLURM_ARRAY_TASK_STEP", "1"),
        ];
        let (shard, engine) = env(&array, None).unwrap().unwrap();
        assert_eq!((shard, engine), (Shard { index: 2, count: 4 }, "Slurm"));
        assert_eq!(env(&[], None).unwrap(), None);
    }

    #[test]
    fn slurm_steps_gaps_and_missing_variables_are_refused_by_name() {
        let step = [
            ("SLURM_ARRAY_TASK_ID", "2"),
            ("SLURM_ARRAY_TASK_MIN", "0"),
            ("SLURM_ARRAY_TASK_MAX", "6"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
            ("SLURM_ARRAY_TASK_STEP", "2"),
        ];
        assert!(
            env(&step, None)
                .unwrap_err()
                .starts_with("SLURM_ARRAY_TASK_STEP = 2")
        );
        let gaps = [
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_MAX", "5"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ];
        assert!(
            env(&gaps, None)
                .unwrap_err()
                .starts_with("SLURM_ARRAY_TASK_COUNT = 3: the array has gaps")
        );
        let e = env(&[("SLURM_ARRAY_TASK_ID", "1")], None).unwrap_err();
        assert!(e.starts_with("SLURM_ARRAY_TASK_MIN is not set"), "{e}");
        let e = env(&[("SLURM_ARRAY_TASK_ID", "x")], None).unwrap_err();
        assert_eq!(e, "SLURM_ARRAY_TASK_ID = x: not an integer");
    }

    #[test]
    fn a_kubernetes_index_needs_a_count() {
        let index = [("JOB_COMPLETION_INDEX", "3")];
        let (shard, engine) = env(&index, Some(4)).unwrap().unwrap();
        assert_eq!(
            (shard, engine),
            (Shard { index: 3, count: 4 }, "Kubernetes")
        );
        assert!(
            env(&index, None)
                .unwrap_err()
                .contains("the number of shards is not known")
        );
        assert!(
            env(&index, Some(3))
                .unwrap_err()
                .contains("the index 3 must be in 0..3")
        );
        let both = [("JOB_COMPLETION_INDEX", "0"), ("SLURM_ARRAY_TASK_ID", "0")];
        assert!(env(&both, Some(2)).unwrap_err().starts_with("both"));
    }
}
