#!/usr/bin/env bash
# One shard of an irslam Monte Carlo sweep, as one task of a Slurm job array.
#
#   sbatch --array=0-7 scripts/slurm_mc.sh WORLD.json RUNS SWEEP_DIR [irslam mc options...]
#
# Task I of an array of N tasks runs `irslam mc WORLD --runs RUNS --shard I/N` into
# SWEEP_DIR/shard_I with as many worker threads as the task has CPUs (--cpus-per-task). Once
# every task has succeeded, `irslam mc-merge SWEEP_DIR/shard_* --out SWEEP_DIR/all` writes
# exactly what one machine running the whole sweep writes. scripts/slurm_sweep.sh submits
# the array and the merge (with --dependency=afterok) in one go. The array must be contiguous
# (0-7, or 0-7%2 to run at most two at once); IRSLAM names the program (default: irslam on
# PATH). Example: sbatch --array=0-49 scripts/slurm_mc.sh worlds/l_room.json 5000 sweeps/l_room \
#                   --estimators fej,ekf --duration 600
#SBATCH --job-name=irslam-mc
#SBATCH --cpus-per-task=1
#SBATCH --output=irslam-mc-%A_%a.out
set -euo pipefail

if [ $# -lt 3 ]; then
  echo "usage: sbatch --array=0-(N-1) $0 WORLD.json RUNS SWEEP_DIR [irslam mc options...]" >&2
  exit 2
fi
world=$1 runs=$2 sweep=$3
shift 3
: "${SLURM_ARRAY_TASK_ID:?not a job-array task: submit with sbatch --array=0-(N-1)}"
count=${SLURM_ARRAY_TASK_COUNT:?}
first=${SLURM_ARRAY_TASK_MIN:-0}
last=${SLURM_ARRAY_TASK_MAX:-$((first + count - 1))}
if [ $((last - first + 1)) -ne "$count" ]; then
  echo "$0: the array must be contiguous (tasks $first-$last but $count of them)" >&2
  exit 2
fi
index=$((SLURM_ARRAY_TASK_ID - first))
exec "${IRSLAM:-irslam}" mc "$world" --runs "$runs" --shard "$index/$count" \
  --threads "${SLURM_CPUS_PER_TASK:-1}" --out "$sweep/shard_$index" -q "$@"
