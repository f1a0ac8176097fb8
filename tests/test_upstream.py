"""The LAMMPS defects the project works around, each shown by its reproducer in tests/upstream/ on
stock LAMMPS 4 Feb 2025 (LAMMPS' own styles, the plugin not loaded): each test asserts that the
defect still shows, so that it fails, and the workaround can go, once LAMMPS is fixed.
docs/upstream.md says what each is, its cause as far as traced, and the fix it suggests."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

from lammps_helpers import ROOT, _child_env, kokkos_binary, run_lmp

DECKS = ROOT / "tests" / "upstream"


def stock(deck: str, where: Path, ranks: int, *args: str) -> None:
    """The reproducer `deck` in `where` with stock LAMMPS (no plugin on the path)."""
    where.mkdir(parents=True, exist_ok=True)
    run_lmp((DECKS / deck).read_text(), where, np=ranks, extra=list(args), plugins=False)


def relative_difference(a: Path, b: Path) -> float:
    x, y = np.loadtxt(a, skiprows=9), np.loadtxt(b, skiprows=9)
    assert x.shape == y.shape and np.array_equal(x[:, 0], y[:, 0])
    return float(np.abs(x[:, 1:] - y[:, 1:]).max() / np.abs(y[:, 1:]).max())


@pytest.mark.parametrize("ranks", [1, 2])
def test_write_restart_without_noinit_scrambles_contact_histories(tmp_path: Path, ranks: int):
    """gran/hooke/history: 100 steps straight, and with a write_restart after 50. With noinit
    the forces at the end are the straight run's; without it they are off by O(1) of the largest
    force (measured 0.33 on 1 rank, 0.35 on 2)."""
    runs = {"straight": "", "noinit": "write_restart half.restart noinit", "init": "write_restart half.restart"}
    for name, command in runs.items():
        stock("in.write_restart_history", tmp_path / name, ranks, "-var", "restart", command)
    dump = {name: tmp_path / name / "forces.dump" for name in runs}
    assert relative_difference(dump["noinit"], dump["straight"]) < 1e-12
    assert relative_difference(dump["init"], dump["straight"]) > 0.05   # the defect


@pytest.mark.parametrize("lattice, broken", [("sc", False), ("fcc", True)])
def test_neigh_history_kk_scrambles_more_than_eight_partners(tmp_path: Path, lattice: str, broken: bool):
    """gran/hooke/history/kk against gran/hooke/history: equal to round-off while every sphere has
    at most 8 contacts (sc, 6), O(1) apart once spheres have more (fcc, 12: measured 0.46)."""
    binary = kokkos_binary()
    deck = (DECKS / "in.neigh_history_kk_partners").read_text()
    stock_cpu, stock_kk = tmp_path / "cpu", tmp_path / "kk"
    for where in (stock_cpu, stock_kk):
        where.mkdir()
        (where / "in.test").write_text(deck)
    env = {**_child_env(), "LAMMPS_PLUGIN_PATH": "", "OMP_PROC_BIND": "false"}
    for where, cmd in ((stock_cpu, ["lmp"]), (stock_kk, [binary, "-k", "on", "t", "1", "-sf", "kk", "-pk", "kokkos",
                                                          "newton", "off", "neigh", "half"])):
        proc = subprocess.run(cmd + ["-in", "in.test", "-var", "lattice", lattice, "-log", "log.lammps", "-nocite"],
                              cwd=where, capture_output=True, text=True, timeout=300, env=env)
        assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert "gran/hooke/history/kk" in (stock_kk / "log.lammps").read_text()
    off = relative_difference(stock_kk / "state.dump", stock_cpu / "state.dump")
    assert (off > 0.05) if broken else (off < 1e-10), off


@pytest.mark.parametrize("again, broken", [("", True), ("pair_style granular", False)])
def test_granular_restart_restores_no_cutoff(tmp_path: Path, again: str, broken: bool):
    """pair_style granular read from a restart file has a cutoff of 0 where it is automatic: the
    force on atom 1 is 0 after the restart (21.24 before); given again, pair_style granular sizes
    it (in.hopper's workaround)."""
    where = tmp_path / "run"
    where.mkdir()
    proc = subprocess.run(["lmp", "-in", str(DECKS / "in.granular_restart_cutoff"), "-var", "again", again,
                           "-log", "none", "-nocite"], cwd=where, capture_output=True, text=True, timeout=300,
                          env={**_child_env(), "LAMMPS_PLUGIN_PATH": ""})
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    values = {line.split()[0]: (float(line.split()[2]), float(line.split()[4]))
              for line in proc.stdout.splitlines() if line.startswith(("BEFORE", "AFTER"))}
    (f0, p0), (f1, p1) = values["BEFORE"], values["AFTER"]
    assert abs(f0) > 1 and p0 > 1
    if broken:
        assert f1 == 0 and "Communication cutoff is 0.0" in proc.stdout
    else:
        assert f1 == pytest.approx(f0, rel=1e-12) and p1 == pytest.approx(p0, rel=1e-12)


def omp_difference(tmp_path: Path, tangential: str, boundary: str) -> float:
    """in.neigh_history_omp_transfer plain and with -sf omp: the largest difference in the dumped
    forces and torques over the largest of them."""
    dumps = []
    for name, suffix in (("plain", []), ("omp", ["-sf", "omp", "-pk", "omp", "1"])):
        where = tmp_path / f"{name}-{tangential.split()[0]}-{boundary.replace(' ', '')}"
        stock("in.neigh_history_omp_transfer", where, 1, *suffix, "-var", "tangential", tangential,
              "-var", "boundary", boundary)
        dumps.append(where / "forces.dump")
    return relative_difference(dumps[1], dumps[0])


def test_neigh_history_omp_loses_ghost_partners_and_the_transfer_rule(tmp_path: Path):
    """-sf omp makes pair granular's history fix NEIGH_HISTORY/OMP: in a closed box on one rank
    linear_history (histories handed over negated, as the OMP fix does) agrees to round-off
    (measured 0); across periodic images it does not (ghost partners are dropped: 0.022), and
    mindlin_rescale, whose contact-radius slot must keep its sign, differs even in the closed box
    (the pair's transfer_history ignored: 2.7e-4)."""
    assert omp_difference(tmp_path, "linear_history 1e4 1.0 0.5", "f f f") < 1e-12
    assert omp_difference(tmp_path, "linear_history 1e4 1.0 0.5", "p p f") > 1e-3     # the defect
    assert omp_difference(tmp_path, "mindlin_rescale NULL 1.0 0.5", "f f f") > 1e-5  # the defect


HARNESS = Path(os.environ.get("BUILD_DIR", ROOT / "build")) / "harness" / "test_pair_style"


@pytest.mark.parametrize("again", [False, True])
def test_lammps_harness_fails_pair_granular_across_a_restart(tmp_path: Path, again: bool):
    """LAMMPS' own test_pair_style (tests/harness) on pair granular (hooke, linear_history, damping
    velocity; tests/upstream/pair-granular_hooke.yaml): `plain` fails its restart_forces (O(1): the
    restart's cutoff is 0, in.granular_restart_cutoff's defect), and passes with `pair_style
    granular` given again after read_restart (the harness's post_commands)."""
    if not HARNESS.is_file():
        pytest.skip(f"LAMMPS' harness is not built ({HARNESS}: the set-up builds it with googletest and libyaml)")
    yaml = (DECKS / "pair-granular_hooke.yaml").read_text()
    if again:
        yaml = yaml.replace('post_commands: ! ""', "post_commands: ! |\n  pair_style granular")
    (tmp_path / "test.yaml").write_text(yaml)
    env = {**_child_env(), "LAMMPS_PLUGIN_PATH": ""}
    proc = subprocess.run([str(HARNESS), "test.yaml", "--gtest_filter=PairStyle.plain"], cwd=tmp_path,
                          capture_output=True, text=True, timeout=300, env=env)
    out = proc.stdout + proc.stderr
    if again:
        assert proc.returncode == 0 and "[       OK ] PairStyle.plain" in out, out[-3000:]
    else:
        assert proc.returncode != 0 and "EXPECT_FORCES: restart_forces" in out, out[-3000:]   # the defect
        assert "EXPECT_FORCES: init_forces" not in out and "EXPECT_FORCES: run_forces" not in out
