#!/usr/bin/env bash
# run.sh [--pilot] OUT: the drum-size study's sweep (drum-size.ini, or
# drum-size-pilot.ini with --pilot) into OUT; checkpointed, and running it
# again continues it. DRUMCA (default build/drumca), JOBS (default: the
# spec's 2).
set -euo pipefail
cd "$(dirname "$0")/../.."
here=studies/2026-12-22-drum-size
spec=$here/drum-size.ini
if [ "${1:-}" = --pilot ]; then spec=$here/drum-size-pilot.ini; shift; fi
out=${1:?usage: run.sh [--pilot] OUT}
exec "${DRUMCA:-build/drumca}" sweep "$spec" --out "$out" ${JOBS:+--jobs "$JOBS"}
