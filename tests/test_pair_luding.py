"""pair_style luding against closed forms and an independent implementation."""

from __future__ import annotations

import dataclasses
import math
import re

import numpy as np
import pytest

from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR, LMP_TYPE_VECTOR
from lammps_helpers import ROOT, new_lammps, run_lmp
from luding_reference import Contact, Mode, Model, contact, mixed, restitution_and_duration

RHO = 2000.0
BOX = 0.02  # the periodic box of two_spheres()
VOLUME = BOX**3
TABLE2 = Model(20, 100, 100, 0.05, 2e-4, Mode(20, 5e-5, 1, 1), Mode(20, 5e-5, 0.1, 0.1),
               Mode(20, 5e-5, 0.1, 0.1))


def two_spheres(model: Model, a1: float, a2: float, x2: float, dt: float, extra: str = "",
                pair: str = ""):
    """Sphere 1 at the origin, sphere 2 on the +x axis; neither is integrated
    unless `extra` adds a fix."""
    lmp = new_lammps()
    lmp.commands_string(f"""
        units lj
        atom_style sphere
        atom_modify map array
        comm_modify vel yes
        boundary p p p
        region box block -0.01 0.01 -0.01 0.01 -0.01 0.01
        create_box 2 box
        create_atoms 1 single 0 0 0
        create_atoms 2 single {x2} 0 0
        set atom 1 diameter {2 * a1}
        set atom 2 diameter {2 * a2}
        set atom * density {RHO}
        group one id 1
        group two id 2
        neighbor {0.5 * min(a1, a2)} bin
        neigh_modify delay 0 every 1 check yes
        {pair or model.pair_style()}
        {"" if pair else model.pair_coeff()}
        timestep {dt}
        thermo 1
        thermo_modify norm no
        {extra}
    """)
    return lmp


def state(lmp):
    """Positions, velocities, angular velocities, forces and torques of both atoms,
    the pair energy and the virial."""
    nlocal = lmp.extract_global("nlocal")
    get = lambda name: lmp.numpy.extract_atom(name)[:nlocal]  # owned atoms, not ghosts
    order = np.argsort(get("id"))
    s = {name: np.array(get(name)[order], dtype=float)
         for name in ("x", "v", "omega", "f", "torque", "rmass")}
    s["energy"] = lmp.extract_compute("thermo_pe", LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR)
    s["virial"] = np.array(lmp.extract_compute("thermo_press", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR)[:3])
    return s


def replay(model: Model, lmp, steps: int, a1: float, a2: float, dt: float, segments):
    """Run `steps` steps per segment (each a list of LAMMPS commands), and
    compare every step's force and torques with the reference model."""
    ref = Contact()
    worst = 0.0
    records = []
    for commands in segments:
        lmp.commands_list(commands)
        for step in range(steps):
            # new fixes take part only after a set-up (which leaves the history alone)
            lmp.command("run 1 post no" if step == 0 else "run 1 pre no post no")
            s = state(lmp)
            d = s["x"][0] - s["x"][1]
            d -= BOX * np.round(d / BOX)  # minimum image: the pair may straddle the boundary
            s["x"][1] = s["x"][0] - d
            if np.linalg.norm(d) >= a1 + a2:
                ref = Contact()
                assert np.allclose(s["f"][0], 0.0, atol=0.0)
                continue
            r = contact(model, ref, s["x"][0], s["x"][1], s["v"][0], s["v"][1], s["omega"][0],
                        s["omega"][1], a1, a2, dt)
            scale = max(np.abs(r.force_i).max(), 1e-300)
            worst = max(worst, np.abs(s["f"][0] - r.force_i).max() / scale)
            assert np.allclose(s["f"][1], -s["f"][0], rtol=0, atol=1e-14 * scale)
            tscale = max(np.abs(r.torque_i).max(), np.abs(r.torque_j).max(), 1e-300)
            worst = max(worst, np.abs(s["torque"][0] - r.torque_i).max() / tscale,
                        np.abs(s["torque"][1] - r.torque_j).max() / tscale)
            # E_p is the elastic energy; the pressure is (sum m v v + f l) / V
            worst = max(worst, abs(s["energy"] - r.energy) / max(r.energy, 1e-300))
            virial = (r.force_i * d + (s["rmass"][:, None] * s["v"] ** 2).sum(axis=0)) / VOLUME
            worst = max(worst, np.abs(s["virial"] - virial).max() / max(np.abs(virial).max(), 1e-300))
            records.append((np.linalg.norm(d), r, s))
    return worst, records


