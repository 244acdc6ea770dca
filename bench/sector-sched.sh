#!/bin/sh
# sector-sched.sh: builds bench/sector_sched.c against a Release build of
# the library and prints it to stdout's path. Usage:
#   bench/sector-sched.sh [BUILD_DIR]    (default build-speed)
# then: OUT/sector_sched NY K THREADS STEPS RUNS lib|fixed|merged|dynamic|check
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-speed}
out=$build/sector_sched
cc -O3 -std=c11 -fopenmp -I"$root/include" -I"$root/src" -I"$root/src/engine" \
  "$root/bench/sector_sched.c" "$build/libdrumca.a" \
  $(pkg-config --libs fftw3 libcjson inih zlib) -lm -o "$out"
echo "$out"
