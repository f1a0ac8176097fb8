"""The model ladder (issue 26): which pieces of the contact model the isotropic compression needs.

Per case (friction μ and Coulomb reading, at μ_r = 0.1) the full model and rungs that each leave a
piece out, grown seed by seed from the same gas (study `ladder` of inputs/studies.toml).  For each
rung the paired difference of its quasi-static e(p) to the full model's over p = 50-2000
(studies.accuracy.paired_error): the bias (the seeds' mean relative difference averaged over
log p) and the bound, the largest |Δe/e| + 2σ over the grid, below which the rung is shown to stay.
A verdict per tolerance: the piece is *not needed* when the bound lies below the tolerance, *needed*
when the largest |Δe/e| − 2σ over the grid lies above it (the difference is shown to exceed it
somewhere), else *unresolved* with these seeds.  The cost of each rung per particle-step, measured
side by side (bench/bench_contact.py's ladder variants, results/ladder/cost.csv), is its own
measurement: a rung that switches rolling or torsion off keeps the block at μ = 1e-12, so its runs
cost what the full model's do.

ladder_report writes results/ladder/: table.md (with provenance), verdicts.csv (what the end-of-run
report reads, presentation.report.ladder_line) and the figure error against cost.
"""

from __future__ import annotations

import csv
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from luding_analysis.physics.paper import EKEP_MAX
from luding_analysis.studies.accuracy import P_RANGE, Curve, curve, paired_error

TOLERANCES = (0.01, 0.03)
FULL = "full model"
PEER = "LAMMPS granular (the peer)"
#: the rungs in the table's order, and the piece(s) each leaves out
RUNGS = {
    FULL: "",
    "torsion off": "torsion",
    "rolling off": "rolling",
    "rolling and torsion off": "rolling and torsion",
    "sliding only": "rolling, torsion, adhesion and plasticity",
    "no plasticity": "plasticity",
    "no adhesion": "adhesion",
    "no rotational background damping": "rotational background damping",
    PEER: "Luding's law (LAMMPS granular instead)",
}
#: the bench variant (bench/bench_contact.py) that measures a rung's cost per particle-step
BENCH_PREFIX = "ladder: "
#: the columns of verdicts.csv
VERDICT_FIELDS = ("scene", "mu", "mu_r", "coulomb", "g_r", "N", "rung", "pieces", "seeds", "p_lo", "p_hi",
                  "bias", "bias_sem", "worst", "worst_sem", "worst_p", "bound", "lower",
                  "verdict_1pct", "verdict_3pct", "cost_ratio")


def rung_of(k: Mapping[str, object], k1_elastic: float = 100.0) -> str:
    """The rung a run of the ladder is, from its knobs (k1 = k̂2 = 100: no plasticity)."""
    if k["model"] == "granular":
        return PEER
    roll, tors = k["rolling"] == "off", k["torsion"] == "off"
    if roll and tors and k["kc"] == 0 and k["k1"] == k1_elastic:
        return "sliding only"
    if roll and tors:
        return "rolling and torsion off"
    if roll:
        return "rolling off"
    if tors:
        return "torsion off"
    if k["k1"] == k1_elastic:
        return "no plasticity"
    if k["kc"] == 0:
        return "no adhesion"
    if k["gbr"] == 0:
        return "no rotational background damping"
    return FULL


def case_of(mu: float, coulomb: str) -> str:
    """A case as the tables name it: the friction and the Coulomb reading."""
    return f"μ = {mu:g}, coulomb {coulomb}"


def verdict(bound: float, lower: float, tol: float) -> str:
    """not needed: shown below tol (bound < tol); needed: shown above it (lower > tol); else unresolved."""
    if math.isfinite(bound) and bound < tol:
        return "not needed"
    if math.isfinite(lower) and lower > tol:
        return "needed"
    return "unresolved"


