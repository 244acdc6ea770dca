#!/usr/bin/env bash
# reliability_test.sh BIN WORKDIR: runs that survive (docs/reliability.md):
# checkpoint + resume give the bytes of an uninterrupted run (both engines,
# the sector mode across thread counts, extension), SIGINT/SIGTERM stop with
# exit 4 and a checkpoint, a second SIGINT exits at once, kill -9 at
# several moments followed by resume, refused checkpoints (truncated, bit
# flip, wrong version, byte order, wrong parameters, garbage), refused
# resume flags, a finished run refused whatever its checkpoint, a resume's
# rate its own, lattices too large for memory, and, where this process may
# mount (root), a full disk and a read-only directory. A case that cannot
# run here prints "skip: <reason>" and passes.
set -u
BIN=$(realpath "$1")
HERE=$(dirname "$(realpath "$0")")
WORK=$2
PY=${PYTHON:-python3}
[ -z "${PYTHON:-}" ] && [ -x /usr/bin/python3 ] && PY=/usr/bin/python3
# DRUMCA_SLOW_BUILD=1 (the sanitizer build, ~10x slower): a shorter drum
# for the double-signal case, so a step still takes ~0.1 s.
LONG_NY=20000
[ "${DRUMCA_SLOW_BUILD:-0}" = 1 ] && LONG_NY=2000
rm -rf "$WORK"
mkdir -p "$WORK"
cd "$WORK" || exit 1
# shellcheck source=tests/lib.sh
. "$HERE/lib.sh"

MOUNTS=()
cleanup() {
  for m in "${MOUNTS[@]}"; do umount "$m" 2>/dev/null; done
}
trap cleanup EXIT

small=(--nx 6 --ny 24 --nz 16 --h0 5 --r 3 --steps 60 --sample-every 7
  --snapshot-at 0,33,60 --average-from 20)

# --------------------------------------------- resume equals the whole run --
"$BIN" run "${small[@]}" --out full >/dev/null 2>&1
"$BIN" run "${small[@]}" --checkpoint-every 10 --out ck >/dev/null 2>&1
[ -s ck/checkpoint.bin ] && [ -s ck/checkpoint.prev.bin ] &&
  same_outputs full ck && ok "checkpoints leave the outputs unchanged" ||
  bad "checkpointing run differs"
cp -r ck ckr
"$BIN" resume ckr --prev >ckr.out 2>err.txt
rc=$?
[ $rc -eq 0 ] && same_outputs full ckr && cmp -s ck/checkpoint.bin ckr/checkpoint.bin &&
  ok "resume from step 50 gives the same bytes (and the same final checkpoint)" ||
  bad "resume from prev (rc=$rc): $(cat err.txt)"
# The resume's rate is its own work: the attempts of its 10 steps over its
# time, in run.json and in the summary line alike.
if $PY - ckr/run.json ckr.out <<'EOF'
import json, re, sys
r = json.load(open(sys.argv[1]))
done = r["attempts_per_second"] * r["wall_seconds"]
want = r["attempts_per_step"] * (r["steps_done"] - r["resumed_from"])
said = re.search(r"\(([0-9.e+-]+) attempts/s\)", open(sys.argv[2]).read())
ok = (r["resumed_from"] == 50 and abs(done - want) <= 1e-6 * want and
      said is not None and said.group(1) == "%.3g" % r["attempts_per_second"])
if not ok:
    print("  ", done, want, said and said.group(0), r["attempts_per_second"])
sys.exit(0 if ok else 1)
EOF
then ok "a resume's attempts/s counts its own steps only (run.json and the summary)"
else bad "the rate after a resume"; fi

for engine in reference fast event; do
  "$BIN" run "${small[@]}" --engine $engine --out "e_$engine" >/dev/null 2>&1
  "$BIN" run "${small[@]}" --engine $engine --checkpoint-every 7 --out "ec_$engine" >/dev/null 2>&1
  "$BIN" resume "ec_$engine" --prev >/dev/null 2>&1
  same_outputs "e_$engine" "ec_$engine" && ok "resume, $engine engine" ||
    bad "resume, $engine engine"
