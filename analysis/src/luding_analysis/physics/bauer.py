"""Bauer's law e(p) = e0 exp(-(p/h_s)^n_s): single, two-branch and crossover-search fits.

Parameter errors come in two kinds: the naive ones of curve_fit's covariance
(valid for independent points) and those of a moving-block residual bootstrap,
which keeps the serial correlation of consecutive thermo lines. e0 and n_s are
strongly correlated, so e at fixed pressures is always reported beside them.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np
from scipy.optimize import OptimizeWarning, curve_fit

from luding_analysis.errors import AnalysisError, FitWindowError
from luding_analysis.physics.paper import FIXED_PRESSURES, PAPER_BAUER, PAPER_WINDOWS
from luding_analysis.physics.stats import (MAX_RELATIVE_ERROR, ar1_autocorr_time, block_length, block_resample,
                                           information_criteria, integrated_autocorr_time, loose_values, seed_mean)

#: Reference pressure of the power law e = e_ref (p/P_REF)^(-beta); near the middle of the data.
P_REF = 100.0
MIN_POINTS = 8
#: A fit is determined by a run only with at least this many points in its window ...
MIN_DETERMINED_POINTS = 20
#: ... and no parameter whose (bootstrap) error exceeds MAX_RELATIVE_ERROR of its value (stats.determined).

BAUER_NAMES = ("e0", "hs", "ns")
POWER_NAMES = ("e_ref", "beta")


class FitError(AnalysisError):
    """A fit that does not converge."""


def bauer(p: np.ndarray, e0: float, hs: float, ns: float) -> np.ndarray:
    """Bauer's compression law (with the minus sign the paper's Eq. 10 lacks)."""
    return e0 * np.exp(-np.power(np.asarray(p, dtype=float) / hs, ns))


def paper_branch(which: int) -> tuple[float, float, float]:
    """(e0, hs, ns) of the paper's low (0) or high (1) branch."""
    return tuple(PAPER_BAUER[n][which] for n in BAUER_NAMES)  # type: ignore[return-value]


def paper_crossing() -> float:
    """Pressure where the paper's two branches meet (321.4): where its composite curve switches."""
    from scipy.optimize import brentq

    return float(brentq(lambda x: bauer(x, *paper_branch(0)) - bauer(x, *paper_branch(1)), 200.0, 500.0))


def paper_curve(p: np.ndarray | Sequence[float]) -> np.ndarray:
    """The paper's fitted e(p): its low branch up to where the branches meet, its high branch above."""
    p = np.asarray(p, dtype=float)
    return np.where(p <= paper_crossing(), bauer(p, *paper_branch(0)), bauer(p, *paper_branch(1)))


def power_law(p: np.ndarray, e_ref: float, beta: float) -> np.ndarray:
    """Power law alternative e = e_ref (p / P_REF)^(-beta)."""
    return e_ref * np.power(np.asarray(p, dtype=float) / P_REF, -beta)


# fits run in (e0, ln h_s, n_s): h_s stays positive and the problem is better scaled
def _bauer_q(lp: np.ndarray, e0: float, lnhs: float, ns: float) -> np.ndarray:
    return e0 * np.exp(-np.exp(ns * (lp - lnhs)))


def _bauer_q_jac(lp: np.ndarray, e0: float, lnhs: float, ns: float) -> np.ndarray:
    x = lp - lnhs
    w = np.exp(ns * x)
    g = np.exp(-w)
    f = e0 * g
    return np.column_stack([g, f * w * ns, -f * w * x])


def _power_q(lp: np.ndarray, lne: float, beta: float) -> np.ndarray:
    return np.exp(lne - beta * (lp - math.log(P_REF)))


def _power_q_jac(lp: np.ndarray, lne: float, beta: float) -> np.ndarray:
    f = _power_q(lp, lne, beta)
    return np.column_stack([f, -f * (lp - math.log(P_REF))])


