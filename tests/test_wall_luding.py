"""fix wall/luding against the independent implementation, against pair_style luding
with a huge frozen sphere, closed-form stick/slip limits, regions, MPI and restart."""

from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path

import numpy as np
import pytest

from lammps_helpers import assert_contacts_agree, new_lammps, run_lmp
from luding_reference import Contact, Mode, Model, wall_contact

RHO = 2000.0
TABLE2 = Model(20, 100, 100, 0.05, 2e-4, Mode(20, 5e-5, 1, 1), Mode(20, 5e-5, 0.1, 0.1),
               Mode(20, 5e-5, 0.1, 0.1))
A, DT, STEPS = 5e-4, 2e-6, 150


def blocks(model: Model) -> str:
    """The coefficient blocks of a model, as fix wall/luding (and pair_coeff) read them."""
    return model.pair_coeff().removeprefix("pair_coeff * * ")


def scheme_words(model: Model) -> str:
    return ((" spring_update before" if model.spring_first else "")
            + (" coulomb net" if model.coulomb_net else ""))


def sphere_over_wall(wall: str, z0: float, extra: str = "", big: float = 0.0, boundary: str = "p p f"):
    """One sphere of radius A at (0, 0, z0) in a box with z in [-0.01, 0.01]; `wall` is the
    wall fix (or pair commands); `big` > 0 adds a frozen sphere of that radius at z = -big."""
    lmp = new_lammps()
    lmp.commands_string(f"""
        units lj
        atom_style sphere
        atom_modify map array
        comm_modify vel yes
        boundary {boundary}
        region box block -0.01 0.01 -0.01 0.01 {-2.2 * big - 0.01} 0.01
        create_box 2 box
        create_atoms 1 single 0 0 {z0}
        set atom 1 diameter {2 * A}
        {f"create_atoms 2 single 0 0 {-big}" if big else ""}
        {f"set atom 2 diameter {2 * big}" if big else ""}
        set atom * density {RHO}
        group one id 1
        neighbor {0.5 * A} bin
        neigh_modify delay 0 every 1 check yes
        timestep {DT}
        thermo_modify norm no
        {wall}
        {extra}
    """)
    return lmp


def sphere_state(lmp):
    nlocal = lmp.extract_global("nlocal")
    get = lambda name: np.array(lmp.numpy.extract_atom(name)[:nlocal], dtype=float)  # noqa: E731
    order = np.argsort(lmp.numpy.extract_atom("id")[:nlocal])
    return {name: get(name)[order][0] for name in ("x", "v", "omega", "f", "torque")}


def move(how: str, first: bool = False) -> list[str]:
    return ([] if first else ["unfix move"]) + [f"fix move one move {how}"]


def record_path(lmp, segments) -> np.ndarray:
    """Force and torque on the sphere after each step of the segments (lists of commands); closes lmp."""
    out = []
    for commands in segments:
        lmp.commands_list(commands)
        for step in range(STEPS):
            lmp.command("run 1 post no" if step == 0 else "run 1 pre no post no")
            s = sphere_state(lmp)
            out.append(np.concatenate([s["f"], s["torque"]]))
    lmp.close()
    return np.array(out)


def approach(fraction: float, model: Model, z_from: float) -> tuple[str, float]:
    """fix move velocity that brings the overlap to fraction * delta* in STEPS steps."""
    dstar = model.k2 / (model.k2 - model.k1) * model.phi_f * 2 * A
    z_to = A - fraction * dstar
    return f"linear 0 0 {(z_to - z_from) / (STEPS * DT)}", z_to


def replay_wall(model: Model, lmp, segments, wall_z: float = 0.0, wall_v=(0.0, 0.0, 0.0)):
    """Run the segments step by step; compare force, torque and the fix's wall force with
    the reference wall contact.  Returns the worst difference relative to the largest force
    (torque) of the path, and the records."""
    ref = Contact()
    diffs, records = [], []
    for commands in segments:
        lmp.commands_list(commands)
        for step in range(STEPS):
            lmp.command("run 1 post no" if step == 0 else "run 1 pre no post no")
            s = sphere_state(lmp)
            d = np.array([0.0, 0.0, s["x"][2] - wall_z])
            if d[2] >= A:
                ref = Contact()
                assert np.all(s["f"] == 0.0)
                continue
            r = wall_contact(model, ref, d, s["v"], np.asarray(wall_v, dtype=float), s["omega"], A, DT)
            on_wall = np.array([lmp.extract_fix("wall", 0, 1, k) for k in range(4)])
            assert on_wall[3] == 1
            diffs.append((np.abs(s["f"] - r.force_i).max(), np.abs(on_wall[:3] + r.force_i).max(),
                          np.abs(s["torque"] - r.torque_i).max(), np.abs(r.force_i).max(),
                          np.abs(r.torque_i).max()))
            records.append((d[2], r, s))
    diffs = np.array(diffs)
    fscale, tscale = diffs[:, 3].max(), max(diffs[:, 4].max(), 1e-300)
    worst = max(diffs[:, 0].max() / fscale, diffs[:, 1].max() / fscale, diffs[:, 2].max() / tscale)
    return worst, records