done
cmp -s e_reference/timeseries.csv e_fast/timeseries.csv || bad "engines differ"

# Relax steps (slide-unit = relax, a cap some steps reach): resume gives
# the bytes of the whole run, on both engines.
relax=(--nx 6 --ny 24 --nz 16 --h0 5 --steps 40 --sample-every 3 --slide-unit relax --relax-cap 40)
for engine in reference fast event; do
  "$BIN" run "${relax[@]}" --engine $engine --out "x_$engine" >/dev/null 2>&1
  "$BIN" run "${relax[@]}" --engine $engine --checkpoint-every 13 --out "xc_$engine" >/dev/null 2>&1
  "$BIN" resume "xc_$engine" --prev >/dev/null 2>err.txt
  rc=$?
  [ $rc -eq 0 ] && same_outputs "x_$engine" "xc_$engine" && ok "relax: resume, $engine engine" ||
    bad "relax: resume, $engine engine (rc=$rc): $(cat err.txt)"
done
cmp -s x_reference/timeseries.csv x_fast/timeseries.csv && ok "relax: the engines agree" ||
  bad "relax: engines differ"

sect=(--nx 6 --ny 32 --nz 16 --h0 5 --r 3 --steps 40 --sample-every 3 --sectors 4)
"$BIN" run "${sect[@]}" --threads 2 --out sfull >/dev/null 2>&1
"$BIN" run "${sect[@]}" --threads 1 --checkpoint-every 15 --out sck >/dev/null 2>&1
"$BIN" resume sck --prev --threads 2 >/dev/null 2>&1
rc=$?
[ $rc -eq 0 ] && same_outputs sfull sck && ok "sector mode: resume on 2 threads of a 1-thread run" ||
  bad "sector mode resume across threads (rc=$rc)"

cp -r ck pristine # checkpoint.bin at step 60, checkpoint.prev.bin at 50
"$BIN" resume ck --steps 90 >/dev/null 2>err.txt
rc=$?
rows=$(($(wc -l <ck/timeseries.csv) - 1))
last=$(tail -1 ck/timeseries.csv | cut -d, -f1)
# t = 0, 7, ..., 56, 60 (the old last step), 63, ..., 84, 90: 15 rows.
[ $rc -eq 0 ] && [ "$rows" -eq 15 ] && [ "$last" = 90 ] &&
  $PY -c "import numpy as n,sys; a=n.load('ck/rho_y.npy'); sys.exit(a.shape!=(15,24))" 2>/dev/null &&
  ok "resume --steps extends a finished run" || bad "extension (rc=$rc, rows=$rows, last=$last): $(cat err.txt)"

# ----------------------------------------------------------- bad resumes --
expect_refusal() {
  local name=$1 needle=$2
  shift 2
  "$BIN" "$@" >out.txt 2>err.txt
  local rc=$?
  [ $rc -eq 2 ] && one_error_line err.txt "$needle" && ok "$name" ||
    bad "$name (rc=$rc): $(head -c 300 err.txt)"
}
cp -r ckr done
expect_refusal "resume of a finished run" "is complete" resume done
# A completed run whose checkpoint.bin is older than its end (a stop's,
# when the run had no --checkpoint-every and a resume finished it): still
# complete, refused, every file as it was.
cp -r pristine stale && cp pristine/checkpoint.prev.bin stale/checkpoint.bin
before=$(cd stale && cat $(ls | sort) | md5sum)
expect_refusal "resume of a finished run with an older checkpoint" "is complete" resume stale
expect_refusal "resume --steps N of a finished run of N steps" "is complete" resume stale --steps 60
[ "$(cd stale && cat $(ls | sort) | md5sum)" = "$before" ] &&
  ok "the refused resumes of a finished run changed nothing" ||
  bad "a refused resume of a finished run changed its files"
expect_refusal "resume changing a parameter" "--fbb cannot be given" resume done --fbb 0.5
expect_refusal "resume shortening" "only extend" resume done --steps 30
expect_refusal "resume of no checkpoint" "no checkpoint" resume full
expect_refusal "resume without a directory" "directory" resume
expect_refusal "resume with an unknown flag" "unknown option" resume done --colour red