def _bauer_start(lp: np.ndarray, e: np.ndarray) -> np.ndarray:
    """Start values from the linearised law ln ln(e0/e) = n_s (ln p - ln h_s), scanning e0."""
    best, best_ssr = None, math.inf
    emax = float(np.max(e))
    for factor in (1.0005, 1.002, 1.005, 1.01, 1.02, 1.05, 1.1, 1.2, 1.4, 1.7, 2.0, 3.0):
        e0 = emax * factor
        z = np.log(np.log(e0 / e))
        if not np.all(np.isfinite(z)) or np.ptp(lp) == 0:
            continue
        ns, c = np.polyfit(lp, z, 1)
        if ns <= 0:
            continue
        q = np.array([e0, -c / ns, ns])
        ssr = float(np.sum((_bauer_q(lp, *q) - e) ** 2))
        if ssr < best_ssr:
            best, best_ssr = q, ssr
    if best is None:
        raise FitError("no Bauer start values: e does not fall with p in this window")
    return best


@dataclass
class Fit:
    """One least-squares fit over one pressure window."""

    model: str
    names: tuple[str, ...]
    params: np.ndarray
    cov: np.ndarray
    window: tuple[float, float]
    n: int
    ssr: float
    pressures: tuple[float, ...] = FIXED_PRESSURES
    boot_params: np.ndarray | None = None     # (n_boot, k) successful bootstrap refits
    boot_e: np.ndarray | None = None          # (n_boot, len(pressures))
    block: int | None = None
    n_boot_failed: int = 0
    tau_int: float | None = None
    p_range: tuple[float, float] | None = None   # pressures of the first and last point used
    joined: tuple[float, float] | None = None    # (p_x, e_x): e0 held so that e(p_x) = e_x

    # ---- derived quantities
    @property
    def k(self) -> int:
        return len(self.params)

    @property
    def rms(self) -> float:
        return math.sqrt(self.ssr / self.n) if self.n else math.nan

    @property
    def stderr_naive(self) -> np.ndarray:
        return np.sqrt(np.clip(np.diag(self.cov), 0, None))

    @property
    def stderr_boot(self) -> np.ndarray | None:
        return None if self.boot_params is None or len(self.boot_params) < 2 else np.std(self.boot_params, axis=0, ddof=1)

    @property
    def stderr(self) -> np.ndarray:
        """The error to quote: bootstrap where done (naive errors are too small for correlated lines)."""
        boot = self.stderr_boot
        return boot if boot is not None else self.stderr_naive

    @property
    def corr(self) -> np.ndarray:
        """Parameter correlation matrix (bootstrap where done, else from the covariance)."""
        c = np.cov(self.boot_params.T) if self.stderr_boot is not None else self.cov
        d = np.sqrt(np.clip(np.diag(c), 1e-300, None))
        return c / np.outer(d, d)

    @property
    def ic(self) -> dict[str, float]:
        return information_criteria(self.ssr, self.n, self.k)

    def predict(self, p: np.ndarray | Sequence[float]) -> np.ndarray:
        fn = bauer if self.model == "bauer" else power_law
        return fn(np.asarray(p, dtype=float), *self.params)

    @property
    def e_fixed(self) -> np.ndarray:
        return self.predict(self.pressures)

    @property
    def e_fixed_err(self) -> np.ndarray | None:
        return None if self.boot_e is None or len(self.boot_e) < 2 else np.std(self.boot_e, axis=0, ddof=1)

    @property
    def n_eff(self) -> float | None:
        """Effective number of independent points, n / (2 tau_int), where the bootstrap measured tau."""
        return None if self.tau_int is None else self.n / (2 * self.tau_int)

    def param(self, name: str) -> tuple[float, float]:
        i = self.names.index(name)
        return float(self.params[i]), float(self.stderr[i])

    def undetermined(self, min_points: int = MIN_DETERMINED_POINTS,
                     max_rel_err: float = MAX_RELATIVE_ERROR, digits: bool = True) -> str | None:
        """Why this run does not determine the fit's parameters; None where it does (without
        `digits`, the loose parameters by name only)."""
        lo, hi = self.window
        cover = []
        if self.p_range and self.p_range[0] > 1.1 * lo:
            cover.append(f"above p = {self.p_range[0]:.3g}")
        if self.p_range and self.p_range[1] < hi / 1.1:
            cover.append(f"below p = {self.p_range[1]:.3g}")
        where = f"quasi-static only {' and '.join(cover)}: " if cover else ""
        loose = loose_values(self.names, self.params, self.stderr, max_rel_err, digits)
        if self.n < min_points:
            return f"{where}[{lo:g}, {hi:g}] holds {self.n} points (need {min_points})"
        if loose:
            return (f"{where}[{lo:g}, {hi:g}] holds {self.n} points; errors above {max_rel_err:g} of the value: "
                    + ", ".join(loose))
        return None

    def as_dict(self) -> dict[str, object]:
        boot = self.stderr_boot
        why = self.undetermined()
        d: dict[str, object] = {
            "model": self.model, "window": list(self.window), "n": self.n, "rms": self.rms, "ssr": self.ssr,
            "params": dict(zip(self.names, map(float, self.params))),
            "stderr": dict(zip(self.names, map(float, self.stderr))),
            "stderr_naive": dict(zip(self.names, map(float, self.stderr_naive))),
            "stderr_bootstrap": None if boot is None else dict(zip(self.names, map(float, boot))),
            "corr": {f"{a}-{b}": float(self.corr[i, j]) for i, a in enumerate(self.names)
                     for j, b in enumerate(self.names) if j > i},
            "bootstrap": None if self.boot_params is None else {
                "n": int(len(self.boot_params)), "failed": self.n_boot_failed, "block": self.block,
                "tau_int": self.tau_int, "n_eff": self.n_eff},
            "e_at": {f"{p:g}": float(v) for p, v in zip(self.pressures, self.e_fixed)},
            "e_at_err": None if self.e_fixed_err is None else
            {f"{p:g}": float(v) for p, v in zip(self.pressures, self.e_fixed_err)},
            "p_range": None if self.p_range is None else list(self.p_range),
            "joined_at": None if self.joined is None else {"p": self.joined[0], "e": self.joined[1]},
            "determined": why is None, "undetermined_reason": why,
            **self.ic,
        }
        return d