def move(how: str, first: bool = False, group: str = "two", fix: str = "move") -> list[str]:
    """Commands that replace the prescribed motion of a group."""
    return ([] if first else [f"unfix {fix}"]) + [f"fix {fix} {group} move {how}"]


# --------------------------------------------------------------------- normal law

def test_restitution_and_contact_duration():
    """Head-on collision with k1 = k2, kc = 0: Eqs. (3)-(4) of the paper to 0.5%."""
    a, k, gamma = 5e-4, 100.0, 2e-3
    m = RHO * 4 / 3 * math.pi * a**3
    r_theory, tc_theory = restitution_and_duration(k, gamma, m / 2)
    dt = tc_theory / 2000
    v0 = 1e-2
    lmp = two_spheres(Model(k, k, 0, 0.05, gamma), a, a, 2 * a + 2 * v0 * dt, dt,
                      f"fix nve all nve/sphere\nvelocity all set 0 0 0\n"
                      f"set atom 1 vx {v0}\nset atom 2 vx {-v0}")
    in_contact = 0
    for _ in range(3000):
        lmp.command("run 1 pre no post no")
        s = state(lmp)
        if np.linalg.norm(s["x"][0] - s["x"][1]) < 2 * a:
            in_contact += 1
    s = state(lmp)
    restitution = (s["v"][1][0] - s["v"][0][0]) / (2 * v0)
    assert restitution == pytest.approx(r_theory, rel=5e-3)
    assert in_contact * dt == pytest.approx(tc_theory, rel=5e-3)
    assert restitution < 0.95  # the damping really acts: 2e-3 gives r ~ 0.86
    lmp.close()


def test_loading_unloading_reloading_path():
    """Prescribed approach and retreat through every branch of the normal law,
    against the independent implementation, to 1e-10 relative."""
    model = Model(20, 100, 100, 0.05, 0.0)
    a1, a2, dt = 5e-4, 7e-4, 1e-6
    a12 = a1 * a2 / (a1 + a2)
    dstar = 100 / 80 * 0.05 * 2 * a12
    steps = 100
    # targets in units of delta*: load, adhesive unload, reload past delta*,
    # unload, reload, separate (history reset), load again
    targets = [0.6, 0.05, 1.5, 0.3, 0.8, -0.1, 0.3]
    lmp = two_spheres(model, a1, a2, a1 + a2, dt)
    delta = 0.0
    segments = []
    for t in targets:
        speed = (t * dstar - delta) / (steps * dt)  # approach speed of sphere 2
        segments.append(move(f"linear {-speed} 0 0", first=not segments))
        delta = t * dstar
    worst, records = replay(model, lmp, steps, a1, a2, dt, segments)
    assert worst < 1e-10
    f_hys = np.array([r.f_hys for _, r, _ in records])
    # every branch was visited: adhesive (f = -kc delta), tensile, beyond delta*
    overlap = np.array([a1 + a2 - dist for dist, _, _ in records])
    assert np.any(np.isclose(f_hys, -100 * overlap, rtol=1e-12))
    assert np.any(overlap > dstar)
    assert f_hys.max() > 20 * dstar
    lmp.close()


# ------------------------------------------------------- sliding, rolling, torsion

@pytest.mark.parametrize("retreat, mu_d, coulomb_net", [(0.0, 0.5, False), (0.3, 0.5, False),
                                                        (0.0, 0.3, False), (0.3, 0.5, True)])
