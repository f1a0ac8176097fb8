#!/usr/bin/env python3
"""pair_style luding/kk against pair_style luding on the paper's own run: inputs/in.compress with
Table 2 and the Fig. 2 top knobs (mu = 1, mu_r = 0.1, g_r = 0.2, loading to nu = 0.75), each seed
run by both from the same lattice and velocity seed (paired).  The two trajectories part in the
gas (round-off grows: the gas is chaotic), so the pairing shares the start, not the path.

    python bench/kokkos_accuracy.py run [--N 12] [--seeds 4711 4712 4713] [--threads 1] [--jobs 2]
    python bench/kokkos_accuracy.py [--out results/kokkos]           table.md, curves.csv.gz, kokkos.png

`run` runs what is not done yet (inputs/run_compress.sh, with --kk THREADS for the kk runs) into
runs/kokkos/N<N>_s<seed>_{cpu,kk<threads>}/, side by side (--jobs at a time, one per core), and
reduces each into results/kokkos/ (curves only).  The chart compares, for each N, the kk runs'
quasi-static e(p) with the CPU runs' of the same seeds (accuracy.paired_error on p = 50-2000):
the largest mean relative difference with its standard error, the bound |mean| + 2 sem, the mean
bias over log p, the noise floor of the largest difference (sign flips), and the CPU runs' own
seed scatter.  Coulomb reading: coulomb repulsive (the deck's default).  Wall times come from the
runs' logs, which ran two at a time: their ratio is not a cost (bench/bench_kokkos.py is)."""

from __future__ import annotations

import argparse
import json
import re
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

from luding_analysis.io.machine import cpu_model
from luding_analysis.io.provenance import analysis_commit, product_provenance, read_provenance
from luding_analysis.jobs.record import write_study_curves
from luding_analysis.jobs.results import reduce_run
from luding_analysis.studies.accuracy import P_RANGE, curve, paired_error, seed_scatter

ROOT = Path(__file__).resolve().parents[1]
RUNS = ROOT / "runs" / "kokkos"
OUT = ROOT / "results" / "kokkos"
NAME = re.compile(r"N(?P<N>\d+)_s(?P<seed>\d+)_(?P<engine>cpu|kk\d+)$")


def run_all(args: argparse.Namespace) -> int:
    """Each seed by luding (1 rank) and by luding/kk (--threads), what is not done yet, then reduced."""
    todo = [(seed, engine) for seed in args.seeds for engine in ("cpu", f"kk{args.threads}")]

    def one(seed: int, engine: str) -> None:
        name = f"N{args.N}_s{seed}_{engine}"
        run = RUNS / name
        log = run / "log.lammps"
        if not (log.is_file() and "compress: done" in log.read_text()):
            kk = ["--kk", str(args.threads)] if engine != "cpu" else []
            cmd = ["bash", str(ROOT / "inputs" / "run_compress.sh"), str(run), *kk, "-var", "N", str(args.N),
                   "-var", "seed", str(seed)]
            print("[kokkos_accuracy]", " ".join(cmd), flush=True)
            subprocess.run(cmd, check=True, cwd=ROOT, stdout=subprocess.DEVNULL)
        note = "pair_style luding, 1 rank" if engine == "cpu" else f"pair_style luding/kk, {args.threads} threads"
        out = reduce_run(run, OUT / name, {"id": name, "note": f"{note}, Fig. 2 top knobs, seed {seed}"}, fit=False)
        print(f"[kokkos_accuracy] {name}: reduced into {out}", flush=True)

    with ThreadPoolExecutor(args.jobs) as pool:
        for f in [pool.submit(one, *t) for t in todo]:
            f.result()
    return 0


def kept(results: Path) -> dict[int, dict[str, dict[int, Path]]]:
    """N -> engine -> seed -> result folder."""
    runs: dict[int, dict[str, dict[int, Path]]] = {}
    for d in sorted(results.iterdir()) if results.is_dir() else []:
        m = NAME.match(d.name)
        if m and (d / "run.json").is_file():
            runs.setdefault(int(m["N"]), {}).setdefault(m["engine"], {})[int(m["seed"])] = d
    return runs


def wall_seconds(result: Path) -> float:
    return float(json.loads((result / "run.json").read_text()).get("wall_s", float("nan")))


def chart(args: argparse.Namespace) -> int:
    runs = kept(args.results)
    if not runs:
        sys.exit(f"kokkos_accuracy: no reduced runs in {args.results} (python bench/kokkos_accuracy.py run)")
    command = "python bench/kokkos_accuracy.py" + ("" if args.out == OUT else f" --out {args.out}")
    commit = analysis_commit()
    rows, panels, named = [], [], []
    for n, engines in sorted(runs.items()):
        cpu = engines.get("cpu", {})
        for engine, kk in sorted(engines.items()):
            if engine == "cpu":
                continue
            seeds = sorted(set(cpu) & set(kk))
            if len(seeds) < 2:
                continue
            ref, got = [curve(cpu[s]) for s in seeds], [curve(kk[s]) for s in seeds]
            pe = paired_error(got, ref, P_RANGE)
            worst, sem = pe.worst(P_RANGE, relative=True)
            bias, bias_sem = pe.bias(P_RANGE)
            scatter, _ = seed_scatter(ref, P_RANGE)
            ratio = np.mean([wall_seconds(kk[s]) / wall_seconds(cpu[s]) for s in seeds])
            rows.append((n, engine, seeds, worst, sem, pe.bound(P_RANGE), bias, bias_sem, pe.noise_floor(P_RANGE),
                         scatter, ratio))
            panels.append((n, engine, seeds, ref, got, pe))
            named += [(cpu[s].name, read_provenance(cpu[s] / "provenance.json")) for s in seeds]
            named += [(kk[s].name, read_provenance(kk[s] / "provenance.json")) for s in seeds]
    if not rows:
        sys.exit("kokkos_accuracy: no N with two seeds run by both luding and luding/kk")
    args.out.mkdir(parents=True, exist_ok=True)
    write_study_curves([(name, args.results / name) for name, _ in named], args.out / "curves.csv.gz")
    write_table(rows, args.out / "table.md", command, commit)
    draw(panels, args.out, product_provenance(named, {"p_range": list(P_RANGE)}))
    print(f"wrote {args.out}/table.md, curves.csv.gz, kokkos.png")
    return 0


