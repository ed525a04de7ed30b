#!/usr/bin/env bash
# The coverage sweep of issue 11: every shipped world (worlds/*.json), every shipped
# apartment (worlds/apartments/*.json) and the generated apartments with seeds 1-100
# (rooms = 1 + (seed - 1) % 8), each with run seeds 1-3 and the default controller, for its
# cleaning time (20 simulated minutes per 25 m2 of reachable floor, at least 20 minutes).
# Prints one row per world and the medians / worst cases of the bounds; writes every run's
# figures to out/coverage/sweep.json.
#
#   scripts/coverage_sweep.sh                    # the whole sweep (about 360 runs)
#   scripts/coverage_sweep.sh --generated 1-20   # fewer generated flats
#   THREADS=2 scripts/coverage_sweep.sh ...      # runs in parallel (default 2), under nice -n 10
set -euo pipefail
cd "$(dirname "$0")/.."
IRSLAM=${IRSLAM:-build/apps/irslam}
THREADS=${THREADS:-2}
OUT=${OUT:-out/coverage}
GENERATED=1-100
SEEDS=1-3
EXTRA=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --generated) GENERATED=$2; shift 2 ;;
    --seeds) SEEDS=$2; shift 2 ;;
    --no-generated) GENERATED=""; shift ;;
    *) EXTRA+=("$1"); shift ;;
  esac
done
mkdir -p "$OUT"
ARGS=(coverage worlds/*.json worlds/apartments/*.json --seeds "$SEEDS" --threads "$THREADS"
      --json "$OUT/sweep.json" --overwrite)
[[ -n "$GENERATED" ]] && ARGS+=(--generated "$GENERATED")
exec nice -n 10 "$IRSLAM" "${ARGS[@]}" "${EXTRA[@]}"
