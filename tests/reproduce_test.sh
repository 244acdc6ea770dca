#!/usr/bin/env bash
# reproduce_test.sh BIN WORKDIR: `drumca reproduce` in its smallest mode
# (the hidden --tiny: ny = 64 for 300 steps, Fig. 5 at ny = 512 for 400
# steps) with 2 seeds, 2 runs at a time (some tens of seconds on 2 cores):
# it exits 0, prints one progress line per run, lays the runs out as
# <scenario>/s<seed>/, writes report.md and report.html with exactly one
# verdict line per claim 1..7 (each one of the five verdicts of
# docs/criteria.md, with "k of 2 seeds"), values as "mean ± s.e." and the
# claim 6 wavelength fits, every image the HTML links exists as a PNG
# under WORKDIR, every run has its criteria JSON (parsed by python3 when it
# is there); --report-only measures the same directory again to the same
# verdicts; `drumca criteria` prints a table and valid JSON for a run, says
# "not measurable" for C6 on a run too short for it, and refuses a non-run
# directory; `drumca reproduce` refuses a bad flag, bad --seeds and
# --jobs x --threads beyond the processors, a non-empty --out that is not
# a reproduce's (or of other settings) without --force. A second reproduce
# into a busy --out is refused, changing nothing; a reproduce stopped by
# SIGUSR1, or killed with -9 with its children, continues when run again
# (finished runs untouched, stopped ones resumed) to the uninterrupted
# report but for the wall times. With --matrix (the readings matrix of
# criteria version 2) the report has the matrix of claim x reading verdicts,
# the score and a winner; a continued matrix keeps every run, and a matrix
# directory continued without --matrix is refused; --preset printed gives
# P's per-claim sections instead of the default reading's, on the same
# runs (--report-only, or continued). Nothing asserts that a claim is reproduced at these sizes: only
# that every value was measured (the physics of the fab > fbb run, which
# depends on the reading, is pinned in tests/test_sim.c).
set -u
BIN=$1
WORK=$2
rm -rf "$WORK"
mkdir -p "$WORK"
cd "$WORK" || exit 1
pass=0
fail=0
ok() { pass=$((pass + 1)); echo "ok: $1"; }
bad() { fail=$((fail + 1)); echo "FAIL: $1"; }

# PLplot's fontconfig and libltdl leak at exit (see plot_test.sh).
printf 'leak:libfontconfig.so\nleak:libltdl.so\n' >lsan.supp
export LSAN_OPTIONS="suppressions=$WORK/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"

OUT=$WORK/repro
"$BIN" reproduce --tiny --seeds 2 --jobs 2 --out "$OUT" >stdout.txt 2>stderr.txt
code=$?
[ "$code" -eq 0 ] && ok "reproduce --tiny exits 0" || { bad "reproduce --tiny exit $code"; cat stderr.txt; }
n=$(grep -c '^reproduce: \[' stdout.txt)
[ "$n" -eq 26 ] && ok "26 progress lines (13 scenarios x 2 seeds)" || bad "progress lines: $n"
grep -q 'report in' stdout.txt && ok "report line" || bad "no report line"
[ -f "$OUT/fig1/s1/run.json" ] && [ -f "$OUT/fig1/s2/run.json" ] && [ -f "$OUT/logs/fig5_s2.log" ] &&
  grep -q -- '--seed=2 ' "$OUT/logs/fig5_s2.log" && ok "run layout <scenario>/s<seed>/, logs/<scenario>_s<seed>.log" ||
  bad "run layout"
# Version 1's scenarios are the printed reading's, whatever the default.
grep -q -- 'run --preset=printed ' "$OUT/logs/fig1_s1.log" && grep -q '"r":[[:space:]]*30,' "$OUT/fig1/s1/run.json" &&
  grep -q '"x-wall":[[:space:]]*"empty"' "$OUT/fig1/s1/run.json" && grep -q '"floor":[[:space:]]*"empty"' "$OUT/fig4/s1/run.json" &&
  ok "version 1's runs: --preset printed (r = 30, B end walls only)" || bad "version 1's runs are not the printed reading's"

