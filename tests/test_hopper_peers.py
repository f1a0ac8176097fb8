"""The hopper's peers (inputs/hopper): the same small filled silo discharged in LIGGGHTS 3.8.0
(in.hopper_liggghts: model luding, a primitive cylinder and a mesh floor) and read by the
analysis as in.hopper's own discharges are: mass leaves through the orifice at a rate near this
plugin's, nothing is lost.  About 25 s; the LIGGGHTS part needs Debian's `liggghts`."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

from luding_analysis.hopper import read_discharge, write_floor_stl
from luding_analysis.launch import child_env

ROOT = Path(__file__).resolve().parents[1]
SMALL = ["-var", "R", "5", "-var", "H", "8", "-var", "tfill", "6"]


def run(cmd: list[str], cwd: Path) -> str:
    proc = subprocess.run(cmd, cwd=cwd, env=child_env(), capture_output=True, text=True, errors="replace")
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    return proc.stdout


def checks(out: str) -> dict[str, float]:
    return {line.split()[1]: float(line.split()[2]) for line in out.splitlines() if line.startswith("CHECK ")}


@pytest.fixture(scope="module")
def filled(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("hopper")
    run(["mpirun", "-np", "2", "lmp", "-in", str(ROOT / "inputs/hopper/in.hopper"), "-var", "stage", "fill",
         "-var", "out", str(d), "-log", "none", "-nocite", *SMALL], d)
    return d


def discharge(filled: Path, tag: str, extra: list[str]) -> tuple[dict[str, float], float]:
    log = filled / f"log.{tag}"
    out = run(["mpirun", "-np", "2", "lmp", "-in", str(ROOT / "inputs/hopper/in.hopper"), "-var", "stage", "flow",
               "-var", "start", str(filled / "restart.filled"), "-var", "R", "5", "-var", "D", "5", "-var", "tflow", "16",
               "-log", str(log), "-nocite", *extra], filled)
    return checks(out), read_discharge(log, skip=4.0).rate


@pytest.fixture(scope="module")
def own(filled: Path) -> tuple[dict[str, float], float]:
    """This plugin's discharge of the small silo: its checks and its rate."""
    return discharge(filled, "luding", [])


@pytest.mark.skipif(shutil.which("liggghts") is None, reason="liggghts not installed")
def test_liggghts_discharges_the_same_silo(filled: Path, own) -> None:
    own, own_rate = own
    (filled / "wd.in").write_text(f"read_restart {filled / 'restart.filled'}\nwrite_data {filled / 'filled.data'} nocoeff nofix\n")
    run(["lmp", "-in", "wd.in", "-log", "none", "-screen", "none", "-nocite"], filled)
    write_floor_stl(filled / "floor.stl", 0.5 * 5 + 0.5, 6.0, 6.0)
    out = run(["mpirun", "-np", "2", "liggghts", "-in", str(ROOT / "inputs/hopper/in.hopper_liggghts"),
               "-var", "data", str(filled / "filled.data"), "-var", "stl", str(filled / "floor.stl"),
               "-var", "R", "5", "-var", "D", "5", "-var", "tflow", "16", "-log", str(filled / "log.liggghts")], filled)
    theirs = checks(out)
    assert theirs["lost"] == 0 and own["lost"] == 0
    assert theirs["discharged"] > 10 and own["discharged"] > 10
    rate = read_discharge(filled / "log.liggghts", skip=4.0).rate
    # one small silo, one seed: the same law in two codes flows at rates within a factor 1.5
    assert 1 / 1.5 < rate / own_rate < 1.5


def test_granular_discharges_the_same_silo(filled: Path, own) -> None:
    own, own_rate = own
    theirs, rate = discharge(filled, "granular", ["-var", "model", "granular"])
    assert theirs["lost"] == 0 and theirs["discharged"] > 10
    assert "deep_overlaps" not in theirs and own["deep_overlaps"] == 0
    assert 1 / 1.5 < rate / own_rate < 1.5
