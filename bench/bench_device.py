#!/usr/bin/env python3
"""pair_style luding/kk against LAMMPS' gran/hooke/history/kk on one device (or the host's
threads), the Table-2 box at about 10^4, 10^5 and 10^6 spheres: ns per particle-step of the whole
loop and of Pair, side by side in one run.

    python bench/bench_device.py [--device gpu|threads] [--threads 2] [--sizes 13824 110592 884736]
                                 [--steps 200] [--repeats 2] [--out FILE]

The state is bench_contact.py's dense Table-2 box (1728 spheres, 6 contacts per sphere)
replicated 2, 4 and 8 times along each axis.  Both styles run with the kk suffix, newton off and
a half list (what the history fixes of both need), nve/sphere/kk and viscous/kk; the LAMMPS style
with its own sliding spring (no rolling or torsion), so the full Table-2 model is also given as
`normal tangential` for the like-for-like ratio.  --device gpu: `-k on g 1`; threads: `-k on t N`
(a CPU check of the same script).  Needs $LMP_KOKKOS (bench/gpu.sh builds it).  A benchmark, not
a test: nothing asserts on time.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
from pathlib import Path

from bench_contact import LEGACY, LUDING_FULL, RUN, TABLE2, prepare, report  # beside this script
from luding_analysis.io import machine
from luding_analysis.jobs.launch import run_deck

BASE = 1728
VARIANTS = {
    "luding/kk, full Table-2 model": f"pair_style luding\npair_coeff * * {LUDING_FULL}",
    "luding/kk, normal tangential": f"pair_style luding\npair_coeff * * {TABLE2['normal']} {TABLE2['tangential']}",
    "gran/hooke/history/kk": LEGACY,     # bench_contact.py's (sliding only)
}


def kokkos_args(device: str, threads: int) -> list[str]:
    where = ["g", "1"] if device == "gpu" else ["t", str(threads)]
    return ["-k", "on", *where, "-sf", "kk", "-pk", "kokkos", "newton", "off", "neigh", "half"]


def time_case(pair: str, data: Path, replicas: int, steps: int, workdir: Path, args: list[str],
              binary: str) -> tuple[float, float, int]:
    script = RUN.format(data=data, pair=pair, steps=steps).replace(
        f"read_data    {data}", f"newton off\nread_data    {data}\nreplicate    {replicas} {replicas} {replicas}")
    _, log = run_deck(script, workdir, program=binary, extra=["-nocite", *args])
    seconds, nsteps, atoms = log.loops[-1]
    per = 1e9 / (atoms * nsteps)
    return seconds * per, seconds * log.timing.get("Pair", float("nan")) / 100 * per, atoms


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--device", choices=("gpu", "threads"), default="gpu")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--sizes", type=int, nargs="*", default=[13824, 110592, 884736],
                        help="spheres: 1728 times a cube (default 2^3, 4^3 and 8^3 times)")
    parser.add_argument("--steps", type=int, default=200)
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument("--out", type=Path)
    args = parser.parse_args()
    binary = os.environ.get("LMP_KOKKOS", "")
    if not (binary and Path(binary).is_file()):
        parser.error("no KOKKOS build ($LMP_KOKKOS): bench/gpu.sh (or KOKKOS_SOURCE=... make setup)")
    replicas = {}
    for n in args.sizes:
        r = round((n / BASE) ** (1 / 3))
        if r < 1 or BASE * r ** 3 != n:
            parser.error(f"--sizes {n}: give 1728 times a cube (1728, 13824, 46656, 110592, ...)")
        replicas[n] = r
    os.environ.setdefault("OMP_PROC_BIND", "false")
    kk = kokkos_args(args.device, args.threads)
    with tempfile.TemporaryDirectory() as tmp:
        workdir = Path(tmp)
        data, state = prepare(workdir)
        samples: dict[tuple[int, str], list[tuple[float, float]]] = {(n, v): [] for n in replicas for v in VARIANTS}
        for _ in range(args.repeats):
            for n, r in replicas.items():
                for name, pair in VARIANTS.items():
                    loop, pair_ns, _ = time_case(pair, data, r, args.steps, workdir, kk, binary)
                    samples[(n, name)].append((loop, pair_ns))
    where = "one GPU (-k on g 1)" if args.device == "gpu" else f"{args.threads} OpenMP threads (-k on t {args.threads})"
    lines = [f"Machine: {machine.describe()}; {where}",
             f"State: bench_contact.py's dense Table-2 box ({state}) replicated; {args.steps} steps, "
             f"{args.repeats} alternated rounds; ns per particle-step (median of the rounds)", "",
             "| spheres | variant | loop | Pair | loop ratio to gran/hooke/history/kk (median of the rounds) |",
             "|---:|---|---:|---:|---:|"]
    for n in replicas:
        ref = [s[0] for s in samples[(n, "gran/hooke/history/kk")]]
        for name in VARIANTS:
            loops = [s[0] for s in samples[(n, name)]]
            pairs = [s[1] for s in samples[(n, name)]]
            ratio = statistics.median(a / b for a, b in zip(loops, ref))
            lines.append(f"| {n} | {name} | {statistics.median(loops):.2f} | {statistics.median(pairs):.2f} | {ratio:.2f} |")
    command = (f"python bench/bench_device.py --device {args.device} --threads {args.threads} --sizes "
               + " ".join(map(str, args.sizes)) + f" --steps {args.steps} --repeats {args.repeats}")
    report(lines, args.out, command)
    return 0


if __name__ == "__main__":
    sys.exit(main())
