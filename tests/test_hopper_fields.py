"""The silo's fields mode (inputs/hopper/in.hopper -var fields 1) on the small silo: the filled
state's and the discharge's dumps and wall loads, read as luding_analysis.studies.janssen reads
them.  At rest the walls carry the weight; the side wall's load along it never exceeds mu_w times
its normal load (Coulomb's bound, contact by contact)."""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pytest

from luding_analysis.jobs.launch import child_env
from luding_analysis.studies.janssen import measure

ROOT = Path(__file__).resolve().parents[1]
DECK = str(ROOT / "inputs/hopper/in.hopper")
SMALL = ["-var", "R", "5", "-var", "H", "8", "-var", "tfill", "12", "-var", "muw", "0.3", "-var", "fields", "1"]
MUW, RADIUS, FLOOR = 0.3, 5.0, 6.0


def lmp(d: Path, *knobs: str) -> subprocess.CompletedProcess:
    d.mkdir(exist_ok=True)
    return subprocess.run(["mpirun", "-np", "2", "lmp", "-in", DECK, "-var", "out", str(d), "-log", str(d / "log.lammps"),
                           "-nocite", *SMALL, *knobs], cwd=d, env=child_env(), capture_output=True, text=True)


@pytest.fixture(scope="module")
def filled(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("silo") / "fill"
    proc = lmp(d, "-var", "stage", "fill")
    assert proc.returncode == 0, proc.stdout[-2000:]
    return d


def test_a_filled_silo_rests_on_its_walls(filled: Path):
    p = measure(filled, "fill", filled / "log.lammps", RADIUS, FLOOR)
    loads = p.loads
    assert p.frames == 1
    assert -(loads.side_z + loads.floor_z) / loads.weight == pytest.approx(1.0, abs=0.02)
    assert abs(loads.side_z) <= MUW * loads.side_normal * (1 + 1e-12)
    szz = np.array(p.sigma_zz)
    # from 2 d above the floor (below, the kernel reaches into the floor) to the surface and above
    assert np.isfinite(szz).all() and (np.diff(szz[3:]) < 0).all() and szz[3] > 0


def test_a_discharge_averages_its_frames_and_its_wall_loads(filled: Path):
    d = filled.parent / "flow"
    proc = lmp(d, "-var", "stage", "flow", "-var", "start", str(filled / "restart.filled"), "-var", "D", "5",
               "-var", "tskip", "1", "-var", "tflow", "1")
    assert proc.returncode == 0, proc.stdout[-2000:]
    p = measure(d, "flow", d / "log.lammps", RADIUS, FLOOR)
    assert p.frames == 3
    assert p.loads.weight > 0 and p.loads.side_normal > 0.5 * p.loads.weight
    assert 0 < -p.loads.side_z <= MUW * p.loads.side_normal * (1 + 1e-12)


def test_fields_need_a_discharge_in_frames(filled: Path):
    proc = lmp(filled.parent / "bad", "-var", "stage", "flow", "-var", "start", str(filled / "restart.filled"),
               "-var", "D", "4", "-var", "tflow", "0.7")
    assert proc.returncode != 0 and "fields 1 takes tflow in steps of 0.5 (tflow 0.7)" in proc.stdout
