#!/usr/bin/env python3
"""What a mixture costs with blocks per type pair: pair_style luding's time per particle-step in
the rotating drum (inputs/drum: a plain type with `normal tangential`, a cohesive, rough one with
all four modes, their contact plain), against the same drum with dummy rolling and twisting blocks
on the plain type (mu = 1e-12: the workaround before blocks per pair, every pair pays for all four
modes) and against every pair with `normal tangential` only, measured side by side in one run.

    python bench/mixture.py [--steps 2000] [--repeats 3] [--out FILE]

The state: the drum poured and turned by `inputs/drum/in.drum` (2 x 2000 particles), written as
a data file; every variant reads it (contacts start without history) and rotates the drum for
the same steps on one process, alternated and repeated.  LAMMPS' timing breakdown gives the Pair
(the pair style) and Modify (the three walls, nve, gravity) shares of the loop.  The expectation
for the mixture is the fraction-weighted mean of the two kernels: the `normal tangential` drum
plus the 2-2 contacts' share of the difference to the all-four-modes drum.  A fourth variant
runs the walls without their candidate lists (`candidates no`: every particle asked at every
step), for the walls' column.  A benchmark, not a test: nothing asserts on time.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import tempfile
from pathlib import Path

from bench_contact import report  # beside this script
from luding_analysis.io import machine
from luding_analysis.jobs.launch import child_env, run_deck

ROOT = Path(__file__).resolve().parents[1]
DRUM = ROOT / "inputs" / "drum" / "in.drum"

PLAIN = "normal 10000 10000 0 0.05 10 tangential 2857 3 0.5 0.5"
ROUGH_MODES = "rolling 1000 0.5 0.1 0.1 twisting 1000 0.5 0.1 0.1"
STICKY = f"normal 5000 10000 5000 0.05 10 tangential 2857 3 0.5 0.5 {ROUGH_MODES}"
DUMMY = "rolling 1000 0.5 1e-12 1e-12 twisting 1000 0.5 1e-12 1e-12"

# name -> pair_coeff lines (1 1, 1 2, 2 2) and the walls' options
VARIANTS = {
    "blocks per pair (the drum's)": (PLAIN, PLAIN, STICKY, ""),
    "dummy rolling and twisting on the plain type (all pairs four modes)":
        (f"{PLAIN} {DUMMY}", f"{PLAIN} {DUMMY}", STICKY, ""),
    "every pair normal tangential": (PLAIN, PLAIN, STICKY.replace(f" {ROUGH_MODES}", ""), ""),
    # the walls asking every particle at every step (before candidate lists): the walls' column
    "blocks per pair, walls without candidate lists": (PLAIN, PLAIN, STICKY, " candidates no"),
}

RUN = """
units        lj
atom_style   sphere
atom_modify  map array
comm_modify  vel yes
boundary     p p f
read_data    {data}
pair_style   luding spring_update before
pair_coeff   1 1 {c11}
pair_coeff   1 2 {c12}
pair_coeff   2 2 {c22}
neighbor     0.2 bin
neigh_modify delay 0 every 1 check yes
variable     theta equal 2*PI*time/20.0
region       curved_wall cylinder z 15 15 15 0 20 side in rotate v_theta 15 15 0 0 0 1
region       bottom_wall plane 15 15 0 0 0 1 side in rotate v_theta 15 15 0 0 0 1
region       top_wall plane 15 15 20 0 0 -1 side in rotate v_theta 15 15 0 0 0 1
fix          1 all nve/sphere
fix          grav all gravity 10 vector 0 -1 0
fix          3 all wall/luding pair region curved_wall{walls}
fix          4 all wall/luding pair region bottom_wall{walls}
fix          5 all wall/luding pair region top_wall{walls}
timestep     0.0005
thermo       {steps}
run          {steps}
"""


def prepare(workdir: Path) -> tuple[Path, dict[str, float]]:
    """The poured, turned drum as a data file, and its contact counts per type pair."""
    proc = subprocess.run(["mpirun", "-np", "2", "lmp", "-in", str(DRUM), "-var", "save", "1", "-var", "out", str(workdir),
                           "-log", str(workdir / "log.drum"), "-nocite"],
                          cwd=workdir, capture_output=True, text=True, env=child_env(), check=True)
    counts = {}
    for line in proc.stdout.splitlines():
        if line.startswith("CHECK contacts_"):
            _, name, value = line.split()
            counts[name.removeprefix("contacts_")] = float(value)
    return workdir / "data.drum", counts


def time_variant(name: str, data: Path, steps: int, workdir: Path) -> tuple[float, float]:
    """ns per particle-step of the pair style and of the fixes (walls) in one run."""
    c11, c12, c22, walls = VARIANTS[name]
    _, log = run_deck(RUN.format(data=data, c11=c11, c12=c12, c22=c22, walls=walls, steps=steps), workdir)
    per_step = log.loop_seconds / (log.atoms * steps) * 1e9
    return per_step * log.timing["Pair"] / 100, per_step * log.timing["Modify"] / 100


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=2000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--out", type=Path, help="also write the table (Markdown) here")
    args = parser.parse_args()
    pair = {name: [] for name in VARIANTS}
    walls = {name: [] for name in VARIANTS}
    with tempfile.TemporaryDirectory() as tmp:
        data, counts = prepare(Path(tmp))
        for _ in range(args.repeats):
            for name in VARIANTS:
                p, w = time_variant(name, data, args.steps, Path(tmp))
                pair[name].append(p)
                walls[name].append(w)
    med = {name: statistics.median(v) for name, v in pair.items()}
    names = list(VARIANTS)
    share = counts["22"] / sum(counts.values())
    # paired by round (the runs of one round had the machine in the same state): each variant over
    # the mixture, and the mixture over its fraction-weighted expectation
    ratio = {name: statistics.median(a / b for a, b in zip(pair[name], pair[names[0]])) for name in names}
    excess = statistics.median(m / (p + share * (f - p)) - 1
                               for m, f, p in zip(*(pair[name] for name in names[:3])))
    wall_ratio = statistics.median(a / b for a, b in zip(walls[names[3]], walls[names[0]]))
    mixed, full, plain = (med[name] for name in names[:3])
    expected = plain + share * (full - plain)
    lines = [f"Machine: {machine.describe()}",
             f"State: the drum of inputs/drum/in.drum (2 x 2000 spheres, poured and turned, read from a "
             f"data file), contacts at the start 1-1 {counts['11']:.0f}, 1-2 {counts['12']:.0f}, "
             f"2-2 {counts['22']:.0f} ({100 * share:.0f} % with all four modes); {args.steps} steps of the "
             f"rotating drum, {args.repeats} repeats alternated, one process",
             "", "| variant | pair ns per particle-step (median) | spread (min-max) | ratio to blocks per pair "
             "(median of the rounds' ratios) | walls and fixes ns per particle-step |", "|---|---|---|---|---|"]
    for name in names:
        lines.append(f"| {name} | {med[name]:.1f} | {min(pair[name]):.1f}-{max(pair[name]):.1f} | "
                     f"{ratio[name]:.3f} | {statistics.median(walls[name]):.1f} |")
    lines += ["", f"Fraction-weighted mean of the two kernels (normal tangential + {share:.2f} x the difference "
                  f"to all four modes): {expected:.1f} ns (medians); measured with blocks per pair {mixed:.1f} ns; "
                  f"per round the mixture lies {100 * excess:+.1f} % from its expectation (median of the rounds).",
              f"Walls and fixes without candidate lists over with them: {wall_ratio:.2f} (median of the rounds)."]
    report(lines, args.out, f"python bench/mixture.py --steps {args.steps} --repeats {args.repeats}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
