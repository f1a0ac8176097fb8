#!/usr/bin/env python3
"""Janssen's law in the silo of inputs/hopper/in.hopper: for each side-wall friction mu_w and
seed the silo is filled (its state at rest) and then discharged through D = 8 (10 time units to
the steady flow, then 10 more with a frame every 0.5), both with -var fields 1; the ring fields'
stress profiles, the Janssen fit and the side wall's loads (luding_analysis.studies.janssen).
Results in results/janssen/: each run's log.lammps.gz and provenance.json, profiles.json (every
run's section profile: what the table and figure are made from), table.md, janssen.png.

    python inputs/hopper/janssen.py [PREFIX ...] [--jobs J] [--list] [--table]

Runs go to runs/janssen/<run>/ on 2 MPI ranks (a discharge needs its fill's restart there: the
fill is run again when it is missing); the dumps stay there, the profile goes into profiles.json.
"""

from __future__ import annotations

import json
import shutil
import sys
import threading
from pathlib import Path

from luding_analysis.io.logs import read_log
from luding_analysis.jobs import scene_study
from luding_analysis.jobs.scene_study import failure, figure_provenance, is_kept, keep_run, lammps_command
from luding_analysis.studies import janssen

ROOT = Path(__file__).resolve().parents[2]
DECK = "inputs/hopper/in.hopper"
RUNS = ROOT / "runs" / "janssen"
RESULTS = ROOT / "results" / "janssen"
PROFILES = RESULTS / "profiles.json"
RANKS = 2
SEEDS = (4711, 4712, 4713)
WALL_FRICTIONS = ("0.2", "0.5", "1")
RADIUS, FLOOR = 12.0, 6.0          # the deck's R and zf
FLOW = {"D": "8", "tskip": "10", "tflow": "10"}
SAVING = threading.Lock()            # runs in parallel (--jobs) add their profiles one at a time


def catalogue() -> dict[str, dict[str, str]]:
    runs: dict[str, dict[str, str]] = {}
    for muw in WALL_FRICTIONS:
        for seed in SEEDS:
            common = {"seed": str(seed), "muw": muw, "fields": "1"}
            runs[f"fill_muw{muw}_s{seed}"] = {"stage": "fill", **common}
            runs[f"flow_muw{muw}_s{seed}"] = {"stage": "flow", **common, **FLOW}
    return runs


def profiles() -> dict[str, dict]:
    return json.loads(PROFILES.read_text()) if PROFILES.is_file() else {}


def is_current(run: str, knobs: dict[str, str]) -> bool:
    return is_kept(RESULTS / run, knobs) and run in profiles()


def run_one(run: str, knobs: dict[str, str]) -> str:
    work = RUNS / run
    fill_name = run.replace("flow_", "fill_")
    fill = RUNS / fill_name / "restart.filled"
    if knobs["stage"] == "flow" and not fill.is_file():
        print(run_one(fill_name, catalogue()[fill_name]), flush=True)
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    cmd = lammps_command(DECK, work, knobs, RANKS, *(["-var", "start", str(fill)] if knobs["stage"] == "flow" else []))
    log = work / "log.lammps"
    failed = failure(cmd, ROOT, log)
    if failed:
        return f"{run}: FAILED\n{failed}"
    profile = janssen.measure(work, knobs["stage"], log, RADIUS, FLOOR)
    keep_run(RESULTS / run, log, root=ROOT, deck=DECK, knobs=knobs, command=cmd, ranks=RANKS, version=read_log(log).version)
    with SAVING:
        saved = profiles()
        saved[run] = profile.as_dict()
        PROFILES.write_text(json.dumps(saved, indent=0, sort_keys=True) + "\n")
    return f"{run}: done"


def table() -> list[Path]:
    catalogued = catalogue()
    kept = {r: v for r, v in janssen.kept_runs(RESULTS).items() if r in catalogued and is_kept(RESULTS / r, catalogued[r])}
    if not kept:
        return []
    return janssen.write_products(RESULTS, kept, figure_provenance(ROOT, RESULTS, list(kept), "inputs/hopper/janssen.py"))


if __name__ == "__main__":
    sys.exit(scene_study.main(__doc__.splitlines()[1], "janssen", ROOT, catalogue, is_current, run_one, table))
