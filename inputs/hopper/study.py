#!/usr/bin/env python3
"""The hopper study (inputs/hopper/in.hopper): a silo of radius 12 filled 24 d high, one filled
state per seed, discharged through orifices of D = 4 ... 9.5 d without adhesion (three seeds) and
with Table 2's adhesion (k_c = k2); Beverloo's law fitted to the steady flow rates.  Results in
results/hopper/ (each run's log.lammps.gz and provenance.json; table.md, rates.csv, hopper.png).

    python inputs/hopper/study.py [PREFIX ...] [--list] [--table]

A run whose results/hopper/<run>/ holds its log and knobs is current and skipped; the others run
on 2 MPI ranks in runs/hopper/<run>/ (a flow needs its seed's filled restart there: the fill is
run again when it is missing).  --table only rewrites the table and figure.
"""

from __future__ import annotations

import argparse
import gzip
import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

from luding_analysis.figures import save
from luding_analysis.hopper import Discharge, fit_beverloo, read_discharge, time_to_precision
from luding_analysis.launch import child_env
from luding_analysis.machine import describe
from luding_analysis.provenance import analysis_commit
from luding_analysis.tables import markdown

ROOT = Path(__file__).resolve().parents[2]
DECK = "inputs/hopper/in.hopper"
RUNS = ROOT / "runs" / "hopper"
RESULTS = ROOT / "results" / "hopper"
RANKS = 2
SEEDS = (4711, 4712, 4713)
SKIP = 8.0                                        # time units from opening to the steady flow
FLOW_TIME = {"4": 30, "5": 60, "6.5": 35, "8": 25, "9.5": 20}   # enough steady time for ~3 % each
STICKY_TIME = 25
KC_STICKY = "10000"                               # Table 2's k_c = k2
STICKY_SEEDS = (4711,)


def catalogue() -> dict[str, dict[str, str]]:
    """Run id -> the deck's knobs (the rest at the deck's defaults: R 12, H 24, mu 0.5)."""
    runs: dict[str, dict[str, str]] = {}
    for seed in SEEDS:
        runs[f"fill_s{seed}"] = {"stage": "fill", "seed": str(seed)}
        for D, t in FLOW_TIME.items():
            runs[f"D{D}_s{seed}"] = {"stage": "flow", "seed": str(seed), "D": D, "kc": "0", "tflow": str(t)}
    for seed in STICKY_SEEDS:
        for D in FLOW_TIME:
            runs[f"D{D}_kc{KC_STICKY}_s{seed}"] = {"stage": "flow", "seed": str(seed), "D": D, "kc": KC_STICKY,
                                                   "tflow": str(STICKY_TIME)}
    return runs


def is_current(run: str, knobs: dict[str, str]) -> bool:
    prov = RESULTS / run / "provenance.json"
    if not (prov.is_file() and (RESULTS / run / "log.lammps.gz").is_file()):
        return False
    params = json.loads(prov.read_text()).get("params", {})
    return all(str(params.get(k)) == v for k, v in knobs.items())


def git(*args: str) -> str:
    return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True).stdout.strip()


def run_one(run: str, knobs: dict[str, str]) -> str:
    work = RUNS / run
    fill = RUNS / f"fill_s{knobs['seed']}" / "restart.filled"
    if knobs["stage"] == "flow" and not fill.is_file():
        print(run_one(f"fill_s{knobs['seed']}", {"stage": "fill", "seed": knobs["seed"]}), flush=True)
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    extra = ["-var", "start", str(fill)] if knobs["stage"] == "flow" else []
    cmd = ["mpirun", "-np", str(RANKS), "lmp", "-in", DECK, "-var", "out", str(work), "-log", str(work / "log.lammps"),
           "-screen", "none", "-nocite"] + extra
    for k, v in knobs.items():
        cmd += ["-var", k, v]
    proc = subprocess.run(cmd, cwd=ROOT, env=child_env(), capture_output=True, text=True)
    log = work / "log.lammps"
    if proc.returncode != 0:
        tail = log.read_text()[-1500:] if log.is_file() else proc.stderr[-1500:]
        return f"{run}: FAILED\n{tail}"
    dest = RESULTS / run
    dest.mkdir(parents=True, exist_ok=True)
    dirty = bool(git("status", "--porcelain", "--untracked-files=no"))
    version = next((line.split("(")[1].rstrip(")\n") for line in log.open() if line.startswith("LAMMPS (")), "")
    prov = {"deck": DECK, "git_commit": git("rev-parse", "HEAD") + (" (modified)" if dirty else ""),
            "lammps_version": version, "params": knobs, "ranks": RANKS, "machine": describe(),
            "command": " ".join(str(c).replace(str(ROOT) + "/", "") for c in cmd)}
    (dest / "provenance.json").write_text(json.dumps(prov, indent=1) + "\n")
    with open(log, "rb") as src, gzip.open(dest / "log.lammps.gz", "wb") as gz:
        shutil.copyfileobj(src, gz)
    return f"{run}: done"