def _select(p: np.ndarray, e: np.ndarray, window: tuple[float, float] | None, min_points: int,
            what: str) -> tuple[np.ndarray, np.ndarray, tuple[float, float]]:
    p = np.asarray(p, dtype=float)
    e = np.asarray(e, dtype=float)
    ok = np.isfinite(p) & np.isfinite(e) & (p > 0) & (e > 0)
    if window is None:
        window = (float(np.min(p[ok])) if ok.any() else math.nan, float(np.max(p[ok])) if ok.any() else math.nan)
    lo, hi = window
    if not lo < hi:
        raise FitWindowError(f"fit window [{lo:g}, {hi:g}] is empty (lower bound must be below upper)")
    sel = ok & (p >= lo) & (p <= hi)
    n = int(sel.sum())
    if n < min_points:
        raise FitWindowError(f"{what} window p in [{lo:g}, {hi:g}] has {n} point(s) after filters; "
                             f"need at least {min_points} (widen the window or lower --min-points)")
    return p[sel], e[sel], (float(lo), float(hi))


def _curve_fit(fn: Callable[..., np.ndarray], jac: Callable[..., np.ndarray], lp: np.ndarray, e: np.ndarray,
               q0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", OptimizeWarning)
        try:
            q, qcov = curve_fit(fn, lp, e, p0=q0, jac=jac, method="lm", maxfev=2000)
        except (RuntimeError, ValueError) as exc:
            raise FitError(f"fit did not converge: {exc}") from exc
    if not np.all(np.isfinite(q)):
        raise FitError("fit did not converge (non-finite parameters)")
    if not np.all(np.isfinite(qcov)):
        qcov = np.full_like(qcov, np.inf)
    return q, qcov


def _exp(x: float, what: str) -> float:
    """exp(x) of a fitted log-parameter; a fit that ran it beyond any float is a FitError."""
    if not x < 700.0:
        raise FitError(f"fit ran away: {what} = exp({x:.4g}) overflows")
    return math.exp(x)


def _bauer_raw(p: np.ndarray, e: np.ndarray, q0: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, float]:
    """Fit in q = (e0, ln hs, ns); return natural params, their covariance and SSR."""
    lp = np.log(p)
    q, qcov = _curve_fit(_bauer_q, _bauer_q_jac, lp, e, _bauer_start(lp, e) if q0 is None else q0)
    hs = _exp(q[1], "hs")
    jac = np.diag([1.0, hs, 1.0])  # d(e0, hs, ns)/d(e0, ln hs, ns)
    ssr = float(np.sum((_bauer_q(lp, *q) - e) ** 2))
    return np.array([q[0], hs, q[2]]), jac @ qcov @ jac.T, ssr


def _power_raw(p: np.ndarray, e: np.ndarray, q0: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, float]:
    lp = np.log(p)
    if q0 is None:
        slope, c = np.polyfit(lp - math.log(P_REF), np.log(e), 1)
        q0 = np.array([c, -slope])
    q, qcov = _curve_fit(_power_q, _power_q_jac, lp, e, q0)
    er = _exp(q[0], "e_ref")
    jac = np.diag([er, 1.0])
    ssr = float(np.sum((_power_q(lp, *q) - e) ** 2))
    return np.array([er, q[1]]), jac @ qcov @ jac.T, ssr


def _q_of(model: str, params: np.ndarray) -> np.ndarray:
    if model == "bauer":
        return np.array([params[0], math.log(params[1]), params[2]])
    return np.array([math.log(params[0]), params[1]])


_RAW = {"bauer": (_bauer_raw, BAUER_NAMES), "power": (_power_raw, POWER_NAMES)}


def fit(p: np.ndarray, e: np.ndarray, window: tuple[float, float] | None = None, model: str = "bauer",
        min_points: int = MIN_POINTS, pressures: tuple[float, ...] = FIXED_PRESSURES) -> Fit:
    """Least-squares fit of `model` ('bauer' or 'power') to the points with p in `window`."""
    raw, names = _RAW[model]
    ps, es, window = _select(p, e, window, min_points, f"{model} fit")
    params, cov, ssr = raw(ps, es)
    if model == "bauer" and not (params[0] > 0 and params[2] > 0):
        raise FitError(f"Bauer fit over [{window[0]:g}, {window[1]:g}] gave unphysical parameters {params}")
    return Fit(model, names, params, cov, window, len(ps), ssr, pressures,
               p_range=(float(ps.min()), float(ps.max())))


def _joined_raw(p_x: float, e_x: float) -> Callable[..., tuple[np.ndarray, np.ndarray, float]]:
    """Bauer fit in q = (ln hs, ns) with e0 = e_x exp((p_x/hs)^ns): the branch passes through (p_x, e_x)."""
    lpx = math.log(p_x)

    def model(lp: np.ndarray, lnhs: float, ns: float) -> np.ndarray:
        return e_x * np.exp(np.exp(ns * (lpx - lnhs)) - np.exp(ns * (lp - lnhs)))

    def model_jac(lp: np.ndarray, lnhs: float, ns: float) -> np.ndarray:
        wx, w = math.exp(ns * (lpx - lnhs)), np.exp(ns * (lp - lnhs))
        f = e_x * np.exp(wx - w)
        return np.column_stack([f * ns * (w - wx), f * ((lpx - lnhs) * wx - (lp - lnhs) * w)])

    def raw(p: np.ndarray, e: np.ndarray, q0: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, float]:
        lp = np.log(p)
        if q0 is None:
            free = _bauer_start(lp, e)
            q0 = free[1:]
        q, qcov = _curve_fit(model, model_jac, lp, e, q0)
        # a branch pinned at (p_x, e_x) whose hs runs to zero has e0 = e_x exp(w) beyond any float
        arg = q[1] * (lpx - q[0])
        if not arg < math.log(50.0):
            raise FitError(f"joined Bauer fit ran away (hs = {math.exp(min(q[0], 700)):.3g}, ns = {q[1]:.3g}): "
                           "e0 = e_x exp((p_x/hs)^ns) overflows")
        w = math.exp(arg)
        e0, hs = e_x * math.exp(w), _exp(q[0], "hs")
        jac = np.array([[-e0 * w * q[1], e0 * w * (lpx - q[0])], [hs, 0.0], [0.0, 1.0]])
        ssr = float(np.sum((model(lp, *q) - e) ** 2))
        return np.array([e0, hs, q[1]]), jac @ qcov @ jac.T, ssr

    return raw


def fit_joined(p: np.ndarray, e: np.ndarray, window: tuple[float, float], p_x: float, e_x: float,
               min_points: int = MIN_POINTS, pressures: tuple[float, ...] = FIXED_PRESSURES) -> Fit:
    """A Bauer branch over `window` with e0 held so that it meets e_x at p_x (e.g. the other branch
    at the crossover): two free parameters where the window's data cannot fix three."""
    ps, es, window = _select(p, e, window, min_points, "joined Bauer fit")
    params, cov, ssr = _joined_raw(p_x, e_x)(ps, es)
    return Fit("bauer", BAUER_NAMES, params, cov, window, len(ps), ssr, pressures,
               p_range=(float(ps.min()), float(ps.max())), joined=(float(p_x), float(e_x)))


def _raw_of(fit_: Fit) -> Callable[..., tuple[np.ndarray, np.ndarray, float]]:
    return _RAW[fit_.model][0] if fit_.joined is None else _joined_raw(*fit_.joined)


def bootstrap(fit_: Fit, p: np.ndarray, e: np.ndarray, n_boot: int = 200, block: int | None = None,
              seed: int = 12345) -> Fit:
    """Attach moving-block residual-bootstrap statistics to `fit_` (points must be in time order)."""
    raw = _raw_of(fit_)
    ps, es, _ = _select(p, e, fit_.window, fit_.k + 1, "bootstrap")
    model = fit_.predict(ps)
    resid = es - model
    fit_.tau_int = max(integrated_autocorr_time(resid), ar1_autocorr_time(resid))
    fit_.block = block or block_length(resid)
    rng = np.random.default_rng(seed)
    q0 = _q_of(fit_.model, fit_.params)
    if fit_.joined is not None:
        q0 = q0[1:]
    out, out_e, failed = [], [], 0
    for _ in range(n_boot):
        ystar = model + block_resample(resid, fit_.block, rng)
        try:
            params, _, _ = raw(ps, ystar, q0)
        except AnalysisError:
            failed += 1
            continue
        out.append(params)
        out_e.append((bauer if fit_.model == "bauer" else power_law)(np.asarray(fit_.pressures), *params))
    fit_.boot_params = np.array(out).reshape(-1, fit_.k)
    fit_.boot_e = np.array(out_e).reshape(-1, len(fit_.pressures))
    fit_.n_boot_failed = failed
    return fit_


# ---------------------------------------------------------------------------------------------
# two branches


@dataclass
class TwoBranch:
    """Two Bauer branches split at a crossover pressure."""

    low: Fit
    high: Fit
    crossover: float
    method: str                       # "windows" (fixed windows) or "search"
    crossover_interval: tuple[float, float] | None = None   # profile interval (search only)
    boot_crossover: np.ndarray | None = None
    profile: tuple[np.ndarray, np.ndarray] | None = None    # (candidate p_x, total SSR)
    pressures: tuple[float, ...] = FIXED_PRESSURES

    @property
    def ssr(self) -> float:
        return self.low.ssr + self.high.ssr

    @property
    def n(self) -> int:
        return self.low.n + self.high.n

    @property
    def k(self) -> int:
        return 6 + (1 if self.method == "search" else 0)

    @property
    def crossover_err(self) -> tuple[float, float] | None:
        """(lower, upper) one-sigma bounds: bootstrap spread of ln p_x where done, else the profile interval."""
        if self.boot_crossover is not None and len(self.boot_crossover) >= 2:
            s = float(np.std(np.log(self.boot_crossover), ddof=1))
            return self.crossover * math.exp(-s), self.crossover * math.exp(s)
        return self.crossover_interval

    def used(self, p: np.ndarray) -> np.ndarray:
        """Mask of the pressures the two branches were fitted to."""
        (a, b), (c, d) = self.low.window, self.high.window
        if self.method == "search":
            return (p >= a) & (p <= d)
        return ((p >= a) & (p <= b)) | ((p >= c) & (p <= d))

    def predict(self, p: np.ndarray | Sequence[float]) -> np.ndarray:
        p = np.asarray(p, dtype=float)
        return np.where(p <= self.crossover, self.low.predict(p), self.high.predict(p))

    @property
    def e_fixed(self) -> np.ndarray:
        return self.predict(self.pressures)

    @property
    def e_fixed_err(self) -> np.ndarray | None:
        lo, hi = self.low.e_fixed_err, self.high.e_fixed_err
        if lo is None or hi is None:
            return None
        return np.where(np.asarray(self.pressures) <= self.crossover, lo, hi)

    def as_dict(self) -> dict[str, object]:
        err = self.crossover_err
        return {
            "method": self.method, "crossover": self.crossover,
            "crossover_1sigma": None if err is None else list(err),
            "crossover_profile_interval": None if self.crossover_interval is None else list(self.crossover_interval),
            "crossover_bootstrap_n": None if self.boot_crossover is None else int(len(self.boot_crossover)),
            "low": self.low.as_dict(), "high": self.high.as_dict(), "ssr": self.ssr, "n": self.n,
            "e_at": {f"{p:g}": float(v) for p, v in zip(self.pressures, self.e_fixed)},
            **information_criteria(self.ssr, self.n, self.k),
        }


def fit_two_windows(p: np.ndarray, e: np.ndarray, windows: Sequence[tuple[float, float]] = PAPER_WINDOWS,
                    min_points: int = MIN_POINTS, n_boot: int = 0, seed: int = 12345) -> TwoBranch:
    """The paper's procedure: one Bauer fit per fixed window (default [20, 200] and [500, 2000]).

    Composite predictions switch branch at the geometric mean of the gap between the windows.
    """
    (a, b), (c, d) = windows
    if not b <= c:
        raise FitWindowError(f"windows [{a:g}, {b:g}] and [{c:g}, {d:g}] overlap; the low one must end first")
    low = fit(p, e, (a, b), min_points=min_points)
    high = fit(p, e, (c, d), min_points=min_points)
    if n_boot:
        bootstrap(low, p, e, n_boot, seed=seed)
        bootstrap(high, p, e, n_boot, seed=seed + 1)
    return TwoBranch(low, high, math.sqrt(b * c), "windows")


def _split_ssr(ps: np.ndarray, es: np.ndarray, px: float, lo: float, hi: float, min_points: int,
               q0: tuple[np.ndarray, np.ndarray] | None) -> tuple[float, tuple[np.ndarray, np.ndarray, float, float]]:
    left = ps <= px
    if left.sum() < min_points or (~left).sum() < min_points:
        return math.inf, None  # type: ignore[return-value]
    try:
        pl, _, sl = _bauer_raw(ps[left], es[left], None if q0 is None else q0[0])
        ph, _, sh = _bauer_raw(ps[~left], es[~left], None if q0 is None else q0[1])
    except AnalysisError:
        return math.inf, None  # type: ignore[return-value]
    return sl + sh, (pl, ph, sl, sh)


def _scan(ps: np.ndarray, es: np.ndarray, lo: float, hi: float, n_grid: int, min_points: int,
          min_span: float, q0: tuple[np.ndarray, np.ndarray] | None) -> tuple[float, np.ndarray, np.ndarray]:
    """Grid search of the crossover, then a refinement over the data pressures near the best grid point."""
    a, b = lo * min_span, hi / min_span
    if not a < b:
        raise FitWindowError(f"crossover search range [{lo:g}, {hi:g}] is too narrow for branches spanning "
                             f"a factor {min_span:g} in p each")
    grid = np.geomspace(a, b, n_grid)
    ssr = np.array([_split_ssr(ps, es, x, lo, hi, min_points, q0)[0] for x in grid])
    if not np.isfinite(ssr).any():
        raise FitWindowError(f"no crossover in [{a:g}, {b:g}] leaves {min_points} points on both sides")
    i = int(np.nanargmin(ssr))
    left, right = grid[max(i - 1, 0)], grid[min(i + 1, n_grid - 1)]
    sp = np.unique(ps[(ps >= left) & (ps <= right)])
    # candidates between consecutive data pressures: the SSR is constant between them
    mids = np.sqrt(sp[:-1] * sp[1:]) if len(sp) > 1 else np.array([])
    if len(mids) > 60:
        mids = mids[np.linspace(0, len(mids) - 1, 60).round().astype(int)]
    fine = np.array([_split_ssr(ps, es, x, lo, hi, min_points, q0)[0] for x in mids])
    cand = np.concatenate([grid, mids])
    allssr = np.concatenate([ssr, fine])
    order = np.argsort(cand)
    cand, allssr = cand[order], allssr[order]
    return float(cand[int(np.nanargmin(allssr))]), cand, allssr


def search_crossover(p: np.ndarray, e: np.ndarray, p_range: tuple[float, float] = (20.0, 2000.0),
                     n_grid: int = 40, min_points: int = MIN_POINTS, min_span: float = 2.0,
                     n_boot: int = 0, boot_grid: int = 20, seed: int = 12345,
                     locate_boot: bool = True) -> TwoBranch:
    """Crossover p_x minimising the total SSR of Bauer branches on [lo, p_x] and (p_x, hi].

    Uncertainty: the profile interval where the total SSR is within one (correlation-inflated)
    noise variance of its minimum, and, with n_boot > 0, the spread of p_x over
    moving-block bootstrap resamples of the residuals (each searched on `boot_grid` points).
    locate_boot=False skips that spread (one search per resample: nine tenths of a fit's time) and
    keeps the branches' own bootstrap.
    """
    ps, es, (lo, hi) = _select(p, e, p_range, 2 * min_points, "crossover search")
    px, cand, prof = _scan(ps, es, lo, hi, n_grid, min_points, min_span, None)
    low = fit(ps, es, (lo, px), min_points=min_points)
    high = fit(ps[ps > px], es[ps > px], (float(np.min(ps[ps > px])), hi), min_points=min_points)
    high.window = (px, hi)
    result = TwoBranch(low, high, px, "search", profile=(cand, prof))
    resid = es - result.predict(ps)
    tau = max(integrated_autocorr_time(resid), ar1_autocorr_time(resid))
    s2 = result.ssr / max(len(ps) - 7, 1) * max(1.0, 2 * tau)
    inside = cand[prof <= np.nanmin(prof) + s2]
    result.crossover_interval = (float(inside.min()), float(inside.max()))
    if n_boot:
        bootstrap(low, ps, es, n_boot, seed=seed)
        bootstrap(high, ps[ps > px], es[ps > px], n_boot, seed=seed + 1)
    if n_boot and locate_boot:
        rng = np.random.default_rng(seed + 2)
        block = block_length(resid)
        model = result.predict(ps)
        q0 = (_q_of("bauer", low.params), _q_of("bauer", high.params))
        found = []
        for _ in range(n_boot):
            ystar = model + block_resample(resid, block, rng)
            try:
                x, _, _ = _scan(ps, ystar, lo, hi, boot_grid, min_points, min_span, q0)
            except AnalysisError:
                continue
            found.append(x)
        result.boot_crossover = np.array(found)
    return result


# ---------------------------------------------------------------------------------------------
# model comparison


@dataclass
class Comparison:
    """Single Bauer, two-branch Bauer and power law on the same points, ranked by AIC and BIC."""

    n: int
    rows: dict[str, dict[str, float]] = field(default_factory=dict)
    single: Fit | None = None
    power: Fit | None = None

    def best(self, criterion: str = "bic") -> str:
        ranked = [m for m in self.rows if self.rows[m][criterion] == self.rows[m][criterion]]
        return min(ranked, key=lambda m: self.rows[m][criterion]) if ranked else "none"

    def as_dict(self) -> dict[str, object]:
        return {"n": self.n, "models": self.rows, "best_aic": self.best("aic"), "best_bic": self.best("bic"),
                "note": "n counts thermo lines, which are serially correlated: criteria overstate the evidence"}


def compare_models(p: np.ndarray, e: np.ndarray, two: TwoBranch | None,
                   window: tuple[float, float] | None = None, min_points: int = MIN_POINTS) -> Comparison:
    """Fit one Bauer law and one power law to exactly the points the two-branch fit used.

    With `two` None (the two-branch fit failed), the points of `window` are used and the
    two-branch row is marked as not converged. A model that does not converge gets
    NaN criteria and is never ranked best (pure power-law data has no finite Bauer optimum).
    """
    p = np.asarray(p, dtype=float)
    e = np.asarray(e, dtype=float)
    ok = np.isfinite(p) & np.isfinite(e) & (p > 0) & (e > 0)
    if two is not None:
        sel = ok & two.used(p)
    else:
        if window is None:
            raise ValueError("compare_models needs a two-branch fit or a window")
        sel = ok & (p >= window[0]) & (p <= window[1])
    ps, es = p[sel], e[sel]
    if len(ps) < min_points:
        raise FitWindowError(f"model comparison has {len(ps)} point(s); need at least {min_points}")
    window = (float(ps.min()), float(ps.max()))
    cmp_ = Comparison(n=len(ps))
    try:
        cmp_.single = fit(ps, es, window, "bauer", min_points)
    except FitError:
        pass
    try:
        cmp_.power = fit(ps, es, window, "power", min_points)
    except FitError:
        pass
    nan = math.nan
    for name, ssr, k in (("two-branch Bauer", two.ssr if two else nan, two.k if two else 6),
                         ("single Bauer", cmp_.single.ssr if cmp_.single else nan, 3),
                         ("power law", cmp_.power.ssr if cmp_.power else nan, 2)):
        row = {"ssr": ssr, "k": k, "rms": math.sqrt(ssr / len(ps)) if ssr == ssr else nan,
               "converged": ssr == ssr}
        row.update(information_criteria(ssr, len(ps), k) if ssr == ssr else {"aic": nan, "aicc": nan, "bic": nan})
        cmp_.rows[name] = row
    for crit in ("aic", "bic"):
        vals = [r[crit] for r in cmp_.rows.values() if r[crit] == r[crit]]
        best = min(vals) if vals else nan
        for r in cmp_.rows.values():
            r[f"delta_{crit}"] = r[crit] - best
    return cmp_


# ---------------------------------------------------------------------------------------------
# several seeds


def ensemble(fits: Sequence[Fit]) -> dict[str, dict[str, float]]:
    """Mean, standard deviation and standard error over repetitions (seeds) of the same fit."""
    if not fits:
        return {}
    names = fits[0].names
    P = np.array([f.params for f in fits])
    E = np.array([f.e_fixed for f in fits])
    m = len(fits)
    columns = [(name, P[:, i]) for i, name in enumerate(names)] + \
        [(f"e({pr:g})", E[:, j]) for j, pr in enumerate(fits[0].pressures)]
    out: dict[str, dict[str, float]] = {}
    for name, values in columns:
        mean, sem = seed_mean(values)   # a NaN (a pressure a seed did not reach) stays NaN
        sd = float(np.std(values, ddof=1)) if m > 1 else math.nan   # beside it, one run's scatter
        out[name] = {"mean": mean, "std": sd, "sem": sem, "n_runs": m}
    return out
