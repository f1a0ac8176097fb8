#!/usr/bin/env python3
"""Cost of the contact kernel: ns per particle-step of pair_style luding (each
subset of its modes, its OpenMP variant), of LAMMPS' granular styles and of
LIGGGHTS' luding and hooke/hysteresis models on one dense, contact-rich state,
measured side by side in one run.

    python bench/bench_contact.py [--steps 2000] [--repeats 3] [--only NAME ...] [--baseline DIR] [--out FILE]
    python bench/bench_contact.py --ladder [--csv FILE]   the model ladder's rungs, ratios to its full model

The state: 1728 spheres on a jittered 12^3 lattice, 6% wider than its spacing
(nu = 0.62), relaxed under background damping until about 5.5 contacts per
particle remain.  Every variant then reads the same data file (LIGGGHTS: the
same positions, radii and velocities through inputs/liggghts/write_data.py, its
coefficients from the same mapping as the peer decks) and runs the same steps; the runs are alternated and repeated, and the table gives the median and
the spread (min-max) of the loop time per particle-step and its ratio to the
full Luding model (--ladder: the rungs of the model ladder, results/ladder/, each with the scene's
background damping, against their full model).  --baseline DIR adds the full model with the plugin built in DIR (another
commit's build, e.g. the last landed one) as one more variant, alternated with the rest: a change's
cost on the same state, side by side.  This is a benchmark, not a test: nothing asserts on time.
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from luding_analysis.io import machine
from luding_analysis.jobs.launch import run_deck

ROOT = Path(__file__).resolve().parents[1]

TABLE2 = {
    "normal": "normal 20 100 100 0.05 2e-4",
    "tangential": "tangential 20 5e-5 1 1",
    "rolling": "rolling 20 5e-5 0.1 0.1",
    "twisting": "twisting 20 5e-5 0.1 0.1",
}
LUDING_FULL = " ".join(TABLE2.values())

# name -> (pair_style, pair_coeff, extra command-line arguments, MPI ranks)
VARIANTS = {
    "luding full": ("luding", LUDING_FULL, [], 1),
    "luding full, spring_update before": ("luding spring_update before", LUDING_FULL, [], 1),
    "luding normal": ("luding", TABLE2["normal"], [], 1),
    "luding normal+sliding": ("luding", f"{TABLE2['normal']} {TABLE2['tangential']}", [], 1),
    "luding normal+sliding+rolling": (
        "luding", f"{TABLE2['normal']} {TABLE2['tangential']} {TABLE2['rolling']}", [], 1),
    "luding/omp full, 1 thread": ("luding", LUDING_FULL, ["-sf", "omp", "-pk", "omp", "1"], 1),
    "luding/omp full, 2 threads": ("luding", LUDING_FULL, ["-sf", "omp", "-pk", "omp", "2"], 1),
    "luding full, 2 MPI ranks": ("luding", LUDING_FULL, [], 2),
    "granular hooke+linear_history+sds+sds": (
        "granular",
        "hooke 100 2e-4 tangential linear_history 20 0.25 1 rolling sds 20 5e-5 0.1 "
        "twisting sds 20 5e-5 0.1 damping velocity", [], 1),
    "granular hooke+linear_history": (
        "granular", "hooke 100 2e-4 tangential linear_history 20 0.25 1 damping velocity", [], 1),
    "granular hooke+linear_history+sds+sds, 2 MPI ranks": (
        "granular",
        "hooke 100 2e-4 tangential linear_history 20 0.25 1 rolling sds 20 5e-5 0.1 "
        "twisting sds 20 5e-5 0.1 damping velocity", [], 2),
    # legacy style: kn kt gamma_n gamma_t (per unit mass) mu dampflag; sliding only
    "gran/hooke/history (sliding only)": ("gran/hooke/history", "", ["__legacy__"], 1),
    # LIGGGHTS 3.8 (Debian), the decks of inputs/liggghts/ (skipped when liggghts is missing)
    "LIGGGHTS luding, torsion off": ("liggghts", "luding off", [], 1),
    "LIGGGHTS luding, torsion on": ("liggghts", "luding on", [], 1),
    "LIGGGHTS hooke/hysteresis": ("liggghts", "hysteresis off", [], 1),
}
LEGACY = "pair_style gran/hooke/history 100 20 200 50 1 1\npair_coeff * *"

# the model ladder's rungs (results/ladder/, issue 26) as a user would leave each piece out: a block
# dropped (not kept at mu = 1e-12, as the ladder's runs keep it to start from the paired gas), k_c = 0,
# k_1 = k_2, the rotational background damping left out, LAMMPS granular; all with the scene's spring
# order (before) and background damping (viscous and viscous/sphere, Table 2's gamma_b, gamma_br)
LADDER_DAMPING = "variable a2 atom radius*radius\nfix dampr all viscous/sphere 1e-5 scale v_a2"
_N, _T, _R, _O = TABLE2["normal"], TABLE2["tangential"], TABLE2["rolling"], TABLE2["twisting"]
_BEFORE = "luding spring_update before"
LADDER = {
    "ladder: full model": (_BEFORE, LUDING_FULL, LADDER_DAMPING),
    "ladder: torsion off": (_BEFORE, f"{_N} {_T} {_R}", LADDER_DAMPING),
    "ladder: rolling off": (_BEFORE, f"{_N} {_T} {_O}", LADDER_DAMPING),
    "ladder: rolling and torsion off": (_BEFORE, f"{_N} {_T}", LADDER_DAMPING),
    "ladder: rolling off and no rotational background damping": (_BEFORE, f"{_N} {_T} {_O}", ""),
    "ladder: sliding only": (_BEFORE, f"normal 100 100 0 0.05 2e-4 {_T}", LADDER_DAMPING),
    "ladder: no plasticity": (_BEFORE, f"normal 100 100 100 0.05 2e-4 {_T} {_R} {_O}", LADDER_DAMPING),
    "ladder: no adhesion": (_BEFORE, f"normal 20 100 0 0.05 2e-4 {_T} {_R} {_O}", LADDER_DAMPING),
    "ladder: no rotational background damping": (_BEFORE, LUDING_FULL, ""),
    "ladder: LAMMPS granular (the peer)": (
        "granular", "hooke 100 2e-4 tangential linear_history 20 0.25 1 rolling sds 20 5e-5 0.1 "
        "twisting sds 20 5e-5 0.1 damping velocity", LADDER_DAMPING),
}
EXTRA_COMMANDS = {name: extra for name, (_, _, extra) in LADDER.items()}
VARIANTS.update({name: (style, coeff, [], 1) for name, (style, coeff, _) in LADDER.items()})

PREPARE = """
units        lj
atom_style   sphere
atom_modify  map array
comm_modify  vel yes
boundary     p p p
lattice      sc 1e9           # lj units: spacing (1/1e9)^(1/3) = 1e-3
region       box block 0 12 0 12 0 12
create_box   1 box
create_atoms 1 box
displace_atoms all random 5e-5 5e-5 5e-5 7919
set          type 1 diameter 1.06e-3
set          type 1 density 2000
velocity     all create 1e-9 4928459 dist gaussian
neighbor     1e-4 bin
neigh_modify delay 0 every 1 check yes
pair_style   luding
pair_coeff   * * {coeff}
fix          integrate all nve/sphere
fix          damp all viscous 2e-5
timestep     2e-6
run          3000
compute      contacts all contact/atom
compute      ncontact all reduce sum c_contacts
variable     contacts_per_particle equal c_ncontact/atoms
thermo_style custom step press v_contacts_per_particle
thermo_modify norm no
run          0
write_data   {data} pair ij
write_dump   all custom {dump} id type x y z radius vx vy vz modify format float %.17g
"""

# LIGGGHTS on the same state: Table 2 with the mapping of inputs/liggghts/ at a = 5.3e-4
LIGGGHTS_RUN = """
units           lj
atom_style      sphere
atom_modify     map array
boundary        p p p
newton          off
communicate     single vel yes
read_data       {data}
neighbor        1e-4 bin
neigh_modify    delay 0 every 1 check yes
timestep        2e-6
variable rho    equal 2000
variable k1     equal 20
variable phif   equal 0.05
variable gn     equal 2e-4
variable gt     equal 5e-5
variable grr    equal 5e-5
variable kt2k1  equal 1
variable kr2k1  equal 4
variable torsion index {torsion}
variable cur_k1 equal 20
variable cur_kn2k1 equal 5
variable cur_kn2kc equal 5
variable cur_mu  equal 1
variable cur_rmu equal 0.2
variable amid   equal 5.3e-4
include         {root}/inputs/liggghts/damping.in
include         {root}/inputs/liggghts/props_{model}.in
include         {root}/inputs/liggghts/pair_{model}.in
pair_coeff      * *
fix             integr all nve/sphere
fix             damp all viscous 2e-5
thermo          {steps}
run             {steps}
"""

RUN = """
units        lj
atom_style   sphere
atom_modify  map array
comm_modify  vel yes
boundary     p p p
read_data    {data}
neighbor     1e-4 bin
neigh_modify delay 0 every 1 check yes
{pair}
fix          integrate all nve/sphere
fix          damp all viscous 2e-5
timestep     2e-6
thermo       {steps}
run          {steps}
"""


def lmp(script: str, workdir: Path, ranks: int = 1, extra: list[str] | None = None):
    """Run a LAMMPS deck; its output and its log (loop time, timing breakdown) as the analysis reads them."""
    return run_deck(script, workdir, ranks=ranks, extra=extra or [])


def liggghts(script: str, workdir: Path):
    return run_deck(script, workdir, program="liggghts")


def prepare(workdir: Path) -> tuple[Path, str]:
    data = workdir / "dense.data"
    dump = workdir / "dense.dump"
    _, log = lmp(PREPARE.format(coeff=LUDING_FULL, data=data, dump=dump), workdir)
    if shutil.which("liggghts"):
        subprocess.run([sys.executable, str(ROOT / "inputs" / "liggghts" / "write_data.py"),
                        str(workdir / "dense_liggghts.data"), "--from-dump", str(dump)],
                       check=True, capture_output=True)
    last = log.runs[-1]   # the run 0 after relaxing: pressure and contacts of the state
    return data, f"pressure {last['Press'][-1]:.4g}, {last['v_contacts_per_particle'][-1]:.2f} contacts per particle"


def pair_commands(name: str) -> tuple[str, list[str], int]:
    style, coeff, extra, ranks = VARIANTS[name]
    if extra == ["__legacy__"]:
        return LEGACY, [], ranks
    pair = f"pair_style {style}\npair_coeff * * {coeff}"
    if EXTRA_COMMANDS.get(name):
        pair += "\n" + EXTRA_COMMANDS[name]
    return pair, extra, ranks


BASELINE = "luding full, baseline plugin"


def time_variant(name: str, data: Path, steps: int, workdir: Path, natoms: int, baseline: Path | None = None) -> float:
    if name == BASELINE:
        # the same deck with LAMMPS_PLUGIN_PATH pointing at the other build
        saved = os.environ["LAMMPS_PLUGIN_PATH"]
        os.environ["LAMMPS_PLUGIN_PATH"] = str(baseline)
        try:
            return time_variant("luding full", data, steps, workdir, natoms)
        finally:
            os.environ["LAMMPS_PLUGIN_PATH"] = saved
    style, coeff, _, _ = VARIANTS[name]
    if style == "liggghts":
        model, torsion = coeff.split()
        _, log = liggghts(LIGGGHTS_RUN.format(data=workdir / "dense_liggghts.data", root=ROOT, model=model,
                                              torsion=torsion, steps=steps), workdir)
    else:
        pair, extra, ranks = pair_commands(name)
        _, log = lmp(RUN.format(data=data, pair=pair, steps=steps), workdir, ranks, extra)
    return log.loop_seconds / (natoms * steps) * 1e9


def report(lines: list[str], out: Path | None, command: str) -> None:
    """Print a benchmark's table; with out, also write it there under the command that made it."""
    table = "\n".join(lines)
    print(table)
    if out:
        out.write_text(f"Command: {command}\n\n{table}\n")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=2000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--only", nargs="*", help="variant names to run (default: all)")
    parser.add_argument("--baseline", type=Path, help="a folder with another build of ludingplugin.so")
    parser.add_argument("--out", type=Path, help="also write the table (Markdown) here")
    parser.add_argument("--ladder", action="store_true",
                        help="the model ladder's rungs (ratios to 'ladder: full model')")
    parser.add_argument("--csv", type=Path, help="also write the numbers (one row per variant) here")
    parser.add_argument("--reference", default="luding full",
                        help="the variant the ratios are taken to (default: luding full; the ladder's: "
                             "'ladder: full model')")
    args = parser.parse_args()
    if args.ladder:
        names = list(args.only or LADDER)
        args.reference = "ladder: full model" if args.reference == "luding full" else args.reference
    else:
        names = list(args.only or (n for n in VARIANTS if n not in LADDER))
    if args.baseline:
        if not (args.baseline / "ludingplugin.so").is_file():
            parser.error(f"--baseline {args.baseline}: no ludingplugin.so there")
        names.append(BASELINE)
    if not shutil.which("liggghts"):
        skipped = [n for n in names if VARIANTS[n][0] == "liggghts"]
        names = [n for n in names if n not in skipped]
        if skipped:
            print(f"bench_contact: liggghts not found, skipping {', '.join(skipped)}", file=sys.stderr)
    if args.reference not in VARIANTS:
        parser.error(f"--reference {args.reference!r}: no such variant")
    if args.reference not in names:
        names.insert(0, args.reference)

    with tempfile.TemporaryDirectory() as tmp:
        workdir = Path(tmp)
        data, state = prepare(workdir)
        natoms = 1728
        samples: dict[str, list[float]] = {n: [] for n in names}
        for _ in range(args.repeats):  # alternate: every variant once per round
            for name in names:
                samples[name].append(time_variant(name, data, args.steps, workdir, natoms, args.baseline))

    ref = args.reference
    reference = statistics.median(samples[ref])
    lines = [f"Machine: {machine.describe()}",
             f"State: 1728 spheres, nu = 0.62, {state}; {args.steps} steps, "
             f"{args.repeats} alternated repeats; loop time per particle-step",
             "", f"| variant | ns per particle-step (median) | spread (min-max) | ratio to {ref} | "
             "ratio, median of the rounds' |", "|---|---|---|---|---|"]
    rows = []
    for name in names:
        s = samples[name]
        med = statistics.median(s)
        # paired by round: the runs of one round had the machine in the same state
        paired = statistics.median(a / b for a, b in zip(s, samples[ref]))
        lines.append(f"| {name} | {med:.1f} | {min(s):.1f}-{max(s):.1f} | {med / reference:.2f} | {paired:.3f} |")
        rows.append((name, med, min(s), max(s), med / reference, paired))
    command = f"python bench/bench_contact.py --steps {args.steps} --repeats {args.repeats}"
    if args.only:
        command += " --only " + " ".join(f"'{n}'" for n in args.only)
    if args.ladder:
        command += " --ladder"
    if ref != ("ladder: full model" if args.ladder else "luding full"):
        command += f" --reference '{ref}'"
    if args.csv:
        import csv
        with open(args.csv, "w", newline="") as fh:
            w = csv.writer(fh, lineterminator="\n")
            w.writerow(["variant", "ns_median", "ns_min", "ns_max", "ratio", "ratio_paired", "reference"])
            w.writerows([n, f"{a:.4g}", f"{b:.4g}", f"{c:.4g}", f"{d:.4g}", f"{e:.4g}", ref] for n, a, b, c, d, e in rows)
    if args.baseline:
        command += f" --baseline {args.baseline}"
    report(lines, args.out, command)
    return 0


if __name__ == "__main__":
    sys.exit(main())
