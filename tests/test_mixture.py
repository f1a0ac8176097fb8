"""Blocks per type pair: in a mixture each type pair is evaluated with its own modes, exactly as
a one-type system with those blocks (the history record is shared, each pair uses its own slots);
serial, on 2 MPI ranks, with -sf omp and across a restart; walls take each type's blocks; unlike
blocks are mixed only by an explicit pair_coeff I J."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from grow_helpers import read_dump
from lammps_helpers import run_lmp

A, RHO, DT, STEPS = 5e-4, 2000.0, 2e-6, 400
# every run is two runs of STEPS/2 (a restart's set-up force at the half, from full-step
# velocities, is a second run's too: the same trajectory in all variants)
RUNS = f"run {STEPS // 2}\nrun {STEPS // 2}\n"
OV = 2e-5     # initial overlap of each pair
# 1-1: the normal law only; 2-2: all four modes; 1-2: normal and sliding (explicit: unlike blocks)
BLOCKS = {
    (1, 1): "normal 20 100 100 0.05 2e-4",
    (2, 2): "normal 30 120 80 0.04 3e-4 tangential 25 6e-5 0.4 0.3 rolling 15 4e-5 0.1 0.08 "
            "twisting 10 3e-5 0.1 0.1",
    (1, 2): "normal 25 110 90 0.05 2.5e-4 tangential 20 5e-5 0.5 0.5",
}
# each pair: centres, velocities and spins of its two spheres (the 1-2 pair across x = 0, where
# two ranks split the box); sliding, rolling and twisting all loaded
PAIRS = {
    (1, 1): ((-0.005, 0, 0), (-0.005, 0, 2 * A - OV)),
    (2, 2): ((0.005, 0, 0), (0.005, 0, 2 * A - OV)),
    (1, 2): ((-A + OV / 2, 0, 0), (A - OV / 2, 0, 0)),
}
MOTION = ("group s{a} id {a}\ngroup s{b} id {b}\nvelocity s{a} set 0.01 0.002 -0.004 units box\n"
          "velocity s{b} set -0.01 0.005 0.003 units box\nset atom {a} omega 5 -20 40\nset atom {b} omega -10 15 -30\n")

HEAD = """
    units si
    atom_style sphere
    atom_modify map array
    comm_modify vel yes
    boundary f f f
    newton {newton}
