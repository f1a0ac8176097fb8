#!/usr/bin/env python3
"""Speed against accuracy of the fast Table-2 growth (g_r = 0.2, mu = 0.01, mu_r = 0.1, 1728
spheres) on paired runs: every method starts, seed by seed, from the same state, so the paired
difference of its e(p) to the reference's measures the method, not the seed.

    python bench/speed_accuracy.py liggghts [--seeds ...] [--dt 8e-6]   run the LIGGGHTS peers
    python bench/speed_accuracy.py [--out results/speed_accuracy]       chart, table, csv

The runs are the studies `paired`, `paired_dense` and `paired_slow` of inputs/reproduce.py (run
them first: `inputs/reproduce.py paired paired_dense paired_slow --jobs 2`; they make the gases
runs/gas_N*_s*/ as they go).  `liggghts` starts LIGGGHTS 3.8.0 (luding with torsion, and
hooke/hysteresis) from the dumps of the same gases and reduces the runs into
results/speed_accuracy/liggghts/.

Two pairings.  From the gas (`paired`): the whole growth, whose gas decorrelates the
trajectories of two methods, so the paired error is barely smaller than the unpaired one.  From a
common dense start (`paired_dense`: the state the reference's halving reached at nu = 0.5,
p ~ 10): the quasi-static range p >= 20, where the paired trajectories stay together.
Reference: dt = t_c/100 with the friction springs advanced before the force (fix dt/contact
100), checked by its halving (t_c/200) on the same seeds and starts; the growth rate is read
against the slow growth g_r = 0.02 (the paper's) on three of the gases.  Error of a method: the
largest |mean over seeds of (e - e_ref)| / e_ref on a log-p grid in [50, 2000] (and in [20, 50]),
with the standard error of the paired differences; "shown below": the largest |mean| + 2 standard
errors.  Cost: core-seconds of the whole growth from the gas to nu = 0.75 (LAMMPS' and LIGGGHTS'
loop time times ranks, the gas itself excluded: every method shares it), mean over seeds, two
runs side by side, one per core, nothing else running.  Writes table.md, speed_accuracy.csv and
speed_accuracy.png.
"""

from __future__ import annotations

import argparse
import csv
import json
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from luding_analysis.studies.accuracy import (P_LOW, P_RANGE, Curve, PairedError, curve, paired_error, pareto,
                                      seed_scatter, unpaired_error)
from luding_analysis.physics.bauer import paper_curve
from luding_analysis.errors import AnalysisError
from luding_analysis.io.logs import read_log
from luding_analysis.io.provenance import analysis_commit
from luding_analysis.jobs.results import reduce_run
from luding_analysis.io.rundir import find_log

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "results"
OUT = RESULTS / "speed_accuracy"
REFERENCE, HALVING = "dt = t_c/100", "dt = t_c/200"
RECOMMEND_AMONG = ("dt = t_c/F, springs first", "fixed dt, springs first", "fixed dt, springs after")
TARGET = 0.003          # the recommendation: the cheapest method shown below 0.3 % in e at p >= 50
TARGETS = (0.03, 0.01, 0.003)
# the cluster estimate of docs/scaling.md: 10^4 particles per rank spend 6 % of a step communicating
COMM_SHARE_1E4 = 0.06
LIGGGHTS = {"LIGGGHTS luding, torsion on": ["--model", "luding", "--torsion", "on"],
            "LIGGGHTS hooke/hysteresis": ["--model", "hysteresis", "--torsion", "on"]}


@dataclass
class Comparison:
    """A method's e(p) against a reference's: the largest relative mean difference and its error."""

    against: str
    n: int
    paired: bool
    error: float            # max |mean(e - e_ref)| / e_ref in P_RANGE
    sem: float
    bound: float            # max of (|mean| + 2 sem) / e_ref in P_RANGE
    error_low: float        # the same in P_LOW
    sem_low: float
    gain: float             # unpaired over paired standard error (median in P_RANGE)
    floor: float = float("nan")      # paired: the 95 % sign-flip noise floor of `error`
    bias: float = float("nan")       # paired: the average relative difference over log p in P_RANGE
    bias_sem: float = float("nan")
    seed_bias: np.ndarray | None = None   # paired: each seed's average relative difference
    dof: int = 0                     # degrees of freedom of bias_sem

    @classmethod
    def of(cls, pe: PairedError, against: str) -> "Comparison":
        e, s = pe.worst(P_RANGE, relative=True)
        el, sl = pe.worst(P_LOW, relative=True)
        c = cls(against, pe.n, pe.paired, e, s, pe.bound(P_RANGE), el, sl, float("nan"))
        if pe.paired:
            c.gain, c.floor = pe.pairing_gain(P_RANGE), pe.noise_floor(P_RANGE)
            c.bias, c.bias_sem = pe.bias(P_RANGE)
            c.seed_bias = pe.seed_biases(P_RANGE)
            c.dof = pe.n - 1
        return c


