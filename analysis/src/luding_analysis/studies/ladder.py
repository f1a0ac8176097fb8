"""The model ladder (issue 26): which pieces of the contact model a scene needs.

Per scene and case the full model and rungs that each leave a piece out, started seed by seed from
the same state: the isotropic compression (study `ladder`: per friction μ and Coulomb reading, at
μ_r = 0.1, grown from the same gas), the tension after consolidation at p_c = 500 (study
`ladder_tension`, from the same gas), the laterally periodic die compaction (inputs/plates.py's
die ladder, from the same random loose start) and LAMMPS' rotating drum with a rough cohesionless
powder (inputs/drum/study.py's, paired by pour seed).  For each rung the paired difference of the scene's
observable to the full model's: a curve (e(p) over p = 50-2000, e(σ_top) over σ_top = 50-1000;
studies.accuracy.paired_error) or one number per run (σ_t, K₀, the drum's angle; compare_scalar).  The bias (the
seeds' mean relative difference, averaged over the curve's grid) and the bound, the largest
|Δ/x| + 2σ, below which the rung is shown to stay.  A verdict per tolerance: the piece is *not needed*
when the bound lies below the tolerance, *needed* when the largest |Δ/x| − 2σ lies above it (the
difference is shown to exceed it somewhere), else *unresolved* with these seeds.  The cost of each
rung per particle-step, measured side by side (bench/bench_contact.py's ladder variants,
results/ladder/cost.csv), is its own measurement: a rung of in.compress that switches rolling or
torsion off keeps the block at μ = 1e-12, so its runs cost what the full model's do.

ladder_report writes results/ladder/: per scene a table (table.md: compression; tension.md; die.md;
drum.md, each with provenance) and a figure (error against cost), and verdicts.csv over all scenes
(what the end-of-run report reads, presentation.report.ladder_line).
"""

from __future__ import annotations

import csv
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping, NamedTuple, Sequence

import numpy as np

from luding_analysis.physics.paper import EKEP_MAX
from luding_analysis.physics.stats import seed_mean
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
    "rolling off and no rotational background damping": "rolling and rotational background damping",
    "sliding only": "rolling, torsion, adhesion and plasticity",
    "no plasticity": "plasticity",
    "no adhesion": "adhesion",
    "no rotational background damping": "rotational background damping",
    PEER: "Luding's law (LAMMPS granular instead)",
}
#: the bench variant (bench/bench_contact.py) that measures a rung's cost per particle-step
BENCH_PREFIX = "ladder: "
#: the columns of verdicts.csv
VERDICT_FIELDS = ("scene", "observable", "mu", "mu_r", "coulomb", "g_r", "N", "rung", "pieces", "seeds", "p_lo", "p_hi",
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
    if roll and k["gbr"] == 0:
        return "rolling off and no rotational background damping"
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
    observable: str = "e(p)"     # what is compared: a curve over [p_lo, p_hi] or one number per run
    scene: str = "compression"   # the scene of SCENES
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
    def span(self) -> str:
        """What was compared: the observable, over the range its curve was compared on."""
        if math.isfinite(self.p_lo):
            return f"{self.observable}, {self.p_lo:.0f}–{self.p_hi:.0f}"
        return self.observable

    @property
    def pieces(self) -> str:
        return RUNGS.get(self.rung, self.rung)

    def verdicts(self) -> tuple[str, ...]:
        return tuple(verdict(self.bound, self.lower, t) for t in TOLERANCES)


def compare(case: str, mu: float, coulomb: str, rung: str, method: Mapping[int, Curve],
            reference: Mapping[int, Curve], p_range: tuple[float, float] = P_RANGE,
            observable: str = "e(p)") -> Rung:
    """A rung's paired difference to the full model over the seeds both have: curves (x, e) on
    a grid log-spaced over p_range where every curve of the comparison has states."""
    seeds = tuple(sorted(set(method) & set(reference)))
    r = Rung(case, mu, coulomb, rung, seeds, observable)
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
        r.note = (f"quasi-static in every run only from p = {r.p_lo:.3g}" if observable == "e(p)"
                  else f"every run has states only from {r.p_lo:.3g} on")
    return r


def compare_scalar(case: str, mu: float, coulomb: str, rung: str, method: Mapping[int, float],
                   reference: Mapping[int, float], observable: str) -> Rung:
    """A rung's paired difference to the full model in one number per run (σ_t, K₀): per seed
    (x_rung − x_full) over the full model's seed mean; its mean ± standard error is the bias, the
    largest difference and (± 2σ) the bound and the lower limit."""
    seeds = tuple(sorted(set(method) & set(reference)))
    r = Rung(case, mu, coulomb, rung, seeds, observable)
    if len(seeds) < 2:
        r.note = f"{len(seeds)} paired seed(s)"
        return r
    ref = np.array([reference[s] for s in seeds])
    mean, sem = seed_mean((np.array([method[s] for s in seeds]) - ref) / np.mean(ref))
    r.bias, r.bias_sem = float(mean), float(sem)
    r.worst, r.worst_sem = abs(r.bias), r.bias_sem
    r.bound, r.lower = r.worst + 2 * sem, r.worst - 2 * sem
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
              "| case | rung | seeds | compared | bias ± σ | largest \\|Δ/x\\| ± σ (at) | bound \\|Δ/x\\| + 2σ | "
              "largest \\|Δ/x\\| − 2σ | " + " | ".join(f"{100 * t:g} %" for t in TOLERANCES) + " | cost / full | note |",
              "|---|---|---:|---|---:|---:|---:|---:|" + "---|" * len(TOLERANCES) + "---:|---|"]
    for r in rungs:
        at = f" ({r.worst_p:.0f})" if math.isfinite(r.worst_p) else ""
        lines.append(f"| {r.case} | {r.rung} | {len(r.seeds)} | {r.span} | "
                     f"{_pct(r.bias)} ± {_pct(r.bias_sem)} | {_pct(r.worst)} ± {_pct(r.worst_sem)}{at} | "
                     f"{_pct(r.bound)} | {_pct(r.lower)} | " + " | ".join(r.verdicts())
                     + f" | {_ratio(r.cost_ratio)} | {r.note} |")
    return lines