@dataclass
class Rung:
    """One rung of one case against the full model of that case."""

    case: str
    mu: float
    coulomb: str
    rung: str
    seeds: tuple[int, ...]
    p_lo: float = math.nan
    p_hi: float = math.nan
    bias: float = math.nan       # relative, the seeds' mean over log p
    bias_sem: float = math.nan
    worst: float = math.nan      # the largest relative |mean difference| over the grid
    worst_sem: float = math.nan
    worst_p: float = math.nan
    bound: float = math.nan      # max (|Δe| + 2σ)/e
    lower: float = math.nan      # max (|Δe| − 2σ)/e
    cost_ratio: float = math.nan
    note: str = ""

    @property
    def pieces(self) -> str:
        return RUNGS.get(self.rung, self.rung)

    def verdicts(self) -> tuple[str, ...]:
        return tuple(verdict(self.bound, self.lower, t) for t in TOLERANCES)


def compare(case: str, mu: float, coulomb: str, rung: str, method: Mapping[int, Curve],
            reference: Mapping[int, Curve], p_range: tuple[float, float] = P_RANGE) -> Rung:
    """A rung's paired difference to the full model over the seeds both have."""
    seeds = tuple(sorted(set(method) & set(reference)))
    r = Rung(case, mu, coulomb, rung, seeds)
    if len(seeds) < 2:
        r.note = f"{len(seeds)} paired seed(s)"
        return r
    try:
        pe = paired_error([method[s] for s in seeds], [reference[s] for s in seeds], p_range)
    except ValueError as exc:   # no common quasi-static pressure in p_range
        r.note = str(exc)
        return r
    rel, sig = np.abs(pe.mean) / pe.ref_mean, pe.sem / pe.ref_mean
    i = int(np.argmax(rel))
    r.p_lo, r.p_hi = float(pe.grid[0]), float(pe.grid[-1])
    r.bias, r.bias_sem = pe.bias()
    r.worst, r.worst_sem, r.worst_p = float(rel[i]), float(sig[i]), float(pe.grid[i])
    r.bound = pe.bound(relative=True)
    r.lower = float(np.max(rel - 2 * sig))
    if r.p_lo > p_range[0] * 1.05:
        r.note = f"quasi-static in every run only from p = {r.p_lo:.3g}"
    return r


def ladder_rungs(curves: Mapping[tuple[float, str, str], Mapping[int, Curve]],
                 cost: Mapping[str, float] | None = None) -> list[Rung]:
    """Every rung of every case: curves[(mu, coulomb, rung)] = {seed: (p, e)}; each rung against the
    full model of its case (the peer, which has no reading, against each case's full model at its
    μ). cost: rung -> cost per particle-step over the full model's."""
    cases = sorted({(mu, c) for mu, c, rung in curves if rung == FULL}, key=lambda x: (x[1] != "repulsive", x[0]))
    out = []
    for mu, coulomb in cases:
        ref = curves[(mu, coulomb, FULL)]
        for rung in RUNGS:
            if rung == FULL:
                continue
            mine = curves.get((mu, coulomb, rung)) or (curves.get((mu, "repulsive", rung)) if rung == PEER else None)
            if not mine:
                continue
            r = compare(case_of(mu, coulomb), mu, coulomb, rung, mine, ref)
            r.cost_ratio = (cost or {}).get(rung, math.nan)
            out.append(r)
    return out


# ------------------------------------------------------------------ the table and the verdicts file

def _pct(x: float, digits: int = 2) -> str:
    return "–" if not math.isfinite(x) else f"{100 * x:.{digits}f}"


def _ratio(x: float) -> str:
    return "–" if not math.isfinite(x) else f"{x:.2f}"