def pool_gas_errors(methods: list["Method"]) -> float:
    """From the gas the pairing keeps nothing (gain ~ 1): the seed-by-seed differences of every
    method scatter alike, so their spread is estimated from all methods together (more degrees of
    freedom than five seeds give) and each method's bias error taken from it.  Returns the pooled
    standard deviation of one seed's difference."""
    cs = [m.gas for m in methods if m.gas is not None and m.gas.paired and m.gas.seed_bias is not None]
    dof = sum(len(c.seed_bias) - 1 for c in cs)
    if dof < 2:
        return float("nan")
    sd = float(np.sqrt(sum(np.sum((c.seed_bias - c.seed_bias.mean()) ** 2) for c in cs) / dof))
    for c in cs:
        c.bias_sem, c.dof = sd / np.sqrt(len(c.seed_bias)), dof
    return sd


@dataclass
class Method:
    label: str
    family: str
    knobs: dict
    runs: dict[int, Path] = field(default_factory=dict)        # seed -> results folder, from the gas
    dense_runs: dict[int, Path] = field(default_factory=dict)  # seed -> results folder, from nu = 0.5
    cost: float = float("nan")      # core-seconds of the growth from the gas, mean over seeds
    cost_sd: float = float("nan")
    steps: float = float("nan")
    gas: Comparison | None = None     # paired from the gas against the reference
    dense: Comparison | None = None   # paired from nu = 0.5 against the reference
    slow: Comparison | None = None    # against the slow growth (growth rates)
    vs_paper: float = float("nan")    # max |mean e / e_paper - 1| in P_RANGE
    cost_note: str = ""               # where the cost comes from, when not from its own runs' machine

    @property
    def error(self) -> float:       # for the Pareto front: the tightest measurement there is
        c = self.dense or self.gas
        return c.error if c else float("nan")

    def shown_below(self) -> float:
        """The accuracy the method is shown to have at p >= 50: |bias| + t standard errors (95 %) from the
        dense start (the tightest), unless the whole growth from the gas shows a larger bias
        (beyond its own t errors); a comparison without seed pairs: its bound."""
        c = self.dense or self.gas
        if c is None:
            return float("nan")
        if not c.paired:
            return c.bound
        below = abs(c.bias) + t95(c.dof) * c.bias_sem
        if self.gas and self.gas.paired and abs(self.gas.bias) - t95(self.gas.dof) * self.gas.bias_sem > below:
            return abs(self.gas.bias)
        return below


@dataclass
class Point:
    """A method on the chart's Pareto front: its cost and what it is shown below."""

    label: str
    cost: float
    error: float


def t95(dof: int) -> float:
    """Student's two-sided 95 % factor for dof degrees of freedom (2.78 for 5 seeds, 2.26 for 10)."""
    from scipy.stats import t

    return float(t.ppf(0.975, dof))


def curves(runs: dict[int, Path], seeds: list[int]) -> list[Curve]:
    return [curve(runs[s]) for s in seeds]


def label_of(k: dict) -> tuple[str, str]:
    """(label, family) of a run's method from its knobs."""
    if k.get("model") == "granular":
        return f"LAMMPS granular, dt = {k['dt']:g}", "peers"
    if k["N"] != 12:
        return f"N = {k['N'] ** 3}, dt = t_c/{k['dtF']:g}", "system size"
    if k["gr"] != 0.2:
        return f"g_r = {k['gr']:g}, dt = t_c/{k['dtF']:g}", "growth rate"
    if k["dtF"]:
        return f"dt = t_c/{k['dtF']:g}", "dt = t_c/F, springs first"
    if k["spring"] == "after":
        return f"dt = {k['dt']:g}, springs after (the paper's)", "fixed dt, springs after"
    return f"dt = {k['dt']:g}, springs first", "fixed dt, springs first"


