"""Coarse-grained continuum fields from particles (Goldhirsch 2010; Weinhart, Thornton, Luding &
Bokhove 2012): density, momentum and velocity, and the kinetic and contact parts of the stress,
with a Gaussian or a Lucy kernel of width w, on grids of 1, 2 or 3 of the box's axes (the others
averaged over the box).

The contact stress spreads each contact's f (x) d along its branch (the line integral), so that
its integral over the box is the virial sum exactly.  Signs follow LAMMPS' pressure tensor
(compression positive): P = sum_i m_i v'_i v'_i phi(R - r_i) + sum_contacts d f_i int_0^1
phi(R - r_j - s d) ds, with d = r_i - r_j the branch from j to i and f_i the force on i from j;
in a periodic box its mean is LAMMPS' pressure, and under gravity g along -z a column at rest has
dP_zz/dz = -rho g.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Sequence

import numpy as np
from scipy.spatial import cKDTree
from scipy.special import erf

from luding_analysis.errors import AnalysisError

GAUSSIAN_CUTOFF = 5.0   # a Gaussian kernel is cut at this many widths (its weight beyond: 1.5e-5 in 3D, 6e-7 in 1D)
LUCY_NODES = 16         # Gauss-Legendre nodes per kernel support along a branch (Lucy's line integral)


@dataclass(frozen=True)
class Grid:
    """Points along some of the box's axes (0 x, 1 y, 2 z), the others averaged over the box.

    box: (lo, hi) per axis, periodic: per axis; axes: the grid's axes; points: (M, len(axes))."""

    box: np.ndarray
    periodic: tuple[bool, bool, bool]
    axes: tuple[int, ...]
    points: np.ndarray

    @classmethod
    def regular(cls, box: Sequence[Sequence[float]], periodic: Sequence[bool], counts: dict[int, int]) -> "Grid":
        """Cell centres of a regular grid: counts {axis: cells} over the box's extent."""
        box = np.asarray(box, dtype=float)
        axes = tuple(sorted(counts))
        if not axes or any(a not in (0, 1, 2) or counts[a] < 1 for a in axes):
            raise AnalysisError(f"grid: counts {counts} must give 1 to 3 axes (0, 1, 2) of at least one cell")
        lines = [box[a, 0] + (np.arange(counts[a]) + 0.5) * (box[a, 1] - box[a, 0]) / counts[a] for a in axes]
        points = np.stack([g.ravel() for g in np.meshgrid(*lines, indexing="ij")], axis=1)
        return cls(box, tuple(bool(p) for p in periodic), axes, points)

    @property
    def averaged_measure(self) -> float:
        """Length, area or volume of the box along the axes the grid averages over (1: none)."""
        other = [a for a in range(3) if a not in self.axes]
        return float(np.prod([self.box[a, 1] - self.box[a, 0] for a in other])) if other else 1.0


@dataclass(frozen=True)
class Kernel:
    """A normalised kernel in the grid's dimension: 'gaussian' of standard deviation width (cut at
    5 widths), or 'lucy' of support width, (1 + 3r/c)(1 - r/c)^3."""

    kind: str
    width: float

    def __post_init__(self) -> None:
        if self.kind not in ("gaussian", "lucy"):
            raise AnalysisError(f"kernel: unknown kind '{self.kind}' (expected gaussian or lucy)")
        if not self.width > 0:
            raise AnalysisError(f"kernel: width must be > 0, got {self.width}")

    @property
    def cutoff(self) -> float:
        return GAUSSIAN_CUTOFF * self.width if self.kind == "gaussian" else self.width

    def value(self, r2: np.ndarray, dim: int) -> np.ndarray:
        """phi at squared distance r2 in `dim` dimensions."""
        w = self.width
        if self.kind == "gaussian":
            return (2 * np.pi * w * w) ** (-dim / 2) * np.exp(-r2 / (2 * w * w))
        r = np.sqrt(r2) / w
        norm = {1: 5.0 / (4.0 * w), 2: 5.0 / (np.pi * w * w), 3: 105.0 / (16.0 * np.pi * w ** 3)}[dim]
        return np.where(r < 1.0, norm * (1 + 3 * r) * (1 - r) ** 3, 0.0)

    def along(self, u: np.ndarray, d: np.ndarray, dim: int) -> np.ndarray:
        """int_0^1 phi(u - s d) ds for rows of u (grid point minus the branch's start) and d."""
        length2 = np.sum(d * d, axis=1)
        if self.kind == "gaussian":
            w, length = self.width, np.sqrt(length2)
            safe = np.where(length > 0, length, 1.0)
            t0 = np.sum(u * d, axis=1) / safe           # u's projection on the branch
            h2 = np.maximum(np.sum(u * u, axis=1) - t0 * t0, 0.0)
            line = w * np.sqrt(np.pi / 2) / safe * (erf((length - t0) / (np.sqrt(2) * w)) + erf(t0 / (np.sqrt(2) * w)))
            pointlike = self.value(np.sum(u * u, axis=1), dim)
            return np.where(length > 0, (2 * np.pi * w * w) ** (-dim / 2) * np.exp(-h2 / (2 * w * w)) * line, pointlike)
        s, weights = np.polynomial.legendre.leggauss(LUCY_NODES * max(1, int(np.ceil(np.sqrt(length2.max(initial=0.0)) / self.width))))
        s, weights = 0.5 * (s + 1.0), 0.5 * weights
        total = np.zeros(len(u))
        for sk, wk in zip(s, weights):
            p = u - sk * d
            total += wk * self.value(np.sum(p * p, axis=1), dim)
        return total


