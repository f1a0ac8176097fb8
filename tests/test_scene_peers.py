"""The scenes' peers: the hopper's small silo (inputs/hopper) filled and discharged by each law
itself, in LIGGGHTS 3.8.0 (in.hopper_liggghts: model luding, a primitive cylinder and a mesh floor)
and in LAMMPS granular (in.hopper -var model granular), and this plugin's filled silo discharged in
LIGGGHTS, read by the analysis as in.hopper's own discharges are (mass leaves at a rate near this
plugin's, nothing is lost); a discharge refuses a silo another law filled; the drum's poured state (inputs/drum) turned in LIGGGHTS (in.drum_liggghts: a
mesh drum turned by fix move/mesh) and its surface read from the dump.  About 40 s; the LIGGGHTS
parts need Debian's `liggghts`."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

from luding_analysis.studies.hopper import read_discharge, write_floor_mesh
import numpy as np

from luding_analysis.studies.drum import drum_angles
from luding_analysis.io.dumps import read_frames
from luding_analysis.io.meshes import closed_cylinder, write_stl
from luding_analysis.jobs.scene_study import data_from_restart
from luding_analysis.jobs.launch import child_env

ROOT = Path(__file__).resolve().parents[1]
SMALL = ["-var", "R", "5", "-var", "H", "8", "-var", "tfill", "6"]


def run(cmd: list[str], cwd: Path) -> str:
    proc = subprocess.run(cmd, cwd=cwd, env=child_env(), capture_output=True, text=True, errors="replace")
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    return proc.stdout


def checks(out: str) -> dict[str, float]:
    return {line.split()[1]: float(line.split()[2]) for line in out.splitlines() if line.startswith("CHECK ")}


def free_surface(out: str) -> float:
    """The settled bed's height above the floor, as the decks print it when the silo is filled."""
    line = next(line for line in out.splitlines() if line.startswith("hopper: filled,"))
    return float(line.split("free surface at")[1].split()[0])


def assert_settled(out: str) -> None:
    """The small silo's bed settles to about its H = 8 (a random packing, not the start lattice's
    0.31 volume fraction, which would stand about 13 high)."""
    assert 0.85 * 8 < free_surface(out) < 1.1 * 8, free_surface(out)


def fill(d: Path, model: str) -> Path:
    out = run(["mpirun", "-np", "2", "lmp", "-in", str(ROOT / "inputs/hopper/in.hopper"), "-var", "stage", "fill",
               "-var", "model", model, "-var", "out", str(d), "-log", "none", "-nocite", *SMALL], d)
    assert_settled(out)
    return d


@pytest.fixture(scope="module")
def filled(tmp_path_factory) -> Path:
    return fill(tmp_path_factory.mktemp("hopper"), "luding")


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
    data_from_restart(filled / "restart.filled", filled / "filled.data")
    write_floor_mesh(filled / "floor.stl", 5, R=5)
    out = run(["mpirun", "-np", "2", "liggghts", "-in", str(ROOT / "inputs/hopper/in.hopper_liggghts"),
               "-var", "fill", "0", "-var", "data", str(filled / "filled.data"), "-var", "stl", str(filled / "floor.stl"),
               "-var", "R", "5", "-var", "D", "5", "-var", "tflow", "16", "-log", str(filled / "log.liggghts")], filled)
    theirs = checks(out)
    assert theirs["lost"] == 0 and own["lost"] == 0
    assert theirs["discharged"] > 10 and own["discharged"] > 10
    rate = read_discharge(filled / "log.liggghts", skip=4.0).rate
    # one small silo, one seed: the same law in two codes flows at rates within a factor 1.5
    assert 1 / 1.5 < rate / own_rate < 1.5


