#!/usr/bin/env bash
# init_test.sh BIN WORKDIR: a given initial state (docs/init.md). A run from
# --init starts from the file byte for byte (its snapshot at 0 is the file,
# even with uneven columns: a later snapshot of another run); run.json and
# config.ini record its path and checksum, so a rerun of config.ini (into
# its own directory with --force) gives the same bytes, and one from a
# changed file is refused before anything is written; a resume needs no
# file and keeps the record. Each bad array (shape, dtype, code 3, a hole,
# Fortran order, truncated, a FIFO, a link to a device, missing) is refused
# with one line and exit 2, no directory made; --h0, --fill and --lambda do
# not go with --init. drumca init writes the states it describes, the same
# bytes for the same options, and keeps an existing file without --force.
set -u
BIN=$(realpath "$1")
WORK=$2
# shellcheck source=tests/lib.sh
. "$(dirname "$(realpath "$0")")/lib.sh"
PY=${PYTHON:-/usr/bin/python3}
rm -rf "$WORK"
mkdir -p "$WORK"
cd "$WORK" || exit 1
tree_sum() { (cd "$1" && find . -type f ! -name .drumca.lock -print0 | sort -z | xargs -0 md5sum); }

drum=(--nx 6 --ny 24 --nz 16 --r 3 --sample-every 5)
"$BIN" run "${drum[@]}" --h0 6 --steps 12 --snapshot-at 12 --out pre --quiet ||
  bad "the run that makes a state"
cp pre/sigma_12.npy state.npy

# ------------------------------------------------- the run from a state ---
"$BIN" run "${drum[@]}" --init state.npy --steps 30 --snapshot-at 0,30 \
  --checkpoint-every 10 --out a --quiet 2>err.txt &&
  cmp -s a/sigma_0.npy state.npy && ok "a run from --init: its snapshot at 0 is the file" ||
  bad "run from --init: $(cat err.txt)"
# The state's columns are uneven (a snapshot after rotations): not a mixture.
"$BIN" run "${drum[@]}" --h0 6 --steps 0 --snapshot-at 0 --out mix --quiet
cmp -s mix/sigma_0.npy state.npy && bad "the state is the mixture's (test of nothing)"

"$PY" - state.npy a <<'EOF'
import json, sys
data = open(sys.argv[1], "rb").read()
h = 14695981039346656037
for b in data:
    h = ((h ^ b) * 1099511628211) % (1 << 64)
want = "%016x" % h
p = json.load(open(sys.argv[2] + "/run.json"))["parameters"]
assert p["init"] == "state.npy" and p["init-checksum"] == want, p
ini = dict(l.rstrip("\n").split(" = ", 1) for l in open(sys.argv[2] + "/config.ini") if " = " in l)
assert ini["init"] == "state.npy" and ini["init-checksum"] == want, ini
assert "lambda" not in ini and "h0" not in ini and "fill" not in ini, ini
# run.json holds the state's own composition: its A fraction, mean height.
hl = data[8] | data[9] << 8
cells = data[10 + hl:]
a, n = cells.count(1), cells.count(1) + cells.count(2)
assert p["lambda"] == a / n and p["h0"] == round(n / (6 * 24)) and p["fill"] is None, p
EOF
[ $? -eq 0 ] && ok "run.json and config.ini record the path and FNV-1a checksum, the state's lambda and h0" ||
  bad "the --init record in run.json, config.ini"

"$BIN" run --config a/config.ini --out a --force --quiet 2>err.txt &&
  same_outputs a a && cmp -s a/sigma_0.npy state.npy &&
  "$BIN" run --config a/config.ini --out b --quiet && same_outputs a b &&
  ok "a rerun of config.ini (--force into its own directory) gives the same bytes" ||
  bad "rerun of config.ini: $(cat err.txt)"

# Resume: the state is in the checkpoint, the file no longer needed.
"$BIN" run "${drum[@]}" --init state.npy --steps 20 --snapshot-at 0 \
  --checkpoint-every 10 --out c --quiet &&
  mv state.npy away.npy && "$BIN" resume c --steps 30 --quiet 2>err.txt &&
  cmp -s a/timeseries.csv c/timeseries.csv && cmp -s a/rho_y.npy c/rho_y.npy &&
  grep -q '"init-checksum"' c/run.json && grep -q '^init = state.npy$' c/config.ini &&
  ok "resume of a run from --init: the bytes of the whole run, the record kept" ||
  bad "resume of an --init run: $(cat err.txt)"
mv away.npy state.npy

