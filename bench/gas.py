#!/usr/bin/env python3
"""What a dilute granular gas costs in each code, each on a gas it made itself: 8000 spheres of
diameter 1 (density 1) start on a simple cubic lattice at volume fraction 0.1 in a periodic box with
random velocities (temperature 1, each code's own random numbers), free of gravity, and cool by
their collisions.  The contact is the drum's plain one (inputs/drum: k = 10^4 elastic, gamma_n =
10, sliding k_t = 2857, gamma_t = 3, mu = 0.5) in Luding's law (pair_style luding normal
tangential), LAMMPS' granular (hooke + linear_history, damping velocity) and LIGGGHTS 3.8's luding
model (tan_luding; gamma_n from the restitution coefficient that gives 10 for two of these spheres).

    python bench/gas.py [--skip 4000] [--steps 4000] [--repeats 3] [--out FILE]

Each run melts the lattice for --skip steps, then times --steps steps (the second run of the deck);
one process; variants alternate within each round, ratios are taken per round.  Printed per
variant: the loop and its Pair part in ns per particle-step, the neighbour-list pairs and the
contacts per particle averaged over the timed run (compute contact/atom every twentieth of it, in
every code, halved: each sphere counts its own).  A benchmark, not a test.
"""

from __future__ import annotations

import argparse
import math
import shutil
import statistics
import tempfile
from pathlib import Path

from bench_contact import report  # beside this script
from luding_analysis.io import machine
from luding_analysis.jobs.launch import run_deck

SIDE = 20                                       # lattice sites per edge: 8000 spheres
SPACING = (math.pi / 6 / 0.1) ** (1 / 3)        # simple cubic at volume fraction 0.1 for d = 1
K, GAMMA_N, KT, GAMMA_T, MU = 1e4, 10.0, 2857.0, 3.0, 0.5
DT = 5e-4

COMMON = """
units        lj
atom_style   sphere
boundary     p p p
{comm}
newton       off
lattice      sc {rho}
region       box block 0 {length} 0 {length} 0 {length} units box
create_box   1 box
create_atoms 1 box
set          group all diameter 1.0
set          group all density 1.0
{velocities}
neighbor     0.2 bin
neigh_modify delay 0 every 1 check yes
{law}
fix          move all nve/sphere
compute      contacts all contact/atom
compute      sum all reduce sum c_contacts
timestep     {dt}
thermo_style custom step atoms c_sum
thermo_modify norm no
thermo       {every}
run          {skip}
run          {steps}
"""
LAMMPS_VELOCITIES = "velocity     all create 1.0 4711 loop geom"
# LIGGGHTS has no velocity create: Gaussian velocities of temperature 1 (sigma^2 = T/m) from atom
# variables (one random stream, seeded by its first call; LIGGGHTS takes prime seeds)
LIGGGHTS_VELOCITIES = """variable     sigma atom sqrt(1.0/mass)
variable     vx atom normal(0,v_sigma,104729)
variable     vy atom normal(0,v_sigma,104729)
variable     vz atom normal(0,v_sigma,104729)
velocity     all set v_vx v_vy v_vz"""


def restitution(gamma_n: float, k: float, m_eff: float) -> float:
    """LIGGGHTS' coefficient of restitution that gives the viscosity gamma_n = sqrt(4 m_eff k /
    (1 + (pi / ln e)^2)) for this pair (docs/liggghts.md)."""
    return math.exp(-math.pi / math.sqrt(4 * m_eff * k / gamma_n ** 2 - 1))


