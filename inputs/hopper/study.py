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

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

from luding_analysis.physics.stats import seed_mean
from luding_analysis.presentation.figures import save
from luding_analysis.studies.hopper import (STEADY_AFTER, Discharge, fit_beverloo, fit_beverloo_C, read_discharge, time_to_precision,
                                    wall_time_to_precision, write_floor_mesh)
from luding_analysis.jobs import scene_study
from luding_analysis.jobs.launch import child_env
from luding_analysis.jobs.scene_study import is_kept, keep_run
from luding_analysis.presentation.tables import markdown

ROOT = Path(__file__).resolve().parents[2]
DECK = "inputs/hopper/in.hopper"
RUNS = ROOT / "runs" / "hopper"
RESULTS = ROOT / "results" / "hopper"
RANKS = 2
SEEDS = (4711, 4712, 4713)
SKIP = STEADY_AFTER                               # time units from opening to the steady flow
FLOW_TIME = {"4": 30, "5": 60, "6.5": 35, "8": 25, "9.5": 20}   # enough steady time for ~3 % each
STICKY_TIME = 25
# adhesion k_c -> orifices: Table 2's k_c = k2 up to the widest orifice the silo takes (D < 2R - 2),
# weaker adhesion over the Beverloo sizes
STICKY = {"10000": ("4", "5", "6.5", "8", "9.5", "12", "16"), "3000": ("4", "5", "6.5", "8", "9.5"),
          "1000": ("4", "5", "6.5", "8", "9.5")}
# Beverloo's law is fitted from D = 5 on: near the clogging limit (D/d below about 5 for spheres)
# the flow is intermittent and the law is not expected to hold (README.md, refs. 3-4)
FIT_MIN_D = 5.0
K_HELD = 1.5                                      # the typical k for spheres (Nedderman et al.)
STICKY_SEEDS = (4711,)
PEER_SEEDS = (4711,)
# the model ladder's rung (results/ladder/hopper.md): the discharge without plasticity (k1 = k2)
# from each seed's filled silo, at two orifices
LADDER_ORIFICES = ("6.5", "8")
PEERS = {"gran": "LAMMPS granular hooke + linear_history, fix wall/gran/region",
         "lig": "LIGGGHTS 3.8.0 model luding, primitive and mesh walls"}
LIGGGHTS_DECK = "inputs/hopper/in.hopper_liggghts"


def catalogue() -> dict[str, dict[str, str]]:
    """Run id -> the deck's knobs (the rest at the deck's defaults: R 12, H 24, mu 0.5)."""
    runs: dict[str, dict[str, str]] = {}
    for seed in SEEDS:
        runs[fill_run(seed)] = {"stage": "fill", "seed": str(seed)}
        for D, t in FLOW_TIME.items():
            runs[f"D{D}_s{seed}"] = {"stage": "flow", "seed": str(seed), "D": D, "kc": "0", "tflow": str(t)}
    for seed in PEER_SEEDS:
        runs[fill_run(seed, "granular")] = {"stage": "fill", "seed": str(seed), "model": "granular"}
    for seed in STICKY_SEEDS:
        for kc, sizes in STICKY.items():
            for D in sizes:
                runs[f"D{D}_kc{kc}_s{seed}"] = {"stage": "flow", "seed": str(seed), "D": D, "kc": kc,
                                                "tflow": str(STICKY_TIME)}
    for seed in SEEDS:
        for D in LADDER_ORIFICES:
            runs[f"elastic_D{D}_s{seed}"] = {"stage": "flow", "seed": str(seed), "D": D, "kc": "0",
                                             "tflow": str(FLOW_TIME[D]), "k1r": "1"}
    for seed in PEER_SEEDS:
        for D, t in FLOW_TIME.items():
            if D == "4":
                continue
            runs[f"gran_D{D}_s{seed}"] = {"stage": "flow", "seed": str(seed), "D": D, "kc": "0", "tflow": str(t),
                                          "model": "granular"}
            runs[f"lig_D{D}_s{seed}"] = {"stage": "flow", "seed": str(seed), "D": D, "kc": "0", "tflow": str(t),
                                         "program": "liggghts", "fill": "1"}
    return runs