def test_sliding_stick_then_slip(retreat, mu_d, coulomb_net):
    """Tangential ramp at fixed overlap: sticks with f_t = -k_t xi - gamma v_t until
    |f_t| = mu_s f_N, then slips at mu_d f_N (steadily when mu_d = mu_s, in
    stick-slip cycles when mu_d < mu_s).  With retreat > 0 the contact is first
    loaded deeper and then pulls (f_n < 0): f_N = f_n + kc delta matters, and
    with coulomb net (f_N = max(0, f_n)) the pulling contact carries no friction."""
    model = Model(20, 100, 100, 0.05, 1e-4, slide=Mode(20, 5e-5, 0.5, mu_d), coulomb_net=coulomb_net)
    a, dt, steps = 5e-4, 1e-6, 100
    dstar = 100 / 80 * 0.05 * 2 * (a / 2)
    lmp = two_spheres(model, a, a, 2 * a, dt)
    segments = [move(f"linear {-0.6 * dstar / (steps * dt)} 0 0", first=True),
                move(f"linear {retreat * dstar / (steps * dt)} 0 0"),
                move("linear 0 0 0")]
    # then spin sphere 2 about its centre: a steady tangential velocity at fixed overlap
    x2 = 2 * a - (0.6 - retreat) * dstar
    segments += [move(f"rotate {x2} 0 0 0 0 1 5e-3")] + [[]] * 2
    worst, records = replay(model, lmp, steps, a, a, dt, segments)
    lmp.close()
    assert worst < 1e-10
    shear = records[3 * steps:]
    f_t = np.array([np.linalg.norm(s["f"][0] - np.dot(s["f"][0], n) * n)
                    for _, _, s in shear
                    for n in [(s["x"][0] - s["x"][1]) / np.linalg.norm(s["x"][0] - s["x"][1])]])
    f_coulomb = np.array([max(0.0, r.f_n if coulomb_net else r.f_n + 100 * (2 * a - dist))
                          for dist, r, _ in shear])
    stuck = np.array([not r.sliding["slide"] for _, r, _ in shear])
    if coulomb_net:  # pulling throughout the shear: no friction at all
        assert max(r.f_n for _, r, _ in shear) < 0 and f_coulomb.max() == 0
        # (a slip leaves the spring at -gamma v / k, so the next trial force is zero: "stuck" at 0)
        assert (~stuck).sum() > 10 and f_t.max() < 1e-12 * max(abs(r.f_n) for _, r, _ in shear)
        return
    first_slip = int(np.argmin(stuck))
    assert stuck[:first_slip].all() and first_slip > 10
    assert np.all(f_t[stuck] <= 0.5 * f_coulomb[stuck] * (1 + 1e-12))
    np.testing.assert_allclose(f_t[~stuck], mu_d * f_coulomb[~stuck], rtol=1e-9)
    if mu_d == 0.5:  # mu_d = mu_s: once it slips, the force stays at the limit
        np.testing.assert_allclose(f_t[first_slip:], mu_d * f_coulomb[first_slip:], rtol=1e-9)
    else:  # mu_d < mu_s: it sticks again after each slip (stick-slip cycles)
        assert stuck[first_slip:].sum() > 10 and (~stuck[first_slip:]).sum() >= 2
    if retreat:
        assert max(r.f_n for _, r, _ in shear) < 0  # pulling, yet friction holds


@pytest.mark.parametrize("spring_first, coulomb_net", [(False, False), (True, False), (False, True)])
def test_all_modes_against_reference(spring_first, coulomb_net):
    """Sliding, rolling and torsion at once under a mixed motion (approach,
    shear, spin of both spheres), against the independent implementation;
    with either order of spring update and force, and either Coulomb limit."""
    a1, a2, dt, steps = 5e-4, 6e-4, 2e-6, 200
    dstar = 100 / 80 * 0.05 * 2 * (a1 * a2 / (a1 + a2))
    x2 = a1 + a2 - 0.7 * dstar
    model = dataclasses.replace(TABLE2, spring_first=spring_first, coulomb_net=coulomb_net)
    lmp = two_spheres(model, a1, a2, a1 + a2, dt)
    segments = [
        move(f"linear {-0.7 * dstar / (steps * dt)} 0 0", first=True),
        move("linear 0 3e-3 1e-3") + ["fix spin one move rotate 0 0 0 0.3 0.5 1 2e-2"],
        move(f"rotate {x2} 0 0 1 -0.2 0.1 1e-2") + ["unfix spin"],
        move(f"rotate {x2} 0 0 1 0 0 5e-3"),
    ]
    worst, records = replay(model, lmp, steps, a1, a2, dt, segments)
    lmp.close()
    assert worst < 1e-9
    slipped = {k for _, r, _ in records for k, v in r.sliding.items() if v}
    assert {"slide", "roll", "twist"} <= slipped, slipped


# Every coefficient of type 1 differs from type 2's; the 1-2 contact takes the geometric mean of
# each (written independently in luding_reference.mixed), through loading, shear and spin, and a
# retreat that reaches the adhesive branch while the springs slip; with a pull-off force f0.
LIKE_1 = Model(20, 100, 100, 0.05, 2e-4, Mode(20, 5e-5, 1.0, 0.8), Mode(20, 5e-5, 0.1, 0.08),
               Mode(20, 5e-5, 0.1, 0.08), f0=2e-4)
LIKE_2 = Model(40, 160, 50, 0.02, 1e-4, Mode(10, 1e-4, 0.5, 0.4), Mode(30, 8e-5, 0.2, 0.15),
               Mode(15, 8e-5, 0.05, 0.04), f0=5e-5)