def discharges() -> dict[str, tuple[dict[str, str], Discharge]]:
    out = {}
    for run, knobs in catalogue().items():
        if knobs["stage"] == "flow" and (RESULTS / run / "log.lammps.gz").is_file():
            out[run] = (knobs, read_discharge(RESULTS / run / "log.lammps.gz", SKIP))
    return out


def table() -> list[Path]:
    """table.md, rates.csv and hopper.png from the runs results/hopper/ holds."""
    have = discharges()
    rows = [{"run": r, "D": float(k["D"]), "k_c": float(k["kc"]), "seed": int(k["seed"]), "W": q.rate,
             "W err": q.rate_err, "ρ_b": q.rho_b, "steady window": f"{q.window[0]:g}-{q.window[1]:g}",
             "arched at": q.arched_at, "time to 3 %": time_to_precision(q)} for r, (k, q) in have.items()]
    cols = ["run", "D", "k_c", "seed", "W", "W err", "ρ_b", "steady window", "arched at", "time to 3 %"]
    RESULTS.mkdir(parents=True, exist_ok=True)
    with open(RESULTS / "rates.csv", "w") as fh:
        fh.write(",".join(cols) + "\n")
        for row in rows:
            fh.write(",".join("" if row[c] is None else str(row[c]) for c in cols) + "\n")
    # seed means of the flowing cohesionless runs, scaled by rho_b sqrt(g)
    sizes = sorted({float(k["D"]) for k, _ in have.values()})
    means = []
    for D in sizes:
        group = [q for k, q in have.values() if float(k["D"]) == D and k["kc"] == "0" and q.flowing]
        n_all = sum(1 for k, _ in have.values() if float(k["D"]) == D and k["kc"] == "0")
        if len(group) >= 2:
            scaled = np.array([q.rate / q.rho_b for q in group])
            means.append({"D": D, "seeds": f"{len(group)} of {n_all}", "W/ρ_b": float(scaled.mean()),
                          "± (seeds)": float(scaled.std(ddof=1) / np.sqrt(len(group))),
                          "ρ_b": float(np.mean([q.rho_b for q in group])),
                          "W": float(np.mean([q.rate for q in group]))})
    fit = fit_beverloo([m["D"] for m in means], [m["W/ρ_b"] for m in means], [m["± (seeds)"] for m in means])
    sticky = [{"D": float(k["D"]), "seed": int(k["seed"]), "k_c": float(k["kc"]),
               "flow": "flows" if q.flowing else f"arched at t = {q.arched_at:g}",
               "W": q.rate} for k, q in have.values() if k["kc"] != "0"]
    clog = [{"D": float(k["D"]), "seed": int(k["seed"]), "flow": "flows" if q.flowing else f"arched at t = {q.arched_at:g}"}
            for k, q in have.values() if k["kc"] == "0"]
    lines = ["# Hopper discharge: Beverloo's law (inputs/hopper/study.py; deck inputs/hopper/in.hopper)", "",
             f"Flat-bottomed silo of radius 12 d, filled 24 d high and kept so (the outflow is recycled through "
             f"the periodic boundary onto the free surface); spheres d = 0.9-1.1, μ = 0.5 (walls too), Table 2's "
             f"k1/k2, φ_f and damping ratio, k2 = 10⁴ ρ g d³... in gravity units (d = ρ = g = 1), dt = 10⁻³ with "
             f"the springs first, `coulomb repulsive`; {RANKS} MPI ranks. W: slope of the discharged mass "
             f"from {SKIP:g} time units after opening, error from {5} batch means. Made by "
             f"`python inputs/hopper/study.py`; every run's command and commit are in its provenance.json.", "",
             "## Seed means (cohesionless, flowing runs) and Beverloo's fit", "",
             markdown(means, ["D", "seeds", "W/ρ_b", "± (seeds)", "ρ_b", "W"]), "",
             f"W = C ρ_b √g (D − k d)^{{5/2}}: **C = {fit.C:.3f} ± {fit.C_err:.3f}, k = {fit.k:.2f} ± {fit.k_err:.2f}** "
             f"(correlation {fit.corr:.2f}, χ²/dof = {fit.chi2_dof:.2f}); published for spheres: C ≈ 0.55–0.65, "
             f"k ≈ 1.3–3 (README.md).", "",
             "## Did the flow stop? Cohesionless", "", markdown(clog, ["D", "seed", "flow"]), "",
             f"## With adhesion (k_c = {KC_STICKY}, Table 2's k_c = k2, switched on as the orifice opens)", "",
             markdown(sticky, ["D", "seed", "k_c", "flow", "W"]), "",
             "## Every run", "", markdown(rows, cols)]
    (RESULTS / "table.md").write_text("\n".join(lines) + "\n")
    return [RESULTS / "table.md", RESULTS / "rates.csv"] + figure(have, means, fit)


