#!/usr/bin/env bash
# Runs inputs/liggghts/in.compress_liggghts (LIGGGHTS 3.8.0) into an output folder,
# in the run-folder layout of inputs/run_compress.sh.
#
#   inputs/liggghts/run_liggghts.sh [OUT] [--quick] [--model luding|hysteresis] [--torsion on|off]
#                                   [--seed S] [--start-dump DUMP] [-var NAME VALUE ...]
#
#   OUT          output folder (default runs/liggghts); gets log.liggghts, provenance.json,
#                start.data
#   --quick      N = 6 (216 spheres), g_r = 2, disordering 0.02 (about 10 s)
#   --model      luding (default: model luding tangential tan_luding rolling_friction luding)
#                or hysteresis (model hooke/hysteresis tangential history rolling_friction epsd2)
#   --torsion    luding only: rolling_friction luding torsion on/off (default off)
#   --seed S     velocity seed of the start state (default 4711)
#   --start-dump start from a LAMMPS dump (id type x y z radius vx vy vz), e.g. the
#                dump.disorder.lammpstrj of inputs/run_compress.sh (then use -var tdis 0)
#   -var ...     any knob of the deck (mu, mur, gr, numax, dt, chunk, nthermo, N, ...)
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
BUILD_DIR=${BUILD_DIR:-$ROOT/build}
# shellcheck disable=SC1091
[ -f "$BUILD_DIR/env.sh" ] && source "$BUILD_DIR/env.sh"
PY=${PYTHON:-$(command -v python3)}
[ -x "$BUILD_DIR/venv/bin/python" ] && PY="$BUILD_DIR/venv/bin/python"

exact="inputs/liggghts/run_liggghts.sh"
for a in "$@"; do exact+=" $(printf '%q' "$a")"; done

out="" model=luding torsion=off seed=4711 dump="" N=12 vars=()
declare -A kv=([mu]=1 [mur]=0.1 [gr]=0.2 [numax]=0.75 [dt]=2e-6 [tdis]=0.1 [chunk]=10000 [nthermo]=2000 [skin]=2e-4)
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) N=6; kv[gr]=2; kv[tdis]=0.02; shift ;;
    --model) model=$2; shift 2 ;;
    --torsion) torsion=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --start-dump) dump=$2; shift 2 ;;
    -var)
      [ $# -ge 3 ] || { echo "run_liggghts.sh: -var needs NAME VALUE" >&2; exit 2; }
      if [ "$2" = N ]; then N=$3; else kv[$2]=$3; fi; shift 3 ;;
    -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
    -*) echo "run_liggghts.sh: unknown option $1" >&2; exit 2 ;;
    *) [ -z "$out" ] || { echo "run_liggghts.sh: one output folder only" >&2; exit 2; }
       out=$1; shift ;;
  esac
done
case "$model" in luding|hysteresis) ;; *) echo "run_liggghts.sh: --model luding|hysteresis" >&2; exit 2 ;; esac
case "$torsion" in on|off) ;; *) echo "run_liggghts.sh: --torsion on|off" >&2; exit 2 ;; esac
command -v liggghts >/dev/null || { echo "run_liggghts.sh: liggghts not found (apt-get install liggghts)" >&2; exit 1; }
out=${out:-$ROOT/runs/liggghts}
mkdir -p "$out"
out=$(cd "$out" && pwd)
cd "$ROOT"

if [ -n "$dump" ]; then
  "$PY" inputs/liggghts/write_data.py "$out/start.data" --from-dump "$dump"
else
  "$PY" inputs/liggghts/write_data.py "$out/start.data" --N "$N" --seed "$seed"
fi
for k in "${!kv[@]}"; do vars+=(-var "$k" "${kv[$k]}"); done

version=$(liggghts -h 2>/dev/null | sed -n 's/^LIGGGHTS (\(.*\))$/\1/p' | head -1 || true)
commit=$(git -C "$ROOT" rev-parse HEAD 2>/dev/null || echo unknown)
dirty=$(git -C "$ROOT" status --porcelain --untracked-files=no 2>/dev/null | wc -l)
equivalent="liggghts -in inputs/liggghts/in.compress_liggghts -var out $out -var data $out/start.data -var model $model -var torsion $torsion -var N $N ${vars[*]}"
"$PY" - "$out/provenance.json" "$model" "$torsion" "$N" "$seed" "$version" "$commit" "$dirty" \
       "$exact" "$equivalent" "${dump:-}" "${kv[mu]}" "${kv[mur]}" "${kv[gr]}" "${kv[numax]}" \
       "${kv[dt]}" "${kv[tdis]}" "${kv[chunk]}" "${kv[nthermo]}" "${kv[skin]}" <<'EOF'
