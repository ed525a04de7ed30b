#!/usr/bin/env bash
# Checks that two irslam builds give the same estimate: for every shipped world
# (worlds/*.json, worlds/apartments/*.json), seed 1, 600 s, FEJ, the outputs of
# `irslam run` with the given association are byte-identical (all files but timing.json;
# config.json without its version line).
#
#   bench/check_identical.sh REFERENCE_IRSLAM [CANDIDATE_IRSLAM] [ASSOCIATION] [REF_CACHE_DIR]
# CANDIDATE defaults to build/apps/irslam, ASSOCIATION to scenario. REF_CACHE_DIR keeps the
# reference's outputs between calls (made when missing). Exit 0: identical; 1: a file differs.
set -euo pipefail
ref=${1:?usage: $0 REFERENCE_IRSLAM [CANDIDATE_IRSLAM] [ASSOCIATION] [REF_CACHE_DIR]}
cand=${2:-build/apps/irslam}
assoc=${3:-scenario}
cache=${4:-}
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
[[ -n "$cache" ]] || cache="$work/ref"
status=0
for w in "$root"/worlds/*.json "$root"/worlds/apartments/*.json; do
  name=$(basename "$w" .json)
  args=(run "$w" --seed 1 --duration 600 --estimator fej --association "$assoc")
  if [[ ! -d "$cache/$name" ]]; then
    mkdir -p "$cache"
    "$ref" "${args[@]}" --out "$cache/$name" > /dev/null
  fi
  "$cand" "${args[@]}" --out "$work/$name" > /dev/null
  for f in "$cache/$name"/*; do
    b=$(basename "$f")
    [[ "$b" == timing.json ]] && continue
    if [[ "$b" == config.json ]]; then
      if ! cmp -s <(grep -v '"version"' "$f") <(grep -v '"version"' "$work/$name/$b"); then
        echo "DIFFERS: $name/$b"; status=1
      fi
    elif ! cmp -s "$f" "$work/$name/$b"; then
      echo "DIFFERS: $name/$b"; status=1
    fi
  done
  [[ $(ls "$cache/$name" | wc -l) == $(ls "$work/$name" | wc -l) ]] || { echo "DIFFERS: $name file set"; status=1; }
  echo "checked $name ($(ls "$cache/$name" | wc -l) files)"
done
exit $status
