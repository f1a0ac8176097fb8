#!/usr/bin/env bash
# The device check in one go: build Kokkos 4.5.01 with CUDA (from ../shared/vendor-src/ or the
# tarball given), LAMMPS with KOKKOS and the plugin's kk styles against it (cmake/setup.sh), run
# tests/test_kokkos.py on the device, then bench/bench_device.py (the Table-2 box at about 10^4,
# 10^5 and 10^6 spheres against gran/hooke/history/kk).  Its table goes to bench/device-<backend>-<host>.md.
#
#   bench/gpu.sh [--kokkos TARBALL] [--build DIR] [--backend cuda|openmp] [--quick]
#
# --backend openmp runs the same steps on the host's threads (a CPU check of this script: tests
# with 2 threads, the bench at 1728 and 13 824 spheres); --quick only builds and runs the tests.
# The build folder defaults to build-<backend> beside build/ (a CUDA Kokkos cannot share one with
# the OpenMP build); a second call reuses everything built.  Wall time on a 16-core host with one
# GPU: the first build is most of it.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
kokkos=${KOKKOS_SOURCE:-$ROOT/../shared/vendor-src/kokkos-4.5.01.tar.xz}
backend=""
build=""
quick=0
die() { printf 'gpu.sh: ERROR: %s\n' "$*" >&2; exit 1; }
while [ $# -gt 0 ]; do
  case $1 in
    --kokkos) kokkos=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --backend) backend=$2; shift 2 ;;
    --quick) quick=1; shift ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) die "unknown argument $1 (see --help)" ;;
  esac
done
if [ -z "$backend" ]; then
  command -v nvcc >/dev/null && nvidia-smi -L >/dev/null 2>&1 && backend=cuda || backend=openmp
fi
case $backend in cuda|openmp) ;; *) die "--backend $backend: give cuda or openmp" ;; esac
[ -e "$kokkos" ] || die "no Kokkos source at $kokkos: give --kokkos PATH (Kokkos 4.5.01, a tarball or a source tree)"
build=${build:-$ROOT/build-$backend}
if [ -f "$build/kokkos/lib/cmake/Kokkos/KokkosConfigCommon.cmake" ]; then
  want=$([ "$backend" = cuda ] && echo CUDA || echo OPENMP)
  grep -q "Kokkos_DEVICES.*$want" "$build/kokkos/lib/cmake/Kokkos/KokkosConfigCommon.cmake" ||
    die "$build holds a Kokkos without $want: give another --build folder"
fi

start=$SECONDS
BUILD_DIR=$build KOKKOS_SOURCE=$kokkos KOKKOS_BACKEND=$backend bash "$ROOT/cmake/setup.sh"
echo "gpu.sh: built in $((SECONDS - start)) s"
# shellcheck disable=SC1091
source "$build/env.sh"
if [ "$backend" = cuda ]; then
  export LUDING_KOKKOS_ARGS="-k on g 1 -sf kk -pk kokkos newton off neigh half"
  device=gpu sizes=(13824 110592 884736)
else
  export LUDING_KOKKOS_ARGS="-k on t 2 -sf kk -pk kokkos newton off neigh half"
  device=threads sizes=(1728 13824)
fi
export LUDING_REQUIRE_KOKKOS=1
(cd "$ROOT" && python -m pytest -q tests/test_kokkos.py)
echo "gpu.sh: tests done at $((SECONDS - start)) s"
[ "$quick" = 1 ] && exit 0
out=$ROOT/bench/device-$backend-$(hostname -s).md
(cd "$ROOT" && python bench/bench_device.py --device "$device" --sizes "${sizes[@]}" --out "$out")
echo "gpu.sh: done in $((SECONDS - start)) s; table in $out"
