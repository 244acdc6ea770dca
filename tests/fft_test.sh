#!/usr/bin/env bash
# fft_test.sh FFTW_DUMP KISSFFT_DUMP WORKDIR: the permissive build's
# spectrum is FFTW's within single precision (README, "License"). Both
# fft_dump programs (tests/fft_dump.c) run libdrumca's spectrum code, one on
# each FFT library, over fixed profiles of many lengths and a short run:
# every k* and band count the same, every power within 1e-4 of its
# spectrum's peak, every fitted wavelength within a relative 1e-4.
set -u
# shellcheck source=tests/lib.sh
. "$(dirname "$(realpath "$0")")/lib.sh"
WORK=$3
rm -rf "$WORK" && mkdir -p "$WORK"
"$1" >"$WORK/fftw.txt" || { echo "FAIL: $1 exited $?"; exit 1; }
"$2" >"$WORK/kissfft.txt" || { echo "FAIL: $2 exited $?"; exit 1; }
[ "$(head -n 1 "$WORK/fftw.txt")" = "fft fftw" ] &&
  [ "$(head -n 1 "$WORK/kissfft.txt")" = "fft kissfft" ] &&
  ok "each dump runs its own FFT library" ||
  bad "the dumps name $(head -n 1 "$WORK/fftw.txt") and $(head -n 1 "$WORK/kissfft.txt")"

# Exact lines: the k*, the band counts, and the keys of every number.
exact() { grep -E '^(spec|run) ' "$1"; }
keys() { awk '{ $NF = ""; print }' "$1"; }
if cmp -s <(exact "$WORK/fftw.txt") <(exact "$WORK/kissfft.txt"); then
  ok "the same k* and band counts ($(exact "$WORK/fftw.txt" | wc -l) spectra and samples)"
else
  bad "k* or band counts differ: $(diff <(exact "$WORK/fftw.txt") <(exact "$WORK/kissfft.txt") | head -n 4 | tr '\n' ' ')"
fi
cmp -s <(keys "$WORK/fftw.txt") <(keys "$WORK/kissfft.txt") &&
  ok "the same spectra, lengths and samples" || bad "the dumps list different things"

# Powers against the spectrum's peak (a power far below it carries the
# peak's rounding), wavelengths against themselves.
verdict=$(paste -d ' ' "$WORK/fftw.txt" "$WORK/kissfft.txt" | awk '
  function group() { return $1 == "power" ? $2 " " $3 : $2 }
  NR == FNR && ($1 == "power" || $1 == "runpower") {
    k = $1 " " group(); v = $(NF / 2); if (v > peak[k]) peak[k] = v; next }
  NR != FNR && ($1 == "power" || $1 == "runpower") {
    k = $1 " " group(); a = $(NF / 2); b = $NF; d = a - b; if (d < 0) d = -d
    r = peak[k] > 0 ? d / peak[k] : d
    if (r > worst) worst = r
    if (r > 1e-4) { print "apart: " $0 > "/dev/stderr"; bad = 1 } next }
  NR != FNR && $1 == "wavelength" {
    a = $(NF / 2); b = $NF; d = a - b; if (d < 0) d = -d; r = d / a
    if (r > worstL) worstL = r
    if (r > 1e-4) { print "apart: " $0 > "/dev/stderr"; bad = 1 } }
  END { printf "%s %.2g %.2g\n", bad ? "FAIL" : "ok", worst, worstL }
' - <(paste -d ' ' "$WORK/fftw.txt" "$WORK/kissfft.txt"))
case $verdict in
ok*) ok "powers within 1e-4 of the peak, wavelengths within 1e-4 (largest: ${verdict#ok })" ;;
*) bad "powers or wavelengths apart: $verdict" ;;
esac
echo "fft_test: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