# ----------------------------------------------------------- the reference model

def test_normal_path_follows_the_reference():
    """Loading, adhesive unloading, reloading past delta*, separation and reloading
    against a zplane: the reference wall contact (a12 = a, m12 = m) to 1e-10."""
    model = Model(20, 100, 100, 0.05, 1e-4)
    lmp = sphere_over_wall(f"fix wall one wall/luding {blocks(model)} zplane 0 NULL", A)
    z, segments = A, []
    for target in (0.6, 0.05, 1.5, 0.3, -0.1, 0.4):
        how, z = approach(target, model, z)
        segments.append(move(how, first=not segments))
    worst, records = replay_wall(model, lmp, segments)
    lmp.close()
    assert worst < 1e-10
    f_hys = np.array([r.f_hys for _, r, _ in records])
    overlap = np.array([A - dz for dz, _, _ in records])
    assert np.any(np.isclose(f_hys, -100 * overlap, rtol=1e-12))  # the adhesive branch
    dstar = 100 / 80 * 0.05 * 2 * A  # a12 = a: twice the plastic depth of two equal spheres
    assert overlap.max() > dstar


@pytest.mark.parametrize("spring_first, coulomb_net", [(False, False), (True, False), (False, True)])
def test_all_modes_follow_the_reference(spring_first, coulomb_net):
    """Sliding, rolling and torsion against a plane (approach, shear, spin about a tilted
    axis), each sticking and then slipping, in both spring orders and both readings."""
    # mu_d < mu_s: with mu_d = mu_s and the springs updated after the force, a steady slip
    # is a stick/slip alternation on the Coulomb limit itself, decided by round-off
    model = dataclasses.replace(TABLE2, slide=Mode(20, 5e-5, 1, 0.8), roll=Mode(20, 5e-5, 0.1, 0.08),
                                twist=Mode(20, 5e-5, 0.1, 0.08), spring_first=spring_first,
                                coulomb_net=coulomb_net)
    lmp = sphere_over_wall(f"fix wall one wall/luding {blocks(model)} zplane 0 NULL{scheme_words(model)}", A)
    how, z = approach(0.7, model, A)
    # shear far enough to slip (mu (f_n + kc delta) / k_t ~ 2.6e-4), then spin in place
    vx, vy = 1.5, 0.5
    x, y = vx * STEPS * DT, vy * STEPS * DT
    segments = [move(how, first=True),
                move(f"linear {vx} {vy} 0"),
                move(f"rotate {x} {y} {z} 0.3 0.5 1 2e-2"),
                move(f"rotate {x} {y} {z} 1 -0.2 0.1 1e-2")]
    worst, records = replay_wall(model, lmp, segments)
    lmp.close()
    assert worst < 1e-9
    slipped = {k for _, r, _ in records for k, v in r.sliding.items() if v}
    stuck = {k for _, r, _ in records for k, v in r.sliding.items() if not v}
    assert {"slide", "roll", "twist"} <= slipped and {"slide", "roll", "twist"} <= stuck


def test_a_shearing_wall_drags_a_sphere_as_the_reference_says():
    """A sphere held at a fixed overlap under a plane that moves in its own plane (shear x): the
    relative velocity is the sphere's minus the wall's, sticking and then slipping, to 1e-9."""
    model = dataclasses.replace(TABLE2, slide=Mode(20, 5e-5, 1, 0.8))
    lmp = sphere_over_wall(f"fix wall one wall/luding {blocks(model)} zplane 0 NULL shear x 0.5", A)
    how, z = approach(0.5, model, A)
    worst, records = replay_wall(model, lmp, [move(how, first=True), move("linear 0 0 0"), []],
                                 wall_v=(0.5, 0.0, 0.0))
    lmp.close()
    assert worst < 1e-9
    slips = [r.sliding["slide"] for _, r, _ in records]
    assert any(slips) and not all(slips)
    assert records[-1][1].force_i[0] > 0   # dragged along +x by the wall


