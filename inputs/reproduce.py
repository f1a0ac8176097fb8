#!/usr/bin/env python3
"""Reproduce the paper's runs: run any subset, skip what is current, resume what was killed,
reduce each run into results/<run>/, check a committed result, write a Slurm job array.

    inputs/reproduce.py --list [TARGET ...]          runs and their state
    inputs/reproduce.py TARGET ... [--jobs J]         run (skip current, resume killed), then reduce
    inputs/reproduce.py --check RUN [--steps S]       rerun a short prefix of RUN, compare with results/RUN
    inputs/reproduce.py --slurm FILE TARGET ...       write an sbatch --array script (one run per task)
    inputs/reproduce.py --task I --tasks FILE         run task I of a task list (what the array script calls)
    inputs/reproduce.py --reduce RUN ...              reduce runs/RUN into results/RUN again
    inputs/reproduce.py --queue FILE                  run the targets in FILE one after another (editable)
    inputs/reproduce.py --table                       results/table.md from every committed result
    inputs/reproduce.py --figures [RUN ...]           results/figures/ (Figs. 1-3) from the committed results
                                                      (and RUN in Fig. 3)

TARGET is a run id (see --list all) or a study: default, default_seeds, quick, fig1, fig2mu, fig2mur, fig3, size, details, speed,
details_fast, fig2mur_fast, fig2mu_fast, fig2_net, paired, paired_dense, paired_slow, drivers, drivers_damped, tension,
map_adhesion, map_plastic, map_dist, map (issue 13: what the paper held fixed), map_cheap (its cheaper path),
map_check, all.
This file is the catalogue of inputs/in.compress: its knobs and their defaults, the run ids, the
studies, the deck's cost model and which runs go into which figure.  The driver itself (running,
resume, progress, --check, Slurm) is luding_analysis.jobs.runner, also installed as `luding-run`
(`luding-run --catalogue inputs/reproduce.py ...` is this script); reduction into results/, the
table and the drawing of figures are luding_analysis.jobs.results and .study_figures.
A run is current when results/<run>/run.json holds the same key (the run's knobs and the deck's
version); it is resumable when runs/<run>/ holds restart files and its log does not say done.
Also: `make reproduce ARGS="fig2mu --jobs 2"`.
"""

from __future__ import annotations

import math
import re
import shlex
import sys
from dataclasses import dataclass
from pathlib import Path

from luding_analysis.io.deck_runs import COMPRESS_RUNS
from luding_analysis.jobs import runner

ROOT = Path(__file__).resolve().parents[1]
DECK = ROOT / "inputs" / "in.compress"
WRAPPER = ROOT / "inputs" / "run_compress.sh"

# knobs of inputs/in.compress and their deck defaults
DEFAULTS = {"N": 12, "mu": 1.0, "mur": 0.1, "gr": 0.2, "numax": 0.75, "unload": 0.0, "gru": 0.0,
            "dt": 2e-6, "dtF": 0.0, "seed": 4711, "gb": 2e-5, "gbr": 1e-5, "spring": "after",
            "coulomb": "repulsive", "lever": 1.0, "tdis": 0.1, "model": "luding", "gas": "make",
            "startnu": 0.0, "drive": "grow", "kc": 100.0,
            "stargets": "20 50 100 200 500 1000 2000 1000 500 200 100 50 20", "tension": 0.0, "tlateral": "stress",
            "dist": "mono", "width": 1.0, "k1": 20.0, "phif": 0.05}
NU0 = 4 / 3 * math.pi * 5e-4 ** 3 / (0.025 / 12) ** 3   # start volume fraction (independent of N)


# knobs named in a run id by name and value when they differ from the default, in this order
SUFFIX_KNOBS = ("numax", "dt", "gb", "gbr", "spring", "coulomb", "lever", "tdis", "model", "drive", "gas", "startnu",
                "kc", "stargets", "tension", "tlateral", "dist", "width", "k1", "phif")


def fmt(v: float | str) -> str:
    return v if isinstance(v, str) else f"{v:g}"


def id_part(v: float | str) -> str:
    """A knob's value as it appears in a run id: lists (stargets) joined by '-'."""
    return fmt(v).replace(" ", "-")


