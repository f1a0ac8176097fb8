#!/usr/bin/env bash
# Runs inputs/in.compress into an output folder, with provenance.
#
#   inputs/run_compress.sh [OUT] [--quick] [--np N] [-var NAME VALUE ...]
#
#   OUT       output folder (default runs/compress); gets log.lammps,
#             provenance.json, dump.<label>.lammpstrj, restart.numax
#   --quick   the short deck: N = 6 (216 spheres), g_r = 2 (under a minute)
#   --np N    run on N MPI ranks (mpirun -np N)
#   -var ...  any knob of the deck (see its head), e.g. -var mu 0.01 -var unload 0.6
#
# The deck writes provenance.json itself (parameters, LAMMPS version, git
# commit); this wrapper hands it the exact command line it was started with.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-$ROOT/build}
# shellcheck disable=SC1091
[ -f "$BUILD_DIR/env.sh" ] && source "$BUILD_DIR/env.sh"

exact="inputs/run_compress.sh"
for a in "$@"; do exact+=" $(printf '%q' "$a")"; done

out=""
np=1
vars=()
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) vars+=(-var N 6 -var gr 2); shift ;;
    --np) np=$2; shift 2 ;;
    -var)
      [ $# -ge 3 ] || { echo "run_compress.sh: -var needs NAME VALUE" >&2; exit 2; }
      vars+=(-var "$2" "$3"); shift 3 ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    -*) echo "run_compress.sh: unknown option $1" >&2; exit 2 ;;
    *) [ -z "$out" ] || { echo "run_compress.sh: one output folder only" >&2; exit 2; }
       out=$1; shift ;;
  esac
done
out=${out:-$ROOT/runs/compress}
mkdir -p "$out"
out=$(cd "$out" && pwd)

# JSON-safe: the deck puts the command between double quotes
cmd=${exact//\\/\/}
cmd=${cmd//\"/\'}
launch=(lmp)
[ "$np" -gt 1 ] && launch=(mpirun -np "$np" lmp)
cd "$ROOT"
echo "[run_compress] ${launch[*]} -in inputs/in.compress ... -> $out"
"${launch[@]}" -in inputs/in.compress -log "$out/log.lammps" -screen none -nocite \
  -var out "$out" -var cmd "$cmd" "${vars[@]}"
grep -E "^compress: done" "$out/log.lammps" || true
