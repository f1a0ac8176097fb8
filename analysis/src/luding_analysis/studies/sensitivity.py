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

from luding_analysis.physics.curves import e_at, first_stable, loading_states
from luding_analysis.physics.paper import EKEP_MAX, FIXED_PRESSURES
from luding_analysis.physics.stats import MAX_RELATIVE_ERROR, determined, seed_mean

PRESSURES = (100.0, 1000.0)
# the quantities of one run, in the order of the table
QUANTITIES = ("e(100)", "e(1000)", "nu_min", "C(100)", "C(1000)", "crystal(0.75)", "e0 low", "n_s low",
              "e0 high", "n_s high", "p_x")
# the ones a fit gives: n.d. where a seed's fit or the seeds' mean does not determine them
FIT_QUANTITIES = ("e0 low", "n_s low", "e0 high", "n_s high", "p_x")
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
    fs = first_stable(s["nu"], s["p"])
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
    for name in FIT_QUANTITIES:
        out[name] = math.nan
    search = _crossover_search(result)
    for branch in ("low", "high"):
        params = (search.get(branch) or {}).get("params") or {}
        out[f"e0 {branch}"] = params.get("e0", math.nan)
        out[f"n_s {branch}"] = params.get("ns", math.nan)
    out["p_x"] = search.get("crossover") or math.nan
    return out


def _crossover_search(result: Path) -> dict:
    fit = result / "fit" / "fit.json"
    return (json.loads(fit.read_text()).get("crossover_search") or {}) if fit.is_file() else {}


def undetermined_branches(result: Path) -> set[str]:
    """The map's Bauer quantities of a run whose crossover-search branch its data do not determine
    (the fit's own n.d., Fit.undetermined, written into fit.json)."""
    search = _crossover_search(result)
    return {f"{q} {branch}" for branch in ("low", "high") for q in ("e0", "n_s")
            if not (search.get(branch) or {}).get("determined", True)}


@dataclass
class MapPoint:
    """The runs (seeds) of one parameter value in one case (friction and reading)."""

    family: str      # the parameter, e.g. "k_c/k_2"
    value: float
    case: str        # e.g. "μ = 1, coulomb net"
    runs: Sequence[Path]
    mean: dict[str, float] = field(default_factory=dict)
    sem: dict[str, float] = field(default_factory=dict)
    undetermined: dict[str, str] = field(default_factory=dict)   # quantity -> why it is n.d.

    def compute(self) -> "MapPoint":
        rows = [run_quantities(r) for r in self.runs]
        for q in rows[0]:   # over the seeds that have the quantity
            self.mean[q], self.sem[q] = seed_mean([row[q] for row in rows], omit_nan=True)
        loose = [undetermined_branches(r) for r in self.runs]
        for q in FIT_QUANTITIES:
            seeds = sum(q in names for names in loose)
            if seeds:
                self.undetermined[q] = f"{seeds} of {len(self.runs)} seeds' fits do not determine it"
            elif math.isfinite(self.sem[q]) and not determined(self.mean[q], self.sem[q]):
                self.undetermined[q] = f"its standard error over the seeds is above {MAX_RELATIVE_ERROR:g} of the mean"
        return self

    def cell(self, quantity: str) -> str:
        """The table's cell: mean ± standard error, or n.d."""
        return "n.d." if quantity in self.undetermined else _fmt(self.mean[quantity], self.sem[quantity])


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
                             + " | ".join(p.cell(q) for q in QUANTITIES) + " |")
        notes = [f"- {p.case}, {family} = {p.value:g}: {q}: {why}" for p in points if p.family == family
                 for q, why in p.undetermined.items()]
        if notes:
            lines += ["", f"n.d.: not determined (a seed's fit is n.d., or the seeds' mean has an error above "
                      f"{MAX_RELATIVE_ERROR:g} of its value):", ""] + notes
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
    each quantity (e at the paper's fixed pressures too; n.d. as in the tables)."""
    names = list(E_FIXED) + [q for q in QUANTITIES if q not in E_FIXED]
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["parameter", "case", "value", "seeds"] + [f"{q} {stat}" for q in names for stat in ("mean", "sem")])
        for p in points:
            w.writerow([p.family, p.case, f"{p.value:g}", len(p.runs)]
                       + ["n.d." if q in p.undetermined else f"{x:.6g}" for q in names for x in (p.mean[q], p.sem[q])])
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


# ------------------------------------------------------------------ the map's reports (studies map_*)

# the map's parameters: their names in the tables, the deck knob, the value shown
MAP_AXES = (("k_c/k_2", "kc", lambda k: k["kc"] / 100), ("φ_f", "phif", lambda k: k["phif"]),
            ("k_1/k_2", "k1", lambda k: k["k1"] / 100), ("a_max/a_min (uniform)", "dist", lambda k: k["width"]))
