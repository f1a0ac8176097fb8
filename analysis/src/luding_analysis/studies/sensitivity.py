"""What the seed paper held fixed, mapped: per parameter value (adhesion, plastic depth, k1/k2, size
distribution) the seeds' mean and standard error of e at fixed pressures, the loosest stable
packing, the coordination, the crystal-like fraction and both Bauer branches; which parameter moves
e(p) most per decade; and the summary figure (e(100) and nu_min against each parameter)."""

from __future__ import annotations

import csv
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

import numpy as np

from luding_analysis.physics.curves import e_at, first_stable
from luding_analysis.studies.ensembles import loading_states
from luding_analysis.physics.paper import FIXED_PRESSURES
from luding_analysis.io.csvtable import read_csv

PRESSURES = (100.0, 1000.0)
# the quantities of one run, in the order of the table
QUANTITIES = ("e(100)", "e(1000)", "nu_min", "C(100)", "C(1000)", "crystal(0.75)", "e0 low", "n_s low",
              "e0 high", "n_s high", "p_x")
# e at the paper's fixed pressures: in the csv of the map's points, not in its tables
E_FIXED = tuple(f"e({p:g})" for p in FIXED_PRESSURES)


def run_quantities(result: Path) -> dict[str, float]:
    """One reduced run's map quantities (nan where the run has none): e and C at p = 100 and 1000
    (quasi-static loading states, the local line within ±10 % in ln p), nu of its first quasi-static
    loading state with p >= 1 (curves.first_stable), the crystal-like fraction of its last dump
    (structure/structure.csv, at numax = 0.75), and the crossover search's Bauer branches."""
    s = loading_states(result)
    order = np.argsort(s["p"])
    out = {}
    for q, pressures in (("e", tuple(sorted(set(PRESSURES + FIXED_PRESSURES)))), ("C", PRESSURES)):
        for pressure, v in zip(pressures, e_at(s["p"][order], s[q][order], pressures, 0.1)):
            out[f"{q}({pressure:g})"] = float(v)
    c = read_csv(result / "p_nu.csv")
    keep = (c["phase"] == 1) & (c["Ek_Ep"] < 0.1) & (c["p"] > 0)
    fs = first_stable(c["nu"][keep], c["p"][keep])
    out["nu_min"] = fs[0] if fs else math.nan
    out["crystal(0.75)"] = math.nan
    structure = result / "structure" / "structure.csv"
    if structure.is_file():
        # the structure analysis' rows, one per dump (it has text columns: read by name)
        with open(structure, newline="") as fh:
            rows = [r for r in csv.DictReader(fh) if r.get("crystal_fraction") and r.get("nu")]
        if rows:
            densest = max(rows, key=lambda r: float(r["nu"]))
            out["crystal(0.75)"] = float(densest["crystal_fraction"])
    for name in ("e0 low", "n_s low", "e0 high", "n_s high", "p_x"):
        out[name] = math.nan
    fit = result / "fit" / "fit.json"
    if fit.is_file():
        search = json.loads(fit.read_text()).get("crossover_search") or {}
        for branch in ("low", "high"):
            params = (search.get(branch) or {}).get("params") or {}
            out[f"e0 {branch}"] = params.get("e0", math.nan)
            out[f"n_s {branch}"] = params.get("ns", math.nan)
        out["p_x"] = search.get("crossover") or math.nan
    return out


@dataclass
class MapPoint:
    """The runs (seeds) of one parameter value in one case (friction and reading)."""

    family: str      # the parameter, e.g. "k_c/k_2"
    value: float
    case: str        # e.g. "μ = 1, coulomb net"
    runs: Sequence[Path]
    mean: dict[str, float] = field(default_factory=dict)
    sem: dict[str, float] = field(default_factory=dict)

    def compute(self) -> "MapPoint":
        rows = [run_quantities(r) for r in self.runs]
        for q in rows[0]:
            v = np.array([row[q] for row in rows], dtype=float)
            v = v[np.isfinite(v)]
            self.mean[q] = float(v.mean()) if len(v) else math.nan
            self.sem[q] = float(v.std(ddof=1) / math.sqrt(len(v))) if len(v) > 1 else math.nan
        return self


