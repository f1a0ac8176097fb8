#!/usr/bin/env python3
"""The wall scenes' study (inputs/in.plates, fix wall/luding): die compactions with a periodic
and a walled die, and tensile tests between plates after consolidation at three stresses, three
seeds each; results in results/plates/ (each run's plates.csv, provenance.json, log.lammps.gz;
table.md and plates.png).

    inputs/plates.py [PREFIX ...] [--jobs 2] [--list] [--table]

A run whose results/plates/<run>/provenance.json holds its knobs is current and skipped; the
others run in runs/plates/<run>/ (one core each) and are copied to results/; PREFIX picks the runs
whose id starts so (die_, pull_pc500, ...).  --table only rewrites the table and the figure from
what results/ holds.
"""

from __future__ import annotations

import gzip
import shutil
import subprocess
import sys
from pathlib import Path

from luding_analysis.io.decks import PLATES
from luding_analysis.io.provenance import read_provenance
from luding_analysis.jobs import scene_study
from luding_analysis.jobs.launch import child_env
from luding_analysis.studies.plates import plates_figure, read_plates
from luding_analysis.presentation.tables import markdown

ROOT = Path(__file__).resolve().parents[1]
RUNS = ROOT / "runs" / "plates"
RESULTS = ROOT / "results" / "plates"
SEEDS = (4711, 4712, 4713)
CONSOLIDATION = (100, 500, 2000)
DIES = {"periodic": "laterally periodic", "walls": "side walls", "smooth": "smooth side walls (no friction)"}
# the model ladder of the die (issue 26; results/ladder/die.md): the laterally periodic die of
# five seeds (die_periodic_s*: the full model), and a rung per piece left out, each from the same
# random start per seed; the peer (LAMMPS granular) has no servo-driven plate and is not run
LADDER_SEEDS = (4711, 4712, 4713, 4714, 4715)
LADDER_RUNGS = {"no_torsion": {"torsion": "off"}, "no_rolling": {"rolling": "off"},
                "no_rolling_torsion": {"rolling": "off", "torsion": "off"},
                "sliding_only": {"rolling": "off", "torsion": "off", "kc": "0", "k1": "100"},
                "no_plasticity": {"k1": "100"}, "no_adhesion": {"kc": "0"}, "no_gbr": {"gbr": "0"}}
# the deck's knob -> the provenance name it is stored under (in.plates' schema)
PARAM = PLATES.provenance_names


def catalogue() -> dict[str, dict[str, str]]:
    """Run id -> the deck's knobs (the rest at the deck's defaults: 1000 spheres, mu = 1, mu_r = 0.1,
    Table 2, dt = 8e-6 with the springs first, coulomb repulsive)."""
    runs = {}
    for seed in SEEDS:
        for lateral in ("periodic", "walls"):
            runs[f"die_{lateral}_s{seed}"] = {"test": "compact", "lateral": lateral, "ptarget": "1000",
                                              "seed": str(seed)}
        runs[f"die_smooth_s{seed}"] = {"test": "compact", "lateral": "walls", "sides": "smooth",
                                       "ptarget": "1000", "seed": str(seed)}
        for pc in CONSOLIDATION:
            runs[f"pull_pc{pc}_s{seed}"] = {"test": "tension", "ptarget": str(pc), "seed": str(seed)}
        runs[f"pull_pc500_rate0.1_s{seed}"] = {"test": "tension", "ptarget": "500", "pullrate": "0.1",
                                               "seed": str(seed)}
    for seed in LADDER_SEEDS:
        die = {"test": "compact", "lateral": "periodic", "ptarget": "1000", "seed": str(seed)}
        runs.setdefault(f"die_periodic_s{seed}", die)
        for rung, knobs in LADDER_RUNGS.items():
            runs[f"ladder_die_{rung}_s{seed}"] = {**die, **knobs}
    return runs


def is_current(run: str, knobs: dict[str, str]) -> bool:
    prov = RESULTS / run / "provenance.json"
    if not (prov.is_file() and (RESULTS / run / "plates.csv").is_file()):
        return False
    params = read_provenance(prov).params
    return all(str(params.get(PARAM[k])) == v for k, v in knobs.items())