def slug(label: str) -> str:
    return "_".join("".join(c if c.isalnum() else " " for c in label).split())


def study_runs() -> list[dict]:
    """The paired studies as the driver lists them (its command line, not its module)."""
    out = subprocess.run([sys.executable, str(ROOT / "inputs" / "reproduce.py"), "--list", "paired", "paired_dense",
                          "paired_slow", "--json"], capture_output=True, text=True, check=True).stdout
    return json.loads(out)


def cost_of(result: Path) -> tuple[float, int]:
    """Core-seconds and steps of the growth: the loop times of the run's log times its ranks."""
    log = read_log(find_log(result))
    return log.loop_seconds * max(1, log.procs), log.loop_steps


def collect(results: Path) -> dict[str, Method]:
    methods: dict[str, Method] = {}
    for r in study_runs():
        d = results / r["id"]
        if not (d / "run.json").is_file():   # not reduced (yet, or completely)
            continue
        k = {n: v for n, v in r["knobs"].items() if n not in ("seed", "startnu")}
        label, family = label_of(k)
        m = methods.setdefault(label, Method(label, family, k))
        (m.dense_runs if r["knobs"]["startnu"] else m.runs)[int(r["knobs"]["seed"])] = d
    for label in LIGGGHTS:
        for d in sorted((results / "speed_accuracy" / "liggghts").glob(f"{slug(label)}_s*")):
            if (d / "run.json").is_file():
                methods.setdefault(label, Method(label, "peers", {})).runs[int(d.name.rsplit("_s", 1)[1])] = d
    for m in methods.values():
        if m.runs:
            costs = [cost_of(d) for d in m.runs.values()]
            m.cost = float(np.mean([c for c, _ in costs]))
            m.cost_sd = float(np.std([c for c, _ in costs], ddof=1)) if len(costs) > 1 else float("nan")
            m.steps = float(np.mean([s for _, s in costs]))
    on_other_machines(methods, results / "speed_accuracy" / "machine_ratios.csv")
    return methods


def machine_of(result: Path) -> str:
    return json.loads((result / "run.json").read_text()).get("machine", {}).get("cpu", "?")


def on_other_machines(methods: dict[str, Method], ratios: Path) -> None:
    """Costs are compared on one machine, the reference's: a method whose runs ran on another
    takes its cost from a ratio measured side by side there against a method that ran on the
    reference's machine (machine_ratios.csv: method, against, ratio, ratio_sd, machine, rounds)."""
    ref = methods.get(REFERENCE)
    if ref is None or not ref.runs:
        return
    home = {machine_of(d) for d in ref.runs.values()}
    known = {}
    if ratios.is_file():
        with open(ratios, newline="") as fh:
            known = {row["method"]: row for row in csv.DictReader(fh)}
    for m in methods.values():
        where = {machine_of(d) for d in m.runs.values() if (d / "run.json").is_file()}
        if not m.runs or where <= home or where == {"?"}:
            continue
        row = known.get(m.label)
        if row is None or row["machine"] not in where or row["against"] not in methods:
            sys.exit(f"speed_accuracy: {m.label} ran on {sorted(where)}, the reference on {sorted(home)}: "
                     f"measure its cost against one of the reference machine's methods side by side on "
                     f"{sorted(where)} and give the ratio in {ratios}")
        against = methods[row["against"]]
        m.cost, m.cost_sd = float(row["ratio"]) * against.cost, float(row["ratio_sd"]) * against.cost
        m.cost_note = (f"{m.label}: cost = {float(row['ratio']):.3f} ± {float(row['ratio_sd']):.3f} × {against.label}'s, "
                       f"the ratio measured side by side on {row['machine']} ({row['rounds']})")


def compare(runs: dict[int, Path], ref: dict[int, Path], against: str, paired: bool = True,
            one_run_scatter: np.ndarray | None = None) -> Comparison | None:
    """runs against ref: paired on their common seeds, or (other starts) as independent ensembles."""
    common = sorted(set(runs) & set(ref))
    if paired and len(common) >= 2:
        return Comparison.of(paired_error(curves(runs, common), curves(ref, common)), against)
    if not paired and len(ref) >= 2 and (len(runs) >= 2 or (runs and one_run_scatter is not None)):
        pe = unpaired_error(curves(runs, sorted(runs)), curves(ref, sorted(ref)),
                            method_scatter=one_run_scatter if len(runs) == 1 else None)
        return Comparison.of(pe, against)
    return None


