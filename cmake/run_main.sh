#!/usr/bin/env bash
# The main job (make run): the default case of inputs/reproduce.py -- the seed's Fig. 3
# parameters (mu = 0.01, mu_r = 0.1) at fast growth (g_r = 0.2), N = 1728, with the
# recommended method of results/speed_accuracy: dt = t_c/25 as the particles grow (fix
# dt/contact) and the friction springs advanced before the force (pair_style luding
# spring_update before), 0.31 M steps, about a minute on one core; its e(p) lies within
# the seed scatter of the paper's dt = 2e-6 (2.18 M steps) -- one MPI rank (NP=2: two),
# with a progress line while LAMMPS runs, then the two-branch Bauer fit, Fig. 3 and the
# comparison with the paper.
# Output under runs/main/ (OUT=DIR to change); a finished case is not run again
# (delete runs/main to rerun it).  QUICK=1: the 216-sphere short deck instead (seconds).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-$ROOT/build}
source "$BUILD_DIR/env.sh"
out=${OUT:-$ROOT/runs/main}
mkdir -p "$out"
out=$(cd "$out" && pwd)
export LUDING_RUNS=$out LUDING_RESULTS=$out/results
cd "$ROOT"

if [ "${QUICK:-0}" = 1 ]; then
  id=mu1_mur0.1_gr2_N6_s4711
else
  id=$(python inputs/reproduce.py --list default | awk '{print $1}')
  # NP=2 make run: the same case on 2 MPI ranks (another run id: summation order differs)
  if [ "${NP:-1}" -gt 1 ]; then id=${id}_np${NP}; fi
fi
echo "[run] default case $id (see inputs/reproduce.py --list default)"
t0=$(date +%s)
python inputs/reproduce.py "$id" --progress "${PROGRESS:-5}"
echo "[run] simulation and fit: $(( $(date +%s) - t0 )) s wall (a finished case is only reported again)"

res=$out/results/$id
fig=$out/results/figures
rm -rf "$fig"
python inputs/reproduce.py --figures "$id" > /dev/null || echo "[run] the figure failed" >&2
python - "$res" <<'EOF'
import json, sys
from pathlib import Path
sys.path.insert(0, "inputs")
from reproduce import e_fixed, paper_curve
from luding_analysis.paper import FIXED_PRESSURES, PAPER_BAUER
res = Path(sys.argv[1])
f = json.loads((res / "fit" / "fit.json").read_text())
info = json.loads((res / "run.json").read_text())
tw = f["two_windows"]
print(f"\n[run] two-branch Bauer fit (windows [20, 200] and [500, 2000]) of {info['id']}")
print(f"      {info['steps']} steps in {info['wall_s']:.0f} s on {info['np']} rank(s), {info['machine']['cpu']}")
print("      paper: g_r = 0.02 (slow), mu = 0.01, mu_r = 0.1; this case grows 10x faster, which the paper")
print("      says changes e by a few percent at low pressure only (see results/README.md)")
print(f"      {'':8}{'paper low':>12}{'run low':>20}{'paper high':>14}{'run high':>20}")
for n in ("e0", "hs", "ns"):
    lo, hi = tw["low"], tw["high"]
    print(f"      {n:8}{PAPER_BAUER[n][0]:>12.4g}{lo['params'][n]:>12.4g} ± {lo['stderr'][n]:<6.2g}"
          f"{PAPER_BAUER[n][1]:>14.4g}{hi['params'][n]:>12.4g} ± {hi['stderr'][n]:<6.2g}")
print(f"\n      {'p':>8}{'e paper':>10}{'e run':>10}{'diff':>9}{'e run fit':>11}")
fitted = tw["low"]["e_at"], tw["high"]["e_at"]
for p, ep, (er, wide) in zip(FIXED_PRESSURES, paper_curve(), e_fixed(res)):
    ok = er == er
    d = f"{100 * (er / ep - 1):+8.1f}%" if ok else ""
    ef = fitted[0 if p <= 316.2 else 1].get(f"{p:g}")
    print(f"      {p:>8g}{ep:>10.4f}{(f'{er:.4f}' + ('~' if wide else '')) if ok else 'n/a':>10}{d:>9}"
          f"{'' if ef is None else f'{ef:.4f}':>11}")
print("      e paper: the paper's two fitted branches (low up to p = 316, high above); e run: read off the")
print("      quasi-static data (E_k/E_p < 0.1; ~: window widened to ±15 % in ln p; n/a: no quasi-static")
print("      points there); e run fit: this run's branch fit at that p")
EOF
echo
echo "[run] wrote:"
find "$out/$id" "$res" "$fig" -maxdepth 2 -type f \( ! -name 'restart.*' \) | sort | sed 's|^|  |'
ls "$out/$id"/restart.* 2>/dev/null | sed 's|^|  |' || true
