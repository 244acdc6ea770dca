#!/bin/sh
# colour-order.sh: builds bench/colour_order.c against a Release build of
# the library and prints the program's path. Usage:
#   bench/colour-order.sh [BUILD_DIR]    (default build-speed)
# then: OUT/colour_order PRESET NY K sweep|fixed|step STEPS SEED
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-speed}
out=$build/colour_order
cc -O3 -std=c11 -fopenmp -I"$root/include" -I"$root/src" -I"$root/src/engine" \
  "$root/bench/colour_order.c" "$build/libdrumca.a" \
  $(pkg-config --libs fftw3 libcjson inih zlib) -lm -o "$out"
echo "$out"