@dataclass(frozen=True)
class Spec:
    """One run: the deck's knobs, the MPI ranks, and the note that says what it is for."""

    knobs: tuple
    np: int = 1
    note: str = ""

    @property
    def k(self) -> dict:
        return dict(self.knobs)

    @property
    def id(self) -> str:
        k = self.k
        s = f"mu{fmt(k['mu'])}_mur{fmt(k['mur'])}_gr{fmt(k['gr'])}_N{k['N']}_s{k['seed']}"
        if k["dtF"]:
            s += f"_dtF{fmt(k['dtF'])}"
        if k["unload"]:
            s += f"_un{fmt(k['unload'])}" + (f"at{fmt(k['gru'])}" if k["gru"] else "")
        for name in SUFFIX_KNOBS:
            if k[name] != DEFAULTS[name]:
                s += f"_{name}{id_part(k[name])}"
        if self.np > 1:
            s += f"_np{self.np}"
        return s

    def vars(self) -> list[str]:
        out = []
        for name, v in self.knobs:
            if v != DEFAULTS[name] and name != "startnu":   # startnu: the catalogue's, it picks the gasfile
                out += ["-var", name, fmt(v)]
        if self.k["gas"] == "start":
            out += ["-var", "gasfile", str(dense_file(self.k) if self.k["startnu"] else gas_file(self.k))]
        return out

    def key(self) -> dict:
        """What makes a result current: the knobs that change the physics and the deck version."""
        return {"knobs": {n: v for n, v in self.knobs}, "np": self.np, "deck_version": deck_version()}

    def expected_steps(self) -> float:
        return total_work(self.k, 1e9)[1]


def spec(np: int = 1, note: str = "", **kw) -> Spec:
    k = dict(DEFAULTS)
    for name, v in kw.items():
        if name not in k:
            raise KeyError(name)
        k[name] = type(DEFAULTS[name])(v)
    return Spec(tuple(sorted(k.items())), np, note)


# ------------------------------------------------------------------ paired runs

def gas_dir(k: dict) -> Path:
    """Where the disordered gas of a paired run lives: one per N, seed and disordering time,
    made by the deck's stage 1 with its defaults (whatever method the runs that start from it use)."""
    name = f"gas_N{k['N']}_s{k['seed']}" + (f"_tdis{fmt(k['tdis'])}" if k["tdis"] != DEFAULTS["tdis"] else "")
    return RUNNER.runs / name


def gas_file(k: dict) -> Path:
    return gas_dir(k) / "restart.gas"


# the method whose state at nu = startnu is the common dense start of paired runs: the most
# accurate of the paired study (its run writes a restart file at each dump's nu)
DENSE_REFERENCE = dict(dtF=200.0, spring="before", dt=2e-6, coulomb="repulsive", model="luding")


def dense_reference(k: dict) -> Spec:
    return spec(**{**k, **DENSE_REFERENCE, "startnu": 0.0, "gas": "start"})


def dense_file(k: dict) -> Path:
    """A paired run with startnu > 0 begins at nu = startnu from the state the dense reference
    (DENSE_REFERENCE, from the same gas) reached there: its restart file at that nu."""
    return RUNNER.run_dir(dense_reference(k)) / f"restart.load_nu{k['startnu']:.3f}"


def prepare(r: Spec) -> None:
    """A paired run (gas = start) begins its growth from the gas of its N and seed, or (startnu > 0)
    from the dense reference's state at nu = startnu: each made once (runner.make_once), so that
    every method started from it shares the state at its first step."""
    k = r.k
    if k["gas"] != "start":
        return
    d = gas_dir(k)
    cmd = ["bash", str(WRAPPER), str(d), "-var", "N", str(k["N"]), "-var", "seed", str(k["seed"]),
           "-var", "tdis", fmt(k["tdis"]), "-var", "gas", "save", "-var", "stop", "disorder", "-var", "rsteps", "0"]
    runner.make_once(gas_file(k), RUNNER.make_by_command(cmd, d.parent / f"{d.name}.out"), shlex.join(cmd))
    if k["startnu"]:
        ref = dense_reference(k)

        def make() -> None:
            if not RUNNER.execute(ref, quiet=True):
                raise RuntimeError(f"reproduce: the dense reference {ref.id} did not finish")
            RUNNER.reduce(ref)
        runner.make_once(dense_file(k), make, f"the run {ref.id}")


def deck_version() -> int:
    m = re.search(r"^variable deckv\s+equal\s+(\d+)", DECK.read_text(), re.M)
    return int(m.group(1)) if m else 0


# ------------------------------------------------------------------ the studies

SEEDS3 = (4711, 4712, 4713)
SEEDS5 = (4711, 4712, 4713, 4714, 4715)
SEEDS10 = SEEDS5 + (4716, 4717, 4718, 4719, 4720)
GRANULAR_DT = 8e-6   # LAMMPS granular's largest stable fixed step on this scene (see results/speed_accuracy)
# the fast method of the sweeps: dt = t_c/25 as the particles grow, friction springs advanced
# before the force (the only order stable at that dt with Table 2); results/speed_accuracy shows it
# below 0.31 % in e at p >= 50, within the 1 % the comparisons with the paper need
METHOD = dict(spring="before", dtF=25)
# make run's method, the recommendation of results/speed_accuracy (the cheapest method shown below
# 0.3 % in e at p >= 50 on paired runs): a fixed dt = 8e-6 (t_c/28 at a_0), springs first
MAKE_RUN = dict(spring="before", dt=8e-6)
# the map's plastic and size parts (issue 13): dt = t_c/10 as the particles grow, springs first; 3.5x
# fewer steps than make run's method and equal to it on the map's adhesion row within the seeds'
# errors (results/map/cheaper.md)
MAP_FAST = dict(spring="before", dtF=10)