# each parameter from its own study, Table 2's point with that study's method
MAP_STUDY_OF = {"k_c/k_2": "map_adhesion", "φ_f": "map_plastic", "k_1/k_2": "map_plastic",
                "a_max/a_min (uniform)": "map_dist"}
# the studies whose runs the cheaper path compares (make run's method against the cheaper ones)
CHEAPER_STUDIES = ("map_adhesion", "map_check", "map_cheap", "map_plastic", "map_dist")


def run_info(result: Path) -> dict:
    """A reduced run's run.json."""
    return json.loads((Path(result) / "run.json").read_text())


def particle_steps(k: dict, info: dict) -> float:
    """The work of a reduced run of inputs/in.compress (k: its knobs, N^3 spheres; info: its run.json):
    its time steps times its particles (a cost that does not depend on the machine or on what ran
    beside it)."""
    return float(info.get("steps", 0)) * k["N"] ** 3


def map_coordinates(k: dict, defaults: dict) -> list[tuple[str, float]]:
    """Where a run of the map lies: (parameter, value) for the one parameter it changes from
    Table 2 (the deck's `defaults`), or, for Table 2's own point, its value on every parameter."""
    moved = [(name, value(k)) for name, knob, value in MAP_AXES if k[knob] != defaults[knob]]
    return moved or [(name, value(k)) for name, _, value in MAP_AXES]


def map_case(k: dict) -> str:
    """The friction and reading of a map run, as its tables name them."""
    from luding_analysis.io.decks import fmt

    return f"μ = {fmt(k['mu'])}, coulomb {k['coulomb']}"


def _reduced(runs: Sequence[tuple[dict, Path]]) -> list[tuple[dict, Path]]:
    return [(k, d) for k, d in runs if (d / "run.json").is_file()]


def map_report(studies: dict[str, Sequence[tuple[dict, Path]]], out: Path, defaults: dict,
               reference_dt: float) -> list[Path]:
    """out/table.md, out/points.csv, out/cheaper.md (cheaper_report) and the summary figure of what
    the paper held fixed (studies map_adhesion, map_plastic, map_dist; map: all of them): per
    parameter value, friction and reading the seeds' e(100), e(1000), nu_min, C, crystal-like
    fraction and Bauer branches, and the ranking by change per decade. `studies`: the catalogue's
    studies as plain data (study name -> each run's knobs and reduced folder; unreduced runs are left
    out); `defaults`: the deck's knob defaults (Table 2); `reference_dt`: make run's fixed time step
    (the cheaper path's reference method). Nothing reduced: nothing written."""
    from luding_analysis.io.provenance import analysis_commit

    groups: dict[tuple[str, str, float], list[Path]] = {}
    for family, study in MAP_STUDY_OF.items():
        for k, d in _reduced(studies[study]):
            for value in (v for f, v in map_coordinates(k, defaults) if f == family):
                runs = groups.setdefault((family, map_case(k), value), [])
                if d not in runs:   # Table 2's own point is in map_plastic twice (phi_f and k_1)
                    runs.append(d)
    order = list(MAP_STUDY_OF)
    points = [MapPoint(f, v, c, runs).compute()
              for (f, c, v), runs in sorted(groups.items(), key=lambda g: (order.index(g[0][0]), g[0][1], g[0][2]))]
    if not points:
        return []
    out.mkdir(parents=True, exist_ok=True)
    lines = ["# What the seed paper held fixed, mapped (studies `map_adhesion`, `map_plastic`, `map_dist`)", "",
             f"Made by `inputs/reproduce.py --figures` at commit {analysis_commit()} from the runs of "
             "`inputs/reproduce.py map` (deck `inputs/in.compress`; g_r = 0.2, 1728 spheres, μ_r = 0.1; one parameter "
             "changed from Table 2 at a time). k_c/k_2 with make run's method (dt = 8e-6 fixed, springs first); φ_f, "
             "k_1/k_2 and the size distribution, each with its own Table-2 point, with dt = t_c/10 (springs first), "
             "which gives the adhesion row's slopes within their errors (`cheaper.md`). Mean ± standard "
             "error over the seeds. e and C at p from the quasi-static loading states (E_k/E_p < "
             f"{EKEP_MAX:g}); ν_min: the "
             "first quasi-static loading state with p >= 1; crystal(0.75): the crystal-like fraction (q6, 7 of 12 "
             "bonds) at ν = 0.75; Bauer branches and p_x from each run's crossover search. Every point with e at "
             "the paper's seven fixed pressures too: `points.csv`.", ""]
    lines += map_tables(points)
    infos = {d: (k, run_info(d)) for k, d in _reduced(studies["map"])}
    by_cpu: dict[str, list[float]] = {}
    for k, info in infos.values():
        by_cpu.setdefault(info.get("machine", {}).get("cpu", "?"), []).append(float(info.get("wall_s", 0.0)))
    lines += ["", "### Cost", "", f"{len(infos)} of the map's {len(studies['map'])} runs are reduced here: "
              f"{sum(particle_steps(k, info) for k, info in infos.values()) / 1e9:.1f} G particle-steps in all. "
              "Wall time (run.json, 1 MPI rank per run, two runs at a time on a 2-core VM): " + "; ".join(
                  f"{len(w)} runs on {cpu}, {sum(w) / 3600:.1f} h ({sum(w) / len(w):.0f} s per run)"
                  for cpu, w in by_cpu.items())
              + ". Whether a cheaper method would have done: `cheaper.md`."]
    (out / "table.md").write_text("\n".join(lines) + "\n")
    return ([out / "table.md", map_csv(points, out / "points.csv")] + cheaper_report(studies, out, defaults, reference_dt)
            + map_figure(points, out, "map", "e at p = 100 (top) and the first stable ν (bottom) against each parameter "
                         "the paper held fixed, one at a time from Table 2; 3 seeds, bars: standard errors; both "
                         "readings, μ = 1 and 0.01 (μ_r = 0.1); k_c/k_2 with make run's method (dt = 8e-6), the others "
                         "with dt = t_c/10 (equal on the adhesion row within the errors, map/cheaper.md)."))


