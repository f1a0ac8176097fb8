#!/usr/bin/env python3
"""Reproduce the paper's runs: run any subset, skip what is current, resume what was killed,
reduce each run into results/<run>/, check a committed result, write a Slurm job array.

    inputs/reproduce.py --list [TARGET ...]          runs and their state
    inputs/reproduce.py TARGET ... [--jobs J]         run (skip current, resume killed), then reduce
    inputs/reproduce.py --check RUN [--check-numax NU] rerun a prefix of RUN (to NU), compare with results/RUN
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
This file is the catalogue of inputs/in.compress: its runs (Spec), the deck's cost model and which
runs go into which figure.  The deck's knobs, their defaults and the run ids are its schema,
luding_analysis.io.decks.COMPRESS; the studies are data, inputs/studies.toml (read by
luding_analysis.studies.catalogue).  The driver itself (running,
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

from luding_analysis.io.decks import COMPRESS, deck_numbers, fmt
from luding_analysis.io.deck_runs import COMPRESS_RUNS
from luding_analysis.jobs import runner
from luding_analysis.physics.paper import EKEP_MAX
from luding_analysis.physics.stability import contact_duration
from luding_analysis.studies.catalogue import read_catalogue

ROOT = Path(__file__).resolve().parents[1]
DECK = ROOT / "inputs" / "in.compress"
WRAPPER = ROOT / "inputs" / "run_compress.sh"
# the studies, their methods and seeds: data in inputs/studies.toml, checked against the schema as read
STUDIES = read_catalogue(ROOT / "inputs" / "studies.toml")
METHOD, MAKE_RUN, MAP_FAST = (STUDIES.methods[m] for m in ("METHOD", "MAKE_RUN", "MAP_FAST"))

# a run's knobs of inputs/in.compress and their deck defaults: the deck's schema, where its knobs,
# run ids and provenance names are declared (luding_analysis.io.decks.COMPRESS)
DEFAULTS = dict(COMPRESS.defaults)
NU0 = 4 / 3 * math.pi * 5e-4 ** 3 / (0.025 / 12) ** 3   # start volume fraction (independent of N)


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
        return COMPRESS.run_id(self.k, self.np)

    def vars(self) -> list[str]:
        out = []
        for name, v in self.knobs:
            if v != DEFAULTS[name] and COMPRESS.by_name[name].deck:   # startnu: the catalogue's, it picks the gasfile
                out += ["-var", name, fmt(v)]
        if self.k["gas"] == "start":
            out += ["-var", "gasfile", str(dense_file(self.k) if self.k["startnu"] else gas_file(self.k))]
        return out

    def key(self) -> dict:
        """What makes a result current: the knobs that change the physics, the deck version and
        the version of its contact model's file."""
        return {"knobs": {n: v for n, v in self.knobs}, "np": self.np, "deck_version": deck_version(),
                "contact_version": contact_version(self.k)}

    def expected_steps(self) -> float:
        return total_work(self.k, 1e9)[1]


def spec(np: int = 1, note: str = "", **kw) -> Spec:
    k = dict(DEFAULTS)
    for name, v in kw.items():
        if name not in k:
            raise KeyError(name)
        k[name] = COMPRESS.by_name[name].type(v)
    return Spec(tuple(sorted(k.items())), np, note)


# ------------------------------------------------------------------ paired runs

def gas_dir(k: dict) -> Path:
    """Where the disordered gas of a paired run lives: one per N, seed and disordering time,
    made by the deck's stage 1 with its defaults (whatever method the runs that start from it use)."""
    name = f"gas_N{k['N']}_s{k['seed']}" + (f"_tdis{fmt(k['tdis'])}" if k["tdis"] != DEFAULTS["tdis"] else "")
    return RUNNER.runs / name


def gas_file(k: dict) -> Path:
    return gas_dir(k) / "restart.gas"


# the method whose state at nu = startnu is the common dense start of paired runs (studies.toml)
DENSE_REFERENCE = STUDIES.methods["DENSE_REFERENCE"]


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


def contact_version(k: dict) -> int:
    """The version of the run's contact model file, inputs/contact_<model>.in (1 where it names
    none): raised there when that model's physics changes, so that only its runs go stale."""
    text = (DECK.parent / f"contact_{k['model']}.in").read_text()
    m = re.search(r"^variable contactv\s+equal\s+(\d+)", text, re.M)
    return int(m.group(1)) if m else 1


# ------------------------------------------------------------------ the studies

def studies() -> dict[str, list[Spec]]:
    """Every study of inputs/studies.toml, and all, as Specs (luding_analysis.studies.catalogue)."""
    return {name: [spec(np=r.np, note=r.note, **r.knobs) for r in runs]
            for name, runs in STUDIES.studies().items()}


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
    """A run id not in any study (e.g. another seed) made into a Spec; None for what is no run id
    (the schema's parser: luding_analysis.io.decks)."""
    got = COMPRESS.parse_id(rid)
    return None if got is None else spec(np=got[1], **got[0])


