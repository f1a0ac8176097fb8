"""fix dt/contact: the time step follows the contact duration as particles grow."""

from __future__ import annotations

import math

import numpy as np
import pytest

from grow_helpers import gas_scene
from lammps_helpers import new_lammps

K2, GAMMA = 100.0, 2e-4
PAIR = f"pair_style luding\npair_coeff * * normal 20 {K2} 100 0.05 {GAMMA}"


def contact_time(m_min: float) -> float:
    """Eq. (3) of the seed for two of the lightest particles."""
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
