#!/usr/bin/env bash
# Regenerates the pictures under docs/: a preview of every shipped world and a frame of a
# run for the README. Usage: scripts/make_docs.sh [BUILD_DIR]
set -euo pipefail
build=${1:-build}
irslam="$build/apps/irslam"
mkdir -p docs/worlds
for w in worlds/*.json worlds/apartments/*.json; do
  name=$(basename "$w" .json)
  "$irslam" render "$w" -o "docs/worlds/$name.png" --overwrite
done
cp docs/worlds/furniture_room.png docs/preview_furniture_room.png
tmp=$(mktemp -d)
"$irslam" run worlds/l_room.json --seed 1 --duration 300 --estimator fej --association scenario \
  --out "$tmp" --png docs/run_l_room.png --overwrite -q
"$irslam" run worlds/two_rooms.json --seed 1 --duration 600 --estimator fej --association oracle \
  --out "$tmp" --png docs/run_two_rooms.png --overwrite -q
"$irslam" mc worlds/rectangle.json --runs 50 --duration 120 --seed 1000 --controller vacuum \
  --estimators oc,fej,ekf --out "$tmp/mc" -q
for plot in anees errors_oc ate_boxplot; do cp "$tmp/mc/$plot.png" "docs/mc_$plot.png"; done
rm -rf "$tmp"
echo "docs/: $(ls docs/worlds | wc -l) world previews, docs/run_l_room.png, docs/run_two_rooms.png, docs/mc_*.png"
"$build/examples/drive_square" docs/example_drive_square.png >/dev/null
"$build/examples/map_l_room" docs/example_map_l_room.png >/dev/null
"$build/examples/spiral_controller" docs/example_spiral_controller.png >/dev/null
"$build/examples/wall_snap_estimator" docs/example_wall_snap_estimator.png >/dev/null
