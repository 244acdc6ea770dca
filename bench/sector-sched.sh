#!/bin/sh
# sector-sched.sh: builds bench/sector_sched.c (the CMake target sector_sched,
# DRUMCA_BENCH) in a build of the project and prints the program's path.
# Usage:
#   bench/sector-sched.sh [BUILD_DIR]    (default build-speed; configured as a
#   Release build when it is not one yet)
# then: BUILD_DIR/bench/sector_sched NY K THREADS STEPS RUNS lib|fixed|merged|dynamic|check
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-speed}
[ -f "$build/CMakeCache.txt" ] ||
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DDRUMCA_TESTS=OFF >/dev/null
cmake --build "$build" --target sector_sched >/dev/null
echo "$build/bench/sector_sched"
