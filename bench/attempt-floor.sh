#!/bin/sh
# attempt-floor.sh: builds bench/attempt_floor.c (the CMake target
# attempt_floor, DRUMCA_BENCH) in a build of the project and runs it. Usage:
#   bench/attempt-floor.sh [BUILD_DIR [N [NY [LEVEL]]]]    (default build-speed 3e8 1024, all levels)
# BUILD_DIR is configured as a Release build when it is not one yet.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-speed}
[ -f "$build/CMakeCache.txt" ] ||
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DDRUMCA_TESTS=OFF >/dev/null
cmake --build "$build" --target attempt_floor >/dev/null
"$build/bench/attempt_floor" ${2:-3e8} ${3:-1024} ${4:-}
