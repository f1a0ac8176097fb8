#!/usr/bin/env bash
# Set up everything the project needs, reusing whatever is already built:
#   system tools (apt, only when missing and only as root), the pinned LAMMPS
#   source (Debian's source archive, verified), a LAMMPS build with the
#   packages we need, the project's Python environment, the plugin, and
#   build/env.sh.  Safe to run again: each step is skipped when up to date.
#
# Environment knobs:
#   LAMMPS_SOURCE_DIR  use this LAMMPS source tree instead of the pinned one
#   LAMMPS_TARBALL     use this tarball (it is still verified) instead of the cache
#   LUDING_CACHE       where the downloaded tarball is kept (~/.cache/luding)
#   BUILD_DIR          build folder (./build)
#   JOBS               parallel build jobs (number of cores)
#   KOKKOS_SOURCE      optional: Kokkos 4.5.01, a source tarball or source tree, or an installed
#                      Kokkos (a prefix with lib/cmake/Kokkos); then also build a LAMMPS with
#                      the KOKKOS package (build/lammps-kokkos: OpenMP back end, CUDA where nvcc
#                      and a GPU are present), the plugin against it (build/plugin-kokkos)
#                      and build/lmp-kokkos ($LMP_KOKKOS in env.sh); once built, kept up to date
#   KOKKOS_BACKEND     auto (default: CUDA where nvcc and a GPU are present, else OpenMP), cuda
#                      or openmp: the back end of a Kokkos built here (bench/gpu.sh sets it)
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-$ROOT/build}
JOBS=${JOBS:-$(nproc 2>/dev/null || echo 2)}
LUDING_CACHE=${LUDING_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/luding}

LAMMPS_DEB_VERSION=20250204+dfsg.1-2
LAMMPS_TARBALL_NAME=lammps_20250204+dfsg.1.orig.tar.xz
LAMMPS_TARBALL_SIZE=132367436
LAMMPS_TARBALL_SHA256=3671165bd52fad36734e0a9136c5bc5ecb225e03988f8c89aa13366a8b53b1c7

say() { printf '[setup] %s\n' "$*"; }
die() { printf '[setup] ERROR: %s\n' "$*" >&2; exit 1; }

