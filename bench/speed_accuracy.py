#!/usr/bin/env python3
"""Speed against accuracy of the fast Table-2 growth (g_r = 0.2, mu = 0.01, mu_r = 0.1, 1728
spheres) on paired runs: every method starts, seed by seed, from the same disordered gas, so the
paired difference of its e(p) to the reference measures the method, not the seed.

    python bench/speed_accuracy.py liggghts [--seeds ...] [--dt 8e-6]   run the LIGGGHTS peers
    python bench/speed_accuracy.py [--out results/speed_accuracy]       chart, table, csv

The runs are the studies `paired` and `paired_slow` of inputs/reproduce.py (run them first:
`inputs/reproduce.py paired paired_slow --jobs 2`; they make the gases runs/gas_N*_s*/ as they
go).  `liggghts` starts LIGGGHTS 3.8.0 (luding with torsion, and hooke/hysteresis) from the
dumps of the same gases and reduces the runs into results/speed_accuracy/liggghts/.

Reference: dt = t_c/100 with the friction springs advanced before the force (fix dt/contact
100), checked by its halving (t_c/200) on the same seeds; the growth rate is read against the
slow growth g_r = 0.02 (the paper's) on three of the seeds.  Error of a method: the largest
|mean over seeds of (e - e_ref)| / e_ref on a log-p grid in [50, 2000] (and in [20, 50]), with the
standard error of the paired differences; "shown below" is that maximum of |mean| + 2 standard
errors.  Cost: core-seconds of the growth to nu = 0.75 (LAMMPS' and LIGGGHTS' loop time times
ranks, the gas excluded: every method shares it), mean over seeds, runs one per core with
nothing else running.  Writes table.md, speed_accuracy.csv and speed_accuracy.png.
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
from luding_analysis.accuracy import (P_LOW, P_RANGE, Curve, PairedError, curve, paired_error, pareto,
                                      seed_scatter, unpaired_error)
from luding_analysis.bauer import paper_curve
from luding_analysis.logs import read_log
from luding_analysis.provenance import analysis_commit
from luding_analysis.results import reduce_run
from luding_analysis.rundir import find_log

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "results"
OUT = RESULTS / "speed_accuracy"
REFERENCE = dict(dtF=100.0, spring="before", gr=0.2, N=12, dt=2e-6, model="luding")
TARGET = 0.003          # the recommendation: the cheapest method shown below 0.3 % in e at p >= 50
TARGETS = (0.03, 0.01, 0.003)
# the cluster estimate of docs/scaling.md: 10^4 particles per rank spend 6 % of a step communicating
COMM_SHARE_1E4 = 0.06
LIGGGHTS = {"liggghts luding (torsion on)": ["--model", "luding", "--torsion", "on"],
            "liggghts hooke/hysteresis": ["--model", "hysteresis", "--torsion", "on"]}


@dataclass
class Method:
    label: str
    family: str
    knobs: dict
    runs: dict[int, Path] = field(default_factory=dict)     # seed -> results folder
    cost: float = float("nan")      # core-seconds of the growth, mean over seeds
    cost_sd: float = float("nan")
    steps: float = float("nan")
    error: float = float("nan")     # max relative |paired mean difference| in P_RANGE
    sem: float = float("nan")
    bound: float = float("nan")     # max of |mean| + 2 sem (relative) in P_RANGE
    error_low: float = float("nan")  # the same in P_LOW
    sem_low: float = float("nan")
    gain: float = float("nan")      # unpaired over paired standard error
    vs_paper: float = float("nan")  # max |mean e / e_paper - 1| in P_RANGE
    slow_error: float = float("nan")  # the error against the slow growth (growth rates)
    slow_sem: float = float("nan")
    slow_error_low: float = float("nan")
    against: str = ""
    paired: bool = True

    def curves(self, seeds: list[int]) -> list[Curve]:
        return [curve(self.runs[s]) for s in seeds]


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


def study_runs() -> list[dict]:
    """The paired studies as the driver lists them (its command line, not its module)."""
    out = subprocess.run([sys.executable, str(ROOT / "inputs" / "reproduce.py"), "--list", "paired", "paired_slow",
                          "--json"], capture_output=True, text=True, check=True).stdout
    return json.loads(out)


def cost_of(result: Path) -> tuple[float, int]:
    """Core-seconds and steps of the growth: the loop times of the run's log times its ranks."""
    log = read_log(find_log(result))
    return log.loop_seconds * max(1, log.procs), log.loop_steps