def test_a_moving_region_is_a_moving_wall():
    """A plane region moving down at constant speed (region ... move) and a zplane wall placed by
    a variable at the same height: the same forces on a sphere below them, step by step."""
    speed, z0 = 2e-3, 2 * A

    def run(wall: str):
        lmp = sphere_over_wall(wall, z0 - A + 1e-6, boundary="p p f")
        return record_path(lmp, [["fix nve one nve/sphere"], [], []])

    variable = run(f"variable zw equal {z0}-{speed}*time\n"
                   f"fix wall one wall/luding {blocks(TABLE2)} zplane NULL v_zw")
    region = run(f"variable dz equal -{speed}*time\n"
                 f"region lid plane 0 0 {z0} 0 0 -1 side in move NULL NULL v_dz units box\n"
                 f"fix wall one wall/luding {blocks(TABLE2)} region lid")
    assert np.abs(variable[:, 2]).max() > 0
    np.testing.assert_allclose(region, variable, rtol=0, atol=1e-9 * np.abs(variable).max())


@pytest.mark.parametrize("big", [0.05, 0.5])
def test_wall_is_the_limit_of_a_huge_frozen_sphere(big):
    """The same prescribed path against a zplane and against a frozen sphere of radius R
    under pair_style luding: forces and torques differ by O(a/R), as a12 = aR/(a+R) and
    a'_ij = 2a'R'/(a'+R') imply; a wrong wall limit (a'_ij = a', a12 = a/2) would differ by
    order one."""
    model = TABLE2
    path = []
    how, z = approach(0.7, model, A)
    path = [move(how, first=True), move("linear 3e-3 1e-3 0"), move(f"rotate 0 0 {z} 0.3 0.5 1 2e-2")]

    wall = record_path(sphere_over_wall(f"fix wall one wall/luding {blocks(model)} zplane 0 NULL", A), path)
    sphere = record_path(sphere_over_wall(f"pair_style luding\n{model.pair_coeff()}", A, big=big,
                                          boundary="f f f"), path)
    scale = np.abs(wall).max(axis=0)
    worst = (np.abs(wall - sphere) / np.where(scale > 0, scale, 1)).max()
    # measured: 1.87 a/R (R = 0.05) and 1.90 a/R (R = 0.5): first order in a/R
    assert 1.0 * A / big < worst < 3.0 * A / big


# ----------------------------------------------------------- closed-form limits

def resting_sphere(model: Model, push: float, steps: int) -> dict:
    """A sphere pressed onto a plane by a force F_N = 1e-4 (along -z) and pushed along x
    by push * mu * F_N; translation only (fix nve: no rotation), from rest."""
    f_n = 1e-4
    lmp = sphere_over_wall(f"fix wall one wall/luding {blocks(model)} zplane 0 NULL", A - 1e-7,
                           f"fix nve one nve\nfix press one addforce {push * model.slide.mu_s * f_n} 0 {-f_n}")
    lmp.command("velocity all set 0 0 0")
    lmp.command("run 20000 post no")  # settle onto the plane
    start = sphere_state(lmp)
    lmp.command(f"run {steps} post no")
    s = sphere_state(lmp)
    lmp.close()
    return {"x0": start["x"], "v0": start["v"], **s}


def test_static_friction_holds_below_mu_fn_and_slides_above():
    """Below mu f_N the sphere stays put (its spring stretched by at most mu f_N / k_t);
    above, it slides with the acceleration (F - mu_d f_N) / m of the Coulomb law."""
    model = Model(20, 100, 0, 0.05, 2e-3, Mode(20, 5e-3, 0.5, 0.5))
    m = RHO * 4 / 3 * math.pi * A**3
    f_n, steps = 1e-4, 20000
    below = resting_sphere(model, 0.9, steps)
    assert abs(below["x"][0] - below["x0"][0]) < 1e-9
    assert abs(below["v"][0]) < 1e-6
    above = resting_sphere(model, 1.5, steps)
    acceleration = (above["v"][0] - above["v0"][0]) / (steps * DT)
    assert acceleration == pytest.approx((1.5 - 1.0) * 0.5 * f_n / m, rel=1e-6)


