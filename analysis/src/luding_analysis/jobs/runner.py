"""The driver of a deck's runs: run any subset of a catalogue of runs, skip what is current,
resume what was killed (restart files), reduce each run into results/<run>/, check a committed
result by rerunning a prefix, write and run Slurm job arrays.

The catalogue -- the deck, its knobs and their defaults, the run ids and the studies -- lives
next to the deck it names (inputs/reproduce.py); it configures this module with configure()
and hands over its command line to main().  `luding-run --catalogue FILE ...` does the same
from the installed package.
"""

from __future__ import annotations

import argparse
import importlib.util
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
from pathlib import Path
from types import ModuleType
from typing import Any, Callable

from luding_analysis.io import machine
from luding_analysis.physics.curves import phases
from luding_analysis.io.logs import read_log
from luding_analysis.jobs.results import reduce_run, write_table
from luding_analysis.io.csvtable import read_csv

CAT: Any = None          # the catalogue module (configure())
RUNS = Path("runs")      # where runs are made (LUDING_RUNS)
RESULTS = Path("results")  # where they are reduced to (LUDING_RESULTS)


def configure(catalogue: ModuleType) -> None:
    """Use `catalogue` (ROOT, DECK, WRAPPER, DEFAULTS, Spec, fmt, studies, resolve_targets,
    deck_version, total_work, figures) and the run and result folders of the environment."""
    global CAT, RUNS, RESULTS
    CAT = catalogue
    RUNS = Path(os.environ.get("LUDING_RUNS", catalogue.ROOT / "runs"))
    RESULTS = Path(os.environ.get("LUDING_RESULTS", catalogue.ROOT / "results"))


def cli() -> int:
    """luding-run: the driver with the catalogue given by --catalogue FILE (default
    $LUDING_ROOT/inputs/reproduce.py, else ./inputs/reproduce.py)."""
    argv = sys.argv[1:]
    path = Path(os.environ.get("LUDING_ROOT", ".")) / "inputs" / "reproduce.py"
    if "--catalogue" in argv:
        i = argv.index("--catalogue")
        path, argv = Path(argv[i + 1]), argv[:i] + argv[i + 2:]
    if not path.is_file():
        print(f"luding-run: no catalogue {path} (give --catalogue FILE)", file=sys.stderr)
        return 2
    spec = importlib.util.spec_from_file_location("luding_catalogue", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)   # the catalogue configures this module on import
    return main(argv)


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

    def __init__(self, r: Any, log: Path, every: float = 10.0, stream=sys.stdout, alone: bool = True):
        super().__init__(daemon=True)
        self.r, self.log, self.every, self.stream = r, log, every, stream
        self.stop = threading.Event()
        self.t0 = time.time()
        th = last_thermo(log)   # a resumed run starts where its log ends
        self.w0: float = CAT.total_work(r.k, th[1])[0] if th else 0.0
        self.tty = stream.isatty() and alone

    def line(self) -> str | None:
        th = last_thermo(self.log)
        if th is None:
            return None
        step, t, nu, p = th
        done, total = CAT.total_work(self.r.k, t)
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

def run_dir(r: Any) -> Path:
    return RUNS / r.id


def result_dir(r: Any) -> Path:
    return RESULTS / r.id


def is_done(d: Path) -> bool:
    log = d / "log.lammps"
    return log.is_file() and "compress: done at nu" in log.read_text(errors="replace")


def restart_files(d: Path) -> list[Path]:
    return sorted(d.glob("restart.load.*")) + sorted(d.glob("restart.unload.*")) + \
        ([d / "restart.numax"] if (d / "restart.numax").is_file() else [])


def is_current(r: Any) -> bool:
    f = result_dir(r) / "run.json"
    if not f.is_file():
        return False
    try:
        key = json.loads(f.read_text())["key"]
    except (OSError, ValueError, KeyError):
        return False
    # knobs added to the deck later have their defaults in results written before
    knobs = {**CAT.DEFAULTS, **key.get("knobs", {})}
    return (knobs == r.k and key.get("np") == r.np and key.get("deck_version") == CAT.deck_version())


def state(r: Any) -> str:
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