# ---------------------------------------------------------------- system tools
ensure_system_tools() {
  local missing=()
  command -v cmake   >/dev/null || missing+=(cmake)
  command -v g++     >/dev/null || missing+=(g++)
  command -v mpicxx  >/dev/null || missing+=(libopenmpi-dev)
  command -v mpirun  >/dev/null || missing+=(openmpi-bin)
  command -v xz      >/dev/null || missing+=(xz-utils)
  command -v ccache  >/dev/null || missing+=(ccache)
  command -v liggghts >/dev/null || missing+=(liggghts)
  # LAMMPS' own force-style test harness (tests/harness): googletest's sources and libyaml
  [ -f /usr/src/googletest/CMakeLists.txt ] || missing+=(googletest)
  command -v pkg-config >/dev/null || missing+=(pkg-config)
  pkg-config --exists yaml-0.1 2>/dev/null || missing+=(libyaml-dev)
  python3 -c 'import venv, ensurepip' 2>/dev/null || missing+=(python3-venv)
  [ ${#missing[@]} -eq 0 ] && return 0
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    say "installing system packages: ${missing[*]}"
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q "${missing[@]}" >/dev/null 2>&1 ||
      { apt-get update -q >/dev/null && DEBIAN_FRONTEND=noninteractive apt-get install -y -q "${missing[@]}" >/dev/null; } ||
      die "apt-get install ${missing[*]} failed"
  else
    # liggghts and ccache are optional for a user build; the rest is not
    local required=()
    for p in "${missing[@]}"; do
      case $p in liggghts|ccache|googletest|pkg-config|libyaml-dev) say "note: $p not found (optional)";; *) required+=("$p");; esac
    done
    [ ${#required[@]} -eq 0 ] || die "missing system packages: ${required[*]} (install them, e.g. with apt-get, then rerun)"
  fi
}

# ------------------------------------------------------------- LAMMPS tarball
verify_tarball() {
  local f=$1
  [ -f "$f" ] || die "LAMMPS tarball not found: $f"
  local size
  size=$(stat -c %s "$f")
  [ "$size" = "$LAMMPS_TARBALL_SIZE" ] ||
    die "LAMMPS tarball $f has $size bytes, expected $LAMMPS_TARBALL_SIZE: corrupted or incomplete download; delete it and rerun"
  local sum
  sum=$(sha256sum "$f" | cut -d' ' -f1)
  [ "$sum" = "$LAMMPS_TARBALL_SHA256" ] ||
    die "LAMMPS tarball $f has sha256 $sum, expected $LAMMPS_TARBALL_SHA256: corrupted; delete it and rerun"
}

# Debian 13 carries the pinned LAMMPS; the machine may list only binary
# entries of an older release, so add a deb-src entry for trixie that reuses
# the URIs and key of the existing entry (no host is named here).
add_trixie_source_entry() {
  local list=/etc/apt/sources.list.d/luding-trixie-src.sources
  [ -f "$list" ] && return 0
  local base=/etc/apt/sources.list.d/debian.sources
  [ -f "$base" ] || die "cannot add a deb-src entry: $base not found; download $LAMMPS_TARBALL_NAME yourself and set LAMMPS_TARBALL"
  local uris signed
  uris=$(awk '/^URIs:/{print $2; exit}' "$base")
  signed=$(awk '/^Signed-By:/{print $2; exit}' "$base")
  [ -n "$uris" ] || die "no URIs line in $base"
  printf 'Types: deb-src\nURIs: %s\nSuites: trixie\nComponents: main\nSigned-By: %s\n' "$uris" "$signed" >"$list"
  apt-get update -q >/dev/null
}

fetch_tarball() {
  local f=$LUDING_CACHE/$LAMMPS_TARBALL_NAME
  if [ -n "${LAMMPS_TARBALL:-}" ]; then
    verify_tarball "$LAMMPS_TARBALL"
    TARBALL=$LAMMPS_TARBALL
    return
  fi
  if [ ! -f "$f" ]; then
    [ "$(id -u)" = 0 ] || die "$f is missing; as a normal user download it (apt-get source --download-only lammps=$LAMMPS_DEB_VERSION) or set LAMMPS_TARBALL or LAMMPS_SOURCE_DIR"
    add_trixie_source_entry
    mkdir -p "$LUDING_CACHE"
    say "downloading LAMMPS source package $LAMMPS_DEB_VERSION from Debian's source archive"
    # the .dsc may be missing from the archive; the orig tarball is all we need
    (cd "$LUDING_CACHE" && apt-get source --download-only "lammps=$LAMMPS_DEB_VERSION" >/dev/null 2>&1) || true
  fi
  verify_tarball "$f"
  TARBALL=$f
}

unpack_lammps() {
  if [ -n "${LAMMPS_SOURCE_DIR:-}" ]; then
    [ -f "$LAMMPS_SOURCE_DIR/src/lammps.h" ] || die "LAMMPS_SOURCE_DIR=$LAMMPS_SOURCE_DIR is not a LAMMPS source tree (no src/lammps.h)"
    [ -d "$LAMMPS_SOURCE_DIR/src/PLUGIN" ] || die "LAMMPS_SOURCE_DIR=$LAMMPS_SOURCE_DIR has no PLUGIN package (LAMMPS too old?)"
    LAMMPS_SRC=$(cd "$LAMMPS_SOURCE_DIR" && pwd)
    return
  fi
  LAMMPS_SRC=$BUILD_DIR/lammps-src
  [ -f "$LAMMPS_SRC/.unpacked-$LAMMPS_TARBALL_SHA256" ] && return
  fetch_tarball
  say "unpacking $(basename "$TARBALL")"
  rm -rf "$LAMMPS_SRC" && mkdir -p "$LAMMPS_SRC"
  tar -xJf "$TARBALL" -C "$LAMMPS_SRC" --strip-components=1
  touch "$LAMMPS_SRC/.unpacked-$LAMMPS_TARBALL_SHA256"
}

# ----------------------------------------------------------- Python environment
ensure_venv() {
  local venv=$BUILD_DIR/venv req=$ROOT/cmake/python-requirements.txt
  [ -x "$venv/bin/python" ] || { say "creating $venv"; python3 -m venv "$venv"; }
  local stamp=$venv/.requirements-$(sha256sum "$req" "$ROOT/analysis/pyproject.toml" | sha256sum | cut -c1-16)
  if [ ! -f "$stamp" ]; then
    say "installing Python packages into $venv"
    "$venv/bin/python" -m pip install -q --upgrade pip
    "$venv/bin/python" -m pip install -q -r "$req"
    "$venv/bin/python" -m pip install -q --no-deps -e "$ROOT/analysis"
    rm -f "$venv"/.requirements-* && touch "$stamp"
  fi
  PYTHON=$venv/bin/python
}

# ----------------------------------------------------------------------- LAMMPS
build_lammps() {
  local bld=$BUILD_DIR/lammps
  local launcher=()
  command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  if [ ! -f "$bld/Makefile" ]; then
    say "configuring LAMMPS in $bld"
    cmake -S "$LAMMPS_SRC/cmake" -B "$bld" -DCMAKE_BUILD_TYPE=Release \
      -DBUILD_SHARED_LIBS=on -DBUILD_MPI=on -DBUILD_OMP=on -DLAMMPS_EXCEPTIONS=on \
      -DPKG_GRANULAR=on -DPKG_PLUGIN=on -DPKG_OPENMP=on -DPKG_EXTRA-FIX=on \
      -DWITH_JPEG=off -DWITH_PNG=off -DWITH_FFMPEG=off \
      -DPython_EXECUTABLE="$PYTHON" "${launcher[@]}" >"$BUILD_DIR/lammps-configure.log" 2>&1 ||
      die "LAMMPS configuration failed, see $BUILD_DIR/lammps-configure.log"
  fi
  say "building LAMMPS (nothing is recompiled when up to date)"
  cmake --build "$bld" -j "$JOBS" >"$BUILD_DIR/lammps-build.log" 2>&1 ||
    die "LAMMPS build failed, see $BUILD_DIR/lammps-build.log"
  # the Python module carries a copy of liblammps.so: reinstall when it changed
  local lib=$bld/liblammps.so stamp=$BUILD_DIR/venv/.lammps-python
  if [ ! -f "$stamp" ] || [ "$lib" -nt "$stamp" ]; then
    say "installing LAMMPS' Python module into the virtual environment"
    "$PYTHON" -m pip install -q wheel setuptools build >/dev/null
    (cd "$bld" && cmake --build . --target install-python) >"$BUILD_DIR/lammps-python.log" 2>&1 ||
      die "installing LAMMPS' Python module failed, see $BUILD_DIR/lammps-python.log"
    touch "$stamp"
  fi
  LMP=$bld/lmp
}

# ------------------------------------------- LAMMPS' force-style test harness
# test_pair_style of LAMMPS' unittest/force-styles against the LAMMPS just built (tests/harness);
# skipped, with a note, where googletest's sources or libyaml are missing (a user without root)
build_harness() {
  local bld=$BUILD_DIR/harness
  HARNESS=""
  if [ ! -f /usr/src/googletest/CMakeLists.txt ] || ! pkg-config --exists yaml-0.1 2>/dev/null; then
    say "note: LAMMPS' test harness not built (needs googletest and libyaml-dev): its CTest cases are left out"
    return 0
  fi
  local launcher=()
  command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  if [ ! -f "$bld/Makefile" ]; then
    say "configuring LAMMPS' test harness in $bld"
    cmake -S "$ROOT/tests/harness" -B "$bld" -DLAMMPS_SOURCE_DIR="$LAMMPS_SRC" \
      -DLAMMPS_LIBRARY="$BUILD_DIR/lammps/liblammps.so" "${launcher[@]}" >"$BUILD_DIR/harness-configure.log" 2>&1 ||
      die "harness configuration failed, see $BUILD_DIR/harness-configure.log"
  fi
  say "building LAMMPS' test harness"
  cmake --build "$bld" -j "$JOBS" --target test_pair_style >"$BUILD_DIR/harness-build.log" 2>&1 ||
    die "harness build failed, see $BUILD_DIR/harness-build.log"
  HARNESS=$bld
}

# ----------------------------------------------------------------------- plugin
build_plugin() {
  local bld=$BUILD_DIR/plugin
  local launcher=()
  command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  if [ ! -f "$bld/Makefile" ] || ! grep -q "^LAMMPS_SOURCE_DIR:PATH=$LAMMPS_SRC\$" "$bld/CMakeCache.txt" ||
     ! grep -q "^LUDING_HARNESS_DIR:PATH=$HARNESS\$" "$bld/CMakeCache.txt"; then
    say "configuring the plugin in $bld"
    rm -rf "$bld"
    cmake -S "$ROOT/plugin" -B "$bld" -DCMAKE_BUILD_TYPE=Release -DLAMMPS_SOURCE_DIR="$LAMMPS_SRC" \
      -DLUDING_TESTS=on -DLAMMPS_BINARY="$LMP" -DLUDING_PYTHON="$PYTHON" -DLUDING_HARNESS_DIR="$HARNESS" \
      "${launcher[@]}" >"$BUILD_DIR/plugin-configure.log" 2>&1 ||
      die "plugin configuration failed, see $BUILD_DIR/plugin-configure.log"
  fi
  say "building the plugin"
  cmake --build "$bld" -j "$JOBS" >"$BUILD_DIR/plugin-build.log" 2>&1 ||
    { tail -30 "$BUILD_DIR/plugin-build.log" >&2; die "plugin build failed, see $BUILD_DIR/plugin-build.log"; }
}

# ----------------------------------------------- optional: KOKKOS (issue 28)
KOKKOS_VERSION=4.5.01

# Kokkos from KOKKOS_SOURCE: an installation is used as it is; a tarball or source tree is
# built once into $BUILD_DIR/kokkos (shared libraries: liblammps.so and the plugin share one
# Kokkos runtime)
ensure_kokkos() {
  local src=$KOKKOS_SOURCE prefix=$BUILD_DIR/kokkos d
  for d in "$src/lib/cmake/Kokkos" "$src/lib64/cmake/Kokkos"; do
    [ -f "$d/KokkosConfig.cmake" ] && { KOKKOS_DIR=$d; return; }
  done
  if [ -f "$src" ]; then
    local sum stamp
    sum=$(sha256sum "$src" | cut -c1-16)
    stamp=$BUILD_DIR/kokkos-src/.unpacked-$sum
    if [ ! -f "$stamp" ]; then
      say "unpacking $(basename "$src")"
      rm -rf "$BUILD_DIR/kokkos-src" && mkdir -p "$BUILD_DIR/kokkos-src"
      tar -xf "$src" -C "$BUILD_DIR/kokkos-src" --strip-components=1 || die "KOKKOS_SOURCE=$src: cannot unpack"
      touch "$stamp"
    fi
    src=$BUILD_DIR/kokkos-src
  fi
  [ -f "$src/CMakeLists.txt" ] && grep -q 'Kokkos_VERSION_MAJOR 4' "$src/CMakeLists.txt" ||
    die "KOKKOS_SOURCE=$KOKKOS_SOURCE is not a Kokkos source tarball, source tree or installation"
  grep -q 'Kokkos_VERSION_MINOR 5' "$src/CMakeLists.txt" && grep -q 'Kokkos_VERSION_PATCH 1' "$src/CMakeLists.txt" ||
    die "KOKKOS_SOURCE=$KOKKOS_SOURCE is not Kokkos $KOKKOS_VERSION (LAMMPS 4 Feb 2025 needs exactly that)"
  local backend=(-DKokkos_ENABLE_OPENMP=on) want=${KOKKOS_BACKEND:-auto}
  case $want in
    auto) command -v nvcc >/dev/null && nvidia-smi -L >/dev/null 2>&1 && want=cuda || want=openmp ;;
    cuda) command -v nvcc >/dev/null || die "KOKKOS_BACKEND=cuda: no nvcc on PATH (the CUDA toolkit is needed)" ;;
    openmp) ;;
    *) die "KOKKOS_BACKEND=$want: give auto, cuda or openmp" ;;
  esac
  if [ "$want" = cuda ]; then
    backend+=(-DKokkos_ENABLE_CUDA=on -DKokkos_ENABLE_CUDA_LAMBDA=on -DCMAKE_CXX_COMPILER="$src/bin/nvcc_wrapper")
    say "Kokkos with the CUDA back end (and OpenMP on the host)"
  fi
  if [ ! -f "$prefix/lib/cmake/Kokkos/KokkosConfig.cmake" ]; then
    say "building Kokkos $KOKKOS_VERSION into $prefix"
    cmake -S "$src" -B "$BUILD_DIR/kokkos-build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$prefix" \
      -DCMAKE_INSTALL_LIBDIR=lib -DBUILD_SHARED_LIBS=on -DCMAKE_CXX_STANDARD=17 "${backend[@]}" \
      "${KOKKOS_LAUNCHER[@]}" >"$BUILD_DIR/kokkos-configure.log" 2>&1 ||
      die "Kokkos configuration failed, see $BUILD_DIR/kokkos-configure.log"
    cmake --build "$BUILD_DIR/kokkos-build" -j "$JOBS" --target install >"$BUILD_DIR/kokkos-build.log" 2>&1 ||
      die "Kokkos build failed, see $BUILD_DIR/kokkos-build.log"
  fi
  KOKKOS_DIR=$prefix/lib/cmake/Kokkos
}

