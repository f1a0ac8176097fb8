"""Speed against accuracy: the error of a run's e(p) against a reference, the gap between two
ensembles' mean curves, and the Pareto front of cost against error (bench/speed_accuracy.py)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .tables import read_csv

P_RANGE = (20.0, 2000.0)
MAX_LN_GAP = 0.3   # quasi-static points further apart in ln p than this leave a gap


@dataclass
class Point:
    run: str
    method: str
    wall_s: float
    steps: int
    error: float            # max |e - e_ref| over P_RANGE (where both are quasi-static)
    p_low: float            # lowest quasi-static pressure of the run
    param_change: dict      # (window, name) -> relative change against the reference
    knobs: dict             # the run's deck knobs (inputs/reproduce.py)


def curve(results: Path, run: str) -> tuple[np.ndarray, np.ndarray]:
    """The quasi-static e(p) of a run from its continuous stretch up to the highest pressure:
    isolated quasi-static states far below it (a gas, a passing lull) are left out, so that no
    comparison interpolates across a gap."""
    c = read_csv(results / run / "e_p_loading.csv")
    p, e = c["p"], c["e"]
    keep = p > 0
    order = np.argsort(p[keep])
    p, e = p[keep][order], e[keep][order]
    gaps = np.flatnonzero(np.diff(np.log(p)) > MAX_LN_GAP)
    start = gaps[-1] + 1 if len(gaps) else 0
    return p[start:], e[start:]


def curve_error(results: Path, run: str, reference: str) -> float:
    """max |e - e_ref| on a log-p grid inside P_RANGE covered by both curves."""
    p1, e1 = curve(results, run)
    p0, e0 = curve(results, reference)
    lo, hi = max(P_RANGE[0], p0[0], p1[0]), min(P_RANGE[1], p0[-1], p1[-1])
    if hi <= lo:
        return float("nan")
    grid = np.geomspace(lo, hi, 200)
    return float(np.max(np.abs(np.interp(np.log(grid), np.log(p1), e1)
                               - np.interp(np.log(grid), np.log(p0), e0))))


def ensemble_gap(results: Path, runs: list[str], reference: list[str]) -> float:
    """max |mean e(p) of runs - mean e(p) of reference| on a common log-p grid in P_RANGE."""
    curves = {r: curve(results, r) for r in runs + reference}
    lo = max([P_RANGE[0]] + [c[0][0] for c in curves.values()])
    hi = min([P_RANGE[1]] + [c[0][-1] for c in curves.values()])
    grid = np.log(np.geomspace(lo, hi, 200))
    mean = lambda rs: np.mean([np.interp(grid, np.log(curves[r][0]), curves[r][1]) for r in rs], axis=0)  # noqa: E731
    return float(np.max(np.abs(mean(runs) - mean(reference))))


def pareto(points: list[Point]) -> list[Point]:
    """Points no other point beats in both wall time and error."""
    return sorted((p for p in points
                   if not any(q.wall_s <= p.wall_s and q.error <= p.error and
                              (q.wall_s < p.wall_s or q.error < p.error) for q in points)),
                  key=lambda p: p.wall_s)


@dataclass
class PairedError:
    """A method against a reference on the same seeds (runs started from the same gas)."""

    grid: np.ndarray         # pressures of the comparison (log-spaced, inside both curves' range)
    mean: np.ndarray         # mean over seeds of e_method - e_ref at each pressure
    sem: np.ndarray          # its standard error (std over seeds / sqrt(n))
    sem_unpaired: np.ndarray  # the standard error two independent ensembles of n would have
    n: int

    def worst(self) -> tuple[float, float]:
        """max |mean difference| over the grid, and the standard error at that pressure."""
        i = int(np.argmax(np.abs(self.mean)))
        return float(abs(self.mean[i])), float(self.sem[i])


def paired_error(method: list[tuple[np.ndarray, np.ndarray]], reference: list[tuple[np.ndarray, np.ndarray]],
                 p_range: tuple[float, float] = P_RANGE, points: int = 100) -> PairedError:
    """Paired differences of e(p), seed by seed: method[k] and reference[k] are the (p, e) curves of
    the same seed.  Pairing cancels what the two runs share (the start and, while they stay
    together, the trajectory), so its standard error is below that of two independent ensembles
    (returned beside it, from the two ensembles' own scatter)."""
    if len(method) != len(reference) or len(method) < 2:
        raise ValueError("paired_error needs the same seeds, at least two, for the method and the reference")
    curves = method + reference
    lo = max([p_range[0]] + [float(p[0]) for p, _ in curves])
    hi = min([p_range[1]] + [float(p[-1]) for p, _ in curves])
    if not lo < hi:
        raise ValueError(f"the curves share no pressure in [{p_range[0]:g}, {p_range[1]:g}]")
    grid = np.geomspace(lo, hi, points)
    at = lambda c: np.interp(np.log(grid), np.log(c[0]), c[1])  # noqa: E731
    em, er = np.array([at(c) for c in method]), np.array([at(c) for c in reference])
    n = len(method)
    diff = em - er
    sem = diff.std(axis=0, ddof=1) / np.sqrt(n)
    unpaired = np.sqrt((em.var(axis=0, ddof=1) + er.var(axis=0, ddof=1)) / n)
    return PairedError(grid, diff.mean(axis=0), sem, unpaired, n)
