"""fix wall/luding across restart files: a run of 2N steps against N steps, write_restart,
read_restart (the walls redefined under the same fix IDs) and N more steps must end with the
same positions and velocities to round-off (LAMMPS' convention for restartable state), for
the walls users restart: a rotating drum (a cylinder region turned by a variable), a
translating region, a piston (a plane placed by a variable), a wiggling wall, several wall fixes at once with
different numbers of contact slots per atom, after delete_atoms and with fix pour inserting,
on 1 and 2 MPI ranks."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from grow_helpers import read_dump
from lammps_helpers import run_lmp

A, RHO = 3e-4, 2000.0
DT = 4e-6
HALF = 600    # steps on each side of the restart
# Table-2-like coefficients with every mode: the walls' per-atom slots hold every spring
BLOCKS = ("normal 20 100 100 0.05 2e-4 tangential 20 5e-5 0.5 0.5 rolling 20 5e-5 0.1 0.1 "
          "twisting 20 5e-5 0.1 0.1")

HEAD = """
    units si
    atom_style sphere
    atom_modify map array
    comm_modify vel yes
    boundary f f f
    newton off
"""

# the particles and the set-up (before the first run); {lattice} picks where they start
START = f"""
    region box block -0.006 0.006 -0.006 0.006 -0.006 0.006 units box
    create_box 2 box
    region start block -0.0032 0.0032 -0.0032 0.0032 -0.0032 0.0032 units box
    lattice sc 9e-4 origin 0.5 0.5 0.5
    create_atoms 1 region start
    set type 1 type/fraction 2 0.3 11
    displace_atoms all random 5e-5 5e-5 5e-5 5 units box
    variable d atom {2 * A}*(0.8+0.4*random(0,1,7))
    set group all diameter v_d
    set group all density {RHO}
    velocity all create 1e-9 3 dist gaussian mom yes rot no
    velocity all set 0.3 0 0 sum yes units box
"""


def pair_and_walls(scene: str) -> str:
    """The commands that a restarted deck gives again: pair style, variables, regions, walls."""
    common = f"""
        pair_style luding spring_update before
        pair_coeff * * {BLOCKS}
        neighbor 2e-4 bin
        neigh_modify delay 0 every 1 check yes
        timestep {DT}
        fix nve all nve/sphere
        fix g all gravity 1000 vector 0 0 -1
    """
    if scene == "drum":
        # LAMMPS' drum: a closed cylinder about y turned by a variable (3 surfaces per atom), a
        # floor plane cutting its bottom (2 slots per atom) and a static side region (1 surface)
        return common + f"""
        variable theta equal 40*time+2000*time*time
        region drum cylinder y 0 0 0.0055 -0.0055 0.0055 side in rotate v_theta 0 0 0 0 1 0 units box
        fix drum all wall/luding pair region drum
        fix floor all wall/luding pair zplane -0.0048 NULL
        region side plane 0.0038 0 0 -1 0 0 side in units box
        fix side all wall/luding {BLOCKS} region side
        """
    if scene == "column":
        # a flat zcylinder wall shaken along its axis (1 slot per atom), a floor and a piston (a plane placed by a
        # variable: one fix, 2 slots), and a stirring rod in the middle: a z cylinder region
        # translating in x, particles outside it (3 surfaces)
        return common + f"""
        fix can all wall/luding pair zcylinder 0.0045 wiggle z 2e-4 0.002
        variable H equal 0.0052-0.3*time
        fix ends all wall/luding pair zplane -0.0048 v_H
        variable dx equal 4e-4*sin(500*time)
        region rod cylinder z 0 0 0.0007 INF INF side out move v_dx NULL NULL units box
        fix rod all wall/luding pair region rod
        """
    raise ValueError(scene)


def dump(path: Path) -> str:
    return (f"write_dump all custom {path} id x y z vx vy vz omegax omegay omegaz "
            "modify sort id format float %.17g")


def first_part(scene: str, extra: str = "") -> str:
    # the column's rod stands where particles would start
    clear = ("region core cylinder z 0 0 0.0012 INF INF units box\ndelete_atoms region core\n"
             if scene == "column" else "")
    return HEAD + START + clear + pair_and_walls(scene) + f"""
        thermo 200
        run {HALF}
        {extra}
    """


def straight_and_restarted(tmp_path: Path, scene: str, *, ranks: int = 1, before: str = "",
                           after: str = "") -> tuple[dict, dict, str]:
    """Run 2 x HALF steps straight (`before` at HALF, then write_restart, then `after`) and again
    from the restart file (`after` given there too); return the last frame of each and the log."""
    a, b = tmp_path / "straight", tmp_path / "restarted"
    a.mkdir()
    b.mkdir()
    restart = a / "half.restart"
    run_lmp(first_part(scene, before) + f"""
        write_restart {restart} noinit
        {after}
        run {HALF}
        {dump(a / "end.dump")}
    """, a, np=ranks)
    out = run_lmp(HEAD + f"read_restart {restart}\n" + pair_and_walls(scene) + f"""
        {after}
        run {HALF}
        {dump(b / "end.dump")}
    """, b, np=ranks)
    return read_dump(a / "end.dump")[-1], read_dump(b / "end.dump")[-1], (b / "log.lammps").read_text()


def assert_same_state(straight: dict, restarted: dict):
    assert len(restarted["id"]) == len(straight["id"]) > 50
    np.testing.assert_array_equal(restarted["id"], straight["id"])
    for cols, scale in ((("x", "y", "z"), 0.006), (("vx", "vy", "vz"), None), (("omegax", "omegay", "omegaz"), None)):
        s = np.column_stack([straight[c] for c in cols])
        r = np.column_stack([restarted[c] for c in cols])
        assert np.all(np.isfinite(r))
        bound = 1e-10 * (scale if scale else np.abs(s).max())
        np.testing.assert_allclose(r, s, rtol=0, atol=bound, err_msg=f"{cols} differ after the restart")


def wall_contacts(log: str, fix: str) -> float:
    return float([line for line in log.splitlines() if line.startswith(f"WALL {fix} ")][-1].split()[2])


@pytest.mark.parametrize("ranks", [1, 2])
@pytest.mark.parametrize("scene", ["drum", "column"])
def test_restart_continues_the_walls_exactly(tmp_path, scene, ranks):
    """The regions' motion (a rotation and a translation by variables), the piston's velocity and
    every wall's contact histories come back from the restart file."""
    fixes = ("drum", "floor", "side") if scene == "drum" else ("can", "ends", "rod")
    report = "\n".join(f'print "WALL {f} $(f_{f}[4])"' for f in fixes)
    straight, restarted, log = straight_and_restarted(tmp_path, scene, ranks=ranks, after="",
                                                      before=report)
    assert "velocity starts from rest" not in log
    assert_same_state(straight, restarted)