def studies() -> dict[str, list[Spec]]:
    s: dict[str, list[Spec]] = {}
    # the recommended method of results/speed_accuracy (bench/speed_accuracy.py): on paired runs its
    # e(p) is within 0.13 % of the converged reference (dt = t_c/100), 4x cheaper than the paper's dt
    # and spring order (study fig3); in both Coulomb readings: the pair style's default and the net
    # one the paper's numbers follow
    s["default"] = [spec(mu=0.01, mur=0.1, gr=0.2, **MAKE_RUN, coulomb=c,
                         note=f"make run: Fig. 3 parameters at fast growth, dt = 8e-6, coulomb {c}")
                    for c in ("repulsive", "net")]
    # make run's default reading with two more seeds: the scatter that --check allows for
    s["default_seeds"] = [spec(mu=0.01, mur=0.1, gr=0.2, **MAKE_RUN, seed=seed,
                               note="make run's case, another seed (the scatter of reproduce.py --check)")
                          for seed in SEEDS3[1:]]
    # QUICK=1 make run: the same method and readings on 216 spheres at g_r = 2 (seconds)
    s["quick"] = [spec(N=6, mu=1, mur=0.1, gr=2, **MAKE_RUN, coulomb=c, note=f"QUICK=1 make run, coulomb {c}")
                  for c in ("repulsive", "net")]
    s["fig3"] = [spec(mu=0.01, mur=0.1, gr=0.2, note="Fig. 3 parameters, fast growth, the paper's dt"),
                 spec(mu=0.01, mur=0.1, gr=0.02, unload=0.5, gru=0.2,
                      note="Fig. 3: slow growth (the paper's fit); also Fig. 1 (unloading)"),
                 spec(mu=0.01, mur=0.1, gr=0.02, **METHOD, coulomb="net",
                      note="Fig. 3: slow growth, coulomb net, the fast method")]
    s["fig1"] = [spec(mu=mu, mur=mur, gr=gr, unload=0.5, gru=0.2,
                      note="Fig. 1: loading to 0.75, unloading at g_r = -0.2")
                 for mu, mur in ((0.01, 0.1), (1, 0.01)) for gr in (0.2, 0.02)]
    # the slow mu = 1 run with the fast method: ~3 M steps instead of 21.7 M
    s["fig1"].append(spec(mu=1, mur=0.01, gr=0.02, unload=0.5, gru=0.2, **METHOD,
                          note="Fig. 1: slow growth with the fast method (dt = t_c/25, springs first)"))
    top, bottom = [], []
    for mu in (0.01, 0.1, 0.3, 1, 3, 10):
        for seed in (SEEDS3 if mu >= 1 else SEEDS3[:1]):
            top.append(spec(mu=mu, mur=0.1, gr=0.2, seed=seed, note="Fig. 2 top"))
    for mur in (0.01, 0.05, 0.1, 0.2, 0.5, 1):
        for seed in (SEEDS3 if mur >= 0.5 or mur == 0.1 else SEEDS3[:1]):
            bottom.append(spec(mu=1, mur=mur, gr=0.2, seed=seed, note="Fig. 2 bottom"))
    s["fig2mu"], s["fig2mur"] = top, bottom
    # dt/contact (dtF) needs spring=before: with the default order (after) the sliding, rolling and
    # torsion springs of Table 2 are stable only for dt < gamma/k = 2.5e-6 (the pair's guard stops a
    # dtF = 113 run at nu = 0.09, where t_c/113 passes 2.5e-6)
    fig3_fast = dict(mu=0.01, mur=0.1, gr=0.2)
    s["speed"] = ([spec(**fig3_fast, seed=seed, note="speed/accuracy: reference (paper's dt), random-seed scatter")
                   for seed in SEEDS3]
                  + [spec(**fig3_fast, dt=1e-6, note="speed/accuracy: convergence in dt, the default spring update")]
                  + [spec(**fig3_fast, spring="before", dt=dt, note="speed/accuracy: fixed dt, spring update before")
                     for dt in (1e-6, 2e-6, 4e-6, 8e-6)]
                  + [spec(**fig3_fast, spring="before", dtF=F, note="speed/accuracy: dt = t_c/F (dt/contact)")
                     for F in (113, 50, 25)]
                  + [spec(mu=0.01, mur=0.1, gr=gr, note="speed/accuracy: faster growth") for gr in (0.5, 1.0)]
                  + [spec(mu=0.01, mur=0.1, gr=0.5, spring="before", dtF=50,
                          note="speed/accuracy: faster growth and dt = t_c/50")]
                  + [spec(**fig3_fast, **METHOD, N=n, np=np_, note="speed/accuracy: system size")
                     for n, np_ in ((8, 1), (24, 2))])
    s["size"] = [spec(N=24, np=2, mu=0.01, mur=0.1, gr=0.2, note="size check: 8 x 1728 on 2 ranks"),
                 spec(np=2, mu=0.01, mur=0.1, gr=0.2, note="size check: 1728 on 2 ranks")]
    # the same check with the fast method: 6x cheaper
    s["size"] += ([spec(N=24, np=2, **fig3_fast, **METHOD, note="size check, fast method: 8 x 1728 on 2 ranks"),
                   spec(np=2, **fig3_fast, **METHOD, note="size check, fast method: 1728 on 2 ranks")]
                  + [spec(**fig3_fast, **METHOD, seed=seed, note="size check, fast method: random-seed scatter of 1728")
                     for seed in SEEDS3[1:]])
    s["details"] = [spec(mu=0.01, mur=0.1, gr=0.2, gbr=0, note="one detail: no rotational background damping"),
                    spec(mu=1, mur=0.1, gr=0.2, gbr=0, note="one detail: no rotational background damping"),
                    spec(mu=0.01, mur=0.1, gr=0.2, spring="before",
                         note="one detail: friction springs advance before the force (no lag)")]
    for mu in (0.01, 1):
        s["details"] += [spec(mu=mu, mur=0.1, gr=0.2, coulomb="net",
                              note="one detail: adhesion reduces friction (f_N = max(0, f_n))"),
                         spec(mu=mu, mur=0.1, gr=0.2, lever=0.5,
                              note="one detail: rolling/torsion lever arm a/2 (granular, LIGGGHTS)")]
    # the same switches with the fast method (6x cheaper), three seeds each, so that a detail's
    # effect is read off ensemble means against the random-seed scatter; and the mu_r saturation of Fig. 2
    switches = [(dict(gbr=0), "no rotational background damping"),
                (dict(coulomb="net"), "adhesion reduces friction (f_N = max(0, f_n))"),
                (dict(lever=0.5), "rolling/torsion lever arm a/2"),
                (dict(tdis=0.3), "three times longer disordering")]
    s["details_fast"] = [spec(mu=mu, mur=0.1, gr=0.2, seed=seed, **METHOD, **sw, note=f"fast method, one detail: {text}")
                         for mu in (0.01, 1) for sw, text in [({}, "none (Table 2)")] + switches
                         if not (mu == 1 and "tdis" in sw) for seed in SEEDS3]
    s["fig2mur_fast"] = [spec(mu=1, mur=mur, gr=0.2, **METHOD, seed=seed,
                              note="Fig. 2 bottom, fast method") for mur in (0.1, 0.5, 1) for seed in SEEDS3]
    s["fig2mu_fast"] = [spec(mu=mu, mur=0.1, gr=0.2, **METHOD, seed=seed,
                             note="Fig. 2 top, fast method") for mu in (0.01, 0.1, 0.3, 1, 3) for seed in SEEDS3]
    # Fig. 2 once more with the Coulomb limit from the net normal force (coulomb net), the reading
    # of the model under which this project's e(p) and nu_min match the paper's (results/README.md)
    net = dict(gr=0.2, **METHOD, coulomb="net")
    s["fig2_net"] = ([spec(mu=mu, mur=0.1, seed=seed, **net, note="Fig. 2 top, coulomb net, fast method")
                      for mu in (0.01, 0.1, 0.3, 1, 3, 10) for seed in (SEEDS3[:2] if mu >= 1 else SEEDS3[:1])]
                     + [spec(mu=1, mur=mur, seed=seed, **net, note="Fig. 2 bottom, coulomb net, fast method")
                        for mur in (0.01, 0.05, 0.2, 0.5, 1) for seed in (SEEDS3[:2] if mur >= 0.5 else SEEDS3[:1])])
    # speed against accuracy on paired runs (results/speed_accuracy, bench/speed_accuracy.py): for each
    # seed every method starts from the same disordered gas (gas = start), so a method's paired
    # difference to the reference measures the method, not the seed
    paired = dict(mu=0.01, mur=0.1, gas="start")
    before = dict(paired, spring="before")
    s["paired"] = ([spec(**before, dtF=F, seed=seed, note=f"paired: dt = t_c/{F:g}" + (
                        " (the reference)" if F == 100 else " (the reference's halving)" if F == 200 else ""))
                    for F in (100, 25, 50, 15, 10) for seed in SEEDS5]
                   + [spec(**before, dtF=25, gr=gr, seed=seed, note=f"paired: growth g_r = {gr:g}, dt = t_c/25")
                      for gr in (0.5, 1, 2) for seed in SEEDS5]
                   + [spec(**before, dtF=25, N=8, seed=seed, note="paired: 512 spheres, dt = t_c/25") for seed in SEEDS5]
                   + [spec(**before, dt=8e-6, seed=seed, note="paired: fixed dt = 8e-06, springs first") for seed in SEEDS5]
                   + [spec(**before, dtF=200, seed=seed, note="paired: dt = t_c/200 (the reference's halving)")
                      for seed in SEEDS5]
                   + [spec(**paired, model="granular", dt=GRANULAR_DT, seed=seed,
                           note=f"paired: LAMMPS granular (the closest mapping), dt = {GRANULAR_DT:g}")
                      for seed in SEEDS5]
                   # the two most expensive methods on three of the gases (their error is read from nu = 0.5)
                   + [spec(**before, dt=4e-6, seed=seed, note="paired: fixed dt = 4e-06, springs first") for seed in SEEDS3]
                   + [spec(**paired, seed=seed, note="paired: the paper's dt and spring order") for seed in SEEDS3])
    # the same methods from a common dense start: the dense reference's state at nu = 0.5 (p ~ 10),
    # so that the trajectories, which the gas decorrelates, stay paired over p = 20 ... 2000
    dense = dict(before, startnu=0.5)
    # (ten seeds: the dense start resolves a method's bias to about 0.1 % with five, 0.06 % with ten)
    s["paired_dense"] = ([spec(**before, dtF=200, seed=seed, note="the dense start of a seed beyond paired's five")
                          for seed in SEEDS10[5:]]
                         + [spec(**dense, dtF=F, seed=seed, note=f"paired from nu = 0.5: dt = t_c/{F:g}")
                          for seed in SEEDS10 for F in (200, 100, 50, 25, 15, 10)]
                         + [spec(**dense, dt=8e-6, seed=seed, note="paired from nu = 0.5: fixed dt = 8e-06")
                            for seed in SEEDS10]
                         + [spec(**paired, startnu=0.5, seed=seed,
                                 note="paired from nu = 0.5: the paper's dt and spring order") for seed in SEEDS10])
    # the paper's open question (Sec. 3): compressing the box around particles of the final size
    # instead of growing them; the fast method, 3 seeds, both readings (the growth runs: the
    # fig2 fast studies, and the missing ones here)
    s["drivers"] = [spec(mu=mu, mur=mur, gr=0.2, **METHOD, coulomb=c, drive=d, seed=seed,
                         note=f"drivers: {d}, coulomb {c}")
                    for mu, mur in ((0.01, 0.1), (1, 0.1), (0.01, 1), (1, 1)) for c in ("repulsive", "net")
                    for d in ("box", "grow", "stress") for seed in SEEDS3]
    # why the box differs: its particles have the final mass from the start, so the background
    # damping's time m/gamma_b is 13x longer (numax/nu_0) while the packing forms; the box with
    # gamma_b and gamma_br 13x larger has growth's initial damping time throughout
    mass_ratio = round(0.75 / NU0, 2)
    s["drivers_damped"] = [spec(mu=mu, mur=0.1, gr=0.2, **METHOD, drive="box", gb=2e-5 * mass_ratio,
                                gbr=1e-5 * mass_ratio, seed=seed,
                                note=f"drivers: box with the background damping x{mass_ratio:g}")
                           for mu in (0.01, 1) for seed in SEEDS3]
    # tensile strength after consolidation at p_c (the stress servo), unloaded to p = 1, pulled
    # along z at the true strain rate 0.2 with the lateral sides at zero stress; both readings, no
    # adhesion, the strain rate halved, the lateral sides fixed
    pull = dict(mu=1, mur=0.1, gr=0.2, **METHOD, drive="stress", tension=0.2)
    s["tension"] = ([spec(**pull, stargets=f"{pc:g}", coulomb=c, seed=seed, note=f"tension after p_c = {pc:g}, coulomb {c}")
                     for pc in (100, 500, 2000) for c in ("repulsive", "net") for seed in SEEDS3]
                    + [spec(**pull, stargets=f"{pc:g}", kc=0, seed=4711, note=f"tension after p_c = {pc:g}, no adhesion")
                       for pc in (100, 500, 2000)]
                    + [spec(**{**pull, "tension": 0.1}, stargets="500", seed=seed, note="tension, strain rate halved")
                       for seed in SEEDS3]
                    + [spec(**pull, stargets="500", tlateral="fixed", seed=seed, note="tension, lateral sides fixed")
                       for seed in SEEDS3])
    # what the seed paper held fixed (issue 13): adhesion k_c/k_2, the plastic depth phi_f, k_1/k_2
    # (1: no plasticity) and the size distribution, one at a time from Table 2; 3 seeds, both
    # readings, at mu = 1 and mu = 0.01 (mu_r = 0.1). Adhesion with make run's method; the plastic
    # and size parts, each with its own Table-2 point, with MAP_FAST, which the adhesion row shows
    # equal to make run's method within the seeds' errors (map_cheap, results/map/cheaper.md)
    def mapped(note: str, method: dict = MAKE_RUN, **knobs) -> list[Spec]:
        return [spec(mu=mu, mur=0.1, gr=0.2, **method, coulomb=c, seed=seed, **knobs,
                     note=f"map: {note}, mu = {mu:g}, coulomb {c}")
                for mu in (1, 0.01) for c in ("repulsive", "net") for seed in SEEDS3]
    s["map_adhesion"] = [r for kc in (0, 10, 30, 100, 300) for r in mapped(f"k_c/k_2 = {kc / 100:g}", kc=kc)]
    s["map_plastic"] = ([r for phif in (0.01, 0.05, 0.2) for r in mapped(f"phi_f = {phif:g}", MAP_FAST, phif=phif)]
                        + [r for k1 in (20, 50, 100) for r in mapped(f"k_1/k_2 = {k1 / 100:g}", MAP_FAST, k1=k1)])
    s["map_dist"] = [r for dist, w in (("mono", 1), ("uniform", 1.5), ("uniform", 2), ("uniform", 3))
                     for r in mapped(f"{dist} w = {w:g}", MAP_FAST, dist=dist, width=w)]
    s["map"] = list({r.id: r for name in ("map_adhesion", "map_plastic", "map_dist") for r in s[name]}.values())
    # issue 13 part 4, a cheaper path: the adhesion row of the map where it moves e(p) most (mu = 1,
    # Luding 2008's reading) and least (mu = 0.01, coulomb net) again with MAP_FAST (3.5x fewer
    # steps), and the first with 512 spheres (3.4x fewer); each against the map's own points
    # (make run's method, 1728 spheres)
    cheap = [(MAP_FAST, ((1, "repulsive"), (0.01, "net"))), (dict(N=8, **MAKE_RUN), ((1, "repulsive"),))]
    s["map_cheap"] = [spec(mu=mu, mur=0.1, gr=0.2, **method, coulomb=c, seed=seed, kc=kc,
                           note=f"map, cheaper path: k_c/k_2 = {kc / 100:g}, mu = {mu:g}, coulomb {c}")
                      for method, cases in cheap for mu, c in cases for kc in (0, 10, 30, 100, 300) for seed in SEEDS3]
    # the plastic and size parts with make run's method where they ran with it before the switch to
    # MAP_FAST (this VM is 2x slower than the last), and at both ends of those axes at mu = 1 in
    # Luding 2008's reading: the check of MAP_FAST off the adhesion row
    check = dict(mu=1, mur=0.1, gr=0.2, **MAKE_RUN)
    s["map_check"] = ([spec(**check, seed=seed, **knobs, note=f"map check, make run's method: {label}, mu = 1, coulomb repulsive")
                       for label, knobs in (("phi_f = 0.01", dict(phif=0.01)), ("phi_f = 0.2", dict(phif=0.2)),
                                            ("uniform w = 1.5", dict(dist="uniform", width=1.5)),
                                            ("uniform w = 3", dict(dist="uniform", width=3)))
                       for seed in SEEDS3]
                      + [spec(**check, coulomb="net", seed=4711, dist="uniform", width=1.5,
                              note="map check, make run's method: uniform w = 1.5, mu = 1, coulomb net (one seed)")])
    # the physical reference for the growth rate: the paper's slow growth, 3 seeds of the same gases
    s["paired_slow"] = [spec(**before, dtF=25, gr=0.02, seed=seed, note="paired: slow growth g_r = 0.02 (the paper's)")
                        for seed in SEEDS3]
    seen, every = set(), []
    for name in ("default", "default_seeds", "fig3", "fig2mu", "fig2mur", "fig1", "size", "details", "speed", "details_fast",
                 "fig2mur_fast", "fig2mu_fast", "fig2_net", "paired", "paired_slow",
                 "paired_dense", "drivers", "drivers_damped", "tension", "map", "map_cheap", "map_check"):
        for r in s[name]:
            if r.id not in seen:
                seen.add(r.id)
                every.append(r)
    s["all"] = every
    return s