class DerivedFields:
    """What fields holding density, momentum, kinetic and contact (Fields, RingFields) derive."""

    @property
    def velocity(self) -> np.ndarray:
        return velocity_from(self.density, self.momentum)

    @property
    def stress(self) -> np.ndarray:
        return self.kinetic + self.contact


@dataclass
class Fields(DerivedFields):
    """Coarse-grained fields at a grid's points: density (M), momentum density (M, 3), kinetic and
    contact parts of the pressure tensor (M, 3, 3); velocity = momentum / density."""

    grid: Grid
    density: np.ndarray
    momentum: np.ndarray
    kinetic: np.ndarray
    contact: np.ndarray


def velocity_from(density: np.ndarray, momentum: np.ndarray) -> np.ndarray:
    """momentum / density, 0 where no mass is."""
    return np.where(density[:, None] > 0, momentum / np.where(density > 0, density, 1.0)[:, None], 0.0)


def points_near(grid: Grid, centres: np.ndarray, reach: np.ndarray | float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(grid index, centre index, grid point minus centre by the minimum image) for every grid point
    within reach of a centre (along the grid's axes)."""
    axes = list(grid.axes)
    lo = grid.box[axes, 0]
    size = grid.box[axes, 1] - lo
    periodic = np.array([grid.periodic[a] for a in axes])
    reach = np.broadcast_to(np.asarray(reach, dtype=float), (len(centres),))
    if not len(centres):
        return np.zeros(0, dtype=int), np.zeros(0, dtype=int), np.zeros((0, len(axes)))
    # the trees want coordinates in [0, L): along periodic axes shifted by lo and wrapped, along the
    # others shifted by the lowest of points and centres (a centre may lie outside the box)
    origin = np.where(periodic, lo, np.minimum(grid.points.min(axis=0), centres[:, axes].min(axis=0)))
    boxsize = np.where(periodic, size, 1e300)
    points = cKDTree(np.where(periodic, np.mod(grid.points - origin, size), grid.points - origin), boxsize=boxsize)
    c = centres[:, axes] - origin
    # every pair within the largest reach at once (arrays, no lists), then each centre's own reach
    near = cKDTree(np.where(periodic, np.mod(c, size), c), boxsize=boxsize).sparse_distance_matrix(
        points, float(reach.max()) * (1 + 1e-12), output_type="ndarray")
    near = near[near["v"] <= reach[near["i"]]]
    ci, gi = near["i"].astype(int), near["j"].astype(int)
    delta = grid.points[gi] - centres[ci][:, axes]
    delta = np.where(periodic, delta - size * np.round(delta / size), delta)
    return gi, ci, delta


def sum_at(index: np.ndarray, values: np.ndarray, size: int) -> np.ndarray:
    """values (K, ...) summed into size rows by index (K): np.add.at's result, by bincount."""
    flat = values.reshape(len(index), -1)
    summed = [np.bincount(index, flat[:, k], minlength=size) for k in range(flat.shape[1])]
    return np.stack(summed, -1).reshape(size, *values.shape[1:])


def particle_sums(points: np.ndarray, weight: np.ndarray, velocity: np.ndarray,
                  size: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Density, momentum and kinetic stress at size points from pairs (point index, kernel weight
    times mass, the particle's velocity): the fluctuations about the points' mean velocity."""
    density = np.bincount(points, weight, minlength=size)
    momentum = sum_at(points, weight[:, None] * velocity, size)
    fluctuation = velocity - velocity_from(density, momentum)[points]
    return density, momentum, sum_at(points, weight[:, None, None] * fluctuation[:, :, None] * fluctuation[:, None, :], size)


def coarse_grain(grid: Grid, kernel: Kernel, positions: np.ndarray, velocities: np.ndarray, masses: np.ndarray,
                 contacts: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None) -> Fields:
    """The fields of one state.  positions, velocities (N, 3), masses (N); contacts: (i, j, f) with
    the indices of the two particles and the force on i from j (K, 3), each contact once."""
    positions, velocities = np.asarray(positions, float), np.asarray(velocities, float)
    masses = np.asarray(masses, float)
    for a in grid.axes:
        half = 0.5 * (grid.box[a, 1] - grid.box[a, 0])
        if grid.periodic[a] and kernel.cutoff > half:
            raise AnalysisError(f"kernel: a {kernel.kind} of width {kernel.width:g} reaches {kernel.cutoff:g}, beyond half "
                                f"the periodic box along {'xyz'[a]} ({half:g}): its images would overlap; use a width "
                                f"below {half / (kernel.cutoff / kernel.width):g}")
    dim, m_points = len(grid.axes), len(grid.points)
    scale = 1.0 / grid.averaged_measure
    gi, pi, delta = points_near(grid, positions, kernel.cutoff)
    weight = kernel.value(np.sum(delta * delta, axis=1), dim) * scale * masses[pi]
    density, momentum, kinetic = particle_sums(gi, weight, velocities[pi], m_points)
    contact = np.zeros((m_points, 3, 3))
    if contacts is not None and len(contacts[0]):
        i, j, force = (np.asarray(c) for c in contacts)
        d = branches(grid, positions[i] - positions[j])          # from j to i, minimum image
        mid = positions[j] + 0.5 * d
        gi, ki, delta = points_near(grid, mid, kernel.cutoff + 0.5 * np.linalg.norm(d[:, list(grid.axes)], axis=1))
        axes = list(grid.axes)
        u = delta + 0.5 * d[ki][:, axes]                        # grid point minus the branch's start r_j
        w = kernel.along(u, d[ki][:, axes], dim) * scale
        contact = sum_at(gi, w[:, None, None] * d[ki][:, :, None] * np.asarray(force, float)[ki][:, None, :], m_points)
    return Fields(grid, density, momentum, kinetic, contact)


def branches(grid: Grid, d: np.ndarray) -> np.ndarray:
    """Branch vectors by the minimum image along periodic axes."""
    size = grid.box[:, 1] - grid.box[:, 0]
    periodic = np.array(grid.periodic)
    return np.where(periodic, d - size * np.round(d / size), d)


def time_average(fields: Sequence[Fields]) -> Fields:
    """The mean of fields on one grid (of several frames; Fields or axisymmetric RingFields);
    velocity from the mean momentum."""
    if not fields:
        raise AnalysisError("time_average: no fields")
    means = {name: np.mean([getattr(f, name) for f in fields], axis=0) for name in ("density", "momentum", "kinetic", "contact")}
    return dataclasses.replace(fields[0], **means)


State = tuple[np.ndarray, np.ndarray, np.ndarray, "tuple[np.ndarray, np.ndarray, np.ndarray] | None"]


def state_of_frame(atoms: "Table", contacts: "Table | None" = None, pair: tuple[str, str] = ("c_pp[1]", "c_pp[2]"),
                   force: tuple[str, str, str] = ("c_pl[1]", "c_pl[2]", "c_pl[3]"),
                   material_density: float | None = None) -> State:
    """Positions, velocities, masses and contacts (coarse_grain's arguments) of one frame of a
    per-atom dump (id, x y z, vx vy vz, and mass, or radius with the material density) and, for the
    contact stress, of a local dump at the same step with the two atoms' ids and the force on the
    first (compute property/local patom1 patom2, compute pair/local p10 p11 p12: pair luding's whole
    contact force)."""
    ids = atoms.column("id").astype(int)
    x = np.stack([atoms.column(c) for c in ("x", "y", "z")], axis=1)
    v = np.stack([atoms.column(c) for c in ("vx", "vy", "vz")], axis=1)
    if "mass" in atoms.columns:
        m = atoms.column("mass")
    elif material_density is not None:
        m = material_density * 4.0 / 3.0 * np.pi * atoms.column("radius") ** 3
    else:
        raise AnalysisError(f"{atoms.source}: no mass column: give the material density (its radius column gives the masses)")
    found = None
    if contacts is not None:
        if contacts.step != atoms.step:
            raise AnalysisError(f"{contacts.source}: step {contacts.step} is not the atoms' step {atoms.step}")
        index = np.full(ids.max() + 1, -1)
        index[ids] = np.arange(len(ids))
        first, second = (contacts.column(c).astype(int) for c in pair)
        f = np.stack([contacts.column(c) for c in force], axis=1)
        touching = np.abs(f).sum(axis=1) > 0          # pair/local lists every pair within the cutoff
        found = (index[first[touching]], index[second[touching]], f[touching])
        if (found[0] < 0).any() or (found[1] < 0).any():
            raise AnalysisError(f"{contacts.source}: step {contacts.step} names atoms that {atoms.source} lacks")
    return x, v, m, found

