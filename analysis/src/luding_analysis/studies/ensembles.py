"""Ensembles of reduced runs (results/<run>/) compared at fixed pressures: per group the mean void
ratio, coordination and sliding fraction of the quasi-static loading states with their standard
errors, in paper units (p) or scaled (p d/k), and each group's difference to a reference group
with a verdict (the same within the seeds' resolution, or how far apart)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np

from luding_analysis.errors import AnalysisError
from luding_analysis.physics.bauer import Fit, FitError, fit
from luding_analysis.physics.curves import e_at, loading_states
from luding_analysis.physics.paper import EKEP_MAX, PAPER_WINDOWS
from luding_analysis.physics.stats import MAX_RELATIVE_ERROR, seed_mean
from luding_analysis.io.csvtable import read_csv

QUANTITIES = ("e", "C", "slide")   # void ratio, contacts per particle, fraction of contacts sliding


@dataclass
class Group:
    """A group's mean of each quantity at the fixed abscissae, with standard errors over its runs."""

    label: str
    n: int
    x: np.ndarray
    mean: dict[str, np.ndarray]
    sem: dict[str, np.ndarray]


def group_at(label: str, runs: Sequence[Path], x: np.ndarray, axis: str = "p", half_width: float = 0.1) -> Group:
    """Each run's quantities at the abscissae x (axis "p" or "pdk": the local line within
    ±half_width in ln x of its quasi-static states), averaged over the runs."""
    values: dict[str, list[np.ndarray]] = {q: [] for q in QUANTITIES}
    for r in runs:
        s = loading_states(r)
        order = np.argsort(s[axis])
        for q in QUANTITIES:
            ok = np.isfinite(s[q][order])
            values[q].append(e_at(s[axis][order][ok], s[q][order][ok], tuple(x), half_width))
    mean, sem = {}, {}
    for q in QUANTITIES:
        v = np.array(values[q]).reshape(len(runs), len(x))
        mean[q], sem[q] = seed_mean(v, axis=0, omit_nan=True)   # each abscissa over the runs that reach it
    return Group(label, len(runs), np.asarray(x, float), mean, sem)


@dataclass
class Difference:
    """group - reference at each abscissa: relative difference of e and its standard error."""

    label: str
    reference: str
    x: np.ndarray
    rel: np.ndarray
    rel_sem: np.ndarray

    def verdict(self, tolerance: float = 0.01) -> str:
        """'same' where every difference is within two standard errors or below the tolerance;
        else the largest resolved difference and where."""
        ok = np.isfinite(self.rel)
        if not ok.any():
            return "no common quasi-static pressures"
        resolved = ok & (np.abs(self.rel) > 2 * self.rel_sem) & (np.abs(self.rel) > tolerance)
        if not resolved.any():
            worst = np.nanmax(np.abs(self.rel))
            return f"same within the seeds' resolution (largest |Δe/e| {worst:.1%})"
        i = int(np.nanargmax(np.where(resolved, np.abs(self.rel), np.nan)))
        return f"differs: Δe/e = {self.rel[i]:+.1%} ± {self.rel_sem[i]:.1%} at {self.x[i]:g}"


def difference(group: Group, reference: Group) -> Difference:
    e, e0 = group.mean["e"], reference.mean["e"]
    with np.errstate(invalid="ignore", divide="ignore"):
        rel = e / e0 - 1
        rel_sem = np.sqrt(group.sem["e"] ** 2 + reference.sem["e"] ** 2) / e0
    return Difference(group.label, reference.label, group.x, rel, rel_sem)


