"""Axisymmetric fields (luding_analysis.physics.axisymmetric) against closed forms: the azimuthal
mean of a Gaussian kernel is a Bessel function, rings weighed by 2 pi r integrate to the mass and
the virial, a rigid rotation has v_theta = omega r and nothing else, and a radial contact is
radial stress."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.special import i0e

from luding_analysis.errors import AnalysisError
from luding_analysis.physics.axisymmetric import Rings, ring_fields
from luding_analysis.physics.coarse_grain import Kernel

RNG = np.random.default_rng(4711)
BOX = [[-10.0, 10.0], [-10.0, 10.0], [-10.0, 10.0]]
OPEN = [False, False, False]
CENTRE = (0.3, -0.2)


def test_the_mean_of_a_gaussian_over_each_ring_is_its_bessel_closed_form():
    """One particle at (r_i, z_i): rho(r, z) = m (2 pi w^2)^(-3/2) exp(-((r - r_i)^2 + (z - z_i)^2) / 2w^2)
    I0(r r_i / w^2) e^(-r r_i / w^2), with 32 angles on rings out to 4 w, to the kernel's cut at 5 w
    (3e-6 of the peak: a wrong weight, basis or normalisation is off by far more)."""
    w, r_i, z_i, m = 0.5, 1.2, 0.4, 2.0
    rings = Rings.regular(CENTRE, 2.0, (-1.0, 2.0), (20, 15))
    x = np.array([[CENTRE[0] + r_i * np.cos(1.0), CENTRE[1] + r_i * np.sin(1.0), z_i]])
    f = ring_fields(rings, BOX, OPEN, Kernel("gaussian", w), x, np.zeros((1, 3)), np.array([m]))
    r, z = rings.points.T
    exact = m * (2 * np.pi * w * w) ** -1.5 * np.exp(-((r - r_i) ** 2 + (z - z_i) ** 2) / (2 * w * w)) * i0e(r * r_i / w ** 2)
    assert exact.max() > 0
    np.testing.assert_allclose(f.density, exact, rtol=0, atol=1e-5 * exact.max())


def cylinder_of_particles(n: int, radius: float, height: float) -> np.ndarray:
    r = radius * np.sqrt(RNG.uniform(0, 1, n))
    theta = RNG.uniform(0, 2 * np.pi, n)
    return np.stack([CENTRE[0] + r * np.cos(theta), CENTRE[1] + r * np.sin(theta), RNG.uniform(0, height, n)], axis=1)


def test_rings_integrate_to_the_mass_and_a_rigid_rotation_is_azimuthal():
    x = cylinder_of_particles(150, 2.0, 3.0)
    m = RNG.uniform(0.5, 1.5, len(x))
    omega = 0.7
    v = omega * np.stack([-(x[:, 1] - CENTRE[1]), x[:, 0] - CENTRE[0], np.zeros(len(x))], axis=1)
    rings = Rings.regular(CENTRE, 5.0, (-3.0, 6.0), (80, 45), angles=64)
    f = ring_fields(rings, BOX, OPEN, Kernel("gaussian", 0.3), x, v, m)
    assert f.volume_integral(f.density, 5.0 / 80, 9.0 / 45) == pytest.approx(m.sum(), rel=1e-4)
    # the angular momentum about the axis: sum m r v_theta
    r_i = np.hypot(x[:, 0] - CENTRE[0], x[:, 1] - CENTRE[1])
    lz = f.volume_integral(f.momentum[:, 1] * f.rings.points[:, 0], 5.0 / 80, 9.0 / 45)
    assert lz == pytest.approx(np.sum(m * omega * r_i ** 2), rel=1e-3)
    # radial and vertical momentum: only the azimuthal quadrature's error (angles 1.6 w apart at r = 5)
    assert np.abs(f.momentum[:, [0, 2]]).max() < 1e-5 * np.abs(f.momentum[:, 1]).max()


def test_a_radial_contact_is_radial_stress_and_integrates_to_its_virial():
    """Two particles on a ray from the axis pushing apart along it: only P_rr (and a P_thth that
    shrinks as the kernel narrows), none in z; the rings' volume integral of the trace is d . f."""
    theta = 0.4
    e_r = np.array([np.cos(theta), np.sin(theta), 0.0])
    x = np.array([[CENTRE[0], CENTRE[1], 1.0] + 2.0 * e_r, [CENTRE[0], CENTRE[1], 1.0] + 1.0 * e_r])
    force = -3.0 * e_r[None, :]          # on particle 0 from 1: a repulsion pushes 0 outwards; here attraction
    contacts = (np.array([0]), np.array([1]), force)
    rings = Rings.regular(CENTRE, 4.0, (-1.0, 3.0), (80, 40), angles=96)
    f = ring_fields(rings, BOX, OPEN, Kernel("gaussian", 0.15), x, np.zeros((2, 3)), np.ones(2), contacts)
    p = f.contact
    assert f.volume_integral(np.trace(p, axis1=1, axis2=2), 4.0 / 80, 4.0 / 40) == pytest.approx(np.dot(x[0] - x[1], force[0]), rel=1e-4)
    assert np.abs(p[:, 2, :]).max() == 0.0 and np.abs(p[:, :, 2]).max() == 0.0
    assert np.abs(p[:, 1, 1]).max() < 0.02 * np.abs(p[:, 0, 0]).max()


def test_rings_refuse_an_empty_range():
    with pytest.raises(AnalysisError, match="radius"):
        Rings.regular(CENTRE, 0.0, (0.0, 1.0), (4, 4))
