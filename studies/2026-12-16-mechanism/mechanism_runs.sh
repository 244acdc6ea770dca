#!/usr/bin/env bash
# mechanism_runs.sh RUN [SEEDS]: the runs of studies/2026-12-16-mechanism/README.md
# (issue 12, item 5), analysed by studies/2026-12-16-mechanism/mechanism.py.
#
# The paper's drum and frictions (10 x 200 x 40, h0 = 16, r = 30, drumca's
# default downhill reading), one run per seed:
#   RUN/long-sN  20000 steps, rho_y every 10 steps, a lattice snapshot every
#                50 steps (the exact B(y), N(y), h(x,y) of mechanism.py), the
#                time averages (h_xy, rho_xy, grad_h, flux_a, flux_b) over
#                15000..20000, after the bands formed;
#   RUN/grow-sN  the same trajectory (same seed) stopped at 6000 with the
#                averages over 2000..6000, while the bands grow: the flux
#                files of the growth window, to check the continuity
#                estimate of the flux against the engine's own flux sums.
#   RUN/ctrl-sN  a control with identical grains (fAA = fAB = fBB = 0.7),
#                6000 steps, snapshots every 50, seeds 1..3: nothing
#                segregates, so the estimator of D must give D > 0 there.
# One run at a time, at nice 19: about 30 s a seed for both on one core.
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:?usage: studies/2026-12-16-mechanism/mechanism_runs.sh RUN [SEEDS]}
seeds=${2:-"1 2 3 4 5 6 7 8"}
bin=${DRUMCA:-build/drumca}
mkdir -p "$out"
snaps=$(seq -s, 0 50 20000)
for s in $seeds; do
  if ! grep -q '"completed"' "$out/long-s$s/run.json" 2>/dev/null; then
    nice -n 19 "$bin" run --steps 20000 --sample-every 10 --snapshot-at "$snaps" \
      --average-from 15000 --seed "$s" --out "$out/long-s$s" --force >/dev/null
  fi
  if ! grep -q '"completed"' "$out/grow-s$s/run.json" 2>/dev/null; then
    nice -n 19 "$bin" run --steps 6000 --sample-every 10 --snapshot-at 2000,6000 \
      --average-from 2000 --seed "$s" --out "$out/grow-s$s" --force >/dev/null
  fi
  echo "seed $s done"
done
for s in 1 2 3; do
  if ! grep -q '"completed"' "$out/ctrl-s$s/run.json" 2>/dev/null; then
    nice -n 19 "$bin" run --faa 0.7 --fab 0.7 --fbb 0.7 --steps 6000 --sample-every 10 \
      --snapshot-at "$(seq -s, 0 50 6000)" --average-from 2000 --seed "$s" \
      --out "$out/ctrl-s$s" --force >/dev/null
  fi
  echo "control seed $s done"
done