def test_walls_had_contacts_to_restore(tmp_path):
    """The scenes are not vacuous: at the restart every wall of the drum and of the column touches
    particles, so their histories matter."""
    for scene, fixes in (("drum", ("drum", "floor", "side")), ("column", ("can", "ends", "rod"))):
        d = tmp_path / scene
        d.mkdir()
        report = "\n".join(f'print "WALL {f} $(f_{f}[4])"' for f in fixes)
        log = run_lmp(first_part(scene, report), d).stdout
        for f in fixes:
            assert wall_contacts(log, f) > 0, (scene, f)


@pytest.mark.parametrize("ranks", [1, 2])
def test_restart_after_delete_atoms(tmp_path, ranks):
    """Atoms deleted before the restart (their slots reused by others): the rest continue exactly."""
    straight, restarted, _ = straight_and_restarted(
        tmp_path, "drum", ranks=ranks,
        before="region cut block -0.006 0 INF INF INF INF units box\ndelete_atoms region cut compress no")
    assert_same_state(straight, restarted)


@pytest.mark.parametrize("ranks", [1, 2])
def test_restart_with_fix_pour_inserting(tmp_path, ranks):
    """fix pour inserts after the restart (into the restarted walls' slots, fresh), the same
    particles at the same steps in both runs."""
    pour = f"""
        region hopper cylinder z 0 0 0.002 0.0035 0.0045 side in units box
        fix pour all pour 30 1 4767 region hopper diam one {2 * A} dens {RHO} {RHO}
    """
    straight, restarted, _ = straight_and_restarted(tmp_path, "drum", ranks=ranks, after=pour)
    assert_same_state(straight, restarted)


OLD_WALLS = """
    comm_modify vel yes
    neighbor 2.5e-4 bin
    timestep 2e-6
    variable H equal 4.9e-4-2e-3*time
    fix piston all wall/luding normal 20 100 100 0.05 2e-4 tangential 20 5e-5 1 1 zplane NULL v_H
    variable dz equal 1e-3*time
    region lid plane 0 0 -4.9e-4 0 0 1 side in move NULL NULL v_dz units box
    fix floor all wall/luding normal 20 100 100 0.05 2e-4 tangential 20 5e-5 1 1 region lid
    fix nve all nve/sphere
    run 0
    print "FORCE $(fx[1]:%.17g) $(fz[1]:%.17g) $(f_piston[4]) $(f_floor[4])"
"""
# what the plugin that wrote the fixture printed after `run 0` on it (a sphere of radius 5e-4
# pressed 1e-5 deep by a piston placed by a variable and a floor region moving up at 1e-3)
OLD_FORCE = (-6.1335150267467314e-06, -3.0012333240052791e-06)


