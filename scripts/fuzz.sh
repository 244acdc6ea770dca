#!/usr/bin/env bash
# fuzz.sh [SECONDS]: builds the libFuzzer targets with clang (build-fuzz/,
# -DDRUMCA_FUZZ=ON: ASan + UBSan + coverage) and runs each for SECONDS
# (default 25) from its seed corpus in tests/fuzz/corpus_<target>/. Fails
# on any crash, leak, sanitizer report or timeout; the input that caused it
# is left in build-fuzz/artifacts/. The seed corpora are not modified: new
# inputs go to build-fuzz/corpus_<target>/.
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-25}
command -v clang >/dev/null || { echo "fuzz.sh: clang not installed (scripts/deps.sh test)" >&2; exit 1; }
CC=clang cmake -S . -B build-fuzz -DDRUMCA_FUZZ=ON -DDRUMCA_TESTS=OFF \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build-fuzz -j"$(nproc)" --target fuzz_ini fuzz_args fuzz_checkpoint fuzz_sweep >/dev/null
mkdir -p build-fuzz/artifacts
status=0
for t in ini args checkpoint sweep; do
  work=build-fuzz/corpus_$t
  mkdir -p "$work"
  echo "== fuzz $t: ${secs} s"
  # -close_fd_mask=3: the targets' own stdout/stderr (usage text) are noise.
  if ! build-fuzz/fuzz_$t -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 \
    -max_len=65536 -close_fd_mask=3 -artifact_prefix=build-fuzz/artifacts/$t- \
    "$work" "tests/fuzz/corpus_$t" 2>build-fuzz/fuzz_$t.log; then
    echo "FAIL: fuzz_$t found a problem:" >&2
    grep -E 'ERROR|SUMMARY|Test unit written' build-fuzz/fuzz_$t.log >&2 || tail -20 build-fuzz/fuzz_$t.log >&2
    status=1
  else
    grep -E '^Done|stat::number_of_executed_units' build-fuzz/fuzz_$t.log | tail -1 || true
  fi
done
exit $status