def comparison_table(cases: dict[str, dict[str, Sequence[Path]]], reference: str, x: Sequence[float],
                     axis: str = "p") -> list[str]:
    """Markdown rows: per case (title -> {group label: runs}) the mean e ± standard error of every
    group at each abscissa, each group's relative difference to the reference group, its verdict,
    and the coordination and sliding fraction beside e."""
    name = {"p": "p", "pdk": "p d/k"}[axis]
    xs = np.asarray(x, float)
    head = "| case | group | runs | " + " | ".join(f"e at {name} = {v:g}" for v in xs) + \
        " | C at the middle | sliding fraction there | verdict against " + reference + " |"
    lines = [head, "|---|---|---:|" + "---:|" * len(xs) + "---:|---:|---|"]
    mid = len(xs) // 2
    for title, groups in cases.items():
        if reference not in groups or not groups[reference]:
            continue
        ref = group_at(reference, groups[reference], xs, axis)
        for label, runs in groups.items():
            if not runs:
                continue
            g = ref if label == reference else group_at(label, runs, xs, axis)
            cells = []
            for i in range(len(xs)):
                m, s = g.mean["e"][i], g.sem["e"][i]
                cell = "–" if not np.isfinite(m) else f"{m:.4f}" + (f" ± {s:.4f}" if np.isfinite(s) else "")
                if label != reference and np.isfinite(m) and np.isfinite(ref.mean["e"][i]):
                    cell += f" ({m / ref.mean['e'][i] - 1:+.1%})"
                cells.append(cell)
            verdict = "reference" if label == reference else difference(g, ref).verdict()
            lines.append(f"| {title} | {label} | {g.n} | " + " | ".join(cells) +
                         f" | {g.mean['C'][mid]:.2f} | {g.mean['slide'][mid]:.2f} | {verdict} |")
    return lines