def test_a_restart_file_of_the_earlier_layout_is_read(tmp_path):
    """A file written before the format word (tests/fixtures/wall_luding_before_format_2.restart):
    the contact histories and the piston's state come back (the same tangential force), the
    moving region's motion starts from rest, as the warning says: the floor's normal force lacks
    exactly its viscous part gamma_n v = 2e-4 x 1e-3 (a region reset to rest took the whole
    displacement since time 0 as one step's before)."""
    old = Path(__file__).parent / "fixtures" / "wall_luding_before_format_2.restart"
    (tmp_path / "old.restart").write_bytes(old.read_bytes())
    out = run_lmp("units si\nread_restart old.restart\n" + OLD_WALLS, tmp_path).stdout
    assert "region lid is new or not in the restart file: its velocity starts from rest" in out
    fx, fz, n_piston, n_floor = map(float, [l for l in out.splitlines() if l.startswith("FORCE")][-1].split()[1:])
    assert n_piston == 1 and n_floor == 1
    assert fx == pytest.approx(OLD_FORCE[0], rel=1e-14, abs=0)
    assert fz == pytest.approx(OLD_FORCE[1] - 2e-4 * 1e-3, rel=1e-12, abs=0)


@pytest.mark.parametrize("ranks", [1, 2])
@pytest.mark.parametrize("scene", ["drum", "column"])
def test_candidate_lists_give_the_forces_of_every_particle(tmp_path, scene, ranks):
    """Between builds the walls ask only the particles near them (rebuilt with the neighbor lists
    and when a wall has moved by half the skin: the drum turns, the piston and the rod move): the
    run is the one that asks every particle at every step (`candidates no`), to round-off."""
    ends = []
    for name, words in (("near", ""), ("all", " candidates no")):
        d = tmp_path / name
        d.mkdir()
        deck = first_part(scene) + f"run {HALF}\n{dump(d / 'end.dump')}\n"
        deck = "\n".join(line + words if "wall/luding" in line else line for line in deck.splitlines())
        run_lmp(deck, d, np=ranks)
        ends.append(read_dump(d / "end.dump")[-1])
    assert_same_state(ends[1], ends[0])


def test_candidates_follow_walls_that_move_onto_still_particles(tmp_path):
    """Particles that do not move (no integrator: the neighbor lists are never rebuilt) and walls
    that come to them — a piston placed by a variable, a plane region moving by a variable and one
    turning about an axis: the candidate lists are rebuilt as the walls move, and every contact
    the all-particle path finds is there."""
    results = []
    for name, words in (("near", ""), ("all", " candidates no")):
        d = tmp_path / name
        d.mkdir()
        deck = HEAD + f"""
            region box block -0.006 0.006 -0.006 0.006 -0.006 0.006 units box
            create_box 1 box
            lattice sc 1.2e-3 origin 0.5 0.5 0.5
            region start block -0.0036 0.0036 -0.0036 0.0036 -0.0036 0.0036 units box
            create_atoms 1 region start
            set group all diameter {2 * A} density {RHO}
            pair_style luding spring_update before
            pair_coeff * * {BLOCKS}
            neighbor 2e-4 bin
            timestep {DT}
            variable H equal 0.0040-0.2*time
            fix piston all wall/luding pair zplane NULL v_H{words}
            variable dx equal -0.2*time
            region push plane 0.0040 0 0 -1 0 0 side in move v_dx NULL NULL units box
            fix push all wall/luding pair region push{words}
            variable th equal -20*time
            region turn plane 0 -0.0038 0 0 1 0 side in rotate v_th 0 -0.0038 -0.006 1 0 0 units box
            fix turn all wall/luding pair region turn{words}
            run 1000
            print "WALLS $(f_piston[3]:%.17g) $(f_piston[4]) $(f_push[1]:%.17g) $(f_push[4]) $(f_turn[2]:%.17g) $(f_turn[4])"
        """
        out = run_lmp(deck, d).stdout
        results.append([float(v) for v in [l for l in out.splitlines() if l.startswith("WALLS")][-1].split()[1:]])
    near, every = np.array(results[0]), np.array(results[1])
    assert every[1] > 0 and every[3] > 0 and every[5] > 0, every   # each wall reached the particles
    np.testing.assert_allclose(near, every, rtol=1e-12)