def pct(x: float) -> str:
    return f"{100 * x:.2f} %"


def write_table(rows: list[tuple], path: Path, command: str, commit: str) -> None:
    lines = [
        "# luding/kk against luding on the paper's run (Fig. 2 top knobs, Table 2)",
        "",
        f"Made by `{command}` at commit {commit} from the runs of `python bench/kokkos_accuracy.py run` (deck",
        "`inputs/in.compress` through `inputs/run_compress.sh`, `--kk THREADS` for luding/kk with fix grow/kk; every",
        "other knob the deck's default: μ = μ_s = μ_d = 1, μ_r = μ_o = 0.1, g_r = 0.2, loading to ν = 0.75, fixed",
        "dt = 2·10⁻⁶, springs after the force). Coulomb reading: `coulomb repulsive` (the default). Each seed run by",
        "both from the same lattice and velocity seed; the trajectories part in the chaotic gas, so the pairing",
        "shares the start, not the path. Quasi-static e(p) (E_k/E_p < 10⁻⁴) compared on p = 50–2000",
        "(`accuracy.paired_error`): Δ = e_kk − e_cpu over e_cpu. Machine: " + cpu_model() + ", 2 cores; the",
        "runs went two at a time, so their wall-time ratio is not a cost (`bench/bench_kokkos.py` measures that).",
        "",
        "| spheres | kk | seeds | largest mean Δ | bound (+2σ) | mean bias over log p | noise floor | seed scatter (CPU) | wall kk/cpu |",
        "|---:|---|---|---:|---:|---:|---:|---:|---:|",
    ]
    for n, engine, seeds, worst, sem, bound, bias, bias_sem, floor, scatter, ratio in rows:
        lines.append(f"| {n ** 3} | {engine} | {' '.join(map(str, seeds))} | {pct(worst)} ± {pct(sem)} | {pct(bound)} | "
                     f"{100 * bias:+.2f} ± {100 * bias_sem:.2f} % | {pct(floor)} | {pct(scatter)} | {ratio:.2f} |")
    lines += [
        "",
        "Noise floor: the 95 % quantile of the largest |mean Δ| over the sign flips of the seeds' differences (what",
        "the statistic reaches with no difference at all); seed scatter: the largest relative standard deviation",
        "of a single CPU run's e(p) over the seeds.",
    ]
    path.write_text("\n".join(lines) + "\n")


def draw(panels: list[tuple], out: Path, provenance: dict) -> None:
    from luding_analysis.presentation.figures import plt, save

    fig, axes = plt.subplots(2, len(panels), figsize=(4.2 * len(panels), 6.4), squeeze=False, sharex="col")
    for k, (n, engine, seeds, ref, got, pe) in enumerate(panels):
        top, bottom = axes[0][k], axes[1][k]
        for i, s in enumerate(seeds):
            top.plot(*ref[i], color=f"C{i}", lw=1, label=f"luding, s{s}")
            top.plot(*got[i], color=f"C{i}", lw=1, ls="--", label=f"luding/kk, s{s}")
        top.set_xscale("log")
        top.set_ylabel("e (quasi-static loading)")
        top.set_title(f"{n ** 3} spheres, {engine}", fontsize=9)
        top.legend(fontsize=6)
        rel, sem = 100 * pe.mean / pe.ref_mean, 100 * pe.sem / pe.ref_mean
        bottom.fill_between(pe.grid, rel - 2 * sem, rel + 2 * sem, color="0.85", label="± 2σ (paired)")
        bottom.plot(pe.grid, rel, color="k", lw=1, label="mean Δe/e")
        for i, s in enumerate(seeds):
            bottom.plot(pe.grid, 100 * pe.per_seed[i] / pe.ref_mean, color=f"C{i}", lw=0.6, alpha=0.7)
        bottom.axhline(0, color="0.5", lw=0.6)
        bottom.set_xscale("log")
        bottom.set_xlabel("p (paper units)")
        bottom.set_ylabel("(e_kk − e_cpu) / e_cpu [%]")
        bottom.legend(fontsize=6)
    caption = ("luding/kk against luding on inputs/in.compress (Fig. 2 top knobs, coulomb repulsive): e(p) of each "
               "seed by both (top) and the paired relative difference (bottom; thin: each seed)")
    save(fig, out, "kokkos", caption, provenance, pdf=False)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("what", nargs="?", choices=("chart", "run"), default="chart")
    parser.add_argument("--results", type=Path, default=OUT, help="the reduced runs (default results/kokkos)")
    parser.add_argument("--out", type=Path, default=OUT)
    parser.add_argument("--N", type=int, default=12, help="lattice side (N^3 spheres; default 12, the paper's)")
    parser.add_argument("--seeds", type=int, nargs="+", default=[4711, 4712, 4713])
    parser.add_argument("--threads", type=int, default=1, help="OpenMP threads of the kk runs (default 1)")
    parser.add_argument("--jobs", type=int, default=2, help="runs at a time (default 2: one per core)")
    args = parser.parse_args()
    return run_all(args) if args.what == "run" else chart(args)


if __name__ == "__main__":
    sys.exit(main())