def test_rolling_torque_caps_at_mu_r_fn_lever():
    """A sphere spun about an axis in the plane at a fixed overlap: the rolling torque
    grows as k_r a'_ij^2 theta and caps at mu_r f_N a'_ij with a'_ij = 2a' (the wall's
    lever), the sliding spring taking what the spin drags."""
    model = Model(20, 100, 0, 0.05, 0.0, roll=Mode(20, 5e-5, 0.1, 0.1))
    lmp = sphere_over_wall(f"fix wall one wall/luding {blocks(model)} zplane 0 NULL", A)
    how, z = approach(0.5, model, A)
    lmp.commands_list(move(how, first=True))
    lmp.command(f"run {STEPS}")
    lmp.commands_list(move(f"rotate 0 0 {z} 1 0 0 1e-1"))
    lmp.command("run 2000")
    s = sphere_state(lmp)
    lmp.close()
    delta = A - z
    f_n = s["f"][2]
    lever = 2 * (A - delta / 2)
    assert np.linalg.norm(s["torque"]) == pytest.approx(0.1 * f_n * lever, rel=1e-9)


# ----------------------------------------------------------- regions

def test_region_cylinder_matches_zcylinder():
    """A sphere pressed against the side of a region cylinder (side in) and moved along
    and around it gets the forces it gets from wall style zcylinder, to round-off."""
    model = TABLE2
    radius = 4e-3

    def run(wall: str):
        lmp = sphere_over_wall(wall, 0.0, boundary="f f p")
        lmp.command(f"set atom 1 x {radius - A} y 0 z 0")
        dstar = 100 / 80 * 0.05 * 2 * A
        hows = (f"linear {0.7 * dstar / (STEPS * DT)} 0 0", "linear 0 2e-3 1e-3",
                f"rotate 0 0 0 0 0 1 {2 * math.pi * radius / 5e-3}")
        return record_path(lmp, [move(how, first=k == 0) for k, how in enumerate(hows)])

    plain = run(f"fix wall one wall/luding {blocks(model)} zcylinder {radius}")
    region = run(f"region can cylinder z 0 0 {radius} -1 1 side in units box\n"
                 f"fix wall one wall/luding {blocks(model)} region can")
    assert np.abs(plain).max() > 0
    np.testing.assert_allclose(region, plain, rtol=0, atol=1e-10 * np.abs(plain).max())


def test_the_normal_load_and_the_drag_on_a_curved_wall():
    """Two spheres pressed outward onto opposite sides of a z cylinder by F and pulled along it
    by 1.5 mu F slide down it: the wall's force (vector 1-2) cancels, its normal load (5) is 2 F,
    its load along the axis (3) the dynamic friction -2 mu F, and 3 over 5 the mobilised friction
    mu (what inputs/hopper/janssen.py reads on a silo's wall)."""
    model = Model(20, 100, 0, 0.05, 2e-3, Mode(20, 5e-3, 0.5, 0.5))
    f_n, radius = 1e-4, 4e-3
    lmp = new_lammps()
    lmp.commands_string(f"""
        units lj
        atom_style sphere
        atom_modify map array
        boundary f f p
        region box block -0.01 0.01 -0.01 0.01 -0.01 0.01
        create_box 1 box
        create_atoms 1 single {radius - A + 1e-7} 0 0
        create_atoms 1 single {-(radius - A + 1e-7)} 0 0
        set atom * diameter {2 * A} density {RHO}
        neighbor {0.5 * A} bin
        timestep {DT}
        region can cylinder z 0 0 {radius} -1 1 side in units box
        fix wall all wall/luding {blocks(model)} region can
        fix nve all nve
        group one id 1
        group two id 2
        fix push1 one addforce {f_n} 0 {-1.5 * 0.5 * f_n}
        fix push2 two addforce {-f_n} 0 {-1.5 * 0.5 * f_n}
        run 20000 post no
    """)
    load = [lmp.numpy.extract_fix("wall", 0, 1, k) for k in range(5)]
    lmp.close()
    assert abs(load[0]) < 1e-9 * f_n and abs(load[1]) < 1e-9 * f_n
    assert load[3] == 2
    assert load[4] == pytest.approx(2 * f_n, rel=1e-6)
    assert load[2] == pytest.approx(-2 * 0.5 * f_n, rel=1e-6)