"""


def scene(pairs: list[tuple[int, int]], one_type: bool) -> str:
    """The spheres of the given pairs (ids 1, 2 for the first pair, ...), their motion, and the
    pair style: the mixture's three pair_coeff lines, or (one_type) every sphere of type 1 with the
    blocks of its pair."""
    lines = ["region box block -0.01 0.01 -0.01 0.01 -0.01 0.01 units box",
             f"create_box {1 if one_type else 2} box"]
    for k, pair in enumerate(pairs):
        for side, (centre, t) in enumerate(zip(PAIRS[pair], pair)):
            lines.append(f"create_atoms {1 if one_type else t} single {centre[0]} {centre[1]} {centre[2]} units box")
    lines.append(f"set group all diameter {2 * A} density {RHO}")
    for k in range(len(pairs)):
        lines.append(MOTION.format(a=2 * k + 1, b=2 * k + 2))
    lines.append("pair_style luding spring_update before")
    if one_type:
        assert len(pairs) == 1
        lines.append(f"pair_coeff * * {BLOCKS[pairs[0]]}")
    else:
        lines += [f"pair_coeff {i} {j} {blocks}" for (i, j), blocks in BLOCKS.items()]
    lines += [f"neighbor {0.5 * A} bin", "neigh_modify delay 0 every 1 check yes", f"timestep {DT}",
              "fix nve all nve/sphere"]
    return "\n".join(lines) + "\n"


def trajectory(path: Path) -> list[dict]:
    return read_dump(path)


DUMP = ("dump d all custom 50 {path} id x y z vx vy vz omegax omegay omegaz fx fy fz tqx tqy tqz\n"
        "dump_modify d sort id format float %.17g\n")


def run_mixture(d: Path, *, ranks: int = 1, extra: list[str] | None = None, restart: bool = False,
                newton: str = "off") -> list[dict]:
    d.mkdir()
    head = HEAD.format(newton=newton)
    body = scene(list(PAIRS), one_type=False)
    if not restart:
        run_lmp(head + body + DUMP.format(path=d / "t.dump") + RUNS, d, np=ranks, extra=extra)
        return trajectory(d / "t.dump")
    run_lmp(head + body + DUMP.format(path=d / "a.dump") + f"run {STEPS // 2}\nwrite_restart {d}/half.restart noinit\n",
            d, np=ranks, extra=extra)
    again = (head + f"read_restart {d}/half.restart\n" + f"neighbor {0.5 * A} bin\n"
             "neigh_modify delay 0 every 1 check yes\nfix nve all nve/sphere\n"
             + DUMP.format(path=d / "b.dump") + f"run {STEPS // 2}\n")
    run_lmp(again.replace("atom_modify map array\n", "").replace("atom_style sphere\n", "")
            .replace("boundary f f f\n", "").replace("units si\n", "units si\n"), d, np=ranks, extra=extra)
    return trajectory(d / "a.dump") + trajectory(d / "b.dump")[1:]


@pytest.fixture(scope="module")
def references(tmp_path_factory) -> dict:
    """Each pair alone, as a one-type system with its blocks."""
    out = {}
    for k, pair in enumerate(PAIRS):
        d = tmp_path_factory.mktemp(f"alone{pair[0]}{pair[1]}")
        run_lmp(HEAD.format(newton="off") + scene([pair], one_type=True) + DUMP.format(path=d / "t.dump")
                + RUNS, d)
        out[pair] = trajectory(d / "t.dump")
    return out


COLUMNS = ("x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz", "fx", "fy", "fz", "tqx", "tqy", "tqz")


def assert_each_pair_as_alone(mixture: list[dict], references: dict):
    assert len(mixture) == STEPS // 50 + 1
    for k, pair in enumerate(PAIRS):
        ref = references[pair]
        assert len(ref) == len(mixture)
        for frame_mix, frame_ref in zip(mixture, ref):
            rows = slice(2 * k, 2 * k + 2)
            for c in COLUMNS:
                got, want = frame_mix[c][rows], frame_ref[c]
                scale = max(np.abs(want).max(), 1e-300)
                np.testing.assert_allclose(got, want, rtol=0, atol=1e-12 * scale,
                                           err_msg=f"pair {pair} column {c} step {frame_mix['step']}")


def test_the_scene_loads_every_mode(references):
    """Not vacuous: the 2-2 pair carries sliding, rolling and twisting torques, the 1-2 pair
    sliding only (torques from the sliding force alone), the 1-1 pair none."""
    last = {pair: frames[-1] for pair, frames in references.items()}
    assert np.abs(np.column_stack([last[(1, 1)][c] for c in ("tqx", "tqy", "tqz")])).max() == 0
    assert np.abs(np.column_stack([last[(2, 2)][c] for c in ("tqx", "tqy", "tqz")])).max() > 0
    assert np.abs(np.column_stack([last[(1, 2)][c] for c in ("tqx", "tqy", "tqz")])).max() > 0


@pytest.mark.parametrize("ranks, extra, newton", [(1, None, "off"), (1, None, "on"), (2, None, "off"),
                                                  (2, None, "on"), (1, ["-sf", "omp", "-pk", "omp", "2"], "off")],
                         ids=["serial", "newton-on", "2-ranks", "2-ranks-newton-on", "omp"])
def test_each_pair_is_its_own_blocks(tmp_path, references, ranks, extra, newton):
    assert_each_pair_as_alone(run_mixture(tmp_path / "mix", ranks=ranks, extra=extra, newton=newton), references)


@pytest.mark.parametrize("ranks", [1, 2])
def test_each_pair_is_its_own_blocks_across_a_restart(tmp_path, references, ranks):
    assert_each_pair_as_alone(run_mixture(tmp_path / "mix", ranks=ranks, restart=True), references)


def test_unlike_blocks_need_their_own_pair_coeff(tmp_path):
    deck = (HEAD.format(newton="off") + scene(list(PAIRS), one_type=False).replace(
        f"pair_coeff 1 2 {BLOCKS[(1, 2)]}\n", "") + "run 1\n")
    out = run_lmp(deck, tmp_path, check=False)
    assert out.returncode != 0
    assert ("ERROR: Pair luding: types 1 and 2 use different blocks ('normal' and 'normal tangential rolling "
            "twisting'): their contact cannot be mixed; give it with 'pair_coeff 1 2 normal ...' and the blocks "
            "it needs") in out.stdout, out.stdout[-2000:]


def test_like_blocks_are_mixed(tmp_path):
    """Two types with the same blocks need no pair_coeff I J: their contact is mixed geometrically
    (and is then the one-type contact when the coefficients are equal)."""
    deck = (HEAD.format(newton="off") + scene([(1, 2)], one_type=False)
            .replace(f"pair_coeff 1 1 {BLOCKS[(1, 1)]}\n", f"pair_coeff 1 1 {BLOCKS[(1, 2)]}\n")
            .replace(f"pair_coeff 2 2 {BLOCKS[(2, 2)]}\n", f"pair_coeff 2 2 {BLOCKS[(1, 2)]}\n")
            .replace(f"pair_coeff 1 2 {BLOCKS[(1, 2)]}\n", "")
            + DUMP.format(path=tmp_path / "t.dump") + RUNS)
    run_lmp(deck, tmp_path)
    alone = tmp_path / "alone"
    alone.mkdir()
    run_lmp(HEAD.format(newton="off") + scene([(1, 2)], one_type=True) + DUMP.format(path=alone / "t.dump")
            + RUNS, alone)
    for got, want in zip(trajectory(tmp_path / "t.dump"), trajectory(alone / "t.dump")):
        for c in COLUMNS:
            np.testing.assert_allclose(got[c], want[c], rtol=0, atol=1e-12 * max(np.abs(want[c]).max(), 1e-300))


WALL_SCENE = """
    region box block -0.01 0.01 -0.01 0.01 0 0.01 units box
    create_box {ntypes} box
    create_atoms {t1} single -0.004 0 {z} units box
    create_atoms {t2} single 0.004 0 {z} units box
    set group all diameter {d} density {rho}
    velocity all set 0.01 0.003 -0.002 units box
    set group all omega 10 -25 35
    pair_style luding spring_update before
    {coeffs}
    neighbor {skin} bin
    timestep {dt}
    fix nve all nve/sphere
    fix wall all wall/luding pair zplane 0 NULL