def held_states(runs: Sequence[Path]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The equilibrium points of stress-driven runs (stress_points.csv): (p, e, loading), pooled;
    loading marks the targets above every earlier one of their run."""
    p, e, up = [], [], []
    for r in runs:
        c = read_csv(Path(r) / "stress_points.csv")
        top = np.maximum.accumulate(c["target"])
        p.append(c["p"])
        e.append(c["e"])
        up.append(c["target"] >= top)
    return np.concatenate(p), np.concatenate(e), np.concatenate(up)


def held_states_fit(runs: Sequence[Path]) -> list[tuple[tuple[float, float], Fit]]:
    """The paper's two-window Bauer fit of the pooled loading equilibrium points of stress-driven
    runs: per window (window, its fit; errors from the fit's covariance, the points being
    independent equilibrium states), or no entry where a window holds fewer than four points."""
    p, e, up = held_states(runs)
    out = []
    for window in PAPER_WINDOWS:
        n = int(np.sum(up & (p >= window[0]) & (p <= window[1])))
        if n < 4:
            continue
        try:
            out.append((window, fit(p[up], e[up], window, min_points=n)))
        except (FitError, AnalysisError):
            continue
    return out


def held_states_rows(title: str, fits: Sequence[tuple[tuple[float, float], Fit]]) -> tuple[list[str], list[str]]:
    """Markdown rows of held_states_fit's fits, and the reasons for each that its points do not
    determine (n.d., by the rule of every fit: Fit.undetermined, here with the window's own points)."""
    rows, notes = [], []
    for window, f in fits:
        why = f.undetermined(min_points=f.n, digits=False)
        cells = ["n.d."] * 3 if why else [f"{v:.4g} ± {s:.2g}" for v, s in zip(f.params, f.stderr)]
        rows.append(f"| {title} | [{window[0]:g}, {window[1]:g}] | {f.n} | " + " | ".join(cells) + " |")
        if why:
            notes.append(f"- {title}: {why}")
    return rows, notes


def unloading_slope(runs: Sequence[Path]) -> tuple[float, float, int]:
    """The unloading stiffness of stress-driven runs: kappa = -de/d ln p of each run's held
    unloading states (a straight line in ln p from the highest target down), mean and standard
    error over the runs, and how many runs had at least two unloading points."""
    kappas = []
    for r in runs:
        c = read_csv(Path(r) / "stress_points.csv")
        top = int(np.argmax(c["target"]))
        p, e = c["p"][top:], c["e"][top:]
        if len(p) >= 2:
            kappas.append(-np.polyfit(np.log(p), e, 1)[0])
    if not kappas:
        return float("nan"), float("nan"), 0
    return (*seed_mean(kappas), len(kappas))


def drivers_report(runs: Sequence[tuple[dict, Path]], out: Path) -> list[Path]:
    """out/table.md and the figure of the mean curves of the study `drivers` (inputs/in.compress with
    -var drive grow|box|stress): the box against growth at equal p and at equal p d/k, one verdict
    per case and reading, the stress path's two-window Bauer fits and unloading stiffness.
    `runs`: each run's knobs and its reduced folder; those without p_nu.csv are left out (none:
    nothing written)."""
    from luding_analysis.io.provenance import analysis_commit
    from luding_analysis.presentation.study_figures import Panel, Series, study_figure
    from luding_analysis.io.decks import fmt

    rs = [(k, d) for k, d in runs if (d / "p_nu.csv").is_file()]
    if not rs:
        return []
    out.mkdir(parents=True, exist_ok=True)
    cases: dict[str, dict[str, list[Path]]] = {}
    for k, d in rs:
        title = f"μ = {fmt(k['mu'])}, μ_r = {fmt(k['mur'])}, coulomb {k['coulomb']}"
        cases.setdefault(title, {"grow": [], "box": [], "stress": []})[k["drive"]].append(d)
    lines = ["# Compression by the box against growth (study `drivers`)", "",
             f"Made by `inputs/reproduce.py --figures` at commit {analysis_commit()} from the runs of "
             "`inputs/reproduce.py drivers` (deck `inputs/in.compress`, `-var drive grow|box`, g_r = 0.2, "
             "Δt = t_c/25, springs first, 3 seeds each). Quasi-static loading states (E_k/E_p < "
             f"{EKEP_MAX:g}); e read "
             "off each run's local line (±10 % in the abscissa), mean ± standard error over the seeds; in "
             "brackets the difference to growth. Verdict: 'same' when every difference is within two "
             "standard errors or below 1 %.", "", "## At equal pressure in paper units", ""]
    lines += comparison_table(cases, "grow", (50, 100, 200, 500, 1000, 1500), "p")
    lines += ["", "## At equal p d/k (d = 2a: growth's a grows with nu, the box's is a_f throughout)", ""]
    lines += comparison_table(cases, "grow", (1e-3, 3e-3, 1e-2, 3e-2), "pdk")
    lines += ["", "## The stress path's equilibrium points: two-window Bauer fits", "",
              "The held loading targets of each case's seeds pooled and fitted in the paper's windows (errors from "
              "the fit's covariance; the unloading targets give the unloading stiffness of the table below).", "",
              "| case | window | points | e0 | h_s | n_s |", "|---|---|---:|---:|---:|---:|"]
    notes: list[str] = []
    for title, groups in cases.items():
        if groups.get("stress"):
            rows, why = held_states_rows(title, held_states_fit(groups["stress"]))
            lines += rows
            notes += why
    if notes:
        lines += ["", "n.d.: not determined by these points (an error above "
                  f"{MAX_RELATIVE_ERROR:g} of a parameter's value, the rule of every fit's n.d.):", ""] + notes
    lines += ["", "Unloading stiffness of the stress path, κ = −de/d ln p of the held unloading states (from the "
              "highest target down), mean ± standard error over the seeds:", "",
              "| case | seeds | κ |", "|---|---:|---:|"]
    for title, groups in cases.items():
        if groups.get("stress"):
            kappa, err, n = unloading_slope(groups["stress"])
            lines.append(f"| {title} | {n} | {kappa:.4f} ± {err:.4f} |")
    (out / "table.md").write_text("\n".join(lines) + "\n")
    panels = []
    for (mu, mur) in sorted({(k["mu"], k["mur"]) for k, _ in rs}):
        series = [Series(f"{drive}, coulomb {c}", [d for k, d in rs if (k["mu"], k["mur"], k["drive"], k["coulomb"])
                                                    == (mu, mur, drive, c)], f"C{i}")
                  for i, (drive, c) in enumerate((drive, c) for c in ("repulsive", "net")
                                                 for drive in ("grow", "box", "stress"))]
        panels.append(Panel(f"μ = {fmt(mu)}, μ_r = {fmt(mur)}", [x for x in series if x.runs], kind="mean"))
    made = [out / "table.md"]
    made += study_figure(panels, out, "drivers_e_p", "Box compression against growth: e(p) averaged over 3 seeds "
                         "(band ±1 std), g_r = 0.2, the fast method, both Coulomb readings.", (6, 4.5))
    return made
