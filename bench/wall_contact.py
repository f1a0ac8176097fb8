#!/usr/bin/env python3
"""Cost of a wall contact (fix wall/luding) against a particle contact (pair_style luding),
in ns per contact evaluation, measured in one run.

    python bench/wall_contact.py [--side 40] [--steps 2000] [--repeats 3] [--out FILE]

The state: a square monolayer of side^2 spheres (Table 2, all modes), each overlapping its four
neighbours and the plane z = 0 below by 0.3 delta*, with random velocities and spins so that
the springs load and slip, and no integrator (the positions stay, so every step evaluates the
same contacts: 2 side^2 particle contacts and side^2 wall contacts).  LAMMPS' timing breakdown
splits the loop into Pair (the pair style, its neighbour loop included) and Modify (the fixes:
here the wall fix alone); each is divided by its contacts and steps.  Repeated, the table gives
the median and the spread.  A benchmark, not a test: nothing asserts on time.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
from pathlib import Path

from luding_analysis.io import machine
from luding_analysis.jobs.launch import run_deck

BLOCKS = ("normal 20 100 100 0.05 2e-4 tangential 20 5e-5 1 1 rolling 20 5e-5 0.1 0.1 "
          "twisting 20 5e-5 0.1 0.1")
A = 5e-4
DSTAR = 100 / 80 * 0.05 * 2 * A   # the wall's plastic depth (a12 = a)

SCENE = """
units        lj
atom_style   sphere
atom_modify  map array
comm_modify  vel yes
boundary     p p f
lattice      sc {spacing_lattice}
region       box block 0 {side} 0 {side} -0.5 0.5
create_box   1 box
create_atoms 1 box
change_box   all z final -0.001 0.002 units box
set          type 1 z {z} diameter {d} density 2000
velocity     all create 1e-8 4711 dist gaussian
set          type 1 omega 0 0 0
variable     wx atom 200*(random(-1,1,4712))
variable     wy atom 200*(random(-1,1,4713))
variable     wz atom 200*(random(-1,1,4714))
set          type 1 omega v_wx v_wy v_wz
neighbor     2e-4 bin
neigh_modify delay 0 every 1 check yes
pair_style   luding spring_update before
pair_coeff   * * {blocks}
fix          wall all wall/luding pair zplane 0 NULL
compute      ncont all contact/atom
compute      csum all reduce sum c_ncont
thermo_style custom step c_csum f_wall[4]
thermo_modify norm no
timestep     8e-6
thermo       {steps}
run          {steps}
"""


def measure(workdir: Path, side: int, steps: int) -> tuple[float, float, int, int]:
    """ns per particle contact and per wall contact in one run, and the contact counts."""
    spacing = 2 * A - 0.3 * DSTAR / 2   # pair overlap 0.3 delta* of the pair (a12 = a/2)
    script = SCENE.format(spacing_lattice=1 / spacing**3, side=side, z=A - 0.3 * DSTAR, d=2 * A, blocks=BLOCKS, steps=steps)
    _, log = run_deck(script, workdir)
    last = log.runs[-1]
    pair_contacts = int(round(last["c_csum"][-1] / 2))
    wall_contacts = int(round(last["f_wall[4]"][-1]))
    pair_s = log.loop_seconds * log.timing["Pair"] / 100
    wall_s = log.loop_seconds * log.timing["Modify"] / 100
    return (pair_s / (pair_contacts * steps) * 1e9, wall_s / (wall_contacts * steps) * 1e9,
            pair_contacts, wall_contacts)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--side", type=int, default=40)
    parser.add_argument("--steps", type=int, default=2000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--out", type=Path, help="also write the table (Markdown) here")
    args = parser.parse_args()
    pair, wall, counts = [], [], None
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(args.repeats):
            p, w, n_pair, n_wall = measure(Path(tmp), args.side, args.steps)
            pair.append(p)
            wall.append(w)
            counts = (n_pair, n_wall)
    ratio = [w / p for p, w in zip(pair, wall)]
    lines = [f"Machine: {machine.describe()}",
             f"State: {args.side}^2 spheres in a monolayer on a plane, {counts[0]} particle contacts and "
             f"{counts[1]} wall contacts, all modes (Table 2, spring_update before); {args.steps} steps, "
             f"{args.repeats} repeats, one process",
             "", "| contact | ns per contact evaluation (median) | spread (min-max) |", "|---|---|---|",
             f"| particle (pair_style luding, Pair time) | {statistics.median(pair):.1f} | "
             f"{min(pair):.1f}-{max(pair):.1f} |",
             f"| wall (fix wall/luding, Modify time) | {statistics.median(wall):.1f} | "
             f"{min(wall):.1f}-{max(wall):.1f} |",
             "", f"wall / particle, per contact: {statistics.median(ratio):.2f} (median of the repeats' ratios)"]
    table = "\n".join(lines)
    print(table)
    if args.out:
        args.out.write_text(f"Command: python bench/wall_contact.py --side {args.side} --steps {args.steps} "
                            f"--repeats {args.repeats}\n\n{table}\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