# a second LAMMPS with the KOKKOS package and only the packages the styles need
build_lammps_kokkos() {
  local bld=$BUILD_DIR/lammps-kokkos
  if [ ! -f "$bld/Makefile" ]; then
    say "configuring LAMMPS with KOKKOS in $bld"
    cmake -S "$LAMMPS_SRC/cmake" -B "$bld" -DCMAKE_BUILD_TYPE=Release \
      -DBUILD_SHARED_LIBS=on -DBUILD_MPI=on -DBUILD_OMP=on -DLAMMPS_EXCEPTIONS=on \
      -DPKG_KOKKOS=on -DEXTERNAL_KOKKOS=on -DKokkos_DIR="$KOKKOS_DIR" \
      -DPKG_GRANULAR=on -DPKG_PLUGIN=on -DPKG_EXTRA-FIX=on \
      -DWITH_JPEG=off -DWITH_PNG=off -DWITH_FFMPEG=off "${KOKKOS_LAUNCHER[@]}" >"$BUILD_DIR/lammps-kokkos-configure.log" 2>&1 ||
      die "LAMMPS (KOKKOS) configuration failed, see $BUILD_DIR/lammps-kokkos-configure.log"
  fi
  say "building LAMMPS with KOKKOS (nothing is recompiled when up to date)"
  cmake --build "$bld" -j "$JOBS" >"$BUILD_DIR/lammps-kokkos-build.log" 2>&1 ||
    die "LAMMPS (KOKKOS) build failed, see $BUILD_DIR/lammps-kokkos-build.log"
}