def per_decade(points: Sequence[MapPoint], quantity: str = "e(100)") -> tuple[float, float]:
    """The least-squares slope of `quantity` against log10 of the parameter over the points with a
    positive value (weighted by their standard errors where known), and its standard error."""
    pts = [p for p in points if p.value > 0 and math.isfinite(p.mean[quantity])]
    if len(pts) < 2:
        return math.nan, math.nan
    x = np.log10([p.value for p in pts])
    y = np.array([p.mean[quantity] for p in pts])
    s = np.array([p.sem[quantity] if math.isfinite(p.sem[quantity]) and p.sem[quantity] > 0 else np.nan
                  for p in pts])
    w = 1 / s ** 2 if np.all(np.isfinite(s)) else np.ones_like(y)
    xm = np.sum(w * x) / np.sum(w)
    sxx = np.sum(w * (x - xm) ** 2)
    if sxx == 0:
        return math.nan, math.nan
    slope = float(np.sum(w * (x - xm) * (y - np.sum(w * y) / np.sum(w))) / sxx)
    return slope, float(1 / math.sqrt(sxx)) if np.all(np.isfinite(s)) else math.nan


def _fmt(mean: float, sem: float) -> str:
    if not math.isfinite(mean):
        return "–"
    digits = 4 if abs(mean) < 10 else 0
    return f"{mean:.{digits}f}" + (f" ± {sem:.{digits}f}" if math.isfinite(sem) else "")


def map_tables(points: Sequence[MapPoint]) -> list[str]:
    """Markdown: one table per parameter family (a row per case and value) and the ranking of the
    parameters by |d e(100) / d log10(parameter)|."""
    lines: list[str] = []
    for family in dict.fromkeys(p.family for p in points):
        lines += [f"### {family}", "", "| case | " + family + " | seeds | " + " | ".join(QUANTITIES) + " |",
                  "|---|---:|---:|" + "---:|" * len(QUANTITIES)]
        for p in points:
            if p.family == family:
                lines.append(f"| {p.case} | {p.value:g} | {len(p.runs)} | "
                             + " | ".join(_fmt(p.mean[q], p.sem[q]) for q in QUANTITIES) + " |")
        lines.append("")
    rows = []
    for family in dict.fromkeys(p.family for p in points):
        for case in dict.fromkeys(p.case for p in points):
            group = [p for p in points if p.family == family and p.case == case]
            slope, err = per_decade(group)
            nu_slope, nu_err = per_decade(group, "nu_min")
            if math.isfinite(slope):
                rows.append((abs(slope), family, case, slope, err, nu_slope, nu_err))
    rows.sort(reverse=True)
    lines += ["### Sensitivity: change per decade of each parameter (weighted least squares in log10)", "",
              "| rank | parameter | case | d e(100) / decade | d ν_min / decade |", "|---:|---|---|---:|---:|"]
    for i, (_, family, case, slope, err, nu_slope, nu_err) in enumerate(rows, 1):
        lines.append(f"| {i} | {family} | {case} | {_fmt(slope, err)} | {_fmt(nu_slope, nu_err)} |")
    return lines


def map_figure(points: Sequence[MapPoint], out: Path, stem: str, caption: str) -> list[Path]:
    """e(100) (top row) and nu_min (bottom row) against each parameter, one column per family, one
    line per case, seed standard errors as bars."""
    from matplotlib.ticker import NullFormatter

    from luding_analysis.presentation.figures import plt, save
    from luding_analysis.io.provenance import product_provenance, read_provenance

    families = list(dict.fromkeys(p.family for p in points))
    cases = list(dict.fromkeys(p.case for p in points))
    fig, axes = plt.subplots(2, len(families), figsize=(3.2 * len(families), 6), squeeze=False)
    for j, family in enumerate(families):
        for i, case in enumerate(cases):
            group = sorted((p for p in points if p.family == family and p.case == case), key=lambda p: p.value)
            if not group:
                continue
            x = [p.value for p in group]
            for row, q in enumerate(("e(100)", "nu_min")):
                axes[row][j].errorbar(x, [p.mean[q] for p in group], yerr=[p.sem[q] for p in group], marker="o",
                                      ms=3, lw=1, capsize=2, color=f"C{i}", label=case if (row, j) == (0, 0) else None)
        axes[0][j].set_title(family, fontsize=9)
        axes[1][j].set_xlabel(family)
        values = sorted({p.value for p in points if p.family == family})
        for row in (0, 1):
            if values[0] > 0:
                axes[row][j].set_xscale("log")
            else:   # the limit 0 (no adhesion) beside a log scale
                axes[row][j].set_xscale("symlog", linthresh=min(v for v in values if v > 0))
            axes[row][j].xaxis.set_minor_formatter(NullFormatter())   # short ranges: no crowded minor labels
            axes[row][j].set_xticks(values, [f"{v:g}" for v in values])
    axes[0][0].set_ylabel("e at p = 100")
    axes[1][0].set_ylabel("ν of the first stable state")
    axes[0][0].legend(fontsize=6)
    runs = [r for p in points for r in p.runs]
    prov = product_provenance([(Path(r).name, read_provenance(Path(r) / "provenance.json"
                                                              if (Path(r) / "provenance.json").is_file() else None))
                               for r in runs])
    return save(fig, out, stem, caption, prov, pdf=False)


