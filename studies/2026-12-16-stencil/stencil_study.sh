#!/usr/bin/env bash
# stencil_study.sh RUN: what the stencil options can and cannot give for the
# regime claim "no segregation when fAB > fBB" (issue 12, item 6;
# studies/2026-12-16-stencil/README.md). Then prints the table
# (studies/2026-12-16-stencil/stencil_table.py RUN).
#
# fAB = 1.2 (and the paper's 0.44 as the reference), fAA = 0.4, fBB = 1.0,
# r = 30, friction side {downhill, uphill} x self term {on, off}, fills h0
# 10, 14, 16, 20 in boxes of Nz = 40 (the paper's) and Nz = 60 (room for any
# slope), drums 10 x 20 and 10 x 200, seeds 1, 2, 3; 300 steps, a sample
# every 10, the averages from t = 250 and a snapshot at t = 300 (for the
# stencil occupancy); h0 24 and 28 in Nz = 72 on the 10 x 200 drum. Plus one long run per option (10 x 200, h0 16, Nz 60,
# 3000 steps) to see whether t = 300 is representative.
# One run at a time at nice 19; about 3 minutes of one core in all.
set -uo pipefail
cd "$(dirname "$0")/../.."
out=${1:?usage: studies/2026-12-16-stencil/stencil_study.sh RUN}
bin=${DRUMCA:-build/drumca}
mkdir -p "$out"
run() {  # name, flags...
  local name=$1; shift
  if grep -q '"status":.*"\(completed\|overflow\)"' "$out/$name/run.json" 2>/dev/null; then return; fi
  nice -n 19 "$bin" run "$@" --out "$out/$name" --force >/dev/null 2>&1
  echo "$?" > "$out/$name/exit_code"
}
for fab in 1.2 0.44; do
  for side in downhill uphill; do
    for self in on off; do
      for ny in 20 200; do
        for nz in 40 60; do
          for h0 in 10 14 16 20; do
            for seed in 1 2 3; do
              run "fab$fab-$side-self$self-ny$ny-nz$nz-h$h0-s$seed" --fab "$fab" \
                --friction-side "$side" --self-term "$self" --ny "$ny" --nz "$nz" --h0 "$h0" \
                --seed "$seed" --steps 300 --sample-every 10 --average-from 250 --snapshot-at 300
            done
          done
        done
      done
    done
  done
done
# Fills beyond the paper's box, in a tall one (Nz = 72): can the uphill
# stencil fill the low side when it has the grains and the height for a
# drop of 45 cells or more?
for fab in 1.2 0.44; do
  for side in downhill uphill; do
    for self in on off; do
      for h0 in 24 28; do
        for seed in 1 2 3; do
          run "fab$fab-$side-self$self-ny200-nz72-h$h0-s$seed" --fab "$fab" \
            --friction-side "$side" --self-term "$self" --ny 200 --nz 72 --h0 "$h0" \
            --seed "$seed" --steps 300 --sample-every 10 --average-from 250 --snapshot-at 300
        done
      done
    done
  done
done
for side in downhill uphill; do
  for self in on off; do
    run "long-fab1.2-$side-self$self" --fab 1.2 --friction-side "$side" --self-term "$self" \
      --nz 60 --h0 16 --steps 3000 --sample-every 10 --average-from 2500 --snapshot-at 300,3000
  done
done
/usr/bin/python3 studies/2026-12-16-stencil/stencil_table.py "$out"
