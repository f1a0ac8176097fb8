"""Helpers for tests that run the project's LAMMPS with the plugin loaded.

Importing this module applies the environment of build/env.sh (PATH,
LAMMPS_PLUGIN_PATH, MPI settings), so `python -m pytest tests` works without
sourcing it first.
"""

from __future__ import annotations

import importlib.util
import os
import shlex
import subprocess
import sys
from pathlib import Path
from types import ModuleType

ROOT = Path(__file__).resolve().parents[1]
BUILD = Path(os.environ.get("BUILD_DIR", ROOT / "build"))


def _load_env_sh() -> None:
    env_sh = BUILD / "env.sh"
    if not env_sh.exists():
        raise RuntimeError(f"{env_sh} not found: run `make test` (or cmake/setup.sh) first")
    out = subprocess.run(
        ["bash", "-c", f"source {shlex.quote(str(env_sh))} && env -0"],
        check=True, capture_output=True).stdout
    for entry in out.split(b"\0"):
        if b"=" in entry:
            key, value = entry.decode().split("=", 1)
            os.environ[key] = value


_load_env_sh()
# a developer can point the tests at another build of the plugin
if os.environ.get("LUDING_PLUGIN_DIR"):
    os.environ["LAMMPS_PLUGIN_PATH"] = os.environ["LUDING_PLUGIN_DIR"]

from lammps import lammps  # noqa: E402  (needs the environment above)


_open: list[lammps] = []


def new_lammps(*, screen: bool = False) -> lammps:
    """A LAMMPS instance with the plugin loaded from LAMMPS_PLUGIN_PATH.

    LAMMPS keeps one plugin list per process: an instance made while another is
    still open does not get the plugin's styles, so close each when done
    (close_all() does it for those a failing test left open)."""
    args = ["-log", "none", "-nocite"]
    if not screen:
        args += ["-screen", "none"]
    instance = lammps(cmdargs=args)
    _open.append(instance)
    return instance


def close_all() -> None:
    while _open:
        instance = _open.pop()
        if instance.lmp is not None:
            instance.close()


from luding_analysis.jobs.launch import child_env as _child_env  # noqa: E402,F401  (the tests' name for it)


def run_lmp(script: str, tmp_path: Path, *, np: int = 1, extra: list[str] | None = None,
            check: bool = True, timeout: float = 600, plugins: bool = True) -> subprocess.CompletedProcess:
    """Run an input script with the lmp executable (under mpirun when np > 1); without `plugins`
    as stock LAMMPS (LAMMPS_PLUGIN_PATH empty)."""
    deck = tmp_path / "in.test"
    deck.write_text(script)
    cmd = ["lmp", "-in", str(deck), "-log", str(tmp_path / "log.lammps"), "-nocite"] + (extra or [])
    if np > 1:
        cmd = ["mpirun", "-np", str(np)] + cmd
    env = _child_env()
    if not plugins:
        env["LAMMPS_PLUGIN_PATH"] = ""
    proc = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=timeout, env=env)
    if check and proc.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)} failed:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}")
    return proc


COMPRESS = ROOT / "inputs" / "run_compress.sh"


def run_compress(out: Path, *args: str, np_: int = 1, timeout: float = 600,
                 check: bool = True) -> subprocess.CompletedProcess:
    """inputs/run_compress.sh into the run folder out (on np_ MPI ranks), with its options and
    -var knobs; unless check is False the test fails when it does not exit 0."""
    cmd = ["bash", str(COMPRESS), str(out)] + (["--np", str(np_)] if np_ > 1 else []) + list(args)
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=_child_env())
    if check:
        assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return proc


def load_script(path: Path, name: str) -> ModuleType:
    """A script of the project (inputs/reproduce.py, a helper of inputs/liggghts/) as a module, loaded
    from its file: the tests need no sys.path edits to reach it."""
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


#: contact counts (as compute contact/atom sums them: 2 per contact) that two runs of one scene on
#: other ranks may differ by after a chaotic stretch: one contact, that sits within the runs'
#: round-off of touching (a different summation order moves it; see tests/README.md)
CONTACT_SLACK = 2


def assert_contacts_agree(got, ref, slack: int = CONTACT_SLACK) -> None:
    """Contact counts of two runs that differ only in their summation order (ranks, threads):
    equal but for `slack` (scalars or arrays of one count per output line)."""
    import numpy as np

    got, ref = np.asarray(got, dtype=float), np.asarray(ref, dtype=float)
    assert got.shape == ref.shape and np.all(ref > 0), (got, ref)
    worst = np.abs(got - ref).max()
    assert worst <= slack, f"contact counts differ by {worst:g} (allowed {slack}): {got} against {ref}"


def kokkos_binary(module_level: bool = False) -> str:
    """The KOKKOS LAMMPS ($LMP_KOKKOS, from KOKKOS_SOURCE=... make setup): without it a test (or,
    with module_level, a test file) is skipped, unless LUDING_REQUIRE_KOKKOS=1 (CI), where it fails."""
    import pytest

    binary = os.environ.get("LMP_KOKKOS", "")
    if not (binary and Path(binary).is_file()):
        if os.environ.get("LUDING_REQUIRE_KOKKOS") == "1":
            raise RuntimeError("LUDING_REQUIRE_KOKKOS=1 but no KOKKOS build ($LMP_KOKKOS): "
                               "KOKKOS_SOURCE=/path/to/kokkos-4.5.01.tar.xz make setup")
        pytest.skip("no KOKKOS build ($LMP_KOKKOS; KOKKOS_SOURCE=... make setup)", allow_module_level=module_level)
    return binary
