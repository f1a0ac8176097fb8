#!/usr/bin/env bash
# The cost of LAMMPS granular (the peer, inputs/contact_granular.in) against make run's method
# (fixed dt = 8e-6, springs first) on the paired study's gases: one run of each side by side, one
# per core, per seed, on a machine that has its 2 cores to itself.  Prints each run's loop time of
# the growth; the ratio peer/ours goes into results/speed_accuracy/machine_ratios.csv when the
# paired runs' machines differ (bench/speed_accuracy.py).
#   bash bench/peer_cost.sh [--dt DT] [SEED ...]   (the peer's fixed step, default 8e-06; seeds
#                                                   default 4711 4712: the gases of inputs/reproduce.py paired)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source build/env.sh
dt=8e-06
if [ "${1:-}" = "--dt" ]; then dt=$2; shift 2; fi
out=$(mktemp -d)
seeds=("$@")
[ ${#seeds[@]} -gt 0 ] || seeds=(4711 4712)
for s1 in "${seeds[@]}"; do
    gas=runs/gas_N12_s$s1/restart.gas
    [ -f "$gas" ] || { echo "peer_cost: no $gas (python inputs/reproduce.py paired makes it)" >&2; exit 1; }
    bash inputs/run_compress.sh "$out/ours_s$s1" -var dt 8e-06 -var gas start -var mu 0.01 -var spring before \
      -var seed "$s1" -var gasfile "$gas" -var rsteps 0 > /dev/null &
    bash inputs/run_compress.sh "$out/peer_s$s1" -var dt "$dt" -var gas start -var model granular -var mu 0.01 \
      -var seed "$s1" -var gasfile "$gas" -var rsteps 0 > /dev/null &
    wait
    for who in ours peer; do
      printf '%s s%s (peer dt %s) loop %s s\n' "$who" "$s1" "$dt" "$(awk '/^Loop time of/ {t += $4} END {print t}' "$out/${who}_s$s1/log.lammps")"
    done
done
rm -rf "$out"