def ladder_table(rungs: Sequence[Rung]) -> list[str]:
    """Markdown: the verdicts (a row per rung, a column per case, each naming its Coulomb reading),
    then every number per case."""
    cases = list(dict.fromkeys(r.case for r in rungs))
    names = [n for n in RUNGS if any(r.rung == n for r in rungs)]
    by = {(r.case, r.rung): r for r in rungs}
    tol = " / ".join(f"{100 * t:g} %" for t in TOLERANCES)
    lines = [f"### Verdicts (the piece left out: at {tol})", "",
             "| rung (leaves out) | cost per particle-step / full | " + " | ".join(cases) + " |",
             "|---|---:|" + "---|" * len(cases)]
    for n in names:
        cost = next((r.cost_ratio for r in rungs if r.rung == n and math.isfinite(r.cost_ratio)), math.nan)
        cells = []
        for c in cases:
            r = by.get((c, n))
            cells.append("" if r is None else f"bound {_pct(r.bound, 1)} %: " + " / ".join(r.verdicts()))
        lines.append(f"| {n} ({RUNGS[n]}) | {_ratio(cost)} | " + " | ".join(cells) + " |")
    lines += ["", "### Paired differences to the full model (relative, %)", "",
              "| case | rung | seeds | p compared | bias ± σ | largest \\|Δe/e\\| ± σ (at p) | bound \\|Δe/e\\| + 2σ | "
              "largest \\|Δe/e\\| − 2σ | " + " | ".join(f"{100 * t:g} %" for t in TOLERANCES) + " | cost / full | note |",
              "|---|---|---:|---|---:|---:|---:|---:|" + "---|" * len(TOLERANCES) + "---:|---|"]
    for r in rungs:
        lines.append(f"| {r.case} | {r.rung} | {len(r.seeds)} | {r.p_lo:.0f}–{r.p_hi:.0f} | "
                     f"{_pct(r.bias)} ± {_pct(r.bias_sem)} | {_pct(r.worst)} ± {_pct(r.worst_sem)} ({r.worst_p:.0f}) | "
                     f"{_pct(r.bound)} | {_pct(r.lower)} | " + " | ".join(r.verdicts())
                     + f" | {_ratio(r.cost_ratio)} | {r.note} |")
    return lines


