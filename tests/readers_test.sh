#!/usr/bin/env bash
# readers_test.sh BIN WORKDIR: no reader blocks, no figure reported written
# that is not whole (docs/reliability.md). A FIFO (or a directory, a
# device) in place of a run's file is refused at once, with one line, by
# `plot`, `criteria`, a sweep's summary, `reproduce --report-only`, and in
# place of a --config file or a sweep spec; every such command runs under
# `timeout`, so that a reader that blocks fails instead of hanging. A figure
# that cannot be written whole (a full disk, as root on a small tmpfs) is an
# exit 1 naming it, the old figure kept, no temp file left, for `plot` and a
# sweep's phase.png; a figures/NAME.png.tmp link to a file outside is
# removed, never written through. (The Python module's loaders on a FIFO:
# python/tests/test_drumca.py.) A case that cannot run here prints "skip:
# <reason>" and passes.
set -u
BIN=$(realpath "$1")
WORK=$2
# shellcheck source=tests/lib.sh
. "$(dirname "$(realpath "$0")")/lib.sh"
rm -rf "$WORK"
mkdir -p "$WORK"
cd "$WORK" || exit 1
# PLplot's font and driver loading keeps allocations to the end (see
# plot_test.sh).
printf 'leak:libfontconfig.so\nleak:libltdl.so\n' >lsan.supp
export LSAN_OPTIONS="suppressions=$WORK/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"

MOUNTS=()
cleanup() {
  for m in "${MOUNTS[@]}"; do umount "$m" 2>/dev/null; done
}
trap cleanup EXIT

# refused NAME NEEDLE CMD...: CMD ends within 20 s (124: it blocked) with
# exit 2 and one error line holding NEEDLE.
refused() {
  local name=$1 needle=$2
  shift 2
  timeout 20 "$@" >out.txt 2>err.txt </dev/null
  local rc=$?
  [ $rc -eq 2 ] && one_error_line err.txt "$needle" && ok "$name" ||
    bad "$name (rc=$rc$([ $rc -eq 124 ] && echo ': it blocked'), stderr: $(head -c 300 err.txt))"
}

"$BIN" run --nx 6 --ny 24 --nz 16 --h0 5 --steps 60 --sample-every 10 \
  --snapshot-at 0,60 --out run --quiet >/dev/null 2>&1 || bad "the run"

# ------------------------------------------- no reader blocks on a FIFO --
for name in run.json timeseries.csv rho_y.npy profile_h.csv sigma_60.npy; do
  rm -rf f && cp -r run f && rm f/$name && mkfifo f/$name
  refused "plot: a FIFO as $name refused at once" "f/$name is not a regular file (a FIFO)" \
    "$BIN" plot f --out figs
  refused "criteria: a FIFO as $name refused at once" "f/$name is not a regular file (a FIFO)" \
    "$BIN" criteria f
done
rm -rf f && cp -r run f && rm f/timeseries.csv && mkdir f/timeseries.csv
refused "criteria: a directory as timeseries.csv refused" "is not a regular file (a directory)" \
  "$BIN" criteria f
# A device reads forever: a link to /dev/zero (followed for reading) is
# refused before the first byte (the limit stops a regression's memory;
# AddressSanitizer's shadow memory needs more, so none for it).
vlimit=4000000
ldd "$BIN" 2>/dev/null | grep -q libasan && vlimit=unlimited
rm -rf f && cp -r run f && rm f/timeseries.csv && ln -s /dev/zero f/timeseries.csv
refused "plot: timeseries.csv a link to /dev/zero refused" "is not a regular file (a character device)" \
  bash -c 'ulimit -v "$1"; exec "$0" plot f --out figs' "$BIN" "$vlimit"

mkfifo cfg.ini
refused "--config FIFO refused at once" "config file 'cfg.ini' is not a regular file (a FIFO)" \
  "$BIN" run --config cfg.ini --out cfg_out --steps 10
mkfifo spec.ini
refused "a sweep spec that is a FIFO refused at once" "sweep spec 'spec.ini' is not a regular file (a FIFO)" \
  "$BIN" sweep spec.ini

