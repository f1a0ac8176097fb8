"""Coarse-grained fields (luding_analysis.physics.coarse_grain) against what holds exactly: the
integrals of density, momentum and contact stress over a periodic box are the mass, the momentum
and the virial sum (LAMMPS' pressure times the volume); a column at rest under gravity has
dP_zz/dz = -rho g; the density and momentum of free particles obey the continuity equation; and a
narrowing kernel gives the contact force per area between two spheres."""

from __future__ import annotations

import numpy as np
import pytest

from luding_analysis.errors import AnalysisError
from luding_analysis.physics.coarse_grain import Grid, Kernel, coarse_grain, time_average

RNG = np.random.default_rng(4711)


def random_state(pairs=40, size=6.0):
    """Pairs of particles one diameter apart (some across the periodic faces), in contact with
    random forces."""
    xj = RNG.uniform(0, size, (pairs, 3))
    step = RNG.normal(0, 1, (pairs, 3))
    xi = np.mod(xj + step / np.linalg.norm(step, axis=1)[:, None], size)
    x = np.concatenate([xi, xj])
    v = RNG.normal(0, 1, (2 * pairs, 3))
    m = RNG.uniform(0.5, 1.5, 2 * pairs)
    return x, v, m, (np.arange(pairs), pairs + np.arange(pairs), RNG.normal(0, 1, (pairs, 3)))


@pytest.mark.parametrize("kind, width, tol", [("gaussian", 0.6, 5e-5), ("lucy", 1.5, 2e-4)])
def test_box_integrals_are_the_mass_the_momentum_and_the_virial(kind, width, tol):
    size = 6.0
    x, v, m, contacts = random_state(size=size)
    grid = Grid.regular([[0, size]] * 3, [True] * 3, {0: 30, 1: 30, 2: 30})
    f = coarse_grain(grid, Kernel(kind, width), x, v, m, contacts)
    cell = (size / 30) ** 3
    assert f.density.sum() * cell == pytest.approx(m.sum(), rel=tol)
    np.testing.assert_allclose(f.momentum.sum(axis=0) * cell, (m[:, None] * v).sum(axis=0), rtol=tol, atol=tol)
    i, j, force = contacts
    d = x[i] - x[j]
    d -= size * np.round(d / size)
    virial = np.einsum("ka,kb->ab", d, force)
    np.testing.assert_allclose(f.contact.sum(axis=0) * cell, virial, rtol=tol, atol=tol * np.abs(virial).max())
    # and a 1D grid along z (x and y averaged) integrates to the same
    line = Grid.regular([[0, size]] * 3, [True] * 3, {2: 60})
    f1 = coarse_grain(line, Kernel(kind, width), x, v, m, contacts)
    np.testing.assert_allclose(f1.contact.sum(axis=0) * size ** 3 / 60, virial, rtol=tol, atol=tol * np.abs(virial).max())


def column(n=40, mass=1.0, g=9.81):
    """Spheres of diameter 1 stacked along z (x = y = 0.5) in a 1 x 1 cross-section, at rest under
    gravity along -z: the contact below sphere k carries the weight of k and all above it."""
    z = 0.5 + np.arange(n)
    x = np.stack([np.full(n, 0.5), np.full(n, 0.5), z], axis=1)
    upper, lower = np.arange(1, n), np.arange(n - 1)
    force = np.zeros((n - 1, 3))
    force[:, 2] = mass * g * (n - upper)          # on the upper sphere, from the one below: upwards
    return x, np.zeros((n, 3)), np.full(n, mass), (upper, lower, force)


def test_a_column_at_rest_balances_its_weight():
    mass, g = 1.0, 9.81
    x, v, m, contacts = column(mass=mass, g=g)
    w = 1.0
    grid = Grid.regular([[0, 1], [0, 1], [0, 40]], [True, True, False], {2: 800})
    f = coarse_grain(grid, Kernel("gaussian", w), x, v, m, contacts)
    z = grid.points[:, 0]
    dpdz = np.gradient(f.contact[:, 2, 2], z)
    inner = (z > 6 * w) & (z < 40 - 6 * w)      # the bottom sphere stands on nothing: away from the ends
    np.testing.assert_allclose(dpdz[inner], -f.density[inner] * g, rtol=0, atol=2e-3 * mass * g)
    assert f.density[inner].mean() == pytest.approx(mass, rel=1e-6)      # one sphere per unit length


def test_density_and_momentum_obey_continuity():
    n, size, dt = 200, 10.0, 0.02     # a step long enough that the kernel's cut (5 widths) does not show
    x0 = RNG.uniform(0, size, (n, 3))
    v = RNG.normal(0, 1, (n, 3))
    m = np.ones(n)
    grid = Grid.regular([[0, size]] * 3, [True] * 3, {2: 400})
    kernel = Kernel("gaussian", 0.8)
    at = lambda t: coarse_grain(grid, kernel, x0 + v * t, v, m)  # noqa: E731
    before, now, after = at(-dt), at(0.0), at(dt)
    drho_dt = (after.density - before.density) / (2 * dt)
    h = size / 400
    div = (np.roll(now.momentum[:, 2], -1) - np.roll(now.momentum[:, 2], 1)) / (2 * h)     # periodic in z
    scale = np.abs(drho_dt).max()
    np.testing.assert_allclose(drho_dt + div, 0.0, atol=2e-3 * scale)


def test_a_narrowing_kernel_gives_the_force_per_area():
    x, v, m, contacts = column(n=10)
    grid = Grid.regular([[0, 1], [0, 1], [0, 10]], [True, True, False], {2: 10})   # cell centres at 0.5 + k
    between = Grid(grid.box, grid.periodic, grid.axes, grid.points[:-1] + 0.5)   # the contact points
    expected = contacts[2][:, 2]                                                    # force / area 1
    errors = [np.abs(coarse_grain(between, Kernel("gaussian", w), x, v, m, contacts).contact[:, 2, 2] - expected).max()
              for w in (0.3, 0.2, 0.1)]
    assert errors[0] > errors[1] > errors[2] and errors[2] < 1e-5 * expected.max(), errors


def test_time_average_and_bad_input():
    x, v, m, contacts = random_state()
    grid = Grid.regular([[0, 6]] * 3, [True] * 3, {2: 12})
    a = coarse_grain(grid, Kernel("gaussian", 0.5), x, v, m, contacts)
    b = coarse_grain(grid, Kernel("gaussian", 0.5), x + 0.1, v, m, contacts)
    mean = time_average([a, b])
    np.testing.assert_allclose(mean.density, 0.5 * (a.density + b.density))
    with pytest.raises(AnalysisError, match="unknown kind 'box'"):
        Kernel("box", 1.0)
    with pytest.raises(AnalysisError, match="width must be > 0"):
        Kernel("gaussian", 0.0)
    with pytest.raises(AnalysisError, match="counts"):
        Grid.regular([[0, 1]] * 3, [True] * 3, {3: 4})
