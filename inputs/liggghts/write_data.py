#!/usr/bin/env python3
"""Start state of the compression scene as a LIGGGHTS data file.

LIGGGHTS 3.8 has no `velocity create`, so the simple-cubic lattice with Gaussian
velocities (zero total momentum, no spin) is written here and read with `read_data`.

    write_data.py OUT [--N 12] [--L 0.025] [--a0 5e-4] [--rho 2000] [--vrms 0.1] [--seed 4711]
    write_data.py OUT --from-dump DUMP [--rho 2000]   # a LAMMPS `dump custom id type x y z radius vx vy vz`

Paper units (t_u = 1 us, x_u = 1 cm, m_u = 1 mg) unless --si: then lengths x 1e-2 m,
velocities x 1e4 m/s, density x 1 kg/m^3 (the paper's density unit m_u/x_u^3 is 1 kg/m^3).
Atoms section of atom_style sphere: id type diameter density x y z.
Velocities: id vx vy vz wx wy wz.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from luding_analysis.io.datafile import write_spheres

X_U = 1e-2   # m
T_U = 1e-6   # s
V_U = X_U / T_U   # m/s


def lattice(N: int, L: float, vrms: float, seed: int):
    s = L / N
    g = (np.arange(N) + 0.5) * s
    # id order: x fastest, as LAMMPS' create_atoms on an sc lattice
    z, y, x = np.meshgrid(g, g, g, indexing="ij")
    pos = np.column_stack([x.ravel(), y.ravel(), z.ravel()])
    rng = np.random.default_rng(seed)
    vel = rng.normal(0.0, vrms, size=pos.shape)
    vel -= vel.mean(axis=0)          # equal masses: zero total momentum
    return pos, vel, (0.0, L)


def from_dump(path: str):
    with open(path) as fh:
        lines = fh.read().splitlines()
    i = lines.index("ITEM: NUMBER OF ATOMS")
    n = int(lines[i + 1])
    j = next(k for k, l in enumerate(lines) if l.startswith("ITEM: BOX BOUNDS"))
    lo, hi = (float(t) for t in lines[j + 1].split()[:2])
    k = next(k for k, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    cols = lines[k].split()[2:]
    data = np.array([[float(t) for t in l.split()] for l in lines[k + 1:k + 1 + n]])
    c = {name: data[:, m] for m, name in enumerate(cols)}
    order = np.argsort(c["id"])
    pos = np.column_stack([c["x"], c["y"], c["z"]])[order]
    vel = np.column_stack([c["vx"], c["vy"], c["vz"]])[order]
    return pos, vel, (lo, hi), c["radius"][order]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--N", type=int, default=12)
    ap.add_argument("--L", type=float, default=None, help="box side (default 0.025 x_u for any N: nu_0 fixed)")
    ap.add_argument("--a0", type=float, default=5e-4)
    ap.add_argument("--rho", type=float, default=2000.0)
    ap.add_argument("--vrms", type=float, default=0.1)
    ap.add_argument("--seed", type=int, default=4711)
    ap.add_argument("--from-dump", dest="dump")
    ap.add_argument("--si", action="store_true", help="write SI values instead of paper units")
    a = ap.parse_args(argv)
    if a.dump:
        pos, vel, (lo, hi), rad = from_dump(a.dump)
        diam = 2 * rad
        what = f"from LAMMPS dump {a.dump}"
    else:
        L = a.L if a.L is not None else 0.025 / 12 * a.N
        pos, vel, (lo, hi) = lattice(a.N, L, a.vrms, a.seed)
        diam = np.full(len(pos), 2 * a.a0)
        what = f"sc lattice N={a.N}^3, L={L:.10g}, vrms={a.vrms}, seed={a.seed}"
    lf, vf = (X_U, V_U) if a.si else (1.0, 1.0)
    units = "SI" if a.si else "paper units (lj)"
    n = len(pos)
    write_spheres(Path(a.out), (lo * lf, hi * lf), diam * lf, a.rho, pos * lf, vel * vf,
                  title=f"LIGGGHTS start state: {what}; {units}")
    print(f"write_data: {n} spheres -> {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