# A changed file: the rerun is refused before anything is written.
cp state.npy keep.npy
"$PY" - state.npy <<'EOF'
import sys
d = bytearray(open(sys.argv[1], "rb").read())
# Swap the species of the first grain: still a state, another file.
i = next(i for i in range(len(d) - 16 * 24 * 6, len(d)) if d[i])
d[i] = 3 - d[i]
open(sys.argv[1], "wb").write(d)
EOF
before=$(tree_sum a)
"$BIN" run --config a/config.ini --out a --force --quiet 2>err.txt
code=$?
[ $code -eq 2 ] && one_error_line err.txt "state.npy: its checksum is" &&
  grep -q 'not the file the run was made from' err.txt && [ "$(tree_sum a)" = "$before" ] &&
  ok "a rerun from a changed file: one line, exit 2, the run directory untouched" ||
  bad "changed --init file: exit $code, $(cat err.txt)"
mv keep.npy state.npy

# ------------------------------------------------------ what is refused ---
"$PY" - state.npy <<'EOF'
import struct, sys
d = open(sys.argv[1], "rb").read()
hl = d[8] | d[9] << 8
head, data = d[:10 + hl], bytearray(d[10 + hl:])
def npy(descr, shape, body, order="False"):
    text = "{'descr': '%s', 'fortran_order': %s, 'shape': %s, }" % (descr, order, shape)
    text += " " * ((64 - (10 + len(text) + 1) % 64) % 64) + "\n"
    return b"\x93NUMPY\x01\x00" + struct.pack("<H", len(text)) + text.encode() + bytes(body)
