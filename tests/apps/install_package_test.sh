#!/usr/bin/env bash
# The installed package as a user meets it: `cmake --install` into a fresh prefix, a copy of
# examples/out_of_tree/ in a temporary folder (outside the source tree) configured with only
# CMAKE_PREFIX_PATH, built, and run on an installed world. Fails when a header, a library, a
# dependency of the package or a target name is missing, or when the example's build reaches
# into the source or build tree.
#   tests/apps/install_package_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
tmp=$(mktemp -d /tmp/irslam_install_test.XXXXXX)
trap 'rm -rf "$tmp"' EXIT

cmake --install "$build" --prefix "$tmp/prefix" > "$tmp/install.log"
for f in include/irslam/slam/estimator.h include/irslam/apps/run_loop.h include/irslam/core/pose2.h \
         lib/cmake/irslam/irslamConfig.cmake bin/irslam share/irslam/worlds/l_room.json; do
  [ -e "$tmp/prefix/$f" ] || { echo "not installed: $f"; exit 1; }
done

# Every installed header includes only installed headers (or system ones).
(cd "$tmp/prefix/include/irslam" && grep -rhoE '#include "[^"]+"' . | sort -u | sed 's/#include "//; s/"$//') |
  while read -r h; do
    [ -e "$tmp/prefix/include/irslam/$h" ] || { echo "an installed header includes $h, which is not installed"; exit 1; }
  done

cp -r "$src/examples/out_of_tree" "$tmp/example"
cmake -S "$tmp/example" -B "$tmp/example_build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON > "$tmp/configure.log"
cmake --build "$tmp/example_build" -j2 > "$tmp/build.log" || { cat "$tmp/build.log"; exit 1; }
for tree in "$src" "$build"; do
  if grep -q "$tree" "$tmp/example_build/compile_commands.json"; then
    echo "the example's build uses $tree instead of the installed package:"
    cat "$tmp/example_build/compile_commands.json"
    exit 1
  fi
done

"$tmp/example_build/score_world" "$tmp/prefix/share/irslam/worlds/l_room.json" "$tmp/out.png" 20 \
  | tee "$tmp/run.log"
grep -q "l-room: SLAM ATE" "$tmp/run.log"
[ "$(head -c 8 "$tmp/out.png" | od -An -c | tr -d ' ')" = "211PNG\r\n032\n" ] || { echo "no PNG written"; exit 1; }
"$tmp/prefix/bin/irslam" validate "$tmp/prefix/share/irslam/worlds/l_room.json"
echo "OK: installed package found, example built outside the tree and ran"