def resolve_targets(targets: list[str]) -> list[Spec]:
    st = studies()
    by_id = {r.id: r for r in st["all"]}
    out: list[Spec] = []
    for t in targets:
        if t in st:
            out += st[t]
        elif t in by_id:
            out.append(by_id[t])
        else:
            m = parse_id(t)
            if m is None:
                raise SystemExit(f"reproduce: unknown run or study {t!r} (studies: {', '.join(st)})")
            out.append(m)
    uniq: dict[str, Spec] = {}
    for r in out:
        uniq.setdefault(r.id, r)
    return list(uniq.values())


def parse_id(rid: str) -> Spec | None:
    """A run id not in any study (e.g. another seed) made into a Spec."""
    m = re.fullmatch(r"mu([\d.e+-]+)_mur([\d.e+-]+)_gr([\d.e+-]+)_N(\d+)_s(\d+)(.*)", rid)
    if not m:
        return None
    kw = dict(mu=float(m[1]), mur=float(m[2]), gr=float(m[3]), N=int(m[4]), seed=int(m[5]))
    np_ = 1
    for part in filter(None, m[6].split("_")):
        if mm := re.fullmatch(r"dtF([\d.e+-]+)", part):
            kw["dtF"] = float(mm[1])
        elif mm := re.fullmatch(r"un([\d.e+-]+?)(?:at([\d.e+-]+))?", part):
            kw["unload"] = float(mm[1])
            if mm[2]:
                kw["gru"] = float(mm[2])
        elif mm := re.fullmatch(r"(numax|dt|gbr|gb|lever|tdis|startnu|kc|tension|width|k1|phif)([\d.e+-]+)", part):
            kw[mm[1]] = float(mm[2])
        elif mm := re.fullmatch(r"stargets([\d.e+-]+)", part):
            kw["stargets"] = mm[1].replace("-", " ")
        elif mm := re.fullmatch(r"(spring)(after|before)|(coulomb)(repulsive|net)|(model)(granular)|(drive)(box|stress)|(gas)(start)|(tlateral)(fixed)|(dist)(uniform|lognormal)",
                                part):
            name = next(g for g in mm.groups()[0::2] if g)
            kw[name] = next(g for g in mm.groups()[1::2] if g)
        elif mm := re.fullmatch(r"np(\d+)", part):
            np_ = int(mm[1])
        else:
            return None
    s = spec(np=np_, **kw)
    return s if s.id == rid else None