VERDICTS='(reproduced|partly|not reproduced|not measured|not measurable)'
for f in report.md report.html; do
  [ -s "$OUT/$f" ] && ok "$f written" || bad "$f missing"
  for c in 1 2 3 4 5 6 7; do
    k=$(grep -cE "Verdict \(claim $c\): $VERDICTS: [0-9] of 2 seeds\." "$OUT/$f")
    [ "$k" -eq 1 ] && ok "$f: one verdict for claim $c, with its seeds" || bad "$f: $k verdicts for claim $c"
  done
  k=$(grep -c 'Per seed: [0-9] reproduced, [0-9] partly, [0-9] not reproduced' "$OUT/$f")
  [ "$k" -eq 7 ] && ok "$f: the seeds' votes on every claim" || bad "$f: $k vote lines"
  k=$(grep -cE '[0-9]\.[0-9]+ ± [0-9]\.[0-9]+' "$OUT/$f")
  [ "$k" -ge 20 ] && ok "$f: $k values as mean ± s.e." || bad "$f: $k mean ± s.e. values"
  k=$(grep -cE '(\||<td>)[0-9] of 2(\||</td>)' "$OUT/$f")
  [ "$k" -ge 5 ] && ok "$f: seeds meeting thresholds, k of 2" || bad "$f: $k lines of 'k of 2' counts"
  # The report is kept elsewhere too (docs/reproduction/): no path of
  # this machine in it, the runs' folders named inside DIR.
  ! grep -qF "$OUT" "$OUT/$f" && grep -qF -- '--out=DIR/fig1/s1' "$OUT/$f" &&
    ok "$f: no machine path, the runs' folders as DIR/..." || bad "$f names $OUT"
  grep -q 'seed-mean L(t)' "$OUT/$f" && grep -q ' ln t' "$OUT/$f" && grep -q ' t^' "$OUT/$f" &&
    ok "$f: claim 6 wavelength fits" || bad "$f: no wavelength fits"
done
grep '^\*\*Verdict' "$OUT/report.md" >verdicts.txt
"$BIN" reproduce --tiny --seeds 2 --out "$OUT" --report-only >ro.txt 2>&1 &&
  grep '^\*\*Verdict' "$OUT/report.md" | cmp -s - verdicts.txt &&
  ok "--report-only measures the ensemble again to the same verdicts" || bad "--report-only"
grep -q '^</body></html>$' "$OUT/report.html" && ok "report.html complete" || bad "report.html not closed"
# A failed fsync of the new report's temp copy: exit 1, the file named, the
# old report kept whole, no .tmp (the pair once went in by a bare rename).
if command -v strace >/dev/null 2>&1; then
  cp "$OUT/report.md" md_before
  # LeakSanitizer cannot run under ptrace (the ASan build's suite).
  ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" strace -f -qq -o /dev/null -P "$OUT/report.md.tmp" -e trace=fsync \
    -e inject=fsync:error=EIO \
    "$BIN" reproduce --tiny --seeds 2 --out "$OUT" --report-only >eio.txt 2>&1
  rc=$?
  [ $rc -eq 1 ] && grep -q "cannot write $OUT/report.md.tmp: Input/output error" eio.txt &&
    cmp -s md_before "$OUT/report.md" && [ ! -e "$OUT/report.md.tmp" ] &&
    [ ! -e "$OUT/report.html.tmp" ] &&
    ok "EIO at the fsync of report.md: exit 1, the file named, the old report kept, no .tmp" ||
    bad "EIO at report.md's fsync (rc=$rc): $(tail -3 eio.txt)"
else
  echo "skip: no strace: the EIO injection at the report not run"
