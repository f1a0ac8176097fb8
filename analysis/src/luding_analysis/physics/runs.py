"""One run end to end: find its files, read them, make its e(p) curve and all its fits."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from luding_analysis.physics import bauer as B
from luding_analysis.physics.curves import EpCurve, e_at, ep_curve
from luding_analysis.errors import AnalysisError
from luding_analysis.io.logs import ThermoLog, read_log
from luding_analysis.physics.paper import EKEP_MAX, FIXED_PRESSURES, PAPER_WINDOWS
from luding_analysis.io.provenance import Provenance, read_provenance
from luding_analysis.io.rundir import RunDir, resolve


@dataclass
class Run:
    """A run's files and their contents."""

    files: RunDir
    log: ThermoLog
    prov: Provenance

    @property
    def name(self) -> str:
        return self.files.name

    @property
    def label(self) -> str:
        return self.prov.label(self.name)


def load_run(path: str | Path, log: str | None = None, provenance: str | None = None,
             dumps: str | None = None, aliases: Mapping[str, str] | None = None) -> Run:
    files = resolve(path, log=log, provenance=provenance, dumps=dumps)
    return Run(files, read_log(files.log, aliases), read_provenance(files.provenance))


@dataclass
class FitSettings:
    """Choices of the fit command (defaults: the paper's procedure)."""

    windows: tuple[tuple[float, float], tuple[float, float]] = PAPER_WINDOWS
    search_range: tuple[float, float] = (20.0, 2000.0)
    auto_crossover: bool = True
    crossover_boot: bool = True   # the bootstrap spread of p_x (False: the profile interval only)
    n_boot: int = 200
    min_points: int = B.MIN_POINTS
    branch: str = "loading"
    quasistatic: bool = True
    ekep_max: float = EKEP_MAX
    seed: int = 12345


@dataclass
class RunFits:
    """Everything fitted for one run."""

    run: Run
    curve: EpCurve
    settings: FitSettings
    windows: B.TwoBranch | None = None
    search: B.TwoBranch | None = None
    low_joined: B.Fit | None = None     # offered where the run does not determine the low window's fit
    comparison: B.Comparison | None = None
    problems: list[str] = field(default_factory=list)

    @property
    def e_data(self) -> np.ndarray:
        """Model-free e at the fixed pressures, from the data alone."""
        return e_at(self.curve.p, self.curve.e, FIXED_PRESSURES)

    def as_dict(self) -> dict[str, Any]:
        return {
            "run": self.run.name, "label": self.run.label, "log": str(self.run.files.log),
            "run_provenance": self.run.prov.summary(),
            "curve": {"branch": self.curve.branch, "lines": self.curve.n_branch, "points": len(self.curve),
                      "removed_quasistatic": self.curve.n_removed_qs, "ekep_max": self.curve.ekep_max,
                      "removed_nonpositive_p": self.curve.n_removed_nonpositive,
                      "p_range": [float(self.curve.p.min()), float(self.curve.p.max())] if len(self.curve) else None},
            "e_data": {f"{p:g}": (None if math.isnan(v) else float(v)) for p, v in zip(FIXED_PRESSURES, self.e_data)},
            "two_windows": self.windows.as_dict() if self.windows else None,
            "crossover_search": self.search.as_dict() if self.search else None,
            "low_joined": self.low_joined.as_dict() if self.low_joined else None,
            "comparison": self.comparison.as_dict() if self.comparison else None,
            "problems": self.problems,
        }


