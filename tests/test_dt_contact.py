"""fix dt/contact: the time step follows the contact duration as particles grow."""

from __future__ import annotations

import math

import numpy as np
import pytest

from grow_helpers import gas_scene
from lammps_helpers import new_lammps, run_lmp

K2, GAMMA = 100.0, 2e-4
PAIR = f"pair_style luding\npair_coeff * * normal 20 {K2} 100 0.05 {GAMMA}"


def contact_time(m_min: float) -> float:
    """Eq. (3) of the paper for two of the lightest particles."""
    m12 = m_min / 2
    eta = GAMMA / (2 * m12)
    return math.pi / math.sqrt(K2 / m12 - eta**2)


def test_time_step_follows_growth():
    """dt = t_c(m_min)/F after every update, and the radii still follow
    a = a0 exp(g_r t) with t the simulated time under the changing step."""
    lmp = new_lammps()
    lmp.commands_string(gas_scene(n_side=4, spacing=0.01, radius=5e-4, polydisperse=True, pair=PAIR))
    def by_id(name):
        n = lmp.extract_global("nlocal")
        order = np.argsort(lmp.numpy.extract_atom("id")[:n])
        return np.array(lmp.numpy.extract_atom(name)[:n])[order]

    a0, m0 = by_id("radius"), by_id("rmass")
    lmp.commands_string("""
        fix grow all grow 300 numax 0.3
        fix dt all dt/contact 113 every 10
        thermo_style custom step time dt f_dt
        run 1000""")
    masses, radii = by_id("rmass"), by_id("radius")
    t = lmp.get_thermo("time")
    dt = lmp.extract_global("dt")
    lmp.close()
    # the last update came at step 1000 with the masses as they are now
    assert dt == pytest.approx(contact_time(masses.min()) / 113, rel=1e-12)
    np.testing.assert_allclose(radii, a0 * np.exp(300 * t), rtol=1e-10)
    # contacts of grown particles last longer: t_c ~ m^(1/2) ~ a^(3/2)
    assert dt / (contact_time(m0.min()) / 113) > 1.2


def test_bad_input_is_refused():
    lmp = new_lammps()
    lmp.commands_string(gas_scene(n_side=2, spacing=0.01, radius=5e-4, pair=PAIR))
    for command, message in [("fix dt all dt/contact 5", "F = 5 is too small"),
                             ("fix dt all dt/contact 100 every 0", "every 0 must be a positive integer"),
                             ("fix dt all dt/contact 100 max -1", "max -1 must be > 0"),
                             ("fix dt all dt/contact 100 often 3", "unknown keyword often")]:
        with pytest.raises(Exception, match=message):
            lmp.command(command)
    lmp.commands_string("pair_style none\nfix dt all dt/contact 100")
    with pytest.raises(Exception, match="requires pair_style luding"):
        lmp.command("run 1")
    lmp.close()


DT_DECK = """
{scene}
fix grow all grow 300 numax 0.3
fix dt all dt/contact 113 every 10 {cap}
thermo_style custom step time dt
thermo_modify format float %.17g
run {steps}
{after}
print "FINAL $(step) $(time:%.17g) $(dt:%.17g)"
"""
RESUME = "read_restart {}\nneighbor 2e-4 bin\nneigh_modify delay 0 every 1 check yes\nfix nve all nve/sphere"


def final_state(tmp_path, steps, np_=1, cap="", after="", scene=""):
    """(step, time, dt) at the end of a growing run with fix dt/contact."""
    tmp_path.mkdir()
    # radii from the atom id, not from random(): the same scene on any number of ranks
    scene = scene or (gas_scene(n_side=4, spacing=0.01, radius=5e-4, polydisperse=False, pair=PAIR)
                      + "variable d atom 1e-3*(0.6+0.8*((id*37)%64)/64)\nset group all diameter v_d density 2000\n")
    # ranks that disagree on the step deadlock: a short timeout makes that a failure, not a hang
    proc = run_lmp(DT_DECK.format(scene=scene, cap=cap, after=after, steps=steps), tmp_path, np=np_, timeout=60)
    line = [x for x in proc.stdout.splitlines() if x.startswith("FINAL")][-1].split()
    return int(line[1]), float(line[2]), float(line[3])


def test_the_cap_holds_the_step_below_max(tmp_path):
    _, t_free, free = final_state(tmp_path / "free", 1000)
    cap = 0.8 * free
    _, t, capped = final_state(tmp_path / "capped", 1000, cap=f"max {cap!r}")
    assert capped == cap      # exactly the cap once t_c/F passes it
    assert t < t_free         # ... and the run took smaller steps
    assert final_state(tmp_path / "high", 1000, cap=f"max {2 * free!r}")[1:] == (t_free, free)  # a cap above: none


def test_two_ranks_take_the_same_steps(tmp_path):
    serial = final_state(tmp_path / "np1", 1000)
    parallel = final_state(tmp_path / "np2", 1000, np_=2)
    assert parallel[0] == serial[0]
    assert parallel[1] == pytest.approx(serial[1], rel=1e-12) and parallel[2] == pytest.approx(serial[2], rel=1e-12)


def test_restart_continues_the_time_step(tmp_path):
    whole = final_state(tmp_path / "whole", 1000)
    half = tmp_path / "half.restart"
    final_state(tmp_path / "first", 500, after=f"write_restart {half}")
    resumed = final_state(tmp_path / "resumed", 500, scene=RESUME.format(half))
    assert resumed[0] == whole[0] == 1000
    assert resumed[1] == pytest.approx(whole[1], rel=1e-12) and resumed[2] == pytest.approx(whole[2], rel=1e-12)
