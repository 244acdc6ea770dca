#!/bin/sh
# sector-study.sh: does the sector mode (--sectors K) reproduce the statistics
# of serial random-sequential updating? Runs the paper's drum (10 x 200 x 40,
# the paper's frictions, the fill of the reading) for 3000 steps, 8 seeds,
# serially and with --sectors 8 and --sectors 20 (--threads 2), then prints
# mean +- standard deviation over the seeds of each observable and the
# difference from serial (studies/2026-12-12-sector-statistics/sector_stats.py). A second part repeats the
# first 100 steps with many more seeds (the early radial segregation, where 8
# seeds resolve least). See docs/sectors.md for the reading.
#
#   studies/2026-12-12-sector-statistics/sector-study.sh [DIR]      (default /tmp/sector-study)
#
# Environment: DRUMCA (the program; default build-sectors/drumca, else
# build/drumca), READING (the reading of the paper, flags added to every run;
# default "--preset default", drumca's default reading; docs/sectors.md also
# measures "--preset literal"), SEEDS (default "1 2 3 4 5 6 7 8";
# docs/sectors.md uses "$(seq 1 64)"), STEPS
# (default 3000; the tables read the samples t = 1000 and 3000), EARLY_SEEDS
# (the 100-step part; default 101 .. 300, "" skips it), PYTHON (default
# /usr/bin/python3, which must have numpy),
# OMP_WAIT_POLICY (default passive: spinning OpenMP threads slow the sector
# mode many times over on a busy machine; the results do not depend on it).
set -eu

here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$(dirname "$here")")
dir=${1:-/tmp/sector-study}
seeds=$(echo ${SEEDS:-1 2 3 4 5 6 7 8})  # one line, whatever the separators
steps=${STEPS:-3000}
early_seeds=$(echo ${EARLY_SEEDS-$(seq 101 300)})
python=${PYTHON:-/usr/bin/python3}
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
if [ -z "${DRUMCA:-}" ]; then
  if [ -x "$root/build-sectors/drumca" ]; then
    DRUMCA=$root/build-sectors/drumca
  else
    DRUMCA=$root/build/drumca
  fi
fi
[ -x "$DRUMCA" ] || { echo "sector-study: no program at $DRUMCA (set DRUMCA)" >&2; exit 2; }
program=$DRUMCA

# The reading studied: drumca's default unless READING says otherwise
# (docs/sectors.md gives both).
reading=${READING:---preset default}
common="--steps $steps --sample-every 50 $reading"
mkdir -p "$dir"
# Every run uses one copy of the program, so that a rebuild during the study
# (minutes to an hour) neither stops it nor mixes two programs in it.
cp "$program" "$dir/drumca"
DRUMCA=$dir/drumca

run() { # run NAME SEED FLAGS...
  name=$1 seed=$2
  shift 2
  "$DRUMCA" run $common --seed "$seed" "$@" --out "$dir/$name/seed$seed" \
    --force 2>>"$dir/log.txt" >/dev/null
}

# A 100-step run is exactly the first 100 steps of the long one with the
# same seed (sampling draws no random numbers).
run_early() { # run_early NAME SEED FLAGS...
  name=$1 seed=$2
  shift 2
  "$DRUMCA" run --steps 100 --sample-every 50 $reading --seed "$seed" "$@" \
    --out "$dir/early/$name/seed$seed" --force 2>>"$dir/log.txt" >/dev/null
}

: >"$dir/log.txt"
for seed in $seeds; do
  run serial "$seed"
  run k8 "$seed" --sectors 8 --threads 2
  run k20 "$seed" --sectors 20 --threads 2
  echo "seed $seed done" >&2
done
for seed in $early_seeds; do
  run_early serial "$seed"
  run_early k8 "$seed" --sectors 8 --threads 2
  run_early k20 "$seed" --sectors 20 --threads 2
done

# The thread count must not change a byte of the result: seed 1, K = 8, on
# one thread against the two-thread run above.
first=$(echo $seeds | cut -d' ' -f1)
"$DRUMCA" run $common --seed "$first" --sectors 8 --threads 1 \
  --out "$dir/k8-threads1" --force 2>>"$dir/log.txt" >/dev/null
same=yes
for f in timeseries.csv profile_h.csv rho_y.npy h_xy.npy rho_xy.npy \
         grad_h.npy flux_a.npy flux_b.npy; do
  cmp -s "$dir/k8/seed$first/$f" "$dir/k8-threads1/$f" || same="NO ($f differs)"
done

{
  echo "command: READING=\"$reading\" studies/2026-12-12-sector-statistics/sector-study.sh $dir   (program: $program)"
  echo "each run: drumca run $common --seed S [--sectors K --threads 2]"
  echo "seeds: $seeds"
  echo "sectors 8, seed $first: --threads 1 and --threads 2 byte-identical: $same"
  echo
  "$python" "$here/sector_stats.py" "$dir" serial k8 k20
  if [ -n "$early_seeds" ]; then
    echo
    echo "early part: drumca run --steps 100 --sample-every 50 $reading --seed S" \
      "[--sectors K --threads 2], seeds $(echo $early_seeds | cut -d' ' -f1)" \
      ".. $(echo $early_seeds | awk '{print $NF}')"
    "$python" "$here/sector_stats.py" --early "$dir/early" serial k8 k20
  fi
} | tee "$dir/table.txt"
