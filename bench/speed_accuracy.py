#!/usr/bin/env python3
"""Speed against accuracy of the fast Table-2 growth (g_r = 0.2, mu = 0.01, mu_r = 0.1):
wall time of each method against the error of its e(p), read against seed-to-seed scatter.

    python bench/speed_accuracy.py [--out results/speed_accuracy]

Reads the committed results of the `speed` study of inputs/reproduce.py (run them with
`inputs/reproduce.py speed`): the reference (the paper's dt = 2e-6 = t_c/409 of the final size,
default spring update) with three seeds, fixed larger time steps and dt = t_c/F
(fix dt/contact) with the friction springs advanced before the force (`spring_update before`,
the only order stable above dt = 2.5e-6 with Table 2), and faster growth rates.

For each run: wall time (run.json, as measured by the run's wrapper; the reference's is the median
over its seeds), steps, the error of
e(p) = max |e(p) - e_ref(p)| over p in [20, 2000] (both curves interpolated in log p; the
reference is seed 4711), and the relative change of the Bauer parameters of both windows.
The random-seed scatter is the same error between the reference's seeds.  Writes table.md,
speed_accuracy.csv, speed_accuracy.png with a caption naming runs, commit and command.
"""

from __future__ import annotations

import argparse
import csv
import json
import subprocess
import sys
from dataclasses import dataclass
from itertools import combinations
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from luding_analysis.provenance import analysis_commit  # noqa: E402
from luding_analysis.accuracy import P_RANGE, Point, curve, curve_error, ensemble_gap, pareto  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = "mu0.01_mur0.1_gr0.2_N12_s4711"
SEEDS = [REFERENCE, "mu0.01_mur0.1_gr0.2_N12_s4712", "mu0.01_mur0.1_gr0.2_N12_s4713"]
PARAMS = [(window, name) for window in ("low", "high") for name in ("e0", "hs", "ns")]


def method_of(knobs: dict) -> str:
    """The curve a run belongs to in the figure."""
    if knobs["N"] != 12:
        return "system size, dt = t_c/25"
    if knobs["gr"] != 0.2:
        return f"g_r = {knobs['gr']:g}" + (", dt = t_c/F" if knobs["dtF"] else ", paper's dt")
    if knobs["dtF"]:
        return "dt = t_c/F (spring before)"
    return "fixed dt, spring " + knobs.get("spring", "after")


def label_of(knobs: dict) -> str:
    if knobs["N"] != 12:
        return f"N={knobs['N'] ** 3}"
    if knobs["dtF"]:
        return f"F={knobs['dtF']:g}"
    return f"dt={knobs['dt']:g}"


def bauer(results: Path, run: str) -> dict:
    fit = json.loads((results / run / "fit" / "fit.json").read_text())["two_windows"]
    return {(w, n): fit[w]["params"][n] for w, n in PARAMS}


@dataclass(frozen=True)
class Run:
    id: str
    k: dict