def fill_run(seed: int | str, model: str = "luding") -> str:
    """The run that fills the silo for a seed with a law: each law discharges a silo it filled."""
    return f"{'gran_' if model == 'granular' else ''}fill_s{seed}"


def liggghts_seed(seed: str) -> int:
    """LIGGGHTS takes only primes above 10^4 as seeds: the first prime above 10^5 + seed."""
    n = 100_000 + int(seed) + 1
    while any(n % k == 0 for k in range(2, int(n ** 0.5) + 1)):
        n += 1
    return n


def is_current(run: str, knobs: dict[str, str]) -> bool:
    return is_kept(RESULTS / run, knobs)


def run_one(run: str, knobs: dict[str, str]) -> str:
    work = RUNS / run
    model = knobs.get("model", "luding")
    fill = RUNS / fill_run(knobs["seed"], model) / "restart.filled"
    if knobs["stage"] == "flow" and knobs.get("program") != "liggghts" and not fill.is_file():
        print(run_one(fill_run(knobs["seed"], model), catalogue()[fill_run(knobs["seed"], model)]), flush=True)
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    if knobs.get("program") == "liggghts":
        cmd = liggghts_command(work, knobs)
    else:
        extra = ["-var", "start", str(fill)] if knobs["stage"] == "flow" else []
        cmd = ["mpirun", "-np", str(RANKS), "lmp", "-in", DECK, "-var", "out", str(work), "-log",
               str(work / "log.lammps"), "-screen", "none", "-nocite"] + extra
        for k, v in knobs.items():
            cmd += ["-var", k, v]
    proc = subprocess.run(cmd, cwd=ROOT, env=child_env(), capture_output=True, text=True)
    log = work / "log.lammps"
    if proc.returncode != 0:
        tail = log.read_text()[-1500:] if log.is_file() else proc.stderr[-1500:]
        return f"{run}: FAILED\n{tail}"
    version = next((line.split("(")[1].rstrip(")\n") for line in log.open(errors="replace")
                    if line.startswith(("LAMMPS (", "LIGGGHTS ("))), "")
    keep_run(RESULTS / run, log, root=ROOT, deck=LIGGGHTS_DECK if knobs.get("program") == "liggghts" else DECK,
             knobs=knobs, command=cmd, ranks=RANKS, version=version)
    return f"{run}: done"


def liggghts_command(work: Path, knobs: dict[str, str]) -> list[str]:
    """The floor's mesh and LIGGGHTS' command: it fills its own silo (in.hopper's lattice and
    settling, its seed mapped to a prime), then discharges it."""
    stl = work / "plate.stl"
    write_floor_mesh(stl, float(knobs["D"]))
    # no '-screen none': LIGGGHTS 3.8.0 then crashes (signal 11) writing the warning that this contact
    # model is not in its whitelist
    cmd = ["mpirun", "-np", str(RANKS), "liggghts", "-in", LIGGGHTS_DECK, "-log", str(work / "log.lammps"),
           "-var", "stl", str(stl), "-var", "seed", str(liggghts_seed(knobs["seed"]))]
    for k in ("D", "tflow", "fill"):
        cmd += ["-var", k, knobs[k]]
    return cmd


def discharges() -> dict[str, tuple[dict[str, str], Discharge]]:
    out = {}
    for run, knobs in catalogue().items():
        if knobs["stage"] == "flow" and (RESULTS / run / "log.lammps.gz").is_file():
            out[run] = (knobs, read_discharge(RESULTS / run / "log.lammps.gz", SKIP))
    return out