# ------------------------------------------------- refused checkpoints --
# v: as a run stopped at step 50 (a completed one is refused whatever its
# checkpoint holds).
mk_victim() {
  rm -rf v && cp -r pristine v && cp pristine/checkpoint.prev.bin v/checkpoint.bin &&
    sed -i 's/"status":\([[:space:]]*\)"completed"/"status":\1"interrupted"/' v/run.json
}
sum_of() { (cd "$1" && cat $(ls | sort) | md5sum); }
expect_bad_ckpt() {
  local name=$1 needle=$2
  local before
  before=$(sum_of v)
  "$BIN" resume v >out.txt 2>err.txt
  local rc=$?
  [ $rc -eq 2 ] && one_error_line err.txt "$needle" && [ "$(sum_of v)" = "$before" ] &&
    ok "refused: $name" || bad "$name (rc=$rc): $(head -c 300 err.txt)"
}
size=$(stat -c %s pristine/checkpoint.prev.bin)
mk_victim && head -c $((size - 100)) pristine/checkpoint.prev.bin >v/checkpoint.bin
expect_bad_ckpt "truncated checkpoint" "truncated"
mk_victim && head -c 10 pristine/checkpoint.prev.bin >v/checkpoint.bin
expect_bad_ckpt "checkpoint cut inside its header" "truncated"
: >v/checkpoint.bin
expect_bad_ckpt "empty checkpoint" "not a drumca checkpoint"
flip() { # flip FILE OFFSET BIT
  $PY - "$@" <<'EOF'
import sys
p, off, bit = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
b = bytearray(open(p, 'rb').read()); b[off] ^= 1 << bit; open(p, 'wb').write(b)
EOF
}
for off in 100 $((size / 2)) $((size - 50)) $((size - 2)); do
  mk_victim && flip v/checkpoint.bin $off 3
  expect_bad_ckpt "bit flip at byte $off" "checksum mismatch"
done
mk_victim && flip v/checkpoint.bin 8 2
expect_bad_ckpt "wrong format version" "format version 7"
mk_victim && $PY - v/checkpoint.bin <<'EOF'
import sys
p = sys.argv[1]; b = bytearray(open(p, 'rb').read()); b[12:16] = b[12:16][::-1]; open(p, 'wb').write(b)
EOF
expect_bad_ckpt "other byte order" "other byte order"
# Wrong parameters with a valid checksum: what a hand-edited or foreign
# file looks like. lambda (offset 72) and nx (offset 24) are patched.
patch_param() { # patch_param FILE OFFSET FORMAT VALUE
  $PY - "$@" <<'EOF'
import sys, struct, zlib
p, off, fmt, val = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
b = bytearray(open(p, 'rb').read())
struct.pack_into('<' + fmt, b, off, float(val) if fmt == 'd' else int(val))
struct.pack_into('<I', b, len(b) - 4, zlib.crc32(bytes(b[:-4])) & 0xffffffff)
open(p, 'wb').write(b)
EOF
}
mk_victim && patch_param v/checkpoint.bin 72 d 0.7
expect_bad_ckpt "wrong parameter (lambda) with a valid checksum" "wrong parameters"
mk_victim && patch_param v/checkpoint.bin 24 i 7
expect_bad_ckpt "wrong parameter (nx) with a valid checksum" "checkpoint"
# Version 2 (before snapshot-every: the fixed part 8 bytes shorter, 272)
# and version 1 (before relax: 0 where version 2 holds relax-cap, at
# offset 148) checkpoints still resume, to the bytes of the whole run.
as_version_2() { # as_version_2 FILE: a version 3 file as version 2 wrote it
  $PY - "$1" <<'EOF'
import sys, struct, zlib
p = sys.argv[1]
b = bytearray(open(p, 'rb').read())
assert struct.unpack_from('<I', b, 8)[0] == 3
del b[272:280]
struct.pack_into('<I', b, 8, 2)
struct.pack_into('<Q', b, 16, len(b))
struct.pack_into('<I', b, len(b) - 4, zlib.crc32(bytes(b[:-4])) & 0xffffffff)
open(p, 'wb').write(b)
EOF
}
mk_victim && as_version_2 v/checkpoint.bin
"$BIN" resume v >/dev/null 2>err.txt
rc=$?
[ $rc -eq 0 ] && same_outputs full v && ok "a version 2 checkpoint resumes" ||
  bad "version 2 checkpoint (rc=$rc): $(cat err.txt)"