@pytest.mark.skipif(shutil.which("liggghts") is None, reason="liggghts not installed")
def test_liggghts_fills_and_discharges_its_own_silo(tmp_path: Path, own) -> None:
    own, own_rate = own
    write_floor_mesh(tmp_path / "floor.stl", 5, R=5)
    out = run(["mpirun", "-np", "2", "liggghts", "-in", str(ROOT / "inputs/hopper/in.hopper_liggghts"),
               "-var", "stl", str(tmp_path / "floor.stl"), "-var", "R", "5", "-var", "H", "8", "-var", "tfill", "6",
               "-var", "D", "5", "-var", "tflow", "16", "-log", str(tmp_path / "log.liggghts")], tmp_path)
    assert_settled(out)
    theirs = checks(out)
    assert theirs["lost"] == 0 and theirs["discharged"] > 10
    rate = read_discharge(tmp_path / "log.liggghts", skip=4.0).rate
    assert 1 / 1.5 < rate / own_rate < 1.5


@pytest.fixture(scope="module")
def granular_filled(tmp_path_factory) -> Path:
    return fill(tmp_path_factory.mktemp("hopper_granular"), "granular")


def test_granular_discharges_a_silo_it_filled(granular_filled: Path, own) -> None:
    own, own_rate = own
    assert (granular_filled / "restart.filled.law").read_text().split() == ["granular"]
    theirs, rate = discharge(granular_filled, "granular", ["-var", "model", "granular"])
    assert theirs["lost"] == 0 and theirs["discharged"] > 10
    assert "deep_overlaps" not in theirs and own["deep_overlaps"] == 0
    assert 1 / 1.5 < rate / own_rate < 1.5


@pytest.mark.parametrize("law, other", [("granular", "luding"), ("luding", "granular")])
def test_a_discharge_refuses_a_silo_another_law_filled(filled: Path, granular_filled: Path, law: str,
                                                       other: str) -> None:
    silo = granular_filled if law == "granular" else filled
    proc = subprocess.run(["mpirun", "-np", "2", "lmp", "-in", str(ROOT / "inputs/hopper/in.hopper"), "-var", "stage",
                           "flow", "-var", "start", str(silo / "restart.filled"), "-var", "model", other, "-var", "D",
                           "5", "-var", "R", "5", "-log", "none", "-nocite"], cwd=silo, env=child_env(),
                          capture_output=True, text=True, errors="replace")
    assert proc.returncode != 0
    assert f"was filled with model {law}, not model {other}" in proc.stdout


@pytest.mark.skipif(shutil.which("liggghts") is None, reason="liggghts not installed")
def test_liggghts_turns_the_poured_drum(tmp_path: Path) -> None:
    run(["mpirun", "-np", "2", "lmp", "-in", str(ROOT / "inputs/drum/in.drum"), "-var", "N", "500", "-var", "tpour", "8000",
         "-var", "trot", "0", "-var", "grains", "plain", "-var", "save", "1", "-var", "out", str(tmp_path),
         "-log", "none", "-nocite"], tmp_path)
    data_from_restart(tmp_path / "restart.drum", tmp_path / "poured.data")
    write_stl(tmp_path / "drum.stl", closed_cylinder(15.0, 0.0, 20.0, (15.0, 15.0), 96), "drum")
    out = run(["mpirun", "-np", "2", "liggghts", "-in", str(ROOT / "inputs/drum/in.drum_liggghts"), "-var", "data",
               str(tmp_path / "poured.data"), "-var", "stl", str(tmp_path / "drum.stl"), "-var", "out", str(tmp_path),
               "-var", "trot", "2000", "-log", str(tmp_path / "log.liggghts")], tmp_path)
    assert checks(out)["atoms"] >= 990          # the poured drum keeps its particles (a stray one may fly off)
    angles = drum_angles(tmp_path / "dump.rotation.lammpstrj")
    assert len(angles) == 3 and all(abs(a.angle) < 60 for a in angles)
    # the mesh holds the bed: after a time unit (a free fall of 5 d) no sphere has left the drum
    # (the pour leaves a stray one or two outside it, in LAMMPS' deck too)
    def outside(frame) -> int:
        r = np.hypot(frame.positions[:, 0] - 15.0, frame.positions[:, 1] - 15.0)
        return int(np.sum(r + frame.radii > 15.0 + 0.05))
    frames = list(read_frames(tmp_path / "dump.rotation.lammpstrj"))
    assert outside(frames[-1]) <= outside(frames[0]) <= 2
