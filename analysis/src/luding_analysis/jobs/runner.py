"""The driver of a deck's runs: run any subset of a catalogue of runs, skip what is current,
resume what was killed (restart files), reduce each run into results/<run>/, check a committed
result by rerunning a prefix, write and run Slurm job arrays.

The runner knows no deck.  A Runner is handed its catalogue explicitly: a Catalogue (the runs
and studies of one deck, their knobs and defaults, the deck's wrapper script, version and cost
model), which inputs/reproduce.py builds for inputs/in.compress, with what the deck's run folders
say (its thermo line, the words that end it, its restart files, how one run continues another) as
a DeckRuns (luding_analysis.io.deck_runs).  `luding-run --catalogue FILE ...` runs the RUNNER
that FILE makes.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import math
import os
import platform
import shlex
import shutil
import subprocess
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Protocol

from luding_analysis.io import machine
from luding_analysis.io.deck_runs import DeckRuns
from luding_analysis.io.logs import read_log
from luding_analysis.jobs.results import ensure_derived, kept_runs, reduce_run, write_table
from luding_analysis.physics.curves import phases, run_states


class Run(Protocol):
    """One run of a catalogue: its id (its folder's name), knobs, MPI ranks and note, the key that
    makes its result current, and its knobs as the wrapper's -var arguments."""

    id: str
    k: dict
    np: int
    note: str

    def key(self) -> dict: ...

    def vars(self) -> list[str]: ...


def _nothing(r: Run) -> None:
    return None


@dataclass(frozen=True)
class Catalogue:
    """What the runner needs of a deck's catalogue.

    root: the folder the wrapper runs in (runs/ and results/ below it unless LUDING_RUNS and
    LUDING_RESULTS say otherwise); script: the catalogue's command line (what a Slurm task calls);
    wrapper: the deck's wrapper script; deck: what its run folders say; defaults: the run knobs and
    their defaults; doc: the command line's help (first paragraph: its description);
    resolve_targets: run ids and study names -> runs; run(knobs, np): the run of these knobs on np
    ranks; deck_version(): the deck's version (part of a result's key); contact_version(knobs): the
    version of the run's contact model, part of the key too (a result written before it counts as 1);
    total_work(knobs, t): (steps
    done by simulated time t, steps of the whole run), for the progress line; figures(extra): the
    studies' figures and tables from the results, with the runs `extra`; prepare(r): what r needs
    made before it starts (e.g. the shared start state of paired runs); index(), curves(): the record's
    generated files (results/index.csv, each study folder's curves.csv.gz)."""

    root: Path
    script: Path
    wrapper: Path
    deck: DeckRuns
    defaults: dict
    doc: str
    resolve_targets: Callable[[list[str]], list]
    run: Callable[[dict, int], Any]
    deck_version: Callable[[], int]
    total_work: Callable[[dict, float], tuple[float, float]]
    figures: Callable[[list], list[Path]]
    prepare: Callable[[Any], None] = _nothing
    index: Callable[[], list[Path]] = list
    curves: Callable[[], list[Path]] = list
    contact_version: Callable[[dict], int] = lambda knobs: 1


def load_catalogue(path: Path) -> Runner:
    """The RUNNER of a catalogue file (a Python file, loaded as a module, that hands its catalogue
    to a Runner)."""
    spec = importlib.util.spec_from_file_location("luding_catalogue", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    found = getattr(module, "RUNNER", None)
    if not isinstance(found, Runner):
        raise SystemExit(f"luding-run: {path} defines no RUNNER (a luding_analysis.jobs.runner.Runner)")
    return found


def cli() -> int:
    """luding-run: the driver of the catalogue file given by --catalogue FILE (or $LUDING_CATALOGUE)."""
    argv = sys.argv[1:]
    path = os.environ.get("LUDING_CATALOGUE", "")
    if "--catalogue" in argv:
        i = argv.index("--catalogue")
        path, argv = argv[i + 1], argv[:i] + argv[i + 2:]
    if not path or not Path(path).is_file():
        if any(a in ("-h", "--help") for a in argv):
            print(CLI_USAGE)
            return 0
        print(f"luding-run: no catalogue {path!r} (give --catalogue FILE or set LUDING_CATALOGUE)", file=sys.stderr)
        return 2
    return load_catalogue(Path(path)).main(argv)


CLI_USAGE = """usage: luding-run --catalogue FILE [--help | COMMAND ...]

The driver of a catalogue's runs: it starts them (or resumes them from their last restart file),
shows their progress, checks them (--check) and writes Slurm scripts.  A catalogue is a Python file
that defines RUNNER, a luding_analysis.jobs.runner.Runner (the paper's: inputs/reproduce.py).

  --catalogue FILE   the catalogue (or set LUDING_CATALOGUE)
  --help             this text; with a catalogue, its own commands and options

luding-run --catalogue inputs/reproduce.py --help lists the paper's runs' commands."""


def hms(s: float) -> str:
    if not math.isfinite(s) or s < 0:
        return "--:--"
    s = int(round(s))
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}" if s >= 3600 else f"{s // 60}:{s % 60:02d}"


class Progress(threading.Thread):
    """Prints `[run] nu p elapsed ETA` while LAMMPS runs (a line every `every` seconds;
    one rewritten line on a terminal, unless other runs print beside it)."""

    def __init__(self, runner: "Runner", r: Run, log: Path, every: float = 10.0, stream=sys.stdout, alone: bool = True):
        super().__init__(daemon=True)
        self.r, self.log, self.every, self.stream = r, log, every, stream
        self.deck, self.work = runner.deck, runner.cat.total_work
        self.stop = threading.Event()
        self.t0 = time.time()
        th = self.deck.last_thermo(log)   # a resumed run starts where its log ends
        self.w0: float = self.work(r.k, th[1])[0] if th else 0.0
        self.tty = stream.isatty() and alone

    def line(self) -> str | None:
        th = self.deck.last_thermo(self.log)
        if th is None:
            return None
        step, t, nu, p = th
        done, total = self.work(self.r.k, t)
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


def running_pid(d: Path, wrapper: str) -> int | None:
    """The pid of the wrapper (named `wrapper`) when another process is running the run in d now."""
    try:
        pid = int((d / "running.pid").read_text().split()[0])
        os.kill(pid, 0)
        stat = Path(f"/proc/{pid}/stat")
        if stat.exists():   # a zombie, or the pid taken by another program, is not the run
            if stat.read_text().rsplit(")", 1)[1].split()[0] in "ZX":
                return None
            if wrapper not in Path(f"/proc/{pid}/cmdline").read_bytes().decode(errors="replace"):
                return None
        return pid
    except (OSError, ValueError, IndexError):
        return None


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


def make_by_command(cmd: list[str], log: Path, cwd: Path) -> Callable[[], None]:
    """A make() for make_once: run cmd in cwd, its output appended to log."""
    def make() -> None:
        with open(log, "a") as out:
            rc = subprocess.run(cmd, cwd=cwd, stdout=out, stderr=subprocess.STDOUT).returncode
        if rc != 0:
            raise RuntimeError(f"reproduce: {shlex.join(cmd)} failed (rc {rc}); see {log}")
    return make


def window_means(nu, p, phase, edges) -> list[float]:
    """Mean p of the loading lines in each nu window [edges[k], edges[k+1]) (NaN with < 3 lines)."""
    import numpy as np
    load = np.asarray(phase) == 1
    out = []
    for a, b in zip(edges[:-1], edges[1:]):
        m = load & (nu >= a) & (nu < b)
        out.append(float(np.mean(p[m])) if m.sum() >= 3 else float("nan"))
    return out


SLURM = """#!/bin/bash
# Job array written by {script}: one run per task, restart-aware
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
exec ${{PYTHON:-python3}} {script} --task "$TASK" --tasks {tasks} {dry}
"""


# ------------------------------------------------------------------ reduction

def reduce(runner: Runner, r: Run, fit: bool = True) -> Path:
    """runs/<id> -> results/<id> (luding_analysis.jobs.results owns the layout), with run.json naming
    the run's knobs, deck version, segments and machine."""
    d = runner.run_dir(r)
    runner.deck.prune_restarts(d)
    segs = json.loads((d / "segments.json").read_text()) if (d / "segments.json").is_file() else []
    info = {"id": r.id, "note": r.note, "key": r.key(), "np": r.np, "segments": segs,
            "machine": {"host": platform.node(), "cpu": machine.cpu_model(), "cores": os.cpu_count()},
            "reduced": time.strftime("%Y-%m-%dT%H:%M:%S")}
    if segs:   # else the wall time LAMMPS reports
        info["wall_s"] = round(sum(s.get("wall_s", 0) for s in segs), 1)
    return reduce_run(d, runner.result_dir(r), info, fit)


class Runner:
    """The driver of one catalogue's runs, in its run and result folders (runs, results: by
    default $LUDING_RUNS and $LUDING_RESULTS, else runs/ and results/ under the catalogue's root)."""

    def __init__(self, cat: Catalogue, runs: Path | None = None, results: Path | None = None):
        self.cat, self.deck = cat, cat.deck
        self.runs = Path(runs or os.environ.get("LUDING_RUNS", cat.root / "runs"))
        self.results = Path(results or os.environ.get("LUDING_RESULTS", cat.root / "results"))

    # -------------------------------------------------------------- state of a run

    def run_dir(self, r: Run) -> Path:
        return self.runs / r.id

    def result_dir(self, r: Run) -> Path:
        return self.results / r.id

    def is_current(self, r: Run) -> bool:
        f = self.result_dir(r) / "run.json"
        if not f.is_file():
            return False
        try:
            key = json.loads(f.read_text())["key"]
        except (OSError, ValueError, KeyError):
            return False
        # knobs added to the deck later have their defaults in results written before
        knobs = {**self.cat.defaults, **key.get("knobs", {})}
        return (knobs == r.k and key.get("np") == r.np and key.get("deck_version") == self.cat.deck_version()
                and key.get("contact_version", 1) == self.cat.contact_version(r.k))

    def running_pid(self, d: Path) -> int | None:
        return running_pid(d, self.cat.wrapper.name)

    def state(self, r: Run) -> str:
        if self.is_current(r):
            return "current"
        if (self.result_dir(r) / "run.json").is_file():
            return "stale"
        d = self.run_dir(r)
        if self.running_pid(d):
            th = self.deck.last_thermo(d / self.deck.log)
            return "running" + (f" (nu = {th[2]:.4f})" if th else "")
        if self.deck.is_done(d):
            return "done, not reduced"
        if self.deck.restart_files(d):
            th = self.deck.last_thermo(d / self.deck.log)
            return f"resumable (restart files; log at nu = {th[2]:.4f})" if th else "resumable"
        if d.exists():
            return "started, no restart file"
        return "not run"

    # -------------------------------------------------------------- running

    def lammps_command(self, r: Run, out: Path, resume: bool, rsteps: int | None = None,
                       extra: list[str] = ()) -> list[str]:
        return self.deck.command(self.cat.wrapper, out, r.np, r.vars(), rsteps, extra, resume)

    def make_by_command(self, cmd: list[str], log: Path) -> Callable[[], None]:
        """A make() for make_once: run cmd in the catalogue's root, its output appended to log."""
        return make_by_command(cmd, log, self.cat.root)

    def default_rsteps(self, r: Run) -> int:
        # the deck's restart spacing for the run (LUDING_RSTEPS overrides)
        if os.environ.get("LUDING_RSTEPS"):
            return int(os.environ["LUDING_RSTEPS"])
        return self.deck.restart_spacing(r.k, r.np)

    def execute(self, r: Run, progress_every: float = 10.0, quiet: bool = False, alone: bool = True) -> bool:
        """Run (or resume) r into runs/<id>; True when the deck finished."""
        d, deck = self.run_dir(r), self.deck
        owner = self.running_pid(d)
        if owner:
            print(f"[reproduce] {r.id}: running already (pid {owner}), skipped", flush=True)
            return False
        if not d.exists():
            self.seed_unloading(r)
        resume = deck.resumable(d)
        if not resume and d.exists() and not deck.is_done(d):
            shutil.rmtree(d)     # started, but nothing to resume from: start again
        if deck.is_done(d):
            return True
        d.mkdir(parents=True, exist_ok=True)
        self.cat.prepare(r)
        cmd = self.lammps_command(r, d, resume, self.default_rsteps(r))
        seg = {"start": time.strftime("%Y-%m-%dT%H:%M:%S"), "resume": resume, "command": shlex.join(cmd),
               "host": platform.node(), "cores": os.cpu_count(), "np": r.np}
        log = d / deck.log
        th0 = deck.last_thermo(log) if resume else None
        print(f"[reproduce] {'resume' if resume else 'start '} {r.id}" + (f" at step {th0[0]}" if th0 else ""), flush=True)
        t0 = time.time()
        prog = None if quiet else Progress(self, r, log, progress_every, alone=alone)
        with open(d / "wrapper.out", "a") as wout:
            proc = subprocess.Popen(cmd, cwd=self.cat.root, stdout=wout, stderr=subprocess.STDOUT)
            (d / "running.pid").write_text(f"{proc.pid}\n")
            if prog:
                prog.start()
            try:
                while proc.poll() is None:
                    time.sleep(2)
                    deck.prune_restarts(d)
            except KeyboardInterrupt:
                proc.terminate()
                proc.wait()
                raise
            finally:
                if prog:
                    prog.stop.set()
                    prog.emit(final=True)
        (d / "running.pid").unlink(missing_ok=True)
        deck.prune_restarts(d)
        th1 = deck.last_thermo(log)
        seg.update(wall_s=round(time.time() - t0, 1), rc=proc.returncode,
                   steps_from=th0[0] if th0 else 0, steps_to=th1[0] if th1 else None)
        segs = d / "segments.json"
        allsegs = json.loads(segs.read_text()) if segs.is_file() else []
        allsegs.append(seg)
        segs.write_text(json.dumps(allsegs, indent=1) + "\n")
        ok = proc.returncode == 0 and deck.is_done(d)
        if not ok:
            print(f"[reproduce] {r.id}: LAMMPS stopped (rc {proc.returncode}); see {d}/wrapper.out and {deck.log};"
                  f" run again to resume", flush=True)
        return ok

    def seed_unloading(self, r: Run) -> bool:
        """A run that continues another (unloading after the same loading: the deck's `continued`)
        whose run is done starts from that run's folder: the loading branch is the same
        trajectory, only unloading is new."""
        base = self.deck.continued(r.k)
        if base is None:
            return False
        parent = self.cat.run(base, r.np)
        pd, d = self.run_dir(parent), self.run_dir(r)
        if not self.deck.seed(pd, d, r.k, parent.id):
            return False
        if (pd / "segments.json").is_file():
            shutil.copy(pd / "segments.json", d / "segments.json")
        print(f"[reproduce] {r.id}: loading taken from {parent.id}, unloading resumes from its {self.deck.final}",
              flush=True)
        return True

    def reduce(self, r: Run, fit: bool = True) -> Path:
        return reduce(self, r, fit)

    def run_all(self, rs: list[Run], jobs: int, force: bool = False, progress_every: float = 10.0) -> int:
        todo = []
        for r in rs:
            if self.is_current(r) and not force:
                print(f"[reproduce] {r.id}: current, skipped ({self.result_dir(r)})")
                continue
            if self.deck.is_done(self.run_dir(r)) and not force:
                print(f"[reproduce] {r.id}: run done, reducing")
                self.reduce(r)
                continue
            todo.append(r)
        if not todo:
            return 0
        cores = os.cpu_count() or 1
        failed = 0
        lock = threading.Lock()
        running = {"cores": 0}
        cv = threading.Condition(lock)

        def worker(r: Run) -> None:
            nonlocal failed
            try:
                try:
                    ok = self.execute(r, progress_every, quiet=False, alone=limit <= r.np)
                except RuntimeError as err:   # what the run needed could not be made
                    print(f"[reproduce] {r.id}: {err}", flush=True)
                    ok = False
                if ok:
                    print(f"[reproduce] {r.id}: done, reduced into {self.reduce(r)}", flush=True)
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

    # -------------------------------------------------------------- --check

    def scatter_tolerance(self, r: Run, edges) -> tuple[float, str]:
        """1.5 times the largest relative difference of windowed p(nu) between r's committed result
        and those of the same knobs with another seed or number of ranks (what chaos alone moves)."""
        import numpy as np
        base = {k: v for k, v in r.k.items() if k != "seed"}
        siblings = []
        for rj in self.results.glob("*/run.json"):
            key = json.loads(rj.read_text())["key"]
            knobs = {**self.cat.defaults, **key.get("knobs", {})}
            if rj.parent != self.result_dir(r) and {k: v for k, v in knobs.items() if k != "seed"} == base:
                siblings.append(rj.parent)
        if not siblings:
            return 0.1, "no committed result with other seeds or ranks to measure the scatter: 0.1"

        def means(d: Path) -> np.ndarray:
            c = run_states(d)
            return np.array(window_means(c["nu"], c["p"], c["phase"], edges))

        ref = means(self.result_dir(r))
        dev = [np.abs(means(d) / ref - 1)[ref > 1] for d in siblings]
        worst = max((float(np.nanmax(x)) for x in dev if np.isfinite(x).any()), default=0.1)
        return 1.5 * worst, (f"1.5 x the largest windowed difference ({worst:.3g}) to {len(siblings)} committed "
                             f"result(s) with other seeds or ranks ({', '.join(d.name for d in sorted(siblings))})")

    def check(self, r: Run, numax: float, tol: float | None, workdir: Path | None = None) -> int:
        """Rerun r up to nu = numax (same knobs and seed) and compare nu(step), and p(nu) where the
        packing is loaded, with the committed results/<id>/p_nu.csv."""
        import numpy as np

        ref = self.result_dir(r) / "p_nu.csv"
        if not ref.is_file():
            print(f"reproduce --check: no committed result {ref}", file=sys.stderr)
            return 1
        c = run_states(ref.parent)   # every loading line (no quasi-static filter: the trajectory itself)
        work = workdir or (self.runs / "check" / r.id)
        if work.exists():
            shutil.rmtree(work)
        work.mkdir(parents=True)
        self.cat.prepare(r)
        # the deck's stop knob, not numax: numax sets the pair cutoff (and so the neighbour order);
        # with the same knobs the prefix is the same trajectory, bit for bit on the same build and ranks
        cmd = self.lammps_command(r, work, False, 0, self.deck.stop_at(numax))
        print(f"[check] {r.id}: rerun to nu = {numax}: {shlex.join(cmd)}", flush=True)
        t0 = time.time()
        p = subprocess.run(cmd, cwd=self.cat.root, capture_output=True, text=True)
        if p.returncode != 0:
            print(p.stdout[-2000:] + p.stderr[-2000:], file=sys.stderr)
            return 1
        rows = phases(read_log(work / self.deck.log))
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
            tol, how = self.scatter_tolerance(r, edges)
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

    # -------------------------------------------------------------- Slurm

    def script(self) -> str:
        """The catalogue's command line as the Slurm script calls it (from the root)."""
        script, root = Path(self.cat.script).resolve(), Path(self.cat.root).resolve()
        return shlex.quote(str(script.relative_to(root) if script.is_relative_to(root) else script))

    def write_slurm(self, rs: list[Run], path: Path, time_limit: str, launcher: str, extra: list[str],
                    dry: bool) -> Path:
        path = path.resolve()
        path.parent.mkdir(parents=True, exist_ok=True)
        tasks = path.with_suffix(".tasks")
        tasks.write_text("".join(f"{r.id}\n" for r in rs))
        logs = path.parent / "slurm-logs"
        logs.mkdir(parents=True, exist_ok=True)
        path.write_text(SLURM.format(last=len(rs) - 1, ntasks=max(r.np for r in rs), time=time_limit,
                                     logs=logs, extra="\n".join(f"#SBATCH {e}" for e in extra), script=self.script(),
                                     root=self.cat.root, launcher=launcher, runs=self.runs, results=self.results,
                                     tasks=tasks, dry="--dry-run" if dry else ""))
        path.chmod(0o755)
        return path

    def would_run(self, r: Run) -> str:
        d = self.run_dir(r)
        return shlex.join(self.lammps_command(r, d, self.deck.resumable(d), self.default_rsteps(r)))

    def task(self, index: int, tasks: Path, dry: bool) -> int:
        ids = [x for x in tasks.read_text().split() if x]
        if not 0 <= index < len(ids):
            print(f"reproduce --task: index {index} outside 0..{len(ids) - 1}", file=sys.stderr)
            return 2
        r = self.cat.resolve_targets([ids[index]])[0]
        if dry:
            print(f"[task {index}] {r.id}: {self.state(r)}; would run: {self.would_run(r)}")
            return 0
        return self.run_all([r], jobs=r.np, progress_every=60.0)

    # -------------------------------------------------------------- main

    def main(self, argv: list[str] | None = None) -> int:
        """The driver's command line (inputs/reproduce.py, luding-run)."""
        cat = self.cat
        ap = argparse.ArgumentParser(prog="reproduce", description=cat.doc.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter,
                                     epilog="\n".join(cat.doc.split("\n")[2:]))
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
        ap.add_argument("--index", action="store_true", help="write results/index.csv (every kept run, its studies)")
        ap.add_argument("--curves", action="store_true", help="write each study folder's curves.csv.gz")
        ap.add_argument("--queue", type=Path, metavar="FILE", help="run the targets listed in FILE, re-read after each run")
        ap.add_argument("--force", action="store_true", help="run even if current")
        ap.add_argument("--progress", type=float, default=10.0, help="seconds between progress lines")
        a = ap.parse_args(argv)

        if a.task is not None:
            if not a.tasks:
                ap.error("--task needs --tasks FILE")
            return self.task(a.task, a.tasks, a.dry_run)
        if a.queue:
            # a queue that may be edited while it runs: the first target in the file (one per line,
            # '#' comments) that is neither current nor tried yet runs next
            tried: set[str] = set()
            while True:
                lines = [x.split("#")[0].strip() for x in a.queue.read_text().splitlines()]
                todo = [r for r in cat.resolve_targets([x for x in lines if x])
                        if r.id not in tried and not self.is_current(r) and not self.running_pid(self.run_dir(r))]
                if not todo:
                    return 0
                tried.add(todo[0].id)
                self.run_all([todo[0]], a.jobs, False, a.progress)
        if a.table or a.figures or a.index or a.curves or a.check:
            # what these read is derived (git-ignored): made for the kept runs that lack it
            ensure_derived(kept_runs(self.results))
        if a.index or a.curves:
            for p in (cat.index() if a.index else []) + (cat.curves() if a.curves else []):
                print(p)
            return 0
        if a.table:
            print(write_table(self.results))
            return 0
        if a.figures:
            for p in cat.figures(cat.resolve_targets(a.targets)):
                print(p)
            return 0
        if a.check:
            return self.check(cat.resolve_targets([a.check])[0], a.check_numax, a.check_tol)
        rs = cat.resolve_targets(a.targets or (["all"] if a.list else []))
        if a.list and a.json:
            print(json.dumps([{"id": r.id, "knobs": r.k, "np": r.np, "note": r.note, "state": self.state(r)}
                              for r in rs]))
            return 0
        if a.list:
            for r in rs:
                print(f"{r.id:<48} {self.state(r):<36} {r.note}")
            return 0
        if not rs:
            ap.error("give a run or a study (see --list)")
        if a.slurm:
            p = self.write_slurm(rs, Path(a.slurm), a.time, a.launcher, a.sbatch, a.dry_run)
            print(f"wrote {p} ({len(rs)} tasks) and {p.with_suffix('.tasks')}; submit with: sbatch {p}")
            return 0
        if a.reduce:
            for r in rs:
                print(self.reduce(r))
            return 0
        if a.dry_run:
            for r in rs:
                print(f"{r.id}: {self.state(r)}" + ("" if self.is_current(r) else f"; would run: {self.would_run(r)}"))
            return 0
        return self.run_all(rs, a.jobs, a.force, a.progress)
