#!/usr/bin/env python3
"""pair_style luding/kk (the KOKKOS LAMMPS, OpenMP back end) against luding/omp and luding on MPI
ranks, on the dense Table-2 state of bench_contact.py (1728 spheres) and on it replicated 2 x 2 x 2
(13 824): ns per particle-step of the whole loop, the variants alternated round by round.

    python bench/bench_kokkos.py [--steps 1000] [--repeats 3] [--threads 2] [--out FILE]

Needs the KOKKOS build ($LMP_KOKKOS: KOKKOS_SOURCE=... make setup).  luding/kk runs with newton off
(its history fix needs it) and a half list; the CPU variants with LAMMPS' defaults.  The kk loop
includes nve/sphere/kk and viscous/kk (the suffix), the CPU ones their CPU fixes.  Nothing asserts
on time: this is a benchmark.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
from pathlib import Path

from bench_contact import LUDING_FULL, RUN, lmp, prepare, report  # noqa: E402  (beside this script)
from luding_analysis.io import machine  # noqa: E402

PAIR = f"pair_style luding\npair_coeff * * {LUDING_FULL}"


def variants(threads: int, kokkos: str) -> dict[str, tuple[str, int, list[str], str]]:
    """name -> (program, MPI ranks, extra arguments, extra commands before the pair style)."""
    kk = ["-k", "on", "t", str(threads), "-sf", "kk", "-pk", "kokkos", "newton", "off", "neigh", "half"]
    return {
        "luding, 1 rank": ("lmp", 1, [], ""),
        f"luding, {threads} MPI ranks": ("lmp", threads, [], ""),
        f"luding/omp, {threads} threads": ("lmp", 1, ["-sf", "omp", "-pk", "omp", str(threads)], ""),
        f"luding/kk, OpenMP, {threads} threads": (kokkos, 1, kk, "newton off"),
        "luding/kk, OpenMP, 1 thread": (kokkos, 1, kk[:2] + ["t", "1"] + kk[4:], "newton off"),
    }


def time_case(case: tuple[str, int, list[str], str], data: Path, replicas: int, steps: int, workdir: Path) -> tuple[float, float]:
    program, ranks, extra, before = case
    script = RUN.format(data=data, pair=PAIR, steps=steps)
    read = f"read_data    {data}"
    script = script.replace(read, (before + "\n" if before else "") + read
                            + (f"\nreplicate    {replicas} {replicas} {replicas}" if replicas > 1 else ""))
    from luding_analysis.jobs.launch import run_deck

    _, log = run_deck(script, workdir, ranks=ranks, program=program, extra=["-nocite", *extra])
    per = log.loop_seconds / (log.atoms * steps) * 1e9
    return per, per * log.timing["Pair"] / 100


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=1000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--threads", type=int, default=2, help="threads and ranks of the parallel variants")
    parser.add_argument("--out", type=Path, help="also write the table (Markdown) here")
    args = parser.parse_args()
    kokkos = os.environ.get("LMP_KOKKOS", "")
    if not (kokkos and Path(kokkos).is_file()):
        parser.error("no KOKKOS build ($LMP_KOKKOS): KOKKOS_SOURCE=/path/to/kokkos-4.5.01.tar.xz make setup")
    os.environ.setdefault("OMP_PROC_BIND", "false")
    cases = variants(args.threads, kokkos)
    sizes = {1728: 1, 13824: 2}
    with tempfile.TemporaryDirectory() as tmp:
        workdir = Path(tmp)
        data, state = prepare(workdir)
        samples = {(n, name): [] for n in sizes for name in cases}
        for _ in range(args.repeats):    # every variant once per round
            for n, replicas in sizes.items():
                for name, case in cases.items():
                    samples[(n, name)].append(time_case(case, data, replicas, args.steps, workdir))
    lines = [f"Machine: {machine.describe()}",
             f"State: bench_contact.py's dense state, {state}; {args.steps} steps, {args.repeats} alternated "
             "rounds; loop time per particle-step (all fixes, neighbor lists, communication)", "",
             "| spheres | variant | ns per particle-step (median) | spread (min-max) | ratio to luding, 1 rank | "
             f"Pair ns | ratio to luding/omp, {args.threads} threads (median of the rounds) |",
             "|---:|---|---:|---|---:|---:|---:|"]
    omp = f"luding/omp, {args.threads} threads"
    for n in sizes:
        ref = statistics.median(s[0] for s in samples[(n, "luding, 1 rank")])
        for name in cases:
            s = [x[0] for x in samples[(n, name)]]
            med = statistics.median(s)
            pair = statistics.median(x[1] for x in samples[(n, name)])
            to_omp = statistics.median(a[0] / b[0] for a, b in zip(samples[(n, name)], samples[(n, omp)]))
            lines.append(f"| {n} | {name} | {med:.1f} | {min(s):.1f}-{max(s):.1f} | {med / ref:.2f} | {pair:.1f} | "
                         f"{to_omp:.2f} |")
    command = f"python bench/bench_kokkos.py --steps {args.steps} --repeats {args.repeats} --threads {args.threads}"
    report(lines, args.out, command)
    return 0


if __name__ == "__main__":
    sys.exit(main())
