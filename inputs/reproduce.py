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

TARGET is a run id (see --list all) or a study: default, fig1, fig2mu, fig2mur, fig3, size, details, speed, details_fast,
fig2mur_fast, fig2mu_fast, fig2_net, all.
A run is current when results/<run>/run.json holds the same key (the run's knobs and the deck's
version); it is resumable when runs/<run>/ holds restart files and its log does not say done.
Also: `make reproduce ARGS="fig2mu --jobs 2"`.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import re
import shlex
import shutil
import subprocess
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from luding_analysis import machine
from luding_analysis.tables import read_csv

ROOT = Path(__file__).resolve().parents[1]
DECK = ROOT / "inputs" / "in.compress"
WRAPPER = ROOT / "inputs" / "run_compress.sh"
RUNS = Path(os.environ.get("LUDING_RUNS", ROOT / "runs"))
RESULTS = Path(os.environ.get("LUDING_RESULTS", ROOT / "results"))

# knobs of inputs/in.compress and their deck defaults
DEFAULTS = {"N": 12, "mu": 1.0, "mur": 0.1, "gr": 0.2, "numax": 0.75, "unload": 0.0, "gru": 0.0,
            "dt": 2e-6, "dtF": 0.0, "seed": 4711, "gb": 2e-5, "gbr": 1e-5, "spring": "after",
            "coulomb": "repulsive", "lever": 1.0, "tdis": 0.1}
NU0 = 4 / 3 * math.pi * 5e-4 ** 3 / (0.025 / 12) ** 3   # start volume fraction (independent of N)


# knobs named in a run id by name and value when they differ from the default, in this order
SUFFIX_KNOBS = ("numax", "dt", "gb", "gbr", "spring", "coulomb", "lever", "tdis")


def fmt(v: float | str) -> str:
    return v if isinstance(v, str) else f"{v:g}"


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
                s += f"_{name}{fmt(k[name])}"
        if self.np > 1:
            s += f"_np{self.np}"
        return s

    def vars(self) -> list[str]:
        out = []
        for name, v in self.knobs:
            if v != DEFAULTS[name]:
                out += ["-var", name, fmt(v)]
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


def deck_version() -> int:
    m = re.search(r"^variable deckv\s+equal\s+(\d+)", DECK.read_text(), re.M)
    return int(m.group(1)) if m else 0


# ------------------------------------------------------------------ the studies

SEEDS3 = (4711, 4712, 4713)
# make run's method, the recommendation of results/speed_accuracy: dt = t_c/25 as the particles
# grow, friction springs advanced before the force (the only order stable at that dt with Table 2)
METHOD = dict(spring="before", dtF=25)


