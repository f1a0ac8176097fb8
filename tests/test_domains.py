"""Domain decompositions a cluster user runs (issue 38): 4 MPI ranks as bricks and as a tiled
domain that fix balance cuts by recursive bisection (rcb, comm_style tiled, newton off; more ranks
than this machine's cores: oversubscribed), against one rank.  The scenes carry every piece of
per-contact and per-atom state that must travel with an atom to another rank: a mixture of unlike
blocks (type 1 plain, type 2 all four modes, their contact plain), growth (fix grow's densities),
fix wall/luding planes under gravity (its contact slots), and a restart read on the tiled layout.
Each holds the state of every sphere to 1e-10 of its scale after 300 steps (measured on the AMD
EPYC VM: at most 1.7e-13 periodic, 1.0e-13 walled, bricks and tiled alike), and loses none."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from grow_helpers import lattice_spheres
from lammps_helpers import run_lmp

PLAIN = "normal 100 100 0 0.05 2e-4 tangential 20 5e-5 0.5 0.5"
FULL = ("normal 20 100 100 0.05 2e-4 tangential 20 5e-5 1 1 rolling 20 5e-5 0.1 0.1 "
        "twisting 20 5e-5 0.1 0.1")
LAYOUTS = {
    "bricks": "",
    "tiled": "comm_style tiled\nfix balance all balance 50 1.0 rcb",
}


def scene(kind: str, layout: str, steps: tuple[int, ...], *, start: str = "read_data spheres.data",
          restart: str = "") -> str:
    """The lattice spheres (two types, in contact, with random velocities and spins) grown at
    g_r = 50: periodic (`periodic`: fix grow towards numax 0.7), or between a floor and a lid of
    fix wall/luding under gravity along -z (`walls`: the pair's cutoff given, as a walled box
    needs)."""
    walls = kind == "walls"
    cut = " cutoff 1.3e-3" if walls else ""
    setup = "" if start.startswith("read_restart") else f"""
        pair_style luding spring_update before
        pair_coeff 1 1 {PLAIN}{cut}
        pair_coeff 2 2 {FULL}{cut}
        pair_coeff 1 2 {PLAIN}{cut}"""
    fixes = f"""
        fix nve all nve/sphere
        fix grow all grow 50{"" if walls else " numax 0.7"}
        fix damp all viscous 2e-5"""
    if walls:
        fixes += """
        fix gravity all gravity 100 vector 0 0 -1
        fix floor all wall/luding pair zplane 0 NULL
        fix lid all wall/luding pair zplane NULL 0.0061"""
    if walls and not start.startswith("read_restart"):   # room above the lattice for the lid
        setup += "\n        change_box all z final 0 0.0065 units box"
    return f"""
        units lj
        atom_style sphere 1
        atom_modify map array
        boundary p p {"f" if walls else "p"}
        newton off
        comm_modify vel yes
        {start}
        {setup}
        neighbor 2e-4 bin
        neigh_modify delay 0 every 1 check yes
        {LAYOUTS[layout]}
        {fixes}
        timestep 2e-6
        thermo_style custom step atoms pe press
        thermo 100
        {chr(10).join(f"run {n}" for n in steps)}
        {'print "WALLS $(f_floor[4]) $(f_lid[4])"' if walls else ""}
        {f"write_restart {restart} noinit" if restart else ""}
        write_dump all custom state.dump id x y z vx vy vz omegax omegay omegaz fx fy fz tqx tqy tqz radius mass &
            modify sort id format float %.17g
    """


def run(deck: str, where: Path, ranks: int) -> np.ndarray:
    where.mkdir(parents=True, exist_ok=True)
    lattice_spheres(where / "spheres.data")
    run_lmp(deck, where, np=ranks)
    return np.loadtxt(where / "state.dump", skiprows=9)


def assert_same_state(got: np.ndarray, ref: np.ndarray, box: float, rtol: float = 1e-10) -> None:
    """Every sphere there (none lost), and each column within rtol of its own scale."""
    assert got.shape == ref.shape and np.array_equal(got[:, 0], ref[:, 0])
    for col in range(1, ref.shape[1]):
        diff = got[:, col] - ref[:, col]
        if col <= 3:   # a periodic image
            diff -= box * np.round(diff / box)
        assert np.abs(diff).max() <= rtol * max(np.abs(ref[:, col]).max(), 1e-300), col


@pytest.mark.parametrize("kind", ["periodic", "walls"])
@pytest.mark.parametrize("layout", ["bricks", "tiled"])
def test_four_ranks_give_the_one_rank_state(tmp_path: Path, kind: str, layout: str):
    ref = run(scene(kind, "bricks", (300,)), tmp_path / "one", 1)
    got = run(scene(kind, layout, (300,)), tmp_path / "four", 4)
    assert_same_state(got, ref, 6 * 0.00099)
    log = (tmp_path / "four" / "log.lammps").read_text()
    assert "4 MPI processor" in log or "on 4 procs" in log
    if layout == "tiled":
        assert "comm_style tiled" in log
    # the contacts did their work: the spheres grew and turned, and the walls were touched
    assert ref[:, 16].min() > 0.97e-3 / 2 * 1.02 and np.abs(ref[:, 13:16]).max() > 0
    if kind == "walls":
        one, four = wall_contacts(tmp_path / "one"), wall_contacts(tmp_path / "four")
        assert one[0] > 0 and one[1] > 0 and four == one   # floor and lid


def wall_contacts(where: Path) -> tuple[float, float]:
    """The floor's and the lid's contact counts at the end of a walls run."""
    line = next(x for x in (where / "log.lammps").read_text().splitlines()[::-1] if x.startswith("WALLS"))
    return float(line.split()[1]), float(line.split()[2])


def test_a_restart_read_on_a_tiled_layout_continues_the_run(tmp_path: Path):
    """200 steps on one rank, a restart file, and 200 more on 4 tiled ranks (the contact
    histories, the walls' slots and the growth's densities read back and cut anew by rcb), against
    400 steps in one run on one rank."""
    ref = run(scene("walls", "bricks", (200, 200)), tmp_path / "straight", 1)
    run(scene("walls", "bricks", (200,), restart="half.restart"), tmp_path / "split", 1)
    resumed = scene("walls", "tiled", (200,), start="read_restart half.restart")
    assert_same_state(run(resumed, tmp_path / "split", 4), ref, 6 * 0.00099)