def method(knobs: dict[str, str]) -> str:
    """luding (this plugin), or the peer's key in PEERS."""
    if knobs.get("program") == "liggghts":
        return "lig"
    if knobs.get("k1r", "0.2") != "0.2":
        return "elastic"
    return "gran" if knobs.get("model") == "granular" else "luding"


METHODS = {"luding": "pair_style luding, fix wall/luding", **PEERS,
           "elastic": "pair_style luding without plasticity (k1 = k2: the model ladder's rung)"}
SHORT = {"luding": "luding", "gran": "LAMMPS granular", "lig": "LIGGGHTS", "elastic": "no plasticity"}


def orifice_means(have: dict[str, tuple[dict[str, str], Discharge]], which: str) -> list[dict]:
    """Per orifice, W / rho_b of the flowing cohesionless runs of one method: the seed mean and its
    standard error, or one run's value and its batch error."""
    rows = []
    for D in sorted({float(k["D"]) for k, _ in have.values()}):
        runs = [q for k, q in have.values() if float(k["D"]) == D and k["kc"] == "0" and method(k) == which]
        flowing = [q for q in runs if q.flowing]
        if not flowing:
            continue
        scaled = np.array([q.rate / q.rho_b for q in flowing])
        # the seeds' standard error, but never below the runs' own (batch) errors: two or three
        # seeds can agree by chance
        batches = float(np.sqrt(sum((q.rate_err / q.rho_b) ** 2 for q in flowing)) / len(flowing))
        mean, seeds_err = seed_mean(scaled)
        err = max(seeds_err, batches) if len(scaled) > 1 else batches
        rows.append({"method": which, "D": D, "seeds": f"{len(flowing)} of {len(runs)}", "W/ρ_b": mean,
                     "±": float(err), "error from": "seeds" if len(scaled) > 1 and err > batches else "batches",
                     "ρ_b": float(np.mean([q.rho_b for q in flowing])), "W": float(np.mean([q.rate for q in flowing]))})
    return rows