# ------------------------------------------------------------------ progress and cost model

def total_work(k: dict, t_now: float) -> tuple[float, float]:
    """(steps done by simulated time t_now, steps of the whole run), from the deck's schedule:
    disordering at dt, growth to numax (dt fixed, or dt/contact: dt grows as a^1.5), unloading."""
    dt0, F = k["dt"], k["dtF"]
    gr, gru = k["gr"], (k["gru"] or k["gr"])
    t1 = k["tdis"]
    t2 = t1 + math.log(k["numax"] / NU0) / (3 * gr)
    t3 = t2 + (math.log(k["numax"] / k["unload"]) / (3 * gru) if k["unload"] else 0.0)
    tc0 = 2.27e-4  # contact duration at a0 (Eq. 3)

    def steps(t: float) -> float:
        w = min(t, t1) / dt0
        if t > t1:
            s = min(t, t2) - t1
            if F:
                d = tc0 / F  # dt(t) = d exp(1.5 gr (t - t1))
                w += (1 - math.exp(-1.5 * gr * s)) / (1.5 * gr * d)
            else:
                w += s / dt0
        if t > t2:
            s = min(t, t3) - t2
            if F:
                d = tc0 / F * math.exp(1.5 * gr * (t2 - t1))
                w += (math.exp(1.5 * gru * s) - 1) / (1.5 * gru * d)
            else:
                w += s / dt0
        return w

    return steps(t_now), steps(t3)


