#!/usr/bin/env bash
# plot_test.sh BIN WORKDIR: `drumca plot` as a user meets it: a small real
# run, then every figure it should give (each a real PNG: the signature, an
# IHDR chunk with a sensible size, nothing left as .tmp), one stdout line per
# figure and the count; --only and --out; a figure left out with a note when
# its optional input is absent; and the bad inputs (a missing RUN_DIR, a
# truncated rho_y.npy or snapshot, a bad flag, an unwritable --out), each
# one "drumca: error:" line and the right exit code, nothing drawn.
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

# PLplot's cairo device pulls in fontconfig, whose caches (and libltdl's
# driver list) are never freed: not ours, so keep LeakSanitizer quiet about
# them in a sanitizer build. Harmless otherwise.
printf 'leak:libfontconfig.so\nleak:libltdl.so\n' >lsan.supp
export LSAN_OPTIONS="suppressions=$WORK/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"

# png_ok FILE: the PNG signature, then IHDR with width and height in 1..8000.
png_ok() {
  local f=$1 head
  [ -s "$f" ] || return 1
  head=$(od -An -tx1 -N24 "$f" | tr -d ' \n')
  [ "${head:0:16}" = 89504e470d0a1a0a ] || return 1
  [ "${head:24:8}" = 49484452 ] || return 1
  local w=$((16#${head:32:8})) h=$((16#${head:40:8}))
  [ "$w" -ge 1 ] && [ "$w" -le 8000 ] && [ "$h" -ge 1 ] && [ "$h" -le 8000 ]
}

# expect_error NAME CODE NEEDLE ARGS...: exit CODE, exactly one stderr line
# starting "drumca: error:" and containing NEEDLE.
expect_error() {
  local name=$1 code=$2 needle=$3
  shift 3
  "$BIN" "$@" >out.txt 2>err.txt
  local rc=$? lines
  lines=$(wc -l <err.txt)
  if [ $rc -eq "$code" ] && [ "$lines" -eq 1 ] &&
    grep -q '^drumca: error:' err.txt && grep -qF -- "$needle" err.txt; then
    ok "$name"
  else
    bad "$name (rc=$rc, stderr: $(head -c 300 err.txt))"
  fi
}

# ------------------------------------------------------------ the run --
"$BIN" run --nx 10 --ny 64 --nz 40 --h0 12 --steps 300 --sample-every 10 \
  --snapshot-at 0,300 --out run >/dev/null 2>run.err ||
  {
    bad "drumca run ($(head -c 300 run.err))"
    echo "$pass passed, $fail failed"
    exit 1
  }

expected=(fig1_core_0 fig1_core_300 fig1_top_0 fig1_top_300 fig1_front_0
  fig1_front_300 fig3_profile fig5_rho fig5_spectrum fig5_kstar spacetime
  bands indices)
# The Fig. 4 maps need the run's time-averaged arrays.
have_fig4=1
for f in rho_xy grad_h flux_a flux_b; do
  [ -f "run/$f.npy" ] || have_fig4=0
done
[ $have_fig4 -eq 1 ] && expected+=(fig4_grad fig4_flux_a fig4_flux_b)

"$BIN" plot run >out.txt 2>err.txt
rc=$?
[ $rc -eq 0 ] && [ ! -s err.txt ] && ok "plot exits 0, stderr empty" ||
  bad "plot (rc=$rc, stderr: $(head -c 300 err.txt))"
missing=""
for f in "${expected[@]}"; do
  png_ok "run/figures/$f.png" || missing="$missing $f"
  grep -qx "run/figures/$f.png" out.txt || missing="$missing (line:$f)"
done
[ -z "$missing" ] && ok "every figure is a PNG (${#expected[@]})" ||
  bad "figures missing or not PNG:$missing"
n_png=$(find run/figures -name '*.png' | wc -l)
[ "$n_png" -eq ${#expected[@]} ] && ok "no unexpected figure" ||
  bad "$n_png PNG files, expected ${#expected[@]}"
[ -z "$(find run/figures -name '*.tmp')" ] && ok "no .tmp left" ||
  bad ".tmp files left"
grep -qx "drumca: ${#expected[@]} figures in run/figures/" out.txt &&
  [ "$(tail -n1 out.txt)" = "drumca: ${#expected[@]} figures in run/figures/" ] &&
  ok "final count line" || bad "final line: $(tail -n1 out.txt)"

# Vector figures for papers: the same figures as SVG and PDF.
for fmt in svg pdf; do
  "$BIN" plot run --format "$fmt" --out "vec_$fmt" >out.txt 2>err.txt
  rc=$?
  magic=$([ "$fmt" = svg ] && echo '<?xml' || echo '%PDF-')
  bad_files=""
  for f in "${expected[@]}"; do
    [ "$(head -c 5 "vec_$fmt/$f.$fmt" 2>/dev/null)" = "$magic" ] || bad_files="$bad_files $f"
  done
  n=$(find "vec_$fmt" -type f | wc -l)
  [ $rc -eq 0 ] && [ -z "$bad_files" ] && [ "$n" -eq ${#expected[@]} ] &&
    ok "--format $fmt: every figure as .$fmt" ||
    bad "--format $fmt (rc=$rc, n=$n, not $fmt:$bad_files)"
done

# ------------------------------------------------------ --only, --out --
"$BIN" plot run --only fig3_profile,bands --out sel/a >out.txt 2>err.txt
rc=$?
n=$(find sel/a -name '*.png' | wc -l)
[ $rc -eq 0 ] && [ "$n" -eq 2 ] && png_ok sel/a/fig3_profile.png &&
  png_ok sel/a/bands.png && [ "$(wc -l <out.txt)" -eq 3 ] &&
  ok "--only two figures into a new --out" ||
  bad "--only (rc=$rc, $n files, $(head -c 300 err.txt))"
"$BIN" plot run --only fig5 --t1 100 --t2=200 --out sel/b >out.txt 2>&1
rc=$?
n=$(find sel/b -name '*.png' | wc -l)
[ $rc -eq 0 ] && [ "$n" -eq 3 ] && ok "--only fig5 with --t1/--t2" ||
  bad "--only fig5 ($n files: $(head -c 300 out.txt))"

# An absent optional input: the figure is left out with a note.
cp -r run partial
rm -rf partial/figures partial/grad_h.npy partial/sigma_*.npy
"$BIN" plot partial --only fig4_grad,fig1_top,bands >out.txt 2>err.txt
rc=$?
[ $rc -eq 0 ] && [ ! -s err.txt ] && grep -q '^skipped fig4_grad' out.txt &&
  grep -q '^skipped fig1_top' out.txt && png_ok partial/figures/bands.png &&
  ok "absent inputs: notes, the rest drawn" ||
  bad "absent inputs (rc=$rc, $(head -c 300 out.txt) $(head -c 200 err.txt))"

# Stray files named like snapshots but not as drumca names them (a leading
# zero, a step past int64) are not snapshots (issue 20).
cp -r run stray
rm -rf stray/figures
cp run/sigma_300.npy stray/sigma_007.npy
cp run/sigma_300.npy stray/sigma_99999999999999999999.npy
cp run/sigma_300.npy stray/sigma_0300.npy
"$BIN" plot stray --only fig1_core >out.txt 2>err.txt
rc=$?
[ $rc -eq 0 ] && [ ! -s err.txt ] && [ "$(ls stray/figures | tr '\n' ' ')" = "fig1_core_0.png fig1_core_300.png " ] &&
  ok "stray sigma_007.npy, sigma_<huge>.npy: not snapshots" ||
  bad "stray snapshot names (rc=$rc, $(head -c 300 err.txt), $(ls stray/figures))"
"$BIN" criteria stray --json >out.txt 2>err.txt
rc=$?
[ $rc -eq 0 ] && grep -q '"last_snapshot":[[:space:]]*300' out.txt &&
  ok "criteria skips the stray snapshot names" ||
  bad "criteria with stray snapshot names (rc=$rc, $(head -c 300 err.txt))"

# ---------------------------------------------------------- bad input --
expect_error "missing RUN_DIR" 2 "not found" plot nowhere
expect_error "no RUN_DIR" 2 "RUN_DIR" plot
expect_error "not a run" 2 "run.json" plot sel
expect_error "unknown flag" 2 "--colour" plot run --colour
expect_error "unknown format" 2 "not one of: png, svg, pdf" plot run --format eps
expect_error "unknown figure" 2 "fig7" plot run --only fig7
expect_error "bad --t1" 2 "--t1" plot run --t1 soon
expect_error "--t2 past the end" 2 "past the last sample" plot run --t2 999999
expect_error "flag without value" 2 "needs a value" plot run --out

cp -r run trunc
rm -rf trunc/figures
size=$(stat -c %s trunc/rho_y.npy)
truncate -s $((size / 2)) trunc/rho_y.npy
expect_error "truncated rho_y.npy" 2 "rho_y.npy" plot trunc
[ ! -e trunc/figures ] && ok "nothing drawn for a truncated input" ||
  bad "figures written despite a truncated rho_y.npy"
head -c 100 run/rho_y.npy >trunc/rho_y.npy
expect_error "rho_y.npy cut in its header" 2 "rho_y.npy" plot trunc

cp run/rho_y.npy trunc/rho_y.npy
truncate -s 1000 trunc/sigma_300.npy
expect_error "truncated snapshot" 2 "sigma_300.npy" plot trunc
[ ! -e trunc/figures ] && ok "nothing drawn for a truncated snapshot" ||
  bad "figures written despite a truncated snapshot"

cp run/sigma_300.npy trunc/sigma_300.npy
printf 't,k_star\n0,0\n10,oops\n' >trunc/timeseries.csv
expect_error "malformed timeseries.csv" 2 "timeseries.csv" plot trunc

if [ "$(id -u)" -ne 0 ]; then
  mkdir -p ro && chmod a-w ro
  expect_error "unwritable --out" 1 "ro" plot run --out ro/figs
fi
touch afile
expect_error "--out is a file" 1 "afile" plot run --out afile

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
