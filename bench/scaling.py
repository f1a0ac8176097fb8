#!/usr/bin/env python3
"""Strong and weak scaling of pair_style luding (full Table-2 model) on the dense state of
bench_contact.py, and the numbers a cluster estimate needs.

    python bench/scaling.py [--steps 2000] [--repeats 3] [--out FILE]

Strong: 1728 spheres on 1 and 2 MPI ranks and on 1 and 2 OpenMP threads.  Weak: 1728 spheres
per rank (the state replicated along x for 2 ranks).  For each case: ns per particle-step of
the whole loop (median and spread of alternated repeats), the share of the loop spent in
communication (LAMMPS' Comm timer), and ghost atoms per owned atom (LAMMPS' Nghost/Nlocal):
the per-step communication volume is about that many atoms x 9 doubles (x, v, omega) forward
and 6 (f, torque) back.  Nothing asserts on time: this is a benchmark.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
from bench_contact import LUDING_FULL, RUN, lmp, prepare, report  # noqa: E402  (beside this script)
from luding_analysis.io import machine  # noqa: E402

PAIR = f"pair_style luding\npair_coeff * * {LUDING_FULL}"
# name -> (replicas along x, MPI ranks, OpenMP threads)
CASES = {
    "1728, 1 rank": (1, 1, 0),
    "1728, 2 ranks (strong)": (1, 2, 0),
    "1728, 1 thread (luding/omp)": (1, 1, 1),
    "1728, 2 threads (luding/omp, strong)": (1, 1, 2),
    "3456, 1 rank": (2, 1, 0),
    "3456, 2 ranks (weak: 1728 per rank)": (2, 2, 0),
}


def run_case(name: str, data: Path, steps: int, workdir: Path) -> tuple[float, float, float]:
    """(ns per particle-step, communication share of the loop, ghosts per owned atom)."""
    replicas, ranks, threads = CASES[name]
    script = RUN.format(data=data, pair=PAIR, steps=steps)
    if replicas > 1:
        script = script.replace(f"read_data    {data}", f"read_data    {data}\nreplicate    {replicas} 1 1")
    extra = ["-sf", "omp", "-pk", "omp", str(threads)] if threads else []
    _, log = lmp(script, workdir, ranks, extra)
    return (log.loop_seconds / (log.atoms * steps) * 1e9, log.timing["Comm"] / 100,
            log.per_rank["Nghost"] / log.per_rank["Nlocal"])


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=2000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--out", type=Path, help="also write the table (Markdown) here")
    args = parser.parse_args()

    with tempfile.TemporaryDirectory() as tmp:
        workdir = Path(tmp)
        data, state = prepare(workdir)
        samples: dict[str, list[tuple[float, float, float]]] = {n: [] for n in CASES}
        for _ in range(args.repeats):  # alternate: every case once per round
            for name in CASES:
                samples[name].append(run_case(name, data, args.steps, workdir))

    med = {n: statistics.median(s[0] for s in v) for n, v in samples.items()}
    lines = [f"Machine: {machine.describe()}",
             f"State: dense packing of bench_contact.py ({state}); full Table-2 model; "
             f"{args.steps} steps, {args.repeats} alternated repeats",
             "", "| case | ns per particle-step (median) | spread | comm share | ghosts per owned atom |",
             "|---|---|---|---|---|"]
    for name, s in samples.items():
        t = [x[0] for x in s]
        lines.append(f"| {name} | {med[name]:.1f} | {min(t):.1f}-{max(t):.1f} | "
                     f"{statistics.median(x[1] for x in s):.1%} | {statistics.median(x[2] for x in s):.2f} |")
    strong = med["1728, 1 rank"] / med["1728, 2 ranks (strong)"]
    threads = med["1728, 1 thread (luding/omp)"] / med["1728, 2 threads (luding/omp, strong)"]
    # ideal weak scaling keeps the time per step: 1728 on 1 rank against 3456 on 2 ranks
    weak = med["1728, 1 rank"] / (2 * med["3456, 2 ranks (weak: 1728 per rank)"])
    strong_big = med["3456, 1 rank"] / med["3456, 2 ranks (weak: 1728 per rank)"]
    lines += ["", f"Strong scaling 1 -> 2 ranks: speed-up {strong:.2f} (efficiency {strong / 2:.0%}); "
              f"1 -> 2 OpenMP threads: {threads:.2f} ({threads / 2:.0%}). "
              f"Weak scaling (1728 per rank), 1 -> 2 ranks: efficiency {weak:.0%} "
              "(time per step of 1728 on 1 rank over that of 3456 on 2 ranks); strong scaling of 3456, "
              f"1 -> 2 ranks: {strong_big:.2f}."]
    report(lines, args.out, f"python bench/scaling.py --steps {args.steps} --repeats {args.repeats}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