def figures(extra: list[Spec] = ()) -> list[Path]:
    """results/figures/ (Figs. 1-3 of the paper, the detail and sweep studies) from the committed
    results that exist: which runs go into which panel is the studies' business (here), drawing,
    provenance and captions the analysis package's (luding_analysis.presentation.study_figures)."""
    from luding_analysis.presentation.study_figures import Panel, Series, study_figure
    from luding_analysis.studies.ensembles import drivers_report
    from luding_analysis.studies.sensitivity import map_report
    from luding_analysis.studies.tension import tension_report

    st = studies()
    have = lambda r: (result_dir(r) / "run.json").is_file()  # noqa: E731
    out = RUNNER.results / "figures"
    made: list[Path] = []
    names = {"mu": "μ", "mur": "μ_r"}

    def draw(panels: list[Panel], stem: str, caption: str, size=(5.5, 4.5)) -> None:
        if any(s.runs for p in panels for s in p.series):
            made.extend(study_figure(panels, out, stem, caption, size))

    # Fig. 1: p d/k against nu, loading and unloading
    rs = [r for r in st["fig1"] if have(r)]
    panels = []
    for mu, mur in ((0.01, 0.1), (1, 0.01)):
        series = [Series(f"g_r = {fmt(r.k['gr'])}" + (" (dt = t_c/25)" if r.k["dtF"] else ""), [result_dir(r)],
                         ("C1" if r.k["dtF"] else "C3") if r.k["gr"] < 0.1 else "C2")
                  for r in rs if (r.k["mu"], r.k["mur"]) == (mu, mur)]
        panels.append(Panel(f"μ = {fmt(mu)}, μ_r = {fmt(mur)}", series, kind="pdk"))
    draw(panels, "fig1_pdk_nu", "Fig. 1 of the paper: p d/k against ν on loading (solid) and unloading at "
         "g_r = −0.2 (dashed).", (5, 4))

    # Fig. 2: e(p) sweeps, all seeds of a value in one colour
    for study, key, title in (("fig2mu", "mu", "μ_r = 0.1, g_r = 0.2"), ("fig2mur", "mur", "μ = 1, g_r = 0.2")):
        rs = [r for r in st[study] if have(r)]
        series = []
        for i, v in enumerate(sorted({r.k[key] for r in rs})):
            group = [result_dir(r) for r in rs if r.k[key] == v]
            series.append(Series(f"{names[key]} = {fmt(v)}" + (f" ({len(group)} seeds)" if len(group) > 1 else ""),
                                 group, f"C{i}"))
        draw([Panel(f"Fig. 2: {title}, E_k/E_p < 0.1", series)], f"fig2_{'top_mu' if key == 'mu' else 'bottom_mur'}",
             f"Fig. 2 of the paper: e against p for {names[key]} swept ({title}); quasi-static states only.", (6, 4.5))

    # Fig. 3: the Fig.-3 parameters with their two-branch fits and the paper's
    rs = list({r.id: r for r in [r for r in st["fig3"] + st["default"] + list(extra) if have(r)]}.values())
    draw([Panel("Fig. 3: μ = 0.01, μ_r = 0.1 (lines: two-branch Bauer fits)",
                [Series(r.id, [result_dir(r)], f"C{i}", fits=True) for i, r in enumerate(rs)], paper=True)],
         "fig3_bauer", "Fig. 3 of the paper: e against p with each run's two-branch Bauer fits (drawn where the "
         "run determines them) and the paper's branches.", (6.5, 4.8))

    # one model detail switched at a time, against the Table-2 runs (all seeds) at the same mu
    rs = [r for r in st["details"] if have(r)]
    panels = []
    for mu in (0.01, 1.0):
        base = [result_dir(r) for r in st["all"] if have(r) and r.np == 1
                and r.k == {**DEFAULTS, "mu": mu, "mur": 0.1, "seed": r.k["seed"]}]
        series = [Series(f"Table 2 ({len(base)} seeds)", base, "0.6")]
        series += [Series(r.note.replace("one detail: ", ""), [result_dir(r)], f"C{i}")
                   for i, r in enumerate(x for x in rs if x.k["mu"] == mu)]
        panels.append(Panel(f"μ = {fmt(mu)}, μ_r = 0.1, g_r = 0.2: one model detail at a time", series,
                            paper=mu == 0.01))
    if rs:
        draw(panels, "details_e_p", "One model detail switched at a time against Table 2 (paper's Δt).")

    # ensemble means (3 seeds) of the fast method: one detail switched, and the Fig. 2 sweeps
    for study, values, key, label in (("details_fast", (0.01, 1.0), "mu", lambda r: r.note.split(": ", 1)[-1]),
                                      ("fig2mur_fast", (1.0,), "mu", lambda r: f"μ_r = {fmt(r.k['mur'])}"),
                                      ("fig2mu_fast", (0.1,), "mur", lambda r: f"μ = {fmt(r.k['mu'])}")):
        rs = [r for r in st[study] if have(r)]
        panels = []
        for v in values:
            groups: dict[str, list[Path]] = {}
            for r in rs:
                if r.k[key] == v:
                    groups.setdefault(label(r), []).append(result_dir(r))
            panels.append(Panel(f"{names[key]} = {fmt(v)}, g_r = 0.2, dt = t_c/25, springs first",
                                [Series(n, g, f"C{i}") for i, (n, g) in enumerate(groups.items())], kind="mean"))
        if rs:
            draw(panels, f"{study}_e_p", f"Study {study}: e(p) averaged over random seeds (band: ±1 std), make run's "
                 "method.")
    # the studies' tables and figures (luding_analysis.studies: ensembles, tension, sensitivity)
    made += drivers_report(as_data(st["drivers"]), RUNNER.results / "drivers")
    made += tension_report(as_data(st["tension"]), RUNNER.results / "tension")
    made += map_report({name: as_data(rs) for name, rs in st.items()}, RUNNER.results / "map", DEFAULTS, MAKE_RUN["dt"])
    return made