fi
# Every <img> link is relative and names a PNG that exists.
imgs=$(grep -o '<img src="[^"]*"' "$OUT/report.html" | sed 's/<img src="//; s/"$//')
nimg=0
missing=0
for i in $imgs; do
  nimg=$((nimg + 1))
  case $i in /*) missing=$((missing + 1)) ;; esac
  head=$(od -An -tx1 -N8 "$OUT/$i" 2>/dev/null | tr -d ' \n')
  [ "$head" = 89504e470d0a1a0a ] || missing=$((missing + 1))
done
[ "$nimg" -ge 18 ] && [ "$missing" -eq 0 ] && ! echo "$imgs" | grep -qv '/s1/figures/'  && ok "$nimg images, all relative PNGs" ||
  bad "images: $nimg linked, $missing missing or absolute"

# The criteria files, parsed when python3 is at hand.
ncrit=$(ls "$OUT"/criteria/*.json 2>/dev/null | wc -l)
[ "$ncrit" -eq 26 ] && ok "26 criteria files" || bad "criteria files: $ncrit"
PY=$(command -v /usr/bin/python3 || command -v python3 || true)
if [ -n "$PY" ]; then
  if "$PY" - "$OUT" <<'EOF'
import json, sys, glob
out = sys.argv[1]
for f in glob.glob(out + "/criteria/*.json"):
    d = json.load(open(f))
    for k in ("C1_radial", "C2_axial", "C3_front", "C4_profile", "C5_fig4",
              "C6_coarsening", "end"):
        assert k in d, (f, k)
# The fab = 1.2 > fbb run was measured (finite indices). Whether it
# segregates depends on the reading: not in the literal one, yes (radially)
# in the default one; tests/test_sim.c pins both.
e = json.load(open(out + "/criteria/sweep_fab_1.2_s1.json"))["end"]
assert e["radial_index"] == e["radial_index"] and e["axial_index"] >= 0, e
EOF
  then ok "criteria JSON parses; fab > fbb measured"; else bad "criteria JSON"; fi
fi

# drumca criteria on one run: the table, and JSON.
"$BIN" criteria "$OUT/fig1/s1" >table.txt 2>&1 && grep -q '^C1 radial' table.txt &&
  grep -q '^C6 coarsen' table.txt && ok "criteria table" || bad "criteria table"
# fig1 runs 300 steps, so C6's default t1 = 2500 leaves both of its windows
# on the last samples.
grep -A1 '^C6 coarsen' table.txt | grep -q 'verdict: not measurable' &&
  ok "criteria: C6 not measurable on a run too short for it" || bad "criteria: C6 on a short run"
"$BIN" criteria "$OUT/fig5/s1" --t1 100 >table5.txt 2>&1 && grep -q 'wavelength 2 pi/<k>, t=100\.\.400' table5.txt &&
  ok "criteria: the wavelength fit" || bad "criteria: the wavelength fit"
"$BIN" criteria "$OUT/fig1/s1" --json >crit.json 2>&1 && ok "criteria --json exits 0" || bad "criteria --json"
if [ -n "$PY" ]; then
  "$PY" -c "import json,sys; d=json.load(open('crit.json')); assert d['C1_radial']['t'] == 100; assert d['C6_coarsening']['verdict'] == 'not measurable'" &&
    ok "criteria --json is JSON" || bad "criteria --json is not JSON"
  # No placeholder numbers: a plateau that is not there has null bounds.
  "$PY" -c "
import json
c4 = json.load(open('crit.json'))['C4_profile']
for side in ('upper', 'lower'):
    for k in ('x0', 'x1'):
        v = c4.get(side + '_' + k)
        assert v is None or v >= 0, (side, k, v)
" && ok "criteria --json: null, not -1, for an absent plateau" ||
    bad "criteria --json has a placeholder plateau bound"
fi

# ------------------------------------------------- the readings matrix -- #
# --matrix --tiny (criteria version 2, 26 scenarios x 2 seeds of a few
# hundred steps): the report's first line names the criteria version; the
# matrix table has the four readings, the seven claims, the score row and
# a winner; reproduce.json says "matrix": true; the same command again keeps
# every run (and every figure: nothing to plot again); the directory
# continued without --matrix is refused, changing nothing.
MX=$WORK/matrix
"$BIN" reproduce --matrix --tiny --jobs 2 --out "$MX" >mx1.txt 2>mx1.err
code=$?
[ $code -eq 0 ] && [ -s "$MX/report.md" ] && [ -s "$MX/report.html" ] && ok "reproduce --matrix --tiny exits 0, report written" ||
  { bad "reproduce --matrix --tiny: exit $code"; cat mx1.err; }
grep -q 'tiny mode with 2 seeds.*judged by criteria version 2 of docs/criteria.md (pre-registered 2026-12-22)' "$MX/report.md" &&
  ok "matrix report: mode, seeds, criteria version 2" || bad "matrix report: first line"
grep -q '^| claim | P (r = 30, B end walls) | T (r = 100, B end walls) | W (r = 30, B at every wall) | TW (r = 100, B at every wall) |$' "$MX/report.md" &&
  ok "matrix table: the four readings" || bad "matrix table: readings header"
VERDICT='(reproduced|partly|not reproduced|not measured|not measurable), [0-9] of 2; '
k=0
for c in 1 2 3 4 5 6 7; do
  row=$(grep -E "^\| $c [A-Za-z]" "$MX/report.md" | head -1)
  cells=$(echo "$row" | grep -oE "\|($VERDICT|not measured \(quick\))" | wc -l)
  [ "$cells" -eq 4 ] && k=$((k + 1))
done
[ $k -eq 7 ] && ok "matrix table: seven claims, a verdict in each reading" || bad "matrix table: $k of 7 claim rows complete"
grep -qE '^\| score \(V2\.9\)(\|R [0-9], Q [0-9], D [0-9.]+ [^|]*){4} \|$' "$MX/report.md" &&
  [ "$(grep -c ': the winner' "$MX/report.md")" -eq 1 ] && grep -qE 'P, W, T, TW\): (P|T|W|TW) \(r = ' "$MX/report.md" &&
  ok "matrix table: the score row and one winner" || bad "matrix table: score row or winner"
grep -q '"matrix":[[:space:]]*true' "$MX/reproduce.json" && ok 'reproduce.json: "matrix": true' || bad "reproduce.json: no matrix"
grep -qE '^## The default reading (P|T|W|TW): the claims$' "$MX/report.md" && ! grep -q 'The printed reading' "$MX/report.md" &&
  ok "matrix report: the default reading's per-claim sections" || bad "matrix report: no default reading's sections"
# --preset printed changes the report alone: measured again on the same
# DIR it gives P's per-claim sections, and it continues the DIR (every run
# kept) with reproduce.json unchanged.
cp "$MX/reproduce.json" mx.json
"$BIN" reproduce --matrix --tiny --preset printed --report-only --out "$MX" >mxp.txt 2>mxp.err
code=$?
[ $code -eq 0 ] && grep -q '^## The printed reading P: the claims$' "$MX/report.md" &&
  ! grep -q '^## The default reading' "$MX/report.md" && cmp -s mx.json "$MX/reproduce.json" &&
  ok "--matrix --preset printed --report-only: P's per-claim sections, reproduce.json unchanged" ||
  { bad "--matrix --preset printed --report-only: exit $code"; cat mxp.err; }
"$BIN" reproduce --matrix --tiny --jobs 2 --preset printed --out "$MX" >mx2.txt 2>mx2.err
code=$?
[ $code -eq 0 ] && grep -q '52 run(s) finished before and kept (0 of them to plot), 0 to resume, 0 to start' mx2.txt &&
  grep -q '^## The printed reading P: the claims$' "$MX/report.md" && cmp -s mx.json "$MX/reproduce.json" &&
  ok "matrix continued (with --preset printed): every run (and figure) kept" ||
  { bad "matrix continued: exit $code"; grep continuing mx2.txt; cat mx2.err; }
for bad_preset in "--matrix --preset literal" "--preset printed"; do
  # shellcheck disable=SC2086
  "$BIN" reproduce --tiny $bad_preset --out "$WORK/nowhere" >/dev/null 2>mxb.err
  code=$?
  [ $code -eq 2 ] && [ "$(wc -l <mxb.err)" -eq 1 ] && grep -q 'preset' mxb.err && [ ! -e "$WORK/nowhere" ] &&
    ok "reproduce $bad_preset: refused (exit 2, one line), nothing written" ||
    { bad "reproduce $bad_preset: exit $code"; cat mxb.err; }
done
before=$(cd "$MX" && find . -printf '%p %s %T@\n' | sort | md5sum)
"$BIN" reproduce --tiny --out "$MX" >mx3.txt 2>mx3.err
code=$?
[ $code -eq 2 ] && [ "$(wc -l <mx3.err)" -eq 1 ] && grep -q '(--matrix)' mx3.err &&
  [ "$(cd "$MX" && find . -printf '%p %s %T@\n' | sort | md5sum)" = "$before" ] &&
  ok "a --matrix directory continued without --matrix: refused (exit 2, one line), nothing changed" ||
  { bad "a --matrix directory without --matrix: exit $code"; cat mx3.err; }

# ------------------------------------------------- stops and reruns -- #
# The same small reproduce (one seed: 13 runs, 5 plots, --jobs 2) three
# times, each in a directory of its own as --out=repro, so that the reports'
# command lines are alike: uninterrupted (r0), stopped by SIGUSR1 and run
# again (r1), killed with -9 with its children and run again (r2). A rerun
# of the same command continues: the reports equal r0's but for the wall
# times (as tests/mpi_test.sh compares them).
rs="reproduce --tiny --seeds 1 --jobs 2 --threads 1 --out repro"
untimed() {
  sed -E 's/ in [0-9]+ s\. Each / in N s. Each /
          /^(\| |<tr><td>)(fig|sweep)/s/(\|[^|]*\||<td>[^<]*<\/td><\/tr>)$/T/' "$1"
}
snapshot() { (cd "$1" && find . -printf '%p %s %T@\n' | sort | md5sum); }
progress() { grep -c '^reproduce: \[' "$1" 2>/dev/null; }
status_of() { grep -o '"status":[[:space:]]*"[a-z]*"' "$1" 2>/dev/null | grep -o '"[a-z]*"$' | tr -d '"'; }
same_report() { cmp -s <(untimed r0/repro/report.md) <(untimed "$1/repro/report.md"); }
mkdir -p r0 r1 r2
# shellcheck disable=SC2086
(cd r0 && "$BIN" $rs >out.txt 2>err.txt)
[ $? -eq 0 ] && [ "$(status_of r0/repro/reproduce.json)" = completed ] &&
  ok "reproduce writes reproduce.json, status completed last" || bad "r0 reproduce"

# r1: the Fig. 5 run (the costliest, started first) is held with SIGSTOP
# while the other slot runs the twelve others; then a second reproduce
# into the busy directory is refused, changing nothing; then SIGUSR1 stops
# the reproduce (the held child gets it once let go) at exit 4.
# shellcheck disable=SC2086
(cd r1 && exec "$BIN" $rs >out1.txt 2>err1.txt) &
pid=$!
child=
for _ in $(seq 400); do
  child=$(pgrep -P $pid -f 'fig5/s1' | head -1)
  [ -n "$child" ] && [ "$(wc -l <r1/repro/fig5/s1/timeseries.csv 2>/dev/null || echo 0)" -gt 3 ] && break
  child=
  sleep 0.02
done
[ -n "$child" ] && kill -STOP "$child"
for _ in $(seq 600); do
  [ "$(progress r1/out1.txt)" -ge 12 ] && break
  sleep 0.05
done
sleep 0.2
before=$(snapshot r1/repro)
for extra in "" --force; do
  # shellcheck disable=SC2086
  (cd r1 && "$BIN" $rs $extra >busy.out 2>busy.err)
  code=$?
  if [ $code -eq 2 ] && [ "$(wc -l <r1/busy.err)" -eq 1 ] && grep -q 'in use by another drumca process' r1/busy.err &&
     [ "$(snapshot r1/repro)" = "$before" ]; then
    ok "a second reproduce ${extra:+$extra }into a busy directory: refused (exit 2, one line), nothing changed"
  else
    bad "a second reproduce ${extra:+$extra }into a busy directory: exit $code"
    cat r1/busy.err
  fi
done
kill -USR1 $pid
sleep 0.2
[ -n "$child" ] && kill -CONT "$child"
wait $pid
rc=$?
if [ $rc -eq 4 ] && [ ! -e r1/repro/report.md ] && [ "$(progress r1/out1.txt)" -eq 12 ] &&
   [ "$(status_of r1/repro/fig5/s1/run.json)" = interrupted ] &&
   [ "$(status_of r1/repro/reproduce.json)" = interrupted ]; then
  ok "SIGUSR1 stops reproduce: exit 4, 12 runs done, fig5 interrupted, no report"
else
  bad "SIGUSR1 to reproduce: rc $rc, $(progress r1/out1.txt) runs, fig5 $(status_of r1/repro/fig5/s1/run.json)"
fi
kept=$(cd r1/repro && md5sum fig1/s1/run.json fig4/s1/run.json sweep_fab_0.1/s1/run.json \
  logs/fig1_s1.log logs/fig4_s1.log logs/sweep_fab_0.1_s1.log fig1/s1/figures/*.png | md5sum)
# shellcheck disable=SC2086
(cd r1 && "$BIN" $rs >out2.txt 2>err2.txt)
code=$?
if [ $code -eq 0 ] && same_report r1 && [ "$(status_of r1/repro/reproduce.json)" = completed ] &&
   grep -q '12 run(s) finished before and kept (0 of them to plot), 1 to resume, 0 to start' r1/out2.txt &&
   grep -q '^\$ drumca resume ' r1/repro/logs/fig5_s1.log && grep -q 'stopped by SIGUSR1' r1/repro/logs/fig5_s1.log &&
   [ "$(status_of r1/repro/fig5/s1/run.json)" = completed ] && [ -s r1/repro/fig5/s1/figures/fig5_kstar.png ] &&
   [ "$(cd r1/repro && md5sum fig1/s1/run.json fig4/s1/run.json sweep_fab_0.1/s1/run.json \
     logs/fig1_s1.log logs/fig4_s1.log logs/sweep_fab_0.1_s1.log fig1/s1/figures/*.png | md5sum)" = "$kept" ]; then
  ok "rerun after SIGUSR1: fig5 resumed, the 12 finished runs kept untouched, the uninterrupted report"
else
  bad "rerun after SIGUSR1: exit $code"
  cat r1/out2.txt r1/err2.txt
  diff <(untimed r0/repro/report.md) <(untimed r1/repro/report.md) | head -10
fi
# A rerun with other settings is refused, changing nothing.
before=$(snapshot r1/repro)
(cd r1 && "$BIN" reproduce --tiny --seeds 2 --jobs 2 --out repro >other.out 2>other.err)
code=$?
[ $code -eq 2 ] && [ "$(wc -l <r1/other.err)" -eq 1 ] && grep -q 'holds a drumca reproduce in tiny mode with 1 seed' r1/other.err &&
  [ "$(snapshot r1/repro)" = "$before" ] && ok "a rerun with another --seeds: refused (exit 2, one line), nothing changed" ||
  { bad "a rerun with another --seeds: exit $code"; cat r1/other.err; }

# r2: kill -9 of the reproduce and of every child it has, once 3 runs are
# done (the reproduce held with SIGSTOP first, so that it starts no child
# between the listing and the kill); the rerun starts the killed runs
# again (they left no checkpoint) and keeps the rest.
# shellcheck disable=SC2086
(cd r2 && exec "$BIN" $rs >out1.txt 2>err1.txt) &
pid=$!
for _ in $(seq 600); do
  [ "$(progress r2/out1.txt)" -ge 3 ] && break
  sleep 0.02
done
kill -STOP $pid
# shellcheck disable=SC2046
kill -9 $pid $(pgrep -P $pid) 2>/dev/null
wait $pid 2>/dev/null
ndone=$(progress r2/out1.txt)
(cd r2 && "$BIN" $rs >out2.txt 2>err2.txt)
code=$?
nkept=$(sed -n 's/.*: \([0-9]*\) run(s) finished before and kept.*/\1/p' r2/out2.txt)
if [ $code -eq 0 ] && same_report r2 && [ "${nkept:-0}" -ge "$ndone" ] && [ ! -e r2/repro/report.md.tmp ]; then
  ok "rerun after kill -9 ($ndone runs done, ${nkept:-?} kept): the uninterrupted report"
