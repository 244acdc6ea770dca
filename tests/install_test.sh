#!/bin/sh
# drumca as a library others build on: `cmake --install` of the build into
# a fresh prefix, then the examples built against that prefix alone
# (pkg-config, find_package), the C one shared and static, the C++ one
# (examples/cpp) shared, and run; every header compiled alone as C and as
# C++, every declared symbol linked from C++; the program, the man page and
# the shared library's SONAME; the completion scripts; the reference pages
# and the example sweep specs; what the libraries need (ldd: no MPI in
# libdrumca or the Python module, no FFTW in the kissfft build);
# libdrumca_mpi through drumca_mpi.pc and its CMake target.
#
# usage: install_test.sh CMAKE BUILD_DIR SOURCE_DIR WORK_DIR
# Environment: DRUMCA_SAN_FLAGS, compiler flags every example is built
# with (the sanitizer build's -fsanitize=..., as its libdrumca.so needs);
# DRUMCA_FFT, the build's FFT library (fftw when unset).
set -eu

CMAKE=$1
BUILD=$2
SRC=$3
WORK=$4
SAN=${DRUMCA_SAN_FLAGS:-}

fail() {
  echo "install_test: FAIL: $*" >&2
  exit 1
}
note() { echo "install_test: $*"; }

rm -rf "$WORK"
mkdir -p "$WORK"
P=$WORK/prefix

# ------------------------------------------------------------ the install --
"$CMAKE" --install "$BUILD" --prefix "$P" >"$WORK/install.log" 2>&1 ||
  { cat "$WORK/install.log" >&2; fail "cmake --install exited $?"; }

# The library directory (GNUInstallDirs' lib, or lib/<multiarch>).
SO0=$(find "$P" -name libdrumca.so.0 | head -n 1)
[ -n "$SO0" ] || fail "no libdrumca.so.0 under $P"
LIBDIR=$(dirname "$SO0")
note "library directory ${LIBDIR#"$P"/}"

# shellcheck disable=SC2012
REAL=$(ls "$LIBDIR"/libdrumca.so.0.* 2>/dev/null | head -n 1)
if [ ! -f "$REAL" ] || [ -L "$REAL" ]; then
  fail "no versioned libdrumca.so.0.* file in $LIBDIR"
fi
[ -L "$LIBDIR/libdrumca.so.0" ] || fail "libdrumca.so.0 is not a symlink"
[ -L "$LIBDIR/libdrumca.so" ] || fail "libdrumca.so is not a symlink"
[ -f "$LIBDIR/libdrumca.a" ] || fail "no libdrumca.a in $LIBDIR"
for f in sim.h observe.h params.h lattice.h status.h version.h; do
  [ -f "$P/include/drumca/$f" ] || fail "no include/drumca/$f"