@pytest.mark.parametrize("shape", ["cylinder about an axis beside it", "plane about a tilted axis"])
def test_a_turned_region_is_the_region_built_turned(shape):
    """A region turned by a fixed angle (region ... rotate, the angle a constant) gives the sphere
    pressed against it and moved along it the forces of the same region built at that angle: the
    wall takes the region's turn once per step (its rotation matrices), not per call as
    Region::surface() does, and the rotation point, axis and sign must be right for this."""
    theta, radius = 0.7, 4e-3
    if shape.startswith("cylinder"):    # about the z axis through (p, 0): the centre moves
        p = 2e-3
        centre = (p * (1 - math.cos(theta)), -p * math.sin(theta))
        turned = f"cylinder z 0 0 {radius} -1 1 side in rotate v_theta {p} 0 0 0 0 1"
        built = f"cylinder z {centre[0]} {centre[1]} {radius} -1 1 side in"
        start = (centre[0] + radius - 0.999 * A, centre[1], 0.0)
        hows = ("linear 1e-3 0 0", "linear 0 2e-3 1e-3")
        boundary = "f f p"
    else:                               # the plane z = 0 about the x axis through (0, 1e-3, 0)
        normal = (0.0, -math.sin(theta), math.cos(theta))
        point = (0.0, 1e-3 * (1 - math.cos(theta)), -1e-3 * math.sin(theta))
        turned = f"plane 0 0 0 0 0 1 side in rotate v_theta 0 1e-3 0 1 0 0"
        built = f"plane {point[0]} {point[1]} {point[2]} {normal[0]} {normal[1]} {normal[2]} side in"
        start = tuple(point[d] + 0.999 * A * normal[d] for d in range(3))
        hows = (f"linear 0 {-normal[1] * 1e-3} {-normal[2] * 1e-3}", "linear 2e-3 0 0")
        boundary = "p p p"

    def run(region: str):
        lmp = sphere_over_wall(f"variable theta equal {theta}\nregion wall {region} units box\n"
                               f"fix wall one wall/luding {blocks(TABLE2)} region wall", 0.0, boundary=boundary)
        lmp.command(f"set atom 1 x {start[0]} y {start[1]} z {start[2]}")
        return record_path(lmp, [move(how, first=k == 0) for k, how in enumerate(hows)])

    at_rest, turning = run(built), run(turned)
    assert np.abs(at_rest[:, :3]).max() > 0
    np.testing.assert_allclose(turning, at_rest, rtol=0, atol=1e-9 * np.abs(at_rest).max())


# ----------------------------------------------------------- bad input

def lone_sphere(commands: str) -> str:
    """A deck: one sphere of radius A above z = 0 in a box non-periodic in z, the commands, one step."""
    return f"""
        units lj
        atom_style sphere
        boundary p p f
        region box block -0.01 0.01 -0.01 0.01 -0.01 0.01
        create_box 1 box
        create_atoms 1 single 0 0 0.001
        set atom * diameter {2 * A} density {RHO}
        {commands}
        fix nve all nve/sphere
        run 1
    """


@pytest.mark.parametrize("args, message", [
    ("zplane 0 NULL", r"expected the coefficient blocks \(normal \.\.\.\) or 'pair', got 'zplane'"),
    ("normal 20 100 100 0.05 2e-4 wobble 0 1", r"unknown wall style 'wobble'"),
    ("normal 20 100 100 0.05 zplane 0 NULL", r"block 'normal' needs 5 numbers"),
    ("normal 20 100 100 0.05 2e-4 region nowhere", r"region nowhere does not exist"),
    ("normal 20 100 100 0.05 2e-4 xplane 0 NULL", r"xplane wall in the periodic dimension x"),
    ("normal 20 100 100 0.05 2e-4 zplane NULL NULL", r"lo and hi are both NULL"),
    ("normal 20 100 100 0.05 2e-4 zplane 0 NULL coulomb sticky", r"coulomb sticky \(expected repulsive or net\)"),
    ("normal 20 100 100 0.05 2e-4 zplane 0 NULL shear z 1", r"shear must be in the plane of the wall"),
    ("pair zplane 0 NULL", r"needs pair_style luding"),
])
def test_bad_arguments_stop_with_a_message(tmp_path, args, message):
    out = run_lmp(lone_sphere(f"fix wall all wall/luding {args}"), tmp_path, check=False)
    assert out.returncode != 0
    assert re.search(message, out.stdout + out.stderr), out.stdout[-2000:]