"""


def test_a_wall_takes_each_types_blocks(tmp_path):
    """fix wall/luding pair: a type-1 sphere (normal only) and a type-2 sphere (all modes) on the
    same wall move as each does alone with its type's blocks."""
    common = dict(z=A - OV, d=2 * A, rho=RHO, skin=0.5 * A, dt=DT)
    (tmp_path / "mix").mkdir()
    run_lmp(HEAD.format(newton="off") + WALL_SCENE.format(
        ntypes=2, t1=1, t2=2, coeffs="\n".join(f"pair_coeff {i} {j} {b}" for (i, j), b in BLOCKS.items()),
        **common) + DUMP.format(path=tmp_path / "mix" / "t.dump") + f"run {STEPS}\n", tmp_path / "mix")
    mix = trajectory(tmp_path / "mix" / "t.dump")
    for k, pair in enumerate([(1, 1), (2, 2)]):
        d = tmp_path / f"alone{k}"
        d.mkdir()
        run_lmp(HEAD.format(newton="off") + WALL_SCENE.format(
            ntypes=1, t1=1, t2=1, coeffs=f"pair_coeff * * {BLOCKS[pair]}", **common)
            + DUMP.format(path=d / "t.dump") + f"run {STEPS}\n", d)
        alone = trajectory(d / "t.dump")
        for got, want in zip(mix, alone):
            for c in COLUMNS:
                np.testing.assert_allclose(got[c][k], want[c][k], rtol=0,
                                           atol=1e-12 * max(np.abs(want[c][k]), 1e-300), err_msg=f"{pair} {c}")
    # not vacuous: the type-2 sphere feels the wall's friction torques, the type-1 sphere none
    torque = lambda k: max(abs(frame[c][k]) for frame in mix for c in ("tqx", "tqy", "tqz"))  # noqa: E731
    assert torque(1) > 0 and torque(0) == 0