def paper_gap(m: Method) -> float:
    grid = np.geomspace(*P_RANGE, 100)
    e = np.mean([np.interp(np.log(grid), np.log(p), e, left=np.nan, right=np.nan)
                 for p, e in curves(m.runs, sorted(m.runs))], axis=0)
    return float(np.nanmax(np.abs(e / paper_curve(grid) - 1))) if np.isfinite(e).any() else float("nan")


def size_runs(results: Path) -> dict[int, Path]:
    """The committed 13 824-sphere run with the fast method (study `size`, its own gas)."""
    d = results / "mu0.01_mur0.1_gr0.2_N24_s4711_dtF25_springbefore_np2"
    return {4711: d} if (d / "e_p_loading.csv").is_file() else {}


def analyse(results: Path) -> tuple[dict[str, Method], float, float]:
    """The methods with their comparisons, the single-run seed scatter and the pooled spread of one
    seed's difference from the gas."""
    methods = collect(results)
    ref = methods.get(REFERENCE)
    if ref is None or len(ref.runs) < 2:
        sys.exit("speed_accuracy: the reference (dt = t_c/100) has fewer than two seeds in results/; "
                 "run inputs/reproduce.py paired")
    scatter, sd = seed_scatter(curves(ref.runs, sorted(ref.runs)))
    big = size_runs(results)
    if big:
        m = Method("N = 13824, dt = t_c/25", "system size", {"N": 24, "dtF": 25.0, "gr": 0.2}, big)
        m.cost, m.steps = cost_of(big[4711])
        methods[m.label] = m
    slow = next((m for m in methods.values() if m.knobs.get("gr") == 0.02), None)
    for m in methods.values():
        if m.family == "growth rate" or m is slow:
            continue
        if m is not ref:
            if m.family == "system size":   # its own gases: independent ensembles; one big run has the
                # scatter of 1728 spheres over the square root of the size ratio
                m.gas = compare(m.runs, ref.runs, REFERENCE, paired=False,
                                one_run_scatter=np.array([sd[0], sd[1] / np.sqrt(8)]))
            else:
                m.gas = compare(m.runs, ref.runs, REFERENCE)
            m.dense = compare(m.dense_runs, ref.dense_runs, REFERENCE + " from ν = 0.5")
        m.vs_paper = paper_gap(m) if m.runs else float("nan")
    gas_sd = pool_gas_errors([m for m in methods.values() if m.family in RECOMMEND_AMONG])
    if slow is not None and len(slow.runs) >= 2:
        for m in methods.values():
            if m.family == "growth rate" or m.label in ("dt = t_c/25", REFERENCE):
                m.slow = compare(m.runs, slow.runs, "g_r = 0.02, dt = t_c/25")
        slow.vs_paper = paper_gap(slow)
    return methods, scatter, gas_sd


def run_liggghts(args: argparse.Namespace) -> int:
    """LIGGGHTS from the dumps of the paired gases, at a fixed step, --jobs at a time (one per
    core), each reduced into results/speed_accuracy/liggghts/."""
    from concurrent.futures import ThreadPoolExecutor

    dest = args.results / "speed_accuracy" / "liggghts"
    todo = []
    for seed in args.seeds:
        gas = ROOT / "runs" / f"gas_N12_s{seed}" / "dump.disorder.lammpstrj"
        if not gas.is_file():
            sys.exit(f"speed_accuracy: no gas {gas}: run `inputs/reproduce.py paired` first (it makes the gases)")
        todo += [(label, opts, seed, gas) for label, opts in LIGGGHTS.items()]

    def one(label: str, opts: list[str], seed: int, gas: Path) -> None:
        run = ROOT / "runs" / "liggghts" / f"{slug(label)}_s{seed}"
        log = run / "log.liggghts"
        if not (log.is_file() and "compress_liggghts: done" in log.read_text()):
            cmd = ["bash", str(ROOT / "inputs" / "liggghts" / "run_liggghts.sh"), str(run), *opts,
                   "--start-dump", str(gas), "-var", "tdis", "0", "-var", "mu", "0.01", "-var", "mur", "0.1",
                   "-var", "dt", f"{args.dt:g}"]
            print("[speed_accuracy]", " ".join(cmd), flush=True)
            subprocess.run(cmd, check=True, cwd=ROOT, stdout=subprocess.DEVNULL)
        out = reduce_run(run, dest / run.name, {"id": run.name, "note": f"{label}, the paired gas of seed {seed}",
                                                "dt": args.dt}, fit=False)
        print(f"[speed_accuracy] {label}, seed {seed}: reduced into {out}", flush=True)

    with ThreadPoolExecutor(args.jobs) as pool:
        for f in [pool.submit(one, *t) for t in todo]:
            f.result()
    return 0