def collect(results: Path) -> dict[str, Method]:
    methods: dict[str, Method] = {}
    for r in study_runs():
        d = results / r["id"]
        if not (d / "e_p_loading.csv").is_file():
            continue
        k = {n: v for n, v in r["knobs"].items() if n != "seed"}
        label, family = label_of(k)
        methods.setdefault(label, Method(label, family, k)).runs[int(r["knobs"]["seed"])] = d
    for label in LIGGGHTS:
        for d in sorted((results / "speed_accuracy" / "liggghts").glob(f"{slug(label)}_s*")):
            if (d / "e_p_loading.csv").is_file():
                m = methods.setdefault(label, Method(label, "peers", {}))
                m.runs[int(d.name.rsplit("_s", 1)[1])] = d
    for m in methods.values():
        costs = [cost_of(d) for d in m.runs.values()]
        m.cost = float(np.mean([c for c, _ in costs]))
        m.cost_sd = float(np.std([c for c, _ in costs], ddof=1)) if len(costs) > 1 else float("nan")
        m.steps = float(np.mean([s for _, s in costs]))
    return methods


def slug(label: str) -> str:
    return "".join(c if c.isalnum() else "_" for c in label).strip("_")


def compare(m: Method, ref: Method, against: str, scatter_1728: np.ndarray | None = None) -> None:
    """Fill m's errors against ref: paired on their common seeds when m started from ref's gases."""
    common = sorted(set(m.runs) & set(ref.runs))
    if m.family == "system size" or len(common) < 2:
        seeds_m, seeds_r = sorted(m.runs), sorted(ref.runs)
        one = scatter_1728 if len(seeds_m) == 1 else None
        pe = unpaired_error(m.curves(seeds_m), ref.curves(seeds_r), method_scatter=one)
        m.paired = False
    else:
        pe = paired_error(m.curves(common), ref.curves(common))
    fill(m, pe, against)


def fill(m: Method, pe: PairedError, against: str) -> None:
    m.error, m.sem = pe.worst(P_RANGE, relative=True)
    m.bound = pe.bound(P_RANGE)
    m.error_low, m.sem_low = pe.worst(P_LOW, relative=True)
    m.gain = pe.pairing_gain(P_RANGE) if pe.paired else float("nan")
    m.against = against + ("" if pe.paired else " (unpaired)") + f", {pe.n} seeds"


def paper_gap(m: Method) -> float:
    grid = np.geomspace(*P_RANGE, 100)
    e = np.mean([np.interp(np.log(grid), np.log(c[0]), c[1], left=np.nan, right=np.nan)
                 for c in m.curves(sorted(m.runs))], axis=0)
    return float(np.nanmax(np.abs(e / paper_curve(grid) - 1)))


def run_liggghts(args: argparse.Namespace) -> int:
    """LIGGGHTS from the dumps of the paired gases, at its own best fixed step, reduced into results."""
    dest = args.results / "speed_accuracy" / "liggghts"
    for seed in args.seeds:
        gas = ROOT / "runs" / f"gas_N12_s{seed}" / "dump.disorder.lammpstrj"
        if not gas.is_file():
            sys.exit(f"speed_accuracy: no gas {gas}: run `inputs/reproduce.py paired` first (it makes the gases)")
        for label, opts in LIGGGHTS.items():
            run = ROOT / "runs" / "liggghts" / f"{slug(label)}_s{seed}"
            if not (find_log_or_none(run) and "compress_liggghts: done" in find_log_or_none(run).read_text()):
                cmd = ["bash", str(ROOT / "inputs" / "liggghts" / "run_liggghts.sh"), str(run), *opts,
                       "--start-dump", str(gas), "-var", "tdis", "0", "-var", "mu", "0.01", "-var", "mur", "0.1",
                       "-var", "dt", f"{args.dt:g}"]
                print("[speed_accuracy]", " ".join(cmd), flush=True)
                subprocess.run(cmd, check=True, cwd=ROOT, stdout=subprocess.DEVNULL)
            out = reduce_run(run, dest / run.name, {"id": run.name, "note": f"{label}, paired gas of seed {seed}",
                                                    "dt": args.dt}, fit=False)
            print(f"[speed_accuracy] {label}, seed {seed}: reduced into {out}", flush=True)
    return 0


