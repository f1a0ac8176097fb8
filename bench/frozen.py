#!/usr/bin/env python3
"""Cost per neighbour and per contact: the pair styles on frozen configurations, side by side.

    python bench/frozen.py [--spheres 8000] [--steps 1000] [--repeats 3] [--only NAME ...] [--out FILE]
                           [--baseline DIR]    # DIR/ludingplugin.so: another build's luding variants beside these

Every code reads the same states and none moves a particle (no integrator): fixed positions,
velocities and spins, so each sees the same contacts and the same neighbour list at every step
(one list build, no rebuild), and its Pair time is the contact kernel and the neighbour loop
alone.  The states: equal spheres (d = 1, density 1) placed at random with no two closer than
0.8 d (random sequential addition), at volume fractions 0.15, 0.3 and 0.45 (about 0.5 to 3
contacts per sphere), each with neighbour skins 0.05, 0.2 and 0.5 d (one to six neighbours per
contact); velocities Gaussian of unit variance, spins of variance 4; the spheres stored in the
order of unit bins (as LAMMPS' atom sort leaves them: with no reneighbouring it never sorts).  Two frictions: mu = 1e-3
(every contact slides once its spring has grown, in the 200 warm-up steps) and mu = 1e3 (none
does).  The coefficients are the hopper's (Table 2's ratios, k2 = 10^4 in gravity units).

For each variant t = a * neighbours + b * contacts (per step, Pair time) is fitted over the nine
states by least squares: a the cost of a neighbour that is not touching, b the extra cost of one
that is; ratios are per round (variants alternate within a round) and their median is printed.
A benchmark, not a test: nothing asserts on time.
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from luding_analysis.io import machine
from luding_analysis.io.datafile import write_spheres
from luding_analysis.jobs.launch import run_deck

FRACTIONS = (0.15, 0.3, 0.45)
SKINS = (0.05, 0.2, 0.5)
FRICTIONS = {"slipping": 1e-3, "sticking": 1e3}
MIN_GAP = 0.8          # random sequential addition: no two centres closer than this
WARMUP = 200
DT = 1e-4

# the hopper's coefficients (inputs/hopper/in.hopper): k1 = 0.2 k2, phi_f = 0.05, gamma_t = gamma_n / 4
NORMAL = "normal 2000 10000 0 0.05 1.4"
SLIDING = "tangential 2000 0.35 {mu} {mu}"
ROLLING = "rolling 2000 0.35 0.1 0.1"
TWISTING = "twisting 2000 0.35 0.1 0.1"
GRANULAR = "hooke 10000 1.4 tangential linear_history 2000 0.25 {mu}"
GRANULAR_ROT = " rolling sds 2000 0.35 0.1 twisting sds 2000 0.35 0.1"

# name -> (program, pair commands with {mu})
VARIANTS = {
    "luding normal": ("lmp", f"pair_style luding\npair_coeff * * {NORMAL}"),
    "luding normal tangential": ("lmp", f"pair_style luding\npair_coeff * * {NORMAL} {SLIDING}"),
    "luding normal tangential rolling": ("lmp", f"pair_style luding\npair_coeff * * {NORMAL} {SLIDING} {ROLLING}"),
    "luding full (four modes)": ("lmp", f"pair_style luding\npair_coeff * * {NORMAL} {SLIDING} {ROLLING} {TWISTING}"),
    "granular hooke + linear_history": ("lmp", f"pair_style granular\npair_coeff * * {GRANULAR} damping velocity"),
    "granular hooke + linear_history + sds + sds": (
        "lmp", f"pair_style granular\npair_coeff * * {GRANULAR}{GRANULAR_ROT} damping velocity"),
    # LIGGGHTS 3.8 (Debian): its luding model with tan_luding (the hopper's peer coefficients,
    # inputs/hopper/in.hopper_liggghts) and its linear spring-dashpot with absolute damping
    "LIGGGHTS luding tan_luding": ("liggghts", """
fix m1  all property/global LoadingStiffness peratomtypepair 1 2000
fix m2  all property/global UnloadingStiffness peratomtypepair 1 5
fix m3  all property/global coefficientAdhesionStiffness peratomtypepair 1 0
fix m4  all property/global coefficientPlasticityDepth peratomtypepair 1 0.05
fix m5  all property/global pullOffForce peratomtypepair 1 0
fix m6  all property/global coefficientRestitution peratomtypepair 1 0.908
fix m7  all property/global coefficientFriction peratomtypepair 1 {mu}
fix m8  all property/global FluidViscosity peratomtypepair 1 1
fix m9  all property/global FrictionViscosity peratomtypepair 1 0.25
fix m10 all property/global coeffFrictionStiffness peratomtypepair 1 1
pair_style gran model luding tangential tan_luding
pair_coeff * *"""),
    "LIGGGHTS hooke/stiffness + history": ("liggghts", """