@pytest.mark.parametrize("coulomb_net", [False, True])
def test_unlike_types_mix_every_coefficient(coulomb_net):
    a1, a2, dt, steps = 5e-4, 6e-4, 2e-6, 200
    like = [dataclasses.replace(m, coulomb_net=coulomb_net) for m in (LIKE_1, LIKE_2)]
    model = mixed(*like)
    a12 = a1 * a2 / (a1 + a2)
    dstar = model.k2 / (model.k2 - model.k1) * model.phi_f * 2 * a12
    pair = "\n".join([model.pair_style(), like[0].pair_coeff("1 1"), like[1].pair_coeff("2 2")])
    lmp = two_spheres(model, a1, a2, a1 + a2, dt, pair=pair)
    segments = [
        move(f"linear {-0.7 * dstar / (steps * dt)} 0 0", first=True),
        move("linear 0 3e-3 1e-3") + ["fix spin one move rotate 0 0 0 0.3 0.5 1 2e-2"],
        # back out to 0.05 delta* while shearing: below k2 delta0 / (k2 + kc) the adhesive branch holds
        move(f"linear {0.65 * dstar / (steps * dt)} -2e-3 0") + ["unfix spin"],
    ]
    worst, records = replay(model, lmp, steps, a1, a2, dt, segments)
    lmp.close()
    assert worst < 1e-9
    deltas = np.array([a1 + a2 - r for r, _, _ in records])
    adhesive = [abs(res.f_hys + model.kc * d) < 1e-12 * model.kc * d for d, (_, res, _) in zip(deltas, records)]
    assert sum(adhesive) > 10, "the retreat never reached the adhesive branch"
    slipped = {k for _, res, _ in records for k, v in res.sliding.items() if v}
    assert {"slide", "roll", "twist"} <= slipped, slipped
    # the mean of unlike coefficients is geometric: a wrong rule (arithmetic, or type 1's) is far off
    assert model.kc == pytest.approx(math.sqrt(100 * 50)) and model.f0 == pytest.approx(1e-4)


def test_pulloff_force_against_the_reference_in_both_readings():
    """f0 attracts (f_n = f_hys + gamma v - f0) and, like adhesion, does not reduce friction in the
    default reading: sliding under a pull-off force against the reference, both readings."""
    for coulomb_net in (False, True):
        a, dt, steps = 5e-4, 2e-6, 150
        model = dataclasses.replace(TABLE2, f0=3e-4, coulomb_net=coulomb_net, slide=Mode(20, 5e-5, 0.1, 0.1))
        dstar = 100 / 80 * 0.05 * 2 * (a / 2)
        lmp = two_spheres(model, a, a, 2 * a, dt)
        segments = [move(f"linear {-0.3 * dstar / (steps * dt)} 0 0", first=True), move("linear 0 5e-2 0")]
        worst, records = replay(model, lmp, steps, a, a, dt, segments)
        lmp.close()
        assert worst < 1e-9
        assert any(res.sliding.get("slide") for _, res, _ in records)


# ----------------------------------------------------------------- objectivity