def studies() -> dict[str, list[Spec]]:
    s: dict[str, list[Spec]] = {}
    # the recommended method of results/speed_accuracy (bench/speed_accuracy.py): e(p) within the
    # random-seed scatter of the paper's dt, 6x cheaper; the paper's dt and spring order: study fig3
    # in both Coulomb readings: the pair style's default and the net one the paper's numbers follow
    s["default"] = [spec(mu=0.01, mur=0.1, gr=0.2, **METHOD, coulomb=c,
                         note=f"make run: Fig. 3 parameters at fast growth, dt = t_c/25, coulomb {c}")
                    for c in ("repulsive", "net")]
    # QUICK=1 make run: the same method and readings on 216 spheres at g_r = 2 (seconds)
    s["quick"] = [spec(N=6, mu=1, mur=0.1, gr=2, **METHOD, coulomb=c, note=f"QUICK=1 make run, coulomb {c}")
                  for c in ("repulsive", "net")]
    s["fig3"] = [spec(mu=0.01, mur=0.1, gr=0.2, note="Fig. 3 parameters, fast growth, the paper's dt"),
                 spec(mu=0.01, mur=0.1, gr=0.02, unload=0.5, gru=0.2,
                      note="Fig. 3: slow growth (the paper's fit); also Fig. 1 (unloading)"),
                 spec(mu=0.01, mur=0.1, gr=0.02, **METHOD, coulomb="net",
                      note="Fig. 3: slow growth, coulomb net, make run's method")]
    s["fig1"] = [spec(mu=mu, mur=mur, gr=gr, unload=0.5, gru=0.2,
                      note="Fig. 1: loading to 0.75, unloading at g_r = -0.2")
                 for mu, mur in ((0.01, 0.1), (1, 0.01)) for gr in (0.2, 0.02)]
    # the slow mu = 1 run with make run's method: ~3 M steps instead of 21.7 M
    s["fig1"].append(spec(mu=1, mur=0.01, gr=0.02, unload=0.5, gru=0.2, **METHOD,
                          note="Fig. 1: slow growth with make run's method (dt = t_c/25, springs first)"))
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
    # the same check with make run's method: 6x cheaper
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
    # the same switches with make run's method (6x cheaper), three seeds each, so that a detail's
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
    seen, every = set(), []
    for name in ("default", "fig3", "fig2mu", "fig2mur", "fig1", "size", "details", "speed", "details_fast",
                 "fig2mur_fast", "fig2mu_fast", "fig2_net"):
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
        elif mm := re.fullmatch(r"(numax|dt|gbr|gb|lever|tdis)([\d.e+-]+)", part):
            kw[mm[1]] = float(mm[2])
        elif mm := re.fullmatch(r"(spring)(after|before)|(coulomb)(repulsive|net)", part):
            kw[mm[1] or mm[3]] = mm[2] or mm[4]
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


THERMO = re.compile(r"^\s*(\d+)\s+([-+.\deE]+)\s+([-+.\deE]+)\s+([-+.\deE]+)\s+([-+.\deEnaif]+)(\s+\S+){8}\s*$")


def last_thermo(log: Path) -> tuple[int, float, float, float] | None:
    """(step, time, nu, p) of the log's last thermo line."""
    try:
        with open(log, "rb") as f:
            f.seek(0, 2)
            f.seek(max(0, f.tell() - 20000))
            tail = f.read().decode(errors="replace").splitlines()
    except OSError:
        return None
    for line in reversed(tail[:-1] if tail and not tail[-1].endswith("\n") else tail):
        m = THERMO.match(line)
        if m:
            try:
                return int(m[1]), float(m[2]), float(m[3]), float(m[5])
            except ValueError:
                continue
    return None


