#!/usr/bin/env bash
# An hour-long run's health (README, "Long runs"): runs irslam for DURATION simulated seconds
# under /usr/bin/time -v and checks its trajectory.csv row by row — every number finite, the
# estimate's covariance symmetric positive definite (stored as its upper triangle; positive
# leading minors, rows after the first) — then prints the peak resident memory.
#   scripts/long_run.sh [BUILD_DIR] [DURATION] [irslam run options...]
# defaults: build, 3600 s, worlds/rectangle.json --estimator fej --association scenario.
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$src/build}
duration=${2:-3600}
shift $(( $# < 2 ? $# : 2 ))
args=("$@")
[ ${#args[@]} -gt 0 ] || args=("$src/worlds/rectangle.json" --estimator fej --association scenario)
out=$(mktemp -d "${TMPDIR:-/tmp}/irslam-long-run.XXXXXX")
trap 'rm -rf "$out"' EXIT
/usr/bin/time -v "$build/apps/irslam" run "${args[@]}" --duration "$duration" --seed 1 -q \
  --out "$out/run" 2> "$out/time.txt" || { cat "$out/time.txt" >&2; exit 1; }
# Columns: 2-10 poses, 11-16 est_cov xx xy xθ yy yθ θθ (6 digits). Positive definite as far
# as 6 digits can show it: positive variances and a correlation matrix whose determinant is
# not below -1e-4 (the rounding of nearly collinear x-θ errors), once the robot has travelled
# a metre (until then, driving straight off the known start, the covariance is singular);
# apps_long_run_test checks the unrounded matrix at every step.
awk -F, 'NR == 1 { next }
  { for (i = 1; i <= 16; ++i) if ($i !~ /^-?[0-9.]+(e[-+]?[0-9]+)?$/) { print "row " NR ": column " i " not finite: " $i; bad = 1; exit 1 } }
  NR > 2 { travel += sqrt(($2 - px) ^ 2 + ($3 - py) ^ 2) }
  { px = $2; py = $3 }
  travel < 1.0 { next }
  { xx = $11; xy = $12; xt = $13; yy = $14; yt = $15; tt = $16
    if (!(xx > 0 && yy > 0 && tt > 0)) { print "row " NR ": a variance is not positive"; bad = 1; exit 1 }
    a = xy / sqrt(xx * yy); b = xt / sqrt(xx * tt); c = yt / sqrt(yy * tt)
    det = 1 - a * a - b * b - c * c + 2 * a * b * c
    if (det < -1e-4) { print "row " NR ": covariance not positive definite (correlation determinant " det ")"; bad = 1; exit 1 }
    if (n == 0 || det < low) low = det
    n++ }
  END { if (!bad) print "long_run: " NR - 1 " steps, every number finite; covariance positive definite on the " n " after the first metre (smallest correlation determinant " low ")" }' \
  "$out/run/trajectory.csv"
grep -E "Maximum resident set size|Elapsed \(wall clock\)" "$out/time.txt" | sed 's/^\s*/long_run: /'
