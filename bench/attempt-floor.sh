#!/bin/sh
# attempt-floor.sh: builds bench/attempt_floor.c against a Release build of
# the library and runs it. Usage:
#   bench/attempt-floor.sh [BUILD_DIR [N [NY [LEVEL]]]]    (default build-speed 3e8 1024, all levels)
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-speed}
cc -O3 -std=c11 -I"$root/include" "$root/bench/attempt_floor.c" \
  "$build/libdrumca.a" -o "$build/attempt_floor"
"$build/attempt_floor" ${2:-3e8} ${3:-1024} ${4:-}