def table() -> list[Path]:
    """table.md, rates.csv and hopper.png from the runs results/hopper/ holds."""
    have = discharges()
    rows = [{"run": r, "method": method(k), "D": float(k["D"]), "k_c": float(k["kc"]), "seed": int(k["seed"]),
             "W": q.rate, "W err": q.rate_err, "ρ_b": q.rho_b, "steady window": f"{q.window[0]:g}-{q.window[1]:g}",
             "arched at": q.arched_at, "steady time to 3 %": time_to_precision(q),
             "wall s to 3 % (2 cores)": wall_time_to_precision(q), "wall s per time unit": q.seconds_per_unit}
            for r, (k, q) in have.items()]
    cols = ["run", "method", "D", "k_c", "seed", "W", "W err", "ρ_b", "steady window", "arched at", "steady time to 3 %",
            "wall s to 3 % (2 cores)", "wall s per time unit"]
    RESULTS.mkdir(parents=True, exist_ok=True)
    with open(RESULTS / "rates.csv", "w") as fh:
        fh.write(",".join(cols) + "\n")
        for row in rows:
            fh.write(",".join("" if row[c] is None else str(row[c]) for c in cols) + "\n")
    means = {m: orifice_means(have, m) for m in METHODS}
    fitted = {m: [r for r in v if r["D"] >= FIT_MIN_D] for m, v in means.items()}
    fits = {m: fit_beverloo([r["D"] for r in v], [r["W/ρ_b"] for r in v], [r["±"] for r in v])
            for m, v in fitted.items() if len(v) >= 3}
    held = {m: fit_beverloo_C([r["D"] for r in fitted[m]], [r["W/ρ_b"] for r in fitted[m]],
                              [r["±"] for r in fitted[m]], K_HELD) for m in fits}
    fit_rows = [{"method": METHODS[m], "orifices": ", ".join(f"{r['D']:g}" for r in fitted[m]), "C": f.C,
                 "± C": f.C_err, "k": f.k, "± k": f.k_err, "corr(C, k)": f.corr, "χ²/dof": f.chi2_dof,
                 f"C at k = {K_HELD:g}": held[m][0], f"± C at k = {K_HELD:g}": held[m][1],
                 f"χ²/dof at k = {K_HELD:g}": held[m][2]} for m, f in fits.items()]
    # the rung and the peers against this plugin, seed by seed and orifice by orifice: the rung on
    # the same filled silo, each peer on the silo its own law filled from the same lattice
    luding = {(k["D"], k["seed"]): q for k, q in have.values() if method(k) == "luding" and k["kc"] == "0"}
    paired = []
    for r, (k, q) in have.items():
        ref = luding.get((k["D"], k["seed"]))
        if method(k) != "luding" and ref is not None and q.flowing and ref.flowing:
            ratio = q.rate / ref.rate
            paired.append({"run": r, "method": METHODS[method(k)], "D": float(k["D"]), "seed": int(k["seed"]),
                           "W / W_luding": ratio,
                           "±": ratio * float(np.hypot(q.rate_err / q.rate, ref.rate_err / ref.rate))})
    arch = [{"D": float(k["D"]), "seed": int(k["seed"]), "k_c": float(k["kc"]),
             "flow": "flows" if q.flowing else f"arched at t = {q.arched_at:g}", "W": q.rate}
            for k, q in have.values() if method(k) == "luding"]
    arch.sort(key=lambda r: (r["k_c"], r["D"], r["seed"]))
    f = fits.get("luding")
    verdict = (f"W = C ρ_b √g (D − k d)^{{5/2}} fitted to this plugin's seed means for D ≥ {FIT_MIN_D:g}: "
               f"**C = {f.C:.3f} ± {f.C_err:.3f}, k = {f.k:.2f} ± {f.k_err:.2f}** (correlation {f.corr:.2f}, "
               f"χ²/dof = {f.chi2_dof:.2f}); with k held at {K_HELD:g}: C = {held['luding'][0]:.3f} ± "
               f"{held['luding'][1]:.3f} (χ²/dof = {held['luding'][2]:.1f}). Published for spheres: C ≈ 0.55–0.65, "
               f"k ≈ 1.3–3 (inputs/hopper/README.md)." if f else "Too few orifices for a fit.")
    lines = ["# Hopper discharge: Beverloo's law (inputs/hopper/study.py; deck inputs/hopper/in.hopper)", "",
             "Flat-bottomed silo of radius 12 d, filled about 22 d high and kept so (the outflow is recycled through "
             "the periodic boundary onto the free surface); spheres d = 0.9-1.1, μ = 0.5 (walls too), Table 2's "
             "k1/k2, φ_f and damping ratio with k2 = 10⁴ in gravity units (d = ρ = g = 1), dt = 10⁻³ with the "
             f"springs first, `coulomb repulsive`; {RANKS} MPI ranks. W: slope of the discharged mass from {SKIP:g} "
             "time units after opening to the end, its error from 5 batch means (one run); for seed means the "
             "seeds' standard error or, where larger, the runs' batch errors combined. Made by `python inputs/hopper/study.py`; every run's command, commit and machine "
             "are in its provenance.json.", "",
             "## Steady flow rate per orifice (cohesionless, flowing runs)", "",
             markdown([r for v in means.values() for r in v], ["method", "D", "seeds", "W/ρ_b", "±", "error from", "ρ_b", "W"]),
             "", "## Beverloo's fit", "", verdict, "", markdown(fit_rows, ["method", "orifices", "C", "± C", "k", "± k", "corr(C, k)", "χ²/dof",
                                    f"C at k = {K_HELD:g}", f"± C at k = {K_HELD:g}", f"χ²/dof at k = {K_HELD:g}"]),
             "", "## The rung and the peers against this plugin (seed by seed: the rung discharges the same "
             "filled silo, each peer a silo its own law filled from the same lattice and sizes)", "",
             markdown(paired, ["run", "method", "D", "seed", "W / W_luding", "±"]) if paired else "No peer runs yet.", "",
             "## Does the flow stop? Without adhesion, and with adhesion k_c (Table 2's: k_c = k2 = 10⁴) switched on "
             "as the orifice opens", "", markdown(arch, ["D", "seed", "k_c", "flow", "W"]), "",
             "## Every run", "", markdown(rows, cols)]
    (RESULTS / "table.md").write_text("\n".join(lines) + "\n")
    return [RESULTS / "table.md", RESULTS / "rates.csv"] + figure(have, means, fits)


