#!/usr/bin/env bash
# time_unit_study.sh [DIR]: the time-unit study of docs/interpretation.md.
# "The above three procedures are applied r times" leaves open how much
# sliding one rotation carries; this runs the paper's drum (10 x 200 x 40,
# the default reading) at r = 30, 60, 100, 200, 300 and with the
# relax-to-rest cycle (--slide-unit relax), SEEDS seeds each (default 8),
# 10^4 steps, then prints the table of studies/2026-12-16-time-unit/time_unit_table.py.
# JOBS runs in parallel (default 1, so that it can run beside other work);
# runs already completed are kept. About 25 minutes of one core for the
# five r values at 8 seeds.
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-/tmp/drumca-time-unit}
bin=${DRUMCA:-build/drumca}
seeds=${SEEDS:-8}
settings=${SETTINGS:-"r30 r60 r100 r200 r300 relax"}
mkdir -p "$out"
jobs=()
for setting in $settings; do
  case $setting in
    relax) flags="--slide-unit relax" ;;
    r*) flags="--r ${setting#r}" ;;
    *) echo "time_unit_study.sh: unknown setting '$setting'" >&2; exit 2 ;;
  esac
  for seed in $(seq 1 "$seeds"); do
    name="$setting-s$seed"
    [ -f "$out/$name/run.json" ] && grep -q '"status":.*"completed"' "$out/$name/run.json" && continue
    jobs+=("$bin run $flags --seed $seed --steps 10000 --sample-every 50 --snapshot-at 10000 --out $out/$name --force")
  done
done
if [ ${#jobs[@]} -gt 0 ]; then
  printf '%s\n' "${jobs[@]}" | xargs -P "${JOBS:-1}" -I{} sh -c '{} >/dev/null 2>&1 || true'
fi
/usr/bin/python3 studies/2026-12-16-time-unit/time_unit_table.py "$out" "$bin"
