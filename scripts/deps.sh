#!/usr/bin/env bash
# deps.sh [build|test]: makes sure the Debian packages drumca needs are
# installed, installing the missing ones with apt-get (as root, or through
# sudo). Nothing is fetched from anywhere but Debian's archive.
set -euo pipefail
# Open MPI (libopenmpi-dev, openmpi-bin) builds the MPI parts (mpirun
# drumca run/resume/sweep); CMake leaves them out where it is missing.
# libfftw3-dev is the default build's FFT, libkissfft-dev the permissive
# build's (-DDRUMCA_FFT=kissfft, README "License"); with both, the ctest
# fft compares them.
build_pkgs=(cmake make gcc pkg-config libcmocka-dev libinih-dev libcjson-dev
  libfftw3-dev libkissfft-dev zlib1g-dev libplplot-dev plplot-driver-cairo
  libopenmpi-dev openmpi-bin)
# Tests: numpy and VTK read the outputs back; valgrind runs the CLI tests
# under memcheck; clang + libclang-rt-14-dev build the libFuzzer targets
# (scripts/fuzz.sh); clang-format checks the sources' format (ctest format);
# util-linux gives mount/unshare for the disk-fault cases;
# strace injects a kill or ENOSPC at a chosen file (tests/safety_test.sh);
# python3-dev and python3-pytest build and test the Python package (python/);
# python3-venv, -pip, -setuptools and -wheel install it with pip, offline
# (tests/pip_install_test.sh).
# python3-matplotlib runs its example (examples/python, ctest python_example).
test_pkgs=(python3-numpy python3-vtk9 valgrind clang clang-format libclang-rt-14-dev
  libomp-dev util-linux strace python3-dev python3-pytest python3-matplotlib
  python3-venv python3-pip python3-setuptools python3-wheel)
want=("${build_pkgs[@]}")
[ "${1:-build}" = test ] && want+=("${test_pkgs[@]}")

missing=()
for p in "${want[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' ||
    missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "drumca: installing Debian packages: ${missing[*]}" >&2
if [ "$(id -u)" -eq 0 ]; then
  SUDO=()
elif command -v sudo >/dev/null 2>&1; then
  SUDO=(sudo)
else
  echo "drumca: error: missing packages ${missing[*]}; run as root:" \
    "apt-get install ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
"${SUDO[@]}" apt-get update -qq
"${SUDO[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