def fit_run(run: Run, settings: FitSettings | None = None) -> RunFits:
    """The paper's two fixed windows, the crossover search and the model comparison.

    A window with too few points is an error (the paper's procedure must be possible);
    a fit that does not converge, the search and the comparison only record their failure.
    """
    s = settings or FitSettings()
    curve = ep_curve(run.log, s.branch, s.quasistatic, s.ekep_max)
    if len(curve) == 0:
        raise AnalysisError(f"{run.files.log}: no {s.branch} points left ({curve.describe()})")
    out = RunFits(run, curve, s)
    try:
        out.windows = B.fit_two_windows(curve.p, curve.e, s.windows, s.min_points, s.n_boot, s.seed)
    except B.FitError as exc:   # a window without a Bauer optimum: the run does not determine it
        out.problems.append(f"two fixed windows: {exc}")
    w = out.windows
    if w and w.low.undetermined() and not w.high.undetermined():
        try:
            out.low_joined = B.fit_joined(curve.p, curve.e, w.low.window, w.crossover,
                                          float(w.high.predict([w.crossover])[0]), s.min_points)
            if s.n_boot:
                B.bootstrap(out.low_joined, curve.p, curve.e, s.n_boot, seed=s.seed + 3)
        except AnalysisError as exc:
            out.problems.append(f"low branch joined to the high one: {exc}")
    if s.auto_crossover:
        try:
            out.search = B.search_crossover(curve.p, curve.e, s.search_range, min_points=s.min_points,
                                            n_boot=s.n_boot // 4, seed=s.seed,
                                            locate_boot=s.crossover_boot)
        except AnalysisError as exc:
            out.problems.append(f"crossover search: {exc}")
    best = out.search or out.windows
    try:
        out.comparison = B.compare_models(curve.p, curve.e, best, min_points=s.min_points)
    except AnalysisError as exc:
        out.problems.append(f"model comparison: {exc}")
    return out


def format_report(f: RunFits) -> str:
    """Plain-text summary for the terminal."""
    lines = [f"run {f.run.name} ({f.run.label})", f"  log {f.run.files.log}", f"  {f.curve.describe()}"]

    def fit_line(tag: str, x: B.Fit) -> list[str]:
        why = x.undetermined()
        if why:
            return [f"  {tag:<7} p in [{x.window[0]:g}, {x.window[1]:g}]: not determined by this run ({why});"
                    f" read e at the fixed pressures instead"]
        par = "  ".join(f"{n} = {v:.4g} ± {err:.2g}" for n, v, err in zip(x.names, x.params, x.stderr))
        naive = ", ".join(f"{err:.2g}" for err in x.stderr_naive)
        out = [f"  {tag:<7} p in [{x.window[0]:g}, {x.window[1]:g}], n = {x.n}: {par}",
               f"          rms = {x.rms:.3g}; naive errors {naive}; corr(e0, ns) = {x.corr[0, 2]:+.3f}"]
        if x.n_eff is not None:
            out.append(f"          block bootstrap: {len(x.boot_params)} resamples, block {x.block}, "
                       f"tau_int = {x.tau_int:.3g}, n_eff = {x.n_eff:.3g}"
                       + ("  (n_eff < 30: errors are lower bounds, repeat with other seeds)" if x.n_eff < 30 else ""))
        return out

    if f.windows:
        lines.append("  two fixed windows (the paper's procedure):")
        lines += fit_line("low", f.windows.low) + fit_line("high", f.windows.high)
    if f.low_joined:
        lines.append(f"  low branch with e0 held so that it meets the high branch at p = {f.windows.crossover:.4g}"
                     f" (e = {f.low_joined.joined[1]:.4f}):")
        lines += fit_line("joined", f.low_joined)
    if f.search:
        err = f.search.crossover_err
        lines.append(f"  crossover search over [{f.settings.search_range[0]:g}, {f.settings.search_range[1]:g}]: "
                     f"p_x = {f.search.crossover:.4g}" + (f" (1 sigma {err[0]:.4g} .. {err[1]:.4g})" if err else ""))
        lines += fit_line("low", f.search.low) + fit_line("high", f.search.high)
    head = "  p        " + " ".join(f"{p:>8g}" for p in FIXED_PRESSURES)
    lines += ["  e at fixed pressures:", head,
              "  data     " + " ".join(f"{v:8.4f}" for v in f.e_data)]
    if f.windows:
        lines.append("  windows  " + " ".join(f"{v:8.4f}" for v in f.windows.e_fixed))
    if f.search:
        lines.append("  search   " + " ".join(f"{v:8.4f}" for v in f.search.e_fixed))
    if f.comparison:
        c = f.comparison
        lines.append(f"  model comparison on n = {c.n} lines (correlated: criteria overstate the evidence):")
        for name, r in c.rows.items():
            if r["converged"]:
                lines.append(f"    {name:<17} rms = {r['rms']:.3g}  dAIC = {r['delta_aic']:9.1f}  dBIC = {r['delta_bic']:9.1f}")
            else:
                lines.append(f"    {name:<17} did not converge")
        lines.append(f"    best by AIC: {c.best('aic')}; by BIC: {c.best('bic')}")
    lines += [f"  note: {p}" for p in f.problems]
    return "\n".join(lines)