@pytest.mark.parametrize("axis", ["0 0 1", "1 0 0"])
def test_rigid_rotation_keeps_the_springs(axis):
    """Load all three springs (stick), then turn the touching pair rigidly: about
    an axis in the tangent plane (z) and about the contact normal (x).  No
    spring may grow or shrink; the sliding spring turns with the pair (about z).
    The model's projection does not turn springs about n itself: only their
    lengths are checked there."""
    a, dt, steps = 5e-4, 2e-6, 100
    dstar = 100 / 80 * 0.05 * 2 * (a / 2)
    lmp = two_spheres(TABLE2, a, a, 2 * a, dt)
    x2 = 2 * a - 0.5 * dstar
    lmp.commands_string("""
        compute pl all pair/local p4 p5 p6
        compute springs all reduce max c_pl[1] c_pl[2] c_pl[3] inputs local
        thermo_style custom step pe press c_springs[1] c_springs[2] c_springs[3]""")
    segments = [move(f"linear {-0.5 * dstar / (steps * dt)} 0 0", first=True),
                move(f"rotate {x2} 0 0 0.3 0.2 1 0.5")]  # small spins: all springs stick
    worst, records = replay(TABLE2, lmp, steps // 10, a, a, dt, segments[:1] * 10 + segments[1:])
    assert worst < 1e-9 and not any(any(r.sliding.values()) for _, r, _ in records)
    springs = lambda: np.array(lmp.extract_compute("springs", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR)[:3])
    lmp.commands_list(move("linear 0 0 0") + ["set group two omega 0 0 0"])
    lmp.command("run 0 post no")  # springs at rest: single() gives k |xi|
    before = springs()
    assert np.all(before > 0)
    f_before = state(lmp)["f"][0]
    f_t_before = f_before - np.array([f_before[0], 0, 0])  # n is along x
    # sorting by position renumbers the spheres as they pass each other
    lmp.commands_list(["atom_modify sort 1 2e-4", "unfix move",
                       f"fix turn all move rotate {a - 0.25 * dstar} 0 0 {axis} 2e-3"])
    # three quarters of a turn: sphere 2 passes to the other side of sphere 1, the
    # sorting renumbers them, the neighbor list holds the pair as (2,1) and the
    # history is handed over (transfer_history)
    lmp.command(f"run {int(round(0.75 * 2e-3 / dt))} post no")
    if axis == "0 0 1":
        assert list(lmp.numpy.extract_atom("id")[:2]) == [2, 1]
    after = springs()
    np.testing.assert_allclose(after, before, rtol=1e-10)
    if axis == "0 0 1":  # the turn about z takes the pair's frame with it
        s = state(lmp)
        n = (s["x"][0] - s["x"][1]) / np.linalg.norm(s["x"][0] - s["x"][1])
        f_t = s["f"][0] - np.dot(s["f"][0], n) * n
        turned = np.array([f_t_before[1], -f_t_before[0], f_t_before[2]])
        # projecting and rescaling turns the spring with the pair to first order in
        # the turn per step (6e-3 rad here); an unturned spring would be off by 100%
        np.testing.assert_allclose(f_t, turned, atol=1e-2 * np.linalg.norm(f_t_before))
    lmp.close()


# ------------------------------------------------------------- time-step guard

GUARD = """
units lj
atom_style sphere
comm_modify vel yes
region box block 0 0.01 0 0.01 0 0.01
create_box 1 box
create_atoms 1 single 0.004 0.005 0.005
create_atoms 1 single {x2} 0.005 0.005
set atom * diameter 1e-3
set atom * density 2000
neighbor 1e-4 bin
pair_style luding
pair_coeff * * {coeff}
fix 1 all nve/sphere
timestep {dt}
run 10
"""


@pytest.mark.parametrize("coeff, dt, message", [
    # normal: omega0 = sqrt(k2 (2/m)) = 13817, stable below 2/omega0 = 1.447e-4
    ("normal 20 100 100 0.05 0", 1.5e-4, "ERROR: .*unstable: normal mode of types 1 1 .*stable below dt = 0.0001447"),
    ("normal 20 100 100 0.05 0", 3e-5, "WARNING: Pair luding: timestep 3e-05 is large: normal mode"),
    # undamped friction springs gain energy at any step (the spring update lags by one step)
    ("normal 20 100 0 0.05 0 tangential 1000 0 1 1", 1e-7, r"ERROR: .*unstable: tangential mode .*after the spring lag.*stable below dt = 0\)"),
    ("normal 20 100 0 0.05 0 rolling 1000 0 1 1", 1e-7, r"ERROR: .*unstable: rolling mode .*stable below dt = 0\)"),
    ("normal 20 100 0 0.05 0 twisting 1000 0 1 1", 1e-7, r"ERROR: .*unstable: twisting mode .*stable below dt = 0\)"),
    # strong damping: zeta = 6.9, stable below 2 (sqrt(1 + zeta^2) - zeta) / omega0
    ("normal 20 100 100 0.05 0.1", 1.1e-5, "ERROR: .*unstable: normal mode .*damping ratio 6.91"),
    ("normal 20 100 100 0.05 0.1", 2e-6, "WARNING: Pair luding: normal mode of types 1 1 is overdamped"),
    # adhesion stiffer than k2: the adhesive branch's rate sqrt(kc/m12) sets the limit (2/omega = 1.447e-5)
    ("normal 20 100 10000 0.05 0", 1.5e-5, "ERROR: .*unstable: adhesive branch of the normal mode .*stable below dt = 1.447e-05"),
    ("normal 20 100 10000 0.05 0", 3e-6, "WARNING: Pair luding: timestep 3e-06 is large: adhesive branch"),
])
def test_time_step_guard(tmp_path, coeff, dt, message):
    proc = run_lmp(GUARD.format(coeff=coeff, dt=dt, x2=0.005), tmp_path, check=False)
    assert re.search(message, proc.stdout), proc.stdout[-2000:]


GUARD_SPRING = GUARD.replace("pair_style luding", "pair_style luding spring_update {order}")


@pytest.mark.parametrize("order, coeff, dt, named, absent", [
    # an undamped, lagged friction spring: the order and a viscosity above k dt = 1e-4 help, no dt does
    ("after", "normal 20 100 0 0.05 0 tangential 1000 0 1 1", 1e-7,
     [r"remedies: 'pair_style luding spring_update before' \(stable below dt = 2.446e-05\)",
      r"a tangential viscosity gamma above 0.0001 \(now 0\)", r"or 'pair_style luding guard warn' to run anyway"],
     ["a timestep below"]),
    # beyond 2/omega0 no viscosity helps, only a smaller step
    ("before", "normal 20 100 0 0.05 0 tangential 1000 0 1 1", 1e-4,
     [r"remedies: a timestep below 2.446e-05, or 'pair_style luding guard warn'"], ["viscosity", "spring_update"]),
    # too much damping: a viscosity below the window's top, or a smaller step
    ("after", "normal 20 100 100 0.05 0.1", 1.1e-5,
     [r"a normal viscosity gamma below 0.09465 \(now 0.1\)", r"a timestep below 1.042e-05"], ["spring_update"]),
    # the adhesive branch has no viscosity of its own
    ("after", "normal 20 100 10000 0.05 0", 1.5e-5, [r"remedies: kc no larger than k2, a timestep below 1.447e-05"],
     ["viscosity"]),
])
def test_time_step_guard_names_the_remedies(tmp_path, order, coeff, dt, named, absent):
    proc = run_lmp(GUARD_SPRING.format(order=order, coeff=coeff, dt=dt, x2=0.005), tmp_path, check=False)
    error = next((line for line in proc.stdout.splitlines() if line.startswith("ERROR")), "")
    for pattern in named:
        assert re.search(pattern, error), error or proc.stdout[-2000:]
    for text in absent:
        assert text not in error.split("remedies:")[1], error


@pytest.mark.parametrize("order, block, dt, stable, unstable", [
    # the viscosity the guard names is the edge: just past it the run starts, just short it stops
    ("after", "normal 20 100 0 0.05 0 tangential 1000 {g} 1 1", 1e-7, 1.01e-4, 0.99e-4),
    ("after", "normal 20 100 100 0.05 {g}", 1.1e-5, 0.0940, 0.0953),
])
def test_the_named_viscosity_is_the_stability_edge(tmp_path, order, block, dt, stable, unstable):
    """Just inside the edge the run ends normally and says nothing of instability; just outside it
    stops with the guard's error (not any other)."""
    for g, ok in ((stable, True), (unstable, False)):
        d = tmp_path / f"g{g}"
        d.mkdir()
        proc = run_lmp(GUARD_SPRING.format(order=order, coeff=block.format(g=g), dt=dt, x2=0.005), d, check=False)
        if ok:
            assert proc.returncode == 0 and "unstable" not in proc.stdout and "ERROR" not in proc.stdout, \
                proc.stdout[-1500:]
        else:
            assert proc.returncode != 0, proc.stdout[-1500:]
            assert re.search(r"ERROR: .*timestep .* makes the integration unstable", proc.stdout), proc.stdout[-1500:]


def test_guard_is_quiet_on_table2(tmp_path):
    coeff = TABLE2.pair_coeff().replace("pair_coeff * * ", "")
    proc = run_lmp(GUARD.format(coeff=coeff, dt=2e-6, x2=0.005), tmp_path)
    assert "WARNING" not in proc.stdout


@pytest.mark.parametrize("np_", [1, 2])
def test_deep_overlap_is_reported(tmp_path, np_):
    """The end-of-run warning and compute pair luding count the same deep contact evaluations,
    summed over the ranks, through two runs (the compute's count is not reset between runs)."""
    deck = GUARD.format(coeff="normal 20 100 100 0.05 2e-4", dt=2e-7, x2=0.0044).replace(
        "run 10", "compute deep all pair luding\nthermo_style custom step c_deep[1]\nthermo_modify norm no\nrun 10\nrun 10")
    proc = run_lmp(deck, tmp_path, np=np_)
    counts = [int(n) for n in re.findall(r"WARNING: Pair luding: (\d+) contact evaluations had an overlap larger "
                                         r"than the smaller radius \(worst overlap 1.2 radii\)", proc.stdout)]
    assert len(counts) == 2 and counts[0] > 0, proc.stdout
    rows = [line.split() for line in proc.stdout.splitlines() if re.fullmatch(r"\s*\d+\s+[\d.e+]+\s*", line)]
    assert float(rows[-1][1]) == sum(counts)


@pytest.mark.parametrize("spring_first", [False, True])
def test_sliding_matches_granular_linear_history(spring_first):
    """granular linear_history adds v_t dt to the spring before it takes the force.
    With spring_update before ours does too, and the forces agree at every step;
    with the default order (after) granular's force at step n is ours at step n + 1
    in a steady tangential ramp.  Slip forces (mu f_n) agree at the same step."""
    a, dt, steps, mu = 5e-4, 1e-6, 150, 0.1
    dstar = 100 / 80 * 0.05 * 2 * (a / 2)
    x2 = 2 * a - 0.5 * dstar
    model = Model(100, 100, 0, 0.05, 2e-4, slide=Mode(20, 5e-5, mu, mu), spring_first=spring_first)
    granular = ("pair_style granular\npair_coeff * * hooke 100 2e-4 tangential linear_history "
                f"20 0.25 {mu} damping velocity")
    tangential = []
    for pair in ("", granular):
        lmp = two_spheres(model, a, a, x2, dt, pair=pair)
        lmp.commands_list(move("linear 0 0 0.1", first=True))
        f = []
        for step in range(steps):
            lmp.command("run 1 post no" if step == 0 else "run 1 pre no post no")
            s = state(lmp)
            n = (s["x"][0] - s["x"][1]) / np.linalg.norm(s["x"][0] - s["x"][1])
            f.append(np.linalg.norm(s["f"][0] - np.dot(s["f"][0], n) * n))
        lmp.close()
        tangential.append(np.array(f))
    ours, theirs = tangential
    slipping = ours > 0.999 * ours.max()
    assert 20 < np.argmax(slipping) < steps - 20  # sticks, then slides
    # the contact turns by 1e-2 rad: the two codes rotate their springs alike to 1e-4
    if spring_first:
        np.testing.assert_allclose(theirs[~slipping], ours[~slipping], rtol=5e-4)
    else:
        stick = ~slipping[1:]
        np.testing.assert_allclose(theirs[:-1][stick], ours[1:][stick], rtol=5e-4)
    np.testing.assert_allclose(theirs[slipping], ours[slipping], rtol=1e-6)


PEER_MAPPING = ("rolling sds $(4*v_kr) $(4*v_gammar) $(2*v_murlever)",
                "twisting sds $(v_kr*v_lega^2) $(v_gammar*v_lega^2) $(v_murlever*v_lega)")


@pytest.mark.parametrize("mode", ["rolling", "twisting"])
def test_rolling_and_twisting_match_granular_sds_in_its_units(mode):
    """Our rolling and torsion springs given to LAMMPS' granular (rolling sds, twisting sds) in its
    units, as inputs/contact_granular.in gives them: rolling k, gamma (lever R_eff = a/2 there,
    a'_ij here) times (a'/R_eff)^2 and mu times a'/R_eff (4, 4 and 2 for equal spheres, a' ~ a);
    twisting (a torque per radian there, capped at mu F_n with mu a length) k a'^2, gamma a'^2 and
    mu a'.  Sphere 2 spins about z (rolling) or x (twisting, the contact normal) against sphere 1:
    the torque on sphere 1 at every step equals ours to round-off while the spring sticks and once
    it slips (springs first, as granular updates them; the geometry fixed, so a' is exact)."""
    deck = (ROOT / "inputs" / "contact_granular.in").read_text()
    assert all(m in deck for m in PEER_MAPPING), "the deck's peer mapping changed: change this test with it"
    a, dt, steps, k, gamma, mu = 5e-4, 1e-6, 200, 20.0, 5e-5, 0.1
    delta = 0.01 * a
    x2 = 2 * a - delta
    lever = a - delta / 2                 # a'_ij of two equal spheres
    r_eff = a / 2
    block = Mode(k, gamma, mu, mu)
    model = Model(100, 100, 0, 0.05, 0, roll=block if mode == "rolling" else None,
                  twist=block if mode == "twisting" else None, spring_first=True)
    if mode == "rolling":
        f = lever / r_eff
        peer = f"rolling sds {k * f * f!r} {gamma * f * f!r} {mu * f!r}"
        axis = "0 0 1"
    else:
        peer = f"twisting sds {k * lever ** 2!r} {gamma * lever ** 2!r} {mu * lever!r}"
        axis = "1 0 0"
    granular = ("pair_style granular\npair_coeff * * hooke 100 0 tangential linear_nohistory 0 0 "
                f"{peer} damping velocity")
    torques = []
    for pair in ("", granular):
        lmp = two_spheres(model, a, a, x2, dt, pair=pair)
        lmp.commands_list(move(f"rotate {x2!r} 0 0 {axis} 0.05", first=True))   # period 0.05: 2 pi/0.05 rad/time
        t = []
        for step in range(steps):
            lmp.command("run 1 post no" if step == 0 else "run 1 pre no post no")
            t.append(state(lmp)["torque"][0].copy())
        lmp.close()
        torques.append(np.array(t))
    ours, theirs = torques
    size = np.linalg.norm(ours, axis=1)
    cap = mu * 100 * delta * lever          # the slip torque: mu f_N a'
    assert size.max() == pytest.approx(cap, rel=1e-9) and 10 < np.argmax(size > 0.999 * cap) < steps - 10
    np.testing.assert_allclose(theirs, ours, rtol=0, atol=1e-9 * cap)


def test_guard_only_warns_when_nothing_is_integrated(tmp_path):
    """run 0 evaluates forces without integrating: an unstable step is reported, not fatal."""
    deck = GUARD.format(coeff="normal 20 100 100 0.05 0", dt=1.5e-4, x2=0.005).replace("run 10", "run 0")
    proc = run_lmp(deck, tmp_path)
    assert "WARNING: Pair luding: timestep 0.00015 would make the integration unstable" in proc.stdout


def test_history_survives_boundary_crossing():
    """A sheared pair drifts through the periodic boundary: the contact passes
    from two owned atoms to an owned atom and a ghost image and back, and its
    history must follow (the hand-over to (j,i) is checked by the rigid turn)."""
    a1, a2, dt, steps = 5e-4, 6e-4, 2e-6, 200
    dstar = 100 / 80 * 0.05 * 2 * (a1 * a2 / (a1 + a2))
    lmp = two_spheres(TABLE2, a1, a2, a1 + a2, dt)
    lmp.command("displace_atoms all move 0.0085 0.0095 0")  # next to the x and y boundaries
    lmp.command("atom_modify sort 1 3e-4")  # reorders the two atoms at every reneighboring
    segments = [move(f"linear {-0.7 * dstar / (steps * dt)} 0 0", first=True),
                ["fix drift one move linear 4 4 0", "unfix move", "fix move two move linear 4 4.003 0.001"],
                ["unfix move", "fix move two move linear 4 3.998 0.002"]]
    worst, records = replay(TABLE2, lmp, steps, a1, a2, dt, segments)
    lmp.close()
    assert worst < 1e-9
    crossed = [s["x"][0][0] for _, _, s in records]
    assert min(crossed) < -0.0095 and max(crossed) > 0.0095  # went through x = +-0.01
    assert len(records) == 3 * steps  # in contact throughout


@pytest.mark.parametrize("spring_update", ["after", "before"])
@pytest.mark.parametrize("block, inv_mass_factor", [("tangential", 3.5), ("rolling", 2.5), ("twisting", 2.5)])
def test_guard_limit_of_damped_friction_springs(tmp_path, block, inv_mass_factor, spring_update):
    """The limit the guard reports for a damped friction spring is the exact one of
    the linear step map (Verlet with the lagged spring, or, with spring_update
    before, the same map as the normal spring), from test_stability."""
    from test_stability import INV_M12, limit
    k, inv_mass = 1000.0, inv_mass_factor * INV_M12
    gamma = math.sqrt(k * inv_mass) / inv_mass  # damping ratio 0.5
    exact = limit(k, gamma, inv_mass, lagged=(spring_update == "after"))
    coeff = f"normal 20 100 0 0.05 0 {block} {k} {gamma} 1 1"
    deck = GUARD.format(coeff=coeff, dt=1.2 * exact, x2=0.005).replace(
        "pair_style luding", f"pair_style luding spring_update {spring_update}")
    proc = run_lmp(deck, tmp_path, check=False)
    reported = float(re.search(r"stable below dt = ([0-9.e+-]+)\)", proc.stdout).group(1))
    assert reported == pytest.approx(exact, rel=1e-3)


@pytest.mark.parametrize("spring_update, dt, fails", [
    ("after", 2.6e-6, True), ("before", 2.6e-6, False), ("before", 8e-6, False)])
def test_table2_time_step_limit_depends_on_the_spring_update(tmp_path, spring_update, dt, fails):
    """Table 2 with the default order is unstable above dt = gamma_t / k_t = 2.5e-6
    whatever the size; with spring_update before the normal law sets the limit."""
    coeff = TABLE2.pair_coeff().replace("pair_coeff * * ", "")
    deck = GUARD.format(coeff=coeff, dt=dt, x2=0.005).replace(
        "pair_style luding", f"pair_style luding spring_update {spring_update}")
    proc = run_lmp(deck, tmp_path, check=False)
    assert ("ERROR" in proc.stdout) == fails, proc.stdout[-2000:]
    if fails:
        assert "tangential mode of types 1 1" in proc.stdout