def pct(x: float, digits: int = 2) -> str:
    return f"{100 * x:.{digits}f} %" if x == x else "–"


def cell(c: Comparison | None, low: bool = False) -> str:
    """max |mean Δe|/e ± its standard error (and the noise floor), of one comparison."""
    if c is None:
        return "–"
    e, s = (c.error_low, c.sem_low) if low else (c.error, c.sem)
    text = f"{pct(e)} ± {pct(s)}"
    if c.paired and not low:
        text += f" (floor {pct(c.floor)})"
    return text + ("" if c.paired else " (unpaired)")


def bias_cell(c: Comparison | None) -> str:
    if c is None:
        return "–"
    if not c.paired:
        return "–"
    return f"{c.bias * 100:+.2f} ± {c.bias_sem * 100:.2f} %"


def write_outputs(methods: dict[str, Method], scatter: float, gas_sd: float, out: Path, command: str) -> Method | None:
    commit = analysis_commit()
    ref, halving = methods[REFERENCE], methods.get(HALVING)
    ours = [m for m in methods.values() if m.family in RECOMMEND_AMONG and m.runs]
    below = {m.label: (halving.shown_below() if m is ref and halving else m.shown_below()) for m in ours}
    chosen = {t: min((m for m in ours if below[m.label] < t), key=lambda m: m.cost, default=None) for t in TARGETS}
    recommended = chosen[TARGET]
    order = ["dt = t_c/F, springs first", "fixed dt, springs first", "fixed dt, springs after", "system size",
             "growth rate", "peers"]
    rows = sorted(methods.values(), key=lambda m: (order.index(m.family), m.cost))
    with open(out / "speed_accuracy.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["method", "family", "seeds_gas", "seeds_dense", "core_s", "core_s_sd", "steps"]
                   + [f"{which}_{q}" for which in ("gas", "dense", "slow")
                      for q in ("max_rel_de", "sem", "noise_floor", "bias", "bias_sem", "max_rel_de_20_50", "sem_20_50",
                                "pairing_gain")]
                   + ["shown_below", "vs_paper"])
        for m in rows:
            vals = []
            for c in (m.gas, m.dense, m.slow):
                vals += ([f"{x:.5f}" for x in (c.error, c.sem, c.floor, c.bias, c.bias_sem, c.error_low, c.sem_low)]
                         + [f"{c.gain:.2f}"] if c else [""] * 8)
            w.writerow([m.label, m.family, " ".join(map(str, sorted(m.runs))), " ".join(map(str, sorted(m.dense_runs))),
                        f"{m.cost:.1f}", f"{m.cost_sd:.1f}", f"{m.steps:.0f}", *vals,
                        f"{below.get(m.label, m.shown_below()):.5f}", f"{m.vs_paper:.4f}"])
    h = halving
    lines = [
        "# Speed against accuracy on paired runs: fast Table-2 growth (g_r = 0.2, μ = 0.01, μ_r = 0.1, 1728 spheres)",
        "",
        f"Made by `{command}` at commit {commit} from `results/<run>/` of `inputs/reproduce.py paired paired_dense",
        "paired_slow` (deck `inputs/in.compress`, every run `-var gas start`: from the gas `runs/gas_N<N>_s<seed>/restart.gas`",
        "or, ids ending `_startnu0.5`, from the restart file of the halving's run of the same gas at ν = 0.5) and the",
        "LIGGGHTS runs of `python bench/speed_accuracy.py liggghts` (from the same gases' dumps). Coulomb reading:",
        "`coulomb repulsive` (the pair style's default) throughout; LAMMPS granular has no adhesion (its closest",
        f"mapping in its own units, `inputs/contact_granular.in`). Machine of the costs: "
        f"{', '.join(sorted({machine_of(d) for d in ref.runs.values()}))}, 2 cores; two runs side by side, one per core,",
        "nothing else running (the cost)" + "".join(f"; {m.cost_note}" for m in rows if m.cost_note) + ".",
        "",
        f"Reference: {REFERENCE}, springs first ({len(ref.runs)} gases, {len(ref.dense_runs)} dense starts). Its halving "
        f"({HALVING}) differs from it on average over p ∈ [50, 2000] by {bias_cell(h.dense if h else None)} from ν = 0.5 "
        f"and {bias_cell(h.gas if h else None)} from the gas: the reference is converged to "
        f"{pct(h.shown_below() if h else float('nan'))} (|bias| + t standard errors, 95 %).",
        f"Random-seed scatter of a single run (std of e over the reference's gases / e, largest in p ∈ [50, 2000]): "
        f"{pct(scatter)}.",
        "",
        "Columns: *max* = the largest |mean over seeds of (e − e_ref)| / e_ref on 100 log-spaced pressures ± the standard",
        "error of the paired differences there, and in brackets its *noise floor* (the 95 % quantile of that maximum over",
        "the sign flips of the seeds' differences: what noise alone gives; a maximum below it is not resolved); *bias* =",
        "the seeds' average of (e − e_ref)/e_ref over log p ± its standard error (from the gas: from the spread of one",
        f"seed's difference pooled over the methods, {pct(gas_sd)}, since the gas keeps no pairing); *shown below* = |bias| + t standard errors",
        "(Student's 95 % factor for the seeds: 2.78 for 5, 2.26 for 10) from ν = 0.5, unless the growth from the gas shows",
        "a larger bias beyond its own t errors. Pairing gain: the unpaired standard error of the",
        "difference over the paired one (median over p ∈ [50, 2000]), from the gas / from ν = 0.5. Cost: core-seconds of the",
        "growth from the gas to ν = 0.75 (loop time × ranks, mean over the gases ± std), the gas itself excluded",
        "(shared by all: 50 000 steps, 1.6 core-s).",
        "",
        "| method | gases / dense | core-s | steps | from the gas: max | bias | from ν = 0.5: max | bias | shown below "
        "| p ∈ [20, 50]: from the gas | from ν = 0.5 | pairing gain | vs paper's curve |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for m in rows:
        if m.family == "growth rate":
            continue
        mark = " **(recommended)**" if m is recommended else " (reference)" if m is ref else ""
        gains = " / ".join(f"{c.gain:.1f}" if c and c.paired else "–" for c in (m.gas, m.dense))
        lines.append(f"| {m.label}{mark} | {len(m.runs)} / {len(m.dense_runs)} | {m.cost:.0f} ± {m.cost_sd:.0f} | "
                     f"{m.steps:.0f} | {cell(m.gas)} | {bias_cell(m.gas)} | {cell(m.dense)} | {bias_cell(m.dense)} | "
                     f"{pct(below.get(m.label, m.shown_below()))} | {cell(m.gas, True)} | {cell(m.dense, True)} | "
                     f"{gains} | {pct(m.vs_paper, 1)} |")
    slow = next((m for m in methods.values() if m.knobs.get("gr") == 0.02), None)
    rates = sorted((m for m in methods.values() if m.slow and m is not slow), key=lambda m: m.cost)
    if rates and slow:
        lines += ["", f"## Growth rate against the slow growth (g_r = 0.02, dt = t_c/25, {len(slow.runs)} gases, "
                  f"{slow.cost:.0f} core-s)", "",
                  "| growth | gases | core-s | max p ∈ [50, 2000] | bias | |bias| + t errors | max p ∈ [20, 50] | vs paper's curve |",
                  "|---|---:|---:|---:|---:|---:|---:|---:|"]
        for m in rates:
            lines.append(f"| {m.label} | {m.slow.n} | {m.cost:.0f} | {cell(m.slow)} | {bias_cell(m.slow)} | "
                         f"{pct(abs(m.slow.bias) + t95(m.slow.dof) * m.slow.bias_sem)} | {cell(m.slow, True)} | "
                         f"{pct(m.vs_paper, 1)} |")
        lines.append(f"| {slow.label} (the slow reference) | {len(slow.runs)} | {slow.cost:.0f} | | | | | "
                     f"{pct(slow.vs_paper, 1)} |")
    lines += ["", "## Which method for which accuracy", "",
              "The cheapest method at g_r = 0.2 shown below the target against the converged reference (p ≥ 50); its",
              "cost for 1728 spheres as measured, and for 10⁵ and 10⁶ spheres by the measured cost per particle-step",
              f"(independent of N) with 10⁴ particles per rank and the communication share {COMM_SHARE_1E4:.0%} of",
              "`docs/scaling.md` (an estimate, not a measurement). The growth rate's own error (above) comes on top.", "",
              "| target | method | core-s (1728) | core-hours (10⁵) | core-hours (10⁶) |", "|---:|---|---:|---:|---:|"]
    for t in TARGETS:
        m = chosen[t]
        if m is None:
            lines.append(f"| {pct(t, 1)} | none measured | | | |")
            continue
        per = m.cost / 1728 * (1 + COMM_SHARE_1E4) / 3600
        lines.append(f"| {pct(t, 1)} | {m.label} (shown below {pct(below[m.label])}) | {m.cost:.0f} | {per * 1e5:.1f} | "
                     f"{per * 1e6:.0f} |")
    if recommended:
        lines += ["", f"Recommended: **{recommended.label}**, the cheapest method shown below {pct(TARGET, 1)} in e at "
                  f"p ≥ 50 (shown below {pct(below[recommended.label])}; bias from ν = 0.5 {bias_cell(recommended.dense)}, "
                  f"from the gas {bias_cell(recommended.gas)}), {recommended.cost:.0f} core-s for the fast growth of "
                  "1728 spheres."]
    (out / "table.md").write_text("\n".join(lines) + "\n")
    draw(methods, scatter, recommended, below, out, command, commit)
    print("\n".join(lines))
    return recommended


def draw(methods: dict[str, Method], scatter: float, recommended: Method | None, below: dict[str, float], out: Path,
         command: str, commit: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(14, 10))
    families = ["dt = t_c/F, springs first", "fixed dt, springs first", "fixed dt, springs after", "system size",
                "growth rate", "peers"]
    colour = {f: f"C{i}" for i, f in enumerate(families)}
    floor_y = 0.01   # %: where a value at zero is drawn on the log axes

    def short(m: Method) -> str:
        return (m.label.replace(", springs first", "").replace(" (the paper's)", "")
                .replace("LAMMPS granular, dt = ", "granular "))

    def mark(ax, x, y, s, c: Comparison, colour_, marker, label=None):
        yy = max(y, floor_y)
        ax.errorbar([x], [yy], yerr=[[min(s, yy - floor_y * 0.999)], [s]], fmt=marker, color=colour_,
                    mfc=colour_ if c.paired else "none", ms=6, capsize=2)
        if label:
            ax.annotate(label, (x, yy), fontsize=6, xytext=(4, 3), textcoords="offset points")

    # (a), (b): the largest difference, p >= 50 and 20 <= p < 50, with its noise floor
    for ax, low in ((axes[0, 0], False), (axes[0, 1], True)):
        for m in methods.values():
            first = True
            for c, marker in ((m.dense, "s"), (m.gas, "o")):
                if c is None or m.family == "growth rate":
                    continue
                y, s = 100 * (c.error_low if low else c.error), 100 * (c.sem_low if low else c.sem)
                mark(ax, m.cost, y, s, c, colour[m.family], marker, short(m) if first else None)
                if c.paired and not low:
                    ax.plot([m.cost], [100 * c.floor], "_", color=colour[m.family], ms=14, mew=1.5)
                first = False
        ax.set_title(("p ∈ [20, 50]" if low else "p ∈ [50, 2000]") + f": largest |mean Δe| / e against {REFERENCE}\n"
                     "squares: from ν = 0.5, circles: from the gas; bars: the noise floor (sign flips)", fontsize=8.5)
        ax.set_ylabel("max |mean Δe| / e_ref (%) ± 1 standard error")
    # (c): the bias against the reference, with the Pareto front and the recommendation
    ax = axes[1, 0]
    pts = []
    for m in methods.values():
        if m.family == "growth rate":
            continue
        c = m.dense if m.dense and m.dense.paired else m.gas
        if c is None:
            continue
        y = abs(c.bias) if c.paired else c.error
        s = c.bias_sem if c.paired else c.sem
        mark(ax, m.cost, 100 * y, 100 * s, c, colour[m.family], "s" if c is m.dense else "o", short(m))
    pts = [Point(m.label, m.cost, below[m.label]) for m in methods.values() if m.label in below]
    ref = methods[REFERENCE]
    ax.plot([ref.cost], [100 * below[REFERENCE]], "D", color="k", mfc="none", ms=7,
            label=f"the reference: shown below {100 * below[REFERENCE]:.2f} % by its halving")
    front = pareto(pts)
    ax.plot([p.cost for p in front], [max(100 * p.error, floor_y) for p in front], "k--", lw=0.8,
            label="Pareto front of 'shown below' (|bias| + t errors, 95 %)")
    if recommended:
        ax.plot([recommended.cost], [100 * below[recommended.label]], "*", ms=16, mfc="none", mec="k",
                label=f"recommended: {recommended.label}")
    ax.set_title(f"p ∈ [50, 2000]: |bias| against {REFERENCE} ± 1 standard error\n(from ν = 0.5 where run, else "
                 "from the gas; unpaired: the largest difference)", fontsize=8.5)
    ax.set_ylabel("|average Δe / e_ref| (%)")
    # (d): growth rate against the slow growth
    ax = axes[1, 1]
    for m in methods.values():
        if m.slow is not None and m.knobs.get("gr") != 0.02:
            mark(ax, m.cost, 100 * abs(m.slow.bias), 100 * m.slow.bias_sem, m.slow, colour[m.family], "o", short(m))
            ax.plot([m.cost], [100 * m.slow.error], "x", color=colour[m.family], ms=5)
    ax.set_title("growth rate against g_r = 0.02 (dt = t_c/25, from the gas): |bias| ± 1 error (circles)\n"
                 "and the largest |mean Δe| / e (crosses), p ∈ [50, 2000]", fontsize=8.5)
    ax.set_ylabel("relative difference of e (%)")
    for ax in axes.flat:
        ax.axhspan(floor_y, 100 * scatter, color="0.9", zorder=0, label=f"single-run seed scatter ({100 * scatter:.1f} %)")
        ax.axhline(1.0, color="C3", ls=":", label="1 % (the paper comparison)")
        ax.axhline(100 * TARGET, color="C2", ls="--", lw=0.8, label=f"target {100 * TARGET:.1f} %")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_ylim(floor_y * 0.8, 30)
        ax.set_xlabel("cost: core-seconds of the growth from the gas (2-core VM)")
    handles = [plt.Line2D([], [], marker="o", ls="", color=colour[f], label=f) for f in families]
    handles.append(plt.Line2D([], [], marker="o", ls="", color="k", mfc="none", label="unpaired (own gases)"))
    axes[0, 0].legend(handles=handles + axes[0, 0].get_legend_handles_labels()[0], fontsize=6, loc="upper right")
    axes[1, 0].legend(fontsize=6, loc="upper right")
    fig.suptitle("Fast Table-2 growth (μ = 0.01, μ_r = 0.1, 1728 spheres, coulomb repulsive): paired error of e(p) "
                 f"against the cost; reference {REFERENCE}", fontsize=10)
    fig.text(0.01, 0.004, f"{command} · commit {commit} · runs: inputs/reproduce.py paired paired_dense paired_slow "
             "(deck inputs/in.compress, -var gas start) + bench/speed_accuracy.py liggghts", fontsize=6, color="gray")
    fig.tight_layout(rect=(0, 0.015, 1, 0.97))
    fig.savefig(out / "speed_accuracy.png", dpi=120, metadata={"Description": f"{command} at {commit}"})


def chart(args: argparse.Namespace) -> int:
    methods, scatter, gas_sd = analyse(args.results)
    args.out.mkdir(parents=True, exist_ok=True)
    command = "python bench/speed_accuracy.py" + ("" if args.out == OUT else f" --out {args.out}")
    write_outputs(methods, scatter, gas_sd, args.out, command)
    print(f"wrote {args.out}/table.md, speed_accuracy.csv, speed_accuracy.png")
    return 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("what", nargs="?", choices=("chart", "liggghts"), default="chart")
    parser.add_argument("--results", type=Path, default=RESULTS)
    parser.add_argument("--out", type=Path, default=OUT)
    parser.add_argument("--seeds", type=int, nargs="+", default=[4711, 4712, 4713])
    parser.add_argument("--dt", type=float, default=8e-6, help="LIGGGHTS' fixed time step (default 8e-6)")
    parser.add_argument("--jobs", type=int, default=2, help="LIGGGHTS runs at a time (default 2: one per core)")
    args = parser.parse_args()
    try:
        return run_liggghts(args) if args.what == "liggghts" else chart(args)
    except AnalysisError as err:
        sys.exit(f"speed_accuracy: {err}")


if __name__ == "__main__":
    sys.exit(main())
