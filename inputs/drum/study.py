#!/usr/bin/env python3
"""The drum study (inputs/drum/in.drum): the dynamic angle of repose of LAMMPS' rotating drum in
this plugin (the drum's mixture of plain and sticky grains; both types plain) and in LAMMPS'
pair_style granular hooke + linear_history with fix wall/gran/region (both types plain, the same
stiffness, damping and friction), three pour seeds each (five for the model ladder's: plain, granular
and both types rough with a piece left out each), and the cost per particle-step of each run.  Results in results/drum/ (each run's log.lammps.gz, provenance.json and angles.csv;
table.md, drum.png).

    python inputs/drum/study.py [PREFIX ...] [--list] [--table]

Each run pours for 10 time units, turns gravity, and rotates the drum one turn (20 time units),
dumping every 1000 steps into runs/drum/<run>/ (not kept: the surface angle of each frame is,
in angles.csv).  A run whose results/drum/<run>/ holds its files and knobs is current and skipped.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

from luding_analysis.physics.stats import seed_mean
from luding_analysis.studies.drum import drum_angles, read_angles, steady_mean, write_angles
from luding_analysis.presentation.figures import save
from luding_analysis.jobs import scene_study
from luding_analysis.jobs.launch import child_env
from luding_analysis.io.logs import read_log
from luding_analysis.io.meshes import closed_cylinder, write_stl
from luding_analysis.jobs.scene_study import data_from_restart, failure, is_kept, keep_run, lammps_command
from luding_analysis.presentation.tables import markdown

ROOT = Path(__file__).resolve().parents[2]
DECK = "inputs/drum/in.drum"
RUNS = ROOT / "runs" / "drum"
RESULTS = ROOT / "results" / "drum"
RANKS = 2
SEEDS = (1234, 2345, 3456)
SCENE = {"tpour": "20000", "trot": "40000", "dumpevery": "1000"}
METHODS = {
    "mixture": ({"grains": "mixture", "model": "luding"}, "pair_style luding, the drum's mixture (type 2 sticky and rough)"),
    "plain": ({"grains": "plain", "model": "luding"}, "pair_style luding, both types plain"),
    "gran": ({"grains": "plain", "model": "granular"}, "LAMMPS granular hooke + linear_history, both types plain"),
    "lig": ({"grains": "plain", "program": "liggghts"}, "LIGGGHTS 3.8.0 model luding, a turning mesh drum, both types plain"),
    # the model ladder's drum (issue 26; results/ladder/drum.md): a cohesionless rough powder (the
    # sticky law without adhesion) and rungs that each leave a piece out; plain is its sliding only,
    # gran its peer
    "rough": ({"grains": "rough", "model": "luding"}, "pair_style luding, both types rough (k1 = k2/2, rolling, torsion; no adhesion)"),
    "rough_notorsion": ({"grains": "rough", "model": "luding", "torsion": "off"}, "rough, torsion off"),
    "rough_norolling": ({"grains": "rough", "model": "luding", "rolling": "off"}, "rough, rolling off"),
    "rough_norollingtorsion": ({"grains": "rough", "model": "luding", "rolling": "off", "torsion": "off"},
                               "rough, rolling and torsion off"),
    "rough_elastic": ({"grains": "rough", "model": "luding", "k1": "10000"}, "rough, no plasticity (k1 = k2)"),
}
# the ladder's methods and the ones it shares with the study run five pour seeds
LADDER_SEEDS = SEEDS + (4567, 5678)
LADDER_METHODS = ("plain", "gran", "rough", "rough_notorsion", "rough_norolling", "rough_norollingtorsion",
                  "rough_elastic")
LIGGGHTS_DECK = "inputs/drum/in.drum_liggghts"
LIGGGHTS_SEEDS = (1234,)          # a LIGGGHTS rotation takes about 5x this plugin's
MESH_SEGMENTS = 96                # the drum's polygon: 0.008 from the circle, 3 % of the smallest radius


def catalogue() -> dict[str, dict[str, str]]:
    return {f"{m}_s{seed}": {**knobs, **SCENE, "seed": str(seed)} for m, (knobs, _) in METHODS.items()
            for seed in (LIGGGHTS_SEEDS if m == "lig" else LADDER_SEEDS if m in LADDER_METHODS else SEEDS)}


def is_current(run: str, knobs: dict[str, str]) -> bool:
    return is_kept(RESULTS / run, knobs, products=("angles.csv",))


def run_one(run: str, knobs: dict[str, str]) -> str:
    work = RUNS / run
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    if knobs.get("program") == "liggghts":
        cmd = liggghts_command(work, knobs)
    else:
        cmd = lammps_command(DECK, work, knobs, RANKS)
    log = work / "log.lammps"
    failed = failure(cmd, ROOT, log)
    if failed:
        return f"{run}: FAILED\n{failed}"
    dest = RESULTS / run
    dest.mkdir(parents=True, exist_ok=True)
    write_angles(dest / "angles.csv", drum_angles(work / "dump.rotation.lammpstrj"))
    keep_run(dest, log, root=ROOT, deck=LIGGGHTS_DECK if knobs.get("program") == "liggghts" else DECK, knobs=knobs,
             command=cmd, ranks=RANKS, version=read_log(log).version)
    return f"{run}: done"


def liggghts_command(work: Path, knobs: dict[str, str]) -> list[str]:
    """The drum poured by in.drum as the plain run of the same seed pours it (its state when the
    rotation starts, as a data file), the drum's mesh, and LIGGGHTS' command."""
    pour = work / "pour"
    pour.mkdir()
    lammps = {k: v for k, v in knobs.items() if k not in ("program", "trot", "dumpevery")}
    cmd = ["mpirun", "-np", str(RANKS), "lmp", "-in", DECK, "-var", "out", str(pour), "-var", "trot", "0",
           "-var", "save", "1", "-log", str(pour / "log.lammps"), "-screen", "none", "-nocite"]
    for k, v in lammps.items():
        cmd += ["-var", k, v]
    subprocess.run(cmd, cwd=ROOT, env=child_env(), check=True, capture_output=True)
    data_from_restart(pour / "restart.drum", work / "poured.data")
    write_stl(work / "drum.stl", closed_cylinder(15.0, 0.0, 20.0, (15.0, 15.0), MESH_SEGMENTS), "drum")
    # no '-screen none' (LIGGGHTS 3.8.0 crashes writing its model-whitelist warning there)
    return ["mpirun", "-np", str(RANKS), "liggghts", "-in", LIGGGHTS_DECK, "-log", str(work / "log.lammps"),
            "-var", "data", str(work / "poured.data"), "-var", "stl", str(work / "drum.stl"), "-var", "out", str(work),
            "-var", "trot", knobs["trot"]]


def method_of(run: str) -> str:
    """The method (a key of METHODS) of a run id <method>_s<seed>."""
    return run.rsplit("_s", 1)[0]


def read_run(run: str) -> dict:
    steps, angles = read_angles(RESULTS / run)
    mean, err = steady_mean(angles)
    # the rotation's loop: the longest (the pour has fewer steps, the report's run 0 none)
    seconds, steps_, atoms = max(read_log(RESULTS / run / "log.lammps.gz").loops, key=lambda loop: loop[1])
    return {"angles": angles, "steps": steps, "mean": mean, "err": err, "ns": seconds / (atoms * steps_) * 1e9}


def table() -> list[Path]:
    have = {r: read_run(r) for r, k in catalogue().items() if is_current(r, k)}
    rows, summary = [], []
    for m, (_, label) in METHODS.items():
        runs = {r: v for r, v in have.items() if method_of(r) == m}
        for r, v in runs.items():
            rows.append({"run": r, "method": label, "angle (°)": v["mean"], "± (frames)": v["err"],
                         "ns per particle-step": v["ns"]})
        if runs:
            angle, err = seed_mean([v["mean"] for v in runs.values()])
            summary.append({"method": label, "seeds": len(runs), "angle (°)": angle, "± (seeds)": err,
                            "ns per particle-step (median)": float(np.median([v["ns"] for v in runs.values()]))})
    paired = []
    for peer in ("gran", "lig"):
        for seed in LADDER_SEEDS:
            p, g = have.get(f"plain_s{seed}"), have.get(f"{peer}_s{seed}")
            if p and g:
                paired.append({"peer": METHODS[peer][1], "seed": seed, "peer − this plugin (°)": g["mean"] - p["mean"],
                               "±": float(np.hypot(p["err"], g["err"])), "cost ratio peer / this plugin": g["ns"] / p["ns"]})
    lines = ["# The rotating drum's dynamic angle of repose (inputs/drum/study.py; deck inputs/drum/in.drum)", "",
             "LAMMPS' drum (examples/granular/in.pour.drum) ported: 2 × 2000 spheres of radius 0.25–0.5 poured for "
             "10 time units, gravity turned from −z to −y, the drum (radius 15, its axis z) rotated one turn in 20 time "
             "units (Froude number ω²R/g = 0.15: a cascading bed); Δt = 5·10⁻⁴, k = 10⁴, damping 10, μ = 0.5 "
             "(grains and walls), `coulomb repulsive`, 2 MPI ranks. The angle: a line fitted to the bed's surface "
             "(the 95th percentile of the heights in bins of width 1 across the middle 12 of the drum) in each "
             "frame (every 1000 steps), averaged over the second half of the turn; ± over frames for one run, "
             "over the pour seeds for the means (rough: the model ladder's, `results/ladder/drum.md`). Cost: the rotation's loop time over particles and steps, each run's own (run.json names its machine): the first three "
             "seeds' runs one after another on an otherwise idle 2-core AMD EPYC VM; seeds 4567 and 5678 and every rough run "
             "on the 2-core Intel Xeon VM beside other work, so their ns and the cost ratios of those seeds compare nothing "
             "(what the ladder's rungs cost: results/ladder/cost.md). Made by `python inputs/drum/study.py`.", "",
             markdown(summary, ["method", "seeds", "angle (°)", "± (seeds)", "ns per particle-step (median)"]), "",
             "## Paired by pour seed: the peers against this plugin (both types plain)", "",
             markdown(paired, ["peer", "seed", "peer − this plugin (°)", "±", "cost ratio peer / this plugin"])
             if paired else "", "",
             "## Every run", "", markdown(rows, ["run", "method", "angle (°)", "± (frames)", "ns per particle-step"])]
    RESULTS.mkdir(parents=True, exist_ok=True)
    (RESULTS / "table.md").write_text("\n".join(lines) + "\n")
    return [RESULTS / "table.md"] + figure(have)


def figure(have: dict[str, dict]) -> list[Path]:
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.5, 4))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, (m, (_, label)) in enumerate((m, x) for m, x in METHODS.items() if not m.startswith("rough")):
        first = True
        for r, v in sorted(have.items()):
            if method_of(r) == m:
                turns = (v["steps"] - v["steps"][0]) * 5e-4 / 20.0
                ax.plot(turns, v["angles"], color=colors[i], lw=0.9, label=label if first else None)
                first = False
    ax.set_xlabel("turns of the drum")
    ax.set_ylabel("surface angle (°)")
    ax.legend(fontsize=7)
    prov = scene_study.figure_provenance(ROOT, RESULTS, list(have), "inputs/drum/study.py")
    return save(fig, RESULTS, "drum", "The bed's surface angle during one turn of LAMMPS' drum, every pour seed of each "
                "method: this plugin with the drum's mixture, with both types plain, and LAMMPS granular "
                "(hooke + linear_history, both types plain); LIGGGHTS (model luding, a turning mesh drum) from the "
                "first seed's poured drum.", prov, pdf=False)


def main() -> int:
    return scene_study.main(__doc__.split("\n\n")[0], "drum", ROOT, catalogue, is_current, run_one, table)


if __name__ == "__main__":
    sys.exit(main())
