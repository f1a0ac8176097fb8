"""Axisymmetric fields (luding_analysis.physics.axisymmetric) against closed forms: the azimuthal
mean of a Gaussian kernel is a Bessel function, rings weighed by 2 pi r integrate to the mass and
the virial, a rigid rotation has v_theta = omega r and nothing else, and a radial contact is
radial stress."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.special import i0e

from luding_analysis.errors import AnalysisError
from luding_analysis.physics.axisymmetric import Rings, ring_fields, section_fields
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


# ------------------------------------------------------------ section means

def test_a_section_integrates_to_its_mass_its_contacts_virial_and_turns_each_contact():
    """section_fields: A int rho dz is the mass inside the section; A int sigma dz is the virial
    sum of the contacts inside, each in the basis at its midpoint: a radial contact is rr stress
    at any angle, a tangential one theta-theta, a vertical one zz; particles outside count nothing."""
    heights = np.linspace(-4.0, 6.0, 41)
    dz, area = heights[1] - heights[0], np.pi * 3.0**2
    kernel = Kernel("gaussian", 0.5)
    # three contacts on a circle of radius 2 (inside the section of radius 3), one outside at 4
    angles = (0.3, 2.0, 4.0, 1.0)
    radii = (2.0, 2.0, 2.0, 4.0)
    e_r = [np.array([np.cos(a), np.sin(a), 0.0]) for a in angles]
    e_t = [np.array([-np.sin(a), np.cos(a), 0.0]) for a in angles]
    branches = [0.2 * e_r[0], 0.2 * e_t[1], np.array([0.0, 0.0, 0.2]), 0.2 * e_r[3]]
    forces = [-3.0 * e_r[0], -5.0 * e_t[1], np.array([0.0, 0.0, -7.0]), -11.0 * e_r[3]]
    x, pairs = [], []
    for a, r, b in zip(angles, radii, branches):
        mid = np.array([CENTRE[0] + r * np.cos(a), CENTRE[1] + r * np.sin(a), 1.0])
        pairs.append((len(x), len(x) + 1))
        x += [mid + 0.5 * b, mid - 0.5 * b]
    x = np.array(x)
    i, j = (np.array(k) for k in zip(*pairs))
    m = np.arange(1.0, len(x) + 1)
    f = section_fields(heights, 3.0, CENTRE, BOX, OPEN, kernel, x, np.zeros_like(x), m, (i, j, np.array(forces)))
    assert f.density.sum() * dz * area == pytest.approx(m[:6].sum(), rel=1e-6)   # the cut at 5 w: 6e-7
    virial = f.contact.sum(axis=0) * dz * area
    expected = np.zeros((3, 3))
    expected[0, 0], expected[1, 1], expected[2, 2] = 0.2 * -3.0, 0.2 * -5.0, 0.2 * -7.0
    np.testing.assert_allclose(virial, expected, rtol=0, atol=1e-6)


def test_a_section_of_a_rigid_rotation_moves_only_round_and_a_falling_one_only_down():
    """v = omega x r: the section's momentum is only theta's, its integral omega sum m r; a
    uniform fall is only z's; no kinetic stress in either (no fluctuation)."""
    x = cylinder_of_particles(500, 3.0, 4.0)
    m = RNG.uniform(0.5, 1.5, len(x))
    omega, heights = 0.7, np.linspace(-3.0, 7.0, 41)
    r = x[:, :2] - CENTRE
    v = omega * np.stack([-r[:, 1], r[:, 0], np.zeros(len(x))], axis=1)
    f = section_fields(heights, 3.5, CENTRE, BOX, OPEN, Kernel("gaussian", 0.5), x, v, m)
    dz, area = heights[1] - heights[0], np.pi * 3.5**2
    momentum = f.momentum.sum(axis=0) * dz * area
    assert momentum[1] == pytest.approx(omega * np.sum(m * np.hypot(*r.T)), rel=1e-6)
    assert abs(momentum[0]) < 1e-10 * momentum[1] and abs(momentum[2]) < 1e-10 * momentum[1]
    fall = section_fields(heights, 3.5, CENTRE, BOX, OPEN, Kernel("gaussian", 0.5), x,
                          np.tile([0.0, 0.0, -2.0], (len(x), 1)), m)
    moving = fall.velocity[fall.density > 1e-3 * fall.density.max()]
    np.testing.assert_allclose(moving, np.tile([0.0, 0.0, -2.0], (len(moving), 1)), rtol=0, atol=1e-12)
    assert np.abs(fall.kinetic).max() < 1e-20
