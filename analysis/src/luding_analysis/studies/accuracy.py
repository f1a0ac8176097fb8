"""Speed against accuracy (bench/speed_accuracy.py): a run's quasi-static e(p), the seed-by-seed
(paired) difference of a method's e(p) to a reference started from the same states, the same
difference between independent ensembles, the random-seed scatter of single runs, and the
Pareto front of cost against error."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Protocol, Sequence, TypeVar

import numpy as np

from luding_analysis.physics.curves import loading_states
from luding_analysis.physics.stats import seed_mean

P_RANGE = (50.0, 2000.0)       # where the fast growth is quasi-static (the chart's error)
P_LOW = (20.0, 50.0)           # where it is not yet (reported apart)
MAX_LN_GAP = 0.3   # quasi-static points further apart in ln p than this leave a gap

Curve = tuple[np.ndarray, np.ndarray]


def curve(result: Path) -> Curve:
    """The quasi-static e(p) of a reduced run (curves.loading_states) from its continuous stretch
    up to the highest pressure, in order of p: isolated quasi-static states far below it (a gas, a
    passing lull) are left out, so that no comparison interpolates across a gap."""
    s = loading_states(result)
    order = np.argsort(s["p"])
    p, e = s["p"][order], s["e"][order]
    gaps = np.flatnonzero(np.diff(np.log(p)) > MAX_LN_GAP)
    start = gaps[-1] + 1 if len(gaps) else 0
    return p[start:], e[start:]


@dataclass
class PairedError:
    """A method against a reference: the difference of e(p) on a log-spaced pressure grid."""

    grid: np.ndarray          # pressures of the comparison (inside every curve's range)
    mean: np.ndarray          # mean difference e_method - e_ref at each pressure
    sem: np.ndarray           # its standard error (paired: of the seed-by-seed differences)
    sem_unpaired: np.ndarray  # the standard error two independent ensembles of these sizes have
    ref_mean: np.ndarray      # the reference's mean e(p)
    n: int                    # seeds (paired) or runs of the method (unpaired)
    paired: bool
    per_seed: np.ndarray | None = None   # paired: each seed's difference e_method - e_ref on the grid

    def _at(self, p_range: tuple[float, float] | None) -> np.ndarray:
        if p_range is None:
            return np.ones(self.grid.size, bool)
        return (self.grid >= p_range[0] * (1 - 1e-9)) & (self.grid <= p_range[1] * (1 + 1e-9))

    def worst(self, p_range: tuple[float, float] | None = None, relative: bool = False) -> tuple[float, float]:
        """max |mean difference| over the grid (inside p_range), and its standard error there;
        relative: both divided by the reference's e at that pressure."""
        sel = self._at(p_range)
        if not sel.any():
            return float("nan"), float("nan")
        scale = self.ref_mean[sel] if relative else np.ones(int(sel.sum()))
        d, s = np.abs(self.mean[sel]) / scale, self.sem[sel] / scale
        i = int(np.argmax(d))
        return float(d[i]), float(s[i])

    def bound(self, p_range: tuple[float, float] | None = None, relative: bool = True, z: float = 2.0) -> float:
        """max over the grid of |mean| + z standard errors: the error the method is shown to stay below."""
        sel = self._at(p_range)
        scale = self.ref_mean[sel] if relative else 1.0
        return float(np.max((np.abs(self.mean[sel]) + z * self.sem[sel]) / scale)) if sel.any() else float("nan")

    def bias(self, p_range: tuple[float, float] | None = None) -> tuple[float, float]:
        """The method's average relative difference over the grid (inside p_range), seed by seed
        averaged over log p, and its standard error over the seeds: a systematic offset shows
        here far above the noise that the largest difference over 100 pressures picks up."""
        return seed_mean(self.seed_biases(p_range))

    def seed_biases(self, p_range: tuple[float, float] | None = None) -> np.ndarray:
        """Each seed's relative difference averaged over the grid (inside p_range)."""
        if self.per_seed is None:
            raise ValueError("bias needs the seed-by-seed differences of a paired comparison")
        sel = self._at(p_range)
        return np.mean(self.per_seed[:, sel] / self.ref_mean[sel], axis=1)

    def noise_floor(self, p_range: tuple[float, float] | None = None, quantile: float = 0.95,
                    draws: int = 2000, seed: int = 1) -> float:
        """What the largest relative |mean difference| over the grid reaches by noise alone: its
        quantile over the sign flips of the seeds' differences (all 2^n of them up to n = 12, else
        random draws), the paired randomization test's null distribution."""
        if self.per_seed is None:
            raise ValueError("noise_floor needs the seed-by-seed differences of a paired comparison")
        sel = self._at(p_range)
        d = self.per_seed[:, sel] / self.ref_mean[sel]
        n = len(d)
        if n <= 12:
            signs = np.array([[1 - 2 * ((k >> i) & 1) for i in range(n)] for k in range(2 ** n)])
        else:
            signs = np.random.default_rng(seed).choice([-1, 1], size=(draws, n))
        maxima = np.max(np.abs(signs @ d / n), axis=1)
        return float(np.quantile(maxima, quantile))

    def pairing_gain(self, p_range: tuple[float, float] | None = None) -> float:
        """Median over the grid of the unpaired standard error over the paired one: how many
        times more precise the paired difference is."""
        sel = self._at(p_range) & (self.sem > 0)
        return float(np.median(self.sem_unpaired[sel] / self.sem[sel])) if sel.any() else float("nan")


