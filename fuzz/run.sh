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
[ ${#targets[@]} -gt 0 ] || targets=(world_loader_fuzz r2v_import_fuzz)
src=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$build/fuzz-crashes"

# Seeds: every shipped world and invalid-world fixture; every R2V plan, prefixed with the
# option byte the R2V target reads (scale index 3 = 50 px/m; +8 keeps fixtures).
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
