#!/usr/bin/env python3
"""What region walls cost: fix wall/luding with its candidate lists, without them (every particle
asked at every step), and LAMMPS' fix wall/gran/region (granular hooke + linear_history, the same
stiffness, damping and friction) on the same particles, the pair style the same in every variant;
and the hopper's whole step in Luding's law against LAMMPS' granular one and LIGGGHTS' luding model,
each on the silo its own law filled.

    python bench/walls.py [--steps 2000] [--repeats 3] [--scenes drum die hopper] [--out FILE]

Scenes: the rotating drum of inputs/drum (2 x 2000 spheres poured and turned, read from a data
file; three rotating region walls, few particles near them), a dense die (a monolayer of 40 x 40
spheres of Table 2 pressed onto a plane region by a tenth of their radius and held there, no
integrator: every particle touches the wall at every step; ten times --steps, as it is small), and the hopper of
inputs/hopper (a silo of about 11 000 spheres, filled by each law itself, discharging through
D = 8, timed in the steady flow after 10 time units; a side wall and a floor with an orifice).  The walls' cost is each variant's Modify time less that of the same run
without walls (nve/sphere and gravity only), per particle-step; variants alternate within each
round and ratios are taken per round (the VM's speed drifts).  One process, except the hopper
(2 MPI ranks, as its study runs).  A benchmark, not a test: nothing asserts on time.
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import subprocess
import tempfile
from pathlib import Path

from bench_contact import report  # beside this script
from luding_analysis.io import machine
from luding_analysis.jobs.launch import child_env, run_deck
from luding_analysis.io.logs import read_log
from luding_analysis.studies.hopper import STEADY_AFTER, write_floor_mesh

ROOT = Path(__file__).resolve().parents[1]

# the drum's walls: each type with its own blocks (pair), or the pieces LAMMPS' hooke +
# linear_history has (elastic normal spring, dashpot, sliding friction)
DRUM_ELASTIC = "normal 10000 10000 0 0.05 10 tangential 2857 3 0.5 0.5"
DRUM_GRANULAR = "granular hooke 10000 10 tangential linear_history 2857 0.3 0.5 damping velocity"
DRUM_WALLS = {
    "wall/luding pair, candidate lists": "wall/luding pair region {r}",
    "wall/luding pair, every particle": "wall/luding pair region {r} candidates no",
    "wall/luding normal tangential, candidate lists": f"wall/luding {DRUM_ELASTIC} region {{r}}",
    "wall/gran/region hooke + linear_history": f"wall/gran/region {DRUM_GRANULAR} region {{r}}",
    "no walls": None,
}
DRUM = """
units        lj
atom_style   sphere
comm_modify  vel yes
boundary     p p f
read_data    {data}
pair_style   luding spring_update before
pair_coeff   1 1 normal 10000 10000 0 0.05 10 tangential 2857 3 0.5 0.5
pair_coeff   1 2 normal 10000 10000 0 0.05 10 tangential 2857 3 0.5 0.5
pair_coeff   2 2 normal 5000 10000 5000 0.05 10 tangential 2857 3 0.5 0.5 rolling 1000 0.5 0.1 0.1 twisting 1000 0.5 0.1 0.1
neighbor     0.2 bin
neigh_modify delay 0 every 1 check yes
variable     theta equal 2*PI*time/20.0
region       curved_wall cylinder z 15 15 15 0 20 side in rotate v_theta 15 15 0 0 0 1
region       bottom_wall plane 15 15 0 0 0 1 side in rotate v_theta 15 15 0 0 0 1
region       top_wall plane 15 15 20 0 0 -1 side in rotate v_theta 15 15 0 0 0 1
fix          1 all nve/sphere
fix          grav all gravity 10 vector 0 -1 0
{walls}
timestep     0.0005
thermo       {steps}
thermo_modify lost ignore
run          {steps}
"""

DIE_WALLS = {
    "wall/luding, candidate lists": "wall/luding normal 20 100 100 0.05 2e-4 tangential 20 5e-5 1 1 region floor",
    "wall/luding, every particle": "wall/luding normal 20 100 100 0.05 2e-4 tangential 20 5e-5 1 1 region floor candidates no",
    "wall/gran/region hooke + linear_history": "wall/gran/region granular hooke 100 2e-4 tangential linear_history 20 0.25 1 damping velocity region floor",
    "no walls": None,
}
A = 5e-4
DIE_STEPS_PER_STEP = 10     # the die's 1600 spheres take 0.15 s for 2000 steps: too short to time
DIE = """
units        lj
atom_style   sphere
comm_modify  vel yes
boundary     p p f
lattice      sc {rho}
region       box block 0 {side} 0 {side} -0.5 0.5
create_box   1 box
create_atoms 1 box
change_box   all z final -0.001 0.002 units box
set          type 1 z {z} diameter {d} density 2000
velocity     all create 1e-8 4711 dist gaussian
region       floor plane 0 0 0 0 0 1 side in units box
pair_style   luding spring_update before
pair_coeff   * * normal 20 100 100 0.05 2e-4 tangential 20 5e-5 1 1
neighbor     2e-4 bin
neigh_modify delay 0 every 1 check yes
{walls}
timestep     8e-6
thermo       {steps}
run          {steps}
"""

# name -> (program, the law that filled its silo, extra knobs)
HOPPER = {
    "luding (pair and walls), candidate lists": ("lmp", "luding", []),
    "luding, walls without candidate lists": ("lmp", "luding", ["-var", "candidates", "no"]),
    "LAMMPS granular hooke + linear_history, wall/gran/region": ("lmp", "granular", []),
    "LIGGGHTS 3.8 luding tan_luding, primitive and mesh walls": ("liggghts", "liggghts", []),
}
HOPPER_D = 8
SCENES = ("drum", "die", "hopper")
HOPPER_SKIP = STEADY_AFTER      # time units of discharge before the timed steps: the steady flow


def drum_data(workdir: Path) -> Path:
    subprocess.run(["mpirun", "-np", "2", "lmp", "-in", str(ROOT / "inputs/drum/in.drum"), "-var", "save", "1",
                    "-var", "out", str(workdir), "-log", str(workdir / "log.drum"), "-nocite"],
                   cwd=workdir, capture_output=True, text=True, env=child_env(), check=True)
    return workdir / "data.drum"


def hopper_fill(workdir: Path, model: str) -> Path:
    """The silo filled by one law (in.hopper's fill stage, -var model)."""
    out = workdir / f"fill_{model}"
    out.mkdir()
    subprocess.run(["mpirun", "-np", "2", "lmp", "-in", str(ROOT / "inputs/hopper/in.hopper"), "-var", "stage", "fill",
                    "-var", "model", model, "-var", "out", str(out), "-log", str(out / "log.fill"), "-nocite"],
                   cwd=workdir, capture_output=True, text=True, env=child_env(), check=True)
    return out / "restart.filled"


def in_order(variants: dict, round_: int) -> list:
    """The variants in their order, and backwards in every other round: a variant's place in the
    round (the one after a cold start, say) is then not part of its time."""
    items = list(variants.items())
    return items if round_ % 2 == 0 else items[::-1]


def fix_lines(template: str | None, regions: tuple[str, ...]) -> str:
    if template is None:
        return ""
    return "\n".join(f"fix w{i} all {template.format(r=r)}" for i, r in enumerate(regions))


def timed(script: str, workdir: Path, steps: int) -> tuple[float, float, float]:
    """ns per particle-step: the loop, its Pair part, its Modify part."""
    _, log = run_deck(script, workdir)
    per = log.loop_seconds / (log.atoms * steps) * 1e9
    return per, per * log.timing["Pair"] / 100, per * log.timing["Modify"] / 100


def hopper_timed(variant: tuple[str, str, list[str]], fills: dict[str, Path], workdir: Path,
                 steps: int) -> tuple[float, float, float, float]:
    """ns per particle-step of the discharge's steady window (the run after HOPPER_SKIP time units):
    the loop, Pair, the walls and fixes (LAMMPS' Modify; LIGGGHTS reports them in Other), and
    the neighbour-list pairs per particle."""
    program, law, extra = variant
    log = workdir / "log.hopper"
    knobs = ["-var", "D", str(HOPPER_D), "-var", "tskip", f"{HOPPER_SKIP:g}", "-var", "tflow", f"{steps * 1e-3:g}"]
    if program == "liggghts":     # it fills its own silo in the same run (in.hopper_liggghts)
        stl = workdir / "plate.stl"
        write_floor_mesh(stl, HOPPER_D)
        cmd = ["mpirun", "-np", "2", "liggghts", "-in", str(ROOT / "inputs/hopper/in.hopper_liggghts"),
               "-var", "stl", str(stl), "-log", str(log)]
    else:
        cmd = ["mpirun", "-np", "2", "lmp", "-in", str(ROOT / "inputs/hopper/in.hopper"), "-var", "stage", "flow",
               "-var", "model", law, "-var", "start", str(fills[law]), "-log", str(log), "-screen", "none", "-nocite"]
    subprocess.run(cmd + knobs + extra, cwd=workdir, capture_output=True, text=True, env=child_env(), check=True)
    th = read_log(log)
    seconds, nsteps, atoms = th.loops[-1]      # the timed run
    per = seconds / (atoms * nsteps) * 1e9
    walls = th.timing.get("Modify", th.timing.get("Other", float("nan")))
    return per, per * th.timing["Pair"] / 100, per * walls / 100, th.per_rank["Neighs"] * 2 / atoms


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=2000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--out", type=Path, help="also write the table (Markdown) here")
    parser.add_argument("--scenes", nargs="*", choices=SCENES, default=list(SCENES),
                        help="which scenes (default: all)")
    args = parser.parse_args()
    drum = {n: [] for n in DRUM_WALLS}
    die = {n: [] for n in DIE_WALLS}
    hop = {n: [] for n in HOPPER}
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        data = drum_data(work) if "drum" in args.scenes else None
        fills = {law: hopper_fill(work, law) for law in ("luding", "granular")} if "hopper" in args.scenes else {}
        die_steps = DIE_STEPS_PER_STEP * args.steps
        for round_ in range(args.repeats):
            for name, template in in_order(DRUM_WALLS, round_) if "drum" in args.scenes else ():
                walls = fix_lines(template, ("curved_wall", "bottom_wall", "top_wall"))
                drum[name].append(timed(DRUM.format(data=data, walls=walls, steps=args.steps), work, args.steps))
            for name, template in in_order(DIE_WALLS, round_) if "die" in args.scenes else ():
                die[name].append(timed(DIE.format(rho=1 / (2.002 * A) ** 3, side=40, z=0.9 * A, d=2 * A, steps=die_steps,
                                                  walls=fix_lines(template, ("floor",))), work, die_steps))
            for name, variant in HOPPER.items() if "hopper" in args.scenes else ():
                if variant[0] == "liggghts" and not shutil.which("liggghts"):
                    continue
                hop[name].append(hopper_timed(variant, fills, work, args.steps))

    def wall_rows(runs: dict[str, list], reference: str) -> list[str]:
        bare = runs["no walls"]
        walls = {n: [r[2] - b[2] for r, b in zip(v, bare)] for n, v in runs.items() if n != "no walls"}
        rows = []
        for n, w in walls.items():
            ratio = statistics.median(a / b for a, b in zip(w, walls[reference]))
            rows.append(f"| {n} | {statistics.median(w):.1f} | {min(w):.1f}-{max(w):.1f} | {ratio:.3f} | "
                        f"{statistics.median(r[1] for r in runs[n]):.1f} |")
        return rows

    head = ("| walls | walls ns per particle-step (Modify less the run without walls; median) | spread | "
            "ratio to {ref} (median of the rounds) | pair ns per particle-step |")
    ref_drum, ref_die = "wall/gran/region hooke + linear_history", "wall/gran/region hooke + linear_history"
    lines = [f"Machine: {machine.describe()}",
             f"{args.steps} steps per run ({DIE_STEPS_PER_STEP * args.steps} in the die), {args.repeats} rounds of "
             "alternated variants, in reverse order every other round."]
    if "drum" in args.scenes:
        lines += ["", "## The drum (inputs/drum: 4000 spheres, three rotating region walls; one process)", "",
                  head.format(ref=ref_drum), "|---|---|---|---|---|", *wall_rows(drum, ref_drum)]
    if "die" in args.scenes:
        lines += ["", "## A dense die (40 x 40 spheres of Table 2 held on a plane region, every one touching it; "
                  "one process)", "", head.format(ref=ref_die), "|---|---|---|---|---|", *wall_rows(die, ref_die)]
    if "hopper" in args.scenes:
        lines += ["", f"## The hopper (inputs/hopper, D = {HOPPER_D:g}; each law discharges the silo it filled, "
                  f"timed after {HOPPER_SKIP:g} time units of discharge; 2 MPI ranks)", "",
                  "| contact law | loop ns per particle-step (median) | spread | ratio to luding (median of the rounds) "
                  "| pair | walls and fixes (Modify; LIGGGHTS: Other) | neighbour pairs per particle |",
                  "|---|---|---|---|---|---|---|"]
    first = next(iter(HOPPER))
    for n, v in hop.items():
        if not v:
            continue
        ratio = statistics.median(a[0] / b[0] for a, b in zip(v, hop[first]))
        lines.append(f"| {n} | {statistics.median(r[0] for r in v):.1f} | {min(r[0] for r in v):.1f}-"
                     f"{max(r[0] for r in v):.1f} | {ratio:.3f} | {statistics.median(r[1] for r in v):.1f} | "
                     f"{statistics.median(r[2] for r in v):.1f} | {statistics.median(r[3] for r in v):.2f} |")
    scenes = "" if args.scenes == list(SCENES) else " --scenes " + " ".join(args.scenes)
    report(lines, args.out, f"python bench/walls.py --steps {args.steps} --repeats {args.repeats}{scenes}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