@pytest.mark.parametrize("factor, fails", [(1.02, True), (0.98, False)])
def test_time_step_guard_uses_the_wall_mass(tmp_path, factor, fails):
    """Against a wall m12 = m: the undamped normal mode is stable below dt = 2 / sqrt(k2 / m)
    (sqrt(2) longer than between two equal spheres, m12 = m/2); just above it the run stops."""
    m = RHO * 4 / 3 * math.pi * A**3
    dt = factor * 2 / math.sqrt(100 / m)
    out = run_lmp(lone_sphere(f"timestep {dt}\nfix wall all wall/luding normal 100 100 0 0.05 0 zplane 0 NULL"),
                  tmp_path, check=False)
    assert (out.returncode != 0) == fails, out.stdout[-2000:]
    if fails:
        assert re.search(r"Fix wall/luding: timestep \S+ makes the integration unstable: normal mode of "
                         r"type 1 against the wall", out.stdout + out.stderr), out.stdout[-2000:]


@pytest.mark.parametrize("blocks, dt, named", [
    # an undamped, lagged friction spring: the order and a viscosity above k dt help (as for a pair)
    ("normal 20 100 0 0.05 0 tangential 1000 0 1 1", 1e-7,
     [r"makes the integration unstable: tangential mode of type 1 against the wall",
      r"remedies: 'spring_update before' \(on this fix, or on pair_style luding, which it follows\) "
      r"\(stable below dt = {stable:.4g}\)", r"a tangential viscosity gamma above 0.0001 \(now 0\)",
      r"or 'guard warn' on this fix to run anyway"]),
    # the adhesive branch is checked as its own mode (kc > k2), with the pair's remedy
    ("normal 20 100 10000 0.05 0", 3e-5,
     [r"adhesive branch of the normal mode of type 1 against the wall", r"remedies: kc no larger than k2"]),
])
def test_time_step_guard_names_the_pair_styles_remedies(tmp_path, blocks, dt, named):
    """The wall's guard is the pair style's (one guard): the same modes, the same remedies, on the
    wall's masses (sliding on 3.5/m: stable with the springs first below dt = 2/sqrt(3.5 k/m))."""
    m = RHO * 4 / 3 * math.pi * A**3
    stable = 2 / math.sqrt(3.5 * 1000 / m)
    out = run_lmp(lone_sphere(f"timestep {dt}\nfix wall all wall/luding {blocks} zplane 0 NULL"), tmp_path,
                  check=False)
    error = next((line for line in out.stdout.splitlines() if line.startswith("ERROR")), "")
    for pattern in named:
        assert re.search(pattern.format(stable=stable), error), error or out.stdout[-2000:]


# ----------------------------------------------------------- the deck, MPI and restart

def plates(out, *knobs: str, ranks: int = 1, check: bool = True):
    """Run inputs/in.plates with 100 spheres consolidated at 100 into out; returns the process
    and plates.csv as a dict of columns."""
    import csv
    import subprocess
    from lammps_helpers import ROOT, _child_env
    cmd = ["lmp", "-in", "inputs/in.plates", "-var", "N", "100", "-var", "ptarget", "100", "-var", "out",
           str(out), "-log", str(out) + ".log", "-screen", "none", "-nocite"] + list(knobs)
    if ranks > 1:
        cmd = ["mpirun", "-np", str(ranks)] + cmd
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=600, env=_child_env())
    log = Path(str(out) + ".log").read_text() if Path(str(out) + ".log").is_file() else ""
    if not check:
        return proc, log
    assert proc.returncode == 0, log[-3000:] + proc.stderr[-2000:]
    rows = list(csv.DictReader(open(out / "plates.csv")))
    table = {k: np.array([float(r[k]) for r in rows]) for k in rows[0] if k != "phase"}
    table["phase"] = np.array([r["phase"] for r in rows])
    return table, log


@pytest.fixture(scope="module")
def die(tmp_path_factory):
    out = tmp_path_factory.mktemp("die") / "periodic"
    table, log = plates(out)
    return out, table, log


def test_die_compaction_loads_holds_and_unloads(die):
    """The piston reaches the target stress, the periodic die passes the load from the piston
    to the bottom unchanged (no side walls: no wall friction), K0 lies in (0, 1), and the
    unloading ends at the asked stress; every row of plates.csv has a phase."""
    out, t, log = die
    hold = t["phase"] == "hold"
    assert hold.sum() == 1
    assert 100 <= t["sigma_top"][hold][0] < 130
    assert t["sigma_bottom"][hold][0] == pytest.approx(t["sigma_top"][hold][0], rel=0.05)
    assert 0 < t["K0"][hold][0] < 1
    load = t["phase"] == "load"
    assert np.all(np.diff(t["e"][load]) < 0)  # the piston only moves down
    assert 0.98 * 3 < t["e"][load][0] <= 3  # one output step from the loose start, e = 1/0.25 - 1
    assert t["phase"][-1] == "unload" and t["sigma_top"][-1] <= 10
    assert "plates: consolidated at sigma_top" in log
    assert (out / "provenance.json").is_file() and (out / "restart.consolidated").is_file()


