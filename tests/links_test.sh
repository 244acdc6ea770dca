#!/usr/bin/env bash
# links_test.sh BIN WORKDIR: no link followed, every output checked before
# the first step (docs/reliability.md, "No link followed"). `run --force`
# with a symbolic link (to a file outside, or dangling) in place of
# timeseries.csv, rho_y.npy, run.json.tmp or config.ini, or a FIFO in place
# of timeseries.csv, is refused at once (exit 2, one line naming the file)
# with the link's target and the directory unchanged; so is `resume` of a
# run whose timeseries.csv is a link; a sweep whose job folder is a link to
# another run, and a reproduce whose run folder is one, are refused without
# touching that run; a directory in place of an output written at the end
# of a run (profile_h.csv, a snapshot, sigma.pvd, a checkpoint) refuses a
# run of many steps, or a resume, before the first step.
set -u
BIN=$(realpath "$1")
WORK=$2
# shellcheck source=tests/lib.sh
. "$(dirname "$(realpath "$0")")/lib.sh"
rm -rf "$WORK"
mkdir -p "$WORK"
cd "$WORK" || exit 1
WORK=$(pwd)
# Every file's checksum and every name with its type, links included (the
# lock's content aside: each locker rewrites its pid).
tree_sum() {
  (cd "$1" && find . -printf '%p %y %l\n' | sort &&
    find . -type f ! -name .drumca.lock -print0 | sort -z | xargs -0 -r md5sum)
}
small=(--nx 6 --ny 24 --nz 16 --h0 5 --sample-every 5)
# Long enough that a refusal after the steps would show as a timeout.
many=(--nx 6 --ny 24 --nz 16 --h0 5 --steps 100000000)

# ------------------------------------------- run --force through a link --
# LINK TARGET: OUT holds LINK -> TARGET (outside OUT), nothing else.
for c in "timeseries.csv victim" "rho_y.npy victim" "run.json.tmp victim" \
  "rho_y.npy dangling" "timeseries.csv fifo"; do
  read -r name kind <<<"$c"
  rm -rf m && mkdir -p m/run
  echo "my thesis" >m/victim.txt
  case $kind in
  victim) ln -s "$WORK/m/victim.txt" "m/run/$name" && what="a link to a file outside" ;;
  dangling) ln -s "$WORK/m/created.txt" "m/run/$name" && what="a dangling link" ;;
  fifo) mkfifo "m/run/$name" && what="a FIFO" ;;
  esac
  before=$(tree_sum m)
  timeout 20 "$BIN" run "${small[@]}" --steps 10 --out m/run --force --quiet >out.txt 2>err.txt
  rc=$?
  [ $rc -eq 2 ] && one_error_line err.txt "m/run/$name" && [ "$(tree_sum m)" = "$before" ] &&
    [ "$(cat m/victim.txt)" = "my thesis" ] && [ ! -e m/created.txt ] &&
    ok "run --force with $what as $name: refused (exit 2, one line), nothing changed" ||
    bad "run --force with $what as $name (rc=$rc): $(cat err.txt); victim: $(head -c 60 m/victim.txt | tr -d "\0")"
done

# Over an earlier run: its files stay, the link's target too.
rm -rf m && mkdir m && echo "my thesis" >m/victim.txt
"$BIN" run "${small[@]}" --steps 20 --out m/run >/dev/null 2>&1
rm m/run/config.ini && ln -s "$WORK/m/victim.txt" m/run/config.ini
before=$(tree_sum m)
"$BIN" run "${small[@]}" --steps 30 --seed 2 --out m/run --force >out.txt 2>err.txt
rc=$?
[ $rc -eq 2 ] && one_error_line err.txt "m/run/config.ini" && [ "$(tree_sum m)" = "$before" ] &&
  ok "run --force over a run whose config.ini is a link: refused, the earlier run kept" ||
  bad "run --force over a linked config.ini (rc=$rc): $(cat err.txt)"

