#!/usr/bin/env bash
# sweep_test.sh BIN WORKDIR: `drumca sweep` (docs/sweep.md): a small fab x
# fbb x seed grid runs into one directory per job, with summary.csv,
# summary_mean.csv and phase.png; a second invocation does nothing and
# rewrites the same summary bytes; a job's outputs are those of `drumca run`
# with the same flags; a job left without a checkpoint is started again,
# only drumca's own files removed first; an interrupted sweep (SIGINT)
# resumes; after kill -9 of the sweep its jobs end (no orphan runs on) and
# the sweep resumes them to a clean sweep's bytes; a job directory in use
# by another drumca process is waited for, then reported busy; [run NAME]
# sections without a grid give no figure; in an MPI build, 2 ranks give the
# same summary, SIGUSR1 to mpirun stops a sweep to resume, and after kill
# -9 of mpirun the jobs end too; and every bad spec (a job name that is not
# one safe path component, two spellings of one value) ends in exit 2, one
# error line, nothing written.
set -u
BIN=$(realpath "$1")
HERE=$(dirname "$(realpath "$0")")
WORK=$2
# DRUMCA_SLOW_BUILD=1 (the sanitizer build, ~10x slower): shorter jobs for
# the interrupted sweep.
LONG_STEPS=6000
[ "${DRUMCA_SLOW_BUILD:-0}" = 1 ] && LONG_STEPS=1000
rm -rf "$WORK"
mkdir -p "$WORK"
cd "$WORK" || exit 1
# PLplot's font and driver loading (fontconfig, libltdl) keeps allocations
# to the end; in the sanitizer build LeakSanitizer would report them as ours.
printf 'leak:libfontconfig.so\nleak:libltdl.so\n' >lsan.supp
export LSAN_OPTIONS="suppressions=$WORK/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
# shellcheck source=tests/lib.sh
. "$HERE/lib.sh"

# expect_spec_error NAME NEEDLE SPEC_TEXT: exit 2, exactly one stderr line,
# an error containing NEEDLE, nothing on stdout, no bad_out directory.
expect_spec_error() {
  local name=$1 needle=$2
  printf '%b' "$3" >bad.ini
  "$BIN" sweep bad.ini >out.txt 2>err.txt
  local rc=$?
  if [ $rc -eq 2 ] && [ "$(wc -l <err.txt)" -eq 1 ] &&
    grep -q '^drumca: error:' err.txt && grep -qF -- "$needle" err.txt &&
    [ ! -s out.txt ] && [ ! -e bad_out ]; then
    ok "$name"
  else
    bad "$name (rc=$rc, stderr: $(head -c 300 err.txt))"
  fi
}

# ---------------------------------------------------------------- help --
"$BIN" sweep --help >out.txt 2>&1 && grep -q '\[grid\]' out.txt &&
  grep -q 'phase.png' out.txt && ok "sweep --help" || bad "sweep --help"
# The usage is printed with fputs: a printf escape would show as typed.
grep -q 'i % ranks' out.txt && ! grep -q '%%' out.txt &&
  ok "sweep --help prints no %%" || bad "sweep --help: $(grep '%' out.txt)"
"$BIN" --help | grep -q 'sweep' && ok "drumca --help lists sweep" ||
  bad "drumca --help lists sweep"
# --jobs and jobs follow the one number rule; a flag is given once.
expect_spec_error "jobs in hex" "jobs: '0x2' is not an integer" \
  '[sweep]\nout = bad_out\nny = 20\njobs = 0x2\n'
# The progress line's columns: no job shows one (issue 25).
expect_spec_error "thermo in a spec" "a sweep's jobs show no progress line" \
  '[sweep]\nout = bad_out\nny = 20\nthermo = radial\n'
printf '[sweep]\nout = bad_out\nny = 20\nsteps = 5\n' >ok.ini
for args in "--jobs| 5" "--jobs|1|--jobs|2" "--out|a|--out|b"; do
  IFS='|' read -r -a argv <<<"$args"
  "$BIN" sweep ok.ini "${argv[@]}" >out.txt 2>err.txt
  rc=$?
  [ $rc -eq 2 ] && [ "$(wc -l <err.txt)" -eq 1 ] && [ ! -e bad_out ] && [ ! -e a ] &&
    ok "sweep ${argv[*]} refused: $(cut -c16- err.txt)" || bad "sweep ${argv[*]} (rc=$rc): $(cat err.txt)"
