#!/usr/bin/env bash
# study.sh [DIR]: the interpretation study of docs/interpretation.md. Runs
# every reading (friction side x self term) over a range of fills, three
# seeds each, on the paper's drum (10 x 200 x Nz, 10^4 steps), then prints
# the per-claim criteria table (studies/2026-12-12-readings/study_table.py, through
# `drumca criteria --json`). Takes about 5 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-/tmp/drumca-study}
bin=${DRUMCA:-build/drumca}
mkdir -p "$out"
jobs=()
for side in uphill downhill; do
  for self in on off; do
    for fill in "10 40" "12 40" "14 40" "16 40" "18 40" "20 48"; do
      set -- $fill
      for seed in 1 2 3; do
        name="$side-self$self-h$1-nz$2-s$seed"
        [ -f "$out/$name/run.json" ] && grep -q '"status":.*"completed"\|"status":.*"overflow"' "$out/$name/run.json" && continue
        jobs+=("$bin run --friction-side $side --self-term $self --h0 $1 --nz $2 --seed $seed --steps 10000 --sample-every 100 --snapshot-at 10000 --out $out/$name --force")
      done
    done
  done
done
printf '%s\n' "${jobs[@]}" | xargs -P "$(nproc)" -I{} sh -c '{} >/dev/null 2>&1 || true'
/usr/bin/python3 studies/2026-12-12-readings/study_table.py "$out" "$bin"