done
# include/drumca/ of the install is exactly include/drumca/ of the source
# (with the generated version.h): the folder shows the whole API.
want=$( (cd "$SRC/include/drumca" && ls ./*.h; echo ./version.h) |
  sed 's#^\./##' | sort)
have=$( (cd "$P/include/drumca" && ls) | sort)
[ "$want" = "$have" ] ||
  fail "installed headers differ from include/drumca: $(echo "$have" | tr '\n' ' ')"
# drumca.h includes every other installed header.
for h in $want; do
  [ "$h" = drumca.h ] && continue
  grep -q "^#include \"drumca/$h\"" "$P/include/drumca/drumca.h" ||
    fail "drumca/drumca.h does not include drumca/$h"
done
[ -z "$(find "$P" -name 'libdrumca_plot*')" ] ||
  fail "libdrumca_plot installed (it is internal to the program)"
# Every installed header compiles on its own (nothing it needs is left out),
# as C and as C++ (C++11, the oldest a C++ program is likely to use), and
# declares its API inside extern "C".
command -v c++ >/dev/null || fail "c++ not found"
CXXW="-Wall -Wextra -Wpedantic -Werror"
for h in "$P"/include/drumca/*.h; do
  printf '#include "drumca/%s"\n' "$(basename "$h")" >"$WORK/hdr.c"
  cp "$WORK/hdr.c" "$WORK/hdr.cpp"
  cc -std=c11 -fsyntax-only -I"$P/include" "$WORK/hdr.c" ||
    fail "include/drumca/$(basename "$h") does not compile alone"
  # shellcheck disable=SC2086
  c++ -std=c++11 $CXXW -fsyntax-only -I"$P/include" "$WORK/hdr.cpp" ||
    fail "include/drumca/$(basename "$h") does not compile alone as C++"
  grep -q '^extern "C" {$' "$h" ||
    fail "include/drumca/$(basename "$h") has no extern \"C\" block"
done
PC=$LIBDIR/pkgconfig/drumca.pc
[ -f "$PC" ] || fail "no $PC"
CMDIR=$LIBDIR/cmake/drumca
for f in drumcaConfig.cmake drumcaConfigVersion.cmake drumcaTargets.cmake; do
  [ -f "$CMDIR/$f" ] || fail "no ${CMDIR#"$P"/}/$f"
done
[ -x "$P/bin/drumca" ] || fail "no bin/drumca"
MAN=$P/share/man/man1/drumca.1
[ -f "$MAN" ] || fail "no share/man/man1/drumca.1"
# The completion scripts where bash-completion and zsh look, as the
# installed program writes them.
for sh in bash zsh; do
  f=$P/share/bash-completion/completions/drumca
  [ $sh = zsh ] && f=$P/share/zsh/site-functions/_drumca
  [ -f "$f" ] || fail "no ${f#"$P"/}"
  "$P/bin/drumca" completion $sh >"$WORK/completion.$sh" ||
    fail "bin/drumca completion $sh exited $?"
  cmp -s "$f" "$WORK/completion.$sh" ||
    fail "${f#"$P"/} is not what bin/drumca completion $sh writes"
done
if [ -f "$SRC/LICENSE" ]; then
  [ -f "$P/share/doc/drumca/LICENSE" ] || fail "LICENSE not installed"
fi
# The documentation and the example sweep specs the man page sends a reader
# to: every reference page of docs/ beside README.md (whose links name
# docs/X.md), every spec of scripts/sweeps/, each as in the source.
cmp -s "$SRC/README.md" "$P/share/doc/drumca/README.md" ||
  fail "share/doc/drumca/README.md is not the source's README.md"
n_docs=0
for f in "$SRC"/docs/*.md; do
  cmp -s "$f" "$P/share/doc/drumca/docs/$(basename "$f")" ||
    fail "docs/$(basename "$f") is not installed as share/doc/drumca/docs/$(basename "$f")"
  n_docs=$((n_docs + 1))
done
[ "$n_docs" -ge 10 ] || fail "only $n_docs pages in docs/"
n_specs=0
for f in "$SRC"/scripts/sweeps/*.ini; do
  cmp -s "$f" "$P/share/drumca/sweeps/$(basename "$f")" ||
    fail "scripts/sweeps/$(basename "$f") is not installed as share/drumca/sweeps/$(basename "$f")"
  n_specs=$((n_specs + 1))
done
[ -f "$P/share/drumca/sweeps/regimes.ini" ] || fail "no share/drumca/sweeps/regimes.ini"
note "share/doc/drumca/docs: $n_docs pages; share/drumca/sweeps: $n_specs specs"

# ------------------------------------------------ what the libraries need --
# The serial libdrumca and the Python module link no MPI (it is
# libdrumca_mpi's); the permissive build (DRUMCA_FFT=kissfft) links no
# FFTW, the GPL library (README, "License").
command -v ldd >/dev/null || fail "ldd not found"
FFT=${DRUMCA_FFT:-fftw}
mpi_libs='libmpi|libopen-rte|libopen-pal|libhwloc|libpmix'
ldd "$SO0" >"$WORK/ldd.txt" || fail "ldd $SO0"
! grep -Eq "$mpi_libs" "$WORK/ldd.txt" ||
  fail "libdrumca.so.0 needs MPI: $(grep -E "$mpi_libs" "$WORK/ldd.txt" | tr -s ' \t' ' ')"
note "ldd libdrumca.so.0: no MPI"
if [ "$FFT" = kissfft ]; then
  ! grep -q 'libfftw' "$WORK/ldd.txt" ||
    fail "the kissfft build's libdrumca.so.0 needs FFTW: $(grep libfftw "$WORK/ldd.txt")"
  grep -q 'libkissfft' "$WORK/ldd.txt" || fail "the kissfft build's libdrumca.so.0 needs no kissfft"
  note "ldd libdrumca.so.0: kissfft, no FFTW"
else
  grep -q 'libfftw3' "$WORK/ldd.txt" || fail "the fftw build's libdrumca.so.0 needs no libfftw3"
fi
PYMOD=$(find "$P" -name '_drumca*.so' | head -n 1)
if [ -n "$PYMOD" ]; then
  ldd "$PYMOD" >"$WORK/ldd_py.txt" || fail "ldd $PYMOD"
  ! grep -Eq "$mpi_libs" "$WORK/ldd_py.txt" ||
    fail "the Python module needs MPI: $(grep -E "$mpi_libs" "$WORK/ldd_py.txt" | tr -s ' \t' ' ')"
  if [ "$FFT" = kissfft ]; then
    ! grep -q libfftw "$WORK/ldd_py.txt" || fail "the kissfft build's Python module needs FFTW"
  fi
  note "ldd of the Python module ${PYMOD#"$P"/}: no MPI$([ "$FFT" = kissfft ] && echo ", no FFTW")"
fi

# ------------------------------------------------- SONAME and the program --
command -v readelf >/dev/null || fail "readelf not found"
readelf -d "$REAL" | grep -q 'SONAME.*\[libdrumca\.so\.0\]' ||
  fail "the SONAME of $(basename "$REAL") is not libdrumca.so.0"

VERSION=$(sed -n 's/^#define DRUMCA_VERSION "\(.*\)"$/\1/p' \
  "$P/include/drumca/version.h")
[ -n "$VERSION" ] || fail "no DRUMCA_VERSION in the installed version.h"
"$P/bin/drumca" --version >"$WORK/version.txt" ||
  fail "bin/drumca --version exited $?"
head -n 1 "$WORK/version.txt" | grep -qx "drumca $VERSION" ||
  fail "bin/drumca --version: '$(head -n 1 "$WORK/version.txt")', not 'drumca $VERSION'"
case $REAL in *".so.$VERSION") ;; *) fail "$(basename "$REAL") is not libdrumca.so.$VERSION" ;; esac

# ----------------------------------------------------------- the man page --
if command -v groff >/dev/null; then
  groff -man -Tutf8 -wall -z "$MAN" 2>"$WORK/man.err" || fail "groff exited $?"
  [ ! -s "$WORK/man.err" ] || { cat "$WORK/man.err" >&2; fail "groff warnings on drumca.1"; }
  # SEE ALSO and FILES name where the docs and the sweep specs were put.
  for s in run resume plot criteria reproduce sweep bench 'EXIT STATUS' FILES EXAMPLES \
    share/doc/drumca/docs/ share/drumca/sweeps/; do
    groff -man -Tutf8 "$MAN" 2>/dev/null | sed 's/.\x08//g' | grep -q "$s" ||
      fail "drumca.1 does not mention '$s'"
  done
  if command -v man >/dev/null; then
    man -l "$MAN" >/dev/null 2>"$WORK/man.err" || fail "man -l exited $?"
    [ ! -s "$WORK/man.err" ] || { cat "$WORK/man.err" >&2; fail "man -l warnings"; }
  fi
else
  note "SKIP the man page check: groff not installed"
fi

# The examples may use nothing of the source or build tree.
leaks() { grep -I -l -r -e "$SRC/include" -e "$BUILD/include" "$@" 2>/dev/null || true; }

# -------------------------------------------------- pkg-config, C example --
command -v pkg-config >/dev/null || fail "pkg-config not found"
export PKG_CONFIG_PATH="$LIBDIR/pkgconfig"
[ "$(pkg-config --modversion drumca)" = "$VERSION" ] ||
  fail "pkg-config --modversion drumca is not $VERSION"
FLAGS=$(pkg-config --cflags --libs drumca) || fail "pkg-config --cflags --libs drumca"
case "$FLAGS" in *"$SRC/include"* | *"$BUILD/include"* | *"-L$BUILD "*)
  fail "pkg-config flags name the source or build tree: $FLAGS" ;;
esac
note "pkg-config --cflags --libs drumca: $FLAGS"
# drumca.pc asks for no MPI (libdrumca links none).
reqs=$(pkg-config --print-requires --print-requires-private drumca) ||
  fail "pkg-config --print-requires drumca"
case " $(echo "$reqs" | tr '\n' ' ')" in *ompi* | *mpich* | *mpi-c*)
  fail "drumca.pc requires MPI: $(echo "$reqs" | tr '\n' ' ')" ;;
esac
# The MPI parts' headers are internal (a program runs over MPI through
# run.h, once it called drumca_mpi_use of drumca/mpi.h).
for h in dist.h dist_checkpoint.h; do
  [ ! -e "$P/include/drumca/$h" ] || fail "include/drumca/$h installed (it is internal)"
done

cp -R "$SRC/examples/c-pkgconfig" "$WORK/c"
# shellcheck disable=SC2086
make -s -C "$WORK/c" CC=cc CFLAGS="-std=c11 -O2 -Wall -Wextra -Werror $SAN" \
  >"$WORK/c.log" 2>&1 || { cat "$WORK/c.log" >&2; fail "make in examples/c-pkgconfig"; }
# shellcheck disable=SC2086
cc -std=c11 -O2 -Wall -Wextra -Werror $SAN -o "$WORK/c/by_hand" \
  "$WORK/c/drumca_step.c" $FLAGS || fail "cc ... \$(pkg-config --cflags --libs drumca)"

number() { grep -Eqx -- '-?[0-9]+(\.[0-9]+)?([eE][-+]?[0-9]+)?' "$1"; }

for exe in drumca_step by_hand; do
  readelf -d "$WORK/c/$exe" | grep -q 'NEEDED.*\[libdrumca\.so\.0\]' ||
    fail "$exe does not link libdrumca.so.0"
  LD_LIBRARY_PATH="$LIBDIR" "$WORK/c/$exe" >"$WORK/c/$exe.out" ||
    fail "$exe (shared, LD_LIBRARY_PATH=$LIBDIR) exited $?"
  number "$WORK/c/$exe.out" || fail "$exe printed '$(cat "$WORK/c/$exe.out")', not a number"
done
readelf -d "$WORK/c/drumca_step_static" | grep -q 'NEEDED.*libdrumca' &&
  fail "drumca_step_static needs libdrumca.so"
"$WORK/c/drumca_step_static" >"$WORK/c/static.out" || fail "drumca_step_static exited $?"
cmp -s "$WORK/c/static.out" "$WORK/c/drumca_step.out" ||
  fail "static and shared builds print different numbers"
note "C example (pkg-config): radial index $(cat "$WORK/c/drumca_step.out"), shared and static"

# The run driver from outside: the files of the installed drumca run.
LD_LIBRARY_PATH="$LIBDIR" "$WORK/c/drumca_run" "$WORK/c/run_lib" >/dev/null ||
  fail "drumca_run (the run driver, shared) exited $?"
LD_LIBRARY_PATH="$LIBDIR" "$P/bin/drumca" run --ny 40 --steps 200 \
  --snapshot-at 200 --out "$WORK/c/run_cli" >/dev/null || fail "bin/drumca run exited $?"
for f in "$WORK"/c/run_cli/*; do
  name=$(basename "$f")
  [ "$name" = run.json ] && continue
  cmp -s "$f" "$WORK/c/run_lib/$name" ||
    fail "drumca_run's $name differs from that of the installed drumca run"
done
note "C example (run.h): a whole run, the files of the installed drumca run"

# ---------------------------------------------- C++: every symbol links --
# Every function and variable of libdrumca.so that an installed header
# declares (its name followed by '(' or '[' there), taken by address from
# C++ through drumca/drumca.h and linked: a declaration without C linkage
# would name a mangled symbol the library does not have.
cat "$P"/include/drumca/*.h >"$WORK/all_headers.h"
{
  echo '#include <cstdio>'
  echo '#include "drumca/drumca.h"'
  echo 'static int kept;'
  echo 'template <class T> static void keep(T *p) { kept += p != nullptr; }'
  echo 'int main() {'
  nm -D --defined-only "$REAL" | awk '$2 ~ /^[TDBR]$/ {print $3}' | sort |
    while read -r sym; do
      if grep -Eq "(^|[^A-Za-z0-9_])$sym[[(]" "$WORK/all_headers.h"; then
        echo "  keep(&$sym);"
      fi
    done
  echo '  std::printf("%d", kept);'
  echo '  return 0;'
  echo '}'
} >"$WORK/symbols.cpp"
nsym=$(grep -c 'keep(&' "$WORK/symbols.cpp")
[ "$nsym" -ge 100 ] || fail "only $nsym public symbols found in $(basename "$REAL")"
# shellcheck disable=SC2086
c++ -std=c++11 $CXXW $SAN -o "$WORK/symbols" "$WORK/symbols.cpp" $FLAGS ||
  fail "the $nsym symbols the headers declare do not link from C++"
[ "$(LD_LIBRARY_PATH="$LIBDIR" "$WORK/symbols")" = "$nsym" ] ||
  fail "the C++ program of the $nsym symbols did not run"
note "C++: the $nsym functions and variables the headers declare link"

# The initialisers are braced lists C++11 takes as well as C.
cat >"$WORK/inits.cpp" <<'EOF_INITS'
#include "drumca/drumca.h"
int main() {
  const drumca_resume_opts o = DRUMCA_RESUME_OPTS_INIT;
  const drumca_run_hooks h = DRUMCA_RUN_HOOKS_INIT;
  const drumca_vti_meta m = DRUMCA_VTI_META_INIT;
  return (o.steps == -1 && h.stop == NULL && m.model == NULL) ? 0 : 1;
}
EOF_INITS
cp "$WORK/inits.cpp" "$WORK/inits.c"
# shellcheck disable=SC2086
c++ -std=c++11 $CXXW $SAN -o "$WORK/inits" "$WORK/inits.cpp" $FLAGS &&
  LD_LIBRARY_PATH="$LIBDIR" "$WORK/inits" || fail "the initialisers in C++"
# shellcheck disable=SC2086
cc -std=c11 -Wall -Wextra -Wpedantic -Werror $SAN -o "$WORK/inits_c" \
  "$WORK/inits.c" $FLAGS && LD_LIBRARY_PATH="$LIBDIR" "$WORK/inits_c" ||
  fail "the initialisers in C"

# ----------------------------------------------- pkg-config, C++ example --
# It prints drumca_version(), the default engine and the C example's number.
cp -R "$SRC/examples/cpp" "$WORK/cpp"
# shellcheck disable=SC2086
make -s -C "$WORK/cpp" CXX=c++ CXXFLAGS="-std=c++11 -O2 $CXXW $SAN" \
  >"$WORK/cpp.log" 2>&1 || { cat "$WORK/cpp.log" >&2; fail "make in examples/cpp"; }
readelf -d "$WORK/cpp/drumca_step" | grep -q 'NEEDED.*\[libdrumca\.so\.0\]' ||
  fail "the C++ example does not link libdrumca.so.0"
LD_LIBRARY_PATH="$LIBDIR" "$WORK/cpp/drumca_step" >"$WORK/cpp/out.txt" ||
  fail "the C++ example (pkg-config) exited $?"
printf 'drumca %s (headers %s)\nengine fast\n%s\n' "$VERSION" "$VERSION" \
  "$(cat "$WORK/c/drumca_step.out")" >"$WORK/cpp/want.txt"
cmp -s "$WORK/cpp/out.txt" "$WORK/cpp/want.txt" ||
  fail "the C++ example printed '$(cat "$WORK/cpp/out.txt")', not '$(cat "$WORK/cpp/want.txt")'"
note "C++ example (pkg-config): drumca_version() $VERSION, engine fast, the C example's number"

# ------------------------------------------------ find_package, CMake example --
CM=$WORK/cmake
"$CMAKE" -S "$SRC/examples/cmake" -B "$CM" -DCMAKE_PREFIX_PATH="$P" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_FLAGS="-Wall -Wextra -Werror $SAN" \
  -DCMAKE_EXE_LINKER_FLAGS="$SAN" -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON \
  >"$WORK/cmake.log" 2>&1 || { cat "$WORK/cmake.log" >&2; fail "configuring examples/cmake"; }
DIR=$(sed -n 's/^drumca_DIR:PATH=//p' "$CM/CMakeCache.txt")
[ "$DIR" = "$CMDIR" ] || fail "find_package(drumca) found '$DIR', not $CMDIR"
"$CMAKE" --build "$CM" >>"$WORK/cmake.log" 2>&1 ||
  { cat "$WORK/cmake.log" >&2; fail "building examples/cmake"; }
[ -z "$(leaks "$CM")" ] || fail "the CMake example's build names the source tree: $(leaks "$CM")"
readelf -d "$CM/drumca_step" | grep -q 'NEEDED.*\[libdrumca\.so\.0\]' ||
  fail "drumca::drumca did not link libdrumca.so.0"
LD_LIBRARY_PATH="$LIBDIR" "$CM/drumca_step" >"$CM/shared.out" ||
  fail "the CMake example (drumca::drumca) exited $?"
"$CM/drumca_step_static" >"$CM/static.out" ||
  fail "the CMake example (drumca::drumca_static) exited $?"
number "$CM/shared.out" || fail "the CMake example printed '$(cat "$CM/shared.out")'"
if ! cmp -s "$CM/shared.out" "$WORK/c/drumca_step.out" ||
  ! cmp -s "$CM/static.out" "$WORK/c/drumca_step.out"; then
  fail "the CMake example prints another number than the pkg-config one"
fi
note "CMake example (find_package): the same number, shared and static"

CP=$WORK/cmake-cpp
"$CMAKE" -S "$SRC/examples/cpp" -B "$CP" -DCMAKE_PREFIX_PATH="$P" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS="$CXXW $SAN" \
  -DCMAKE_EXE_LINKER_FLAGS="$SAN" -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON \
  >"$WORK/cmake-cpp.log" 2>&1 || { cat "$WORK/cmake-cpp.log" >&2; fail "configuring examples/cpp"; }
DIR=$(sed -n 's/^drumca_DIR:PATH=//p' "$CP/CMakeCache.txt")
[ "$DIR" = "$CMDIR" ] || fail "find_package(drumca) (C++) found '$DIR', not $CMDIR"
"$CMAKE" --build "$CP" >>"$WORK/cmake-cpp.log" 2>&1 ||
  { cat "$WORK/cmake-cpp.log" >&2; fail "building examples/cpp with CMake"; }
[ -z "$(leaks "$CP")" ] || fail "the C++ CMake build names the source tree: $(leaks "$CP")"
LD_LIBRARY_PATH="$LIBDIR" "$CP/drumca_step" >"$CP/out.txt" ||
  fail "the C++ example (find_package) exited $?"
cmp -s "$CP/out.txt" "$WORK/cpp/want.txt" ||
  fail "the C++ example (find_package) printed '$(cat "$CP/out.txt")'"
note "C++ example (find_package): the same lines"

# ------------------------------------------------------- libdrumca_mpi --
# In an MPI build: libdrumca_mpi.so.0 (MPI and libdrumca.so.0), its
# drumca_mpi.pc and CMake target; a program that calls drumca_mpi_use and
# runs without mpirun is one rank of one.
MPISO=$LIBDIR/libdrumca_mpi.so.0
if [ -e "$MPISO" ]; then
  [ -f "$LIBDIR/libdrumca_mpi.a" ] || fail "no libdrumca_mpi.a in $LIBDIR"
  readelf -d "$MPISO" | grep -q 'SONAME.*\[libdrumca_mpi\.so\.0\]' ||
    fail "the SONAME of libdrumca_mpi.so.0 is not libdrumca_mpi.so.0"
  ldd "$MPISO" >"$WORK/ldd_mpi.txt" || fail "ldd $MPISO"
  grep -q 'libmpi' "$WORK/ldd_mpi.txt" && grep -q 'libdrumca\.so\.0' "$WORK/ldd_mpi.txt" ||
    fail "libdrumca_mpi.so.0 does not need libmpi and libdrumca.so.0"
  note "ldd libdrumca_mpi.so.0: $(grep -Eo 'lib(mpi|drumca)\.so\.[0-9]+' "$WORK/ldd_mpi.txt" | sort -u | tr '\n' ' ')"
  [ -f "$LIBDIR/pkgconfig/drumca_mpi.pc" ] || fail "no drumca_mpi.pc"
  MFLAGS=$(pkg-config --cflags --libs drumca_mpi) || fail "pkg-config --cflags --libs drumca_mpi"
  cat >"$WORK/mpi_use.c" <<'EOF_MPI'
#include <stdio.h>

#include "drumca/drumca.h"

int main(void) {
  drumca_mpi_use();
  printf("%d %d\n", drumca_world_rank(), drumca_world_size());
  return drumca_world_active() ? 1 : 0;
}
EOF_MPI
  # shellcheck disable=SC2086
  cc -std=c11 -Wall -Wextra -Werror $SAN -o "$WORK/mpi_use" "$WORK/mpi_use.c" $MFLAGS ||
    fail "cc ... \$(pkg-config --cflags --libs drumca_mpi)"
  readelf -d "$WORK/mpi_use" | grep -q 'NEEDED.*\[libdrumca_mpi\.so\.0\]' ||
    fail "the drumca_mpi.pc program does not link libdrumca_mpi.so.0"
  [ "$(LD_LIBRARY_PATH="$LIBDIR" "$WORK/mpi_use")" = "0 1" ] ||
    fail "drumca_mpi_use without mpirun is not one rank of one"
  CMM=$WORK/cmake-mpi
  mkdir -p "$CMM/src"
  cp "$WORK/mpi_use.c" "$CMM/src/"
  cat >"$CMM/src/CMakeLists.txt" <<'EOF_CMM'
cmake_minimum_required(VERSION 3.18)
project(drumca_mpi_use LANGUAGES C)
find_package(drumca 0.1 REQUIRED)
if(NOT drumca_HAVE_MPI OR NOT TARGET drumca::drumca_mpi OR
   NOT TARGET drumca::drumca_mpi_static)
  message(FATAL_ERROR "no drumca::drumca_mpi in an MPI build")
endif()
add_executable(mpi_use mpi_use.c)
target_link_libraries(mpi_use PRIVATE drumca::drumca_mpi)
EOF_CMM
  "$CMAKE" -S "$CMM/src" -B "$CMM/build" -DCMAKE_PREFIX_PATH="$P" \
    -DCMAKE_C_FLAGS="$SAN" -DCMAKE_EXE_LINKER_FLAGS="$SAN" \
    -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON >"$WORK/cmake-mpi.log" 2>&1 &&
    "$CMAKE" --build "$CMM/build" >>"$WORK/cmake-mpi.log" 2>&1 ||
    { cat "$WORK/cmake-mpi.log" >&2; fail "building against drumca::drumca_mpi"; }
  [ "$(LD_LIBRARY_PATH="$LIBDIR" "$CMM/build/mpi_use")" = "0 1" ] ||
    fail "the drumca::drumca_mpi program is not one rank of one"
  note "libdrumca_mpi: drumca_mpi.pc and drumca::drumca_mpi link and run"
else
  [ ! -e "$LIBDIR/pkgconfig/drumca_mpi.pc" ] || fail "drumca_mpi.pc without libdrumca_mpi"
  note "no libdrumca_mpi (a build without MPI)"
fi

note "PASS"