def lammps_command(r: Any, out: Path, resume: bool, rsteps: int | None = None, extra: list[str] = ()) -> list[str]:
    cmd = ["bash", str(CAT.WRAPPER), str(out)] + (["--np", str(r.np)] if r.np > 1 else [])
    cmd += r.vars()
    if rsteps is not None:
        cmd += ["-var", "rsteps", str(rsteps)]
    cmd += list(extra)
    if resume:
        cmd.append("--resume")
    return cmd


def prepare(r: Any) -> None:
    """What r needs before it starts (the catalogue's prepare(r), if it has one: e.g. the
    shared start state of paired runs)."""
    hook = getattr(CAT, "prepare", None)
    if hook:
        hook(r)


def make_once(target: Path, make: Callable[[], None], what: str) -> None:
    """Call make() (which writes target) unless target exists; runs that need the same target at
    the same time wait for the first one (a lock file next to it), so it is made once."""
    import fcntl

    target.parent.mkdir(parents=True, exist_ok=True)
    with open(target.parent.parent / f".{target.parent.name}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if target.is_file():
            return
        print(f"[reproduce] making {target}: {what}", flush=True)
        make()
        if not target.is_file():
            raise RuntimeError(f"reproduce: making {target} ({what}) did not write it")


def make_by_command(cmd: list[str], log: Path) -> Callable[[], None]:
    """A make() for make_once: run cmd in the catalogue's root, its output appended to log."""
    def make() -> None:
        with open(log, "a") as out:
            rc = subprocess.run(cmd, cwd=CAT.ROOT, stdout=out, stderr=subprocess.STDOUT).returncode
        if rc != 0:
            raise RuntimeError(f"reproduce: {shlex.join(cmd)} failed (rc {rc}); see {log}")
    return make


def default_rsteps(r: Any) -> int:
    # about a minute or two of wall time between restart files on one core (LUDING_RSTEPS overrides)
    if os.environ.get("LUDING_RSTEPS"):
        return int(os.environ["LUDING_RSTEPS"])
    return max(20000, int(200000 * (12 / r.k["N"]) ** 3 * r.np))


def execute(r: Any, progress_every: float = 10.0, quiet: bool = False, alone: bool = True) -> bool:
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
    prepare(r)
    cmd = lammps_command(r, d, resume, default_rsteps(r))
    seg = {"start": time.strftime("%Y-%m-%dT%H:%M:%S"), "resume": resume, "command": shlex.join(cmd),
           "host": platform.node(), "cores": os.cpu_count(), "np": r.np}
    th0 = last_thermo(d / "log.lammps") if resume else None
    print(f"[reproduce] {'resume' if resume else 'start '} {r.id}" + (f" at step {th0[0]}" if th0 else ""), flush=True)
    t0 = time.time()
    prog = None if quiet else Progress(r, d / "log.lammps", progress_every, alone=alone)
    with open(d / "wrapper.out", "a") as wout:
        proc = subprocess.Popen(cmd, cwd=CAT.ROOT, stdout=wout, stderr=subprocess.STDOUT)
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


def seed_unloading(r: Any) -> bool:
    """A run with unloading whose loading run (the same knobs without unloading) is done starts
    from that run's restart.numax: the loading branch is the same trajectory, only unloading is new."""
    k = r.k
    if not k["unload"]:
        return False
    parent = CAT.Spec(tuple(sorted({**k, "unload": 0.0, "gru": 0.0}.items())), r.np, "")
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


def reduce(r: Any, fit: bool = True) -> Path:
    """runs/<id> -> results/<id> (luding_analysis.jobs.results owns the layout), with run.json naming
    the run's knobs, deck version, segments and machine."""
    d = run_dir(r)
    prune_restarts(d)
    segs = json.loads((d / "segments.json").read_text()) if (d / "segments.json").is_file() else []
    info = {"id": r.id, "note": r.note, "key": r.key(), "np": r.np, "segments": segs,
            "machine": {"host": platform.node(), "cpu": machine.cpu_model(), "cores": os.cpu_count()},
            "reduced": time.strftime("%Y-%m-%dT%H:%M:%S")}
    if segs:   # else the wall time LAMMPS reports
        info["wall_s"] = round(sum(s.get("wall_s", 0) for s in segs), 1)
    return reduce_run(d, result_dir(r), info, fit)


def run_all(rs: list[Any], jobs: int, force: bool = False, progress_every: float = 10.0) -> int:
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

    def worker(r: Any) -> None:
        nonlocal failed
        try:
            try:
                ok = execute(r, progress_every, quiet=False, alone=limit <= r.np)
            except RuntimeError as err:   # what the run needed could not be made
                print(f"[reproduce] {r.id}: {err}", flush=True)
                ok = False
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


def scatter_tolerance(r: Any, edges) -> tuple[float, str]:
    """1.5 times the largest relative difference of windowed p(nu) between r's committed result
    and those of the same knobs with another seed or number of ranks (what chaos alone moves)."""
    import numpy as np
    base = {k: v for k, v in r.k.items() if k != "seed"}
    siblings = []
    for rj in RESULTS.glob("*/run.json"):
        key = json.loads(rj.read_text())["key"]
        knobs = {**CAT.DEFAULTS, **key.get("knobs", {})}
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


def check(r: Any, numax: float, tol: float | None, workdir: Path | None = None) -> int:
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
    prepare(r)
    # stopnu, not numax: numax sets the pair cutoff (and so the neighbour order); with the
    # same knobs the prefix is the same trajectory, bit for bit on the same build and ranks
    cmd = lammps_command(r, work, False, 0, ["-var", "stopnu", CAT.fmt(numax)])
    print(f"[check] {r.id}: rerun to nu = {numax}: {shlex.join(cmd)}", flush=True)
    t0 = time.time()
    p = subprocess.run(cmd, cwd=CAT.ROOT, capture_output=True, text=True)
    if p.returncode != 0:
        print(p.stdout[-2000:] + p.stderr[-2000:], file=sys.stderr)
        return 1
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


def write_slurm(rs: list[Any], path: Path, time_limit: str, launcher: str, extra: list[str], dry: bool) -> Path:
    path = path.resolve()
    path.parent.mkdir(parents=True, exist_ok=True)
    tasks = path.with_suffix(".tasks")
    tasks.write_text("".join(f"{r.id}\n" for r in rs))
    logs = path.parent / "slurm-logs"
    logs.mkdir(parents=True, exist_ok=True)
    path.write_text(SLURM.format(last=len(rs) - 1, ntasks=max(r.np for r in rs), time=time_limit,
                                 logs=logs, extra="\n".join(f"#SBATCH {e}" for e in extra),
                                 root=CAT.ROOT, launcher=launcher, runs=RUNS, results=RESULTS, tasks=tasks, dry="--dry-run" if dry else ""))
    path.chmod(0o755)
    return path


def task(index: int, tasks: Path, dry: bool) -> int:
    ids = [x for x in tasks.read_text().split() if x]
    if not 0 <= index < len(ids):
        print(f"reproduce --task: index {index} outside 0..{len(ids) - 1}", file=sys.stderr)
        return 2
    r = CAT.resolve_targets([ids[index]])[0]
    if dry:
        d = run_dir(r)
        resume = bool(restart_files(d)) and not is_done(d)
        print(f"[task {index}] {r.id}: {state(r)}; would run: "
              f"{shlex.join(lammps_command(r, d, resume, default_rsteps(r)))}")
        return 0
    return run_all([r], jobs=r.np, progress_every=60.0)


# ------------------------------------------------------------------ main

def main(argv: list[str] | None = None) -> int:
    """The driver's command line (inputs/reproduce.py, luding-run); configure() first."""
    ap = argparse.ArgumentParser(prog="reproduce", description=CAT.__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="\n".join(CAT.__doc__.split("\n")[2:]))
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
            todo = [r for r in CAT.resolve_targets([x for x in lines if x])
                    if r.id not in tried and not is_current(r) and not running_pid(run_dir(r))]
            if not todo:
                return 0
            tried.add(todo[0].id)
            run_all([todo[0]], a.jobs, False, a.progress)
    if a.table:
        print(write_table(RESULTS))
        return 0
    if a.figures:
        for p in CAT.figures(CAT.resolve_targets(a.targets)):
            print(p)
        return 0
    if a.check:
        return check(CAT.resolve_targets([a.check])[0], a.check_numax, a.check_tol)
    rs = CAT.resolve_targets(a.targets or (["all"] if a.list else []))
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