def find_log_or_none(run: Path) -> Path | None:
    try:
        return find_log(run)
    except Exception:   # no run yet
        return None


def write_outputs(methods: dict[str, Method], ref: Method, slow: Method | None, halving: Method | None,
                  scatter: float, out: Path, command: str) -> Method | None:
    commit = analysis_commit()
    ours = [m for m in methods.values() if m.family not in ("peers", "system size", "growth rate")]
    # the reference is as good as its halving shows
    shown_below = {id(m): (halving.bound if m is ref and halving else m.bound) for m in ours}
    chosen = {t: min((m for m in ours if shown_below[id(m)] < t), key=lambda m: m.cost, default=None)
              for t in TARGETS}
    recommended = chosen[TARGET]
    rows = sorted(methods.values(), key=lambda m: (m.family, m.cost))
    with open(out / "speed_accuracy.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["method", "family", "seeds", "against", "core_s", "core_s_sd", "steps", "max_rel_de_50_2000",
                    "sem", "bound_2sem", "max_rel_de_20_50", "sem_20_50", "pairing_gain", "vs_paper_50_2000"])
        for m in rows:
            w.writerow([m.label, m.family, " ".join(map(str, sorted(m.runs))), m.against, f"{m.cost:.1f}",
                        f"{m.cost_sd:.1f}", f"{m.steps:.0f}", f"{m.error:.5f}", f"{m.sem:.5f}", f"{m.bound:.5f}",
                        f"{m.error_low:.5f}", f"{m.sem_low:.5f}", f"{m.gain:.2f}", f"{m.vs_paper:.4f}"])
    pct = lambda x: f"{100 * x:.2f} %" if x == x else "–"  # noqa: E731
    lines = [
        "# Speed against accuracy on paired runs: fast Table-2 growth (g_r = 0.2, μ = 0.01, μ_r = 0.1, 1728 spheres)",
        "",
        f"Made by `{command}` at commit {commit} from `results/<run>/` of `inputs/reproduce.py paired paired_slow`",
        "(deck `inputs/in.compress`, every run `-var gas start` from `runs/gas_N<N>_s<seed>/restart.gas`) and the",
        "LIGGGHTS runs of `python bench/speed_accuracy.py liggghts` (from the same gases' dumps). Coulomb reading:",
        "`coulomb repulsive` (the pair style's default) throughout; LAMMPS granular has no adhesion.",
        "",
        f"Reference: {ref.label}, springs first ({len(ref.runs)} seeds). Its halving ({halving.label if halving else '–'}) "
        f"differs from it by {pct(halving.error if halving else float('nan'))} ± {pct(halving.sem if halving else float('nan'))} "
        f"(shown below {pct(halving.bound if halving else float('nan'))}): the reference's own error is of that size or smaller.",
        f"Random-seed scatter of a single run (std of e over the reference's seeds / e, largest in p ∈ [50, 2000]): {pct(scatter)}.",
        "",
        "Error: the largest |mean over seeds of (e − e_ref)| / e_ref on 100 log-spaced pressures, ± the standard error of",
        "the paired differences (unpaired: of a difference of means); shown below: the largest |mean| + 2 standard errors.",
        "Pairing gain: the unpaired standard error over the paired one (median over p ∈ [50, 2000]).",
        "Cost: core-seconds of the growth to ν = 0.75 (loop time × ranks, mean over seeds, ± std), the gas excluded",
        "(shared: 50 000 steps, ~3 core-s); 2-core VM (Intel Xeon), two runs side by side, one per core, nothing else running.",
        "",
        "| method | seeds | against | core-s | steps | error p ∈ [50, 2000] | shown below | error p ∈ [20, 50] | pairing gain | vs paper's curve |",
        "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for m in rows:
        mark = " **(recommended)**" if m is recommended else ""
        lines.append(f"| {m.label}{mark} | {len(m.runs)} | {m.against or 'itself'} | {m.cost:.0f} ± {m.cost_sd:.0f} | "
                     f"{m.steps:.0f} | {pct(m.error)} ± {pct(m.sem)} | {pct(m.bound)} | {pct(m.error_low)} ± "
                     f"{pct(m.sem_low)} | {m.gain:.1f} | {pct(m.vs_paper)} |")
    lines += ["", "## Which method for which accuracy", "",
              "The cheapest method at g_r = 0.2 shown below the target against the converged reference (p ≥ 50); its",
              "cost for 1728 spheres as measured, and for 10⁵ and 10⁶ spheres by the measured cost per particle-step",
              f"(independent of N) with 10⁴ particles per rank and the communication share {COMM_SHARE_1E4:.0%} of",
              "`docs/scaling.md` (an estimate, not a measurement).", "",
              "| target | method | core-s (1728) | core-hours (10⁵) | core-hours (10⁶) |", "|---:|---|---:|---:|---:|"]
    for t in TARGETS:
        m = chosen[t]
        if m is None:
            lines.append(f"| {pct(t)} | none measured | | | |")
            continue
        ch = lambda n: m.cost * n / 1728 * (1 + COMM_SHARE_1E4) / 3600  # noqa: E731
        lines.append(f"| {pct(t)} | {m.label} | {m.cost:.0f} | {ch(1e5):.1f} | {ch(1e6):.0f} |")
    if slow:
        rates = sorted((m for m in methods.values() if m.family == "growth rate" or m.label == "dt = t_c/25"),
                       key=lambda m: m.cost)
        lines += ["", f"Growth rate against the slow growth (g_r = 0.02, {slow.label}, {len(slow.runs)} seeds, "
                  f"{slow.cost:.0f} core-s): " + "; ".join(
                      f"g_r = {m.knobs['gr']:g}: {pct(m.slow_error)} ± {pct(m.slow_sem)} at p ≥ 50 "
                      f"({pct(m.slow_error_low)} in [20, 50]), {m.cost:.0f} core-s" for m in rates
                      if m.slow_error == m.slow_error)]
    if recommended:
        lines += ["", f"Recommended: **{recommended.label}** (springs first), the cheapest method shown below "
                  f"{pct(TARGET)} in e at p ≥ 50: error {pct(recommended.error)} ± {pct(recommended.sem)}, "
                  f"{recommended.cost:.0f} core-s for the fast growth of 1728 spheres."]
    (out / "table.md").write_text("\n".join(lines) + "\n")
    draw(methods, ref, slow, scatter, recommended, out, command, commit)
    print("\n".join(lines))
    return recommended


def draw(methods: dict[str, Method], ref: Method, slow: Method | None, scatter: float, recommended: Method | None,
         out: Path, command: str, commit: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(15, 5), sharey=True)
    families = sorted({m.family for m in methods.values()})
    colour = {f: f"C{i}" for i, f in enumerate(families)}
    panels = [(axes[0], "error", "sem", f"p ∈ [50, 2000] against {ref.label}"),
              (axes[1], "error_low", "sem_low", f"p ∈ [20, 50] against {ref.label}"),
              (axes[2], "slow_error", "slow_sem", f"p ∈ [50, 2000] against the slow growth g_r = 0.02")]
    for ax, key, skey, title in panels:
        shown = [m for m in methods.values() if getattr(m, key, float("nan")) == getattr(m, key, float("nan"))
                 and m is not ref and (key != "slow_error" or m is not slow)]
        for m in shown:
            y, s = 100 * getattr(m, key), 100 * getattr(m, skey)
            ax.errorbar([m.cost], [max(y, 1e-3)], yerr=[[min(s, y - 1e-3) if y > 1e-3 else 0], [s]], fmt="o",
                        color=colour[m.family], mfc=colour[m.family] if m.paired else "none", ms=6, capsize=2)
            ax.annotate(m.label.split(",")[0] if m.family != "peers" else m.label, (m.cost, max(y, 1e-3)),
                        fontsize=6.5, xytext=(4, 3), textcoords="offset points")
        if key == "error":
            front = pareto([m for m in shown if m.family != "growth rate"])
            ax.plot([m.cost for m in front], [100 * m.error for m in front], "k--", lw=0.8, label="Pareto front")
            if recommended:
                ax.plot([recommended.cost], [100 * recommended.error], "*", ms=18, mfc="none", mec="k",
                        label=f"recommended: {recommended.label}")
        ax.axhspan(0, 100 * scatter, color="0.85", zorder=0, label=f"single-run seed scatter ({100 * scatter:.1f} %)")
        ax.axhline(1.0, color="C3", ls=":", label="1 % (the paper comparison)")
        ax.axhline(100 * TARGET, color="C2", ls=":", label=f"target {100 * TARGET:.1f} %")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("cost: core-seconds of the growth (2-core VM)")
    axes[0].set_ylabel("max |paired mean Δe| / e (%)  ± 1 standard error")
    handles = [plt.Line2D([], [], marker="o", ls="", color=colour[f], label=f) for f in families]
    handles.append(plt.Line2D([], [], marker="o", ls="", color="k", mfc="none", label="unpaired (other starts)"))
    axes[0].legend(handles=handles + axes[0].get_legend_handles_labels()[0], fontsize=6.5, loc="upper right")
    fig.suptitle("Fast Table-2 growth (μ = 0.01, μ_r = 0.1, 1728 spheres, coulomb repulsive): paired error against "
                 "cost", fontsize=10)
    fig.text(0.01, 0.005, f"{command} · commit {commit} · runs: inputs/reproduce.py paired paired_slow (deck "
             "inputs/in.compress, -var gas start) + bench/speed_accuracy.py liggghts", fontsize=6, color="gray")
    fig.tight_layout(rect=(0, 0.02, 1, 0.96))
    fig.savefig(out / "speed_accuracy.png", dpi=130, metadata={"Description": f"{command} at {commit}"})


def chart(args: argparse.Namespace) -> int:
    methods = collect(args.results)
    ref = next((m for m in methods.values() if m.knobs == {**m.knobs, **REFERENCE} and m.family != "peers"
                and m.knobs.get("dtF") == 100), None)
    if ref is None or len(ref.runs) < 2:
        sys.exit("speed_accuracy: the reference (dt = t_c/100) has fewer than two seeds in results/; "
                 "run inputs/reproduce.py paired")
    scatter, sd = seed_scatter(ref.curves(sorted(ref.runs)))
    for m in methods.values():
        if m is not ref and m.family != "growth rate":   # growth rates: against the slow growth, below
            compare(m, ref, ref.label, sd / np.sqrt(8) if m.knobs.get("N", 12) == 24 else sd)
        m.vs_paper = paper_gap(m)
    ref.vs_paper = paper_gap(ref)
    halving = methods.get("dt = t_c/200")
    slow = next((m for m in methods.values() if m.knobs.get("gr") == 0.02), None)
    if slow is not None and len(slow.runs) >= 2:
        for m in methods.values():
            if m.knobs.get("N") == 12 and m.knobs.get("gr") in (0.2, 0.5, 1.0, 2.0) and \
                    (m.family == "growth rate" or m.label in ("dt = t_c/25", ref.label)):
                common = sorted(set(m.runs) & set(slow.runs))
                pe = paired_error(m.curves(common), slow.curves(common))
                m.slow_error, m.slow_sem = pe.worst(P_RANGE, relative=True)
                m.slow_error_low = pe.worst(P_LOW, relative=True)[0]
                if m.family == "growth rate":
                    fill(m, pe, "g_r = 0.02")
    else:
        slow = None
    args.out.mkdir(parents=True, exist_ok=True)
    command = "python bench/speed_accuracy.py" + ("" if args.out == OUT else f" --out {args.out}")
    write_outputs(methods, ref, slow, halving, scatter, args.out, command)
    print(f"wrote {args.out}/table.md, speed_accuracy.csv, speed_accuracy.png")
    return 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("what", nargs="?", choices=("chart", "liggghts"), default="chart")
    parser.add_argument("--results", type=Path, default=RESULTS)
    parser.add_argument("--out", type=Path, default=OUT)
    parser.add_argument("--seeds", type=int, nargs="+", default=[4711, 4712, 4713, 4714, 4715])
    parser.add_argument("--dt", type=float, default=8e-6, help="LIGGGHTS' fixed time step (default 8e-6)")
    args = parser.parse_args()
    return run_liggghts(args) if args.what == "liggghts" else chart(args)


if __name__ == "__main__":
    sys.exit(main())
