"""Axisymmetric coarse-grained fields (r, z) about a vertical axis, for silos and other round
containers: the azimuthal means of the 3-D fields of physics.coarse_grain, in cylindrical
components (r, theta, z).

Each ring (r, z) is sampled at `angles` points, evenly spaced in theta; at each the 3-D fields are
turned into the local basis (e_r, e_theta, e_z) and then averaged.  The integrand is smooth and
periodic in theta, so the mean converges exponentially with the number of angles: while the
angles lie at most 1.5 w apart on a ring (2 pi r / angles; 32 angles: r up to 8 w) a Gaussian's
mean is its closed form (a Bessel function) to within its cut at 5 w (3e-6 of its peak; tested);
take more angles for wider rings.  Volume integrals weigh each ring by 2 pi r.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from luding_analysis.errors import AnalysisError
from luding_analysis.physics.coarse_grain import (DerivedFields, Fields, Grid, Kernel, branches, coarse_grain,
                                                  particle_sums, points_near, sum_at)


@dataclass(frozen=True)
class Rings:
    """Rings about the axis along z through centre (x, y): every radius at every height."""

    centre: tuple[float, float]
    radii: np.ndarray
    heights: np.ndarray
    angles: int = 32

    @classmethod
    def regular(cls, centre: Sequence[float], radius: float, heights: tuple[float, float], counts: tuple[int, int],
                angles: int = 32) -> "Rings":
        """Cell centres of counts = (rings, layers) cells over 0 < r < radius and the heights' range."""
        rings, layers = counts
        if radius <= 0 or heights[1] <= heights[0] or rings < 1 or layers < 1 or angles < 1:
            raise AnalysisError(f"rings: radius {radius}, heights {heights}, counts {counts} and angles {angles} must "
                                "give a positive radius, a height range low to high, and at least one cell and angle")
        r = (np.arange(rings) + 0.5) * radius / rings
        z = heights[0] + (np.arange(layers) + 0.5) * (heights[1] - heights[0]) / layers
        return cls((float(centre[0]), float(centre[1])), r, z, angles)

    @property
    def points(self) -> np.ndarray:
        """(r, z) of every ring, the radii varying fastest: (len(radii) * len(heights), 2)."""
        r, z = np.meshgrid(self.radii, self.heights, indexing="xy")
        return np.stack([r.ravel(), z.ravel()], axis=1)

    def samples(self) -> tuple[np.ndarray, np.ndarray]:
        """The 3-D points of every ring's angles, (rings, angles, 3), and the local bases there,
        (rings, angles, 3, 3) with rows e_r, e_theta, e_z."""
        rz = self.points
        theta = 2 * np.pi * (np.arange(self.angles) + 0.5) / self.angles
        c, s = np.cos(theta), np.sin(theta)
        x = np.empty((len(rz), self.angles, 3))
        x[..., 0] = self.centre[0] + rz[:, :1] * c
        x[..., 1] = self.centre[1] + rz[:, :1] * s
        x[..., 2] = rz[:, 1:]
        return x, np.broadcast_to(bases_at_angles(c, s), (len(rz), self.angles, 3, 3))


@dataclass
class RingFields(DerivedFields):
    """Azimuthal means at the rings' points: density (M), momentum density (M, 3) and the kinetic
    and contact parts of the pressure tensor (M, 3, 3), all in the components (r, theta, z)."""

    rings: Rings
    density: np.ndarray
    momentum: np.ndarray
    kinetic: np.ndarray
    contact: np.ndarray

    def volume_integral(self, values: np.ndarray, dr: float, dz: float) -> np.ndarray:
        """sum of values * 2 pi r dr dz over the rings (values: one row per ring)."""
        r = self.rings.points[:, 0]
        return np.tensordot(2 * np.pi * r * dr * dz, values, axes=1)