def figure(have: dict[str, tuple[dict[str, str], Discharge]], means: list[dict], fit) -> list[Path]:
    import matplotlib.pyplot as plt
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    for run, (k, q) in sorted(have.items()):
        style = "-" if k["kc"] == "0" else "--"
        left.plot(q.time - q.time[0], q.mout, style, lw=1, label=f"D = {k['D']}" + (" sticky" if k["kc"] != "0" else "")
                  if k["seed"] == str(SEEDS[0]) else None)
    left.set_xlabel("time since opening (√(d/g))")
    left.set_ylabel("discharged mass M_out (ρ d³)")
    left.legend(fontsize=7)
    D = np.array([m["D"] for m in means])
    right.errorbar(D, [m["W/ρ_b"] for m in means], yerr=[m["± (seeds)"] for m in means], fmt="o", label="seed means")
    x = np.linspace(fit.k + 0.1, D.max() * 1.05, 100)
    right.plot(x, fit.rate(x, 1.0), label=f"Beverloo: C = {fit.C:.3f}, k = {fit.k:.2f}")
    for C, kk, ls in ((0.55, 1.3, ":"), (0.65, 3.0, "-.")):
        right.plot(x, fit.rate(x, 1.0) * 0 + C * np.clip(x - kk, 0, None) ** 2.5, ls, color="grey", lw=0.8,
                   label=f"C = {C}, k = {kk}")
    right.set_xlabel("orifice D (d)")
    right.set_ylabel("W / (ρ_b √g)")
    right.legend(fontsize=7)
    prov = {"made_by": "inputs/hopper/study.py --table", "analysis_commit": analysis_commit(ROOT),
            "analysis_command": "python inputs/hopper/study.py --table",
            "runs": [dict(json.loads((RESULTS / r / "provenance.json").read_text()), name=r) for r in sorted(have)]}
    return save(fig, RESULTS, "hopper", "Left: discharged mass against time (seed 4711; dashed: with adhesion). "
                "Right: steady flow rate over ρ_b √g against the orifice (cohesionless, seed means ± standard "
                "error) with Beverloo's fit and the published range's ends.", prov, pdf=False)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("prefixes", nargs="*", metavar="PREFIX", help="only the runs whose id starts so")
    parser.add_argument("--list", action="store_true")
    parser.add_argument("--table", action="store_true", help="only rewrite table.md, rates.csv and the figure")
    args = parser.parse_args()
    runs = {r: k for r, k in catalogue().items() if not args.prefixes or r.startswith(tuple(args.prefixes))}
    if args.list:
        for r, k in runs.items():
            print(f"{r:24s} {'current' if is_current(r, k) else 'not run'}  {k}")
        return 0
    if not args.table:
        for run, knobs in runs.items():
            if not is_current(run, knobs):
                print(f"[hopper] {run_one(run, knobs)}", flush=True)
    for path in table():
        print(f"[hopper] wrote {path.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