mk_victim && as_version_2 v/checkpoint.bin && patch_param v/checkpoint.bin 148 i 0 &&
  patch_param v/checkpoint.bin 8 I 1
"$BIN" resume v >/dev/null 2>err.txt
rc=$?
[ $rc -eq 0 ] && same_outputs full v && ok "a version 1 checkpoint resumes" ||
  bad "version 1 checkpoint (rc=$rc): $(cat err.txt)"
mk_victim && as_version_2 v/checkpoint.bin && patch_param v/checkpoint.bin 99 B 2 &&
  patch_param v/checkpoint.bin 148 i 0 && patch_param v/checkpoint.bin 8 I 1
expect_bad_ckpt "a version 1 checkpoint claiming relax" "version 1 with a relax setting"
head -c 4096 /dev/urandom >v/checkpoint.bin
expect_bad_ckpt "random bytes" "not a drumca checkpoint"
# A checkpoint from another run beside these outputs.
"$BIN" run --nx 6 --ny 20 --nz 16 --h0 5 --r 3 --steps 20 --checkpoint-every 10 --out other >/dev/null 2>&1
mk_victim && cp other/checkpoint.prev.bin v/checkpoint.bin
expect_bad_ckpt "a checkpoint of another run" "cannot resume from"

# ------------------------------------------------------------- signals --
sig=(--nx 10 --ny 200 --nz 40 --r 30 --steps 100000 --sample-every 5
  --snapshot-at 100,300)
# wait_rows DIR N: waits until DIR/timeseries.csv has more than N lines
# (the run is under way), at most 20 s.
wait_rows() {
  local f=$1/timeseries.csv n=$2 i
  for i in $(seq 1 400); do
    [ -f "$f" ] && [ "$(wc -l <"$f")" -gt "$n" ] && return 0
    sleep 0.05
  done
  return 1
}
for s in INT TERM; do
  rm -rf "sig_$s"
  "$BIN" run "${sig[@]}" --out "sig_$s" >out.txt 2>err.txt &
  pid=$!
  wait_rows "sig_$s" 10
  kill -$s $pid
  wait $pid
  rc=$?
  t=$(tail -1 "sig_$s/timeseries.csv" | cut -d, -f1)
  [ $rc -eq 4 ] && grep -q "stopped by SIG$s at step" err.txt &&
    grep -q '"status":[[:space:]]*"interrupted"' "sig_$s/run.json" &&
    [ -s "sig_$s/checkpoint.bin" ] &&
    ok "SIG$s: exit 4, run.json interrupted, checkpoint at step ${t:-?}" ||
    bad "SIG$s (rc=$rc): $(cat err.txt)"
done
# A stopped run, resumed (on another thread count), equals the whole run,
# its periodic snapshots (--snapshot-every, from the checkpoint) included.
short=(--nx 10 --ny 200 --nz 40 --r 30 --steps 600 --sample-every 5
  --snapshot-at 100,300 --snapshot-every 150 --checkpoint-every 50)
"$BIN" run "${short[@]}" --out sig_full >/dev/null 2>&1
rm -rf sig_a
"$BIN" run "${short[@]}" --out sig_a >/dev/null 2>err.txt &
pid=$!
wait_rows sig_a 3
kill -INT $pid
wait $pid
rc=$?
if [ $rc -eq 4 ]; then
  "$BIN" resume sig_a --threads 3 >/dev/null 2>err.txt
  rc=$?
  [ $rc -eq 0 ] && same_outputs sig_full sig_a && [ -s sig_a/sigma_450.vti ] &&
    ok "SIGINT then resume: the bytes of the whole run" ||
    bad "SIGINT then resume (rc=$rc): $(cat err.txt)"
elif [ $rc -eq 0 ]; then
  echo "skip: the run finished before SIGINT arrived"
else
  bad "SIGINT on a short run: rc=$rc"
fi