def test_side_walls_take_load_by_friction(tmp_path, die):
    """With side walls (-var lateral walls) the walls' friction carries part of the piston's
    load: the bottom sees less than the top while the piston moves (Janssen), and the
    lateral stress comes from the side walls' forces."""
    t, _ = plates(tmp_path / "walls", "-var", "lateral", "walls")
    loading = (t["phase"] == "load") & (t["sigma_top"] > 30)
    ratio = t["sigma_bottom"][loading] / t["sigma_top"][loading]
    assert ratio.mean() < 0.97
    hold = t["phase"] == "hold"
    assert 0 < t["K0"][hold][0] < 1
    # the control: smooth side walls (the normal law alone) pass the load on
    t, _ = plates(tmp_path / "smooth", "-var", "lateral", "walls", "-var", "sides", "smooth")
    loading = (t["phase"] == "load") & (t["sigma_top"] > 30)
    assert (t["sigma_bottom"][loading] / t["sigma_top"][loading]).mean() > 0.97


@pytest.mark.parametrize("kc", [100, 0])
def test_tension_between_plates_needs_adhesion(tmp_path, kc):
    """Pulled apart after consolidation, an adhesive packing (and its adhesion to the plates)
    resists with a tensile peak; without adhesion (kc = 0) there is nothing to pull on."""
    t, log = plates(tmp_path / f"kc{kc}", "-var", "test", "tension", "-var", "kc", str(kc))
    pull = t["phase"] == "pull"
    peak = -t["sigma_top"][pull].min()
    if kc:
        assert peak > 10, peak
        assert re.search(r"plates: tension peak sigma_t = [\d.]+ at strain", log)
    else:
        assert peak < 0.5, peak


@pytest.mark.parametrize("knobs, message", [
    (("-var", "test", "shear"), r"unknown test shear"),
    (("-var", "lateral", "round"), r"unknown lateral round"),
    (("-var", "sides", "rough"), r"unknown sides rough"),
    (("-var", "unloadto", "200"), r"need 0 < unloadto \(200\) < ptarget \(100\)"),
])
def test_plates_refuses_bad_knobs(tmp_path, knobs, message):
    proc, log = plates(tmp_path / "bad", *knobs, check=False)
    assert proc.returncode != 0
    assert re.search("ERROR: in.plates: " + message, log + proc.stdout), log[-2000:]


def walls_script(restart: Path, tail: str, h: float) -> str:
    """Read a consolidated die, put its walls back (same IDs: their contact histories come from
    the restart file) with the piston moving down slowly from height h, and run `tail`."""
    return f"""
        read_restart {restart}
        comm_modify vel yes
        neighbor 2e-4 bin
        neigh_modify delay 0 every 1 check yes
        fix nve all nve/sphere
        variable H equal {h}-0.002*{h}*(time-{TIME0})
        fix bottom all wall/luding pair zplane 0 NULL
        fix top all wall/luding pair zplane NULL v_H
        compute ncont all contact/atom
        compute csum all reduce sum c_ncont
        thermo_style custom step f_top[3] f_top[4] f_bottom[4] c_csum
        {tail}
        print "RESULT $(f_top[3]:%.17g) $(f_top[4]) $(f_bottom[4]) $(c_csum)"
    """


TIME0 = 0.0  # set from the restart file's time by the tests (its own value in the script)


def forces_after(tmp_path, name, restart, tail, h, ranks=1):
    d = tmp_path / name
    d.mkdir()
    script = walls_script(restart, tail + f"\nwrite_dump all custom {d}/f.dump id fx fy fz tqx tqy tqz "
                          "modify sort id format float %.17g", h)
    proc = run_lmp(script, d, np=ranks)
    result = [line.split()[1:] for line in proc.stdout.splitlines() if line.startswith("RESULT")][-1]
    rows = np.loadtxt(d / "f.dump", skiprows=9)
    return rows, dict(zip(("f_top", "n_top", "n_bottom", "contacts"), map(float, result)))