@dataclass(frozen=True)
class Scene:
    """A scene of the ladder: what its verdicts.csv rows say of it, its table's file and title."""

    name: str
    mu_r: float
    g_r: float | None
    n: int
    stem: str
    title: str


SCENES = {s.name: s for s in (
    Scene("compression", 0.1, 0.2, 1728, "table", "the isotropic compression (study `ladder`)"),
    Scene("tension", 0.1, 0.2, 1728, "tension", "the tension after consolidation (study `ladder_tension`)"),
    Scene("die", 0.1, None, 1000, "die", "the laterally periodic die compaction (inputs/plates.py, `ladder_die_*`)"),
    Scene("drum", 0.1, None, 4000, "drum", "LAMMPS' rotating drum, both types rough (inputs/drum/study.py, `rough*`)"),
    Scene("hopper", 0.0, None, 10764, "hopper", "the silo's discharge (inputs/hopper/study.py, `elastic_*`)"),
)}


def write_verdicts(rungs: Sequence[Rung], path: Path) -> Path:
    """verdicts.csv: one row per scene, case and rung (what the end-of-run report reads)."""
    def num(x: float) -> str:
        return "" if not math.isfinite(x) else f"{x:.6g}"

    with open(path, "w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(VERDICT_FIELDS)
        for r in rungs:
            sc = SCENES[r.scene]
            w.writerow([r.scene, r.observable, f"{r.mu:g}", f"{sc.mu_r:g}", r.coulomb,
                        "" if sc.g_r is None else f"{sc.g_r:g}", sc.n, r.rung, r.pieces, len(r.seeds),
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
         "rolling off and no rotational background damping": "no roll./γ_br",
         "sliding only": "sliding only", "no plasticity": "no plast.", "no adhesion": "no adhesion",
         "no rotational background damping": "no γ_br", PEER: "granular"}


def ladder_figure(rungs: Sequence[Rung], out: Path, stem: str, caption: str, provenance: dict,
                  ylabel: str = "largest |Δe/e| over p = 50–2000 [%]") -> list[Path]:
    """Error against cost, one panel per case, one point per rung: the largest relative difference of
    the case's observable (bar: from its value − 2σ to the bound, + 2σ), at the rung's cost per
    particle-step over the full model's (rungs without a measured cost at 1), with the 1 % and 3 % lines."""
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
    axes[0][0].set_ylabel(ylabel)
    axes[0][0].legend(fontsize=7)
    return save(fig, out, stem, caption, provenance, pdf=False)


# ------------------------------------------------------------------ the scenes' rungs

def _norm_cost(cost_csv: Path) -> dict[str, float]:
    cost = read_cost(cost_csv)
    return {n: c / cost[FULL] for n, c in cost.items()} if FULL in cost else cost


def _blob(d: Path) -> str:
    return str(_runs_info(d).get("deck", {}).get("blob", "?"))[:8]


def note_deck_versions(rungs: list[Rung], blobs: Mapping[tuple[str, str], set[str]]) -> list[Rung]:
    """Say where a rung's runs and its full model's were made by different versions of the deck
    (blobs[(case, rung)]: the deck blobs of its runs): paired by seed, but not by code."""
    for r in rungs:
        mine, full = blobs.get((r.case, r.rung), set()), blobs.get((r.case, FULL), set())
        if mine and full and mine != full:
            r.note = "; ".join(x for x in (r.note, f"deck blobs {', '.join(sorted(mine))} against the full "
                                           f"model's {', '.join(sorted(full))}") if x)
    return rungs


def compression_rungs(runs: Sequence[tuple[dict, Path]], cost: Mapping[str, float]) -> list[Rung]:
    """The compression ladder: each rung's e(p) against its case's full model (ladder_rungs)."""
    curves: dict[tuple[float, str, str], dict[int, Curve]] = {}
    blobs: dict[tuple[str, str], set[str]] = {}
    for k, d in runs:
        rung = rung_of(k)
        coulomb = "repulsive" if rung == PEER else k["coulomb"]
        curves.setdefault((k["mu"], coulomb, rung), {})[k["seed"]] = curve(d)
        blobs.setdefault((case_of(k["mu"], coulomb), rung), set()).add(_blob(d))
    rungs = ladder_rungs(curves, cost)
    # the peer stands against both readings' full models: its runs' blobs are the repulsive case's
    for r in rungs:
        if r.rung == PEER:
            blobs[(r.case, PEER)] = blobs.get((case_of(r.mu, "repulsive"), PEER), set())
    return note_deck_versions(rungs, blobs)


class Case(NamedTuple):
    """A case of a scene observed by one number per run: its label in the tables, μ, reading, and
    what else names it (the silo's orifice)."""

    label: str
    mu: float
    coulomb: str
    tag: str = ""


#: one number per run: case -> rung -> seed -> value
ScalarValues = dict[Case, dict[str, dict[int, float]]]


def scalar_rungs(values: ScalarValues, scene: str, observable: str, cost: Mapping[str, float]) -> list[Rung]:
    """Each rung of each case against the case's full model (compare_scalar), in the cases' order."""
    out = []
    for case, by_rung in values.items():
        for rung in RUNGS:
            if rung != FULL and rung in by_rung and FULL in by_rung:
                r = compare_scalar(case.label, case.mu, case.coulomb, rung, by_rung[rung], by_rung[FULL], observable)
                r.scene, r.cost_ratio = scene, cost.get(rung, math.nan)
                out.append(r)
    return out


def _tension_case(k: Mapping) -> Case:
    return Case(f"σ_t after p_c = {k['stargets']}, {case_of(k['mu'], k['coulomb'])}", k["mu"], k["coulomb"])


def tension_values(runs: Sequence[tuple[dict, Path]]) -> ScalarValues:
    """The tensile strength σ_t of each run, per p_c, μ and reading."""
    from luding_analysis.studies.tension import read_tension

    values: ScalarValues = {}
    for k, d in sorted(runs, key=lambda kd: (kd[0]["stargets"], kd[0]["mu"], kd[0]["coulomb"])):
        values.setdefault(_tension_case(k), {}).setdefault(rung_of(k), {})[k["seed"]] = read_tension(d).strength
    return values


def tension_rungs(runs: Sequence[tuple[dict, Path]], cost: Mapping[str, float],
                  values: ScalarValues | None = None) -> list[Rung]:
    """The tension ladder: each rung's tensile strength σ_t against the full model's, per p_c, μ and
    reading (values: tension_values of the runs, when already read)."""
    blobs: dict[tuple[str, str], set[str]] = {}
    for k, d in runs:
        blobs.setdefault((_tension_case(k).label, rung_of(k)), set()).add(_blob(d))
    rungs = scalar_rungs(values if values is not None else tension_values(runs), "tension", "σ_t", cost)
    return note_deck_versions(rungs, blobs)


#: the die ladder's scene: in.plates' knobs that its runs share (the rest the deck's defaults), and
#: the stress range e(σ_top) is compared over
DIE_SCENE = {"test": "compact", "lateral": "periodic", "sides": "pair", "ptarget": 1000.0}
DIE_RANGE = (50.0, 1000.0)
#: in.plates' knobs that make a rung of the die ladder (with the seed, the run's own)
DIE_RUNG_KNOBS = ("rolling", "torsion", "kc", "k1", "gbr", "seed")


def die_runs(plates: Path) -> list[tuple[dict, Path]]:
    """The runs of the die ladder among the reduced in.plates runs in `plates` (results/plates/):
    those whose provenance holds the die scene with Table 2 but for a rung's knobs; each with its
    knobs (in.plates' names, the deck's defaults filled in: a run from before a knob existed ran it
    at its default)."""
    from luding_analysis.io.decks import PLATES
    from luding_analysis.io.provenance import read_provenance

    written = [x for x in PLATES.knobs if x.provenance]
    want = {**{x.name: x.coerce(x.default) for x in written}, **DIE_SCENE}
    out = []
    for f in sorted(Path(plates).glob("*/provenance.json")):
        params = read_provenance(f).params
        k = {x.name: x.coerce(params.get(x.provenance, x.default)) for x in written}
        if all(k[n] == v for n, v in want.items() if n not in DIE_RUNG_KNOBS):
            out.append((k, f.parent))
    return out


def die_rungs(runs: Sequence[tuple[dict, Path]], cost: Mapping[str, float]) -> list[Rung]:
    """The die ladder: each rung's e(σ_top) on loading (σ_top = 50-1000) and K₀ at the held state
    against the full model's."""
    from luding_analysis.studies.plates import read_plates

    curves: dict[str, dict[int, Curve]] = {}
    k0: dict[str, dict[int, float]] = {}
    mu = coulomb = None
    for k, d in runs:
        rung = rung_of({**k, "model": "luding"})
        pr = read_plates(d)
        curves.setdefault(rung, {})[k["seed"]] = pr.loading_curve()
        k0.setdefault(rung, {})[k["seed"]] = pr.consolidated["K0"]
        mu, coulomb = k["mu"], k["coulomb"]
    out = []
    if FULL not in curves:
        return out
    for rung in RUNGS:
        if rung == FULL or rung not in curves:
            continue
        for r in (compare(f"e(σ_top), {case_of(mu, coulomb)}", mu, coulomb, rung, curves[rung], curves[FULL],
                          DIE_RANGE, "e(σ_top)"),
                  compare_scalar(f"K₀, {case_of(mu, coulomb)}", mu, coulomb, rung, k0[rung], k0[FULL], "K₀")):
            r.scene, r.cost_ratio = "die", cost.get(rung, math.nan)
            out.append(r)
    return out


#: the drum ladder's scene (inputs/drum/study.py): LAMMPS' drum poured for 20000 steps and turned
#: once in 40000; the rough law's k1 without plasticity
DRUM_SCENE = {"tpour": "20000", "trot": "40000"}
DRUM_K2 = 10000.0


def drum_rung(params: Mapping[str, str]) -> str | None:
    """The rung a drum run is (None: not the ladder's): both types rough with Table 2's pieces
    switched by k1, rolling and torsion; plain (normal and tangential, elastic) is sliding only,
    LAMMPS granular the peer."""
    if params.get("program") or any(params.get(k) != v for k, v in DRUM_SCENE.items()):
        return None
    if params.get("grains") == "plain":
        return PEER if params.get("model") == "granular" else "sliding only"
    if params.get("grains") != "rough" or params.get("model") != "luding":
        return None
    elastic = float(params.get("k1", 5000)) == DRUM_K2
    off = (params.get("rolling", "on") == "off", params.get("torsion", "on") == "off", elastic)
    return {(False, False, False): FULL, (False, True, False): "torsion off", (True, False, False): "rolling off",
            (True, True, False): "rolling and torsion off", (False, False, True): "no plasticity"}.get(off)


def drum_runs(drum: Path) -> list[tuple[dict, Path]]:
    """The drum ladder's kept runs in `drum` (results/drum/): their params (provenance.json) with
    the rung."""
    from luding_analysis.io.provenance import read_provenance

    out = []
    for f in sorted(Path(drum).glob("*/provenance.json")):
        params = {k: str(v) for k, v in read_provenance(f).params.items()}
        rung = drum_rung(params)
        if rung is not None and (f.parent / "angles.csv").is_file():
            out.append(({**params, "rung": rung, "seed": int(params["seed"])}, f.parent))
    return out


DRUM_CASE = Case("dynamic angle, μ = 0.5, coulomb repulsive", 0.5, "repulsive")


def drum_values(runs: Sequence[tuple[dict, Path]]) -> ScalarValues:
    """The dynamic angle of repose of each run (the frames' mean over the second half of the turn,
    studies.drum.steady_mean)."""
    from luding_analysis.studies.drum import read_angles, steady_mean

    values: ScalarValues = {DRUM_CASE: {}}
    for k, d in runs:
        values[DRUM_CASE].setdefault(k["rung"], {})[k["seed"]] = steady_mean(read_angles(d)[1])[0]
    return values


def drum_rungs(runs: Sequence[tuple[dict, Path]], cost: Mapping[str, float],
               values: ScalarValues | None = None) -> list[Rung]:
    """The drum ladder: each rung's dynamic angle of repose against the full model's, paired by pour
    seed (values: drum_values of the runs, when already read)."""
    return scalar_rungs(values if values is not None else drum_values(runs), "drum", "angle", cost)


def hopper_rung(params: Mapping[str, str]) -> str | None:
    """The rung a cohesionless discharge of the silo is (None: not the ladder's): Luding's law as the
    study runs it (sliding with plasticity; the scene has no rolling, torsion or adhesion), without
    plasticity (k1 = k2: -var k1r 1), or LAMMPS granular."""
    if params.get("stage") != "flow" or params.get("program") or str(params.get("kc", "0")) != "0":
        return None
    if params.get("model") == "granular":
        return PEER
    return "no plasticity" if float(params.get("k1r", 0.2)) == 1.0 else FULL


def hopper_runs(hopper: Path) -> list[tuple[dict, Path]]:
    """The silo's kept cohesionless discharges in `hopper` (results/hopper/) with their rung, at the
    orifices where a rung of this plugin's law ran (the peer's runs there too)."""
    from luding_analysis.io.provenance import read_provenance

    out = []
    for f in sorted(Path(hopper).glob("*/provenance.json")):
        params = {k: str(v) for k, v in read_provenance(f).params.items()}
        rung = hopper_rung(params)
        if rung is not None and (f.parent / "log.lammps.gz").is_file():
            out.append(({**params, "rung": rung, "seed": int(params["seed"])}, f.parent))
    laddered = {k["D"] for k, _ in out if k["rung"] not in (FULL, PEER)}
    return [(k, d) for k, d in out if k["D"] in laddered]


def hopper_values(runs: Sequence[tuple[dict, Path]]) -> ScalarValues:
    """The flow rate W of each discharge (0 where it arched), per orifice."""
    from luding_analysis.studies.hopper import STEADY_AFTER, read_discharge

    values: ScalarValues = {}
    for k, d in sorted(runs, key=lambda kd: float(kd[0]["D"])):
        q = read_discharge(d / "log.lammps.gz", STEADY_AFTER)
        case = Case(f"W at D = {k['D']} d, μ = 0.5, coulomb repulsive", 0.5, "repulsive", k["D"])
        values.setdefault(case, {}).setdefault(k["rung"], {})[k["seed"]] = q.rate if q.flowing else 0.0
    return values


def hopper_rungs(runs: Sequence[tuple[dict, Path]], cost: Mapping[str, float],
                 values: ScalarValues | None = None) -> list[Rung]:
    """The silo's ladder: each rung's flow rate W at an orifice against the full model's, paired by
    filled silo (seed); a rung of one seed stays unresolved (values: hopper_values, when read)."""
    return scalar_rungs(values if values is not None else hopper_values(runs), "hopper", "W", cost)


# ------------------------------------------------------------------ the report (reproduce.py --figures)

def _runs_info(d: Path) -> dict:
    return json.loads((Path(d) / "run.json").read_text())


def _walls_table(have: Sequence[tuple[dict, Path]]) -> tuple[list[str], list[str]]:
    """The runs' own steps and wall times per rung (run.json), and the machines they name."""
    info: dict[str, list[dict]] = {}
    for k, d in have:
        info.setdefault(rung_of(k), []).append(_runs_info(d))
    cpus = sorted({i.get("machine", {}).get("cpu", "?") for rs in info.values() for i in rs})
    lines = ["| rung | runs | steps per run | wall per run [s] |", "|---|---:|---:|---:|"]
    for n in RUNGS:
        if n in info:
            steps = np.mean([float(i.get("steps", 0)) for i in info[n]])
            wall = np.mean([float(i.get("wall_s", 0)) for i in info[n]])
            lines.append(f"| {n} | {len(info[n])} | {steps:.0f} | {wall:.0f} |")
    return lines, cpus


def _deck_line(have: Sequence[tuple[dict, Path]]) -> str:
    infos = [_runs_info(d) for _, d in have]
    versions = sorted({str(i.get("deck", {}).get("version", "?")) for i in infos})
    blobs = sorted({str(i.get("deck", {}).get("blob", "?"))[:12] for i in infos})
    return f"version {', '.join(versions)}, blob {', '.join(blobs)}"


VERDICT_RULE = ("Verdict per tolerance: **not needed** when the bound lies below it, **needed** when the "
                "largest |Δ/x| − 2σ lies above it, else **unresolved**.")


def _cost_note(cost: Mapping[str, float]) -> str:
    return ("Cost per particle-step over the full model's: `cost.md` (bench/bench_contact.py, the rungs' pair "
            "styles and damping fixes side by side on one dense state of the compression; a dropped block, not "
            "μ = 10⁻¹²)" if cost else "Cost per particle-step: not measured (no cost.csv)")


def _mean_rows(values: ScalarValues, value_format: str = "{m:.4g} ± {e:.2g}", tag: bool = False) -> list[str]:
    """Table rows: per case and rung the runs' mean ± standard error (the case's tag first, if asked)."""
    rows = []
    for case, by_rung in values.items():
        for n in RUNGS:
            if n in by_rung:
                m, e = seed_mean(list(by_rung[n].values()))
                cells = ([case.tag] if tag else []) + [n, str(len(by_rung[n])), value_format.format(m=m, e=e)]
                rows.append("| " + " | ".join(cells) + " |")
    return rows


def compression_table(have: Sequence[tuple[dict, Path]], rungs: Sequence[Rung], cost: Mapping[str, float]) -> list[str]:
    from luding_analysis.io.provenance import analysis_commit

    seeds = sorted({k["seed"] for k, _ in have})
    walls, cpus = _walls_table(have)
    lines = ["# The model ladder: which pieces of the contact model the isotropic compression needs (study `ladder`)",
             "",
             f"Made by `inputs/reproduce.py --figures` (luding_analysis.studies.ladder) at commit {analysis_commit()} "
             f"from the {len(have)} runs of `inputs/reproduce.py ladder` (deck `inputs/in.compress`, "
             f"{_deck_line(have)}; `-var gas start`: every rung of a seed grows from that "
             f"seed's gas, the paired study's; seeds {', '.join(map(str, seeds))}). 1728 spheres, g_r = 0.2, μ_r = 0.1, "
             "Table 2 but for the piece a rung leaves out; the fast method (Δt = t_c/25, springs first), the peer "
             "LAMMPS granular (hooke, linear_history, sds rolling and twisting; no adhesion, no plasticity) at its "
             "fixed Δt = 8·10⁻⁶. Rolling or torsion *off* keeps its block with μ = 10⁻¹² (the gas's blocks); "
             "sliding only is rolling and torsion off with k_c = 0 and k₁ = k̂₂ = 100, no plasticity k₁ = k̂₂ = 100, "
             "no adhesion k_c = 0, no rotational background damping γ_br = 0. The other scenes: "
             "`tension.md`, `die.md`, `drum.md`, `hopper.md`.",
             "",
             f"Each rung against the full model of its case, seed by seed, on 100 pressures log-spaced over "
             f"p = {P_RANGE[0]:g}–{P_RANGE[1]:g} where every run of the comparison is quasi-static (E_k/E_p < "
             f"{EKEP_MAX:g} from there on up; a shorter range is noted, the densest state, ν = 0.75, may end it "
             "below 2000): the bias (the seeds' mean of Δe/e averaged over log p ± its "
             "standard error), the largest |Δe/e| of the seeds' mean over the grid ± σ (the paired standard error), "
             "the bound max(|Δe| + 2σ)/e and max(|Δe| − 2σ)/e. " + VERDICT_RULE + " The peer has no "
             "adhesion, so its reading is moot: the same runs stand against both readings' full models.",
             ""]
    lines += ladder_table(rungs)
    lines += ["", "### Cost", "", _cost_note(cost) + ". The runs' own steps and wall times (run.json; "
              f"{', '.join(cpus)}, one MPI rank per run, two runs at a time on 2 cores, beside whatever else ran "
              "there: upper bounds, not the rungs' cost):", ""] + walls
    return lines


def tension_table(have: Sequence[tuple[dict, Path]], values: ScalarValues, rungs: Sequence[Rung],
                  cost: Mapping[str, float]) -> list[str]:
    from luding_analysis.io.provenance import analysis_commit

    seeds = sorted({k["seed"] for k, _ in have})
    walls, cpus = _walls_table(have)
    lines = ["# The model ladder: which pieces of the contact model the tension after consolidation needs "
             "(study `ladder_tension`)", "",
             f"Made by `inputs/reproduce.py --figures` (luding_analysis.studies.ladder) at commit {analysis_commit()} "
             f"from the {len(have)} runs of `inputs/reproduce.py ladder_tension` (deck `inputs/in.compress "
             f"-var drive stress -var stargets 500 -var tension 0.2`, {_deck_line(have)}; every rung of a seed "
             f"makes the same gas, the disordering stage's law being the same for every rung (a gas restart cannot "
             f"serve: the servo's change_box is refused after a restart with per-atom history); seeds "
             f"{', '.join(map(str, seeds))}). 1728 spheres, μ = 1, μ_r = 0.1, `coulomb repulsive`, consolidated by "
             "the stress servo (largest strain rate 0.2) at p_c = 500, unloaded to p = 1 and pulled along z at the "
             "true strain rate 0.2 with the lateral sides at zero stress (the tension study's scene); the fast "
             "method (Δt = t_c/25, springs first); the rungs as in `table.md`. The observable is the tensile "
             "strength σ_t (the largest σ_zz within a strain of 0.1), one number per run: each rung's paired "
             "relative difference Δσ_t/σ_t (per seed, over the full model's seed mean) ± σ, the bound |Δ/x| + 2σ. "
             + VERDICT_RULE + " Sliding only and the peer (LAMMPS granular, no adhesion) are not run: without "
             "adhesion there is no tensile strength, as the no-adhesion rung shows.", "",
             "| rung | seeds | σ_t (mean ± standard error) |", "|---|---:|---:|"]
    lines += _mean_rows(values)
    lines += [""] + ladder_table(rungs)
    lines += ["", "### Cost", "", _cost_note(cost) + "; the tension's runs use the same pair style and damping. "
              f"The runs' own steps and wall times (run.json; {', '.join(cpus)}, one MPI rank per run, two runs at "
              "a time on 2 cores, beside other work):", ""] + walls
    return lines


def die_table(have: Sequence[tuple[dict, Path]], rungs: Sequence[Rung], cost: Mapping[str, float]) -> list[str]:
    from luding_analysis.io.provenance import analysis_commit
    from luding_analysis.studies.plates import read_plates

    seeds = sorted({k["seed"] for k, _ in have})
    rows: dict[str, list[dict]] = {}
    for k, d in have:
        pr = read_plates(d)
        sig, e = pr.loading_curve()
        # the held state's e moves in steps of the piston's stroke per check (0.02 here): e on
        # the loading front at the target stress says more
        e_target = float(np.interp(np.log(DIE_RANGE[1]), np.log(sig), e))
        rows.setdefault(rung_of({**k, "model": "luding"}), []).append({**pr.consolidated, "e_target": e_target})
    lines = ["# The model ladder: which pieces of the contact model the die compaction needs (`ladder_die_*`)", "",
             f"Made by `inputs/reproduce.py --figures` (luding_analysis.studies.ladder) at commit {analysis_commit()} "
             f"from the {len(have)} runs of `inputs/plates.py die_periodic ladder_die` in results/plates/ (deck "
             f"`inputs/in.plates`, fix wall/luding; each run's command and commit in its provenance.json; seeds "
             f"{', '.join(map(str, seeds))}, every rung of a seed from the same random loose start at ν = 0.25). "
             "1000 spheres of Table 2 (μ = 1, μ_r = 0.1, k_c = 100), `coulomb repulsive`, Δt = 8·10⁻⁶ with the "
             "springs first, laterally periodic, between plates that take the particles' own law (`fix wall/luding "
             "pair`); the piston loads at 0.5 H₀ per time unit to σ_top = 1000 and holds for 0.05. Rolling or "
             "torsion *off* leaves its block out (pair and walls); sliding only also k_c = 0 and k₁ = k̂₂ = 100. "
             "Observables: e(σ_top) on loading (the loading front, on 100 stresses log-spaced over "
             f"σ_top = {DIE_RANGE[0]:g}–{DIE_RANGE[1]:g}) and K₀ = (σ_xx + σ_yy)/(2σ_top) at the held state, "
             "each rung's paired relative difference to the full model ± σ and the bound |Δ/x| + 2σ (the curve: "
             "the largest over the grid). " + VERDICT_RULE + " The peer (LAMMPS granular) is not run: its walls "
             "(fix wall/gran) move only on a prescribed wiggle or shear, not under a stress servo.", "",
             f"| rung | seeds | e at σ_top = {DIE_RANGE[1]:g} (loading) | σ_top held | K₀ held |",
             "|---|---:|---:|---:|---:|"]
    for n in RUNGS:
        if n in rows:
            cells = [seed_mean([c[q] for c in rows[n]]) for q in ("e_target", "sigma_top", "K0")]
            lines.append(f"| {n} | {len(rows[n])} | " + " | ".join(f"{m:.4g} ± {e:.2g}" for m, e in cells) + " |")
    lines += [""] + ladder_table(rungs)
    lines += ["", "### Cost", "", _cost_note(cost) + "; the die adds its two plates (fix wall/luding), which cost "
              "only where particles touch them."]
    return lines


def drum_table(have: Sequence[tuple[dict, Path]], values: ScalarValues, rungs: Sequence[Rung],
               cost: Mapping[str, float]) -> list[str]:
    from luding_analysis.io.provenance import analysis_commit

    seeds = sorted({k["seed"] for k, _ in have})
    lines = ["# The model ladder: which pieces of the contact model LAMMPS' rotating drum needs (`rough*`)", "",
             f"Made by `inputs/reproduce.py --figures` (luding_analysis.studies.ladder) at commit {analysis_commit()} "
             f"from the {len(have)} runs of `inputs/drum/study.py rough plain gran` in results/drum/ (deck "
             f"`inputs/drum/in.drum`; each run's command and commit in its provenance.json; pour seeds "
             f"{', '.join(map(str, seeds))}). LAMMPS' drum (2 × 2000 spheres of radius 0.25–0.5, poured for 10 time "
             "units, turned once in 20, Froude number 0.15, 2 MPI ranks), both types one cohesionless rough powder: "
             "the drum's sticky law without adhesion (`-var grains rough`: k₁ = k̂₂/2 = 5000, tangential μ = 0.5, "
             "rolling and torsion μ_r = μ_o = 0.1; the walls the particles' own law). Rolling or torsion *off* "
             "leaves its block out; no plasticity k₁ = k̂₂; sliding only is the drum study's *plain* (elastic, "
             "normal and tangential); the peer its LAMMPS granular hooke + linear_history (plain, with fix "
             "wall/gran/region). The scene has no adhesion (with it the bed cataracts: the drum study's mixture) "
             "and no background damping. Each rung pours its own drum from the same seed: paired by pour seed, "
             "not from a common state. The observable is the dynamic angle of repose (the bed's surface line, "
             "the frames' mean over the second half of the turn), one number per run: each rung's paired "
             "relative difference ± σ and the bound |Δ/x| + 2σ. " + VERDICT_RULE, "",
             "| rung | seeds | angle (°, mean ± standard error) |", "|---|---:|---:|"]
    lines += _mean_rows(values, "{m:.2f} ± {e:.2f}")
    lines += [""] + ladder_table(rungs)
    lines += ["", "### Cost", "", _cost_note(cost) + "; the drum's own loop times per particle-step: "
              "results/drum/table.md (runs one after another, not side by side)."]
    return lines


def hopper_table(have: Sequence[tuple[dict, Path]], values: ScalarValues, rungs: Sequence[Rung],
                 cost: Mapping[str, float]) -> list[str]:
    from luding_analysis.io.provenance import analysis_commit
    from luding_analysis.studies.hopper import STEADY_AFTER

    seeds = sorted({k["seed"] for k, _ in have})
    lines = ["# The model ladder: what the silo's discharge needs of the contact model (`elastic_*`)", "",
             f"Made by `inputs/reproduce.py --figures` (luding_analysis.studies.ladder) at commit {analysis_commit()} "
             f"from the {len(have)} runs of `inputs/hopper/study.py` in results/hopper/ (deck `inputs/hopper/in.hopper`; "
             f"each run's command and commit in its provenance.json; filled silos {', '.join(map(str, seeds))}). The "
             "hopper study's flat-bottomed silo (10 764 spheres d = 0.9–1.1, μ = 0.5, cohesionless, no rolling or "
             "torsion resistance: its model is sliding friction with Luding's plastic normal law, k₁ = 0.2 k̂₂), "
             "2 MPI ranks; every rung of this plugin's law discharges its seed's filled silo (the full model's "
             "fill). Rung: no plasticity (k₁ = k̂₂, `-var k1r 1`, three seeds); the peer, LAMMPS granular hooke + "
             "linear_history with fix wall/gran/region, discharges a silo it filled itself from the same lattice "
             "(the hopper study's, one seed: its difference is not paired by state and has no seed scatter, its "
             "verdicts stay unresolved; its batch errors: hopper/table.md). The observable is the flow rate W (the "
             f"slope of the discharged mass from {STEADY_AFTER:g} time units after opening), one number per run: "
             "each rung's paired relative difference ± σ, the bound |Δ/x| + 2σ. " + VERDICT_RULE, "",
             "| orifice | rung | runs | W (mean ± standard error) |", "|---|---|---:|---:|"]
    lines += _mean_rows(values, tag=True)
    lines += [""] + ladder_table(rungs)
    lines += ["", "### Cost", "", _cost_note(cost) + "; the silo adds its walls and gravity."]
    return lines


def ladder_report(runs: Sequence[tuple[dict, Path]], out: Path, cost_csv: Path | None = None,
                  plates: Path | None = None, drum: Path | None = None, hopper: Path | None = None) -> list[Path]:
    """out/: per scene a table and a figure (table.md and ladder.png: the compression; tension.md and
    tension.png; die.md and die.png; drum.md and drum.png; hopper.md and hopper.png) and verdicts.csv
    over all, from the studies
    `ladder` and `ladder_tension` (each run's knobs and its reduced folder; unreduced runs are left
    out), the die ladder's runs among the in.plates runs in `plates` (results/plates/), the drum
    ladder's among the drum runs in `drum` (results/drum/), the silo's among the discharges in `hopper`
    (results/hopper/) and the bench's cost table (out/cost.csv unless given). Nothing reduced:
    nothing written."""
    from luding_analysis.io.provenance import product_provenance, read_provenance

    have = [(k, Path(d)) for k, d in runs if (Path(d) / "run.json").is_file()]
    compression = [(k, d) for k, d in have if not k["tension"] and (d / "e_p_loading.csv").is_file()]
    tension = [(k, d) for k, d in have if k["tension"] and (d / "tension.csv").is_file()]
    die = die_runs(plates) if plates else []
    drums = drum_runs(drum) if drum else []
    silos = hopper_runs(hopper) if hopper else []
    if not (compression or tension or die or drums or silos):
        return []
    out.mkdir(parents=True, exist_ok=True)
    cost = _norm_cost(Path(cost_csv) if cost_csv else out / "cost.csv")

    def prov(group: Sequence[tuple[dict, Path]]) -> dict:
        return product_provenance([(d.name, read_provenance(d / "provenance.json")) for _, d in group
                                   if (d / "provenance.json").is_file()])

    written: list[Path] = []
    everything: list[Rung] = []
    scenes = (("compression", compression, compression_rungs, compression_table, None, "ladder",
               "The model ladder of the isotropic compression (1728 spheres, g_r = 0.2, μ_r = 0.1, 5 paired seeds): "
               "each rung's largest |Δe/e| to the full model over p = 50–2000", "largest |Δe/e| over p = 50–2000 [%]"),
              ("tension", tension, tension_rungs, tension_table, tension_values, "tension",
               "The model ladder of the tension after consolidation (1728 spheres, μ = 1, μ_r = 0.1, p_c = 500, "
               "5 paired seeds): each rung's |Δσ_t/σ_t| to the full model", "|Δσ_t/σ_t| [%]"),
              ("die", die, die_rungs, die_table, None, "die",
               "The model ladder of the laterally periodic die compaction (1000 spheres, μ = 1, μ_r = 0.1, 5 paired "
               "seeds): each rung's largest |Δe/e| over σ_top = 50–1000 on loading and its |ΔK₀/K₀| at the hold",
               "largest relative difference [%]"),
              ("drum", drums, drum_rungs, drum_table, drum_values, "drum",
               "The model ladder of LAMMPS' rotating drum (4000 spheres, both types rough, no adhesion, 5 pour seeds): "
               "each rung's |Δθ/θ| of the dynamic angle of repose to the full model", "|Δθ/θ| [%]"),
              ("hopper", silos, hopper_rungs, hopper_table, hopper_values, "hopper",
               "The model ladder of the silo's discharge (10 764 spheres, μ = 0.5, cohesionless; 3 filled silos): "
               "each rung's |ΔW/W| to the full model per orifice", "|ΔW/W| [%]"))
    # a scene of one number per run reads its runs once (read: its values) for the rungs and the table
    for scene, group, make_rungs, make_table, read, stem, caption, ylabel in scenes:
        if not group:
            continue
        if read is None:
            rungs = make_rungs(group, cost)
            lines = make_table(group, rungs, cost)
        else:
            values = read(group)
            rungs = make_rungs(group, cost, values)
            lines = make_table(group, values, rungs, cost)
        everything += rungs
        table = out / f"{SCENES[scene].stem}.md"
        table.write_text("\n".join(lines) + "\n")
        written.append(table)
        if rungs:
            written += ladder_figure(rungs, out, stem, caption + " (bar: −2σ to the bound, +2σ), against its cost "
                                     "per particle-step over the full model's (bench/bench_contact.py; 1 where not "
                                     "measured); dashed 1 %, dotted 3 %.", prov(group), ylabel)
    written.append(write_verdicts(everything, out / "verdicts.csv"))
    return written