# the plugin again, against the KOKKOS LAMMPS: its CPU styles and the kk ones
build_plugin_kokkos() {
  local bld=$BUILD_DIR/plugin-kokkos
  if [ ! -f "$bld/Makefile" ]; then
    say "configuring the plugin's KOKKOS build in $bld"
    cmake -S "$ROOT/plugin" -B "$bld" -DCMAKE_BUILD_TYPE=Release -DLAMMPS_SOURCE_DIR="$LAMMPS_SRC" \
      -DLUDING_OPENMP=off -DLUDING_KOKKOS=on -DKokkos_DIR="$KOKKOS_DIR" "${KOKKOS_LAUNCHER[@]}" \
      >"$BUILD_DIR/plugin-kokkos-configure.log" 2>&1 ||
      die "plugin (KOKKOS) configuration failed, see $BUILD_DIR/plugin-kokkos-configure.log"
  fi
  say "building the plugin's KOKKOS styles"
  cmake --build "$bld" -j "$JOBS" >"$BUILD_DIR/plugin-kokkos-build.log" 2>&1 ||
    { tail -30 "$BUILD_DIR/plugin-kokkos-build.log" >&2; die "plugin (KOKKOS) build failed, see $BUILD_DIR/plugin-kokkos-build.log"; }
}