def speed_study() -> list[Run]:
    """The runs of the study, as the driver lists them (its command line, not its module)."""
    out = subprocess.run([sys.executable, str(ROOT / "inputs" / "reproduce.py"), "--list", "speed", "--json"],
                         capture_output=True, text=True, check=True).stdout
    return [Run(r["id"], r["knobs"]) for r in json.loads(out)]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--results", type=Path, default=ROOT / "results")
    parser.add_argument("--out", type=Path, default=ROOT / "results" / "speed_accuracy")
    args = parser.parse_args()

    runs = [r for r in speed_study() if (args.results / r.id / "run.json").is_file()]
    missing = [r.id for r in speed_study() if r not in runs]
    if REFERENCE not in {r.id for r in runs}:
        sys.exit(f"speed_accuracy: the reference {REFERENCE} has no result in {args.results}")

    seeds = [s for s in SEEDS if (args.results / s / "run.json").is_file()]
    scatter = max((curve_error(args.results, a, b) for a, b in combinations(seeds, 2)), default=float("nan"))
    ref_params = bauer(args.results, REFERENCE)
    seed_params = [bauer(args.results, s) for s in seeds]
    param_scatter = {k: float(np.std([sp[k] for sp in seed_params], ddof=1) / abs(ref_params[k]))
                     if len(seeds) > 1 else float("nan") for k in PARAMS}

    points = []
    for r in runs:
        info = json.loads((args.results / r.id / "run.json").read_text())
        params = bauer(args.results, r.id)
        points.append(Point(r.id, method_of(r.k), float(info["wall_s"]), int(info["steps"]),
                            0.0 if r.id == REFERENCE else curve_error(args.results, r.id, REFERENCE),
                            max(P_RANGE[0], float(curve(args.results, r.id)[0][0])),
                            {k: params[k] / ref_params[k] - 1 for k in PARAMS}, r.k))
    ref = next(p for p in points if p.run == REFERENCE)
    # the reference's cost: the median over its seeds (run under the same load as the sweep)
    ref.wall_s = float(np.median([p.wall_s for p in points if p.run in seeds]))
    # seeds other than the reference measure noise, not a method
    methods = [p for p in points if p.run not in SEEDS[1:]]
    front = pareto(methods)
    # a method must also give a quasi-static e(p) as low in pressure as the reference does
    covers = lambda p: p.p_low <= 1.5 * ref.p_low  # noqa: E731
    # and simulate the reference's system: a smaller one has its own, larger random-seed scatter
    within = [p for p in methods if p.error <= scatter and covers(p) and p.knobs["N"] == ref.knobs["N"]]
    recommended = min(within, key=lambda p: p.wall_s) if within else ref

    args.out.mkdir(parents=True, exist_ok=True)
    with open(args.out / "speed_accuracy.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["run", "method", "wall_s", "steps", "speedup", "max_abs_de", "p_low_quasistatic"] +
                   [f"{win}_{n}_rel" for win, n in PARAMS])
        for p in points:
            w.writerow([p.run, p.method, p.wall_s, p.steps, f"{ref.wall_s / p.wall_s:.3f}", f"{p.error:.5f}",
                        f"{p.p_low:.3g}"] +
                       [f"{p.param_change[k]:+.4f}" for k in PARAMS])

    commit = analysis_commit()
    command = "python bench/speed_accuracy.py" + ("" if args.out == ROOT / "results" / "speed_accuracy"
                                                  else f" --out {args.out}")
    lines = [
        "# Speed against accuracy: fast Table-2 growth (g_r = 0.2, mu = 0.01, mu_r = 0.1, N = 1728)",
        "",
        f"Made by `{command}` at commit {commit} from `results/<run>/` of `inputs/reproduce.py speed`",
        "(deck `inputs/in.compress`). Wall times: each run on one rank of the 2-core VM while a second",
        "simulation used the other core (run.json); error = max |e(p) - e_ref(p)| over p in [20, 2000]",
        f"against `{REFERENCE}`; Bauer parameters of the windows [20, 200] and [500, 2000] relative",
        "to the reference's. System-size points (N = 512, 13 824) are shown but not candidates for the",
        "recommendation: a single run of another size is read against another random-seed scatter.",
        "",
        f"Seed scatter at the reference settings ({len(seeds)} seeds): max |Δe| = {scatter:.4f}; "
        "parameter scatter (std/value): " + ", ".join(f"{w} {n} {param_scatter[(w, n)]:.1%}" for w, n in PARAMS),
        "",
        "| run | method | wall (s) | steps | speed-up | max abs Δe | quasi-static from p = | " +
        " | ".join(f"{w} {n}" for w, n in PARAMS) + " |",
        "|---|---|---:|---:|---:|---:|---:|" + "---:|" * len(PARAMS),
    ]
    for p in sorted(points, key=lambda p: p.wall_s):
        mark = " **(Pareto)**" if p in front else ""
        lines.append(f"| {p.run}{mark} | {p.method} | {p.wall_s:.0f} | {p.steps} | {ref.wall_s / p.wall_s:.2f} | "
                     f"{p.error:.4f} | {p.p_low:.3g} | " + " | ".join(f"{p.param_change[k]:+.1%}" for k in PARAMS) + " |")
    lines += ["", f"Recommended default: `{recommended.run}` ({recommended.method}, {label_of(recommended.knobs)}): "
              f"the fastest run whose e(p) error ({recommended.error:.4f}) is within the random-seed scatter "
              f"({scatter:.4f}) and which is quasi-static from p = {recommended.p_low:.3g} (reference: "
              f"{ref.p_low:.3g}); {ref.wall_s / recommended.wall_s:.2f}x faster than the reference."]
    # with seeds of the recommended method too, compare the two ensembles' mean curves: a bias of
    # the method shows there, below the noise of single runs
    rec_seeds = [recommended.run.replace("_s4711", f"_s{seed}") for seed in (4711, 4712, 4713)]
    rec_seeds = [s for s in rec_seeds if (args.results / s / "run.json").is_file()]
    if len(rec_seeds) > 1 and len(seeds) > 1 and recommended.run != REFERENCE:
        bias = ensemble_gap(args.results, rec_seeds, seeds)
        lines += ["", f"Ensembles: the recommended method's {len(rec_seeds)} seeds against the reference's "
                  f"{len(seeds)}: max |mean e - mean e_ref| over p in [20, 2000] = {bias:.4f} (single-run "
                  f"random-seed scatter {scatter:.4f})."]
    if missing:
        lines += ["", "Not run yet: " + ", ".join(f"`{m}`" for m in missing)]
    (args.out / "table.md").write_text("\n".join(lines) + "\n")

    fig, ax = plt.subplots(figsize=(7.5, 5))
    for i, method in enumerate(sorted({p.method for p in methods})):
        pts = sorted((p for p in methods if p.method == method), key=lambda p: p.wall_s)
        ax.plot([p.wall_s for p in pts], [p.error for p in pts], "-", color=f"C{i}", label=method)
        for p in pts:  # open marker: not quasi-static down to the reference's lowest pressure
            ax.plot([p.wall_s], [p.error], "o", color=f"C{i}", mfc=f"C{i}" if covers(p) else "none")
            ax.annotate(label_of(p.knobs), (p.wall_s, p.error), fontsize=7,
                        xytext=(3, 3), textcoords="offset points")
    ax.plot([p.wall_s for p in front], [p.error for p in front], "k--", lw=0.8, label="Pareto front")
    ax.axhline(scatter, color="gray", ls=":", label=f"random-seed scatter ({len(seeds)} seeds)")
    ax.plot([recommended.wall_s], [recommended.error], "*", ms=16, mfc="none", mec="k",
            label=f"recommended: {recommended.method}")
    ax.set_xscale("log")
    ax.set_ylim(bottom=0)
    ax.set_xlabel("wall time (s, 1 rank, 2-core VM)")
    ax.set_ylabel("max |Δe| over p ∈ [20, 2000] against the reference")
    ax.set_title("Fast Table-2 growth: speed against accuracy (the reference at 0;\n"
                 "open: not quasi-static down to the reference's lowest pressure)", fontsize=9)
    ax.legend(fontsize=7)
    fig.text(0.01, 0.005, f"{command} · commit {commit} · runs: inputs/reproduce.py speed · deck inputs/in.compress",
             fontsize=6, color="gray")
    fig.tight_layout(rect=(0, 0.02, 1, 1))
    fig.savefig(args.out / "speed_accuracy.png", dpi=130, metadata={"Description": f"{command} at {commit}"})
    print("\n".join(lines))
    print(f"wrote {args.out}/table.md, speed_accuracy.csv, speed_accuracy.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