def hms(s: float) -> str:
    if not math.isfinite(s) or s < 0:
        return "--:--"
    s = int(round(s))
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}" if s >= 3600 else f"{s // 60}:{s % 60:02d}"


class Progress(threading.Thread):
    """Prints `[run] nu p elapsed ETA` while LAMMPS runs (a line every `every` seconds;
    one rewritten line on a terminal, unless other runs print beside it)."""

    def __init__(self, r: Spec, log: Path, every: float = 10.0, stream=sys.stdout, alone: bool = True):
        super().__init__(daemon=True)
        self.r, self.log, self.every, self.stream = r, log, every, stream
        self.stop = threading.Event()
        self.t0 = time.time()
        th = last_thermo(log)   # a resumed run starts where its log ends
        self.w0: float = total_work(r.k, th[1])[0] if th else 0.0
        self.tty = stream.isatty() and alone

    def line(self) -> str | None:
        th = last_thermo(self.log)
        if th is None:
            return None
        step, t, nu, p = th
        done, total = total_work(self.r.k, t)
        el = time.time() - self.t0
        rate = (done - self.w0) / el if el > 0 else 0
        eta = (total - done) / rate if rate > 0 else float("nan")
        return (f"[{self.r.id}] nu = {nu:.4f}  p = {p:.4g}  step {step}  t = {t:.3f}  "
                f"elapsed {hms(el)}  ETA {hms(eta)}  ({100 * min(done / total, 1):.0f} %)")

    def run(self) -> None:
        while not self.stop.wait(self.every):
            self.emit()

    def emit(self, final: bool = False) -> None:
        s = self.line()
        if s is None:
            return
        if self.tty:
            self.stream.write("\r" + s[:200].ljust(120) + ("\n" if final else ""))
        else:
            self.stream.write(s + "\n")
        self.stream.flush()


# ------------------------------------------------------------------ state of a run

def run_dir(r: Spec) -> Path:
    return RUNS / r.id


def result_dir(r: Spec) -> Path:
    return RESULTS / r.id


def is_done(d: Path) -> bool:
    log = d / "log.lammps"
    return log.is_file() and "compress: done at nu" in log.read_text(errors="replace")


def restart_files(d: Path) -> list[Path]:
    return sorted(d.glob("restart.load.*")) + sorted(d.glob("restart.unload.*")) + \
        ([d / "restart.numax"] if (d / "restart.numax").is_file() else [])


def is_current(r: Spec) -> bool:
    f = result_dir(r) / "run.json"
    if not f.is_file():
        return False
    try:
        key = json.loads(f.read_text())["key"]
    except (OSError, ValueError, KeyError):
        return False
    # knobs added to the deck later have their defaults in results written before
    knobs = {**DEFAULTS, **key.get("knobs", {})}
    return (knobs == r.k and key.get("np") == r.np and key.get("deck_version") == deck_version())


def state(r: Spec) -> str:
    if is_current(r):
        return "current"
    if (result_dir(r) / "run.json").is_file():
        return "stale"
    d = run_dir(r)
    if running_pid(d):
        th = last_thermo(d / "log.lammps")
        return "running" + (f" (nu = {th[2]:.4f})" if th else "")
    if is_done(d):
        return "done, not reduced"
    if restart_files(d):
        th = last_thermo(d / "log.lammps")
        return f"resumable (restart files; log at nu = {th[2]:.4f})" if th else "resumable"
    if d.exists():
        return "started, no restart file"
    return "not run"


def running_pid(d: Path) -> int | None:
    """The wrapper's pid when another process is running this run now."""
    try:
        pid = int((d / "running.pid").read_text().split()[0])
        os.kill(pid, 0)
        stat = Path(f"/proc/{pid}/stat")
        if stat.exists():   # a zombie, or the pid taken by another program, is not the run
            if stat.read_text().rsplit(")", 1)[1].split()[0] in "ZX":
                return None
            if "run_compress" not in Path(f"/proc/{pid}/cmdline").read_bytes().decode(errors="replace"):
                return None
        return pid
    except (OSError, ValueError, IndexError):
        return None


def prune_restarts(d: Path, keep: int = 2) -> None:
    for stage in ("load", "unload"):
        files = sorted(d.glob(f"restart.{stage}.*"), key=lambda p: int(p.suffix[1:]) if p.suffix[1:].isdigit() else -1)
        for f in files[:-keep]:
            f.unlink(missing_ok=True)
    if (d / "restart.numax").is_file():
        for f in d.glob("restart.load.*"):
            f.unlink(missing_ok=True)


# ------------------------------------------------------------------ running

def lammps_command(r: Spec, out: Path, resume: bool, rsteps: int | None = None, extra: list[str] = ()) -> list[str]:
    cmd = ["bash", str(WRAPPER), str(out)] + (["--np", str(r.np)] if r.np > 1 else [])
    cmd += r.vars()
    if rsteps is not None:
        cmd += ["-var", "rsteps", str(rsteps)]
    cmd += list(extra)
    if resume:
        cmd.append("--resume")
    return cmd


def default_rsteps(r: Spec) -> int:
    # about a minute or two of wall time between restart files on one core (LUDING_RSTEPS overrides)
    if os.environ.get("LUDING_RSTEPS"):
        return int(os.environ["LUDING_RSTEPS"])
    return max(20000, int(200000 * (12 / r.k["N"]) ** 3 * r.np))


def execute(r: Spec, progress_every: float = 10.0, quiet: bool = False, alone: bool = True) -> bool:
    """Run (or resume) r into runs/<id>; True when the deck finished."""
    d = run_dir(r)
    owner = running_pid(d)
    if owner:
        print(f"[reproduce] {r.id}: running already (pid {owner}), skipped", flush=True)
        return False
    if not d.exists():
        seed_unloading(r)
    resume = bool(restart_files(d)) and not is_done(d)
    if not resume and d.exists() and not is_done(d):
        shutil.rmtree(d)     # started, but nothing to resume from: start again
    if is_done(d):
        return True
    d.mkdir(parents=True, exist_ok=True)
    cmd = lammps_command(r, d, resume, default_rsteps(r))
    seg = {"start": time.strftime("%Y-%m-%dT%H:%M:%S"), "resume": resume, "command": shlex.join(cmd),
           "host": platform.node(), "cores": os.cpu_count(), "np": r.np}
    th0 = last_thermo(d / "log.lammps") if resume else None
    print(f"[reproduce] {'resume' if resume else 'start '} {r.id}" + (f" at step {th0[0]}" if th0 else ""), flush=True)
    t0 = time.time()
    prog = None if quiet else Progress(r, d / "log.lammps", progress_every, alone=alone)
    with open(d / "wrapper.out", "a") as wout:
        proc = subprocess.Popen(cmd, cwd=ROOT, stdout=wout, stderr=subprocess.STDOUT)
        (d / "running.pid").write_text(f"{proc.pid}\n")
        if prog:
            prog.start()
        try:
            while proc.poll() is None:
                time.sleep(2)
                prune_restarts(d)
        except KeyboardInterrupt:
            proc.terminate()
            proc.wait()
            raise
        finally:
            if prog:
                prog.stop.set()
                prog.emit(final=True)
    (d / "running.pid").unlink(missing_ok=True)
    prune_restarts(d)
    th1 = last_thermo(d / "log.lammps")
    seg.update(wall_s=round(time.time() - t0, 1), rc=proc.returncode,
               steps_from=th0[0] if th0 else 0, steps_to=th1[0] if th1 else None)
    segs = d / "segments.json"
    allsegs = json.loads(segs.read_text()) if segs.is_file() else []
    allsegs.append(seg)
    segs.write_text(json.dumps(allsegs, indent=1) + "\n")
    ok = proc.returncode == 0 and is_done(d)
    if not ok:
        print(f"[reproduce] {r.id}: LAMMPS stopped (rc {proc.returncode}); see {d}/wrapper.out and log.lammps;"
              f" run again to resume", flush=True)
    return ok


def seed_unloading(r: Spec) -> bool:
    """A run with unloading whose loading run (the same knobs without unloading) is done starts
    from that run's restart.numax: the loading branch is the same trajectory, only unloading is new."""
    k = r.k
    if not k["unload"]:
        return False
    parent = Spec(tuple(sorted({**k, "unload": 0.0, "gru": 0.0}.items())), r.np, "")
    pd, d = run_dir(parent), run_dir(r)
    if not (is_done(pd) and (pd / "restart.numax").is_file() and (pd / "restart.numax.step").is_file()):
        return False
    d.mkdir(parents=True)
    for name in ("log.lammps", "restart.numax", "restart.numax.step", "segments.json"):
        if (pd / name).is_file():
            shutil.copy(pd / name, d / name)
    for f in pd.glob("dump.*.lammpstrj"):
        shutil.copy(f, d / f.name)
    prov = json.loads((pd / "provenance.json").read_text())
    prov["params"].update(unload=k["unload"], g_r_unload=k["gru"] or k["gr"])
    prov["seeded_from"] = {"run": parent.id, "restart": "restart.numax",
                           "note": "loading copied from that run; unloading resumed from its restart.numax"}
    (d / "provenance.json").write_text(json.dumps(prov, indent=2) + "\n")
    # the log ends with the loading run's last words: unloading continues it
    log = (d / "log.lammps").read_text()
    (d / "log.lammps").write_text(log.replace("compress: done at nu", "compress: loading done at nu"))
    print(f"[reproduce] {r.id}: loading taken from {parent.id}, unloading resumes from its restart.numax", flush=True)
    return True


def reduce(r: Spec, fit: bool = True) -> Path:
    """runs/<id> -> results/<id> (luding_analysis.results owns the layout), with run.json naming
    the run's knobs, deck version, segments and machine."""
    from luding_analysis.results import reduce_run

    d = run_dir(r)
    prune_restarts(d)
    segs = json.loads((d / "segments.json").read_text()) if (d / "segments.json").is_file() else []
    info = {"id": r.id, "note": r.note, "key": r.key(), "np": r.np, "segments": segs,
            "machine": {"host": platform.node(), "cpu": machine.cpu_model(), "cores": os.cpu_count()},
            "reduced": time.strftime("%Y-%m-%dT%H:%M:%S")}
    if segs:   # else the wall time LAMMPS reports
        info["wall_s"] = round(sum(s.get("wall_s", 0) for s in segs), 1)
    return reduce_run(d, result_dir(r), info, fit)


def figures(extra: list[Spec] = ()) -> list[Path]:
    """results/figures/ (Figs. 1-3 of the paper, the detail and sweep studies) from the committed
    results that exist: which runs go into which panel is the studies' business (here), drawing,
    provenance and captions the analysis package's (luding_analysis.study_figures)."""
    from luding_analysis.study_figures import Panel, Series, study_figure

    st = studies()
    have = lambda r: (result_dir(r) / "run.json").is_file()  # noqa: E731
    out = RESULTS / "figures"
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

    # ensemble means (3 seeds) of make run's method: one detail switched, and the Fig. 2 sweeps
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
    return made


def run_all(rs: list[Spec], jobs: int, force: bool = False, progress_every: float = 10.0) -> int:
    todo = []
    for r in rs:
        if is_current(r) and not force:
            print(f"[reproduce] {r.id}: current, skipped ({result_dir(r)})")
            continue
        if is_done(run_dir(r)) and not force:
            print(f"[reproduce] {r.id}: run done, reducing")
            reduce(r)
            continue
        todo.append(r)
    if not todo:
        return 0
    cores = os.cpu_count() or 1
    failed = 0
    lock = threading.Lock()
    running = {"cores": 0}
    cv = threading.Condition(lock)

    def worker(r: Spec) -> None:
        nonlocal failed
        try:
            ok = execute(r, progress_every, quiet=False, alone=limit <= r.np)
            if ok:
                print(f"[reproduce] {r.id}: done, reduced into {reduce(r)}", flush=True)
            else:
                failed += 1
        finally:
            with cv:
                running["cores"] -= r.np
                cv.notify_all()

    threads = []
    limit = max(1, min(jobs, cores))
    for r in todo:
        with cv:
            while running["cores"] > 0 and running["cores"] + r.np > limit:
                cv.wait()
            running["cores"] += r.np
        t = threading.Thread(target=worker, args=(r,))
        t.start()
        threads.append(t)
    for t in threads:
        t.join()
    return 1 if failed else 0


# ------------------------------------------------------------------ --check

def window_means(nu, p, phase, edges) -> list[float]:
    """Mean p of the loading lines in each nu window [edges[k], edges[k+1]) (NaN with < 3 lines)."""
    import numpy as np
    load = np.asarray(phase) == 1
    out = []
    for a, b in zip(edges[:-1], edges[1:]):
        m = load & (nu >= a) & (nu < b)
        out.append(float(np.mean(p[m])) if m.sum() >= 3 else float("nan"))
    return out


def scatter_tolerance(r: Spec, edges) -> tuple[float, str]:
    """1.5 times the largest relative difference of windowed p(nu) between r's committed result
    and those of the same knobs with another seed or number of ranks (what chaos alone moves)."""
    import numpy as np
    base = {k: v for k, v in r.k.items() if k != "seed"}
    siblings = []
    for rj in RESULTS.glob("*/run.json"):
        key = json.loads(rj.read_text())["key"]
        knobs = {**DEFAULTS, **key.get("knobs", {})}
        if rj.parent != result_dir(r) and {k: v for k, v in knobs.items() if k != "seed"} == base:
            siblings.append(rj.parent)
    if not siblings:
        return 0.1, "no committed result with other seeds or ranks to measure the scatter: 0.1"

    def means(d: Path) -> np.ndarray:
        c = read_csv(d / "p_nu.csv")
        return np.array(window_means(c["nu"], c["p"], c["phase"], edges))

    ref = means(result_dir(r))
    dev = [np.abs(means(d) / ref - 1)[ref > 1] for d in siblings]
    worst = max((float(np.nanmax(x)) for x in dev if np.isfinite(x).any()), default=0.1)
    return 1.5 * worst, (f"1.5 x the largest windowed difference ({worst:.3g}) to {len(siblings)} committed "
                         f"result(s) with other seeds or ranks ({', '.join(d.name for d in sorted(siblings))})")


def check(r: Spec, numax: float, tol: float | None, workdir: Path | None = None) -> int:
    """Rerun r up to nu = numax (same knobs and seed) and compare nu(step), and p(nu) where the
    packing is loaded, with the committed results/<id>/p_nu.csv."""
    import numpy as np

    ref = result_dir(r) / "p_nu.csv"
    if not ref.is_file():
        print(f"reproduce --check: no committed result {ref}", file=sys.stderr)
        return 1
    c = read_csv(ref)
    work = workdir or (RUNS / "check" / r.id)
    if work.exists():
        shutil.rmtree(work)
    work.mkdir(parents=True)
    # stopnu, not numax: numax sets the pair cutoff (and so the neighbour order); with the
    # same knobs the prefix is the same trajectory, bit for bit on the same build and ranks
    cmd = lammps_command(r, work, False, 0, ["-var", "stopnu", fmt(numax)])
    print(f"[check] {r.id}: rerun to nu = {numax}: {shlex.join(cmd)}", flush=True)
    t0 = time.time()
    p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    if p.returncode != 0:
        print(p.stdout[-2000:] + p.stderr[-2000:], file=sys.stderr)
        return 1
    from luding_analysis.curves import phases
    from luding_analysis.logs import read_log
    rows = phases(read_log(work / "log.lammps"))
    ok = True
    step_ref, nu_ref = np.array(c["Step"]), np.array(c["nu"])
    p_ref, ph_ref = np.array(c["p"]), np.array(c["phase"])
    step, nu, pn, ph = rows["Step"], rows["nu"], rows["p"], rows["phase"]
    # 1. growth is the closed form of the same schedule: nu at common steps agrees to print precision
    common, ia, ib = np.intersect1d(step_ref, step, return_indices=True)
    grow = (ph_ref[ia] == 1) & (nu[ib] < numax)
    dnu = np.max(np.abs(nu_ref[ia][grow] / nu[ib][grow] - 1)) if grow.any() else float("nan")
    print(f"[check] nu at {int(grow.sum())} common steps: max relative difference {dnu:.2g}")
    same = np.isclose(p_ref[ia], pn[ib], rtol=1e-8, atol=1e-12)
    first = int(np.argmin(same)) if not same.all() else len(same)
    if first == len(same):
        print(f"[check] p identical (to 1e-8) on all {len(same)} common lines")
    else:
        print(f"[check] p differs from step {int(common[first])} on (nu = {nu[ib][first]:.4f}); equal (to 1e-8) "
              f"on the first {first} of {len(same)} common lines")
    if not (grow.sum() > 10 and dnu < 1e-6):
        ok = False
    # 2. p(nu) on loading, where the rerun is loaded: windowed means (chaotic details differ
    #    with summation order, so compare windows, as the deck tests do)
    lo = max(0.3, float(nu[ph == 1].min()) if (ph == 1).any() else 1.0)
    edges = np.linspace(lo, numax, 6)
    if tol is None:
        tol, how = scatter_tolerance(r, edges)
        print(f"[check] tolerance {tol:.3g}: {how}")
    worst, compared = 0.0, 0
    for (a, b), pr, pc in zip(zip(edges[:-1], edges[1:]), window_means(nu_ref, p_ref, ph_ref, edges),
                              window_means(nu, pn, ph, edges)):
        if not (pr == pr and pc == pc) or (abs(pr) < 1e-3 and abs(pc) < 1e-3):
            continue  # too few lines, or gas: no load to compare
        rel = abs(pc / pr - 1) if pr else float("inf")
        if pr > 1:
            worst, compared = max(worst, rel), compared + 1
        print(f"[check] nu in [{a:.3f}, {b:.3f}): p committed {pr:.4g}, rerun {pc:.4g}, rel diff {rel:.2g}")
    print(f"[check] worst relative p difference (windows with p > 1): {worst:.2g} (tolerance {tol:g});"
          f" wall {time.time() - t0:.0f} s")
    if worst > tol or not compared:
        ok = False
    if not compared:
        print(f"[check] no window up to nu = {numax} carries load (p > 1): nothing compared; raise --check-numax")
    print(f"[check] {r.id}: {'OK' if ok else 'DIFFERS'}")
    return 0 if ok else 1


# ------------------------------------------------------------------ Slurm

SLURM = """#!/bin/bash
# Job array written by inputs/reproduce.py: one run per task, restart-aware
# (a task that is killed, e.g. at its time limit, continues from its newest
# restart file when resubmitted with the same array index).
#SBATCH --job-name=luding
#SBATCH --array=0-{last}
#SBATCH --ntasks={ntasks}
#SBATCH --cpus-per-task=1
#SBATCH --time={time}
#SBATCH --output={logs}/%x_%A_%a.out
{extra}
set -euo pipefail
cd {root}
[ -f build/env.sh ] && source build/env.sh
export LUDING_MPIRUN="${{LUDING_MPIRUN:-{launcher}}}"
export LUDING_RUNS="${{LUDING_RUNS:-{runs}}}" LUDING_RESULTS="${{LUDING_RESULTS:-{results}}}"
TASK=${{SLURM_ARRAY_TASK_ID:-${{1:?task index}}}}
exec ${{PYTHON:-python3}} inputs/reproduce.py --task "$TASK" --tasks {tasks} {dry}
"""


def write_slurm(rs: list[Spec], path: Path, time_limit: str, launcher: str, extra: list[str], dry: bool) -> Path:
    path = path.resolve()
    path.parent.mkdir(parents=True, exist_ok=True)
    tasks = path.with_suffix(".tasks")
    tasks.write_text("".join(f"{r.id}\n" for r in rs))
    logs = path.parent / "slurm-logs"
    logs.mkdir(parents=True, exist_ok=True)
    path.write_text(SLURM.format(last=len(rs) - 1, ntasks=max(r.np for r in rs), time=time_limit,
                                 logs=logs, extra="\n".join(f"#SBATCH {e}" for e in extra),
                                 root=ROOT, launcher=launcher, runs=RUNS, results=RESULTS, tasks=tasks, dry="--dry-run" if dry else ""))
    path.chmod(0o755)
    return path


def task(index: int, tasks: Path, dry: bool) -> int:
    ids = [x for x in tasks.read_text().split() if x]
    if not 0 <= index < len(ids):
        print(f"reproduce --task: index {index} outside 0..{len(ids) - 1}", file=sys.stderr)
        return 2
    r = resolve_targets([ids[index]])[0]
    if dry:
        d = run_dir(r)
        resume = bool(restart_files(d)) and not is_done(d)
        print(f"[task {index}] {r.id}: {state(r)}; would run: "
              f"{shlex.join(lammps_command(r, d, resume, default_rsteps(r)))}")
        return 0
    return run_all([r], jobs=r.np, progress_every=60.0)


# ------------------------------------------------------------------ table of all results

def table(out: Path | None = None) -> Path:
    """results/table.md from every committed result (luding_analysis.results)."""
    from luding_analysis.results import write_table
    return write_table(RESULTS, out)


# ------------------------------------------------------------------ main

def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="reproduce", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="\n".join(__doc__.split("\n")[2:]))
    ap.add_argument("targets", nargs="*", help="run ids or studies")
    ap.add_argument("--jobs", type=int, default=int(os.environ.get("JOBS", os.cpu_count() or 1)),
                    help="cores to use at once (a run on n ranks takes n)")
    ap.add_argument("--list", action="store_true", help="list the runs of the targets (default all) and their state")
    ap.add_argument("--json", action="store_true", help="with --list: as JSON (id, knobs, np, note, state)")
    ap.add_argument("--check", metavar="RUN", help="rerun a prefix of RUN and compare with results/RUN")
    ap.add_argument("--check-numax", type=float, default=0.55, help="nu up to which --check reruns (default 0.55)")
    ap.add_argument("--check-tol", type=float, help="largest relative difference of windowed p (default: 1.5 x "
                    "the scatter between the committed result and those with other seeds or ranks)")
    ap.add_argument("--slurm", metavar="FILE", help="write an sbatch --array script for the targets")
    ap.add_argument("--time", default="24:00:00", help="Slurm time limit per task")
    ap.add_argument("--launcher", default="srun", help="MPI launcher inside the Slurm script (srun or mpirun)")
    ap.add_argument("--sbatch", action="append", default=[], help="extra #SBATCH line, e.g. --sbatch=--partition=cpu")
    ap.add_argument("--task", type=int, help="run task INDEX of --tasks FILE")
    ap.add_argument("--tasks", type=Path)
    ap.add_argument("--dry-run", action="store_true", help="say what would run, run nothing")
    ap.add_argument("--reduce", action="store_true", help="reduce the targets' finished runs again")
    ap.add_argument("--table", action="store_true", help="write results/table.md from all committed results")
    ap.add_argument("--figures", action="store_true", help="results/figures/ from all committed results")
    ap.add_argument("--queue", type=Path, metavar="FILE", help="run the targets listed in FILE, re-read after each run")
    ap.add_argument("--force", action="store_true", help="run even if current")
    ap.add_argument("--progress", type=float, default=10.0, help="seconds between progress lines")
    a = ap.parse_args(argv)

    if a.task is not None:
        if not a.tasks:
            ap.error("--task needs --tasks FILE")
        return task(a.task, a.tasks, a.dry_run)
    if a.queue:
        # a queue that may be edited while it runs: the first target in the file (one per line,
        # '#' comments) that is neither current nor tried yet runs next
        tried: set[str] = set()
        while True:
            lines = [x.split("#")[0].strip() for x in a.queue.read_text().splitlines()]
            todo = [r for r in resolve_targets([x for x in lines if x])
                    if r.id not in tried and not is_current(r) and not running_pid(run_dir(r))]
            if not todo:
                return 0
            tried.add(todo[0].id)
            run_all([todo[0]], a.jobs, False, a.progress)
    if a.table:
        print(table())
        return 0
    if a.figures:
        for p in figures(resolve_targets(a.targets)):
            print(p)
        return 0
    if a.check:
        return check(resolve_targets([a.check])[0], a.check_numax, a.check_tol)
    rs = resolve_targets(a.targets or (["all"] if a.list else []))
    if a.list and a.json:
        print(json.dumps([{"id": r.id, "knobs": r.k, "np": r.np, "note": r.note, "state": state(r)} for r in rs]))
        return 0
    if a.list:
        for r in rs:
            print(f"{r.id:<48} {state(r):<36} {r.note}")
        return 0
    if not rs:
        ap.error("give a run or a study (see --list)")
    if a.slurm:
        p = write_slurm(rs, Path(a.slurm), a.time, a.launcher, a.sbatch, a.dry_run)
        print(f"wrote {p} ({len(rs)} tasks) and {p.with_suffix('.tasks')}; submit with: sbatch {p}")
        return 0
    if a.reduce:
        for r in rs:
            print(reduce(r))
        return 0
    if a.dry_run:
        for r in rs:
            d = run_dir(r)
            resume = bool(restart_files(d)) and not is_done(d)
            print(f"{r.id}: {state(r)}" + ("" if is_current(r) else
                  f"; would run: {shlex.join(lammps_command(r, d, resume, default_rsteps(r)))}"))
        return 0
    return run_all(rs, a.jobs, a.force, a.progress)


if __name__ == "__main__":
    sys.exit(main())
