"""A short trajectory through everything the model object holds (tests/decks/in.model_trajectory:
a mixture of blocks, walls that take each type's blocks and the pair's options, growth), against
the one the plugin gave before the model object was written (commit 8f482906, the fixture), and
against its twins that differ only in summation order: OpenMP threads (`-sf omp`, which also
swaps in LAMMPS' OpenMP neighbour lists) and luding/kk.

The span (400 steps from a lattice) is short enough that round-off does not reach the compared
digits: the twins differ by at most 6e-13 of the rms speed (2 ranks with newton off, 2 OpenMP
threads, luding/kk on 2 threads; measured on the AMD EPYC VM), the tolerance is 1e-9, and a changed
option (coulomb repulsive instead of net) moves the speeds by 0.99 of their rms."""

from __future__ import annotations

import gzip
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

from grow_helpers import read_dump
from lammps_helpers import ROOT, _child_env, kokkos_binary

DECK = ROOT / "tests" / "decks" / "in.model_trajectory"
FIXTURE = ROOT / "tests" / "fixtures" / "model_trajectory_8f482906.lammpstrj.gz"
TOLERANCE = 1e-9


def run_deck(out: Path, *, np_: int = 2, lmp: list[str] | None = None, knobs: tuple[str, ...] = ()) -> dict:
    """The deck's last state (the dump it writes), run in out."""
    cmd = (lmp or ["lmp"]) + ["-in", str(DECK), "-log", "none", "-nocite", "-var", "out", str(out), *knobs]
    if np_ > 1:
        cmd = ["mpirun", "-np", str(np_)] + cmd
    env = _child_env()
    proc = subprocess.run(cmd, cwd=out, capture_output=True, text=True, timeout=300, env=env)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return read_dump(out / "dump.trajectory")[-1]


def differences(got: dict, ref: dict) -> tuple[float, float, float]:
    """Largest difference in position (of the box), velocity and angular velocity (of their rms)."""
    assert np.array_equal(got["id"], ref["id"]) and np.array_equal(got["type"], ref["type"])
    out = []
    for keys, scale in ((("x", "y", "z"), np.max(ref["box"])), (("vx", "vy", "vz"), None),
                        (("omegax", "omegay", "omegaz"), None)):
        a = np.stack([got[k] for k in keys], 1)
        b = np.stack([ref[k] for k in keys], 1)
        s = scale if scale is not None else np.sqrt(np.mean(np.sum(b * b, axis=1)))
        out.append(float(np.abs(a - b).max() / s))
    return tuple(out)


@pytest.fixture(scope="module")
def plain(tmp_path_factory):
    return run_deck(tmp_path_factory.mktemp("plain"))


def test_the_trajectory_is_the_one_before_the_model_object(plain, tmp_path):
    fixture = tmp_path / "fixture.lammpstrj"
    fixture.write_bytes(gzip.decompress(FIXTURE.read_bytes()))
    ref = read_dump(fixture)[-1]
    assert len(ref["id"]) == 270 and ref["step"] == 400
    assert max(differences(plain, ref)) < TOLERANCE, differences(plain, ref)


def test_a_changed_option_leaves_the_tolerance(plain, tmp_path):
    """The comparison can fail: the walls and pairs with the repulsive Coulomb limit move away."""
    repulsive = run_deck(tmp_path, knobs=("-var", "coulomb", "repulsive"))
    assert min(differences(repulsive, plain)[1:]) > 1e3 * TOLERANCE, differences(repulsive, plain)


def test_openmp_threads_give_the_same_trajectory(plain, tmp_path):
    """-sf omp on 2 threads: LAMMPS would make the contact-history fix NEIGH_HISTORY/OMP, which hands
    delta_max and the rolling and torsion springs over negated (the plugin asks for the plain fix:
    with the OMP one the speeds left the trajectory by 7 % after the first neighbour-list build)."""
    threads = run_deck(tmp_path, np_=1, lmp=["lmp", "-sf", "omp", "-pk", "omp", "2"])
    assert max(differences(threads, plain)) < TOLERANCE, differences(threads, plain)


def test_newton_off_and_kokkos_give_the_same_trajectory(plain, tmp_path):
    """newton off on 2 ranks, and luding/kk (walls and growth in their kk variants) on 2 threads."""
    off = run_deck(tmp_path, knobs=("-var", "newton", "off"))
    assert max(differences(off, plain)) < TOLERANCE, differences(off, plain)
    kk = tmp_path / "kk"
    kk.mkdir()
    lmp_kk = [kokkos_binary(), "-k", "on", "t", "2", "-sf", "kk", "-pk", "kokkos", "newton", "off", "neigh", "half"]
    got = run_deck(kk, np_=1, lmp=lmp_kk, knobs=("-var", "newton", "off"))
    assert max(differences(got, plain)) < TOLERANCE, differences(got, plain)