def ring_fields(rings: Rings, box: Sequence[Sequence[float]], periodic: Sequence[bool], kernel: Kernel,
                positions: np.ndarray, velocities: np.ndarray, masses: np.ndarray,
                contacts: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None) -> RingFields:
    """The fields of one state (arguments as coarse_grain's) on rings, in cylindrical components."""
    x, basis = rings.samples()
    shape = x.shape[:2]
    grid = Grid(np.asarray(box, dtype=float), tuple(bool(p) for p in periodic), (0, 1, 2), x.reshape(-1, 3))
    f = coarse_grain(grid, kernel, positions, velocities, masses, contacts)
    q = basis.reshape(-1, 3, 3)
    turn = lambda t: np.einsum("mab,mbc,mdc->mad", q, t, q).reshape(*shape, 3, 3).mean(axis=1)  # noqa: E731
    momentum = np.einsum("mab,mb->ma", q, f.momentum).reshape(*shape, 3).mean(axis=1)
    return RingFields(rings, f.density.reshape(shape).mean(axis=1), momentum, turn(f.kinetic), turn(f.contact))


def cylindrical_bases(points: np.ndarray, centre: Sequence[float]) -> np.ndarray:
    """The local bases (rows e_r, e_theta, e_z) at points (N, 3) about the vertical axis through
    centre; on the axis e_r is taken along x."""
    theta = np.arctan2(points[:, 1] - centre[1], points[:, 0] - centre[0])
    return bases_at_angles(np.cos(theta), np.sin(theta))


def bases_at_angles(c: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Rows e_r, e_theta, e_z at the angles of cosines c and sines s: (len(c), 3, 3)."""
    zero, one = np.zeros_like(c), np.ones_like(c)
    return np.stack([np.stack([c, s, zero], -1), np.stack([-s, c, zero], -1), np.stack([zero, zero, one], -1)], -2)


def section_fields(heights: np.ndarray, radius: float, centre: Sequence[float], box: Sequence[Sequence[float]],
                   periodic: Sequence[bool], kernel: Kernel, positions: np.ndarray, velocities: np.ndarray,
                   masses: np.ndarray, contacts: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None) -> Fields:
    """The means over the section r < radius of the fields at heights, in cylindrical components:
    the 1-D fields along z (the kernel integrated over the section's plane) of the particles inside
    the section and of the contacts whose midpoint is inside, each turned into the basis at its
    particle or midpoint.  So A sigma_zz(z), A the section's area, is the force that the slice at z
    transmits, exactly; the turn at a contact's midpoint instead of along its branch errs by
    (d / r)^2, d the branch, r its distance from the axis.  Much cheaper than the ring means (no
    angles): what a silo's slice balance (Janssen) needs."""
    positions, velocities, masses = (np.asarray(a, float) for a in (positions, velocities, masses))
    grid = Grid(np.asarray(box, dtype=float), tuple(bool(p) for p in periodic), (2,), np.asarray(heights, float)[:, None])
    scale, m_points = 1.0 / (np.pi * radius * radius), len(heights)
    inside = np.hypot(positions[:, 0] - centre[0], positions[:, 1] - centre[1]) < radius
    x, m = positions[inside], masses[inside]
    v = np.einsum("nab,nb->na", cylindrical_bases(x, centre), velocities[inside])
    gi, pi, delta = points_near(grid, x, kernel.cutoff)
    weight = kernel.value(delta[:, 0] ** 2, 1) * scale * m[pi]
    density, momentum, kinetic = particle_sums(gi, weight, v[pi], m_points)
    contact = np.zeros((m_points, 3, 3))
    if contacts is not None and len(contacts[0]):
        i, j, force = (np.asarray(c) for c in contacts)
        d = branches(grid, positions[i] - positions[j])            # from j to i, minimum image
        mid = positions[j] + 0.5 * d
        keep = np.hypot(mid[:, 0] - centre[0], mid[:, 1] - centre[1]) < radius
        d, mid, force = d[keep], mid[keep], np.asarray(force, float)[keep]
        q = cylindrical_bases(mid, centre)
        d_c, f_c = np.einsum("nab,nb->na", q, d), np.einsum("nab,nb->na", q, force)
        gi, ki, delta = points_near(grid, mid, kernel.cutoff + 0.5 * np.abs(d[:, 2]))
        w = kernel.along(delta + 0.5 * d[ki][:, 2:], d[ki][:, 2:], 1) * scale
        contact = sum_at(gi, w[:, None, None] * d_c[ki][:, :, None] * f_c[ki][:, None, :], m_points)
    return Fields(grid, density, momentum, kinetic, contact)