# A second SIGINT exits at once (130) and corrupts nothing: whatever
# checkpoint is left loads, and resuming it gives the whole run's bytes.
# Steps of a long drum take ~0.1 s, so the second signal, 20 ms after the
# first, lands while the first still waits for its step to end.
long=(--nx 10 --ny $LONG_NY --nz 40 --r 30 --steps 16 --sample-every 5 --checkpoint-every 3)
"$BIN" run "${long[@]}" --out long_full >/dev/null 2>&1
rm -rf sig_b
"$BIN" run "${long[@]}" --out sig_b >/dev/null 2>err.txt &
pid=$!
wait_rows sig_b 2
kill -INT $pid
sleep 0.02
kill -INT $pid
wait $pid
rc=$?
if [ $rc -eq 130 ] || [ $rc -eq 4 ]; then
  ls sig_b | grep -q '\.tmp$' && echo "  (a .tmp was left by the exit, as documented)"
  "$BIN" resume sig_b >/dev/null 2>err.txt
  rc2=$?
  [ $rc2 -eq 0 ] && same_outputs long_full sig_b &&
    ok "second SIGINT: exit $rc, then resume gives the whole run's bytes" ||
    bad "second SIGINT then resume (rc=$rc2): $(cat err.txt)"
else
  bad "second SIGINT: rc=$rc"
fi

# kill -9 at several moments (each a different point of the run: inside a
# step, a sample, a snapshot or a checkpoint write), each followed by
# resume (itself killed in turn), must end in the whole run's bytes.
rm -rf k9
"$BIN" run "${short[@]}" --out k9 >/dev/null 2>&1 &
pid=$!
kills=0
for delay in 0.13 0.29 0.41 0.07 0.23; do
  sleep $delay
  kill -9 $pid 2>/dev/null && kills=$((kills + 1))
  wait $pid 2>/dev/null
  if [ -f k9/checkpoint.bin ]; then
    "$BIN" resume k9 >/dev/null 2>>k9err.txt &
  else
    "$BIN" run "${short[@]}" --out k9 --force >/dev/null 2>>k9err.txt &
  fi
  pid=$!
done
wait $pid
rc=$?
if [ $rc -ne 0 ] && grep -q "is complete" k9err.txt; then rc=0; fi
[ $rc -eq 0 ] && same_outputs sig_full k9 &&
  ok "kill -9 $kills times, resumed each time: the whole run's bytes" ||
  bad "kill -9 and resume (rc=$rc): $(tail -3 k9err.txt)"

# ------------------------------------------------------------- memory --
rm -rf huge
"$BIN" run --nx 10 --ny 1000000000 --nz 1000 --out huge >out.txt 2>err.txt
rc=$?
[ $rc -eq 2 ] && one_error_line err.txt "GB, this machine has" && [ ! -e huge ] &&
  ok "a lattice larger than memory is refused up front: $(cut -c16- err.txt)" ||
  bad "huge lattice (rc=$rc): $(cat err.txt)"
# (Its r * nx * ny attempts a step would wrap 64 bits as well; that check
# speaks first, before any size is computed.)
"$BIN" run --nx 1073741824 --ny 1073741824 --nz 1073741824 --h0 1 --out huge >out.txt 2>err.txt
rc=$?
[ $rc -eq 2 ] && one_error_line err.txt "too large" && [ ! -e huge ] &&
  ok "a lattice whose size overflows is refused" || bad "overflowing lattice (rc=$rc): $(cat err.txt)"

# ----------------------------------------------------- disk faults --
can_mount=0
if [ "$(id -u)" -eq 0 ] && mkdir -p mnt_probe && mount -t tmpfs -o size=64k tmpfs mnt_probe 2>/dev/null; then
  umount mnt_probe
  can_mount=1
fi
if [ $can_mount -eq 0 ]; then
  echo "skip: cannot mount a tmpfs here (not root, or no mount permission): disk-full and read-only cases not run"
