#!/usr/bin/env bash
# Runs each libFuzzer target for SECONDS (default 60) at -rss_limit_mb=2048, seeded from the
# shipped files, and prints executions and corpus size.
# Usage: fuzz/run.sh BUILD_DIR [SECONDS] [TARGET...]   (default: every target, one after another)
# Crashes are written to BUILD_DIR/fuzz-crashes/ (reproduce: BUILD_DIR/fuzz/TARGET FILE) and
# belong in tests/ as regression fixtures once fixed.
set -euo pipefail
build=${1:?usage: fuzz/run.sh BUILD_DIR [SECONDS] [TARGET...]}
seconds=${2:-60}
shift $(( $# < 2 ? $# : 2 ))
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(world_loader_fuzz r2v_import_fuzz run_config_fuzz)
src=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$build/fuzz-crashes"

# Seeds: every shipped world and invalid-world fixture; every R2V plan, prefixed with the
# option byte the R2V target reads (scale index 3 = 50 px/m; +8 keeps fixtures); the
# config.json of short runs of this build's irslam over its main options (always the
# current schema), the hostile-config fixtures, and --set lines.
seeds="$build/fuzz-seeds"
for target in "${targets[@]}"; do
  rm -rf "${seeds:?}/$target"
  mkdir -p "$seeds/$target"
  case $target in
    world_loader_fuzz)
      cp "$src"/worlds/*.json "$src"/worlds/apartments/*.json "$src"/tests/worlds/invalid/*.json \
        "$seeds/$target/" ;;
    r2v_import_fuzz)
      for plan in "$src"/data/r2v_lifull/*.txt; do
        name=$(basename "$plan" .txt)
        { printf '\x03'; cat "$plan"; } > "$seeds/$target/$name"
        { printf '\x0b'; cat "$plan"; } > "$seeds/$target/${name}_fixtures"
      done ;;
    run_config_fuzz)
      n=0
      printf '[{"drive_m": 0.5}, {"turn_deg": 90}, {"wait_s": 1}]\n' > "$seeds/script.json"
      while read -r args; do
        n=$((n + 1))
        # shellcheck disable=SC2086
        ASAN_OPTIONS=detect_leaks=0 "$build/apps/irslam" run "$src/worlds/rectangle.json" \
          --duration 0.1 -q --overwrite --out "$seeds/run_config_out" ${args/SCRIPT/$seeds/script.json}
        cp "$seeds/run_config_out/config.json" "$seeds/$target/config_$n.json"
      done <<'RUNS'
--estimator fej --association scenario
--estimator ekf --controller wall-follow --model-spot --estimate-wheels
--controller bounce --odometry-noise 0.03,0.01 --seed 18446744073709551615
--controller script --script SCRIPT
--estimator fej --set estimator.rectilinear.enabled=false --set estimator.scenario.max_branches=1
RUNS
      rm -rf "${seeds:?}/run_config_out"
      cp "$src"/tests/apps/configs/*.json "$seeds/$target/" 2>/dev/null || true
      printf '#seed=7\nduration_s=2.5\ncontroller.kind=bounce\n' > "$seeds/$target/set_1"
      printf '#estimator.kind=fej\nestimator.association=scenario\nestimator.scenario.max_branches=16\n' \
        > "$seeds/$target/set_2" ;;
    *) echo "fuzz: unknown target $target" >&2; exit 2 ;;
  esac
done

for target in "${targets[@]}"; do
  corpus="$build/fuzz-corpus/$target"
  mkdir -p "$corpus"
  dict="$src/fuzz/${target%_fuzz}.dict"
  log="$build/fuzz-$target.log"
  echo "fuzz: $target for $seconds s (log $log)"
  nice -n 10 "$build/fuzz/$target" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=60 \
    -max_len=65536 -dict="$dict" -artifact_prefix="$build/fuzz-crashes/$target-" \
    -print_final_stats=1 "$corpus" "$seeds/$target" > "$log" 2>&1 || {
      echo "fuzz: $target FAILED (see $log):"; grep -m5 -E "ERROR|SUMMARY|Test unit written" "$log"; exit 1; }
  runs=$(grep -oE "stat::number_of_executed_units: *[0-9]+" "$log" | grep -oE "[0-9]+$")
  echo "fuzz: $target ok: $runs executions, corpus $(ls "$corpus" | wc -l) files"
done
