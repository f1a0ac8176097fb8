"""Triangle meshes (ASCII STL) of the scenes' walls for LIGGGHTS' mesh walls: a floor around an
orifice (inputs/hopper), a closed drum (inputs/drum)."""

from __future__ import annotations

from pathlib import Path
from typing import Iterable, Sequence

import numpy as np

Triangle = Sequence[Sequence[float]]


def write_stl(path: Path, triangles: Iterable[Triangle], name: str = "wall") -> None:
    """An ASCII STL of the triangles (each three points; the normal by the right-hand rule)."""
    lines = [f"solid {name}"]
    for tri in triangles:
        a, b, c = (np.asarray(p, dtype=float) for p in tri)
        n = np.cross(b - a, c - a)
        n /= np.linalg.norm(n)
        lines += [f" facet normal {n[0]:.9g} {n[1]:.9g} {n[2]:.9g}", "  outer loop"]
        lines += [f"   vertex {x:.9g} {y:.9g} {z:.9g}" for x, y, z in tri]
        lines += ["  endloop", " endfacet"]
    Path(path).write_text("\n".join(lines + [f"endsolid {name}"]) + "\n")


def _ring(radius: float, centre: tuple[float, float], z: float, segments: int) -> np.ndarray:
    ang = np.linspace(0.0, 2 * np.pi, segments + 1)
    return np.column_stack([centre[0] + radius * np.cos(ang), centre[1] + radius * np.sin(ang), np.full(ang.size, z)])


def annulus(r_in: float, r_out: float, z: float, centre: tuple[float, float] = (0.0, 0.0),
            segments: int = 192) -> list[Triangle]:
    """The plane z between the radii r_in and r_out (a floor with a round hole)."""
    inner, outer = _ring(r_in, centre, z, segments), _ring(r_out, centre, z, segments)
    tris: list[Triangle] = []
    for i in range(segments):
        tris += [(inner[i], outer[i], outer[i + 1]), (inner[i], outer[i + 1], inner[i + 1])]
    return tris


def closed_cylinder(radius: float, z_lo: float, z_hi: float, centre: tuple[float, float] = (0.0, 0.0),
                    segments: int = 192) -> list[Triangle]:
    """A cylinder along z with both end caps (a drum)."""
    lo, hi = _ring(radius, centre, z_lo, segments), _ring(radius, centre, z_hi, segments)
    c_lo, c_hi = (centre[0], centre[1], z_lo), (centre[0], centre[1], z_hi)
    tris: list[Triangle] = []
    for i in range(segments):
        tris += [(lo[i], lo[i + 1], hi[i + 1]), (lo[i], hi[i + 1], hi[i]),
                 (c_lo, lo[i + 1], lo[i]), (c_hi, hi[i], hi[i + 1])]
    return tris