done

# ------------------------------------------------------- a small grid --
cat >tiny.ini <<'EOF'
; two frictions x two frictions x two seeds
[sweep]
out = s1
jobs = 2
nx = 10
ny = 32
nz = 40
steps = 200
sample-every = 50

[grid]
fab = 0.3, 0.8
fbb = 0.5, 1.0   ; inline comments follow ' ;'
seed = 1, 2
EOF
"$BIN" sweep tiny.ini >out1.txt 2>err.txt
rc=$?
n_ok=0
for fab in 0.3 0.8; do
  for fbb in 0.5 1.0; do
    for seed in 1 2; do
      d="s1/fab=${fab}_fbb=${fbb}_seed=$seed"
      [ "$(status_of "$d")" = completed ] && [ -s "$d/timeseries.csv" ] &&
        n_ok=$((n_ok + 1))
    done
  done
done
[ $rc -eq 0 ] && [ $n_ok -eq 8 ] && grep -q '8 to start' out1.txt &&
  ok "8 jobs, each in its own completed run directory" ||
  bad "small grid (rc=$rc, $n_ok/8 completed): $(cat err.txt)"
[ "$(wc -l <s1/summary.csv)" -eq 9 ] &&
  head -1 s1/summary.csv | grep -q '^job,fab,fbb,seed,status,t,radial_index,axial_index,n_bands,k_star,surface_b_fraction$' &&
  [ "$(grep -c ',completed,200,' s1/summary.csv)" -eq 8 ] &&
  ok "summary.csv: a header and one row per job" ||
  bad "summary.csv: $(head -3 s1/summary.csv)"
[ "$(wc -l <s1/summary_mean.csv)" -eq 5 ] &&
  grep -q '^fab=0.3_fbb=1.0,0.3,1.0,2,2,' s1/summary_mean.csv &&
  ok "summary_mean.csv: one row per fab x fbb, two seeds each" ||
  bad "summary_mean.csv: $(cat s1/summary_mean.csv)"
# The summary's radial index is the job's last sample, to 6 digits.
want=$(tail -1 "s1/fab=0.8_fbb=0.5_seed=2/timeseries.csv" | awk -F, '{printf "%.6g", $4}')
have=$(grep '^fab=0.8_fbb=0.5_seed=2,' s1/summary.csv | cut -d, -f7)
[ -n "$want" ] && [ "$want" = "$have" ] && ok "summary.csv holds the last sample ($have)" ||
  bad "summary radial index '$have', timeseries '$want'"
