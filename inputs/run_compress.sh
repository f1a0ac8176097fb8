#!/usr/bin/env bash
# Runs inputs/in.compress into an output folder, with provenance.
#
#   inputs/run_compress.sh [OUT] [--quick] [--np N] [--kk T] [-var NAME VALUE ...]
#
#   OUT       output folder (default runs/compress); gets log.lammps,
#             provenance.json, dump.<label>.lammpstrj, restart.numax
#   --quick   the short deck: N = 6 (216 spheres), g_r = 2 (under a minute)
#   --np N    run on N MPI ranks (mpirun -np N)
#   --kk T    run pair_style luding/kk and fix grow/kk (the KOKKOS build, $LMP_KOKKOS) with T
#             OpenMP threads per rank, or on a GPU per rank (T = gpu): -sf kk, newton off
#   --resume  continue the run in OUT from its newest restart file
#             (restart.unload.<step>, restart.numax, restart.load.<step>): the
#             log is cut at that step and appended to; give the same -var knobs
#             as at the start (inputs/reproduce.py does)
#   -var ...  any knob of the deck (see its head), e.g. -var mu 0.01 -var unload 0.6
#
# The deck writes provenance.json itself (parameters, LAMMPS version, git
# commit); this wrapper hands it the exact command line it was started with.
set -euo pipefail
# the whole script is one block: bash reads it before running it, so an edit of this file
# cannot derail a run in progress (bash otherwise reads a script as it goes)
{
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-$ROOT/build}
# shellcheck disable=SC1091
[ -f "$BUILD_DIR/env.sh" ] && source "$BUILD_DIR/env.sh"

exact="inputs/run_compress.sh"
# plain words as they are, anything else in single quotes (the command is stored in JSON,
# where the backslashes of printf %q would not survive)
for a in "$@"; do
  if [[ "$a" =~ ^[A-Za-z0-9_./=:,+-]+$ ]]; then exact+=" $a"; else exact+=" '${a//\'/}'"; fi
done

out=""
np=1
kk=""
resume=0
vars=()
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) vars+=(-var N 6 -var gr 2); shift ;;
    --np) np=$2; shift 2 ;;
    --kk)
      [ $# -ge 2 ] && [[ "$2" =~ ^([1-9][0-9]*|gpu)$ ]] || { echo "run_compress.sh: --kk needs a thread count or gpu" >&2; exit 2; }
      kk=$2; shift 2 ;;
    --resume) resume=1; shift ;;
    -var)
      [ $# -ge 3 ] || { echo "run_compress.sh: -var needs NAME VALUE" >&2; exit 2; }
      vars+=(-var "$2" "$3"); shift 3 ;;
    -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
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
logargs=(-log "$out/log.lammps")
lmp=(lmp)
if [ -n "$kk" ]; then
  [ -x "${LMP_KOKKOS:-}" ] || { echo "run_compress.sh: --kk needs the KOKKOS build (KOKKOS_SOURCE=... make setup: \$LMP_KOKKOS)" >&2; exit 2; }
  if [ "$kk" = gpu ]; then device=(g 1); else device=(t "$kk"); fi
  lmp=("$LMP_KOKKOS" -k on "${device[@]}" -sf kk -pk kokkos newton off neigh half)
fi
if [ "$resume" = 1 ]; then
  # the restart files of a stage, newest first
  steps() { ls "$out"/restart."$1".* 2>/dev/null | sed 's/.*\.//' | grep -E '^[0-9]+$' | sort -rn; }
  # a run killed while LAMMPS writes a restart file leaves it cut short: resume from the newest
  # one LAMMPS can read back
  readable() { echo "read_restart $1" | "${lmp[@]}" -log none -screen none -nocite >/dev/null 2>&1; }
  file=""
  for s in $(steps unload); do
    if readable "$out/restart.unload.$s"; then file=$out/restart.unload.$s; stage=unload; break; fi
    echo "[run_compress] $out/restart.unload.$s cannot be read (cut short?): an older one"
  done
  if [ -z "$file" ] && [ -f "$out/restart.numax" ] && [ -f "$out/restart.numax.step" ]; then
    if readable "$out/restart.numax"; then file=$out/restart.numax; stage=unload; s=$(cat "$out/restart.numax.step")
    else echo "[run_compress] $out/restart.numax cannot be read (cut short?): an older one"; fi
  fi
  if [ -z "$file" ]; then
    for s in $(steps load); do
      if readable "$out/restart.load.$s"; then file=$out/restart.load.$s; stage=load; break; fi
      echo "[run_compress] $out/restart.load.$s cannot be read (cut short?): an older one"
    done
  fi
  [ -n "$file" ] || { echo "run_compress.sh: --resume: no readable restart file in $out" >&2; exit 1; }
  echo "[run_compress] resuming from $file (step $s, stage $stage)"
  # drop thermo lines past the restart step: they are simulated again
  if [ -f "$out/log.lammps" ]; then
    awk -v S="$s" '$1 ~ /^[0-9]+$/ && NF >= 10 && $1 + 0 > S + 0 {exit} {print}' \
      "$out/log.lammps" > "$out/log.lammps.cut" && mv "$out/log.lammps.cut" "$out/log.lammps"
  fi
  vars+=(-var resume "$file" -var rstage "$stage")
  logargs=(-log none)
fi
launch=("${lmp[@]}")
# LUDING_MPIRUN: the MPI launcher (default mpirun; srun on a Slurm cluster)
launcher=${LUDING_MPIRUN:-mpirun}
if [ "$np" -gt 1 ]; then
  if [ "$(basename "$launcher")" = srun ]; then launch=("$launcher" -n "$np" "${lmp[@]}"); else launch=("$launcher" -np "$np" "${lmp[@]}"); fi
fi
cd "$ROOT"
echo "[run_compress] ${launch[*]} -in inputs/in.compress ... -> $out"
# the run reads its own copy of the deck: LAMMPS reads its input while it runs,
# so an edit of inputs/in.compress must not reach a running (or resumed) run
if [ "$resume" = 0 ] || [ ! -f "$out/in.compress" ]; then cp inputs/in.compress "$out/in.compress"; fi
"${launch[@]}" -in "$out/in.compress" "${logargs[@]}" -screen none -nocite \
  -var out "$out" -var cmd "$cmd" "${vars[@]}"
grep -E "^compress: (done|stopped)" "$out/log.lammps" || true
exit
}