else
  # Full disk: the run's outputs need far more than the tmpfs holds; the
  # first checkpoint fits, later writes fail.
  mkdir -p full_fs
  # Size the tmpfs to hold the first checkpoints but not the whole run.
  mount -t tmpfs -o size=400k tmpfs full_fs && MOUNTS+=("$PWD/full_fs")
  disk=(--nx 10 --ny 200 --nz 40 --r 2 --steps 400 --sample-every 1
    --snapshot-at 40,80,120,160,200,240,280,320,360,400 --checkpoint-every 20)
  "$BIN" run "${disk[@]}" --out full_fs/r >out.txt 2>err.txt
  rc=$?
  if [ $rc -eq 1 ] && one_error_line err.txt "No space left on device" &&
    [ -s full_fs/r/checkpoint.bin ]; then
    ok "full disk: exit 1, one error line ($(cut -c16-90 err.txt)...)"
    # The last checkpoint survived intact: with room again, resume
    # finishes the run and it equals one that never ran short.
    mount -o remount,size=64m full_fs
    "$BIN" resume full_fs/r >out.txt 2>err.txt
    rc=$?
    "$BIN" run "${disk[@]}" --out disk_ref >/dev/null 2>&1
    [ $rc -eq 0 ] && same_outputs disk_ref full_fs/r &&
      ok "full disk: the last checkpoint is intact; resumed with room, the whole run's bytes" ||
      bad "resume after a full disk (rc=$rc): $(cat err.txt)"
  else
    bad "full disk (rc=$rc): $(cat err.txt); $(ls full_fs/r 2>&1 | tr '\n' ' ')"
  fi
  # A full disk during a checkpoint write: the file is bigger than what is
  # left, so only the temp file fails and the previous one is kept.
  umount full_fs
  mount -t tmpfs -o size=256k tmpfs full_fs
  big=(--nx 10 --ny 200 --nz 40 --r 2 --steps 40 --sample-every 40 --checkpoint-every 10)
  "$BIN" run "${big[@]}" --out full_fs/c >out.txt 2>err.txt
  rc=$?
  # (The previous checkpoint is named only when there is one.)
  kept=0
  grep -q "previous checkpoint is kept" err.txt && kept=1
  if [ $rc -eq 1 ] && one_error_line err.txt "cannot write checkpoint" &&
    [ ! -e full_fs/c/checkpoint.bin.tmp ] && { { [ -s full_fs/c/checkpoint.bin ] && [ $kept = 1 ]; } ||
      { [ ! -e full_fs/c/checkpoint.bin ] && [ $kept = 0 ]; }; }; then
    if [ -s full_fs/c/checkpoint.bin ]; then
      "$BIN" resume full_fs/c --prev >/dev/null 2>&1 # loads (or says complete)
      ok "full disk inside a checkpoint write: exit 1, the previous checkpoint kept, no temp file left"
    else
      ok "full disk at the first checkpoint write: exit 1, clear error, no temp file left"
    fi
  else
    bad "full disk in a checkpoint (rc=$rc): $(cat err.txt)"
  fi

  # Read-only directory (root ignores permission bits: a read-only mount).
  mkdir -p ro_fs
  mount -t tmpfs -o size=64k,ro tmpfs ro_fs && MOUNTS+=("$PWD/ro_fs")
  "$BIN" run "${small[@]}" --out ro_fs/r >out.txt 2>err.txt
  rc=$?
  [ $rc -eq 1 ] && one_error_line err.txt "Read-only file system" &&
    ok "read-only --out: exit 1, one clear error" || bad "read-only --out (rc=$rc): $(cat err.txt)"
  # A run directory that became read-only: resume says so and leaves the
  # checkpoint as it was.
  umount ro_fs
  mount -t tmpfs -o size=4m tmpfs ro_fs
  cp -r pristine ro_fs/r && cp pristine/checkpoint.prev.bin ro_fs/r/checkpoint.bin
  before=$(md5sum <ro_fs/r/checkpoint.bin)
  mount -o remount,ro ro_fs
  "$BIN" resume ro_fs/r >out.txt 2>err.txt
  rc=$?
  [ $rc -eq 1 ] && one_error_line err.txt "Read-only file system" &&
    [ "$(md5sum <ro_fs/r/checkpoint.bin)" = "$before" ] &&
    ok "resume in a read-only directory: exit 1, checkpoint intact" ||
    bad "resume read-only (rc=$rc): $(cat err.txt)"
fi

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
