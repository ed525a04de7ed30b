#!/usr/bin/env bash
# Submits an irslam Monte Carlo sweep to Slurm: a job array of N shards (scripts/slurm_mc.sh)
# and a merge job that runs once every shard has succeeded (--dependency=afterok).
#
#   scripts/slurm_sweep.sh N WORLD.json RUNS SWEEP_DIR [irslam mc options...]
#
# Results: SWEEP_DIR/all (summary.json, runs.csv, nees.csv, errors.csv, plots), the same bytes
# as `irslam mc WORLD --runs RUNS ... --out DIR` on one machine (timing.json aside). Logs:
# SWEEP_DIR/logs/. Extra sbatch options (partition, time limit, account): SBATCH_* environment
# variables, e.g. SBATCH_PARTITION=short SBATCH_TIMELIMIT=2:00:00. IRSLAM names the program.
set -euo pipefail

if [ $# -lt 4 ]; then
  echo "usage: $0 N WORLD.json RUNS SWEEP_DIR [irslam mc options...]" >&2
  exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
shards=$1
shift
sweep=$3
irslam=${IRSLAM:-irslam}
mkdir -p "$sweep/logs"
array=$(sbatch --parsable --array="0-$((shards - 1))" --output="$sweep/logs/shard_%a.out" \
  "$here/slurm_mc.sh" "$@")
merge=$(sbatch --parsable --job-name=irslam-mc-merge --dependency="afterok:${array%%;*}" \
  --output="$sweep/logs/merge.out" \
  --wrap "$(printf '%q ' "$irslam" mc-merge)$(printf '%q' "$sweep")/shard_* --out $(printf '%q' "$sweep/all")")
echo "submitted job array ${array%%;*} (shards 0-$((shards - 1))) and merge job ${merge%%;*};"
echo "results in $sweep/all once both are done (squeue -j ${array%%;*},${merge%%;*})"
