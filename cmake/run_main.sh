#!/usr/bin/env bash
# The main job (make run): the default case of inputs/reproduce.py in both Coulomb readings --
# the paper's Fig. 3 parameters (mu = 0.01, mu_r = 0.1) at fast growth (g_r = 0.2), N = 1728,
# with the recommended method of results/speed_accuracy (a fixed dt = 8e-6, friction springs
# advanced before the force), once with the pair style's default 'coulomb repulsive' and
# once with 'coulomb net' -- on two cores at once where there are two (NP=2: each run on two MPI
# ranks, one after the other).  Then the report (luding-analysis report): e(p) of both readings
# against the paper, both Bauer fits, one figure, and pictures of the packing.
# Output under runs/main/ (OUT=DIR to change); a finished case is not run again (delete
# runs/main to rerun it).  QUICK=1: the 216-sphere short case instead (seconds).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-$ROOT/build}
source "$BUILD_DIR/env.sh"
out=${OUT:-$ROOT/runs/main}
mkdir -p "$out"
out=$(cd "$out" && pwd)
export LUDING_RUNS=$out LUDING_RESULTS=$out/results
cd "$ROOT"

study=default
[ "${QUICK:-0}" = 1 ] && study=quick
np=${NP:-1}
ids=()
for id in $(python inputs/reproduce.py --list "$study" | awk '{print $1}'); do
  # NP=2 make run: the same cases on 2 MPI ranks (other run ids: the summation order differs)
  [ "$np" -gt 1 ] && id=${id}_np${np}
  ids+=("$id")
done
cores=$(nproc 2>/dev/null || echo 1)
echo "[run] $study case in both Coulomb readings: ${ids[*]} (inputs/reproduce.py --list $study)"
echo "[run] $(( cores >= 2 * np ? 2 : 1 )) run(s) at a time on $cores core(s), $np MPI rank(s) each"
t0=$(date +%s)
python inputs/reproduce.py "${ids[@]}" --jobs "$cores" --progress "${PROGRESS:-5}"
echo "[run] simulations and fits: $(( $(date +%s) - t0 )) s wall (a finished case is only reported again)"

report=$out/results/report
results=()
for id in "${ids[@]}"; do results+=("$out/results/$id"); done
echo
luding-analysis report "${results[@]}" --out "$report" \
  --peer results/peers/curves_liggghts_luding_torsion.csv \
  --peer-label "LIGGGHTS luding, torsion on (coulomb repulsive; fast growth at the paper's dt)"
for id in "${ids[@]}"; do
  luding-analysis packing "$out/$id" --out "$out/results/$id/figures" | sed 's/^/[run] /' \
    || echo "[run] no packing pictures for $id" >&2
done

echo
echo "[run] done in $(( $(date +%s) - t0 )) s; the report, its figure and the packing pictures:"
ls "$report"/report.txt "$report"/e_p_readings.png "$out"/results/*/figures/packing.png 2>/dev/null | sed 's|^|  |'
echo "[run] each run's log, provenance and dumps: $out/<run>/; its curves and fits: $out/results/<run>/"
