#!/bin/sh
# colour-order.sh: builds bench/colour_order.c (the CMake target colour_order,
# DRUMCA_BENCH) in a build of the project and prints the program's path.
# Usage:
#   bench/colour-order.sh [BUILD_DIR]    (default build-speed; configured as a
#   Release build when it is not one yet)
# then: BUILD_DIR/bench/colour_order PRESET NY K sweep|fixed|step STEPS SEED
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-speed}
[ -f "$build/CMakeCache.txt" ] ||
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DDRUMCA_TESTS=OFF >/dev/null
cmake --build "$build" --target colour_order >/dev/null
echo "$build/bench/colour_order"