[ "$(head -c 8 s1/phase.png | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] &&
  [ "$(stat -c %s s1/phase.png)" -gt 10000 ] && grep -q 'wrote s1/phase.png' out1.txt &&
  ok "phase.png is a PNG" || bad "phase.png: $(ls -l s1)"
cmp -s tiny.ini s1/sweep.ini && ok "the spec is kept as sweep.ini" || bad "sweep.ini"

# ------------------------------------------------ a second invocation --
cp s1/summary.csv summary1.csv
cp s1/summary_mean.csv mean1.csv
cp "s1/fab=0.3_fbb=0.5_seed=1/run.json" run1.json
"$BIN" sweep tiny.ini >out2.txt 2>err.txt
rc=$?
[ $rc -eq 0 ] && grep -q '8 jobs in s1: 8 done before, 0 to resume, 0 to start' out2.txt &&
  ! grep -q '\[1/' out2.txt && cmp -s run1.json "s1/fab=0.3_fbb=0.5_seed=1/run.json" &&
  ok "the second invocation runs nothing" || bad "second invocation (rc=$rc): $(cat out2.txt err.txt)"
cmp -s summary1.csv s1/summary.csv && cmp -s mean1.csv s1/summary_mean.csv &&
  ok "the same summary bytes" || bad "the summary changed"

# ------------------------------------------ the outputs of drumca run --
"$BIN" run --nx 10 --ny 32 --nz 40 --steps 200 --sample-every 50 --fab 0.8 \
  --fbb 0.5 --seed 2 --out ref >/dev/null 2>&1
same_outputs ref "s1/fab=0.8_fbb=0.5_seed=2" &&
  ok "a job's outputs are drumca run's with the same flags" ||
  bad "a job differs from drumca run"

# A job that says it stopped but left no checkpoint is started again, the
# old run's files removed first (a snapshot this run does not write, a
# leftover .tmp), and only those: drumca never deletes a file it did not
# write (notes.txt, a name close to its own).
j="s1/fab=0.8_fbb=0.5_seed=2"
sed -i 's/"completed"/"interrupted"/' "$j/run.json"
touch "$j/sigma_150.npy" "$j/sigma_150_1.vti" "$j/rho_y.npy.tmp"
echo "my notes" >"$j/notes.txt"
touch "$j/stale.npy" "$j/sigma_.npy" "$j/run.json.bak"
"$BIN" sweep tiny.ini >out3.txt 2>err.txt
rc=$?
[ $rc -eq 0 ] && grep -q 'fab=0.8_fbb=0.5_seed=2: starting it again: it stopped without a checkpoint' out3.txt &&
  grep -q '1 to start' out3.txt && [ "$(status_of "$j")" = completed ] &&
  [ ! -e "$j/sigma_150.npy" ] && [ ! -e "$j/sigma_150_1.vti" ] && [ ! -e "$j/rho_y.npy.tmp" ] &&
  cmp -s summary1.csv s1/summary.csv &&
  ok "a job without its checkpoint runs again, its old files removed" ||
  bad "restart (rc=$rc): $(cat out3.txt err.txt; ls "$j")"
[ "$(cat "$j/notes.txt" 2>/dev/null)" = "my notes" ] && [ -e "$j/stale.npy" ] &&
  [ -e "$j/sigma_.npy" ] && [ -e "$j/run.json.bak" ] &&
  ok "a stray notes.txt (and names not drumca's) survive a re-run of the job" ||
  bad "the re-run removed files drumca did not write: $(ls "$j")"
rm -f "$j/notes.txt" "$j/stale.npy" "$j/sigma_.npy" "$j/run.json.bak"
same_outputs ref "$j" && ok "the re-run job has the bytes of drumca run" ||
  bad "the re-run job differs from drumca run"

# ------------------------------------------ an interrupted sweep resumes --
cat >long.ini <<EOF
[sweep]
out = s2
jobs = 2
preset = printed
nx = 10
ny = 32
nz = 40
steps = $LONG_STEPS
sample-every = 100
[grid]
seed = 1, 2, 3
EOF
"$BIN" sweep long.ini >out4.txt 2>err.txt &
pid=$!
for i in $(seq 1 400); do
  [ -f s2/seed=1/timeseries.csv ] && [ "$(wc -l <s2/seed=1/timeseries.csv)" -gt 3 ] && break
  sleep 0.05
done
"$BIN" sweep long.ini >out.txt 2>err2.txt
rc=$?
[ $rc -eq 2 ] && grep -q 'another drumca sweep is running' err2.txt &&
  ok "a second sweep on a running sweep's directory is refused" ||
  bad "concurrent sweep (rc=$rc): $(cat err2.txt)"
kill -INT $pid
wait $pid
rc=$?
if [ $rc -eq 4 ]; then
  [ "$(status_of s2/seed=1)" = interrupted ] && [ -s s2/seed=1/checkpoint.bin ] &&
    grep -q 'stopped by SIGINT' out4.txt && [ ! -e s2/summary.csv ] &&
    ok "SIGINT: exit 4, the running jobs stopped at a checkpoint, no summary" ||
    bad "SIGINT: $(cat out4.txt err.txt)"
  "$BIN" sweep long.ini >out5.txt 2>err.txt
  rc=$?
  "$BIN" run --preset printed --nx 10 --ny 32 --nz 40 --steps $LONG_STEPS \
    --sample-every 100 --seed 1 --out ref_long >/dev/null 2>&1
  [ $rc -eq 0 ] && grep -qE '[12] to resume' out5.txt &&
    [ "$(status_of s2/seed=1)" = completed ] && [ "$(status_of s2/seed=3)" = completed ] &&
    same_outputs ref_long s2/seed=1 && [ "$(wc -l <s2/summary.csv)" -eq 4 ] &&
    grep -q 'no phase diagram' out5.txt && [ ! -e s2/phase.png ] &&
    ok "the sweep resumes: the bytes of uninterrupted runs" ||
    bad "resumed sweep (rc=$rc): $(cat out5.txt err.txt)"
elif [ $rc -eq 0 ]; then
  echo "skip: the sweep finished before SIGINT arrived"
else
  bad "SIGINT on a sweep: rc=$rc, $(cat out4.txt err.txt)"
fi

# ------------------------------------------- kill -9 of the sweep itself --
# Its jobs must not run on as orphans beside the next sweep: they get the
# runner's SIGTERM when the sweep dies, and stop at once at a checkpoint
# (status interrupted; an orphan would run on to "completed"), and the
# sweep run again resumes them to the bytes of a sweep never interrupted.
cat >kill.ini <<EOF
[sweep]
jobs = 2
nx = 10
ny = 32
nz = 40
steps = $LONG_STEPS
sample-every = 100
snapshot-at = $((LONG_STEPS / 2))
[grid]
seed = 1, 2
EOF
"$BIN" sweep kill.ini --out k_ref >/dev/null 2>&1 || bad "the clean sweep of kill.ini"
"$BIN" sweep kill.ini --out k9 >out10.txt 2>&1 &
pid=$!
for i in $(seq 1 400); do
  [ "$(cat k9/seed=1/timeseries.csv 2>/dev/null | wc -l)" -gt 3 ] &&
    [ "$(cat k9/seed=2/timeseries.csv 2>/dev/null | wc -l)" -gt 3 ] && break
  sleep 0.05
done
kids=$(pgrep -P $pid | tr '\n' ' ')
exec 3>&2 2>/dev/null # bash would say "Killed"
kill -9 $pid
wait $pid
exec 2>&3 3>&-
# running: a job of the killed sweep still alive (a zombie has no command
# line, so pgrep -f does not see one that has ended).
running() { pgrep -f -- '--out=k9/seed=' >/dev/null || pgrep -f -- 'resume k9/seed=' >/dev/null; }
for i in $(seq 1 100); do running || break; sleep 0.05; done
if [ -z "$kids" ]; then
  echo "skip: the sweep had no job running when it was killed"
elif running; then
  bad "kill -9 of the sweep: its jobs run on: $(pgrep -af -- 'k9/seed=')"
  for k in $kids; do kill -9 "$k" 2>/dev/null; done
elif [ "$(status_of k9/seed=1)" != interrupted ] || [ "$(status_of k9/seed=2)" != interrupted ]; then
  bad "kill -9 of the sweep: its jobs did not stop with it ($(status_of k9/seed=1), $(status_of k9/seed=2))"
else
  ok "kill -9 of the sweep: its jobs ($kids) stop at once, at a checkpoint"
fi
"$BIN" sweep kill.ini --out k9 >out11.txt 2>err.txt
rc=$?
[ $rc -eq 0 ] && [ "$(status_of k9/seed=1)" = completed ] && [ "$(status_of k9/seed=2)" = completed ] &&
  same_outputs k_ref/seed=1 k9/seed=1 && same_outputs k_ref/seed=2 k9/seed=2 &&
  cmp -s k_ref/summary.csv k9/summary.csv &&
  ok "the sweep after kill -9 resumes its jobs to the bytes of a clean sweep ($(grep -o '[0-9]* to resume' out11.txt))" ||
  bad "the sweep after kill -9 (rc=$rc): $(cat out11.txt err.txt)"

# A job directory another drumca process holds (drumca_rundir_lock) is waited for,
# then, if it stays held, reported busy: not run, exit 1, nothing removed.
cat >busy.ini <<'EOF'
[sweep]
nx = 6
ny = 12
nz = 16
h0 = 5
r = 2
steps = 20
sample-every = 5
[grid]
seed = 1, 2
EOF
"$BIN" sweep busy.ini --out kb >/dev/null 2>&1 || bad "the sweep of busy.ini"
if ! command -v flock >/dev/null; then
  echo "skip: no flock(1) (util-linux): busy job directories are not tested"
else
# hold SECONDS DIR: holds DIR's lock (as a run does) in the background.
hold() {
  rm -f held
  flock -x "$2/.drumca.lock" -c "touch held; sleep $1" &
  for i in $(seq 1 100); do [ -e held ] && break; sleep 0.02; done
}
rm kb/seed=1/run.json
echo "my notes" >kb/seed=1/notes.txt
hold 4 kb/seed=1
holder=$!
DRUMCA_SWEEP_LOCK_WAIT=0.5 "$BIN" sweep busy.ini --out kb >out12.txt 2>err.txt
rc=$?
kill $holder 2>/dev/null
wait $holder 2>/dev/null
[ $rc -eq 1 ] && grep -q 'seed=1: busy: kb/seed=1 is in use by another drumca process' out12.txt &&
  grep -q '1 busy' out12.txt && grep -q '^seed=1,1,not-run,' kb/summary.csv &&
  [ -s kb/seed=1/rho_y.npy ] && [ -s kb/seed=1/notes.txt ] &&
  ok "a job whose directory stays in use is reported busy: not run, exit 1" ||
  bad "busy job (rc=$rc): $(cat out12.txt err.txt; cat kb/summary.csv)"
hold 1 kb/seed=1
holder=$!
"$BIN" sweep busy.ini --out kb >out13.txt 2>err.txt
rc=$?
wait $holder 2>/dev/null
[ $rc -eq 0 ] && grep -q 'seed=1: kb/seed=1 is in use by another drumca process; waiting' out13.txt &&
  [ "$(status_of kb/seed=1)" = completed ] && [ -s kb/seed=1/notes.txt ] &&
  ok "a job whose directory is in use for a moment is waited for, then run" ||
  bad "waiting for a busy job (rc=$rc): $(cat out13.txt err.txt)"
fi

# ----------------------------------------- [run NAME] sections, flags --
cat >runs.ini <<'EOF'
[sweep]
nx = 6
ny = 12
nz = 16
h0 = 5
r = 2
steps = 20
sample-every = 5
[run default]
[run literal reading]
preset = literal
EOF
"$BIN" sweep runs.ini --out s3 --jobs 1 >out6.txt 2>err.txt
rc=$?
[ $rc -eq 0 ] && [ "$(status_of s3/default)" = completed ] &&
  grep -q '"friction-side":[[:space:]]*"uphill"' s3/literal-reading/run.json &&
  head -1 s3/summary.csv | grep -q '^job,run,seed,status,' &&
  grep -q '(1 at a time)' out6.txt && grep -q 'no phase diagram' out6.txt &&
  [ ! -e s3/phase.png ] && ok "[run NAME] sections, --out, --jobs" ||
  bad "runs (rc=$rc): $(cat out6.txt err.txt)"
mkdir -p notasweep && touch notasweep/precious
"$BIN" sweep runs.ini --out notasweep >out.txt 2>err.txt
rc=$?
[ $rc -eq 2 ] && grep -q 'not a sweep' err.txt && [ "$(ls notasweep)" = precious ] &&
  ok "a non-empty directory that is not a sweep's is refused" ||
  bad "foreign directory (rc=$rc): $(cat err.txt)"
"$BIN" sweep runs.ini --jobs 0 >out.txt 2>err.txt
[ $? -eq 2 ] && grep -q -- '--jobs' err.txt && ok "--jobs 0 is refused" || bad "--jobs 0"

# ------------------------------------------------------------ MPI ranks --
# In an MPI build (DRUMCA_MPIRUN set by CMake): the jobs shared out over 2
# ranks give the one-process summary bytes, and SIGUSR1 to mpirun (which
# passes it on to the ranks) stops the sweep to resume later.
if [ -n "${DRUMCA_MPIRUN:-}" ]; then
  MPIRUN=("$DRUMCA_MPIRUN" --oversubscribe)
  [ "$(id -u)" -eq 0 ] && MPIRUN+=(--allow-run-as-root)
  timeout 120 "${MPIRUN[@]}" -n 2 "$BIN" sweep tiny.ini --out s4 --jobs 1 >out7.txt 2>err.txt
  rc=$?
  [ $rc -eq 0 ] && grep -q 'sweep\[rank 1\]: 4 jobs in s4' out7.txt &&
    cmp -s s1/summary.csv s4/summary.csv && cmp -s s1/summary_mean.csv s4/summary_mean.csv &&
    same_outputs "s1/fab=0.3_fbb=1.0_seed=2" "s4/fab=0.3_fbb=1.0_seed=2" &&
    [ -s s4/phase.png ] && ok "2 MPI ranks: the jobs shared out, the same summary" ||
    bad "2 MPI ranks (rc=$rc): $(cat out7.txt err.txt | head -20)"
  sed 's/^out = s2/out = s5/' long.ini >long5.ini
  timeout 300 "${MPIRUN[@]}" -n 2 "$BIN" sweep long5.ini --jobs 1 >out8.txt 2>err.txt &
  pid=$!
  for i in $(seq 1 400); do
    [ -f s5/seed=2/timeseries.csv ] && [ "$(wc -l <s5/seed=2/timeseries.csv)" -gt 3 ] && break
    sleep 0.05
  done
  kill -USR1 "$(pgrep -P $pid -x "$(basename "$DRUMCA_MPIRUN")" || echo $pid)"
  wait $pid
  rc=$?
  if [ $rc -eq 4 ]; then
    timeout 300 "${MPIRUN[@]}" -n 2 "$BIN" sweep long5.ini --jobs 1 >out9.txt 2>err.txt
    rc=$?
    [ $rc -eq 0 ] && grep -q 'to resume' out9.txt && [ -e s2/summary.csv ] &&
      same_outputs s2/seed=2 s5/seed=2 && cmp -s s2/summary.csv s5/summary.csv &&
      ok "SIGUSR1 to mpirun stops the sweep; it resumes to the same bytes" ||
      bad "MPI resume (rc=$rc): $(cat out9.txt err.txt | head -20)"
  elif [ $rc -eq 0 ]; then
    echo "skip: the MPI sweep finished before SIGUSR1 arrived"
  else
    bad "SIGUSR1 to mpirun: rc=$rc, $(cat out8.txt err.txt | head -20)"
  fi
  # kill -9 of mpirun: the ranks die, and so must their jobs, at once and
  # each with one SIGTERM (status interrupted: a checkpoint; an orphan would
  # run on to "completed", and a second SIGTERM, which a rank's dying
  # threads can send, would end it without one, "running"); the sweep run
  # again resumes them to the bytes of the sweep never stopped (s2).
  sed 's/^out = s2/out = s6/' long.ini >long6.ini
  timeout 300 "${MPIRUN[@]}" -n 2 "$BIN" sweep long6.ini --jobs 1 >out14.txt 2>err.txt &
  pid=$!
  for i in $(seq 1 400); do
    [ "$(cat s6/seed=1/timeseries.csv 2>/dev/null | wc -l)" -gt 3 ] &&
      [ "$(cat s6/seed=2/timeseries.csv 2>/dev/null | wc -l)" -gt 3 ] && break
    sleep 0.05
  done
  exec 3>&2 2>/dev/null # bash would say "Killed"
  kill -9 "$(pgrep -P $pid -x "$(basename "$DRUMCA_MPIRUN")" || echo $pid)"
  wait $pid
  exec 2>&3 3>&-
  running6() { pgrep -f -- '--out=s6/seed=' >/dev/null || pgrep -f -- 'resume s6/seed=' >/dev/null; }
  for i in $(seq 1 100); do running6 || break; sleep 0.05; done
  if running6; then
    bad "kill -9 of mpirun: the sweep's jobs run on: $(pgrep -af -- 's6/seed=')"
    for k in $(pgrep -f -- 's6/seed='); do kill -9 "$k" 2>/dev/null; done
  elif [ "$(status_of s6/seed=1)" != interrupted ] || [ "$(status_of s6/seed=2)" != interrupted ]; then
    bad "kill -9 of mpirun: the jobs did not stop at once at a checkpoint ($(status_of s6/seed=1), $(status_of s6/seed=2))"
  else
    ok "kill -9 of mpirun: the sweep's jobs end, each at a checkpoint"
  fi
  timeout 300 "${MPIRUN[@]}" -n 2 "$BIN" sweep long6.ini --jobs 1 >out15.txt 2>err.txt
  rc=$?
  [ $rc -eq 0 ] && same_outputs s2/seed=1 s6/seed=1 && same_outputs s2/seed=2 s6/seed=2 &&
    same_outputs s2/seed=3 s6/seed=3 && cmp -s s2/summary.csv s6/summary.csv &&
    ok "the MPI sweep after kill -9 of mpirun resumes to the same bytes" ||
    bad "MPI sweep after kill -9 (rc=$rc): $(cat out15.txt err.txt | head -20)"
else
  echo "skip: not an MPI build (no DRUMCA_MPIRUN): the sweep over ranks is not tested"
fi

# ---------------------------------------------------------- bad specs --
base='[sweep]\nout = bad_out\nnx = 10\n'
expect_spec_error "unknown key, with file and line" "bad.ini:5: unknown setting 'colour'" \
  "$base[grid]\ncolour = red\n"
expect_spec_error "bad value, with file and line" "bad.ini:5: fab: 'abc' is not a finite number" \
  "$base[grid]\nfab = 0.1, abc\n"
expect_spec_error "empty grid" "nothing to sweep" "$base[grid]\n"
expect_spec_error "empty list item" "bad.ini:4: fab: an empty value" "[sweep]\nout = bad_out\n[grid]\nfab = 0.1,,0.3\n"
expect_spec_error "a value listed twice" "listed twice" "$base[grid]\nseed = 1, 1\n"
expect_spec_error "a job that does not validate" "job 'h0=11': h0 = 11 is larger than nz = 10" \
  "[sweep]\nout = bad_out\nnz = 10\n[grid]\nh0 = 5, 11\n"
expect_spec_error "unknown section" "bad.ini:4: unknown section [bogus]" "$base[bogus]\nx = 1\n"
expect_spec_error "out in a job's section" "bad.ini:5: out:" "$base[run a]\nout = elsewhere\n"
expect_spec_error "not an INI line" "bad.ini:5: not a 'name = value' line" "$base[grid]\nthis is wrong\n"
expect_spec_error "a key before any section" "bad.ini:1: 'nx' comes before any section" "nx = 10\n"
expect_spec_error "two spellings of one value" "bad.ini:5: fab: 0.1 and 0.10 are the same value" \
  "$base[grid]\nfab = 0.1, 0.10\n"
expect_spec_error "two spellings of one value, on a continued line" "bad.ini:6: seed: 7 and 007 are the same value" \
  "$base[grid]\nseed = 7\n  007\n"
expect_spec_error "a run named ." "bad.ini:4: [run .] cannot name a job directory" "$base[run .]\n"
expect_spec_error "a run named like the sweep's own file" "bad.ini:4: [run sweep.lock] cannot name a job directory" \
  "$base[run sweep.lock]\n"
# [run ..] named the folder above the sweep's: its cleanup removed the
# user's files there.
mkdir -p up/d && echo precious >up/d/thesis.txt
printf '[sweep]\nny=20\nsteps=20\n[run ..]\n' >up/d/spec.ini
(cd up/d && "$BIN" sweep spec.ini --out sub >../out.txt 2>../err.txt)
rc=$?
[ $rc -eq 2 ] && [ "$(wc -l <up/err.txt)" -eq 1 ] &&
  grep -q "^drumca: error: spec.ini:4: \[run ..\] cannot name a job directory" up/err.txt &&
  [ "$(cat up/d/thesis.txt)" = precious ] && [ -s up/d/spec.ini ] && [ ! -e up/d/sub ] &&
  ok "[run ..] is refused: exit 2, the file and line, nothing touched" ||
  bad "[run ..] (rc=$rc): $(cat up/err.txt; ls up/d)"
"$BIN" sweep nope.ini >out.txt 2>err.txt
rc=$?
[ $rc -eq 2 ] && [ "$(wc -l <err.txt)" -eq 1 ] && grep -q "cannot read sweep spec 'nope.ini'" err.txt &&
  ok "a missing spec file: exit 2" || bad "missing spec (rc=$rc): $(cat err.txt)"
"$BIN" sweep >out.txt 2>err.txt
[ $? -eq 2 ] && grep -q 'needs a SPEC_FILE' err.txt && ok "no spec file given" || bad "no spec"

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