def map_csv(points: Sequence[MapPoint], path: Path) -> Path:
    """Every map point in one csv: parameter, case, value, seeds, then mean and standard error of
    each quantity (e at the paper's fixed pressures too)."""
    names = list(E_FIXED) + [q for q in QUANTITIES if q not in E_FIXED]
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["parameter", "case", "value", "seeds"] + [f"{q} {stat}" for q in names for stat in ("mean", "sem")])
        for p in points:
            w.writerow([p.family, p.case, f"{p.value:g}", len(p.runs)]
                       + [f"{x:.6g}" for q in names for x in (p.mean[q], p.sem[q])])
    return path


def seed_sd(point: MapPoint, quantity: str) -> float:
    """The scatter of one run (the seeds' standard deviation) of `quantity` at a map point."""
    return point.sem[quantity] * math.sqrt(len(point.runs))


def cheaper_tables(reference: Sequence[MapPoint], methods: dict[str, Sequence[MapPoint]], cost: dict[str, float],
                   cost_unit: str = "s", quantities: Sequence[str] = ("e(100)", "nu_min")) -> list[str]:
    """Markdown: a cheaper method against the map's own points, value by value (points match by
    parameter, case and value; a reference point needs two seeds, a line two points). A cheaper
    method stays within the seed scatter when, at every point, its mean differs from the
    reference's by less than one run's scatter there (the reference seeds' standard deviation), and
    its change per decade agrees within the errors; z, the difference over its standard error, says
    whether a shift is resolved at all with these seeds. `cost` is the mean cost of one run per
    method (and for "reference"), in `cost_unit`."""
    ref = {(p.family, p.case, p.value): p for p in reference if len(p.runs) > 1}
    lines = [f"| method | cost per run [{cost_unit}] | speed-up | parameter | case | points | " + " | ".join(
                 f"d {q} / decade (reference) | d {q} / decade (method) | largest Δ {q} / seed sd (abs)" for q in quantities)
             + " |", "|---|---:|---:|---|---|---:|" + "---:|---:|---:|" * len(quantities)]
    detail = []
    for name, points in methods.items():
        for family, case in dict.fromkeys((p.family, p.case) for p in points):
            mine = sorted((p for p in points if (p.family, p.case) == (family, case) and (family, case, p.value) in ref),
                          key=lambda p: p.value)
            if len(mine) < 2:   # Table 2's point alone (it lies on every parameter's line)
                continue
            theirs = [ref[(family, case, p.value)] for p in mine]
            cells = []
            for q in quantities:
                worst = max(abs(p.mean[q] - r.mean[q]) / seed_sd(r, q) for p, r in zip(mine, theirs))
                cells += [_fmt(*per_decade(theirs, q)), _fmt(*per_decade(mine, q)), f"{worst:.2f}"]
            speed = cost["reference"] / cost[name] if cost.get(name) else math.nan
            lines.append(f"| {name} | {cost.get(name, math.nan):.3g} | {speed:.1f} | {family} | {case} | {len(mine)} | "
                         + " | ".join(cells) + " |")
            for p, r in zip(mine, theirs):
                detail.append(f"| {name} | {family} | {case} | {p.value:g} | " + " | ".join(
                    f"{_fmt(r.mean[q], r.sem[q])} | {_fmt(p.mean[q], p.sem[q])} | "
                    f"{(p.mean[q] - r.mean[q]) / seed_sd(r, q):+.2f} | "
                    f"{(p.mean[q] - r.mean[q]) / math.hypot(r.sem[q], p.sem[q]):+.1f}" for q in quantities) + " |")
    head = "| method | parameter | case | value | " + " | ".join(f"{q} reference | {q} method | Δ / seed sd | z"
                                                             for q in quantities) + " |"
    return lines + ["", head, "|---|---|---|---:|" + "---:|---:|---:|---:|" * len(quantities)] + detail
