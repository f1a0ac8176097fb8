"""Curves from thermo logs: growth phase of each line, the quasi-static filter, the e(p) curve, and
the one reader of a reduced run's curves (results/<run>/p_nu.csv)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from luding_analysis.io.csvtable import read_csv
from luding_analysis.io.logs import ThermoLog
from luding_analysis.physics.paper import EKEP_MAX, FIXED_PRESSURES

LOADING, HOLD, UNLOADING = 1, 0, -1
BRANCHES = {"loading": (LOADING,), "unloading": (UNLOADING,), "all": (LOADING, HOLD, UNLOADING)}


def is_quasistatic(ek_ep, ekep_max: float = EKEP_MAX) -> np.ndarray:
    """The quasi-static filter: E_k/E_p below ekep_max (the paper's EKEP_MAX unless told otherwise).
    A NaN compares False, so a state whose E_k/E_p is not known counts as not quasi-static."""
    return np.asarray(ek_ep, dtype=float) < ekep_max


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


def curve_mask(rows: dict[str, np.ndarray], branch: str = "loading", quasistatic: bool = True,
               ekep_max: float = EKEP_MAX) -> tuple[np.ndarray, int, int, int]:
    """The states of one branch that an e(p) curve keeps, from rows with a 'phase' column (phases()
    or a reduced run's p_nu.csv): the branch's lines with finite p and e, quasi-static
    (is_quasistatic) unless told otherwise, p > 0.  Returns the mask, the branch's lines before
    the filters, and how many the quasi-static filter and p <= 0 removed."""
    if branch not in BRANCHES:
        raise ValueError(f"branch must be one of {', '.join(BRANCHES)}, not {branch!r}")
    sel = np.isin(rows["phase"], BRANCHES[branch]) & np.isfinite(rows["p"]) & np.isfinite(rows["e"])
    n_branch = int(sel.sum())
    removed_qs = 0
    if quasistatic:
        qs = is_quasistatic(rows["Ek_Ep"], ekep_max)
        removed_qs = int((sel & ~qs).sum())
        sel &= qs
    positive = rows["p"] > 0
    removed_np = int((sel & ~positive).sum())
    return sel & positive, n_branch, removed_qs, removed_np


def ep_curve(log: ThermoLog, branch: str = "loading", quasistatic: bool = True,
             ekep_max: float = EKEP_MAX) -> EpCurve:
    """e(p) of one branch; by default only quasi-static states (is_quasistatic: E_k/E_p < EKEP_MAX,
    as in the paper)."""
    if branch not in BRANCHES:
        raise ValueError(f"branch must be one of {', '.join(BRANCHES)}, not {branch!r}")
    needed = ["p", "e"] + (["Ek_Ep"] if quasistatic else [])
    log.require(needed, f"the e(p) curve{' with the E_k/E_p filter (use --no-qs-filter to skip it)' if quasistatic else ''}")
    if branch != "all" and "grow" not in log.names:
        log.require(["nu"], "telling loading from unloading (or add a 'grow' column)")
    rows = phases(log)
    sel, n_branch, removed_qs, removed_np = curve_mask(rows, branch, quasistatic, ekep_max)
    nan = np.full(len(rows["p"]), np.nan)
    return EpCurve(
        p=rows["p"][sel], e=rows["e"][sel], nu=rows.get("nu", nan)[sel], step=rows.get("Step", nan)[sel],
        branch=branch, n_branch=n_branch, n_removed_qs=removed_qs, n_removed_nonpositive=removed_np,
        ekep_max=ekep_max if quasistatic else None,
    )


def run_states(result: Path) -> dict[str, np.ndarray]:
    """Every thermo line of a reduced run (results/<run>/p_nu.csv, in time order): its columns
    (Step, Time, nu, e, p, pdk, C, Ek_Ep, Ncontact, Nslide, phase) and slide, the fraction of
    contacts sliding (nan without contacts)."""
    c = read_csv(Path(result) / "p_nu.csv")
    with np.errstate(divide="ignore", invalid="ignore"):
        c["slide"] = np.where(c["Ncontact"] > 0, c["Nslide"] / c["Ncontact"], np.nan)
    return c


def loading_states(result: Path) -> dict[str, np.ndarray]:
    """The quasi-static loading states of a reduced run, in time order: the lines of run_states that
    curve_mask() keeps on the loading branch (E_k/E_p < EKEP_MAX, finite p and e, p > 0), every column.
    The same states as the run's e_p_loading.csv, which ep_curve wrote from the log."""
    c = run_states(result)
    keep = curve_mask(c, "loading")[0]
    return {k: v[keep] for k, v in c.items()}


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
