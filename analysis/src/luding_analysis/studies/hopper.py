"""A silo's discharge (inputs/hopper/in.hopper): the steady mass flow rate W from the discharged
mass M_out(t), whether the flow arched, and Beverloo's law W = C rho_b sqrt(g) (D - k d)^(5/2)
fitted over orifice sizes."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np
from scipy.optimize import curve_fit

from luding_analysis.errors import AnalysisError, MissingColumnsError
from luding_analysis.io.logs import read_log
from luding_analysis.physics.stats import seed_mean

#: Thermo columns of the discharge (in.hopper's thermo_modify colname).
COLUMNS = ("Time", "Mout", "rho_b", "Nsilo")
#: LIGGGHTS has no colname: its log names them by the compute and variable (inputs/hopper/in.hopper_liggghts).
ALIASES = {"mout": "Mout", "nsilo": "Nsilo"}
#: The flow has stopped (arched) when the last `ARCH_WINDOW` time units discharged less than
#: this fraction of what the first steady stretch of equal length did.
ARCH_FRACTION = 0.02
ARCH_WINDOW = 5.0
#: Batches of the steady window whose rates give W's standard error.
BATCHES = 5
#: time units from the orifice's opening to the steady flow, where W is measured from
STEADY_AFTER = 10.0


@dataclass(frozen=True)
class Discharge:
    """One run's discharge: W over the steady window with its standard error (batch means),
    the bulk density there, and whether (and when) the flow stopped."""

    time: np.ndarray
    mout: np.ndarray
    rho_b: float
    rate: float
    rate_err: float
    window: tuple[float, float]
    arched_at: float | None
    seconds_per_unit: float = float("nan")   # wall seconds per time unit of the discharge's loop


    @property
    def flowing(self) -> bool:
        return self.arched_at is None


def write_floor_mesh(path: Path, D: float, R: float = 12.0) -> Path:
    """in.hopper's floor as LIGGGHTS' mesh (in.hopper_liggghts): the plane z = 6 from the rim's
    torus (the orifice's radius D/2 plus the rim's rounding 0.5) out past the silo (R + 1)."""
    from luding_analysis.io.meshes import annulus, write_stl

    write_stl(path, annulus(0.5 * D + 0.5, R + 1.0, 6.0), "floor")
    return path


def read_discharge(log: Path, skip: float) -> Discharge:
    """W from a discharge's log: M_out(t) fitted by a line from `skip` time units after the
    orifice opened to the end (or to where it arched)."""
    thermo = read_log(log, ALIASES)
    # the discharge's own columns: a fill in the same log (LIGGGHTS' deck) has Time but not these
    thermo.require(COLUMNS[1:], "a silo's discharge")
    run = next((r for r in reversed(thermo.runs) if len(r) and all(c in r for c in COLUMNS)), None)
    if run is None:
        raise MissingColumnsError(str(log), ["Time"], thermo.names, "a silo's discharge")
    time, mout, rho = (np.asarray(run[c], dtype=float) for c in ("Time", "Mout", "rho_b"))
    t0 = time[0] + skip
    if time[-1] - t0 < 2 * ARCH_WINDOW:
        raise AnalysisError(f"{log}: the discharge lasts {time[-1] - time[0]:g} time units, fewer than "
                            f"skip {skip:g} + {2 * ARCH_WINDOW:g}")
    # the discharge's loop (the longest) spans its thermo rows
    seconds = max(thermo.loops, key=lambda loop: loop[1])[0] if thermo.loops else float("nan")
    cost = seconds / (time[-1] - time[0])
    arched = arch_time(time, mout, t0)
    t1 = arched if arched is not None else time[-1]
    keep = (time >= t0) & (time <= t1)
    if arched is not None or keep.sum() < 2 * BATCHES:
        return Discharge(time, mout, float(np.mean(rho[keep])) if keep.any() else float("nan"),
                         0.0 if arched is not None else float("nan"), float("nan"), (t0, float(t1)), arched, cost)
    rate = float(np.polyfit(time[keep], mout[keep], 1)[0])
    batches = np.array_split(np.flatnonzero(keep), BATCHES)
    rates = [np.polyfit(time[b], mout[b], 1)[0] for b in batches]
    err = seed_mean(rates)[1]   # the batches' standard error (the rate itself is the whole window's slope)
    return Discharge(time, mout, float(np.mean(rho[keep])), rate, err, (t0, float(t1)), None, cost)


def arch_time(time: np.ndarray, mout: np.ndarray, t0: float) -> float | None:
    """The time from which nothing (less than ARCH_FRACTION of the early steady rate) left, if it
    lasted to the end; None while the silo still flows."""
    early = (time >= t0) & (time <= t0 + ARCH_WINDOW)
    flow = mout[early][-1] - mout[early][0] if early.sum() > 1 else 0.0
    threshold = ARCH_FRACTION * max(flow, 0.0)
    last = time >= time[-1] - ARCH_WINDOW
    if mout[last][-1] - mout[last][0] > threshold:
        return None
    # the last time the outflow moved by more than the threshold
    moved = np.flatnonzero(mout[-1] - mout > threshold)
    return float(time[moved[-1] + 1]) if len(moved) else float(time[0])


@dataclass(frozen=True)
class BeverlooFit:
    """W / (rho_b sqrt(g)) = C (D - k d)^(5/2): C, k with standard errors and their correlation."""

    C: float
    k: float
    C_err: float
    k_err: float
    corr: float
    chi2_dof: float

    def rate(self, D: np.ndarray, rho_b: float, g: float = 1.0, d: float = 1.0) -> np.ndarray:
        return beverloo(np.asarray(D, dtype=float), self.C, self.k, d) * rho_b * np.sqrt(g)


def beverloo(D: np.ndarray, C: float, k: float, d: float = 1.0) -> np.ndarray:
    return C * np.clip(D - k * d, 0.0, None) ** 2.5


def fit_beverloo(D: Sequence[float], scaled_rate: Sequence[float], err: Sequence[float],
                 d: float = 1.0) -> BeverlooFit:
    """Beverloo's C and k from flow rates already divided by rho_b sqrt(g), one per orifice (the
    seed means) with their standard errors as weights."""
    D, w, s = (np.asarray(a, dtype=float) for a in (D, scaled_rate, err))
    if len(D) < 3:
        raise AnalysisError(f"Beverloo's fit needs 3 orifice sizes or more, got {len(D)}")
    p, cov = curve_fit(lambda x, C, k: beverloo(x, C, k, d), D, w, p0=(0.6, 1.5), sigma=s, absolute_sigma=True)
    resid = (w - beverloo(D, *p, d)) / s
    dof = max(len(D) - 2, 1)
    errs = np.sqrt(np.diag(cov))
    return BeverlooFit(float(p[0]), float(p[1]), float(errs[0]), float(errs[1]),
                       float(cov[0, 1] / (errs[0] * errs[1])), float(np.sum(resid ** 2) / dof))


def wall_time_to_precision(discharge: Discharge, target: float = 0.03) -> float | None:
    """Wall seconds from opening to W within `target`: the start-up skipped and the steady time
    time_to_precision asks for, at the run's own speed."""
    steady = time_to_precision(discharge, target)
    if steady is None:
        return None
    return float((discharge.window[0] - discharge.time[0] + steady) * discharge.seconds_per_unit)


def fit_beverloo_C(D: Sequence[float], scaled_rate: Sequence[float], err: Sequence[float], k: float,
                   d: float = 1.0) -> tuple[float, float, float]:
    """Beverloo's C with k held (weighted least squares, closed form): C, its standard error and
    chi^2 per degree of freedom."""
    D, w, s = (np.asarray(a, dtype=float) for a in (D, scaled_rate, err))
    shape = beverloo(D, 1.0, k, d)
    weight = shape ** 2 / s ** 2
    C = float(np.sum(w * shape / s ** 2) / np.sum(weight))
    chi2 = float(np.sum(((w - C * shape) / s) ** 2) / max(len(D) - 1, 1))
    return C, float(1.0 / np.sqrt(np.sum(weight))), chi2


def time_to_precision(discharge: Discharge, target: float = 0.03) -> float | None:
    """Steady time (after the skip) a run needs for W's batch error to reach `target` of W,
    assuming the error falls as 1/sqrt(T) from this run's own error and window."""
    if not discharge.flowing or not np.isfinite(discharge.rate_err) or discharge.rate <= 0:
        return None
    span = discharge.window[1] - discharge.window[0]
    return float(span * (discharge.rate_err / (target * discharge.rate)) ** 2)