def consolidated_state(die):
    out, t, _ = die
    hold = t["phase"] == "hold"
    return out / "restart.consolidated", float(t["H"][hold][0]), float(t["time"][hold][0])


def test_two_ranks_give_the_serial_forces_and_contacts(tmp_path, die):
    """Serial against 2 MPI ranks: forces, torques and the wall force at step 0 to 1e-10; the
    same contact counts at the walls and between particles after 300 steps of the piston (but for
    one at the edge of touching: CONTACT_SLACK)."""
    global TIME0
    restart, h, TIME0 = consolidated_state(die)
    f1, _ = forces_after(tmp_path, "np1_0", restart, "run 0", h)
    f2, _ = forces_after(tmp_path, "np2_0", restart, "run 0", h, ranks=2)
    scale = np.abs(f1[:, 1:]).max()
    np.testing.assert_allclose(f2[:, 1:], f1[:, 1:], rtol=0, atol=1e-10 * scale)
    _, t1 = forces_after(tmp_path, "np1_300", restart, "run 300", h)
    _, t2 = forces_after(tmp_path, "np2_300", restart, "run 300", h, ranks=2)
    for column in ("n_top", "n_bottom"):   # wall contacts, one count per contact
        assert_contacts_agree(t2[column], t1[column], slack=1)
    assert_contacts_agree(t2["contacts"], t1["contacts"])
    assert t1["f_top"] == pytest.approx(t2["f_top"], rel=1e-8)
    assert t1["n_top"] > 0 and t1["n_bottom"] > 0


def test_restart_continues_the_wall_contacts(tmp_path, die):
    """200 + 200 steps in one run against 200 steps, a restart file, and 200 more: the same
    forces to round-off (the wall histories and the moving wall's state are in the file)."""
    global TIME0
    restart, h, TIME0 = consolidated_state(die)
    mid = tmp_path / "mid.restart"
    straight, _ = forces_after(tmp_path, "straight", restart, f"run 200\nwrite_restart {mid}\nrun 200", h)
    resumed, _ = forces_after(tmp_path, "resumed", mid, "run 200", h)
    scale = np.abs(straight[:, 1:]).max()
    np.testing.assert_allclose(resumed[:, 1:], straight[:, 1:], rtol=0, atol=1e-9 * scale)


def test_restart_continues_a_moving_region(tmp_path):
    """A sphere pressed onto a floor by a plane region moving down: 150 + 150 steps against 150, a
    restart file, and 150 more (the region's velocity and displacement and the contact histories
    are in the file)."""
    z0 = 2 * A - 1e-7
    head = f"""
        units lj
        atom_style sphere
        atom_modify map array
        comm_modify vel yes
        boundary p p f
    """
    walls = f"""
        neighbor {0.5 * A} bin
        neigh_modify delay 0 every 1 check yes
        timestep {DT}
        variable dz equal -2e-3*time
        region lid plane 0 0 {z0} 0 0 -1 side in move NULL NULL v_dz units box
        fix wall one wall/luding {blocks(TABLE2)} region lid
        fix floor one wall/luding {blocks(TABLE2)} zplane 0 NULL
        fix nve one nve/sphere
    """
    first = head + f"""
        region box block -0.01 0.01 -0.01 0.01 -0.01 0.01
        create_box 1 box
        create_atoms 1 single 0 0 {A - 5e-8}
        set atom 1 diameter {2 * A} density {RHO}
        group one id 1
        velocity one set 1e-3 0 0
        {walls}
        run 150
        write_restart {tmp_path}/mid.restart
        run 150
        print "END $(fx[1]:%.17g) $(fz[1]:%.17g) $(vx[1]:%.17g) $(f_wall[4])"
    """
    second = head.replace("units lj", "") + f"""
        read_restart {tmp_path}/mid.restart
        group one id 1
        {walls}
        run 150
        print "END $(fx[1]:%.17g) $(fz[1]:%.17g) $(vx[1]:%.17g) $(f_wall[4])"
    """
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    ends = []
    for d, script in ((tmp_path / "a", first), (tmp_path / "b", second)):
        out = run_lmp(script, d).stdout
        ends.append(np.array([float(v) for v in [l for l in out.splitlines() if l.startswith("END")][-1].split()[1:]]))
    assert ends[0][3] == 1 and abs(ends[0][1]) > 0 and abs(ends[0][0]) > 0
    np.testing.assert_allclose(ends[1], ends[0], rtol=1e-10)
