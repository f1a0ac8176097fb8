"""Curves from thermo logs: growth phase of each line and the e(p) curve."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from luding_analysis.io.logs import ThermoLog
from luding_analysis.physics.paper import EKEP_MAX, FIXED_PRESSURES

LOADING, HOLD, UNLOADING = 1, 0, -1
BRANCHES = {"loading": (LOADING,), "unloading": (UNLOADING,), "all": (LOADING, HOLD, UNLOADING)}


def phases(log: ThermoLog) -> dict[str, np.ndarray]:
    """Concatenated rows of `log` plus a 'phase' column: +1 loading, 0 hold, -1 unloading.

    Uses the deck's ``grow`` marker where a run has it; otherwise the sign of the
    change of nu since the previous line (nu is set by the radii, so it does not
    fluctuate: any change is growth or shrinkage).
    """
    rows = log.concatenated()
    n = len(rows["run"])
    phase = np.zeros(n, dtype=int)
    nu = rows.get("nu")
    grow = rows.get("grow")
    if nu is not None and n:
        dnu = np.diff(nu, prepend=np.nan)
        if n > 1:
            dnu[0] = nu[1] - nu[0]
        # relative tolerance: nu is printed with 8 significant digits
        tol = 1e-7 * np.nanmax(np.abs(nu)) if np.any(np.isfinite(nu)) else 0.0
        phase = np.where(dnu > tol, LOADING, np.where(dnu < -tol, UNLOADING, HOLD))
    if grow is not None:
        has = np.isfinite(grow)
        phase = np.where(has, np.sign(np.nan_to_num(grow)).astype(int), phase)
    rows["phase"] = phase
    return rows


@dataclass
class EpCurve:
    """Pore number against pressure for one branch, in log (time) order."""

    p: np.ndarray
    e: np.ndarray
    nu: np.ndarray
    step: np.ndarray
    branch: str
    n_branch: int            # lines of the branch before the filters
    n_removed_qs: int        # removed by E_k/E_p >= ekep_max (or E_k/E_p not finite)
    n_removed_nonpositive: int  # removed for p <= 0 (no place on log-p axes)
    ekep_max: float | None

    def __len__(self) -> int:
        return len(self.p)

    def window(self, lo: float, hi: float) -> np.ndarray:
        """Mask of points with lo <= p <= hi."""
        return (self.p >= lo) & (self.p <= hi)

    def describe(self) -> str:
        qs = (f"E_k/E_p < {self.ekep_max:g} removed {self.n_removed_qs}" if self.ekep_max is not None
              else "quasi-static filter off")
        return (f"{self.branch} branch: {self.n_branch} lines, {qs}, p <= 0 removed "
                f"{self.n_removed_nonpositive}, {len(self)} points left")


def ep_curve(log: ThermoLog, branch: str = "loading", quasistatic: bool = True,
             ekep_max: float = EKEP_MAX) -> EpCurve:
    """e(p) of one branch; by default only quasi-static states (E_k/E_p < 0.1, as in the paper)."""
    if branch not in BRANCHES:
        raise ValueError(f"branch must be one of {', '.join(BRANCHES)}, not {branch!r}")
    needed = ["p", "e"] + (["Ek_Ep"] if quasistatic else [])
    log.require(needed, f"the e(p) curve{' with the E_k/E_p filter (use --no-qs-filter to skip it)' if quasistatic else ''}")
    if branch != "all" and "grow" not in log.names:
        log.require(["nu"], "telling loading from unloading (or add a 'grow' column)")
    rows = phases(log)
    sel = np.isin(rows["phase"], BRANCHES[branch]) & np.isfinite(rows["p"]) & np.isfinite(rows["e"])
    n_branch = int(sel.sum())
    removed_qs = 0
    if quasistatic:
        qs = rows["Ek_Ep"] < ekep_max  # NaN compares False: removed, as it is not known quasi-static
        removed_qs = int((sel & ~qs).sum())
        sel &= qs
    positive = rows["p"] > 0
    removed_np = int((sel & ~positive).sum())
    sel &= positive
    nan = np.full(len(rows["p"]), np.nan)
    return EpCurve(
        p=rows["p"][sel], e=rows["e"][sel], nu=rows.get("nu", nan)[sel], step=rows.get("Step", nan)[sel],
        branch=branch, n_branch=n_branch, n_removed_qs=removed_qs, n_removed_nonpositive=removed_np,
        ekep_max=ekep_max if quasistatic else None,
    )


def e_at(p: np.ndarray, e: np.ndarray, pressures: tuple[float, ...] | list[float],
         half_width: float = 0.05, min_points: int = 3) -> np.ndarray:
    """Model-free e at given pressures: local straight line in ln p through points within ±half_width in ln p.

    NaN where fewer than `min_points` points are that close (no extrapolation).
    """
    lp = np.log(p)
    out = np.full(len(pressures), np.nan)
    for i, p0 in enumerate(pressures):
        near = np.abs(lp - np.log(p0)) <= half_width
        if near.sum() < min_points:
            continue
        x = lp[near] - np.log(p0)
        if np.ptp(x) == 0:
            out[i] = float(np.mean(e[near]))
            continue
        slope, intercept = np.polyfit(x, e[near], 1)
        out[i] = intercept
    return out


def e_at_fixed(p: np.ndarray, e: np.ndarray, pressures: tuple[float, ...] = FIXED_PRESSURES,
               half_width: float = 0.05, wide: float = 0.15) -> tuple[np.ndarray, np.ndarray]:
    """e at the fixed pressures as reported in tables: the local line within ±half_width in ln p,
    and where that holds too few points (sparse thermo output) within ±wide; the second array
    flags the values read with the wider window."""
    if not len(p):
        return np.full(len(pressures), np.nan), np.zeros(len(pressures), dtype=bool)
    narrow = e_at(p, e, pressures, half_width)
    widened = e_at(p, e, pressures, wide)
    flag = ~np.isfinite(narrow) & np.isfinite(widened)
    return np.where(flag, widened, narrow), flag


def first_stable(nu: np.ndarray, p: np.ndarray, p_min: float = 1.0) -> tuple[float, float] | None:
    """(nu, p) of the first quasi-static state (in time order) with p >= p_min: the loosest stable
    packing of the run."""
    ok = np.flatnonzero(np.asarray(p) >= p_min)
    return (float(nu[ok[0]]), float(p[ok[0]])) if len(ok) else None