fix m1 all property/global kn peratomtypepair 1 10000
fix m2 all property/global kt peratomtypepair 1 2000
fix m3 all property/global gamman_abs peratomtypepair 1 1.4
fix m4 all property/global gammat_abs peratomtypepair 1 0.35
fix m5 all property/global coefficientFriction peratomtypepair 1 {mu}
pair_style gran model hooke/stiffness tangential history absolute_damping on
pair_coeff * *"""),
}

DECK = """
units        lj
atom_style   sphere
atom_modify  map array
boundary     p p p
{comm}
read_data    {data}
neighbor     {skin} bin
neigh_modify delay 0 every 1 check yes
{pair}
timestep     {dt}
thermo       {steps}
run          {warmup}
run          {steps}
"""
COMM = {"lmp": "comm_modify  vel yes", "liggghts": "newton off\ncommunicate single vel yes"}


@dataclass
class State:
    fraction: float
    data: Path
    spheres: int
    contacts: int        # pairs closer than a diameter


def random_packing(n: int, fraction: float, rng: np.random.Generator) -> tuple[np.ndarray, float]:
    """n centres in a periodic cube, none closer than MIN_GAP (random sequential addition on a cell grid)."""
    side = (n * np.pi / 6 / fraction) ** (1 / 3)
    cells = max(3, int(side // MIN_GAP))
    width = side / cells
    grid: dict[tuple[int, int, int], list[int]] = {}
    points: list[np.ndarray] = []
    while len(points) < n:
        p = rng.random(3) * side
        c = tuple(int(v) % cells for v in p // width)
        near = (grid.get(((c[0] + i) % cells, (c[1] + j) % cells, (c[2] + k) % cells), ())
                for i in (-1, 0, 1) for j in (-1, 0, 1) for k in (-1, 0, 1))
        ok = True
        for members in near:
            for m in members:
                d = p - points[m]
                d -= side * np.round(d / side)
                if d @ d < MIN_GAP ** 2:
                    ok = False
                    break
            if not ok:
                break
        if ok:
            grid.setdefault(c, []).append(len(points))
            points.append(p)
    return np.array(points), side


def make_state(workdir: Path, n: int, fraction: float, seed: int) -> State:
    rng = np.random.default_rng(seed)
    x, side = random_packing(n, fraction, rng)
    # in memory as LAMMPS sorts atoms (by spatial bin, x fastest): without a reneighbouring it
    # never sorts them, and spheres in insertion order would make every neighbour a cache miss
    bins = np.minimum((x // 1.0).astype(int), int(side // 1.0) - 1)
    x = x[np.lexsort((bins[:, 0], bins[:, 1], bins[:, 2]))]
    v = rng.normal(0.0, 1.0, (n, 3))
    w = rng.normal(0.0, 2.0, (n, 3))
    data = write_spheres(workdir / f"frozen_{fraction:g}.data", (0.0, side), np.ones(n), 1.0, x, v, w,
                         title=f"frozen random packing, nu = {fraction:g}, {n} spheres, seed {seed}")
    contacts = len(cKDTree(x, boxsize=side).query_pairs(1.0))
    return State(fraction, data, n, contacts)


@dataclass
class Sample:
    pair_ns: float       # Pair time per step, ns
    neighbours: float    # pairs in the (half) neighbour list


BASELINE = ", baseline plugin"


def time_variant(name: str, state: State, skin: float, mu: float, steps: int, workdir: Path,
                 baseline: Path | None = None) -> Sample:
    """One run; a name ending in BASELINE runs its luding variant with the plugin in `baseline`."""
    plugin = baseline if name.endswith(BASELINE) else None
    program, pair = VARIANTS[name.removesuffix(BASELINE)]
    deck = DECK.format(comm=COMM[program], data=state.data, skin=skin, pair=pair.format(mu=mu), dt=DT,
                       steps=steps, warmup=WARMUP)
    saved = os.environ.get("LAMMPS_PLUGIN_PATH", "")
    if plugin:
        os.environ["LAMMPS_PLUGIN_PATH"] = str(plugin)
    try:
        _, log = run_deck(deck, workdir, program=program)
    finally:
        os.environ["LAMMPS_PLUGIN_PATH"] = saved
    seconds, nsteps, _ = log.loops[-1]
    return Sample(seconds * log.timing["Pair"] / 100 / nsteps * 1e9, log.per_rank["Neighs"])


def fit(samples: list[tuple[float, float, float]]) -> tuple[float, float]:
    """t = a * neighbours + b * contacts by least squares over (t, neighbours, contacts)."""
    t, nb, ct = (np.array(c) for c in zip(*samples))
    (a, b), *_ = np.linalg.lstsq(np.column_stack([nb, ct]), t, rcond=None)
    return float(a), float(b)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--spheres", type=int, default=8000)
    parser.add_argument("--steps", type=int, default=1000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--only", nargs="*", help="variant names (default: all)")
    parser.add_argument("--out", type=Path, help="also write the tables (Markdown) here")
    parser.add_argument("--baseline", type=Path, help="a folder with another build of ludingplugin.so")
    args = parser.parse_args()
    names = list(args.only or VARIANTS)
    if args.baseline:
        if not (args.baseline / "ludingplugin.so").is_file():
            parser.error(f"--baseline {args.baseline}: no ludingplugin.so there")
        names += [n + BASELINE for n in names if n.startswith("luding")]
    if not shutil.which("liggghts"):
        names = [n for n in names if VARIANTS[n.removesuffix(BASELINE)][0] != "liggghts"]
        print("frozen: liggghts not found, its variants are left out", file=sys.stderr)
    unknown = [n for n in names if n.removesuffix(BASELINE) not in VARIANTS]
    if unknown:
        parser.error(f"--only {unknown[0]!r}: no such variant (known: {', '.join(VARIANTS)})")

    with tempfile.TemporaryDirectory() as tmp:
        workdir = Path(tmp)
        states = [make_state(workdir, args.spheres, f, 4711 + i) for i, f in enumerate(FRACTIONS)]
        # (friction, variant) -> per round the (t, neighbours, contacts) of every state and skin
        rounds: dict[tuple[str, str], list[list[tuple[float, float, float]]]] = {
            (f, n): [] for f in FRICTIONS for n in names}
        for _ in range(args.repeats):
            for friction, mu in FRICTIONS.items():
                for name in names:
                    rows = []
                    for state in states:
                        for skin in SKINS:
                            s = time_variant(name, state, skin, mu, args.steps, workdir, args.baseline)
                            rows.append((s.pair_ns, s.neighbours, float(state.contacts)))
                    rounds[(friction, name)].append(rows)

    lines = [f"Machine: {machine.describe()}",
             f"States: {args.spheres} equal spheres at random (no two closer than {MIN_GAP} d), nu = "
             + ", ".join(f"{s.fraction:g} ({2 * s.contacts / s.spheres:.2f} contacts per sphere)" for s in states)
             + f"; skins {', '.join(f'{k:g}' for k in SKINS)} d; {WARMUP} warm-up steps, then {args.steps} timed; "
             f"{args.repeats} rounds, variants alternated; Pair time. a: ns per neighbour-list pair, b: ns more per "
             "touching pair (least squares over the 9 states per round; median of the rounds, spread min-max)."]
    ref_name = "granular hooke + linear_history"
    for friction, mu in FRICTIONS.items():
        fits = {n: [fit(r) for r in rounds[(friction, n)]] for n in names}
        lines += ["", f"## mu = {mu:g} ({friction}: "
                  + ("every contact slides)" if friction == "slipping" else "no contact slides)"), "",
                  "| variant | a (ns per neighbour) | b (ns per contact) | ns per sphere-step at nu 0.3, skin 0.2 | "
                  f"ratio to {ref_name} at nu 0.15 / 0.3 / 0.45, skin 0.2 (median of rounds) |",
                  "|---|---|---|---|---|"]
        mid = [i for i, (f, k) in enumerate((f, k) for f in FRACTIONS for k in SKINS) if k == 0.2]
        for name in names:
            a = [x for x, _ in fits[name]]
            b = [y for _, y in fits[name]]
            t_mid = [r[mid[1]][0] / args.spheres for r in rounds[(friction, name)]]
            ratio = ""
            if ref_name in names:
                ratio = " / ".join(
                    f"{statistics.median(r[i][0] / q[i][0] for r, q in zip(rounds[(friction, name)], rounds[(friction, ref_name)])):.2f}"
                    for i in mid)
            lines.append(f"| {name} | {statistics.median(a):.2f} ({min(a):.2f}-{max(a):.2f}) | "
                         f"{statistics.median(b):.1f} ({min(b):.1f}-{max(b):.1f}) | {statistics.median(t_mid):.1f} | {ratio} |")
    lines += ["", "Neighbour-list pairs per sphere (first variant, first round): "
              + "; ".join(f"nu {f:g}: " + ", ".join(f"{rounds[(next(iter(FRICTIONS)), names[0])][0][3 * i + j][1] / args.spheres:.2f}"
                                                    for j in range(len(SKINS))) for i, f in enumerate(FRACTIONS))]
    table = "\n".join(lines)
    print(table)
    if args.out:
        command = f"python bench/frozen.py --spheres {args.spheres} --steps {args.steps} --repeats {args.repeats}"
        if args.only:
            command += " --only " + " ".join(f"'{n}'" for n in args.only)
        if args.baseline:
            command += f" --baseline {args.baseline}"
        args.out.write_text(f"Command: {command}\n\n{table}\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
