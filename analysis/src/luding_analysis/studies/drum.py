"""A rotating drum's dynamic angle of repose (inputs/drum/in.drum): the slope of the bed's free
surface across the middle of the drum, from dump frames of the rotating phase, and the angles
file a drum run keeps (angles.csv: step, angle_deg, bins)."""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from luding_analysis.io.dumps import read_frames
from luding_analysis.errors import AnalysisError
from luding_analysis.physics.stats import seed_mean

#: The surface's height in a bin of x is this quantile of the particles' heights there (the top
#: of the bed without the grains that fly off it).
SURFACE_QUANTILE = 0.95


@dataclass(frozen=True)
class SurfaceAngle:
    step: int
    angle: float          # degrees; positive where the surface rises towards +x
    bins: int


def surface_angle(x: np.ndarray, y: np.ndarray, centre: float, half_width: float, bin_width: float = 1.0,
                  min_per_bin: int = 10) -> tuple[float, int]:
    """The angle (degrees) of the line fitted to the bed's surface height y_s(x) over
    |x - centre| < half_width, gravity along -y; and the number of bins used."""
    edges = np.arange(centre - half_width, centre + half_width + 1e-9, bin_width)
    mids, tops = [], []
    for lo, hi in zip(edges[:-1], edges[1:]):
        inside = (x >= lo) & (x < hi)
        if inside.sum() >= min_per_bin:
            mids.append(0.5 * (lo + hi))
            tops.append(np.quantile(y[inside], SURFACE_QUANTILE))
    if len(mids) < 3:
        raise AnalysisError(f"the bed has fewer than 3 bins of {min_per_bin} particles across x = {centre:g} ± {half_width:g}")
    slope = np.polyfit(mids, tops, 1)[0]
    return float(np.degrees(np.arctan(slope))), len(mids)


def drum_angles(dump: Path, centre: float = 15.0, half_width: float = 6.0) -> list[SurfaceAngle]:
    """The surface angle of every frame of a dump of the rotating drum (axis along z)."""
    out = []
    for frame in read_frames(dump):
        angle, bins = surface_angle(frame.positions[:, 0], frame.positions[:, 1], centre, half_width)
        out.append(SurfaceAngle(frame.step, angle, bins))
    if not out:
        raise AnalysisError(f"{dump}: no frames")
    return out


def steady_mean(angles: np.ndarray, fraction: float = 0.5) -> tuple[float, float]:
    """Mean and standard error of the last `fraction` of a run's frame angles (frames taken far
    enough apart to count as independent; the study's seeds give the scatter that matters)."""
    tail = np.asarray(angles, dtype=float)[int(len(angles) * (1 - fraction)):]
    if len(tail) < 2:
        raise AnalysisError(f"need 2 frames or more in the steady part, got {len(tail)}")
    return seed_mean(tail)


def write_angles(path: Path, angles: list[SurfaceAngle]) -> Path:
    """A run's angles.csv: one row per frame."""
    with open(path, "w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(["step", "angle_deg", "bins"])
        for a in angles:
            writer.writerow([a.step, f"{a.angle:.4f}", a.bins])
    return Path(path)


def read_angles(run: Path) -> tuple[np.ndarray, np.ndarray]:
    """(steps, angles in degrees) of a kept drum run's angles.csv."""
    path = Path(run) / "angles.csv"
    try:
        with open(path, newline="") as fh:
            rows = list(csv.DictReader(fh))
    except OSError as exc:
        raise AnalysisError(f"cannot read {path}: {exc}") from exc
    return np.array([int(r["step"]) for r in rows]), np.array([float(r["angle_deg"]) for r in rows])
