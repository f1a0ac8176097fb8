#!/usr/bin/env bash
# The main job (make run): the default compression case if the decks are there,
# else the smoke deck.  Prints where everything went.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-$ROOT/build}
source "$BUILD_DIR/env.sh"
out=${OUT:-$ROOT/runs/main}
mkdir -p "$out"
if [ -f "$ROOT/inputs/run_compress.sh" ]; then
  bash "$ROOT/inputs/run_compress.sh" "$out"
else
  echo "[run] smoke deck: 343 spheres, full Table-2 contact model, 1000 steps"
  (cd "$out" && lmp -in "$ROOT/tests/decks/in.smoke" -log "$out/log.lammps" -screen none)
  grep -A5 "^ *Step" "$out/log.lammps" | head -8
fi
echo "[run] output in $out:"
ls -1 "$out" | sed "s|^|  $out/|"