# ------------------------------------------------------------------ progress and cost model

# the contact duration of two spheres of radius a0 with Table 2's k2 and gamma_n (Eq. 3), what
# dt/contact's dt = t_c/dtF starts from: from inputs/table2.in, so the cost model follows the deck
T2 = deck_numbers(ROOT / "inputs" / "table2.in")
TC0 = contact_duration(T2["k2"], T2["gn"], T2["rho"] * 4 / 3 * math.pi * T2["a0"] ** 3 / 2)


def total_work(k: dict, t_now: float) -> tuple[float, float]:
    """(steps done by simulated time t_now, steps of the whole run), from the deck's schedule:
    disordering at dt, growth to numax (dt fixed, or dt/contact: dt grows as a^1.5), unloading."""
    dt0, F = k["dt"], k["dtF"]
    gr, gru = k["gr"], (k["gru"] or k["gr"])
    t1 = k["tdis"]
    t2 = t1 + math.log(k["numax"] / NU0) / (3 * gr)
    t3 = t2 + (math.log(k["numax"] / k["unload"]) / (3 * gru) if k["unload"] else 0.0)
    tc0 = TC0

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
    from luding_analysis.studies.ladder import ladder_report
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
        draw([Panel(f"Fig. 2: {title}, E_k/E_p < {EKEP_MAX:g}", series)], f"fig2_{'top_mu' if key == 'mu' else 'bottom_mur'}",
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
            draw(panels, f"{study}_e_p", f"Study {study}: e(p) averaged over random seeds (band: ±1 std), the fast "
                 "method.")
    # the studies' tables and figures (luding_analysis.studies: ensembles, tension, sensitivity)
    made += drivers_report(as_data(st["drivers"]), RUNNER.results / "drivers")
    made += tension_report(as_data(st["tension"]), RUNNER.results / "tension")
    made += map_report({name: as_data(rs) for name, rs in st.items()}, RUNNER.results / "map", DEFAULTS, MAKE_RUN["dt"])
    made += ladder_report(as_data(st["ladder"] + st["ladder_tension"]), RUNNER.results / "ladder",
                          plates=RUNNER.results / "plates", drum=RUNNER.results / "drum",
                          hopper=RUNNER.results / "hopper")
    return made


def as_data(rs: list[Spec]) -> list[tuple[dict, Path]]:
    """Runs as the studies' reports take them: each run's knobs and its result folder."""
    return [(r.k, result_dir(r)) for r in rs]


# ------------------------------------------------------------------ table of all results

def table(out: Path | None = None) -> Path:
    """results/table.md from every committed result (luding_analysis.jobs.results)."""
    from luding_analysis.jobs.results import write_table
    return write_table(RUNNER.results, out)


# ------------------------------------------------------------------ the record's generated files

def index(out: Path | None = None) -> list[Path]:
    """results/index.csv (or out): every kept run of the catalogue with the studies it belongs to."""
    from luding_analysis.jobs.record import IndexRow, knobs_text, write_index

    st = studies()
    member: dict[str, list[str]] = {}
    for name, rs in st.items():
        if name != "all":
            for r in rs:
                member.setdefault(r.id, []).append(name)
    rows = [IndexRow(r.id, tuple(member.get(r.id, ())), r.np, knobs_text(r.k, DEFAULTS), RUNNER.state(r))
            for r in st["all"] if (result_dir(r) / "run.json").is_file()]
    return [write_index(rows, RUNNER.results, out or RUNNER.results / "index.csv")]


def curves() -> list[Path]:
    """results/<folder>/curves.csv.gz: the quasi-static e(p) of the runs each study folder reads."""
    from luding_analysis.jobs.record import write_study_curves

    st = studies()
    made = []
    for folder, names in STUDIES.folders.items():
        runs = {r.id: result_dir(r) for name in names for r in st[name] if (result_dir(r) / "run.json").is_file()}
        made.append(write_study_curves(list(runs.items()), RUNNER.results / folder / "curves.csv.gz"))
    return made


# ------------------------------------------------------------------ the driver

# the driver of this catalogue's runs, handed the catalogue as the runner takes it (runner.Catalogue),
# with what in.compress's run folders say (luding_analysis.io.deck_runs)
RUNNER = runner.Runner(runner.Catalogue(
    root=ROOT, script=Path(__file__).resolve(), wrapper=WRAPPER, deck=COMPRESS_RUNS, defaults=DEFAULTS, doc=__doc__,
    resolve_targets=resolve_targets, run=lambda knobs, np: spec(np=np, **knobs), deck_version=deck_version, contact_version=contact_version,
    total_work=total_work, figures=figures, prepare=prepare, index=index, curves=curves))
# what the driver does with a run, under the names this script has always had
is_done, run_dir, result_dir, reduce, check = (COMPRESS_RUNS.is_done, RUNNER.run_dir, RUNNER.result_dir,
                                               RUNNER.reduce, RUNNER.check)

if __name__ == "__main__":
    sys.exit(RUNNER.main())
