#!/usr/bin/env bash
# A twirl sweep as a Slurm array job, one task a shard. Submit one range with step 1 (the
# sweep refuses a step or gaps), as many tasks as shards:
#
#   SPEC=sweep.toml RESULTS=results sbatch --array=0-3 examples/slurm/sweep.sbatch
#   twirl sweep merge results/shard-* --out results/merged   # once all tasks are done
#
# Each task finds its shard (SLURM_ARRAY_TASK_ID less SLURM_ARRAY_TASK_MIN, of
# SLURM_ARRAY_TASK_COUNT) in its environment and writes it to $RESULTS/shard-<index>, on
# its CPUs. A task requeued or resubmitted resumes its shard. TWIRL names the binary when
# `twirl` is not on the PATH; sbatch passes the submitting shell's environment.
#SBATCH --job-name=twirl-sweep
#SBATCH --cpus-per-task=1
#SBATCH --output=twirl-sweep-%A_%a.out
set -euo pipefail
: "${SPEC:?set SPEC to the spec file of the sweep}"
RESULTS="${RESULTS:-results}"
TWIRL="${TWIRL:-twirl}"
index=$((SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN))
exec "$TWIRL" sweep --spec "$SPEC" --out "$RESULTS/shard-$index" --jobs "${SLURM_CPUS_PER_TASK:-1}"