def write_verdicts(rungs: Sequence[Rung], path: Path, scene: str = "compression", mu_r: float = 0.1,
                   g_r: float = 0.2, n: int = 1728) -> Path:
    """verdicts.csv: one row per case and rung (what the end-of-run report reads)."""
    def num(x: float) -> str:
        return "" if not math.isfinite(x) else f"{x:.6g}"

    with open(path, "w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(VERDICT_FIELDS)
        for r in rungs:
            w.writerow([scene, f"{r.mu:g}", f"{mu_r:g}", r.coulomb, f"{g_r:g}", n, r.rung, r.pieces, len(r.seeds),
                        num(r.p_lo), num(r.p_hi), num(r.bias), num(r.bias_sem), num(r.worst), num(r.worst_sem),
                        num(r.worst_p), num(r.bound), num(r.lower), *r.verdicts(), num(r.cost_ratio)])
    return path


def read_cost(path: Path) -> dict[str, float]:
    """rung -> cost per particle-step over the full model's, from bench_contact.py --csv (its ladder
    variants; the ratio paired by round), {} without the file."""
    if not Path(path).is_file():
        return {}
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    return {r["variant"][len(BENCH_PREFIX):]: float(r["ratio_paired"]) for r in rows
            if r["variant"].startswith(BENCH_PREFIX)}


# ------------------------------------------------------------------ the figure

SHORT = {"torsion off": "no torsion", "rolling off": "no rolling", "rolling and torsion off": "no roll./tors.",
         "sliding only": "sliding only", "no plasticity": "no plast.", "no adhesion": "no adhesion",
         "no rotational background damping": "no γ_br", PEER: "granular"}


def ladder_figure(rungs: Sequence[Rung], out: Path, stem: str, caption: str, provenance: dict) -> list[Path]:
    """Error against cost, one panel per case, one point per rung: the largest |Δe/e| over p = 50-2000
    (bar: from its value − 2σ to the bound, + 2σ), at the rung's cost per particle-step over the full
    model's (rungs without a measured cost at 1), with the 1 % and 3 % lines."""
    from luding_analysis.presentation.figures import plt, save

    cases = list(dict.fromkeys(r.case for r in rungs))
    fig, axes = plt.subplots(1, len(cases), figsize=(3.6 * len(cases), 3.8), squeeze=False, sharex=True, sharey=True)
    for ax, case in zip(axes[0], cases):
        for i, r in enumerate(x for x in rungs if x.case == case and math.isfinite(x.worst)):
            cost = r.cost_ratio if math.isfinite(r.cost_ratio) else 1.0
            y = 100 * max(r.worst, 1e-4)
            lo = 100 * max(r.lower, 1e-4)
            ax.errorbar([cost], [y], yerr=[[y - min(lo, y)], [100 * r.bound - y]], fmt="o", ms=4, capsize=2,
                        color=f"C{list(RUNGS).index(r.rung) % 10}")
            ax.annotate(SHORT.get(r.rung, r.rung), (cost, y), fontsize=6, xytext=(3, 2), textcoords="offset points")
        for t, ls in zip(TOLERANCES, ("--", ":")):
            ax.axhline(100 * t, color="k", ls=ls, lw=0.8, label=f"{100 * t:g} %")
        ax.set_yscale("log")
        ax.set_title(case, fontsize=9)
        ax.set_xlabel("cost per particle-step / full model")
        ax.grid(alpha=0.3, which="both")
    axes[0][0].set_ylabel("largest |Δe/e| over p = 50–2000 [%]")
    axes[0][0].legend(fontsize=7)
    return save(fig, out, stem, caption, provenance, pdf=False)


# ------------------------------------------------------------------ the report (reproduce.py --figures)

def _runs_info(d: Path) -> dict:
    return json.loads((Path(d) / "run.json").read_text())


def ladder_report(runs: Sequence[tuple[dict, Path]], out: Path, cost_csv: Path | None = None) -> list[Path]:
    """out/table.md, out/verdicts.csv and out/ladder.png from the study `ladder` (each run's knobs and
    its reduced folder; unreduced runs are left out) and the bench's cost table (out/cost.csv unless
    given). Nothing reduced: nothing written."""
    from luding_analysis.io.provenance import analysis_commit, product_provenance, read_provenance

    have = [(k, Path(d)) for k, d in runs if (Path(d) / "run.json").is_file() and (Path(d) / "e_p_loading.csv").is_file()]
    if not have:
        return []
    curves: dict[tuple[float, str, str], dict[int, Curve]] = {}
    info: dict[str, list[tuple[dict, dict]]] = {}
    for k, d in have:
        rung = rung_of(k)
        coulomb = "repulsive" if rung == PEER else k["coulomb"]
        curves.setdefault((k["mu"], coulomb, rung), {})[k["seed"]] = curve(d)
        info.setdefault(rung, []).append((k, _runs_info(d)))
    out.mkdir(parents=True, exist_ok=True)
    cost_csv = Path(cost_csv) if cost_csv else out / "cost.csv"
    cost = read_cost(cost_csv)
    if cost and FULL in cost:
        cost = {n: c / cost[FULL] for n, c in cost.items()}
    rungs = ladder_rungs(curves, cost)
    seeds = sorted({k["seed"] for k, _ in have})
    versions = sorted({str(i.get("deck", {}).get("version", "?")) for rs in info.values() for _, i in rs})
    blobs = sorted({str(i.get("deck", {}).get("blob", "?"))[:12] for rs in info.values() for _, i in rs})
    steps = {n: np.mean([float(i.get("steps", 0)) for _, i in rs]) for n, rs in info.items()}
    wall = {n: np.mean([float(i.get("wall_s", 0)) for _, i in rs]) for n, rs in info.items()}
    cpus = sorted({i.get("machine", {}).get("cpu", "?") for rs in info.values() for _, i in rs})
    lines = ["# The model ladder: which pieces of the contact model the isotropic compression needs (study `ladder`)",
             "",
             f"Made by `inputs/reproduce.py --figures` (luding_analysis.studies.ladder) at commit {analysis_commit()} "
             f"from the {len(have)} runs of `inputs/reproduce.py ladder` (deck `inputs/in.compress`, version "
             f"{', '.join(versions)}, blob {', '.join(blobs)}; `-var gas start`: every rung of a seed grows from that "
             f"seed's gas, the paired study's; seeds {', '.join(map(str, seeds))}). 1728 spheres, g_r = 0.2, μ_r = 0.1, "
             "Table 2 but for the piece a rung leaves out; the fast method (Δt = t_c/25, springs first), the peer "
             "LAMMPS granular (hooke, linear_history, sds rolling and twisting; no adhesion, no plasticity) at its "
             "fixed Δt = 8·10⁻⁶. Rolling or torsion *off* keeps its block with μ = 10⁻¹² (the gas's blocks); "
             "sliding only is rolling and torsion off with k_c = 0 and k₁ = k̂₂ = 100, no plasticity k₁ = k̂₂ = 100, "
             "no adhesion k_c = 0, no rotational background damping γ_br = 0.",
             "",
             f"Each rung against the full model of its case, seed by seed, on 100 pressures log-spaced over "
             f"p = {P_RANGE[0]:g}–{P_RANGE[1]:g} where every run of the comparison is quasi-static (E_k/E_p < "
             f"{EKEP_MAX:g} from there on up; a shorter range is noted, the densest state, ν = 0.75, may end it "
             "below 2000): the bias (the seeds' mean of Δe/e averaged over log p ± its "
             "standard error), the largest |Δe/e| of the seeds' mean over the grid ± σ (the paired standard error), "
             "the bound max(|Δe| + 2σ)/e and max(|Δe| − 2σ)/e. Verdict per tolerance: **not needed** when the bound "
             "lies below it, **needed** when max(|Δe| − 2σ)/e lies above it, else **unresolved**. The peer has no "
             "adhesion, so its reading is moot: the same runs stand against both readings' full models.",
             ""]
    lines += ladder_table(rungs)
    cost_note = ("Cost per particle-step over the full model's: `cost.md` (bench/bench_contact.py, the rungs' "
                 "pair styles and damping fixes side by side on one dense state; a dropped block, not μ = 10⁻¹²)"
                 if cost else "Cost per particle-step: not measured (no cost.csv)")
    lines += ["", "### Cost", "", cost_note + ". The runs' own steps and wall times (run.json; "
              f"{', '.join(cpus)}, one MPI rank per run, two runs at a time on 2 cores, beside whatever else ran "
              "there: upper bounds, not the rungs' cost):", "",
              "| rung | runs | steps per run | wall per run [s] |", "|---|---:|---:|---:|"]
    for n in RUNGS:
        if n in steps:
            lines.append(f"| {n} | {len(info[n])} | {steps[n]:.0f} | {wall[n]:.0f} |")
    (out / "table.md").write_text("\n".join(lines) + "\n")
    written = [out / "table.md", write_verdicts(rungs, out / "verdicts.csv")]
    prov = product_provenance([(d.name, read_provenance(d / "provenance.json")) for _, d in have
                               if (d / "provenance.json").is_file()])
    written += ladder_figure(rungs, out, "ladder", "The model ladder of the isotropic compression (1728 spheres, "
                             "g_r = 0.2, μ_r = 0.1, 5 paired seeds): each rung's largest |Δe/e| to the full model over "
                             "p = 50–2000 (bar: −2σ to the bound, +2σ) against its cost per particle-step over the "
                             "full model's (bench/bench_contact.py; 1 where not measured); dashed 1 %, dotted 3 %.",
                             prov)
    return written