def test_pair_local_reports_each_pair_with_its_modes_on_any_rank_count(tmp_path):
    """compute pair/local (single()) shows each contact's state with its pair's modes: the 1-1
    pair no friction, the 1-2 pair sliding only, the 2-2 pair all three; the same on 2 ranks as on
    1 (its list may hold a pair the other way round from the pair style's: the history is found
    under the other atom and seen from the first, not taken as fresh)."""
    local = ("compute pl all pair/local p1 p2 p3 p4 p5 p6\ncompute pp all property/local patom1 patom2\n"
             f"run {STEPS // 2}\nrun 0 post no\nwrite_dump all local {{path}} c_pp[1] c_pp[2] c_pl[1] c_pl[2] "
             "c_pl[3] c_pl[4] c_pl[5] c_pl[6] modify format float %.17g\n")
    rows = {}
    for ranks in (1, 2):
        d = tmp_path / f"np{ranks}"
        d.mkdir()
        run_lmp(HEAD.format(newton="off") + scene(list(PAIRS), one_type=False) + local.format(path=d / "pl.txt"),
                d, np=ranks)
        table = np.atleast_2d(np.loadtxt(d / "pl.txt", skiprows=9))
        rows[ranks] = {tuple(sorted(map(int, r[:2]))): r[2:] for r in table}
    assert rows[1].keys() == rows[2].keys() == {(1, 2), (3, 4), (5, 6)}
    for key in rows[1]:
        np.testing.assert_allclose(rows[2][key], rows[1][key], rtol=1e-12, err_msg=str(key))
    delta, delta_max, fn, ft, fr, fo = rows[1][(1, 2)]   # the 1-1 pair: plastic, remembers a deeper delta
    assert delta_max > delta * (1 + 1e-6) and ft == fr == fo == 0
    assert rows[1][(5, 6)][3] > 0 and rows[1][(5, 6)][4] == rows[1][(5, 6)][5] == 0   # 1-2: sliding only
    assert np.all(rows[1][(3, 4)][3:] > 0)                                             # 2-2: all three


@pytest.mark.parametrize("ranks", [1, 2])
@pytest.mark.parametrize("words, warned", [("", True), (" noinit", False)])
def test_write_restart_without_noinit_is_warned_about(tmp_path, words, warned, ranks):
    """LAMMPS' write_restart re-initializes and migrates atoms before writing; the contact
    histories come out scrambled, on one rank as on two (the run continued after it leaves the
    one that wrote no file: tests/test_upstream.py): the pair style says so, once, and names
    noinit, which keeps them (tested above)."""
    deck = (HEAD.format(newton="off") + scene(list(PAIRS), one_type=False) + f"run 50\n"
            f"write_restart {tmp_path}/r.restart{words}\n")
    out = run_lmp(deck, tmp_path, np=ranks).stdout
    said = out.count("WARNING: Pair luding: write_restart without 'noinit' after a run")
    assert said == (1 if warned else 0), out[-2000:]