LAWS = {
    "luding normal tangential": ("lmp", f"pair_style   luding spring_update before\n"
                                        f"pair_coeff   * * normal {K:g} {K:g} 0 0.05 {GAMMA_N:g} tangential {KT:g} {GAMMA_T:g} {MU:g} {MU:g}"),
    "LAMMPS granular hooke + linear_history": ("lmp", f"pair_style   granular\npair_coeff   * * hooke {K:g} {GAMMA_N:g} tangential "
                                                      f"linear_history {KT:g} {GAMMA_T / GAMMA_N:g} {MU:g} damping velocity"),
    "LIGGGHTS 3.8 luding tan_luding": ("liggghts", "\n".join([
        "fix m1  all property/global LoadingStiffness peratomtypepair 1 {k:g}",
        "fix m2  all property/global UnloadingStiffness peratomtypepair 1 1",
        "fix m3  all property/global coefficientAdhesionStiffness peratomtypepair 1 0",
        "fix m4  all property/global coefficientPlasticityDepth peratomtypepair 1 0.05",
        "fix m5  all property/global pullOffForce peratomtypepair 1 0",
        "fix m6  all property/global coefficientRestitution peratomtypepair 1 {e:.6f}",
        "fix m7  all property/global coefficientFriction peratomtypepair 1 {mu:g}",
        "fix m8  all property/global FluidViscosity peratomtypepair 1 1",
        "fix m9  all property/global FrictionViscosity peratomtypepair 1 {gt:g}",
        "fix m10 all property/global coeffFrictionStiffness peratomtypepair 1 {kt:.6f}",
        "pair_style   gran model luding tangential tan_luding",
        "pair_coeff   * *"]).format(k=K, e=restitution(GAMMA_N, K, (math.pi / 6) / 2), mu=MU, gt=GAMMA_T / GAMMA_N,
                                    kt=KT / K)),
}


def timed(name: str, workdir: Path, skip: int, steps: int) -> tuple[float, float, float, float]:
    """ns per particle-step of the timed run (loop, Pair), neighbour pairs and contacts per particle."""
    program, law = LAWS[name]
    liggghts = program == "liggghts"
    deck = COMMON.format(comm="communicate single vel yes" if liggghts else "comm_modify  vel yes",
                         rho=1 / SPACING ** 3, length=SIDE * SPACING,
                         velocities=LIGGGHTS_VELOCITIES if liggghts else LAMMPS_VELOCITIES, law=law, dt=DT,
                         steps=steps, skip=skip, every=max(steps // 20, 1))
    _, log = run_deck(deck, workdir, program=program, extra=[] if liggghts else ["-screen", "none"])
    seconds, nsteps, atoms = log.loops[-1]
    per = seconds / (atoms * nsteps) * 1e9
    timed_run = log.runs[-1]
    contacts = timed_run["c_sum" if "c_sum" in timed_run else "sum"].mean() / atoms    # LIGGGHTS names it sum
    return per, per * log.timing["Pair"] / 100, log.per_rank["Neighs"] / atoms, contacts / 2


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--skip", type=int, default=4000)
    parser.add_argument("--steps", type=int, default=4000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--out", type=Path, help="also write the table (Markdown) here")
    args = parser.parse_args()
    names = [n for n, (program, _) in LAWS.items() if shutil.which(program)]
    runs: dict[str, list] = {n: [] for n in names}
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(args.repeats):
            for n in names:
                runs[n].append(timed(n, Path(tmp), args.skip, args.steps))
    first = names[0]
    lines = [f"Machine: {machine.describe()}",
             f"{SIDE ** 3} spheres at volume fraction 0.1, {args.skip} steps melted, {args.steps} timed; "
             f"{args.repeats} rounds of alternated variants; one process.", "",
             "| contact law | loop ns per particle-step (median) | spread | ratio to luding (median of the rounds) "
             "| pair | neighbour pairs per particle | contacts per particle |", "|---|---|---|---|---|---|---|"]
    for n, v in runs.items():
        ratio = statistics.median(a[0] / b[0] for a, b in zip(v, runs[first]))
        lines.append(f"| {n} | {statistics.median(r[0] for r in v):.1f} | {min(r[0] for r in v):.1f}-"
                     f"{max(r[0] for r in v):.1f} | {ratio:.3f} | {statistics.median(r[1] for r in v):.1f} | "
                     f"{statistics.median(r[2] for r in v):.2f} | {statistics.median(r[3] for r in v):.3f} |")
    report(lines, args.out, f"python bench/gas.py --skip {args.skip} --steps {args.steps} --repeats {args.repeats}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
