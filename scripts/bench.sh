#!/usr/bin/env bash
# Runs every Google Benchmark target and prints medians of 5 repetitions.
# Usage: scripts/bench.sh [BUILD_DIR]
set -euo pipefail
build=${1:-build}
for b in engine_bench slam_bench render_bench scenario_bench apps_bench video_bench; do
  exe="$build/bench/$b"
  [ -x "$exe" ] || continue
  echo "== $b"
  "$exe" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
         --benchmark_display_aggregates_only=true 2>/dev/null | grep -E "median|Benchmark|---"
done