def cheaper_report(studies: dict[str, Sequence[tuple[dict, Path]]], out: Path, defaults: dict,
                   reference_dt: float) -> list[Path]:
    """out/cheaper.md: make run's method (fixed dt = reference_dt, 1728 spheres: the adhesion row and
    map_check) against dt = t_c/F and against fewer spheres wherever both ran (cheaper_tables), with
    each method's work in particle-steps. `studies` and `defaults` as for map_report; nothing written
    without reduced reference runs and one other method."""
    from luding_analysis.io.provenance import analysis_commit
    from luding_analysis.io.decks import fmt

    def method(k: dict) -> str:
        if k["dt"] == reference_dt and not k["dtF"]:
            return "reference" if k["N"] == 12 else f"{k['N'] ** 3} spheres"
        return f"dt = t_c/{fmt(k['dtF'])}"

    groups: dict[tuple[str, str, str, float], list[Path]] = {}
    work: dict[str, list[float]] = {}
    runs = {d: k for name in CHEAPER_STUDIES for k, d in studies[name]}   # each run once
    for d, k in runs.items():
        if (d / "run.json").is_file():   # reduced (p_nu.csv comes first)
            for family, value in map_coordinates(k, defaults):
                groups.setdefault((method(k), family, map_case(k), value), []).append(d)
            if k["dist"] == "mono":   # a polydisperse run takes more steps (dt follows the lightest pair)
                work.setdefault(method(k), []).append(particle_steps(k, run_info(d)) / 1e6)
    points: dict[str, list] = {}
    for (name, family, case, value), rs in sorted(groups.items()):
        points.setdefault(name, []).append(MapPoint(family, value, case, rs).compute())
    if "reference" not in points or len(points) < 2:
        return []
    cost = {name: sum(w) / len(w) for name, w in work.items()}
    lines = ["# A cheaper path for the map (issue 13 part 4)", "",
             f"Made by `inputs/reproduce.py --figures` at commit {analysis_commit()} from the runs of "
             "`inputs/reproduce.py map_adhesion map_check map_cheap map_plastic map_dist`. Reference: make run's method "
             "(dt = 8e-6 fixed, springs first, 1728 spheres, g_r = 0.2): the adhesion row and the points of `map_check`. "
             "Against it: dt = t_c/10 (springs first, 1728 spheres; the plastic and size parts of the map ran with it) "
             "and 512 spheres (make run's method). The same seeds (3, unless a table says fewer), unpaired (each run makes "
             "its own gas). Seed sd: the reference seeds' standard deviation at that point, the scatter of one run; "
             "z: the difference over its standard error. Cost: the mean work of one monodisperse run in million "
             f"particle-steps (run.json's steps times the spheres; the reference's {cost['reference']:.0f} M), which does not depend "
             "on the machine; wall times are in each run.json.", ""]
    lines += cheaper_tables(points.pop("reference"), points, cost, "M particle-steps")
    (out / "cheaper.md").write_text("\n".join(lines) + "\n")
    return [out / "cheaper.md"]
