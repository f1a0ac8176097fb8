"""Shared fixtures of the analysis tests."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

FIXTURES = Path(__file__).resolve().parent / "fixtures"


@pytest.fixture
def fixtures() -> Path:
    return FIXTURES


def write_dump(path: Path, frames: list[tuple[int, np.ndarray, np.ndarray]], box: float,
               shuffle: bool = True) -> None:
    """A LAMMPS text dump (dump custom id type x y z radius vx vy vz) with ids in random order."""
    rng = np.random.default_rng(7)
    with open(path, "w") as fh:
        for step, pos, rad in frames:
            n = len(pos)
            order = rng.permutation(n) if shuffle else np.arange(n)
            fh.write(f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{n}\nITEM: BOX BOUNDS pp pp pp\n")
            for _ in range(3):
                fh.write(f"{0.0:.16e} {box:.16e}\n")
            fh.write("ITEM: ATOMS id type x y z radius vx vy vz\n")
            for i in order:
                x, y, z = pos[i]
                fh.write(f"{i + 1} 1 {x:.16g} {y:.16g} {z:.16g} {rad[i]:.16g} 0 0 0\n")


@pytest.fixture
def run_dir(tmp_path: Path) -> Path:
    """A RUN_DIR: the hand-made compression log, its provenance and two dumps of a jittered lattice."""
    d = tmp_path / "run_mu1"
    d.mkdir()
    shutil.copy(FIXTURES / "log.compress.lammps", d / "log.lammps")
    shutil.copy(FIXTURES / "provenance.json", d / "provenance.json")
    n, L = 6, 0.025
    a = L / n
    g = (np.arange(n) + 0.5) * a
    pos = np.array(np.meshgrid(g, g, g, indexing="ij")).reshape(3, -1).T
    rng = np.random.default_rng(3)
    for step in (20000, 50000):
        jit = pos + rng.normal(0, 0.02 * a, pos.shape)
        write_dump(d / f"dump.{step}.lammpstrj", [(step, jit, np.full(len(pos), 0.51 * a))], L)
    return d


@pytest.fixture
def big_run(tmp_path: Path) -> Path:
    """A RUN_DIR whose log follows the paper's two branches (enough points for every fit)."""
    import importlib.util
    spec = importlib.util.spec_from_file_location("make_fixtures", FIXTURES / "make_fixtures.py")
    make_fixtures = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(make_fixtures)
    two_branch_log = make_fixtures.two_branch_log

    d = tmp_path / "run_two"
    d.mkdir()
    two_branch_log(d / "log.lammps")
    shutil.copy(FIXTURES / "provenance.json", d / "provenance.json")
    return d


P_NU_COLUMNS = ["Step", "Time", "nu", "e", "p", "pdk", "C", "Ek_Ep", "Ncontact", "Nslide", "phase"]


def write_p_nu(root: Path, name: str, p: np.ndarray, e: np.ndarray, pdk: np.ndarray) -> Path:
    """A reduced run's p_nu.csv (root/name/p_nu.csv): quasi-static loading states (phase 1,
    E_k/E_p = 0.01) with C = 6 and 20 of 100 contacts sliding."""
    n = len(p)
    rows = np.column_stack([np.arange(n), np.arange(n) * 1e-3, 1 / (1 + e), e, p, pdk, np.full(n, 6.0),
                            np.full(n, 0.01), np.full(n, 100), np.full(n, 20), np.ones(n)])
    d = root / name
    d.mkdir(parents=True)
    np.savetxt(d / "p_nu.csv", rows, delimiter=",", header=",".join(P_NU_COLUMNS), comments="", fmt="%.10g")
    return d