def figure(have: dict[str, tuple[dict[str, str], Discharge]], means: dict[str, list[dict]], fits: dict) -> list[Path]:
    import matplotlib.pyplot as plt
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    sizes = sorted({k["D"] for k, _ in have.values()}, key=float)
    for run, (k, q) in sorted(have.items()):
        if method(k) != "luding" or k["seed"] != str(SEEDS[0]):
            continue
        c = colors[sizes.index(k["D"]) % len(colors)]
        if k["kc"] not in ("0", "1000") or k["D"] not in FLOW_TIME:
            continue
        left.plot(q.time - q.time[0], q.mout, "-" if k["kc"] == "0" else "--", color=c, lw=1,
                  label=f"D = {k['D']}" if k["kc"] == "0" else None)
    left.plot([], [], "k--", lw=1, label="with adhesion k_c = 0.1 k2")
    left.set_xlabel("time since opening (√(d/g))")
    left.set_ylabel("discharged mass M_out (ρ d³)")
    left.set_title(f"seed {SEEDS[0]}", fontsize=9)
    left.legend(fontsize=7)
    marks = {"luding": "o", "gran": "s", "lig": "^", "elastic": "v"}
    top = max(r["D"] for v in means.values() for r in v)
    for i, (m, rows) in enumerate(means.items()):
        if not rows:
            continue
        D = np.array([r["D"] for r in rows])
        right.errorbar(D + 0.08 * (i - 1), [r["W/ρ_b"] for r in rows], yerr=[r["±"] for r in rows], fmt=marks[m],
                       color=colors[i], ms=4, label=METHODS[m])
        if m in fits:
            x = np.linspace(fits[m].k + 0.05, top * 1.05, 100)
            right.plot(x, fits[m].rate(x, 1.0), color=colors[i], lw=0.8,
                       label=f"{SHORT[m]}: Beverloo fit (D ≥ {FIT_MIN_D:g}), C = {fits[m].C:.3f}, k = {fits[m].k:.2f}")
    x = np.linspace(1.3, top * 1.05, 100)
    right.fill_between(x, 0.55 * np.clip(x - 3.0, 0, None) ** 2.5, 0.65 * np.clip(x - 1.3, 0, None) ** 2.5,
                       color="grey", alpha=0.15, label="published: C 0.55-0.65, k 1.3-3")
    right.set_xlabel("orifice D (d)")
    right.set_ylabel("W / (ρ_b √g)")
    right.legend(fontsize=6.5)
    prov = scene_study.figure_provenance(ROOT, RESULTS, list(have), "inputs/hopper/study.py")
    return save(fig, RESULTS, "hopper", "Left: discharged mass against time since the orifice opened (seed 4711; "
                "dashed: with adhesion k_c = 0.1 k2, which arches at D ≤ 6.5). Right: steady flow rate over ρ_b √g against the orifice, cohesionless "
                "(this plugin: seed means ± standard error; the peers: one seed, ± batch error), with Beverloo's "
                "fits and the band of the published constants.", prov, pdf=False)


def main() -> int:
    return scene_study.main(__doc__.split("\n\n")[0], "hopper", ROOT, catalogue, is_current, run_one, table)


if __name__ == "__main__":
    sys.exit(main())