# A sweep's summary, run again over a job whose timeseries.csv is a FIFO
# (while it holds sweep.lock): the job's row is not measured, the rest is.
cat >sw.ini <<'EOF'
[sweep]
out = sw
jobs = 2
nx = 6
ny = 24
nz = 16
h0 = 5
steps = 40
sample-every = 20

[grid]
fab = 0.3, 0.8
fbb = 0.5, 1.0
EOF
"$BIN" sweep sw.ini >/dev/null 2>&1 || bad "the sweep"
rm "sw/fab=0.3_fbb=0.5/timeseries.csv" && mkfifo "sw/fab=0.3_fbb=0.5/timeseries.csv"
timeout 20 "$BIN" sweep sw.ini >out.txt 2>err.txt </dev/null
rc=$?
[ $rc -eq 0 ] && grep -q '^fab=0.3_fbb=0.5,.*,nan,nan' sw/summary.csv &&
  grep -q '^fab=0.8_fbb=1.0,0.8,1.0,1,completed,40,' sw/summary.csv &&
  ok "sweep summary: a job's timeseries.csv a FIFO, not measured, not waited on" ||
  bad "sweep summary over a FIFO (rc=$rc$([ $rc -eq 124 ] && echo ': it blocked')): $(cat err.txt)"

# The check whether a job's directory is in use opens its lock file: a
# FIFO there is not waited on.
rm "sw/fab=0.3_fbb=0.5/timeseries.csv" && cp "sw/fab=0.3_fbb=1.0/timeseries.csv" "sw/fab=0.3_fbb=0.5/"
rm -f "sw/fab=0.8_fbb=0.5/.drumca.lock" && mkfifo "sw/fab=0.8_fbb=0.5/.drumca.lock"
timeout 20 "$BIN" sweep sw.ini >out.txt 2>err.txt </dev/null
rc=$?
[ $rc -ne 124 ] && grep -q '^fab=0.8_fbb=1.0,0.8,1.0,1,completed,40,' sw/summary.csv &&
  ok "sweep: a job's .drumca.lock a FIFO, not waited on (exit $rc)" ||
  bad "sweep over a FIFO lock (rc=$rc$([ $rc -eq 124 ] && echo ': it blocked')): $(cat err.txt)"
rm "sw/fab=0.8_fbb=0.5/.drumca.lock"

# reproduce --report-only measures what its directory holds: one run with
# a FIFO is reported, not waited on.
mkdir -p rep/fig1 && cp -r run rep/fig1/s1
rm rep/fig1/s1/timeseries.csv && mkfifo rep/fig1/s1/timeseries.csv
timeout 60 "$BIN" reproduce --tiny --seeds 1 --out rep --report-only >out.txt 2>err.txt </dev/null
rc=$?
[ $rc -ne 124 ] && grep -q "rep/fig1/s1/timeseries.csv is not a regular file (a FIFO)" rep/logs/fig1_s1.log &&
  [ -s rep/report.md ] &&
  ok "reproduce --report-only: a FIFO in a run reported (exit $rc), not waited on" ||
  bad "reproduce --report-only over a FIFO (rc=$rc$([ $rc -eq 124 ] && echo ': it blocked')): $(cat err.txt)"
mkdir -p rl && mkfifo rl/.drumca.lock
timeout 60 "$BIN" reproduce --tiny --seeds 1 --out rl --report-only >out.txt 2>err.txt </dev/null
rc=$?
[ $rc -ne 124 ] && ok "reproduce: a FIFO as --out's .drumca.lock not waited on (exit $rc)" ||
  bad "reproduce with a FIFO lock: it blocked"

# -------------------------------- a figure's temp file is drumca's own --
mkdir -p lnk/figs && echo "my thesis" >victim.txt && cp victim.txt victim_was.txt
ln -s "$PWD/victim.txt" lnk/figs/bands.png.tmp
"$BIN" plot run --only bands --out lnk/figs >out.txt 2>err.txt
rc=$?
[ $rc -eq 0 ] && cmp -s victim.txt victim_was.txt && [ ! -L lnk/figs/bands.png ] &&
  [ -f lnk/figs/bands.png ] && [ ! -e lnk/figs/bands.png.tmp ] &&
  ok "a figures/bands.png.tmp link: removed, the file outside unchanged" ||
  bad "a temp-file link (rc=$rc, victim: $(head -c 40 victim.txt | tr -cd '[:print:]'), $(ls -l lnk/figs | tr '\n' ' '))"

