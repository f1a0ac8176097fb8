"""Pictures of coarse-grained fields (luding-analysis fields --plot): density, speed and pressure
over a grid of one or two coordinates (a line per quantity, or a map), from the rows the command
writes to its CSV."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Sequence

import numpy as np

from luding_analysis.errors import AnalysisError
from luding_analysis.presentation.figures import plt, save


def quantities(rows: Sequence[dict[str, float]], components: str) -> dict[str, np.ndarray]:
    """Density, speed |v| and pressure tr(P)/3 (kinetic and contact parts) of each row."""
    column = lambda name: np.array([r[name] for r in rows])  # noqa: E731
    speed = np.sqrt(sum(column(f"v{c}") ** 2 for c in components))
    pressure = sum(column(f"Pk_{c}{c}") + column(f"Pc_{c}{c}") for c in components) / 3.0
    return {"density": column("density"), "speed |v|": speed, "pressure tr(P)/3": pressure}


def draw(rows: Sequence[dict[str, float]], coordinates: Sequence[str], components: str, out: Path,
         provenance: dict[str, Any]) -> list[Path]:
    """out (a PNG) and its caption: one panel per quantity, a line over one coordinate or a map
    over two (the rows a regular grid of them, as the fields command makes)."""
    if len(coordinates) not in (1, 2):
        raise AnalysisError(f"fields --plot draws grids of one or two coordinates, not {len(coordinates)} "
                            f"({', '.join(coordinates)}): give --axes with one or two axes, or --rings")
    values = quantities(rows, components)
    span = [np.ptp([r[c] for r in rows]) or 1.0 for c in coordinates]
    width = 4.2 if len(coordinates) == 1 else 1.4 + 4.0 * min(max(span[0] / span[1], 0.25), 2.0)
    fig, axes = plt.subplots(1, len(values), figsize=(width * len(values), 4.0), constrained_layout=True)
    if len(coordinates) == 1:
        x = np.array([r[coordinates[0]] for r in rows])
        for ax, (name, v) in zip(axes, values.items()):
            ax.plot(x, v)
            ax.set_xlabel(coordinates[0])
            ax.set_title(name)
    else:
        a, b = (np.array([r[c] for r in rows]) for c in coordinates)
        ua, ub = np.unique(a), np.unique(b)
        if len(ua) * len(ub) != len(rows):
            raise AnalysisError(f"fields --plot: the rows are not a regular grid of {coordinates[0]} and {coordinates[1]}")
        order = np.lexsort((a, b))
        for ax, (name, v) in zip(axes, values.items()):
            mesh = ax.pcolormesh(ua, ub, v[order].reshape(len(ub), len(ua)), shading="nearest")
            fig.colorbar(mesh, ax=ax)
            ax.set_xlabel(coordinates[0])
            ax.set_ylabel(coordinates[1])
            ax.set_aspect("equal")
            ax.set_title(name)
    caption = (f"Coarse-grained density, speed and pressure over {' and '.join(coordinates)}, time-averaged "
               "(luding-analysis fields; the command and its inputs below).")
    return save(fig, out.parent, out.stem, caption, provenance, pdf=False)
