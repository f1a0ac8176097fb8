"""Where explicit integration of each contact mode goes unstable, measured on
two spheres, against the limit the time-step guard uses.

Velocity Verlet (forces from half-step velocities) is stable for
omega0 dt < 2 (sqrt(1 + zeta^2) - zeta).  The friction springs take their force
from the spring before this step's increment (step 3 of the friction rule in docs/pair_luding.rst), a lag
that acts as a viscosity -k dt: their damping ratio is zeta - omega0 dt / 2 and
an undamped spring gains energy at any time step."""

from __future__ import annotations

import math

import pytest

import lammps_helpers  # noqa: F401  (the environment of build/env.sh: the plugin for the probe)
from luding_analysis.physics.stability import INV_M12, MODES, STIFF, blows_up, limit


def measured_limit(mode: str, gamma: float, guess: float) -> float:
    lo, hi = 0.5 * guess, 1.5 * guess
    assert not blows_up(mode, gamma, lo) and blows_up(mode, gamma, hi)
    for _ in range(12):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if blows_up(mode, gamma, mid) else (mid, hi)
    return 0.5 * (lo + hi)


@pytest.mark.parametrize("mode", list(MODES))
@pytest.mark.parametrize("zeta", [0.0, 0.5, 3.0])
def test_instability_where_the_guard_says(mode, zeta):
    k = 100.0 if mode == "normal" else STIFF
    inv_mass = MODES[mode][1] * INV_M12
    gamma = 2 * zeta * math.sqrt(k * inv_mass) / inv_mass
    lagged = mode != "normal"
    if lagged and zeta == 0.0:
        # no viscosity to outweigh the lag: unstable even at a tenth of the Verlet limit
        assert blows_up(mode, gamma, 0.1 * limit(k, gamma, inv_mass, lagged=False))
        return
    predicted = limit(k, gamma, inv_mass, lagged)
    measured = measured_limit(mode, gamma, predicted)
    # exact for the normal mode; the others rotate with lever arms a' < a, so
    # their real limit lies a little above the guard's
    assert predicted * 0.99 < measured < predicted * 1.05, (measured / predicted)