def _grid(curves: Sequence[Curve], p_range: tuple[float, float], points: int) -> np.ndarray:
    lo = max([p_range[0]] + [float(p[0]) for p, _ in curves])
    hi = min([p_range[1]] + [float(p[-1]) for p, _ in curves])
    if not lo < hi:
        raise ValueError(f"the curves share no pressure in [{p_range[0]:g}, {p_range[1]:g}]")
    return np.geomspace(lo, hi, points)


def _on(grid: np.ndarray, curves: Sequence[Curve]) -> np.ndarray:
    return np.array([np.interp(np.log(grid), np.log(p), e) for p, e in curves])


def paired_error(method: Sequence[Curve], reference: Sequence[Curve], p_range: tuple[float, float] = (20.0, 2000.0),
                 points: int = 100) -> PairedError:
    """Paired differences of e(p), seed by seed: method[k] and reference[k] are the (p, e) curves of
    the same seed started from the same state.  Pairing cancels what the two runs share (the start
    and, while they stay together, the trajectory), so its standard error is below that of two
    independent ensembles (returned beside it, from the two ensembles' own scatter)."""
    if len(method) != len(reference) or len(method) < 2:
        raise ValueError("paired_error needs the same seeds, at least two, for the method and the reference")
    grid = _grid(list(method) + list(reference), p_range, points)
    em, er = _on(grid, method), _on(grid, reference)
    n = len(method)
    diff = em - er
    mean, sem = seed_mean(diff, axis=0)
    unpaired = np.sqrt((em.var(axis=0, ddof=1) + er.var(axis=0, ddof=1)) / n)
    return PairedError(grid, mean, sem, unpaired, er.mean(axis=0), n, True, diff)


def unpaired_error(method: Sequence[Curve], reference: Sequence[Curve], p_range: tuple[float, float] = (20.0, 2000.0),
                   points: int = 100, method_scatter: np.ndarray | None = None) -> PairedError:
    """The difference of the mean e(p) of independent ensembles (other starts, another system
    size), with the standard error of a difference of means.  A single method run has no scatter
    of its own: give method_scatter (the standard deviation of one of its runs on the grid) then."""
    if len(reference) < 2 or not method or (len(method) < 2 and method_scatter is None):
        raise ValueError("unpaired_error needs two reference runs and two method runs (or method_scatter)")
    grid = _grid(list(method) + list(reference), p_range, points)
    em, er = _on(grid, method), _on(grid, reference)
    var_m = em.var(axis=0, ddof=1) if len(method) > 1 else np.interp(grid, *method_scatter) ** 2
    sem = np.sqrt(var_m / len(method) + er.var(axis=0, ddof=1) / len(reference))
    return PairedError(grid, em.mean(axis=0) - er.mean(axis=0), sem, sem, er.mean(axis=0), len(method), False)


def seed_scatter(runs: Sequence[Curve], p_range: tuple[float, float] = P_RANGE, points: int = 100) -> tuple[float, np.ndarray]:
    """The random-seed scatter of a single run: the largest relative standard deviation of e(p)
    over the runs (independent starts) inside p_range, and (grid, std) for unpaired_error."""
    if len(runs) < 2:
        raise ValueError("seed_scatter needs at least two runs")
    grid = _grid(runs, p_range, points)
    e = _on(grid, runs)
    std = e.std(axis=0, ddof=1)
    return float(np.max(std / e.mean(axis=0))), np.array([grid, std])


class Costed(Protocol):
    cost: float
    error: float


C = TypeVar("C", bound=Costed)


def pareto(points: Sequence[C]) -> list[C]:
    """Points no other point beats in both cost and error, cheapest first."""
    return sorted((p for p in points
                   if not any(q.cost <= p.cost and q.error <= p.error and
                              (q.cost < p.cost or q.error < p.error) for q in points)),
                  key=lambda p: p.cost)