open("shape.npy", "wb").write(npy("|u1", "(6, 23, 16)", data[:6 * 23 * 16]))
open("dtype.npy", "wb").write(npy("<f4", "(6, 24, 16)", bytes(4 * len(data))))
open("fortran.npy", "wb").write(npy("|u1", "(6, 24, 16)", data, "True"))
open("short.npy", "wb").write(d[:-1])
c = bytearray(data); c[5] = 3
open("code3.npy", "wb").write(head + c)
h = bytearray(data)
# The first column two grains high or more: a hole at z = 0 under them.
col = next(c for c in range(6 * 24) if h[16 * c + 1])
h[16 * col] = 0
open("hole.npy", "wb").write(head + h)
open("hole.want", "w").write("column (x=%d, y=%d) has an empty cell at z=0 under a grain" % divmod(col, 24))
EOF
mkfifo fifo.npy
ln -s /dev/zero dev.npy
for c in "shape.npy:shape (6, 23, 16), the drum's is (nx, ny, nz) = (6, 24, 16)" \
  "dtype.npy:dtype float32, not uint8" "fortran.npy:Fortran order" \
  "short.npy:truncated" "code3.npy:cell (x=0, y=0, z=5) holds 3" \
  "hole.npy:$(cat hole.want)" \
  "fifo.npy:is not a regular file (a FIFO)" "dev.npy:is not a regular file" \
  "missing.npy:No such file"; do
  f=${c%%:*} want=${c#*:}
  timeout 10 "$BIN" run "${drum[@]}" --init "$f" --steps 5 --out "out_$f" 2>err.txt
  code=$?
  [ $code -eq 2 ] && one_error_line err.txt "$want" && grep -qF "$f" err.txt && [ ! -e "out_$f" ] &&
    ok "--init $f refused: one line, exit 2, nothing written" ||
    bad "--init $f: exit $code, $(cat err.txt)"
done

for flag in "--lambda 0.3" "--h0 6" "--fill 0.4"; do
  # shellcheck disable=SC2086
  "$BIN" run "${drum[@]}" --init state.npy $flag --out refused 2>err.txt
  code=$?
  [ $code -eq 2 ] && name=${flag%% *} && one_error_line err.txt "${name#--} does not go with init" &&
    [ ! -e refused ] && ok "$flag with --init refused" || bad "$flag with --init: exit $code $(cat err.txt)"
done
printf '[run]\nlambda = 0.3\n' >lam.ini
"$BIN" run --config lam.ini "${drum[@]}" --init state.npy --out refused 2>err.txt
[ $? -eq 2 ] && one_error_line err.txt "lambda does not go with init" &&
  ok "a config file's lambda with --init refused" || bad "lambda in the INI with --init: $(cat err.txt)"
"$BIN" run "${drum[@]}" --init-checksum 0123456789abcdef --out refused 2>err.txt
[ $? -eq 2 ] && one_error_line err.txt "init-checksum is given without init" &&
  ok "--init-checksum without --init refused" || bad "init-checksum alone: $(cat err.txt)"
"$BIN" run "${drum[@]}" --init state.npy --init-checksum 12345 --out refused 2>err.txt
[ $? -eq 2 ] && one_error_line err.txt "is not a checksum: 16 hexadecimal digits" &&
  ok "a malformed --init-checksum refused" || bad "malformed checksum: $(cat err.txt)"
"$BIN" run --nx 8 --ny 24 --nz 16 --init state.npy --out refused 2>err.txt
[ $? -eq 2 ] && one_error_line err.txt "(nx, ny, nz) = (8, 24, 16)" && [ ! -e refused ] &&
  ok "a state of another drum refused" || bad "another drum's state: $(cat err.txt)"

# -------------------------------------------------------- drumca init ---
g=(--nx 10 --ny 64 --nz 30 --h0 12 --seed 3)
"$BIN" init "${g[@]}" --kind sine --m 3 --amplitude 0.3 --out sine.npy >out.txt 2>err.txt &&
  "$BIN" init "${g[@]}" --kind sine --m 3 --amplitude 0.3 --out sine2.npy >/dev/null &&
  cmp -s sine.npy sine2.npy && grep -q 'init-checksum [0-9a-f]\{16\}$' out.txt &&
  ok "drumca init: the same options, the same bytes; the checksum printed" ||
  bad "drumca init sine: $(cat err.txt)"
"$BIN" init "${g[@]}" --lambda 0.75 --kind core --out core.npy >/dev/null &&
  "$BIN" init "${g[@]}" --lambda 0.75 --kind bands --band-width 8 --out bands.npy >/dev/null &&
  "$PY" - sine.npy core.npy bands.npy <<'EOF'
import math, sys
def load(p):
    d = open(p, "rb").read()
    hl = d[8] | d[9] << 8
    assert b"(10, 64, 30)" in d[10:10 + hl]
    return d[10 + hl:]
at = lambda x, y, z: (x * 64 + y) * 30 + z
def b_in(s, y):
    return sum(s[at(x, y, z)] == 2 for x in range(10) for z in range(30))
for s in map(load, sys.argv[1:]):  # every column 12 high, packed
    for x in range(10):
        for y in range(64):
            col = s[at(x, y, 0):at(x, y, 0) + 30]
            assert all(col[:12]) and not any(col[12:]), (x, y)
sine, core, bands = map(load, sys.argv[1:])
for y in range(64):
    assert b_in(sine, y) == round(120 * (0.5 + 0.3 * math.cos(2 * math.pi * 3 * y / 64))), y
    assert b_in(core, y) == 30 and core[at(4, y, 5)] == 2 and core[at(0, y, 0)] == 1, y
    assert b_in(bands, y) == (120 if y % 16 < 4 else 0), y
EOF
[ $? -eq 0 ] && ok "drumca init: the sinusoid's B per slice, the B core, the bands" ||
  bad "the generated states' properties"
"$BIN" run --nx 10 --ny 64 --nz 30 --r 3 --init core.npy --steps 3 --snapshot-at 0 --out fromcore --quiet &&
  cmp -s fromcore/sigma_0.npy core.npy && ok "a run from drumca init's state starts from it" ||
  bad "run from a generated state"

# A sweep from a state finds its finished jobs again (their run.json holds
# what the file fixes, which the plan resolves alike).
printf '[sweep]\nout = sw\njobs = 1\nnx = 10\nny = 64\nnz = 30\nr = 3\ninit = core.npy\nsteps = 6\nsample-every = 3\n[grid]\nseed = 1, 2\n' >sw.ini
"$BIN" sweep sw.ini >/dev/null 2>&1 && "$BIN" sweep sw.ini >sw.txt 2>&1 &&
  grep -q '2 done before, 0 to resume, 0 to start' sw.txt &&
  ok "a sweep from --init keeps its finished jobs" || bad "sweep with init: $(head -3 sw.txt)"

"$BIN" init "${g[@]}" --kind core --out core.npy 2>err.txt
code=$?
[ $code -eq 2 ] && one_error_line err.txt "exists; add --force" && ok "drumca init keeps an existing file" ||
  bad "drumca init over a file: exit $code"
ln -s "$WORK/victim.txt" linked.npy && echo keep >victim.txt
"$BIN" init "${g[@]}" --kind core --out linked.npy --force 2>err.txt
code=$?
[ $code -eq 2 ] && one_error_line err.txt "symbolic link" && [ "$(cat victim.txt)" = keep ] &&
  ok "drumca init writes through no link" || bad "drumca init --out a link: exit $code $(cat err.txt)"
"$BIN" init "${g[@]}" --kind sine --amplitude 0.6 --out x.npy 2>err.txt
[ $? -eq 2 ] && one_error_line err.txt "amplitude = 0.6 is out of range" && [ ! -e x.npy ] &&
  ok "drumca init: an amplitude out of range refused" || bad "amplitude 0.6: $(cat err.txt)"
"$BIN" init --kind core 2>err.txt
[ $? -eq 2 ] && one_error_line err.txt "needs --kind" && ok "drumca init needs --out" ||
  bad "drumca init without --out: $(cat err.txt)"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
