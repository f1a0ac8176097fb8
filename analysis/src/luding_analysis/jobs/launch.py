"""Running LAMMPS (or LIGGGHTS) from Python: the child environment and one call that runs a deck
and returns its log.  Used by the benchmarks and the tests; the analysis itself runs nothing."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path
from typing import Sequence

from luding_analysis.io.logs import ThermoLog, read_log

#: MPI settings a child mpirun needs (set by build/env.sh for running as root)
MPI_SETTINGS = {"OMPI_ALLOW_RUN_AS_ROOT", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "OMPI_MCA_rmaps_base_oversubscribe"}


def child_env() -> dict[str, str]:
    """The environment without what MPI set up for this (singleton) process: a child mpirun
    would take it for its own and fail without a word."""
    env = {k: v for k, v in os.environ.items()
           if k in MPI_SETTINGS or not k.startswith(("OMPI_", "PMIX_", "OPAL_", "PRTE_"))}
    env.setdefault("OMP_NUM_THREADS", "1")
    return env


def run_deck(script: str, workdir: Path, *, ranks: int = 1, program: str = "lmp",
             extra: Sequence[str] = (), timeout: float | None = None) -> tuple[str, ThermoLog]:
    """Write `script` to workdir, run it (under mpirun for ranks > 1), and return its output and
    its log as read by the analysis (loop_seconds, loop_steps, thermo columns)."""
    deck, log = workdir / "in.deck", workdir / "log.deck"
    deck.write_text(script)
    cmd = [program, "-in", str(deck), "-log", str(log)] + (["-nocite"] if program == "lmp" else []) + list(extra)
    if ranks > 1:
        cmd = ["mpirun", "-np", str(ranks)] + cmd
    # LIGGGHTS may print stray non-UTF-8 bytes
    proc = subprocess.run(cmd, cwd=workdir, capture_output=True, text=True, errors="replace", env=child_env(),
                          timeout=timeout)
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed:\n{proc.stdout[-2000:]}{proc.stderr[-2000:]}")
    return proc.stdout, read_log(log)