def as_data(rs: list[Spec]) -> list[tuple[dict, Path]]:
    """Runs as the studies' reports take them: each run's knobs and its result folder."""
    return [(r.k, result_dir(r)) for r in rs]


# ------------------------------------------------------------------ table of all results

def table(out: Path | None = None) -> Path:
    """results/table.md from every committed result (luding_analysis.jobs.results)."""
    from luding_analysis.jobs.results import write_table
    return write_table(RUNNER.results, out)


# ------------------------------------------------------------------ the driver

# the driver of this catalogue's runs, handed the catalogue as the runner takes it (runner.Catalogue),
# with what in.compress's run folders say (luding_analysis.io.deck_runs)
RUNNER = runner.Runner(runner.Catalogue(
    root=ROOT, script=Path(__file__).resolve(), wrapper=WRAPPER, deck=COMPRESS_RUNS, defaults=DEFAULTS, doc=__doc__,
    resolve_targets=resolve_targets, run=lambda knobs, np: spec(np=np, **knobs), deck_version=deck_version,
    total_work=total_work, figures=figures, prepare=prepare))
# what the driver does with a run, under the names this script has always had
is_done, run_dir, result_dir, reduce, check = (COMPRESS_RUNS.is_done, RUNNER.run_dir, RUNNER.result_dir,
                                               RUNNER.reduce, RUNNER.check)

if __name__ == "__main__":
    sys.exit(RUNNER.main())