# ----------------------------------------------- resume through a link --
rm -rf r && mkdir r
"$BIN" run "${small[@]}" --steps 40 --checkpoint-every 20 --out r/run >/dev/null 2>&1
mv r/run/timeseries.csv r/ts.csv && ln -s "$WORK/r/ts.csv" r/run/timeseries.csv
before=$(tree_sum r)
"$BIN" resume r/run --steps 80 >out.txt 2>err.txt
rc=$?
[ $rc -eq 2 ] && one_error_line err.txt "r/run/timeseries.csv" && [ "$(tree_sum r)" = "$before" ] &&
  ok "resume of a run whose timeseries.csv is a link: refused, neither cut nor appended to" ||
  bad "resume with a linked timeseries.csv (rc=$rc): $(cat err.txt)"

# --------------------------------------------- a sweep's job folder link --
cat >sw.ini <<'EOF'
[sweep]
out = sw
jobs = 1
nx = 6
ny = 24
nz = 16
h0 = 5
steps = 20

[grid]
seed = 1, 2
EOF
"$BIN" sweep sw.ini >/dev/null 2>&1 || bad "the first sweep"
# Another run (other parameters: the sweep would wipe and rerun it).
"$BIN" run "${small[@]}" --steps 30 --out other >/dev/null 2>&1
rm -rf "sw/seed=1" && ln -s "$WORK/other" "sw/seed=1"
before=$(tree_sum other)
before_sw=$(tree_sum sw)
"$BIN" sweep sw.ini >out.txt 2>err.txt
rc=$?
[ $rc -eq 2 ] && one_error_line err.txt "sw/seed=1" && [ "$(tree_sum other)" = "$before" ] &&
  [ "$(tree_sum sw)" = "$before_sw" ] &&
  ok "a sweep whose job folder is a link: refused (exit 2, one line), the run it points at untouched" ||
  bad "sweep with a linked job folder (rc=$rc): $(cat err.txt)"

# ------------------------------------------ a reproduce's run folder link --
rm -rf rp && mkdir -p rp/fig1 && ln -s "$WORK/other" rp/fig1/s1
before_rp=$(tree_sum rp)
timeout 120 "$BIN" reproduce --tiny --seeds 1 --jobs 1 --threads 1 --force --out rp >out.txt 2>err.txt
rc=$?
[ $rc -eq 2 ] && one_error_line err.txt "rp/fig1/s1" && [ "$(tree_sum other)" = "$before" ] &&
  [ "$(tree_sum rp)" = "$before_rp" ] &&
  ok "a reproduce whose run folder is a link: refused (exit 2, one line), nothing written" ||
  bad "reproduce with a linked run folder (rc=$rc): $(tail -c 300 err.txt)"

# ------------------------------- every output checked before the first step --
# A directory (or FIFO) in place of an output written only at the end:
# refused at once, not after 10^8 steps.
"$BIN" run "${small[@]}" --steps 10 --out done >/dev/null 2>&1
for name in profile_h.csv sigma_500.npy sigma.pvd checkpoint.bin flux_b.npy.tmp; do
  rm -rf d && cp -r done d
  rm -f "d/$name" && mkdir "d/$name"
  before=$(tree_sum d)
  timeout 20 "$BIN" run "${many[@]}" --snapshot-at 500 --checkpoint-every 1000 --out d --force \
    --quiet >out.txt 2>err.txt
  rc=$?
  [ $rc -eq 2 ] && one_error_line err.txt "d/$name" && [ "$(tree_sum d)" = "$before" ] &&
    ok "a directory as $name: a run of 10^8 steps refused at once, nothing written" ||
    bad "directory as $name (rc=$rc): $(cat err.txt)"
done
rm -rf d && cp -r r/run d && rm d/timeseries.csv && cp r/ts.csv d/timeseries.csv
mkdir d/rho_xy.npy.tmp
before=$(tree_sum d)
timeout 20 "$BIN" resume d --steps 100000000 >out.txt 2>err.txt
rc=$?
[ $rc -eq 2 ] && one_error_line err.txt "d/rho_xy.npy.tmp" && [ "$(tree_sum d)" = "$before" ] &&
  ok "a directory as rho_xy.npy.tmp: a resume of 10^8 steps refused at once" ||
  bad "resume with a directory as rho_xy.npy.tmp (rc=$rc): $(cat err.txt)"

echo "links: $pass passed, $fail failed"
[ $fail -eq 0 ]