import json, math, sys
(path, model, torsion, N, seed, version, commit, dirty, cmd, equiv, dump,
 mu, mur, gr, numax, dt, tdis, chunk, nthermo, skin) = sys.argv[1:]
N = int(N)
paper = {"a0": 5e-4, "rho": 2000, "k1": 20, "k2": 100, "k": 100, "kc": 100, "phi_f": 0.05,
         "gamma_n": 2e-4, "k_t": 20, "gamma_t": 5e-5, "k_r": 20, "gamma_r": 5e-5,
         "k_o": 20, "gamma_o": 5e-5, "gamma_b": 2e-5, "gamma_br": 0.0,
         "L": 0.025 / 12 * N, "dt": float(dt), "g_r": float(gr), "disorder_time": float(tdis),
         "disorder_vrms": 0.1, "skin": float(skin)}
# paper units -> SI: t_u = 1e-6 s, x_u = 1e-2 m, m_u = 1e-6 kg
tu, xu, mu_ = 1e-6, 1e-2, 1e-6
dims = {"a0": (0, 1, 0), "rho": (1, -3, 0), "k1": (1, 0, -2), "k2": (1, 0, -2), "k": (1, 0, -2),
        "kc": (1, 0, -2), "phi_f": (0, 0, 0), "gamma_n": (1, 0, -1), "k_t": (1, 0, -2),
        "gamma_t": (1, 0, -1), "k_r": (1, 0, -2), "gamma_r": (1, 0, -1), "k_o": (1, 0, -2),
        "gamma_o": (1, 0, -1), "gamma_b": (1, 0, -1), "gamma_br": (1, 0, -1), "L": (0, 1, 0),
        "dt": (0, 0, 1), "g_r": (0, 0, -1), "disorder_time": (0, 0, 1), "disorder_vrms": (0, 1, -1),
        "skin": (0, 1, 0)}
si = {k: v * mu_ ** dims[k][0] * xu ** dims[k][1] * tu ** dims[k][2] for k, v in paper.items()}
si_units = {k: "kg^%d m^%d s^%d" % dims[k] for k in paper}
params = {"N": N, "n_particles": N ** 3, "mu": float(mu), "mu_r": float(mur), "mu_o": float(mur),
          "numax": float(numax), "seed": int(seed), "code": "LIGGGHTS", "model": model,
          "torsion": torsion, "chunk": int(chunk), "nthermo": int(nthermo)}
params.update(paper)
if model == "luding":
    pair = f"gran model luding tangential tan_luding rolling_friction luding torsion {torsion}"
else:
    pair = "gran model hooke/hysteresis tangential history rolling_friction epsd2"
doc = {
    "deck": "inputs/liggghts/in.compress_liggghts",
    "command": cmd, "equivalent_command": equiv,
    "git_commit": commit, "git_modified_files": int(dirty),
    "lammps_version": version, "program": "LIGGGHTS", "liggghts_version": version,
    "pair_style": pair, "start": dump or f"sc lattice, Gaussian velocities, seed {seed}",
    "params": params,
    "units": {"deck": "LIGGGHTS units lj with the paper's numbers (t_u = 1 us, x_u = 1 cm, m_u = 1 mg; "
                      "force 1e4 N, stiffness 1e6 kg/s^2, pressure 1e8 Pa, density 1 kg/m^3)",
              "paper": {k: paper[k] for k in dims}, "si": si, "si_units": si_units},
    "mapping": "docs/liggghts.md: LoadingStiffness = k1, UnloadingStiffness = k2/k1, "
               "coefficientAdhesionStiffness = kc/k1, coeffFrictionStiffness = kt/k1, "
               "FrictionViscosity = gamma_t/gamma_n, coeffRollingStiffness = 4 k_r/k1, "
               "coefficientRollingFriction = 2 mu_r, coefficientRestitution and "
               "coefficientRollingViscousDamping reset every chunk for constant gamma_n, gamma_r; "
               "no rotational background damping (gamma_br = 0)",
}
json.dump(doc, open(path, "w"), indent=2)
EOF
echo "[run_liggghts] liggghts -in inputs/liggghts/in.compress_liggghts ... -> $out"
liggghts -in inputs/liggghts/in.compress_liggghts -log "$out/log.liggghts" -screen none \
  -var out "$out" -var data "$out/start.data" -var model "$model" -var torsion "$torsion" \
  -var N "$N" "${vars[@]}"
grep -E "^compress_liggghts: done" "$out/log.liggghts" || true