def run_one(run: str, knobs: dict[str, str]) -> str:
    work = RUNS / run
    shutil.rmtree(work, ignore_errors=True)
    work.parent.mkdir(parents=True, exist_ok=True)
    cmd = ["lmp", "-in", "inputs/in.plates", "-var", "out", str(work), "-log", str(work) + ".log",
           "-screen", "none", "-nocite"]
    for k, v in knobs.items():
        cmd += ["-var", k, v]
    proc = subprocess.run(cmd, cwd=ROOT, env=child_env(), capture_output=True, text=True)
    log = Path(str(work) + ".log")
    if proc.returncode != 0:
        tail = log.read_text()[-1500:] if log.is_file() else proc.stderr[-1500:]
        return f"{run}: FAILED\n{tail}"
    dest = RESULTS / run
    dest.mkdir(parents=True, exist_ok=True)
    for name in ("plates.csv", "provenance.json"):
        shutil.copy(work / name, dest / name)
    with open(log, "rb") as src, gzip.open(dest / "log.lammps.gz", "wb") as gz:
        shutil.copyfileobj(src, gz)
    return f"{run}: done"


def table() -> list[Path]:
    """results/plates/table.md and plates.png from the runs results/ holds."""
    runs = catalogue()
    have = {r: RESULTS / r for r in runs if (RESULTS / r / "plates.csv").is_file()}
    rows = []
    for lateral in DIES:
        group = [read_plates(p) for r, p in have.items() if r.startswith(f"die_{lateral}_")]
        for g in group:
            c = g.consolidated
            rows.append({"run": g.path.name, "σ_top": c["sigma_top"], "e": c["e"], "K0": c["K0"],
                         "σ_bottom/σ_top (held)": c["bottom_over_top"],
                         "σ_bottom/σ_top (loading)": g.loading_wall_friction(), "C": c["C"]})
    die_md = markdown(rows, ["run", "σ_top", "e", "K0", "σ_bottom/σ_top (held)", "σ_bottom/σ_top (loading)", "C"])
    rows = []
    for r, p in have.items():
        if not r.startswith("pull_"):
            continue
        g = read_plates(p)
        rows.append({"run": r, "p_c": float(g.params["ptarget"]), "pull rate": float(g.params["pullrate"]),
                     "e at p_c": g.consolidated["e"], "σ_t": g.tensile_strength, "strain at peak": g.strain_at_peak})
    pull_md = markdown(rows, ["run", "p_c", "pull rate", "e at p_c", "σ_t", "strain at peak"])
    lines = ["# Spheres between plates (inputs/plates.py; deck inputs/in.plates, fix wall/luding)", "",
             "1000 spheres of Table 2 (μ = 1, μ_r = 0.1, k_c = 100), random loose start at ν = 0.25, "
             "dt = 8e-6 with the springs first, `coulomb repulsive`; the walls take the particles' own "
             "coefficients (`fix wall/luding pair`). Made by `python inputs/plates.py --jobs 2`; every "
             "run's command and commit are in its provenance.json.", "",
             "## Die compaction to σ_top = 1000 (piston 0.5 H0 per time unit, unloading 0.02 H0)", "", die_md, "",
             "## Tension between plates (laterally periodic) after consolidation at p_c", "", pull_md]
    RESULTS.mkdir(parents=True, exist_ok=True)
    (RESULTS / "table.md").write_text("\n".join(lines) + "\n")
    die = {DIES[lat]: [p for r, p in have.items() if r.startswith(f"die_{lat}_")] for lat in DIES}
    pulls = {f"p_c = {pc}": [p for r, p in have.items() if r.startswith(f"pull_pc{pc}_s")] for pc in CONSOLIDATION}
    pulls["p_c = 500, pull rate 0.1"] = [p for r, p in have.items() if r.startswith("pull_pc500_rate0.1")]
    figs = plates_figure({k: v for k, v in die.items() if v}, {k: v for k, v in pulls.items() if v}, RESULTS,
                         "plates", "Left: void ratio against the piston's stress in a die, laterally periodic "
                         "(5 seeds: the model ladder's full model), between side walls, and between smooth "
                         "(frictionless) side walls (3 seeds each). Right: tensile stress on the pulled plate "
                         "against strain after consolidation at p_c (3 seeds each). inputs/in.plates via "
                         "inputs/plates.py.")
    return [RESULTS / "table.md"] + figs


def main() -> int:
    return scene_study.main(__doc__.split("\n\n")[0], "plates", ROOT, catalogue, is_current, run_one, table)


if __name__ == "__main__":
    sys.exit(main())
