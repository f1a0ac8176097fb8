"""What a scene's study driver (inputs/drum/study.py, inputs/hopper/study.py) shares: keeping a
finished run in results/ (its compressed log and provenance.json), telling whether a kept run is
current, and the command line (run what is not current, then redraw the table)."""

from __future__ import annotations

import argparse
import gzip
import json
import shutil
import subprocess
from pathlib import Path
from typing import Callable, Mapping, Sequence

from luding_analysis.jobs.launch import child_env
from luding_analysis.io.machine import describe
from luding_analysis.io.provenance import analysis_commit


def checkout_commit(root: Path) -> str:
    """HEAD of the checkout at root, marked '(modified)' when tracked files outside results/ differ
    from it (the record is what the studies write while they run, not the code they run)."""
    def git(*args: str) -> str:
        return subprocess.run(["git", *args], cwd=root, capture_output=True, text=True).stdout.strip()
    dirty = bool(git("status", "--porcelain", "--untracked-files=no", "--", ".", ":!results"))
    return git("rev-parse", "HEAD") + (" (modified)" if dirty else "")


def data_from_restart(restart: Path, data: Path) -> Path:
    """A LAMMPS restart file as a data file without coefficients or fix sections (what LIGGGHTS'
    read_data takes: the peers start from this plugin's filled or poured state)."""
    script = data.with_suffix(".write_data.in")
    script.write_text(f"read_restart {restart}\nwrite_data {data} nocoeff nofix\n")
    subprocess.run(["lmp", "-in", str(script), "-log", "none", "-screen", "none", "-nocite"], cwd=data.parent,
                   env=child_env(), check=True, capture_output=True)
    return data


def lammps_command(deck: str, work: Path, knobs: Mapping[str, str], ranks: int, *extra: str) -> list[str]:
    """A study's LAMMPS run: deck on ranks MPI ranks, its log in work (no screen), extra
    arguments and then the knobs as -var NAME VALUE."""
    cmd = ["mpirun", "-np", str(ranks), "lmp", "-in", deck, "-var", "out", str(work), "-log", str(work / "log.lammps"),
           "-screen", "none", "-nocite", *extra]
    for k, v in knobs.items():
        cmd += ["-var", k, v]
    return cmd


def failure(cmd: Sequence[str], root: Path, log: Path) -> str | None:
    """Run a study's command in root: None when it succeeds, else the tail of its log (or of its
    standard error when it wrote no log)."""
    proc = subprocess.run(list(cmd), cwd=root, env=child_env(), capture_output=True, text=True)
    if proc.returncode == 0:
        return None
    return log.read_text()[-1500:] if log.is_file() else proc.stderr[-1500:]


def keep_run(dest: Path, log: Path, *, root: Path, deck: str, knobs: Mapping[str, str], command: Sequence[str],
             ranks: int, version: str) -> None:
    """Copy a finished run's log (gzip) into dest with its provenance.json: deck, commit, program
    version, knobs, ranks, machine and the command (paths relative to root)."""
    dest.mkdir(parents=True, exist_ok=True)
    prov = {"deck": deck, "git_commit": checkout_commit(root), "lammps_version": version, "params": dict(knobs),
            "ranks": ranks, "machine": describe(),
            "command": " ".join(str(c).replace(str(root) + "/", "") for c in command)}
    (dest / "provenance.json").write_text(json.dumps(prov, indent=1) + "\n")
    with open(log, "rb") as src, gzip.open(dest / "log.lammps.gz", "wb") as gz:
        shutil.copyfileobj(src, gz)


def is_kept(dest: Path, knobs: Mapping[str, str], products: Sequence[str] = ()) -> bool:
    """A kept run is current when its log, provenance.json and products are there and its
    provenance holds these knobs."""
    prov = dest / "provenance.json"
    if not all((dest / f).is_file() for f in ("provenance.json", "log.lammps.gz", *products)):
        return False
    params = json.loads(prov.read_text()).get("params", {})
    return all(str(params.get(k)) == v for k, v in knobs.items())


def figure_provenance(root: Path, results: Path, runs: Sequence[str], script: str) -> dict:
    """The provenance a study's figure carries: the command that draws it and each run's
    provenance.json."""
    return {"made_by": f"{script} --table", "analysis_commit": analysis_commit(root),
            "analysis_command": f"python {script} --table",
            "runs": [dict(json.loads((results / r / "provenance.json").read_text()), name=r) for r in sorted(runs)]}


def main(description: str, tag: str, root: Path, catalogue: Callable[[], dict[str, dict[str, str]]],
         is_current: Callable[[str, dict[str, str]], bool], run_one: Callable[[str, dict[str, str]], str],
         table: Callable[[], list[Path]]) -> int:
    """`[PREFIX ...] [--jobs J] [--list] [--table]`: list the runs and their state, or run those
    (whose id starts with a PREFIX) that are not current, J at a time, then rewrite the products."""
    from concurrent.futures import ThreadPoolExecutor

    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("prefixes", nargs="*", metavar="PREFIX", help="only the runs whose id starts so")
    parser.add_argument("--jobs", type=int, default=1, help="runs at a time (default 1)")
    parser.add_argument("--list", action="store_true", help="the runs and whether they are current")
    parser.add_argument("--table", action="store_true", help="only rewrite the table and the figure")
    args = parser.parse_args()
    runs = {r: k for r, k in catalogue().items() if not args.prefixes or r.startswith(tuple(args.prefixes))}
    if args.list:
        width = max((len(r) for r in runs), default=0) + 2
        for r, k in runs.items():
            print(f"{r:{width}s} {'current' if is_current(r, k) else 'not run'}  {k}")
        return 0
    if not args.table:
        todo = {r: k for r, k in runs.items() if not is_current(r, k)}
        with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
            for message in pool.map(lambda item: run_one(*item), todo.items()):
                print(f"[{tag}] {message}", flush=True)
    for path in table():
        print(f"[{tag}] wrote {path.relative_to(root)}")
    return 0