else
  bad "rerun after kill -9: exit $code, $ndone done, ${nkept:-?} kept"
  cat r2/out2.txt r2/err2.txt
  diff <(untimed r0/repro/report.md) <(untimed r2/repro/report.md) | head -10
fi

# r3: a stopped run whose checkpoint resume refuses (here, junk) is started
# again from the beginning, to the same report.
mkdir -p r3 && cp -r r0/repro r3/repro
sed -i 's/"status":[[:space:]]*"completed"/"status": "interrupted"/' r3/repro/fig5/s1/run.json
head -c 4096 /dev/urandom >r3/repro/fig5/s1/checkpoint.bin
# shellcheck disable=SC2086
(cd r3 && "$BIN" $rs >out.txt 2>err.txt)
code=$?
[ $code -eq 0 ] && same_report r3 && grep -q 'fig5 seed 1: its checkpoint cannot be resumed' r3/out.txt &&
  [ "$(status_of r3/repro/fig5/s1/run.json)" = completed ] &&
  ok "a checkpoint resume refuses: the run started again, the same report" ||
  { bad "a bad checkpoint on rerun: exit $code"; cat r3/out.txt; }

# Errors: one line, exit 2.
expect_error() { # NAME CODE ARGS...
  local name=$1 code=$2
  shift 2
  "$BIN" "$@" >err.out 2>err.txt
  local got=$?
  local lines
  lines=$(wc -l <err.txt)
  if [ "$got" -eq "$code" ] && [ "$lines" -eq 1 ] && grep -q '^drumca: error:' err.txt; then
    ok "$name"
  else
    bad "$name (exit $got, $lines lines)"
    cat err.txt
  fi
}
mkdir -p notrun
expect_error "criteria on a non-run" 2 criteria notrun
expect_error "criteria without RUN_DIR" 2 criteria
expect_error "criteria bad flag" 2 criteria "$OUT/fig1/s1" --nope
expect_error "reproduce bad flag" 2 reproduce --nope
expect_error "reproduce bad threads" 2 reproduce --threads 0 --out x
expect_error "reproduce bad seeds" 2 reproduce --seeds 0 --out x
expect_error "reproduce too many seeds" 2 reproduce --seeds 65 --out x
expect_error "reproduce jobs x threads beyond the processors" 2 reproduce --jobs 2 --threads 1024 --out x
mkdir -p foreign && touch foreign/notes.txt
expect_error "reproduce into a non-empty directory not a reproduce's" 2 reproduce --tiny --out foreign
cp -r r0/repro mixed && touch mixed/notes.txt
expect_error "reproduce into a reproduce's directory with a file of another" 2 reproduce --tiny --seeds 1 --out mixed
expect_error "reproduce into a reproduce of other settings" 2 reproduce --tiny --out "$OUT" --seeds 1

echo "reproduce_test: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