# --------------------------------- no figure reported that is not whole --
# A write of the figure failing after the first (strace): what PLplot
# cannot report is seen; exit 1, the old figure kept, no temp file.
if ! command -v strace >/dev/null 2>&1; then
  echo "skip: no strace: the injected ENOSPC at a figure's writes not run"
else
  mkdir -p inj
  "$BIN" plot run --only spacetime --out inj >/dev/null 2>&1
  cp inj/spacetime.png inj_old.png
  # LeakSanitizer cannot run under ptrace: off for the traced process.
  ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" strace -f -qq -o /dev/null \
    -P "$PWD/inj/spacetime.png.tmp" -e trace=write -e inject=write:error=ENOSPC:when=2+ \
    "$BIN" plot run --only spacetime --out inj >out.txt 2>err.txt
  rc=$?
  [ $rc -eq 1 ] && one_error_line err.txt "cannot write inj/spacetime.png.tmp: No space left on device" &&
    cmp -s inj_old.png inj/spacetime.png && [ ! -e inj/spacetime.png.tmp ] &&
    ok "ENOSPC at a figure's second write: exit 1 naming it, the old one kept, no temp file" ||
    bad "ENOSPC at a figure's writes (rc=$rc): $(cat out.txt err.txt)"
fi

can_mount=0
if [ "$(id -u)" -eq 0 ] && mkdir -p mnt_probe && mount -t tmpfs -o size=64k tmpfs mnt_probe 2>/dev/null; then
  umount mnt_probe
  can_mount=1
fi
if [ $can_mount -eq 0 ]; then
  echo "skip: cannot mount a tmpfs here (not root, or no mount permission): the full-disk figures not run"
else
  # fill DIR: leaves 16 KiB free, less than any figure needs.
  fill() {
    dd if=/dev/zero of="$1/filler" bs=4k 2>/dev/null
    truncate -s -16k "$1/filler"
  }
  mkdir -p full
  mount -t tmpfs -o size=1m tmpfs full && MOUNTS+=("$PWD/full")
  "$BIN" plot run --only spacetime --out full/figs >/dev/null 2>&1
  cp full/figs/spacetime.png spacetime_old.png
  fill full
  "$BIN" plot run --only spacetime --out full/figs >out.txt 2>err.txt
  rc=$?
  [ $rc -eq 1 ] && one_error_line err.txt "full/figs/spacetime.png.tmp" &&
    cmp -s spacetime_old.png full/figs/spacetime.png && [ ! -e full/figs/spacetime.png.tmp ] &&
    ! grep -q figure out.txt &&
    ok "plot on a full disk: exit 1 naming the figure, the old one kept, no temp file" ||
    bad "plot on a full disk (rc=$rc, $(stat -c %s full/figs/spacetime.png) bytes): $(cat out.txt err.txt)"
  umount full
  mount -t tmpfs -o size=2m tmpfs full
  cp -r sw full/sw && rm -f "full/sw/fab=0.3_fbb=0.5/timeseries.csv" &&
    cp sw/fab=0.3_fbb=1.0/timeseries.csv "full/sw/fab=0.3_fbb=0.5/timeseries.csv"
  sed 's/^out = sw$/out = full\/sw/' sw.ini >full_sw.ini
  "$BIN" sweep full_sw.ini >/dev/null 2>&1
  cp full/sw/phase.png phase_old.png
  fill full
  "$BIN" sweep full_sw.ini >out.txt 2>err.txt
  rc=$?
  [ $rc -eq 1 ] && grep -q "full/sw/phase.png.tmp" err.txt && cmp -s phase_old.png full/sw/phase.png &&
    [ ! -e full/sw/phase.png.tmp ] && ! grep -q 'wrote full/sw/phase.png' out.txt &&
    ok "a sweep's phase.png on a full disk: exit 1 naming it, the old one kept, no temp file" ||
    bad "phase.png on a full disk (rc=$rc, $(stat -c %s full/sw/phase.png) bytes): $(cat err.txt)"
fi

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
