"""Sphere data files (atom_style sphere) that LAMMPS and LIGGGHTS 3.8 both read: the one writer.

Atoms: id type diameter density x y z; Velocities: id vx vy vz wx wy wz.  LIGGGHTS 3.8 has no
`velocity create`, so states that both codes start from are written here.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np


def write_spheres(path: Path, box: tuple[float, float], diameters: np.ndarray, density: float,
                  positions: np.ndarray, velocities: np.ndarray, omegas: np.ndarray | None = None,
                  title: str = "spheres") -> Path:
    """A cubic box [lo, hi)^3 of one atom type; every number with 17 digits (round trip exact)."""
    n = len(positions)
    omegas = np.zeros((n, 3)) if omegas is None else omegas
    lo, hi = box
    lines = [f"{title}", "", f"{n} atoms", "1 atom types", ""]
    lines += [f"{lo:.17g} {hi:.17g} {ax}lo {ax}hi" for ax in "xyz"]
    lines += ["", "Atoms", ""]
    lines += [f"{i + 1} 1 {d:.17g} {density:.17g} {x:.17g} {y:.17g} {z:.17g}"
              for i, (d, (x, y, z)) in enumerate(zip(diameters, positions))]
    lines += ["", "Velocities", ""]
    lines += [f"{i + 1} " + " ".join(f"{c:.17g}" for c in (*v, *w))
              for i, (v, w) in enumerate(zip(velocities, omegas))]
    path.write_text("\n".join(lines) + "\n")
    return path