setup_kokkos() {
  # once built, kept up to date without being named again
  [ -z "${KOKKOS_SOURCE:-}" ] && [ -f "$BUILD_DIR/kokkos/lib/cmake/Kokkos/KokkosConfig.cmake" ] &&
    KOKKOS_SOURCE=$BUILD_DIR/kokkos
  [ -n "${KOKKOS_SOURCE:-}" ] || return 0
  KOKKOS_LAUNCHER=()
  command -v ccache >/dev/null && KOKKOS_LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  ensure_kokkos
  build_lammps_kokkos
  build_plugin_kokkos
  # the KOKKOS lmp with its own liblammps, Kokkos and plugin (env.sh's are the CPU build's)
  cat >"$BUILD_DIR/lmp-kokkos" <<EOF
#!/usr/bin/env bash
# LAMMPS with the KOKKOS package and the plugin built for it: run as lmp (-k on -sf kk ...)
export LD_LIBRARY_PATH="$BUILD_DIR/lammps-kokkos:$BUILD_DIR/kokkos/lib\${LD_LIBRARY_PATH:+:\$LD_LIBRARY_PATH}"
export LAMMPS_PLUGIN_PATH="$BUILD_DIR/plugin-kokkos"
exec "$BUILD_DIR/lammps-kokkos/lmp" "\$@"
EOF
  chmod +x "$BUILD_DIR/lmp-kokkos"
  echo "export LMP_KOKKOS=\"$BUILD_DIR/lmp-kokkos\"" >>"$BUILD_DIR/env.sh"
}

write_env() {
  cat >"$BUILD_DIR/env.sh" <<EOF
# source this file: puts the project's LAMMPS, MPI, LIGGGHTS and Python on PATH
export PATH="$BUILD_DIR/lammps:$BUILD_DIR/venv/bin:\$PATH"
export LAMMPS_PLUGIN_PATH="$BUILD_DIR/plugin"
export LD_LIBRARY_PATH="$BUILD_DIR/lammps\${LD_LIBRARY_PATH:+:\$LD_LIBRARY_PATH}"
export LUDING_ROOT="$ROOT"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1
EOF
}

main() {
  mkdir -p "$BUILD_DIR"
  # let ccache reuse objects across clones of the project (paths relative to it)
  export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$ROOT} CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-true}
  ensure_system_tools
  unpack_lammps
  ensure_venv
  build_lammps
  build_harness
  build_plugin
  write_env
  setup_kokkos
  say "ready: source $BUILD_DIR/env.sh"
}

# `setup.sh verify FILE` only checks a tarball (used by the tests)
if [ "${1:-}" = verify ]; then verify_tarball "$2"; say "$2: ok"; exit 0; fi
main "$@"
